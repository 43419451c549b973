"""OMPL glue mirroring ``ompl.base``: validity, motion validation, objectives, corridor."""

from ..field import kernels
from .corridor import CorridorValidityChecker
from .objectives import OBJECTIVES, DynamicWidthObjective, make_objective
from .validity import ClearanceMotionValidator, WidthValidityChecker, bounded, xy_reader

__all__ = [
    "ClearanceMotionValidator",
    "CorridorValidityChecker",
    "DynamicWidthObjective",
    "OBJECTIVES",
    "WidthValidityChecker",
    "bounded",
    "kernels",
    "make_objective",
    "xy_reader",
]
