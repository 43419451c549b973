"""garsa_ompl: safety-first ship route planning in restricted waters.

Pipeline, in the order data flows: :class:`Waterway` (water polygons, local metres) ->
:func:`medial_axis` (exact DWC) -> :func:`build_network` (junctions, pathways with W(s)) ->
:func:`assess` (candidate routes ranked by :func:`spi`) -> :class:`WidthField` and
:func:`plan` (OMPL in the corridor of the best route) -> :mod:`garsa_ompl.trajectory`.
"""

from typing import Any

from .errors import GarsaError, GeometryError, MapError, NoRouteError, ParameterError, PointError
from .field.width_field import WidthField
from .io.bundled import bundled_map
from .network.graph import Pathway, RouteNetwork, build_network
from .network.routes import Assessment, Route, assess
from .network.spi import spi
from .ship import ShipProfile
from .water.waterway import BoundaryFeatures, Waterway
from .width.medial_axis import MedialAxis, medial_axis


def __getattr__(name: str) -> Any:
    """``plan``, ``plan_request`` and ``PlanRequest`` need the 'plan' extra (ompl, ruckig):
    imported on first use."""
    if name in ("plan", "plan_request", "PlanRequest"):
        from . import geometric

        return getattr(geometric, name)
    raise AttributeError(f"module 'garsa_ompl' has no attribute {name!r}")

__all__ = [
    "Assessment",
    "BoundaryFeatures",
    "GarsaError",
    "GeometryError",
    "MapError",
    "MedialAxis",
    "NoRouteError",
    "ParameterError",
    "PlanRequest",
    "Pathway",
    "PointError",
    "Route",
    "RouteNetwork",
    "ShipProfile",
    "Waterway",
    "WidthField",
    "assess",
    "build_network",
    "bundled_map",
    "medial_axis",
    "plan",
    "plan_request",
    "spi",
]
__version__ = "0.1.0"
