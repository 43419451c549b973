"""Planning, mirroring ``ompl.geometric``: the GARSA planner and the full ``plan()``."""

from .garsa_planner import GarsaPlanner, valid_simplification
from .plan import PLANNERS, PlanningError, PlanResult, plan

__all__ = ["GarsaPlanner", "PLANNERS", "PlanResult", "PlanningError", "plan",
           "valid_simplification"]
