"""Planning, mirroring ``ompl.geometric``: :func:`plan` (the SPI-best route's corridor, any
OMPL planner, the route as fallback), :class:`PlanningSetup` (the public OMPL set-up of one
problem, a state space passed in), the request and result a plan works on, polylines that
pass the motion checks, and the GARSA route as an OMPL planner (:class:`GarsaPlanner`).

The request and result are plain data: ``from garsa_ompl.geometric import PlanRequest`` (or
``geometric.request``) works without OMPL; the names that need it load on first use.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .request import PLANNERS, REFUSED, UNIT, PlanRequest, PlanResult, check_planner

if TYPE_CHECKING:
    from .garsa_planner import BestCosts as BestCosts
    from .garsa_planner import GarsaPlanner as GarsaPlanner
    from .pipeline import plan as plan
    from .pipeline import plan_request as plan_request
    from .setup import PlanningSetup as PlanningSetup
    from .setup import state_space as state_space
    from .simplification import valid_simplification as valid_simplification

#: name -> the module (of this package) that defines it, loaded on first use (OMPL)
_LAZY = {
    "BestCosts": "garsa_planner",
    "GarsaPlanner": "garsa_planner",
    "plan": "pipeline",
    "plan_request": "pipeline",
    "PlanningSetup": "setup",
    "state_space": "setup",
    "valid_simplification": "simplification",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)


__all__ = ["PLANNERS", "PlanRequest", "PlanResult", "REFUSED", "UNIT", "check_planner",
           *_LAZY]
