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


def point_at(xy: np.ndarray, s: np.ndarray, at: float) -> np.ndarray:
    """The point (m) at arc position ``at`` (m) of a polyline ``xy`` whose vertices have arc
    positions ``s`` (m; from :func:`arc_length`)."""
    return np.array([np.interp(at, s, xy[:, 0]), np.interp(at, s, xy[:, 1])])
