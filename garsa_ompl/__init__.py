"""garsa_ompl: safety-first ship route planning in restricted waters.

Pipeline, in the order data flows: :class:`Waterway` (water polygons, local metres) ->
:func:`medial_axis` (exact DWC) -> :func:`build_network` (junctions, pathways with W(s)) ->
:func:`assess` (candidate routes ranked by :func:`spi`).
"""

from .dwc import MedialAxis, medial_axis
from .errors import GarsaError, GeometryError, MapError, NoRouteError, ParameterError, PointError
from .maps import bundled_map
from .network import Pathway, RouteNetwork, build_network
from .routes import Assessment, Route, assess
from .spi import spi
from .waterway import BoundaryFeatures, Waterway

__all__ = [
    "Assessment",
    "BoundaryFeatures",
    "GarsaError",
    "GeometryError",
    "MapError",
    "MedialAxis",
    "NoRouteError",
    "ParameterError",
    "Pathway",
    "PointError",
    "Route",
    "RouteNetwork",
    "Waterway",
    "assess",
    "build_network",
    "bundled_map",
    "medial_axis",
    "spi",
]
__version__ = "0.1.0"
