"""The GARSA route as a planner answer: the SPI-best route as a valid polyline.

A Python subclass of ``ompl.base.Planner`` is called by OMPL in these bindings (OMPL 2.0.1,
nanobind), but ``ProblemDefinition.addSolutionPath`` takes ownership of a Python-made
``PathGeometric`` that Python also owns, and the process aborts with a double free when either
lets go (seen here: "munmap_chunk(): invalid pointer" when the problem is dropped, "double free
or corruption" at exit when both are kept). So GARSA does not register as an OMPL planner; the
closest equivalent is ``plan(..., planner="GARSA")``, which answers the same problem (same
space, validity checker and motion validator, same evaluator) with the route's polyline, and
the benchmark scripts run it side by side with the OMPL planners.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from ompl import base as ob


def valid_simplification(si: Any, xy: np.ndarray, tolerance: float = 20.0) -> np.ndarray | None:
    """Fewest-vertex Douglas-Peucker version of a polyline (in the space's units) whose legs
    pass ``si``'s motion checks (``tolerance`` halved until they do, nine times at most);
    None when even the dense polyline fails."""
    import shapely

    line = shapely.LineString(np.asarray(xy, float))
    path_xy = np.asarray(xy, float)
    tol = tolerance
    scratch = [si.allocState(), si.allocState()]
    while tol >= tolerance / 512:
        cand = np.asarray(shapely.simplify(line, tol, preserve_topology=False).coords)
        if _legs_valid(si, cand, scratch):
            return cand
        tol /= 2.0
    return path_xy if _legs_valid(si, path_xy, scratch) else None


def _legs_valid(si: Any, xy: np.ndarray, scratch: list[Any]) -> bool:
    a, b = scratch
    if not isinstance(si.getStateSpace(), ob.RealVectorStateSpace):  # SE2: straight legs
        a.setYaw(0.0)
        b.setYaw(0.0)
    for (x1, y1), (x2, y2) in zip(xy[:-1], xy[1:], strict=True):
        _set(a, x1, y1)
        _set(b, x2, y2)
        if not si.checkMotion(a, b):
            return False
    return True


def _set(state: Any, x: float, y: float) -> None:
    if hasattr(state, "setXY"):
        state.setXY(float(x), float(y))
    else:
        state[0], state[1] = float(x), float(y)
