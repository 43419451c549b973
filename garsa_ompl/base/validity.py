"""``WidthValidityChecker``: a state is valid where the ship keeps its clearance from the shore
(and, given obstacles in time, from them).

A state is valid where the ship's reference point is in water with clearance at least
``min_clearance`` (m). The field's interpolated clearance is within ``field.error_m`` of the
exact one, so the checker requires ``min_clearance + field.error_m`` of the field: a valid state
is valid against the polygon itself. Motions are checked by the composable checks of
:mod:`garsa_ompl.base.motion`.

"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from ompl import base as ob

from ..errors import ParameterError
from ..field import kernels
from ..field.obstacles import Obstacles
from ..field.width_field import WidthField

#: A state's time (s), or None where the states carry no clock.
Clock = Callable[[Any], "float | None"]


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
                 unit: float = 1.0, obstacles: Obstacles | None = None,
                 obstacle_need: float | None = None, clock: Clock | None = None) -> None:
        """``obstacles``: obstacles in time (:mod:`garsa_ompl.field.obstacles`) a valid state
        keeps ``obstacle_need`` m from (default ``min_clearance``), at the state's time where
        ``clock`` reads one, else at every time they exist."""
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
        self.obstacles = Obstacles.of(obstacles)
        self.obstacle_need = float(min_clearance if obstacle_need is None else obstacle_need)
        self.clock = clock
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
        if type(self).isValid is WidthValidityChecker.isValid and not self.obstacles:
            # OMPL finds the instance's attribute before the class's: the same check as
            # isValid below, without its attribute look-ups
            if self._straight:
                self.isValid = lambda s: at(table, s[0], s[1]) >= 0.0  # type: ignore[method-assign,assignment]

    def isValid(self, state: Any) -> bool:  # noqa: N802 (OMPL's name)
        x, y = self._xy(state)
        if not kernels.fast.margin_at(self.margin_table, x, y) >= 0.0:
            return False
        return not self.obstacles or self.obstacle_room(state) >= 0.0

    def obstacle_room(self, state: Any) -> float:
        """How far (m) the state is beyond ``obstacle_need`` from the nearest obstacle, at its
        time (+inf without obstacles)."""
        if not self.obstacles:
            return math.inf
        x, y = self._xy(state)
        u = self.unit
        t = self.clock(state) if self.clock is not None else None
        return float(self.obstacles.distance(x * u, y * u, t)) - self.obstacle_need

    def clearance(self, state: Any) -> float:
        """Distance (m, conservative) from the state to the nearest invalid state."""
        x, y = self._xy(state)
        return float(kernels.fast.margin_at(self.margin_table, x, y)) * self.unit

    def margin_at(self, x: float, y: float) -> float:
        """Margin (m) above the validity threshold at local point (x, y) m; < 0 invalid."""
        u = self.unit
        return float(kernels.fast.margin_at(self.margin_table, x / u, y / u)) * u
