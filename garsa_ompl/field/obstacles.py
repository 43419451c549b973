"""Obstacles in time: what own ship must keep clear of besides the shore, indexed by time.

An :class:`Obstacle` answers one question, vectorised: how far (m) is a point from it at a time
``t`` (s from departure), negative inside? ``t=None`` asks for the least distance over all
times it exists (a static obstacle's own distance; a moving one's sweep), which is what a check
without a clock in its states uses: conservative, never flattering. A static obstacle (a moored
ship, an anchored dredger, a keep-out zone) is one polygon; moving ones (other ships along
their predicted tracks) implement the same protocol in :mod:`garsa_ompl.encounter`.

:class:`Obstacles` is an immutable set of them with the least distance over the set, the
``speed_bound`` (m/s) its distances change at (0 for static ones: a state's distance is
1-Lipschitz in space and constant in time) and the window (m) it can reach, so that a motion
check can step along a motion by the distance left (sphere tracing) and skip motions far away.
No OMPL here: :mod:`garsa_ompl.base.motion` consults these from OMPL's callbacks.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
import shapely

from ..errors import ParameterError


@runtime_checkable
class Obstacle(Protocol):
    """Something own ship keeps clear of, at a time (local m, s)."""

    @property
    def name(self) -> str:
        """A name for messages ("moored ship 'Stena Germanica'", "keep-out zone 2")."""
        ...

    def distance(self, x: np.ndarray, y: np.ndarray, t: np.ndarray | float | None = None
                 ) -> np.ndarray:
        """Distance (m) from points (x, y) to the obstacle at times ``t`` (s; None: the least
        over every time), negative inside."""
        ...

    @property
    def speed_bound(self) -> float:
        """An upper bound (m/s) on how fast the obstacle's boundary moves (0: static)."""
        ...

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) m of everywhere the obstacle ever is."""
        ...


@dataclass(frozen=True)
class StaticObstacle:
    """A polygon (local m) that does not move: a moored ship's hull and its margin, a
    dredger at anchor, an area closed to traffic."""

    polygon: Any
    name: str = "obstacle"

    def __post_init__(self) -> None:
        g = self.polygon
        if not (isinstance(g, shapely.Geometry) and g.geom_type in ("Polygon", "MultiPolygon")
                and not g.is_empty and g.is_valid):
            raise ParameterError(f"obstacle {self.name!r} must be a valid, non-empty shapely "
                                 "polygon in local metres")
        shapely.prepare(g)
        object.__setattr__(self, "_boundary", g.boundary)

    def distance(self, x: np.ndarray, y: np.ndarray, t: np.ndarray | float | None = None
                 ) -> np.ndarray:
        """Signed distance (m) to the polygon, negative inside; ``t`` does not matter."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        pts = shapely.points(x, y)
        d = shapely.distance(self._boundary, pts)  # type: ignore[attr-defined]
        inside = shapely.contains_xy(self.polygon, x, y)
        return np.where(inside, -d, d)

    @property
    def speed_bound(self) -> float:
        """0: a static obstacle's distances do not change in time."""
        return 0.0

    def bounds(self) -> tuple[float, float, float, float]:
        """The polygon's bounds (m)."""
        b = self.polygon.bounds
        return (float(b[0]), float(b[1]), float(b[2]), float(b[3]))


@dataclass(frozen=True)
class Obstacles:
    """An immutable set of obstacles, as the checks consult them."""

    items: tuple[Obstacle, ...] = ()

    @classmethod
    def of(cls, obstacles: Obstacles | Iterable[Obstacle] | None) -> Obstacles:
        """``obstacles`` as a set (None: the empty set); each must be an :class:`Obstacle`."""
        if obstacles is None:
            return cls()
        if isinstance(obstacles, Obstacles):
            return obstacles
        try:
            items = tuple(obstacles)
        except TypeError:
            raise ParameterError("obstacles must be a sequence of Obstacle objects") from None
        for ob in items:
            if not isinstance(ob, Obstacle):
                raise ParameterError(f"not an obstacle: {type(ob).__name__} (it needs name, "
                                     "distance(x, y, t), speed_bound and bounds())")
        return cls(items)

    def __bool__(self) -> bool:
        return bool(self.items)

    def __len__(self) -> int:
        return len(self.items)

    def __iter__(self) -> Iterator[Obstacle]:
        return iter(self.items)

    def distance(self, x: np.ndarray | float, y: np.ndarray | float,
                 t: np.ndarray | float | None = None) -> np.ndarray:
        """The least distance (m) from points to any obstacle at times ``t`` (s; None: any
        time); +inf with no obstacles."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        out = np.full(x.shape, math.inf)
        for ob in self.items:
            out = np.minimum(out, ob.distance(x, y, t))
        return out

    def nearest(self, x: float, y: float, t: float | None = None) -> tuple[Obstacle, float]:
        """The obstacle nearest (x, y) at ``t`` and its distance (m)."""
        if not self.items:
            raise ParameterError("no obstacles")
        d = [float(ob.distance(np.array([x]), np.array([y]), t)[0]) for ob in self.items]
        k = int(np.argmin(d))
        return self.items[k], d[k]

    @property
    def speed_bound(self) -> float:
        """The fastest any of them moves (m/s)."""
        return max((float(ob.speed_bound) for ob in self.items), default=0.0)

    def bounds(self) -> tuple[float, float, float, float] | None:
        """Where any of them ever is (m), or None for the empty set."""
        if not self.items:
            return None
        b = np.array([ob.bounds() for ob in self.items])
        return (float(b[:, 0].min()), float(b[:, 1].min()), float(b[:, 2].max()),
                float(b[:, 3].max()))
