"""The OMPL set-up of one planning problem on a width field, in one public class.

:class:`PlanningSetup` is this library's analogue of OMPL's ``SimpleSetup``: given a state
space (RealVector(2), SE2, Dubins or Reeds-Shepp, in units of ``unit`` metres; see
:func:`state_space`) and a :class:`~garsa_ompl.field.WidthField`, it bounds the space to the
field (or a window), and makes the space information, the validity checker (the corridor's
where the field has one), the composite motion validator (the shore's clearance, the traffic
rules, obstacles in time) and, on request, the objective and the start and goal::

    space = state_space()                                   # RealVector(2), km
    with PlanningSetup(space, field, required=20.0, traffic=rules) as setup:
        setup.set_objective("dwc", xi=70.0)
        pdef = setup.problem((x0, y0), (x1, y1))            # local metres
        planner = og.RRTstar(setup.si)
        planner.setProblemDefinition(pdef)
        planner.setup()
        planner.solve(2.0)

:func:`~garsa_ompl.geometric.pipeline.plan` does exactly this (in legs), and so do the tests and
benchmarks; ``release()`` (or leaving the ``with``) drops the Python-side helpers before the
space goes, so nanobind reports no leaked instances at exit.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from typing import Any

from ompl import base as ob
from ompl import util as ou

from ..base.corridor import CorridorValidityChecker
from ..base.motion import ClearanceMotionValidator
from ..base.objectives import PathCostObjective, make_objective
from ..base.registry import DEFAULT_LENGTH_WEIGHT
from ..base.spaces import set_pose
from ..base.validity import Clock, WidthValidityChecker
from ..errors import ParameterError
from ..field.obstacles import Obstacles
from ..field.width_field import WidthField
from ..ship import DEFAULT_XI_M, ShipProfile
from ..water.traffic import TrafficRules
from .request import UNIT


def state_space(ship: ShipProfile | None = None, headings: bool = False,
                reverse: bool = False, unit: float = UNIT) -> Any:
    """A state space for a plan, in units of ``unit`` metres: RealVector(2) (positions), or
    with ``headings`` a Dubins space of the ship's turning radius ``v_max / r_max`` (m), or
    with ``reverse`` too a Reeds-Shepp one (astern allowed)."""
    if not headings:
        if reverse:
            raise ParameterError("reverse (Reeds-Shepp curves) needs headings")
        return ob.RealVectorStateSpace(2)
    ship = ship or ShipProfile()
    radius = ship.v_max / ship.r_max / unit
    return ob.ReedsSheppStateSpace(radius) if reverse else ob.DubinsStateSpace(radius)


Box = tuple[float, float, float, float]


class PlanningSetup:
    """One planning problem's OMPL objects over ``field`` (see the module doc).

    Parameters
    ----------
    space : an OMPL state space (its x/y bounds are set here: the field's, or ``window``).
    field : the width field (local m).
    required : the clearance (m) every state and motion keeps from the shore.
    corridor : keep states inside the field's corridor (the field must have one).
    traffic : the waterway's traffic rules (COLREG Rule 10), or None.
    obstacles : obstacles in time (:mod:`garsa_ompl.field.obstacles`), kept ``obstacle_need``
        m from (default ``required``), at the states' times where ``clock`` reads them.
    window : (xmin, ymin, xmax, ymax) m bounding the states, instead of the field's bounds.
    unit : metres per state coordinate (1000: km, as ``plan()`` uses).
    """

    def __init__(self, space: Any, field: WidthField, required: float, *,
                 corridor: bool = False, traffic: TrafficRules | None = None,
                 obstacles: Obstacles | None = None, obstacle_need: float | None = None,
                 clock: Clock | None = None, window: Box | None = None,
                 unit: float = UNIT) -> None:
        if not isinstance(field, WidthField):
            raise ParameterError(f"field must be a WidthField, got {type(field).__name__}")
        if not (math.isfinite(unit) and unit > 0):
            raise ParameterError(f"unit must be a positive number of metres, got {unit!r}")
        self.unit = float(unit)
        self.field = field
        self.space = space
        bounds = ob.RealVectorBounds(2)
        x0, y0, x1, y1 = window if window is not None else field.bounds
        for axis, (lo, hi) in enumerate(((x0, x1), (y0, y1))):
            bounds.setLow(axis, lo / self.unit)
            bounds.setHigh(axis, hi / self.unit)
        space.setBounds(bounds)
        self.si = ob.SpaceInformation(space)
        obstacles = Obstacles.of(obstacles)
        kind = CorridorValidityChecker if corridor else WidthValidityChecker
        self.checker: WidthValidityChecker = kind(
            self.si, field, required, unit=self.unit, obstacles=obstacles,
            obstacle_need=obstacle_need, clock=clock)
        self.si.setStateValidityChecker(self.checker)
        self.validator = ClearanceMotionValidator(
            self.si, self.checker, traffic=traffic, obstacles=obstacles,
            obstacle_need=obstacle_need, clock=clock)
        self.si.setMotionValidator(self.validator)
        self.si.setup()
        self.objective: Any = None

    def set_objective(self, name: str = "dwc", xi: float = DEFAULT_XI_M,
                      length_weight: float = DEFAULT_LENGTH_WEIGHT, **extra: Any) -> Any:
        """Make the registered objective ``name`` (``base.objective_names()``) on this
        problem and keep it (``xi`` m, ``length_weight`` per m; ``extra`` goes to its
        factory: ``discount``, ``clearance``)."""
        self.objective = make_objective(name, self.si, self.field, xi=xi,
                                        length_weight=length_weight, unit=self.unit, **extra)
        return self.objective

    def problem(self, start: Any, goal: Any,
                start_yaw: float | None = None, goal_yaw: float | None = None,
                threshold: float = 1e-9) -> Any:
        """A problem definition from ``start`` to ``goal`` ((x, y) local m; with headings, yaws in
        rad counter-clockwise from +x) with this set-up's objective, where one is set."""
        u, space = self.unit, self.space
        s_state, g_state = space.allocState(), space.allocState()
        if (start_yaw is None) != (goal_yaw is None):
            raise ParameterError("give both headings or neither")
        if start_yaw is None:
            s_state[0], s_state[1] = float(start[0]) / u, float(start[1]) / u
            g_state[0], g_state[1] = float(goal[0]) / u, float(goal[1]) / u
        else:
            assert goal_yaw is not None
            set_pose(s_state, float(start[0]) / u, float(start[1]) / u, start_yaw)
            set_pose(g_state, float(goal[0]) / u, float(goal[1]) / u, goal_yaw)
        pdef = ob.ProblemDefinition(self.si)
        pdef.setStartAndGoalStates(s_state, g_state, threshold)  # copies them
        if self.objective is not None:
            pdef.setOptimizationObjective(self.objective)
        return pdef

    def margin_at(self, x: float, y: float) -> float:
        """Margin (m) above the validity threshold at local point (x, y); < 0 invalid."""
        return self.checker.margin_at(x, y)

    def release(self) -> None:
        """Drop the Python-side helpers (the objective's scratch state first) so that they
        die before the space; the set-up is unusable afterwards."""
        if isinstance(self.objective, PathCostObjective):
            self.objective.release()
        self.validator.release()
        self.objective = None

    def __enter__(self) -> PlanningSetup:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.release()


@contextlib.contextmanager
def ompl_log_level(level: Any = None) -> Iterator[None]:
    """OMPL's (process-wide) log level set for the duration (default: none at all), then
    restored."""
    previous = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE if level is None else level)
    try:
        yield
    finally:
        ou.setLogLevel(previous)
