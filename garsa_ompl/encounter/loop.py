"""Plan, time, check, replan: the loop that lets time reach the plan.

A path alone says where the ship goes, not when; obstacles in time (other ships along their
tracks, a dredger that moves along its work) are met at a *time*. :func:`plan_in_time` plans
the path (:mod:`garsa_ompl.geometric`), times it with the jerk-limited ruckig profile
(:mod:`garsa_ompl.trajectory`), checks every trajectory sample against the obstacles *at its
own time*, and where the ship would come closer than its need to one, plans again with that
obstacle in the plan's checks (there the plan keeps clear of it at every time it exists:
conservative), until the timed trajectory is clear or the rounds run out. Obstacles that never
meet the ship as it sails stay out of the plan, so they cost no detour.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, PlanningError
from ..field.obstacles import Obstacle, Obstacles
from ..geometric.request import PlanRequest, PlanResult
from ..network.graph import RouteNetwork
from ..trajectory.follow import follow_path
from ..trajectory.ruckig_profile import TimedTrajectory
from ..validate import is_int
from .replan import replan

#: Rounds of plan -> time -> check at most.
MAX_ROUNDS = 4


@dataclass(frozen=True)
class Conflict:
    """Where the timed trajectory first comes closer than the need to an obstacle: at time
    ``t`` (s) at ``xy`` (local m), ``distance`` (m) from ``obstacle``."""

    obstacle: Obstacle
    t: float
    xy: tuple[float, float]
    distance: float


@dataclass(frozen=True)
class TimedPlan:
    """A plan and its trajectory that keeps clear of the obstacles in time, with the obstacles
    the plan had to take into its checks and how many rounds it took."""

    plan: PlanResult
    trajectory: TimedTrajectory
    avoided: tuple[Obstacle, ...]
    rounds: int


def conflicts(trajectory: TimedTrajectory, obstacles: Obstacles, need: float
              ) -> list[Conflict]:
    """Each obstacle's first sample (in time) where the trajectory comes closer than
    ``need`` (m) to it at that sample's time, earliest first."""
    out = []
    t = trajectory.t
    for ob in obstacles:
        d = np.asarray(ob.distance(trajectory.x, trajectory.y, t), float)
        bad = np.flatnonzero(d < need)
        if len(bad):
            k = int(bad[0])
            out.append(Conflict(ob, float(t[k]), (float(trajectory.x[k]),
                                                  float(trajectory.y[k])), float(d[k])))
    return sorted(out, key=lambda c: c.t)


def plan_in_time(network: RouteNetwork, request: PlanRequest,
                 obstacles: Obstacles | list[Obstacle] | None = None, dt: float = 1.0,
                 max_rounds: int = MAX_ROUNDS) -> TimedPlan:
    """Plan ``request``, time it every ``dt`` s, and replan with the obstacles the timed
    ship would meet (closer than its ``min_clearance``, m) until none is met; a PlanningError
    naming the obstacle, the time and the place where ``max_rounds`` rounds do not clear it."""
    if not isinstance(request, PlanRequest):
        raise ParameterError(f"request must be a PlanRequest, got {type(request).__name__}")
    if not (is_int(max_rounds) and max_rounds >= 1):
        raise ParameterError(f"max_rounds must be a positive integer, got {max_rounds!r}")
    if not (math.isfinite(dt) and dt > 0):
        raise ParameterError(f"dt must be a positive number of seconds, got {dt!r}")
    pending = Obstacles.of(obstacles)
    taken = list(Obstacles.of(request.obstacles))
    need = request.ship.min_clearance
    for rounds in range(1, int(max_rounds) + 1):
        with_taken = dataclasses.replace(request, obstacles=Obstacles(tuple(taken)) or None)
        res = replan(network, with_taken)
        _, traj = follow_path(network, res.xy, request.ship, xi=request.xi, dt=dt)
        met = conflicts(traj, pending, need)
        if not met:
            return TimedPlan(res, traj, tuple(taken), rounds)
        first = met[0]
        if rounds == max_rounds:
            break
        taken.append(first.obstacle)
        pending = Obstacles(tuple(o for o in pending if o is not first.obstacle))
    w = network.waterway.where(first.xy)
    raise PlanningError(f"after {max_rounds} rounds the ship still meets {first.obstacle.name} "
                        f"at t = {first.t:.0f} s at {w} ({first.distance:.1f} m, it keeps "
                        f"{need:g} m)")
