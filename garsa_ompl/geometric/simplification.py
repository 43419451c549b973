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
