"""Another ship as a moving boundary of the water: its hull along its predicted track, grown by
a ship domain, as an obstacle in time (:class:`garsa_ompl.field.obstacles.Obstacle`).

The clearance own ship has at a place and a time is then the least of the shore's and the
other ships' (their hull plus the domain, at that time): the width field in time. A hull is a
length x beam rectangle at the predicted position and heading; the distance to it is computed
in closed form in the hull's own frame (vectorised over points and times).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .kernels import compiled
from .prediction import Prediction


def rectangle_distance(px: np.ndarray, py: np.ndarray, cx: np.ndarray, cy: np.ndarray,
                       heading: np.ndarray, length: float | np.ndarray,
                       beam: float | np.ndarray) -> np.ndarray:
    """Signed distance (m, negative inside) from points (px, py) to rectangles of ``length``
    x ``beam`` centred at (cx, cy) turned to ``heading`` (rad); all broadcast together."""
    c, s = np.cos(heading), np.sin(heading)
    dx, dy = px - cx, py - cy
    u = np.abs(dx * c + dy * s) - 0.5 * length
    w = np.abs(-dx * s + dy * c) - 0.5 * beam
    outside = np.hypot(np.maximum(u, 0.0), np.maximum(w, 0.0))
    return np.where((u > 0) | (w > 0), outside, np.maximum(u, w))


def _corners(x: np.ndarray, y: np.ndarray, h: np.ndarray, length: np.ndarray,
             beam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The four corners (n, 4) of each hull (``length``, ``beam``: (n, 1) or scalars)."""
    c, s = np.cos(h)[:, None], np.sin(h)[:, None]
    a = 0.5 * length * np.array([1.0, -1.0, -1.0, 1.0])
    b = 0.5 * beam * np.array([1.0, 1.0, -1.0, -1.0])
    return x[:, None] + a * c - b * s, y[:, None] + a * s + b * c


def hull_gap(xa: np.ndarray, ya: np.ndarray, ha: np.ndarray, la: float | np.ndarray,
             ba: float | np.ndarray, xb: np.ndarray, yb: np.ndarray, hb: np.ndarray,
             lb: float | np.ndarray, bb: float | np.ndarray) -> np.ndarray:
    """Distance (m) between pairs of hulls (length x beam rectangles at positions, headings
    rad; the sizes one per pair or one for all), vectorised over pairs; negative or zero
    where they touch or overlap. Two convex polygons apart are closest at a corner of one of
    them, so the least signed distance of either's corners to the other is exact; hulls
    crossing like a plus, no corner inside the other, are caught by their edges crossing
    (looked for only where the two could overlap: centres within the two half diagonals)."""
    xa, ya, ha, xb, yb, hb, la, ba, lb, bb = (
        np.asarray(v, float).reshape(-1)
        for v in np.broadcast_arrays(xa, ya, ha, xb, yb, hb, la, ba, lb, bb))
    fast = compiled()
    if fast is not None:  # the same numbers, one loop (the cosines and sines numpy's)
        out = np.empty(len(xa))
        c = [np.ascontiguousarray(v) for v in (xa, ya, np.cos(ha), np.sin(ha), la, ba, xb,
                                               yb, np.cos(hb), np.sin(hb), lb, bb)]
        fast["hull_gaps"](*c, out)
        return out
    return _hull_gap_numpy(xa, ya, ha, la, ba, xb, yb, hb, lb, bb)


def _hull_gap_numpy(xa: np.ndarray, ya: np.ndarray, ha: np.ndarray, la: np.ndarray,
                    ba: np.ndarray, xb: np.ndarray, yb: np.ndarray, hb: np.ndarray,
                    lb: np.ndarray, bb: np.ndarray) -> np.ndarray:
    """:func:`hull_gap` vectorised with numpy (flat arrays of one length)."""
    la, ba, lb, bb = la[:, None], ba[:, None], lb[:, None], bb[:, None]
    cax, cay = _corners(xa, ya, ha, la, ba)
    cbx, cby = _corners(xb, yb, hb, lb, bb)
    d1 = rectangle_distance(cax, cay, xb[:, None], yb[:, None], hb[:, None], lb, bb).min(1)
    d2 = rectangle_distance(cbx, cby, xa[:, None], ya[:, None], ha[:, None], la, ba).min(1)
    d = np.minimum(d1, d2)
    reach = 0.5 * (np.hypot(la, ba) + np.hypot(lb, bb))[:, 0] + 1e-6
    near = np.flatnonzero((d > -1e-9) & (np.hypot(xa - xb, ya - yb) <= reach))
    if len(near) == 0:
        return d
    # no corner inside the other, yet an edge of one crossing an edge of the other (a plus):
    # they overlap
    ax0, ay0 = cax[near], cay[near]
    ax1, ay1 = np.roll(ax0, -1, axis=1), np.roll(ay0, -1, axis=1)
    bx0, by0 = cbx[near], cby[near]
    bx1, by1 = np.roll(bx0, -1, axis=1), np.roll(by0, -1, axis=1)
    rx, ry = (ax1 - ax0)[:, :, None], (ay1 - ay0)[:, :, None]
    qx, qy = (bx1 - bx0)[:, None, :], (by1 - by0)[:, None, :]
    wx, wy = bx0[:, None, :] - ax0[:, :, None], by0[:, None, :] - ay0[:, :, None]
    den = rx * qy - ry * qx
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (wx * qy - wy * qx) / den
        u = (wx * ry - wy * rx) / den
    crossing = ((np.abs(den) > 1e-12) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)).any((1, 2))
    d[near] = np.where(crossing, np.minimum(d[near], -1e-9), d[near])
    return d


@dataclass(frozen=True)
class MovingShip:
    """A ship's hull (``length`` x ``beam``, m) along its predicted track, kept ``domain`` m
    clear of (an obstacle in time, :mod:`garsa_ompl.field.obstacles`)."""

    name: str
    prediction: Prediction
    length: float
    beam: float
    domain: float = 0.0
    speed: float = 0.0

    def distance(self, x: np.ndarray, y: np.ndarray, t: np.ndarray | float | None = None
                 ) -> np.ndarray:
        """Distance (m) from points to the hull's domain at times ``t`` (s; None: the least
        over the whole predicted track), negative inside."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        if t is None:
            p = self.prediction
            d = rectangle_distance(x[..., None], y[..., None], p.xy[:, 0], p.xy[:, 1],
                                   p.heading, self.length, self.beam)
            return d.min(axis=-1) - self.domain
        xy, h = self.prediction.at(np.broadcast_to(np.asarray(t, float), x.shape))
        return rectangle_distance(x, y, xy[..., 0], xy[..., 1], h, self.length,
                                  self.beam) - self.domain

    @property
    def speed_bound(self) -> float:
        """How fast the hull moves (m/s)."""
        return float(self.speed)

    def bounds(self) -> tuple[float, float, float, float]:
        """Where the hull and its domain ever are (m)."""
        r = 0.5 * math.hypot(self.length, self.beam) + self.domain
        xy = self.prediction.xy
        return (float(xy[:, 0].min() - r), float(xy[:, 1].min() - r),
                float(xy[:, 0].max() + r), float(xy[:, 1].max() + r))
