"""OMPL glue mirroring ``ompl.base``: validity, motion validation, objectives, corridor."""

from .corridor import CorridorValidityChecker
from .objectives import (
    DynamicWidthObjective,
    ObjectiveFactory,
    PathCostObjective,
    make_objective,
    objective_names,
    register_objective,
    unregister_objective,
)
from .validity import ClearanceMotionValidator, WidthValidityChecker, bounded, xy_reader

__all__ = [
    "ClearanceMotionValidator",
    "CorridorValidityChecker",
    "DynamicWidthObjective",
    "ObjectiveFactory",
    "PathCostObjective",
    "WidthValidityChecker",
    "bounded",
    "make_objective",
    "objective_names",
    "register_objective",
    "unregister_objective",
    "xy_reader",
]
