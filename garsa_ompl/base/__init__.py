"""OMPL glue mirroring ``ompl.base``: validity, motion validation, objectives, corridor."""

from .. import kernels
from .corridor import CorridorValidityChecker
from .objectives import DynamicWidthObjective
from .validity import ClearanceMotionValidator, WidthValidityChecker, bounded, xy_reader

__all__ = [
    "ClearanceMotionValidator",
    "CorridorValidityChecker",
    "DynamicWidthObjective",
    "WidthValidityChecker",
    "bounded",
    "kernels",
    "xy_reader",
]
