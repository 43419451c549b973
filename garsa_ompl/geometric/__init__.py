"""Planning, mirroring ``ompl.geometric``: the GARSA planner and the full ``plan()``."""

from .garsa_planner import valid_simplification
from .plan import PLANNERS, PlanningError, PlanResult, plan

__all__ = ["PLANNERS", "PlanResult", "PlanningError", "plan", "valid_simplification"]
