"""Corridor discs: the maximal inscribed discs along one route, thinned, with the room the ship's
centre has in each (the disc less the half beam); their union is the corridor a plan keeps to
and the window its field covers."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..errors import ParameterError
from ..network.taut import thin_discs
from ..polyline import arc_length


@dataclass(frozen=True)
class CorridorDiscs:
    """Discs along a route: centres ``xy`` (n, 2) m, corridor radius ``radius`` (n,) m (the
    room of the ship's centre: the disc's radius, capped, less the half beam), the disc's
    true inscribed radius ``dwc`` (n,) m and its arc position ``s`` (n,) m along the route."""

    xy: np.ndarray
    radius: np.ndarray
    dwc: np.ndarray
    s: np.ndarray

    @classmethod
    def of_route(cls, xy: np.ndarray, width: np.ndarray, half_beam: float, cap: float,
                 res: float, clearance: np.ndarray | None = None) -> CorridorDiscs:
        """Discs of a route polyline ``xy`` (m) with exact clearances ``width`` (m), thinned
        to at most one per ``max(res, radius / 4)`` metres of route (a subset of the route's
        discs: the union's edge dips by at most 1/128 of a radius between kept discs).
        The widths are lower bounds against the original water (the network's), so every
        disc lies in it; ``clearance`` (m), the exact clearance of each route point against the
        original water, caps them too (at a start or goal the route's width is its
        cross-section's DWC, not the point's own clearance)."""
        w = np.asarray(width, float)
        if clearance is not None:
            w = np.minimum(w, np.asarray(clearance, float))
        radius = np.minimum(w, cap) - half_beam
        keep = thin_discs(xy, radius, res)
        return cls(xy[keep], radius[keep], w[keep], arc_length(xy)[keep])

    def window(self, band: float, s0: float = -math.inf,
               s1: float = math.inf) -> tuple[float, float, float, float]:
        """Bounding box (m) of the discs (those between arc positions ``s0`` and ``s1`` m)
        grown by ``band`` m."""
        sel = (self.s >= s0) & (self.s <= s1)
        if not sel.any():
            raise ParameterError("the route's corridor is empty: no stretch of it has room "
                                 "for the ship's half beam")
        xy, r = self.xy[sel], self.radius[sel] + band
        return (float((xy[:, 0] - r).min()), float((xy[:, 1] - r).min()),
                float((xy[:, 0] + r).max()), float((xy[:, 1] + r).max()))

    def legs(self, min_fill: float = 0.2, min_leg: float = 2000.0) -> list[tuple[float, float]]:
        """Arc ranges (s0, s1) m that split the route where its corridor fills less than
        ``min_fill`` of its bounding box (a long or winding corridor, where a planner sampling
        the box would mostly miss it): halved until each leg fills enough or is shorter than
        ``max(min_leg, 8 corridor radii)`` m."""
        out: list[tuple[float, float]] = []
        todo = [(float(self.s[0]), float(self.s[-1]))]
        while todo:
            s0, s1 = todo.pop()
            sel = (self.s >= s0) & (self.s <= s1)
            r = float(self.radius[sel].mean())
            x0, y0, x1, y1 = self.window(0.0, s0, s1)
            fill = (s1 - s0 + 2 * r) * 2 * r / max((x1 - x0) * (y1 - y0), 1e-9)
            inner = self.s[sel][1:-1]
            if fill >= min_fill or s1 - s0 < max(min_leg, 8 * r) or len(inner) == 0:
                out.append((s0, s1))
                continue
            mid = float(inner[np.argmin(np.abs(inner - 0.5 * (s0 + s1)))])
            todo += [(mid, s1), (s0, mid)]
        return sorted(out)

    def polygon(self) -> Any:
        """The corridor as a polygon (local m): the union of the discs."""
        return shapely.union_all(shapely.buffer(shapely.points(self.xy), self.radius,
                                                quad_segs=8))
