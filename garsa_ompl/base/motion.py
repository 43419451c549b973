"""Motion checks that compose: each rule a motion must keep is one :class:`MotionCheck`, and one
OMPL ``MotionValidator``, :class:`CompositeMotionValidator`, asks them all.

* :class:`ClearanceMotion` — the shore: sphere tracing on the checker's margin field. Where the
  field exceeds the threshold by ``m``, the next ``m / K`` metres cannot cross it (``K`` bounds
  the slope of the interpolated field), so the check steps by that much, never less than
  ``min_step``. No accepted motion can cut a corner between two checked states, unlike OMPL's
  fixed-resolution discrete checks. Straight motions and Dubins / Reeds-Shepp curves run in the
  compiled kernels (:mod:`garsa_ompl.field.kernels`), the curves in closed form.
* :class:`TrafficMotion` — COLREG Rule 10: no motion against a traffic lane or along a
  separation zone (exactly, on the areas' polygons; :mod:`garsa_ompl.water.traffic`).
* :class:`ObstacleMotion` — obstacles in time (:mod:`garsa_ompl.field.obstacles`): sphere
  tracing on their distance, at the motion's own times where the states carry a clock, against
  every time they exist where they do not.

Every check answers ``check(s1, s2)`` (the whole motion is valid) and ``fraction(s1, s2)``
(how far it is valid, 1.0 for all of it); the composite's ``checkMotion(s1, s2, lastValid)``
fills OMPL's ``(state, fraction)`` pair with the least fraction. With one check the composite
hands OMPL that check's compiled closure itself, so composition costs nothing on the hot path.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, Protocol, runtime_checkable

from ompl import base as ob

from ..errors import ParameterError
from ..field import kernels
from ..field.obstacles import Obstacles
from ..water.traffic import TRAFFIC_CHORD_M, TrafficRules
from .spaces import Motions, pose_of, set_pose
from .validity import WidthValidityChecker, xy_reader

#: Upper bound on the slope of the bilinearly interpolated clearance (1-Lipschitz data,
#: node error <= res / 4): sqrt(2) * 1.5.
FIELD_SLOPE = 2.2

Check = Callable[[Any, Any], bool]
Fraction = Callable[[Any, Any], float]


@runtime_checkable
class MotionCheck(Protocol):
    """One rule a motion between two states must keep."""

    def check(self, s1: Any, s2: Any) -> bool:
        """Whether the whole motion from ``s1`` to ``s2`` keeps the rule."""
        ...

    def fraction(self, s1: Any, s2: Any) -> float:
        """The fraction (0-1) of the motion before it first breaks the rule (1.0: never)."""
        ...


class ClearanceMotion:
    """The shore's clearance along a motion, by sphere tracing on ``checker``'s margin."""

    def __init__(self, space: Any, checker: WidthValidityChecker,
                 min_step: float | None = None, max_step: float = math.inf) -> None:
        kernels.warm_up()
        self.checker = checker
        unit = checker.unit
        self.min_step = float(min_step if min_step is not None else checker.field.res / 8)
        self.max_step = float(max_step)
        self.motions = Motions.of(space)
        self._straight = isinstance(space, ob.RealVectorStateSpace)
        # the checker's margin tiles as they are now, with this check's steps
        self.table = checker.field.cached(
            ("trace table", id(checker.margin_tiles), unit, self.min_step, self.max_step),
            lambda: checker.field.table(checker.margin_tiles / unit,
                                        (self.min_step / unit, self.max_step / unit,
                                         FIELD_SLOPE), unit=unit))
        table, m = self.table, self.motions
        at = kernels.fast.margin_at
        self.check: Check
        self.fraction: Fraction
        if self._straight:
            trace, frac = kernels.fast.trace_straight, kernels.fast.trace_fraction
            self.check = lambda s1, s2: bool(trace(table, s1[0], s1[1], s2[0], s2[1]))
            self.fraction = lambda s1, s2: float(frac(table, s1[0], s1[1], s2[0], s2[1]))
        elif m.kind is None:  # SE2: straight in (x, y)
            frac = kernels.fast.trace_fraction

            def fraction_se2(s1: Any, s2: Any) -> float:
                return float(frac(table, s1.getX(), s1.getY(), s2.getX(), s2.getY()))

            self.fraction = fraction_se2
            self.check = lambda s1, s2: (at(table, s2.getX(), s2.getY()) >= 0.0
                                         and fraction_se2(s1, s2) >= 1.0)
        else:
            curve, kind, rho = kernels.fast.trace_curve, m.kind, m.rho

            def fraction_curve(s1: Any, s2: Any) -> float:
                return float(curve(table, kind, rho, s1.getX(), s1.getY(), s1.getYaw(),
                                   s2.getX(), s2.getY(), s2.getYaw()))

            def check_curve(s1: Any, s2: Any) -> bool:
                if not (at(table, s2.getX(), s2.getY()) >= 0.0):
                    return False
                return fraction_curve(s1, s2) >= 1.0

            self.fraction, self.check = fraction_curve, check_curve


class TrafficMotion:
    """COLREG Rule 10 along a motion: straight motions exactly, curves on chords of
    ``TRAFFIC_CHORD_M`` between points of the same curve."""

    def __init__(self, space: Any, rules: TrafficRules, unit: float = 1.0) -> None:
        self.rules = rules
        self.unit = float(unit)
        self.motions = Motions.of(space)
        self._straight = isinstance(space, ob.RealVectorStateSpace)
        u = self.unit
        self.check: Check
        self.fraction: Fraction
        if self._straight:
            allows, entry = rules.allows, rules.entry_fraction
            self.check = lambda s1, s2: bool(allows(s1[0] * u, s1[1] * u, s2[0] * u,
                                                    s2[1] * u))
            self.fraction = lambda s1, s2: float(entry(s1[0] * u, s1[1] * u, s2[0] * u,
                                                       s2[1] * u))
        else:
            self.fraction = self._curve_fraction
            self.check = lambda s1, s2: self._curve_fraction(s1, s2) >= 1.0

    def _curve_fraction(self, s1: Any, s2: Any) -> float:
        p1, p2 = pose_of(s1), pose_of(s2)
        u, m = self.unit, self.motions
        length = m.length(p1, p2)
        if not self.rules.near(p1[0] * u, p1[1] * u, p2[0] * u, p2[1] * u, pad=length * u):
            return 1.0
        n = max(1, math.ceil(length * u / TRAFFIC_CHORD_M))
        px, py = p1[0], p1[1]
        for i in range(1, n + 1):
            x, y, _ = m.pose(p1, p2, i / n)
            if not self.rules.allows(px * u, py * u, x * u, y * u):
                return (i - 1) / n
            px, py = x, y
        return 1.0


#: A state's time (s), or None where the states carry no clock.
Clock = Callable[[Any], "float | None"]


class ObstacleMotion:
    """Obstacles (:class:`~garsa_ompl.field.obstacles.Obstacles`) along a motion: the ship's
    reference point keeps ``need`` m from each, checked by sphere tracing on their distance.

    ``clock`` reads a state's time (s); without it (None, or it returns None) every obstacle
    is checked against all the times it exists, which for a moving one is its whole sweep:
    conservative. With times, the obstacle's own motion is bounded by its ``speed_bound``, so
    a step of ``d / (1 + v_obstacle / v_motion)`` m cannot meet it (``d`` the distance left
    beyond ``need``); a motion is refused where that step would be under ``min_step`` m, so
    every accepted point keeps ``need`` m.
    """

    def __init__(self, space: Any, obstacles: Obstacles, need: float, unit: float = 1.0,
                 clock: Clock | None = None, min_step: float = 0.5) -> None:
        if not (math.isfinite(need) and need >= 0):
            raise ParameterError(f"obstacle clearance must be a number >= 0 m, got {need!r}")
        self.obstacles = Obstacles.of(obstacles)
        self.need = float(need)
        self.unit = float(unit)
        self.clock = clock
        self.min_step = float(min_step)
        self.motions = Motions.of(space)
        self._xy = xy_reader(space)
        self._pose = pose_of if self.motions.curved else None
        self._box = self.obstacles.bounds()

    def _far(self, x1: float, y1: float, x2: float, y2: float, length: float) -> bool:
        """Whether the whole motion lies further than ``need`` from every obstacle's box."""
        if self._box is None:
            return True
        bx0, by0, bx1, by1 = self._box
        pad = self.need + length
        return (max(x1, x2) + pad < bx0 or min(x1, x2) - pad > bx1
                or max(y1, y2) + pad < by0 or min(y1, y2) - pad > by1)

    def fraction(self, s1: Any, s2: Any) -> float:
        u = self.unit
        if self._pose is not None:
            p1, p2 = pose_of(s1), pose_of(s2)
            x1, y1, x2, y2 = p1[0] * u, p1[1] * u, p2[0] * u, p2[1] * u
            length = self.motions.length(p1, p2) * u
        else:
            (a, b), (c, d) = self._xy(s1), self._xy(s2)
            x1, y1, x2, y2 = a * u, b * u, c * u, d * u
            length = math.hypot(x2 - x1, y2 - y1)
        if self._far(x1, y1, x2, y2, length):
            return 1.0
        t1 = t2 = None
        if self.clock is not None:
            t1, t2 = self.clock(s1), self.clock(s2)
        slope = 1.0
        if t1 is not None and t2 is not None:
            if t2 < t1:
                return 0.0  # time does not run backwards
            v = length / max(t2 - t1, 1e-9)
            slope += self.obstacles.speed_bound / max(v, 1e-9)
        s = 0.0
        while True:
            f = min(s / length, 1.0) if length > 0 else 1.0
            if self._pose is not None:
                x, y, _ = self.motions.pose(pose_of(s1), pose_of(s2), f)
                x, y = x * u, y * u
            else:
                x, y = x1 + (x2 - x1) * f, y1 + (y2 - y1) * f
            t = None if t1 is None or t2 is None else t1 + (t2 - t1) * f
            room = float(self.obstacles.distance(x, y, t)) - self.need
            # a step of at least min_step must not reach the obstacle's need: conservative
            if room < slope * self.min_step:
                return max(0.0, f - self.min_step / max(length, 1e-9))
            if f >= 1.0:
                return 1.0
            s += room / slope

    def check(self, s1: Any, s2: Any) -> bool:
        return self.fraction(s1, s2) >= 1.0


class CompositeMotionValidator(ob.MotionValidator):
    """An OMPL motion validator that asks every one of ``checks`` (in order, the cheapest
    refusal first): a motion is valid when each check finds it so; ``lastValid`` gets the
    least fraction. ``motions`` is how the space's motions run (straight or its curves)."""

    def __init__(self, si: Any, checks: Sequence[MotionCheck]) -> None:
        super().__init__(si)
        checks = tuple(checks)
        if not checks:
            raise ParameterError("a motion validator needs at least one check")
        for c in checks:
            if not isinstance(c, MotionCheck):
                raise ParameterError(f"not a motion check: {type(c).__name__} (it needs "
                                     "check(s1, s2) and fraction(s1, s2))")
        self.checks = checks
        self._space = si.getStateSpace()
        self.motions = Motions.of(self._space)
        # OMPL finds the instance's attribute before the class's: one closure over the
        # checks' own, so the hot path makes no attribute look-ups
        if type(self).checkMotion is CompositeMotionValidator.checkMotion:
            self.checkMotion = _combined(  # type: ignore[method-assign]
                [c.check for c in checks], [c.fraction for c in checks], self._space,
                self.motions)

    def release(self) -> None:
        """Nothing to drop (no check holds scratch states); kept for the callers that release
        every OMPL helper before its space goes."""

    def fraction(self, s1: Any, s2: Any) -> float:
        """How far (0-1) the motion is valid under every check."""
        out = 1.0
        for c in self.checks:
            out = min(out, c.fraction(s1, s2))
            if out <= 0.0:
                break
        return out

    def checkMotion(self, s1: Any, s2: Any, *last_valid: Any) -> bool:  # noqa: N802
        if last_valid:
            frac = self.fraction(s1, s2)
            if frac >= 1.0:
                return True
            fill_last_valid(self._space, s1, s2, frac, last_valid[0], self.motions)
            return False
        return all(c.check(s1, s2) for c in self.checks)


def _combined(checks: list[Check], fractions: list[Fraction], space: Any,
              motions: Motions) -> Any:
    """``checkMotion`` over ``checks``: the first's own closure where there is one check."""
    if len(checks) == 1:
        check, fraction = checks[0], fractions[0]
    elif len(checks) == 2:
        a, b = checks
        fa, fb = fractions

        def check(s1: Any, s2: Any) -> bool:
            return a(s1, s2) and b(s1, s2)

        def fraction(s1: Any, s2: Any) -> float:
            f = fa(s1, s2)
            return f if f <= 0.0 else min(f, fb(s1, s2))
    else:
        def check(s1: Any, s2: Any) -> bool:
            return all(c(s1, s2) for c in checks)

        def fraction(s1: Any, s2: Any) -> float:
            out = 1.0
            for f in fractions:
                out = min(out, f(s1, s2))
                if out <= 0.0:
                    break
            return out

    def check_motion(s1: Any, s2: Any, *last_valid: Any) -> bool:
        if last_valid:
            frac = fraction(s1, s2)
            if frac >= 1.0:
                return True
            fill_last_valid(space, s1, s2, frac, last_valid[0], motions)
            return False
        return bool(check(s1, s2))

    return check_motion


class ClearanceMotionValidator(CompositeMotionValidator):
    """The usual validator of a plan: the shore's clearance (``checker``) and, given the
    waterway's traffic rules, COLREG Rule 10; ``obstacles`` (with ``obstacle_need`` m and a
    ``clock``) adds obstacles in time. The composite of :class:`ClearanceMotion`,
    :class:`TrafficMotion` and :class:`ObstacleMotion`."""

    def __init__(self, si: Any, checker: WidthValidityChecker,
                 min_step: float | None = None, max_step: float = math.inf,
                 traffic: TrafficRules | None = None,
                 obstacles: Obstacles | None = None, obstacle_need: float | None = None,
                 clock: Clock | None = None) -> None:
        space = si.getStateSpace()
        self.clearance = ClearanceMotion(space, checker, min_step, max_step)
        checks: list[MotionCheck] = [self.clearance]
        self.traffic = traffic if traffic else None
        if self.traffic is not None:
            checks.append(TrafficMotion(space, self.traffic, checker.unit))
        obstacles = Obstacles.of(obstacles)
        if obstacles:
            need = checker.min_clearance if obstacle_need is None else obstacle_need
            checks.append(ObstacleMotion(space, obstacles, need, checker.unit, clock))
        self.checker = checker
        super().__init__(si, checks)

    @property
    def table(self) -> Any:
        """The clearance check's kernel table (margin tiles with its steps)."""
        return self.clearance.table


def fill_last_valid(space: Any, s1: Any, s2: Any, frac: float, out: Any,
                    motions: Motions | None = None) -> None:
    """Write the state at ``frac`` of the motion into OMPL's ``lastValid`` pair (or a
    ``[state, fraction]`` list), where it has a state to fill: on a curved space the pose
    at ``frac`` of the curve the kernels checked."""
    state = None
    try:
        state = out[0]
    except (TypeError, IndexError):
        state = getattr(out, "first", None)
    if state is not None:
        if motions is not None and motions.curved:
            set_pose(state, *motions.pose(pose_of(s1), pose_of(s2), frac))
        else:
            space.interpolate(s1, s2, frac, state)
    try:
        out[1] = frac
    except (TypeError, IndexError):
        if hasattr(out, "second"):
            out.second = frac

