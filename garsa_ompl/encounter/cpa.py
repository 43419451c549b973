"""Closest point of approach and the distance between two hulls.

Two ships at positions ``p1``, ``p2`` (m) moving at constant velocities ``v1``, ``v2`` (m/s)
are closest at ``TCPA = -(dp . dv) / |dv|^2`` (``dp = p2 - p1``, ``dv = v2 - v1``), at distance
``CPA = |dp + dv TCPA|``; where ``dv`` is zero they keep their distance (TCPA 0), and so where
it is below the rounding of the velocities themselves (``REL_ROUNDING`` of the larger speed:
two headings that differ by less than a frame's rotation can resolve). A TCPA below
zero means the closest point is past. :func:`cpa` is vectorised over targets. Hulls are
rectangles of a ship's length and beam centred on its reference point and turned to its
heading; :func:`hull_distance` is the least distance between two of them (0 when they touch
or overlap: a collision).
"""

from __future__ import annotations

import math

import numpy as np
import shapely

#: A relative velocity this small against the ships' own speeds (a few units in the last place
#: of a double) is their rounding, not motion: the frame they are given in decides it.
REL_ROUNDING = 1e-15


def velocity(heading: np.ndarray | float, speed: np.ndarray | float) -> np.ndarray:
    """Velocity (m/s; (..., 2)) of a ship at ``heading`` (rad, counter-clockwise from +x)
    and ``speed`` (m/s)."""
    h, v = np.asarray(heading, float), np.asarray(speed, float)
    return np.stack([v * np.cos(h), v * np.sin(h)], axis=-1)


def cpa(p1: np.ndarray, v1: np.ndarray, p2: np.ndarray, v2: np.ndarray
        ) -> tuple[np.ndarray, np.ndarray]:
    """(CPA distance in m, TCPA in s) of ship 1 at ``p1`` with velocity ``v1`` and each ship
    at ``p2`` (n, 2) with ``v2`` (n, 2); see the module doc (TCPA may be negative)."""
    dp = np.asarray(p2, float).reshape(-1, 2) - np.asarray(p1, float).reshape(1, 2)
    dv = np.asarray(v2, float).reshape(-1, 2) - np.asarray(v1, float).reshape(1, 2)
    dv2 = np.einsum("ij,ij->i", dv, dv)
    w1 = np.asarray(v1, float).reshape(1, 2)
    w2 = np.asarray(v2, float).reshape(-1, 2)
    speed2 = np.maximum(np.einsum("ij,ij->i", w1, w1), np.einsum("ij,ij->i", w2, w2))
    with np.errstate(invalid="ignore", divide="ignore"):
        # any relative motion beyond the velocities' rounding has its closest point (however
        # far in time: a threshold in m/s would call two ships closing at a micrometre a
        # second apart for good)
        t = np.where(dv2 > REL_ROUNDING ** 2 * speed2,
                     -np.einsum("ij,ij->i", dp, dv) / dv2, 0.0)
    closest = dp + dv * t[:, None]
    return np.hypot(closest[:, 0], closest[:, 1]), t


def hull(x: float, y: float, heading: float, length: float, beam: float) -> shapely.Polygon:
    """A ship's hull: a ``length`` x ``beam`` rectangle (m) centred on (x, y), turned to
    ``heading`` (rad)."""
    c, s = math.cos(heading), math.sin(heading)
    hl, hb = 0.5 * length, 0.5 * beam
    corners = [(hl, hb), (-hl, hb), (-hl, -hb), (hl, -hb)]
    return shapely.Polygon([(x + a * c - b * s, y + a * s + b * c) for a, b in corners])


def hull_distance(a: tuple[float, float, float, float, float],
                  b: tuple[float, float, float, float, float]) -> float:
    """Least distance (m) between two hulls given as (x, y, heading, length, beam); 0 where
    they touch or overlap."""
    return float(shapely.distance(hull(*a), hull(*b)))


def relative_bearing(own_xy: np.ndarray, own_heading: float, other_xy: np.ndarray
                     ) -> np.ndarray:
    """Bearing (deg, clockwise from own ship's bow, 0-360) of each of ``other_xy`` (n, 2)
    seen from ``own_xy`` heading ``own_heading`` (rad, counter-clockwise from +x)."""
    d = np.asarray(other_xy, float).reshape(-1, 2) - np.asarray(own_xy, float).reshape(1, 2)
    bearing = np.arctan2(d[:, 1], d[:, 0])
    return np.degrees(own_heading - bearing) % 360.0
