"""OMPL glue mirroring ``ompl.base``: validity, motion validation, objectives, corridor."""

from .corridor import Corridor, CorridorValidityChecker
from .objectives import DynamicWidthObjective
from .validity import ClearanceMotionValidator, WidthValidityChecker, bounded, xy_reader

__all__ = [
    "ClearanceMotionValidator",
    "Corridor",
    "CorridorValidityChecker",
    "DynamicWidthObjective",
    "WidthValidityChecker",
    "bounded",
    "xy_reader",
]
