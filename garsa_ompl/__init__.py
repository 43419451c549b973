"""garsa_ompl: safety-first ship route planning in restricted waters.

Pipeline, in the order data flows: :func:`read_map` (GeoJSON, GIS files, S-57 charts) ->
:class:`Waterway` (water polygons, local metres) -> :func:`medial_axis` (exact DWC) ->
:func:`build_network` (junctions, pathways with W(s)) -> :func:`assess` (candidate routes ranked
by :func:`spi`) -> :class:`WidthField` and :func:`plan` (OMPL in the corridor of the best route)
-> :mod:`garsa_ompl.trajectory` -> :mod:`garsa_ompl.encounter` (own ship among moving
:class:`Target` ships: ``garsa_ompl.encounter.encounter`` returns an :class:`Encounter`).

``plan``, ``plan_request``, ``PlanningSetup`` and ``GarsaPlanner`` need the 'plan' extra
(OMPL): they are imported on first use, so the names in ``__all__`` (and ``from garsa_ompl
import *``) work without OMPL; ``PlanRequest`` and ``PlanResult`` are plain data.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .encounter.record import EncounterSettings
from .encounter.targets import Target
from .encounter.verdict import Encounter
from .errors import (
    GarsaError,
    GeometryError,
    MapError,
    NoRouteError,
    OutputError,
    ParameterError,
    PlanningError,
    PointError,
    ResourceError,
    TrajectoryError,
)
from .field.width_field import WidthField
from .geometric.request import PlanRequest, PlanResult
from .io.bundled import bundled_map
from .io.readers import read_geojson, read_map
from .network.graph import Pathway, RouteNetwork, build_network
from .network.routes import Assessment, Route, assess
from .network.spi import spi
from .ship import ShipProfile
from .water.waterway import BoundaryFeatures, Waterway
from .width.medial_axis import MedialAxis, medial_axis

if TYPE_CHECKING:  # re-exported, loaded on first use (see __getattr__)
    from .geometric import GarsaPlanner as GarsaPlanner
    from .geometric import PlanningSetup as PlanningSetup
    from .geometric import plan as plan
    from .geometric import plan_request as plan_request

#: Names that need OMPL, loaded on first use.
_WITH_OMPL = ("GarsaPlanner", "PlanningSetup", "plan", "plan_request")


def __getattr__(name: str) -> Any:
    if name in _WITH_OMPL:
        from . import geometric

        return getattr(geometric, name)
    raise AttributeError(f"module 'garsa_ompl' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*__all__, *_WITH_OMPL])


__all__ = [
    "Assessment",
    "BoundaryFeatures",
    "Encounter",
    "EncounterSettings",
    "GarsaError",
    "GeometryError",
    "MapError",
    "MedialAxis",
    "NoRouteError",
    "OutputError",
    "ParameterError",
    "Pathway",
    "PlanRequest",
    "PlanResult",
    "PlanningError",
    "PointError",
    "ResourceError",
    "Route",
    "RouteNetwork",
    "ShipProfile",
    "Target",
    "TrajectoryError",
    "Waterway",
    "WidthField",
    "assess",
    "build_network",
    "bundled_map",
    "medial_axis",
    "read_geojson",
    "read_map",
    "spi",
]
__version__ = "0.1.0"
