"""Arc length along polylines (m): the one helper every stage measures distance along a path
with."""

from __future__ import annotations

import numpy as np


def arc_length(xy: np.ndarray) -> np.ndarray:
    """Cumulative arc length (m) at each vertex of a polyline ``xy`` (n, 2) in metres, from 0."""
    d = np.diff(np.asarray(xy, float), axis=0)
    return np.r_[0.0, np.cumsum(np.hypot(d[:, 0], d[:, 1]))]


def segment_lengths(xy: np.ndarray) -> np.ndarray:
    """Length (m) of each of the n - 1 segments of a polyline ``xy`` (n, 2) in metres."""
    d = np.diff(np.asarray(xy, float), axis=0)
    return np.hypot(d[:, 0], d[:, 1])


def densify(xy: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """A polyline ``xy`` (n, 2) m with vertices added so that no segment is longer than
    ``step`` m (every original vertex kept), and the arc positions (m) of its vertices."""
    xy = np.asarray(xy, float)
    if len(xy) < 2:
        return xy.copy(), np.zeros(len(xy))
    d = np.diff(xy, axis=0)
    n = np.maximum(1, np.ceil(np.hypot(d[:, 0], d[:, 1]) / step).astype(np.int64))
    which = np.repeat(np.arange(len(d)), n)
    frac = (np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)) / n[which]
    out = np.vstack([xy[:-1][which] + frac[:, None] * d[which], xy[-1:]])
    return out, arc_length(out)


def resample(xy: np.ndarray, n: int) -> np.ndarray:
    """``n`` points (n, 2) m at equal arc-length steps along a polyline ``xy`` (m), its ends
    included: linear in the polyline's size (shapely's ``line_interpolate_point`` walks the
    line from its start for every point: quadratic on a long path)."""
    xy = np.asarray(xy, float)
    s = arc_length(xy)
    at = np.linspace(0.0, s[-1], max(int(n), 2))
    return np.column_stack([np.interp(at, s, xy[:, 0]), np.interp(at, s, xy[:, 1])])


def point_at(xy: np.ndarray, s: np.ndarray, at: float) -> np.ndarray:
    """The point (m) at arc position ``at`` (m) of a polyline ``xy`` whose vertices have arc
    positions ``s`` (m; from :func:`arc_length`)."""
    return np.array([np.interp(at, s, xy[:, 0]), np.interp(at, s, xy[:, 1])])


def project(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> tuple[int, float, float]:
    """The segment nearest to point ``p`` (m) among segments ``a[i] -> b[i]`` ((n, 2) each,
    m): its index, the fraction (0-1) along it of the foot of the perpendicular, and the
    distance (m)."""
    e = b - a
    ll = np.einsum("ij,ij->i", e, e)
    f = np.clip(np.einsum("ij,ij->i", p - a, e) / np.where(ll > 0, ll, 1.0), 0.0, 1.0)
    q = a + f[:, None] * e - p
    d = np.hypot(q[:, 0], q[:, 1])
    j = int(np.argmin(d))
    return j, float(f[j]), float(d[j])
