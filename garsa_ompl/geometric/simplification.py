"""Polylines that pass a space information's motion checks: the fewest-vertex Douglas-Peucker
version of a path whose every leg is a valid motion (straight legs, in the space's units)."""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely
from ompl import base as ob


def valid_simplification(si: Any, xy: np.ndarray, tolerance: float = 20.0) -> np.ndarray | None:
    """Fewest-vertex Douglas-Peucker version of a polyline (in the space's units) whose legs
    pass ``si``'s motion checks (``tolerance`` halved until they do, nine times at most);
    None when even the dense polyline fails."""
    line = shapely.LineString(np.asarray(xy, float))
    path_xy = np.asarray(xy, float)
    tol = tolerance
    scratch = [si.allocState(), si.allocState()]
    while tol >= tolerance / 512:
        cand = np.asarray(shapely.simplify(line, tol, preserve_topology=False).coords)
        if legs_valid(si, cand, scratch):
            return cand
        tol /= 2.0
    return path_xy if legs_valid(si, path_xy, scratch) else None


#: The largest turn (deg) between consecutive legs a returned path keeps, away from its ends.
MAX_TURN_DEG = 150.0


def without_hairpins(si: Any, xy: np.ndarray, unit: float = 1000.0,
                     max_turn_deg: float = MAX_TURN_DEG) -> np.ndarray:
    """``xy`` (local m) with every inner vertex where the path turns by more than
    ``max_turn_deg`` removed wherever the leg that replaces it passes ``si``'s motion checks
    (states in units of ``unit`` m): a path never doubles back on itself where the water
    lets it go straight on; a hairpin the water forces stays."""
    xy = np.asarray(xy, float)
    limit = np.radians(max_turn_deg)
    scratch = [si.allocState(), si.allocState()]
    changed = True
    while changed and len(xy) > 2:
        changed = False
        d = np.diff(xy, axis=0)
        h = np.arctan2(d[:, 1], d[:, 0])
        turn = np.abs((np.diff(h) + np.pi) % (2 * np.pi) - np.pi)
        for k in np.argsort(-turn):
            if turn[k] <= limit:
                break
            i = int(k) + 1  # the vertex between legs k and k + 1
            if legs_valid(si, xy[[i - 1, i + 1]] / unit, scratch):
                xy = np.delete(xy, i, axis=0)
                changed = True
                break
    return xy


def legs_valid(si: Any, xy: np.ndarray, scratch: list[Any] | None = None) -> bool:
    """Whether every straight leg of polyline ``xy`` (space units) is a valid motion of
    ``si`` (``scratch``: two states to reuse; Python owns them)."""
    a, b = scratch if scratch is not None else (si.allocState(), si.allocState())
    if not isinstance(si.getStateSpace(), ob.RealVectorStateSpace):  # SE2: straight legs
        a.setYaw(0.0)
        b.setYaw(0.0)
    for (x1, y1), (x2, y2) in zip(xy[:-1], xy[1:], strict=True):
        set_xy(a, x1, y1)
        set_xy(b, x2, y2)
        if not si.checkMotion(a, b):
            return False
    return True


def set_xy(state: Any, x: float, y: float) -> None:
    """Set the position of a RealVector(2) or SE2-like state (space units)."""
    if isinstance(state, ob.SE2StateType):
        state.setXY(float(x), float(y))
    else:
        state[0], state[1] = float(x), float(y)
