"""``WidthValidityChecker`` and an exact-to-the-field ``ClearanceMotionValidator``.

A state is valid where the ship's reference point is in water with clearance at least
``min_clearance`` (m). The field's interpolated clearance is within ``field.error_m`` of the
exact one, so the checker requires ``min_clearance + field.error_m`` of the field: a valid state
is valid against the polygon itself.

Motions are checked by sphere tracing on the field: where the field exceeds the threshold by
``m``, the next ``m / K`` metres cannot cross it (``K`` bounds the slope of the interpolated
field), so the validator steps by that much, never less than ``min_step``. No returned path can
cut a corner between two checked states, unlike OMPL's fixed-resolution discrete checks.
Works on RealVector(2) and SE2 (straight motions) and Dubins and Reeds-Shepp spaces, whose
curves the compiled kernels compute in closed form once per motion and walk along
(:mod:`garsa_ompl.base.spaces`). ``checkMotion(s1, s2, last_valid)`` also reports how far a
motion is valid: OMPL's ``(state, fraction)`` pair is filled with the last valid point. Given
the waterway's traffic rules, the validator also refuses motions against a traffic lane or
along a separation zone (exactly, on the areas' polygons; :mod:`garsa_ompl.water.traffic`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from ompl import base as ob

from ..errors import ParameterError
from ..field import kernels
from ..field.width_field import WidthField
from ..water.traffic import TRAFFIC_CHORD_M, TrafficRules
from .spaces import Motions, pose_of, set_pose

#: Upper bound on the slope of the bilinearly interpolated clearance (1-Lipschitz data,
#: node error <= res / 4): sqrt(2) * 1.5.
FIELD_SLOPE = 2.2


def xy_reader(space: Any) -> Callable[[Any], tuple[float, float]]:
    """How to read (x, y) in metres from a state of ``space``."""
    if isinstance(space, ob.RealVectorStateSpace):
        if space.getDimension() < 2:
            raise ParameterError("a RealVector space needs at least 2 dimensions (x, y)")
        return lambda s: (s[0], s[1])
    if isinstance(space, ob.SE2StateSpace):
        return lambda s: (s.getX(), s.getY())
    raise ParameterError(f"unsupported state space {type(space).__name__}: use RealVector(2), "
                         "SE2, Dubins or Reeds-Shepp")


def bounded(space: Any, field: WidthField, unit: float = 1.0) -> Any:
    """Give a state space (RealVector(2), SE2, Dubins, Reeds-Shepp) the field's x/y bounds,
    in units of ``unit`` metres."""
    bounds = ob.RealVectorBounds(2)
    x0, y0, x1, y1 = (v / unit for v in field.bounds)
    bounds.setLow(0, x0)
    bounds.setHigh(0, x1)
    bounds.setLow(1, y0)
    bounds.setHigh(1, y1)
    space.setBounds(bounds)
    return space


class WidthValidityChecker(ob.StateValidityChecker):
    """Valid where the field's clearance is at least ``min_clearance`` (m), conservatively.

    ``unit`` is the length of one state coordinate in metres (default 1; 1000 for states in
    km); clearances and margins are metres whatever the unit.
    """

    def __init__(self, si: Any, field: WidthField, min_clearance: float,
                 unit: float = 1.0) -> None:
        super().__init__(si)
        if not (isinstance(unit, (int, float)) and unit > 0 and math.isfinite(unit)):
            raise ParameterError(f"unit must be a positive number of metres, got {unit!r}")
        self.unit = float(unit)
        if not (isinstance(min_clearance, (int, float)) and min_clearance >= 0
                and math.isfinite(min_clearance)):
            raise ParameterError(f"min_clearance must be a number >= 0 m, got {min_clearance!r}")
        kernels.warm_up()
        self.field = field
        self.min_clearance = float(min_clearance)
        self.threshold = self.min_clearance + field.error_m
        self._xy = xy_reader(si.getStateSpace())
        self._straight = isinstance(si.getStateSpace(), ob.RealVectorStateSpace)
        self._set_margin(field.cached(("margin", self.threshold),
                                      lambda: field.clearance_tiles - self.threshold))

    def _set_margin(self, tiles: np.ndarray) -> None:
        """The precomputed margin tiles (m above the threshold; < 0 invalid) all checks use."""
        self.margin_tiles = tiles
        self.margin_table = self.field.cached(
            ("margin table", id(tiles), self.unit),
            lambda: self.field.table(tiles / self.unit, unit=self.unit))
        table, at = self.margin_table, kernels.fast.margin_at
        if type(self).isValid is WidthValidityChecker.isValid:
            # OMPL finds the instance's attribute before the class's: the same check as
            # isValid below, without its attribute look-ups
            if self._straight:
                self.isValid = lambda s: at(table, s[0], s[1]) >= 0.0  # type: ignore[method-assign,assignment]

    def isValid(self, state: Any) -> bool:  # noqa: N802 (OMPL's name)
        x, y = self._xy(state)
        return bool(kernels.fast.margin_at(self.margin_table, x, y) >= 0.0)

    def clearance(self, state: Any) -> float:
        """Distance (m, conservative) from the state to the nearest invalid state."""
        x, y = self._xy(state)
        return float(kernels.fast.margin_at(self.margin_table, x, y)) * self.unit

    def margin_at(self, x: float, y: float) -> float:
        """Margin (m) above the validity threshold at local point (x, y) m; < 0 invalid."""
        u = self.unit
        return float(kernels.fast.margin_at(self.margin_table, x / u, y / u)) * u


class ClearanceMotionValidator(ob.MotionValidator):
    """Checks a motion by stepping along it by the clearance margin (sphere tracing)."""

    def __init__(self, si: Any, checker: WidthValidityChecker,
                 min_step: float | None = None, max_step: float = math.inf,
                 traffic: TrafficRules | None = None) -> None:
        """``traffic``: the waterway's traffic rules (lanes one-way, separation zones
        crossed at right angles; :mod:`garsa_ompl.water.traffic`), checked on every motion that
        comes near their areas."""
        super().__init__(si)
        kernels.warm_up()
        self.checker = checker
        self.traffic = traffic if traffic else None
        self.min_step = float(min_step if min_step is not None else checker.field.res / 8)
        unit = checker.unit
        self.max_step = float(max_step)
        space = si.getStateSpace()
        self._space = space
        self._straight = isinstance(space, ob.RealVectorStateSpace)
        self.motions = Motions.of(space)
        self._xy = xy_reader(space)
        # the checker's margin tiles as they are now, with this validator's steps
        self._table = checker.field.cached(
            ("trace table", id(checker.margin_tiles), unit, self.min_step, self.max_step),
            lambda: checker.field.table(checker.margin_tiles / unit,
                                        (self.min_step / unit, self.max_step / unit,
                                         FIELD_SLOPE), unit=unit))
        if type(self).checkMotion is ClearanceMotionValidator.checkMotion:
            # OMPL finds the instance's attribute before the class's: the same check as
            # checkMotion below without its attribute look-ups. Subclasses keep theirs.
            if self._straight:
                self.checkMotion = _straight_check(  # type: ignore[method-assign]
                    self._table, space, self.traffic, unit)
            elif self.motions.curved and self.traffic is None:
                self.checkMotion = _curve_check(  # type: ignore[method-assign]
                    self._table, self.motions)

    def release(self) -> None:
        """Nothing to drop any more (curved motions need no scratch state); kept for the
        callers that release every OMPL helper before its space goes."""

    def checkMotion(self, s1: Any, s2: Any, *last_valid: Any) -> bool:  # noqa: N802
        if last_valid:
            return self._check_with_last_valid(s1, s2, last_valid[0])
        x1, y1 = self._xy(s1)
        x2, y2 = self._xy(s2)
        if self._straight:
            u = self.checker.unit
            return bool(kernels.fast.trace_straight(self._table, x1, y1, x2, y2)) and (
                self.traffic is None or self.traffic.allows(x1 * u, y1 * u, x2 * u, y2 * u))
        if not (kernels.fast.margin_at(self._table, x2, y2) >= 0.0):
            return False
        return self._curve_fraction(s1, s2) >= 1.0

    def _check_with_last_valid(self, s1: Any, s2: Any, out: Any) -> bool:
        """The ``(s1, s2, lastValid)`` overload: fills ``out`` (a ``(state, fraction)`` pair)
        with the last valid point of the motion and its fraction when it is invalid."""
        if self._straight:
            x1, y1 = self._xy(s1)
            x2, y2 = self._xy(s2)
            frac = float(kernels.fast.trace_fraction(self._table, x1, y1, x2, y2))
            if self.traffic is not None:
                u = self.checker.unit
                frac = min(frac, self.traffic.entry_fraction(x1 * u, y1 * u, x2 * u, y2 * u))
        else:
            frac = self._curve_fraction(s1, s2)
        if frac >= 1.0:
            return True
        _fill_last_valid(self._space, s1, s2, frac, out, self.motions)
        return False

    def _curve_fraction(self, s1: Any, s2: Any) -> float:
        """Along the motion (a straight SE2 segment or the space's curve): the same steps
        as ``trace_fraction`` (and, near traffic areas, the traffic rules on chords of
        ``TRAFFIC_CHORD_M`` between points of the same curve)."""
        p1, p2 = pose_of(s1), pose_of(s2)
        m = self.motions
        if m.kind is None:
            frac = float(kernels.fast.trace_fraction(self._table, p1[0], p1[1], p2[0], p2[1]))
        else:
            frac = float(kernels.fast.trace_curve(self._table, m.kind, m.rho, *p1, *p2))
        if self.traffic is None or frac <= 0.0:
            return frac
        return min(frac, self._curve_traffic_fraction(p1, p2))

    def _curve_traffic_fraction(self, p1: tuple[float, float, float],
                                p2: tuple[float, float, float]) -> float:
        """The fraction of a motion between poses ``p1`` and ``p2`` before its first chord
        that breaks a traffic rule (1.0: none does)."""
        assert self.traffic is not None
        u = self.checker.unit
        length = self.motions.length(p1, p2)
        if not self.traffic.near(p1[0] * u, p1[1] * u, p2[0] * u, p2[1] * u, pad=length * u):
            return 1.0
        n = max(1, math.ceil(length * u / TRAFFIC_CHORD_M))
        px, py = p1[0], p1[1]
        for i in range(1, n + 1):
            x, y, _ = self.motions.pose(p1, p2, i / n)
            if not self.traffic.allows(px * u, py * u, x * u, y * u):
                return (i - 1) / n
            px, py = x, y
        return 1.0


def _fill_last_valid(space: Any, s1: Any, s2: Any, frac: float, out: Any,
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


def _straight_check(table: Any, space: Any, traffic: TrafficRules | None = None,
                    unit: float = 1.0) -> Any:
    """``checkMotion`` for RealVector states over ``table``, closed over its data (and the
    traffic rules, states in units of ``unit`` metres)."""
    trace = kernels.fast.trace_straight
    fraction = kernels.fast.trace_fraction
    if traffic is not None:
        allows, entry, u = traffic.allows, traffic.entry_fraction, unit

        def check_motion_traffic(s1: Any, s2: Any, *last_valid: Any) -> bool:
            x1, y1, x2, y2 = s1[0], s1[1], s2[0], s2[1]
            if last_valid:
                frac = min(fraction(table, x1, y1, x2, y2),
                           entry(x1 * u, y1 * u, x2 * u, y2 * u))
                if frac >= 1.0:
                    return True
                _fill_last_valid(space, s1, s2, frac, last_valid[0])
                return False
            return trace(table, x1, y1, x2, y2) and allows(x1 * u, y1 * u, x2 * u, y2 * u)

        return check_motion_traffic

    def check_motion(s1: Any, s2: Any, *last_valid: Any) -> bool:
        if last_valid:
            frac = fraction(table, s1[0], s1[1], s2[0], s2[1])
            if frac >= 1.0:
                return True
            _fill_last_valid(space, s1, s2, frac, last_valid[0])
            return False
        return trace(table, s1[0], s1[1], s2[0], s2[1])

    return check_motion


def _curve_check(table: Any, motions: Motions) -> Any:
    """``checkMotion`` for Dubins or Reeds-Shepp states over ``table``, closed over its
    data: the end first, then sphere tracing along the curve in the kernel."""
    trace, at = kernels.fast.trace_curve, kernels.fast.margin_at
    kind, rho = motions.kind, motions.rho

    def check_motion(s1: Any, s2: Any, *last_valid: Any) -> bool:
        x1, y1, h1 = s1.getX(), s1.getY(), s1.getYaw()
        x2, y2, h2 = s2.getX(), s2.getY(), s2.getYaw()
        if last_valid:
            frac = trace(table, kind, rho, x1, y1, h1, x2, y2, h2)
            if frac >= 1.0:
                return True
            _fill_last_valid(None, s1, s2, frac, last_valid[0], motions)
            return False
        if not (at(table, x2, y2) >= 0.0):
            return False
        return trace(table, kind, rho, x1, y1, h1, x2, y2, h2) >= 1.0

    return check_motion
