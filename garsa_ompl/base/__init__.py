"""OMPL glue mirroring ``ompl.base``: validity, motion validation, objectives, corridor.

The OMPL classes load on first use (PEP 562), so that the OMPL-free parts of this stage (the
objective registry) import without the 'plan' extra.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .registry import (
    ObjectiveFactory,
    check_objective,
    objective_names,
    register_objective,
    unregister_objective,
)

if TYPE_CHECKING:
    from .corridor import CorridorValidityChecker as CorridorValidityChecker
    from .motion import ClearanceMotion as ClearanceMotion
    from .motion import ClearanceMotionValidator as ClearanceMotionValidator
    from .motion import CompositeMotionValidator as CompositeMotionValidator
    from .motion import MotionCheck as MotionCheck
    from .motion import ObstacleMotion as ObstacleMotion
    from .motion import TrafficMotion as TrafficMotion
    from .objectives import DynamicWidthObjective as DynamicWidthObjective
    from .objectives import PathCostObjective as PathCostObjective
    from .objectives import make_objective as make_objective
    from .validity import WidthValidityChecker as WidthValidityChecker
    from .validity import bounded as bounded
    from .validity import xy_reader as xy_reader

#: name -> the module (of this package) that defines it, loaded on first use
_LAZY = {
    "CorridorValidityChecker": "corridor",
    "DynamicWidthObjective": "objectives",
    "PathCostObjective": "objectives",
    "make_objective": "objectives",
    "ClearanceMotionValidator": "motion",
    "CompositeMotionValidator": "motion",
    "ClearanceMotion": "motion",
    "TrafficMotion": "motion",
    "ObstacleMotion": "motion",
    "MotionCheck": "motion",
    "WidthValidityChecker": "validity",
    "bounded": "validity",
    "xy_reader": "validity",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)


__all__ = [
    "ObjectiveFactory",
    "check_objective",
    "objective_names",
    "register_objective",
    "unregister_objective",
    *_LAZY,
]
