"""``DynamicWidthObjective``: path cost tied to the DWC through the SPI's narrowness penalty.

The cost of a motion is ``integral (length_weight + p(W(s))) ds`` with
``p(W) = -log10(W / xi)`` where ``W < xi`` and 0 elsewhere: the summand of the SPI's
denominator (eq. 9), per metre. W is the field's DWC. ``motionCost`` integrates with the
midpoint rule at ``step`` metres (default the field's resolution) along the motion, straight in
RealVector spaces and along the space's own curves (Dubins, Reeds-Shepp) otherwise;
``motionCostHeuristic`` is ``length_weight`` times the straight distance, a lower bound, so
informed planners (InformedRRT*, SORRT*, BIT*) work. The integrand is precomputed on the
field's grid; across water with no penalty (W >= xi everywhere within reach, known from a
distance transform of the penalised cells) the integral is exactly ``length_weight`` times the
distance, so a motion there costs a few lookups however long it is. Straight motions run
through ``kernels.integrate_straight`` (compiled with numba when the ``fast`` extra is installed).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from ompl import base as ob
from scipy.ndimage import distance_transform_edt

from ..field import WidthField
from ..spi import DEFAULT_XI_M, narrowness_penalty
from . import kernels
from .validity import xy_reader

#: Default weight of length against narrowness (per metre): 10 m of extra length cost as much
#: as one metre where W = xi * 10**-0.1 = 0.79 xi.
DEFAULT_LENGTH_WEIGHT = 0.1


class DynamicWidthObjective(ob.OptimizationObjective):
    """Integrated narrowness penalty plus a length term; see the module docstring."""

    def __init__(self, si: Any, field: WidthField, xi: float = DEFAULT_XI_M,
                 length_weight: float = DEFAULT_LENGTH_WEIGHT, step: float | None = None) -> None:
        super().__init__(si)
        if not (xi > 0 and math.isfinite(xi)):
            raise ValueError(f"xi must be positive, got {xi}")
        if not (length_weight > 0 and math.isfinite(length_weight)):
            raise ValueError(f"length_weight must be positive, got {length_weight}")
        self.field = field
        self.xi = float(xi)
        self.length_weight = float(length_weight)
        self.step = float(step if step is not None else 2.0 * field.res)
        integrand = self.length_weight + narrowness_penalty(
            np.maximum(field.dwc_grid, 1e-3), self.xi)
        self._grid = integrand
        space = si.getStateSpace()
        self._space = space
        self._straight = isinstance(space, ob.RealVectorStateSpace)
        self._scratch = None if self._straight else space.allocState()
        self._xy = xy_reader(space)
        self._inv_step = 1.0 / self.step
        # Distance (m) to the nearest penalised grid cell: motions jump across penalty-free
        # water, where the integrand is exactly length_weight.
        penalised = (integrand > self.length_weight) & (field.clearance_grid > 0)
        if penalised.any():
            zone = distance_transform_edt(~penalised) * field.res
        else:
            zone = np.full(integrand.shape, 1e12)
        self._zone_grid = zone
        # A point whose interpolated distance is z is at least z - res/sqrt(2) from every
        # penalised node (bilinear weights of a 1-Lipschitz distance), and its integrand is
        # exactly length_weight when no penalised node is within a cell diagonal (sqrt(2) res).
        self._zone_slack = 1.5 * math.sqrt(2.0) * field.res
        self._outside = self.length_weight + 10.0  # integrand off the grid
        self._table = kernels.integrand_table(
            integrand, zone, field.x0, field.y0, field.res, self.length_weight,
            self._outside, self.step, self._zone_slack)
        if self._straight and type(self).motionCost is DynamicWidthObjective.motionCost:
            # OMPL finds the instance's attribute before the class's: this closure is the
            # same computation as motionCost below, without its attribute look-ups (OMPL
            # calls it ~275 times per RRT* vertex). Subclasses that override motionCost keep
            # theirs.
            self.motionCost = _straight_motion_cost(self._table)  # type: ignore[method-assign]

    def release(self) -> None:
        """Drop the scratch state (Python owns it) before the space goes."""
        self._scratch = None

    def stateCost(self, state: Any) -> Any:  # noqa: N802
        return ob.Cost(0.0)

    def motionCost(self, s1: Any, s2: Any) -> Any:  # noqa: N802
        if self._straight:
            x1, y1 = self._xy(s1)
            x2, y2 = self._xy(s2)
            return ob.Cost(kernels.integrate_straight(self._table, x1, y1, x2, y2))
        return ob.Cost(self._curve_cost(s1, s2))

    def _curve_cost(self, s1: Any, s2: Any) -> float:
        """The same integral along the space's own curve (Dubins, Reeds-Shepp, SE2)."""
        length = self._space.distance(s1, s2)
        if length == 0.0:
            return 0.0
        table, step, inv_len = self._table, self.step, 1.0 / length
        step_at = kernels.integrand_step
        total = 0.0
        s = 0.0
        while s < length:
            run = step if step < length - s else length - s
            self._space.interpolate(s1, s2, (s + 0.5 * run) * inv_len, self._scratch)
            xm, ym = self._xy(self._scratch)
            cost, run = step_at(table, xm, ym, run, length - s)
            total += cost
            s += run
        return total

    def motionCostHeuristic(self, s1: Any, s2: Any) -> Any:  # noqa: N802
        x1, y1 = self._xy(s1)
        x2, y2 = self._xy(s2)
        return ob.Cost(self.length_weight * math.hypot(x2 - x1, y2 - y1))

    def path_cost(self, xy: np.ndarray) -> float:
        """The cost of a polyline (n, 2) in local metres, vectorised (same integral)."""
        xy = np.asarray(xy, float)
        total = 0.0
        for a, b in zip(xy[:-1], xy[1:], strict=True):
            length = float(np.hypot(*(b - a)))
            n = int(length * self._inv_step) + 1
            t = (np.arange(n) + 0.5) / n
            pts = a + t[:, None] * (b - a)
            vals = self.field._bilinear_many(self._grid, pts, -math.inf)
            vals = np.where(np.isfinite(vals), vals, self._outside)
            total += float(vals.sum()) * length / n
        return total


def _straight_motion_cost(table: Any) -> Any:
    """``motionCost`` for RealVector states over ``table``, closed over its data."""
    integrate = kernels.integrate_straight
    cost = ob.Cost

    def motion_cost(s1: Any, s2: Any) -> Any:
        return cost(integrate(table, s1[0], s1[1], s2[0], s2[1]))

    return motion_cost
