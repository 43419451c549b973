"""``DynamicWidthObjective``: path cost tied to the ship's clearance and the DWC (eq. 9).

The cost of a motion is the integral along it of

``f(x) = length_weight + p(min(c(x), xi))``,  ``p(c) = -log10(c / xi)`` for ``c < xi``, else 0,

where ``c(x)`` is the ship's own clearance (distance to the shore, from the field). On the
ridge the clearance is the cross-section's DWC, ``c = W``, so the integral along a route is
``length_weight * L`` plus ``ds`` times the denominator of the route's SPI (eq. 9): the paper's
penalty. Off the ridge ``c < W`` and the cost grows, so the optimiser keeps the ship where its
clearance is largest, up to xi: wherever it keeps xi from every shore it pays length only.
``c`` is clipped at ``xi / 1000`` (``p <= 3``); on land and off the grid the integrand is
``length_weight + 4``, more than anywhere in water.

``motionCost`` integrates with the midpoint rule at ``step`` metres (default twice the field's
resolution), straight in RealVector spaces and along the space's own curves (Dubins,
Reeds-Shepp) otherwise; ``motionCostHeuristic`` is ``length_weight`` times the straight
distance, a lower bound. Where the field's clearance exceeds xi by more than the reach of a
step (plus the field's interpolation slack), the integrand is exactly ``length_weight`` all
round and the integral jumps ahead, so a motion through open water costs a few lookups however
long it is. Straight motions run through ``kernels.fast.integrate_straight`` (compiled with numba
when the ``fast`` extra is installed).
"""

from __future__ import annotations

import math
from typing import Any, Protocol, runtime_checkable

import numpy as np
from ompl import base as ob

from ..errors import ParameterError
from ..field import kernels
from ..field.width_field import WidthField
from ..network.spi import narrowness_penalty
from ..ship import DEFAULT_XI_M
from .registry import DEFAULT_LENGTH_WEIGHT, factory_of, set_factory
from .spaces import Motions, pose_of
from .validity import xy_reader

#: Clearances below ``xi * CLEARANCE_FLOOR`` cost as much as that (p <= 3).
CLEARANCE_FLOOR = 1e-3
#: Integrand above the length weight on land and off the grid (more than p's maximum, 3).
LAND_PENALTY = 4.0


def clearance_integrand(clearance: np.ndarray, xi: float, length_weight: float) -> np.ndarray:
    """``length_weight + p(min(c, xi))`` per metre for clearances ``c`` (m); land (c <= 0)
    costs ``length_weight + LAND_PENALTY``."""
    c = np.asarray(clearance, float)
    pen = narrowness_penalty(np.clip(c, xi * CLEARANCE_FLOOR, None), xi)
    return np.where(c > 0.0, length_weight + pen, length_weight + LAND_PENALTY)


class DynamicWidthObjective(ob.OptimizationObjective):
    """Integrated narrowness penalty plus a length term; see the module docstring."""

    def __init__(self, si: Any, field: WidthField, xi: float = DEFAULT_XI_M,
                 length_weight: float = DEFAULT_LENGTH_WEIGHT, step: float | None = None,
                 unit: float = 1.0, discount: np.ndarray | None = None,
                 clearance: np.ndarray | None = None) -> None:
        """``discount``: per field node, a factor in (0, 1] on the integrand (e.g.
        ``FAIRWAY_DISCOUNT`` inside charted fairways, 1 elsewhere); where it is below 1 the
        integral never jumps ahead, and the heuristic is scaled by its minimum.
        ``clearance``: per field node, the clearance (m) the penalty is taken of instead of
        the field's (e.g. :func:`~garsa_ompl.field.lane.starboard_clearance`); it may differ
        from the field's only where that is below ``xi`` (the free zones stay valid)."""
        super().__init__(si)
        if not (isinstance(unit, (int, float)) and unit > 0 and math.isfinite(unit)):
            raise ParameterError(f"unit must be a positive number of metres, got {unit!r}")
        self.unit = u = float(unit)
        for name, val in (("xi", xi), ("length_weight", length_weight)):
            if not (isinstance(val, (int, float)) and val > 0 and math.isfinite(val)):
                raise ParameterError(f"{name} must be a positive number, got {val!r}")
        if step is not None and not (step > 0 and math.isfinite(step)):
            raise ParameterError(f"step must be a positive number of metres, got {step!r}")
        kernels.warm_up()
        self.field = field
        self.xi = float(xi)
        self.length_weight = float(length_weight)
        self.step = float(step if step is not None else 2.0 * field.res)
        self.discount = discount
        if clearance is not None and np.shape(clearance) != field.clearance_tiles.shape:
            raise ParameterError("clearance must be shaped like the field's clearance tiles")
        seen = field.clearance_tiles if clearance is None else clearance
        tag = (None if discount is None else id(discount),
               None if clearance is None else id(clearance))
        self._h_scale = 1.0 if discount is None else float(np.min(discount, initial=1.0))
        if not (0.0 < self._h_scale <= 1.0):
            raise ParameterError("discount factors must be in (0, 1]")
        self.integrand_tiles = field.cached(
            ("integrand", self.xi, self.length_weight, tag),
            lambda: clearance_integrand(seen, self.xi, self.length_weight)
            * (1.0 if discount is None else discount))
        space = si.getStateSpace()
        self._space = space
        self._straight = isinstance(space, ob.RealVectorStateSpace)
        self.motions = Motions.of(space)
        self._xy = xy_reader(space)
        self._inv_step = 1.0 / self.step
        # Free zone: a point whose interpolated clearance exceeds xi by z is at least z - slack
        # from every point whose cell has a node with clearance below xi (field error res,
        # node error res / 4, a cell diagonal sqrt(2) res): there the integrand is flat.
        self.zone_tiles = field.cached(
            ("zone", self.xi, tag), lambda: np.where(
                discount < 1.0, -1e9, field.clearance_tiles - self.xi)
            if discount is not None else field.clearance_tiles - self.xi)
        self.zone_slack = (1.25 + math.sqrt(2.0)) * field.res
        self._outside = self.length_weight + LAND_PENALTY
        # in state units: integrand per unit, lengths in units (the cost is the same number)
        self._table = field.cached(
            ("integrand table", self.xi, self.length_weight, self.step, u, tag),
            lambda: field.table(
                np.stack([self.integrand_tiles * u, self.zone_tiles / u], axis=-1),
                (self.length_weight * u, self._outside * u, self.step / u,
                 self.zone_slack / u), unit=u))
        if self._straight and type(self).motionCost is DynamicWidthObjective.motionCost:
            # OMPL finds the instance's attribute before the class's: this closure is the
            # same computation as motionCost below, without its attribute look-ups (OMPL
            # calls it ~275 times per RRT* vertex). Subclasses that override motionCost keep
            # theirs.
            self.motionCost = _straight_motion_cost(self._table)  # type: ignore[method-assign]
        elif self.motions.curved and type(self).motionCost is DynamicWidthObjective.motionCost:
            self.motionCost = _curve_motion_cost(  # type: ignore[method-assign]
                self._table, self.motions)

    def release(self) -> None:
        """Nothing to drop any more (curved motions need no scratch state); kept for the
        callers that release every OMPL helper before its space goes."""

    def stateCost(self, state: Any) -> Any:  # noqa: N802
        return ob.Cost(0.0)

    def motionCost(self, s1: Any, s2: Any) -> Any:  # noqa: N802
        if self._straight:
            x1, y1 = self._xy(s1)
            x2, y2 = self._xy(s2)
            return ob.Cost(kernels.fast.integrate_straight(self._table, x1, y1, x2, y2))
        return ob.Cost(self._curve_cost(s1, s2))

    def _curve_cost(self, s1: Any, s2: Any) -> float:
        """The same integral along the motion: the space's own curve (Dubins,
        Reeds-Shepp) in the kernel, or an SE2 motion's straight segment."""
        p1, p2 = pose_of(s1), pose_of(s2)
        m = self.motions
        if m.kind is None:
            return float(kernels.fast.integrate_straight(self._table, p1[0], p1[1],
                                                         p2[0], p2[1]))
        return float(kernels.fast.integrate_curve(self._table, m.kind, m.rho, *p1, *p2))

    def motionCostHeuristic(self, s1: Any, s2: Any) -> Any:  # noqa: N802
        x1, y1 = self._xy(s1)
        x2, y2 = self._xy(s2)
        return ob.Cost(self._h_scale * self.length_weight * self.unit
                       * math.hypot(x2 - x1, y2 - y1))

    def integrand_many(self, xy: np.ndarray) -> np.ndarray:
        """The integrand (per metre) at (n, 2) points, vectorised."""
        return self.field.sample(self.integrand_tiles, xy, self._outside)

    def path_cost(self, xy: np.ndarray) -> float:
        """The cost of a polyline (n, 2) in local metres (midpoint rule at ``step``, without
        the jumps: the same integral)."""
        xy = np.asarray(xy, float)
        seg = np.diff(xy, axis=0)
        length = np.hypot(seg[:, 0], seg[:, 1])
        n = (length * self._inv_step).astype(np.int64) + 1
        which = np.repeat(np.arange(len(seg)), n)
        t = (np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n) + 0.5) / n[which]
        pts = xy[:-1][which] + t[:, None] * seg[which]
        vals = self.integrand_many(pts)
        return float((vals * (length / n)[which]).sum())


def _straight_motion_cost(table: Any) -> Any:
    """``motionCost`` for RealVector states over ``table``, closed over its data."""
    integrate = kernels.fast.integrate_straight
    cost = ob.Cost

    def motion_cost(s1: Any, s2: Any) -> Any:
        return cost(integrate(table, s1[0], s1[1], s2[0], s2[1]))

    return motion_cost


def _curve_motion_cost(table: Any, motions: Motions) -> Any:
    """``motionCost`` for Dubins or Reeds-Shepp states over ``table``, closed over its data."""
    integrate = kernels.fast.integrate_curve
    cost = ob.Cost
    kind, rho = motions.kind, motions.rho

    def motion_cost(s1: Any, s2: Any) -> Any:
        return cost(integrate(table, kind, rho, s1.getX(), s1.getY(), s1.getYaw(),
                              s2.getX(), s2.getY(), s2.getYaw()))

    return motion_cost


#: Integrand factor inside charted fairways and along recommended tracks (``--prefer-fairways``).
FAIRWAY_DISCOUNT = 0.7


def fairway_discount(field: WidthField, fairways: Any) -> np.ndarray:
    """Per field node: ``FAIRWAY_DISCOUNT`` inside ``fairways`` (local m), 1 elsewhere."""
    import shapely

    gx, gy = field.node_xy()
    inside = shapely.contains_xy(fairways, gx, gy)
    return np.where(inside, FAIRWAY_DISCOUNT, 1.0)


def _width_objective(si: Any, field: WidthField, xi: float, length_weight: float,
                     unit: float, **extra: Any) -> Any:
    return DynamicWidthObjective(si, field, xi=xi, length_weight=length_weight, unit=unit,
                                 discount=extra.get("discount"),
                                 clearance=extra.get("clearance"))


def _length_objective(si: Any, field: WidthField, xi: float, length_weight: float,
                      unit: float, **extra: Any) -> Any:
    return ob.PathLengthOptimizationObjective(si)


@runtime_checkable
class PathCostObjective(Protocol):
    """An objective that can also price a polyline in local metres: ``plan()`` then judges
    the route's own polyline and the leg joins by it (and releases its scratch state).
    ``unit`` is the metres per state coordinate it was made for."""

    unit: float

    def path_cost(self, xy: np.ndarray) -> float: ...

    def release(self) -> None: ...


# the built-in objectives' factories (their names are registered in .registry, without OMPL)
set_factory("dwc", _width_objective)      # DynamicWidthObjective: clearance and DWC (default)
set_factory("length", _length_objective)  # OMPL's path length (the plain baseline)


def make_objective(name: str, si: Any, field: WidthField, xi: float = DEFAULT_XI_M,
                   length_weight: float = DEFAULT_LENGTH_WEIGHT, unit: float = 1.0,
                   **extra: Any) -> Any:
    """The registered objective ``name`` (see :func:`register_objective`) for space
    information ``si`` over ``field``; ``xi`` in m, ``unit`` metres per state coordinate;
    ``extra`` (e.g. ``discount``) goes to the factory, which may ignore it."""
    return factory_of(name)(si, field, xi, length_weight, unit, **extra)
