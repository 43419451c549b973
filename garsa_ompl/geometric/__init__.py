"""Planning, mirroring ``ompl.geometric``: :func:`plan` (the SPI-best route's corridor, any
OMPL planner, the route as fallback), the request and result it works on, polylines that pass
the motion checks, and the GARSA route as an OMPL planner (:class:`GarsaPlanner`)."""

from .garsa_planner import BestCosts, GarsaPlanner
from .plan import plan, plan_request
from .request import (
    KEEP_FRACTION,
    PLANNERS,
    REFUSED,
    PlanRequest,
    PlanResult,
    check_planner,
    plain_baseline,
    plain_resolution,
)
from .simplification import valid_simplification

__all__ = ["KEEP_FRACTION", "GarsaPlanner", "PLANNERS", "PlanRequest", "PlanResult", "REFUSED",
           "BestCosts", "check_planner", "plain_baseline", "plain_resolution", "plan",
           "plan_request", "valid_simplification"]
