"""Planning, mirroring ``ompl.geometric``: the GARSA planner and the full ``plan()``."""

from .garsa_planner import GarsaPlanner, valid_simplification
from .plan import PLANNERS, PlanningError, PlanRequest, PlanResult, plan, plan_request

__all__ = ["GarsaPlanner", "PLANNERS", "PlanRequest", "PlanResult", "PlanningError", "plan",
           "plan_request", "valid_simplification"]
