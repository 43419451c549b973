"""Own ship among things that move: the loop plan -> time -> check -> replan over
:mod:`garsa_ompl.geometric` and :mod:`garsa_ompl.trajectory`. OMPL-free but for the one
replanning call (:mod:`~garsa_ompl.encounter.replan`)."""

from .loop import Conflict, TimedPlan, conflicts, plan_in_time

__all__ = ["Conflict", "TimedPlan", "conflicts", "plan_in_time"]
