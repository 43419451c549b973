"""Curvature-continuous smoothing of a polyline path, kept valid against the water itself.

A cubic smoothing B-spline (C2: continuous curvature) is fitted to the path densified every few
metres, allowed to deviate by ``deviation`` metres; where any point of the spline (checked every
``check_step`` m against the water polygon) has less than ``min_clearance`` the deviation is
halved, down to an interpolating spline and finally the polyline itself.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from scipy.interpolate import splev, splprep

from ..polyline import arc_length, resample
from ..validate import polyline
from ..water.waterway import Waterway


@dataclass(frozen=True)
class SmoothPath:
    """Dense samples of the smoothed path: xy (m), arc length s (m), heading (rad) and signed
    curvature (1/m) at each sample."""

    xy: np.ndarray
    s: np.ndarray
    heading: np.ndarray
    curvature: np.ndarray
    deviation: float

    @property
    def max_curvature(self) -> float:
        return float(np.abs(self.curvature).max())


def smooth_path(waterway: Waterway, xy: np.ndarray, min_clearance: float,
                deviation: float = 5.0, step: float = 1.0, check_step: float = 0.5
                ) -> SmoothPath:
    """Smooth a path (local m) into a curvature-continuous one with clearance >= min_clearance."""
    xy = polyline(xy, "path")
    line = shapely.LineString(xy)
    dense = _resample(line, 4.0)
    dev = float(deviation)
    while dev >= 0.0:
        if len(dense) >= 4:
            weight = np.ones(len(dense))
            weight[[0, -1]] = 1e4  # pin the start and the goal
            tck, _ = splprep(dense.T, w=weight, s=len(dense) * dev**2, k=3)
            cand = _sample_spline(tck, line.length, step)
        else:
            cand = None
        if cand is not None and _clear(waterway, cand[0], min_clearance, check_step):
            return SmoothPath(cand[0], cand[1], cand[2], cand[3], dev)
        if dev == 0.0:
            break
        dev = dev / 2.0 if dev > 0.25 else 0.0
    # fall back to the polyline itself (curvature concentrated at its vertices)
    pts = _resample(line, step)
    s = arc_length(pts)
    hd = np.unwrap(np.arctan2(np.gradient(pts[:, 1]), np.gradient(pts[:, 0])))
    return SmoothPath(pts, s, hd, np.gradient(hd, s), 0.0)


def _resample(line: shapely.LineString, step: float) -> np.ndarray:
    return resample(np.asarray(line.coords), max(2, int(np.ceil(line.length / step)) + 1))


def _sample_spline(tck: object, approx_len: float, step: float) -> tuple[
        np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    u = np.linspace(0.0, 1.0, max(50, int(4 * approx_len / step)))
    x, y = splev(u, tck)
    pts = np.column_stack([x, y])
    s = arc_length(pts)
    # resample uniformly in arc length
    n = max(2, int(np.ceil(s[-1] / step)) + 1)
    si = np.linspace(0.0, s[-1], n)
    ui = np.interp(si, s, u)
    x, y = splev(ui, tck)
    dx, dy = splev(ui, tck, der=1)
    ddx, ddy = splev(ui, tck, der=2)
    speed = np.hypot(dx, dy)
    curv = (dx * ddy - dy * ddx) / np.maximum(speed, 1e-12) ** 3
    heading = np.unwrap(np.arctan2(dy, dx))
    return np.column_stack([x, y]), si, heading, curv


def _clear(waterway: Waterway, pts: np.ndarray, need: float,
           check_step: float) -> bool:
    return waterway.keeps(_resample(shapely.LineString(pts), check_step), need)
