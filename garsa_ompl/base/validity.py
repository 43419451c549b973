"""``WidthValidityChecker`` and an exact-to-the-field ``ClearanceMotionValidator``.

A state is valid where the ship's reference point is in water with clearance at least
``min_clearance`` (m). The field's interpolated clearance is within ``field.error_m`` of the
exact one, so the checker requires ``min_clearance + field.error_m`` of the field: a valid state
is valid against the polygon itself.

Motions are checked by sphere tracing on the field: where the field exceeds the threshold by
``m``, the next ``m / K`` metres cannot cross it (``K`` bounds the slope of the interpolated
field), so the validator steps by that much, never less than ``min_step``. No returned path can
cut a corner between two checked states, unlike OMPL's fixed-resolution discrete checks.
Works on RealVector(2) (straight motions) and SE2, Dubins and Reeds-Shepp spaces (the space's
own interpolation, its curves).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from ompl import base as ob

from ..field import WidthField
from . import kernels

#: Upper bound on the slope of the bilinearly interpolated clearance (1-Lipschitz data,
#: node error <= res / 4): sqrt(2) * 1.5.
FIELD_SLOPE = 2.2


def xy_reader(space: Any) -> Callable[[Any], tuple[float, float]]:
    """How to read (x, y) in metres from a state of ``space``."""
    if isinstance(space, ob.RealVectorStateSpace):
        if space.getDimension() < 2:
            raise ValueError("a RealVector space needs at least 2 dimensions (x, y)")
        return lambda s: (s[0], s[1])
    if isinstance(space, ob.SE2StateSpace):
        return lambda s: (s.getX(), s.getY())
    raise ValueError(f"unsupported state space {type(space).__name__}: use RealVector(2), "
                     "SE2, Dubins or Reeds-Shepp")


def bounded(space: Any, field: WidthField) -> Any:
    """Give a state space (RealVector(2), SE2, Dubins, Reeds-Shepp) the field's x/y bounds."""
    bounds = ob.RealVectorBounds(2)
    x0, y0, x1, y1 = field.bounds
    bounds.setLow(0, x0)
    bounds.setHigh(0, x1)
    bounds.setLow(1, y0)
    bounds.setHigh(1, y1)
    space.setBounds(bounds)
    return space


class WidthValidityChecker(ob.StateValidityChecker):
    """Valid where the field's clearance is at least ``min_clearance`` (m), conservatively."""

    def __init__(self, si: Any, field: WidthField, min_clearance: float) -> None:
        super().__init__(si)
        if not (min_clearance >= 0 and math.isfinite(min_clearance)):
            raise ValueError(f"min_clearance must be >= 0 m, got {min_clearance}")
        self.field = field
        self.min_clearance = float(min_clearance)
        self.threshold = self.min_clearance + field.error_m
        self._xy = xy_reader(si.getStateSpace())
        self._set_margin(field.clearance_grid - self.threshold)

    def _set_margin(self, grid: np.ndarray) -> None:
        """The precomputed margin grid (m above the threshold; < 0 invalid) all checks use."""
        self.margin_grid = grid
        self._margin = grid.ravel().tolist()
        self._lookup = self.field._bilinear

    def isValid(self, state: Any) -> bool:  # noqa: N802 (OMPL's name)
        x, y = self._xy(state)
        return bool(self._lookup(self._margin, x, y) >= 0.0)

    def clearance(self, state: Any) -> float:
        """Distance (m, conservative) from the state to the nearest invalid state."""
        x, y = self._xy(state)
        return float(self._lookup(self._margin, x, y))

    def margin_at(self, x: float, y: float) -> float:
        """Margin (m) above the validity threshold at a point; < 0 is invalid."""
        return self._lookup(self._margin, x, y)


class ClearanceMotionValidator(ob.MotionValidator):
    """Checks a motion by stepping along it by the clearance margin (sphere tracing)."""

    def __init__(self, si: Any, checker: WidthValidityChecker,
                 min_step: float | None = None, max_step: float = math.inf) -> None:
        super().__init__(si)
        self.checker = checker
        self.min_step = float(min_step if min_step is not None else checker.field.res / 8)
        self.max_step = float(max_step)
        space = si.getStateSpace()
        self._space = space
        self._straight = isinstance(space, ob.RealVectorStateSpace)
        # reused for curved motions (no allocation per call); freed by release()
        self._scratch = None if self._straight else space.allocState()
        self._xy = xy_reader(space)
        fld = checker.field
        # the checker's margin grid as it is now, with this validator's steps
        self._table = kernels.margin_table(checker.margin_grid, fld.x0, fld.y0, fld.res,
                                           self.min_step, self.max_step, FIELD_SLOPE)
        if self._straight and type(self).checkMotion is ClearanceMotionValidator.checkMotion:
            # OMPL finds the instance's attribute before the class's: the same check as
            # checkMotion below without its attribute look-ups. Subclasses keep theirs.
            self.checkMotion = _straight_check(self._table)  # type: ignore[method-assign]

    def release(self) -> None:
        """Drop the scratch state (Python owns it) before the space goes."""
        self._scratch = None

    def checkMotion(self, s1: Any, s2: Any, *last_valid: Any) -> bool:  # noqa: N802
        x1, y1 = self._xy(s1)
        x2, y2 = self._xy(s2)
        if self._straight:
            return kernels.trace_straight(self._table, x1, y1, x2, y2)
        # along the space's own curve: the same end-point check and steps as trace_straight
        table = self._table
        if kernels.margin_at(table, x2, y2) < 0.0:
            return False
        length = self._space.distance(s1, s2)
        t = 0.0
        x, y = x1, y1
        while True:
            m = kernels.margin_at(table, x, y)
            if m < 0.0:
                return False
            if length == 0.0:
                return True
            t += kernels.trace_step(table, m) / length
            if t >= 1.0:
                return True
            self._space.interpolate(s1, s2, t, self._scratch)
            x, y = self._xy(self._scratch)


def _straight_check(table: Any) -> Any:
    """``checkMotion`` for RealVector states over ``table``, closed over its data."""
    trace = kernels.trace_straight

    def check_motion(s1: Any, s2: Any, *last_valid: Any) -> bool:
        return trace(table, s1[0], s1[1], s2[0], s2[1])

    return check_motion
