"""The per-motion loops behind the OMPL callbacks, on straight motions over a grid.

OMPL calls a motion validator and an objective hundreds of thousands of times per second of
planning, one motion at a time, so the loop along a motion is what a planner's tree size
depends on. Both loops are written once, over flat row-major grids indexed ``j * nx + i``;
with numba installed (the ``fast`` extra) they are compiled, otherwise they run as plain
Python over lists. Both versions compute the same numbers; ``table`` gives a grid the form the
active version reads fastest.

Grids are node-based: node ``(i, j)`` is at ``(x0 + i / inv, y0 + j / inv)`` metres, values
between nodes are bilinear.
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

#: Index of the first grid value in a table; the header before it holds the parameters.
HEADER = 16


def trace_straight(table: Any, x1: float, y1: float, x2: float, y2: float) -> bool:
    """Sphere tracing from (x1, y1) to (x2, y2) m: True if the margin stays >= 0 on the way.

    ``table`` comes from ``margin_table``. Checks the end point first, then steps from the
    start by ``margin / slope`` (a margin of m metres cannot be crossed sooner by a field of
    slope at most ``slope``), clipped to [min_step, max_step] m; off the grid is invalid.
    """
    nx = int(table[0])
    ny = int(table[1])
    x0 = table[2]
    y0 = table[3]
    inv = table[4]
    min_step = table[5]
    max_step = table[6]
    slope = table[7]
    dx = x2 - x1
    dy = y2 - y1
    length = math.hypot(dx, dy)
    t = 0.0
    x = x2
    y = y2
    first = True
    while True:
        gx = (x - x0) * inv
        gy = (y - y0) * inv
        if gx < 0.0 or gy < 0.0:
            return False
        i = int(gx)
        j = int(gy)
        if i >= nx - 1 or j >= ny - 1:
            return False
        tx = gx - i
        ty = gy - j
        k = HEADER + j * nx + i
        a = table[k]
        b = table[k + 1]
        c = table[k + nx]
        d = table[k + nx + 1]
        m = (a + (b - a) * tx) * (1.0 - ty) + (c + (d - c) * tx) * ty
        if m < 0.0:
            return False
        if first:  # the end point is valid: now walk from the start
            first = False
            x = x1
            y = y1
            continue
        if length == 0.0:
            return True
        step = m / slope
        if step < min_step:
            step = min_step
        elif step > max_step:
            step = max_step
        t += step / length
        if t >= 1.0:
            return True
        x = x1 + dx * t
        y = y1 + dy * t


def integrate_straight(table: Any, x1: float, y1: float, x2: float, y2: float) -> float:
    """Integral along the segment (x1, y1)-(x2, y2) m of the integrand in ``table``.

    ``table`` comes from ``integrand_table``: the bilinear integrand ``f`` (per metre) and
    ``zone``, the distance (m) to the nearest node where ``f`` exceeds ``base``, less its
    interpolation slack. Midpoint rule at ``step`` m; within ``zone`` the integrand is
    exactly ``base``, so the loop jumps across such water in one step. Off the grid the
    integrand is ``outside``.
    """
    nx = int(table[0])
    ny = int(table[1])
    x0 = table[2]
    y0 = table[3]
    inv = table[4]
    base = table[5]
    outside = table[6]
    step = table[7]
    slack = table[8]
    dx = x2 - x1
    dy = y2 - y1
    length = math.hypot(dx, dy)
    if length == 0.0:
        return 0.0
    inv_len = 1.0 / length
    row = 2 * nx
    total = 0.0
    s = 0.0
    while s < length:
        run = step if step < length - s else length - s
        t = (s + 0.5 * run) * inv_len
        gx = (x1 + dx * t - x0) * inv
        gy = (y1 + dy * t - y0) * inv
        if gx < 0.0 or gy < 0.0:
            total += outside * run
            s += run
            continue
        i = int(gx)
        j = int(gy)
        if i >= nx - 1 or j >= ny - 1:
            total += outside * run
            s += run
            continue
        tx = gx - i
        ty = gy - j
        k = HEADER + 2 * (j * nx + i)  # f at k, zone at k + 1 (interleaved)
        za = table[k + 1]
        zb = table[k + 3]
        zc = table[k + row + 1]
        zd = table[k + row + 3]
        free = (za + (zb - za) * tx) * (1.0 - ty) + (zc + (zd - zc) * tx) * ty - slack
        if free > run:
            # every point within `free` of the midpoint costs `base`: jump past them
            run = 0.5 * run + free
            if run > length - s:
                run = length - s
            total += base * run
        else:
            fa = table[k]
            fb = table[k + 2]
            fc = table[k + row]
            fd = table[k + row + 2]
            total += ((fa + (fb - fa) * tx) * (1.0 - ty) + (fc + (fd - fc) * tx) * ty) * run
        s += run
    return total


#: Pure-Python versions, always available (tests compare the compiled ones against them).
trace_straight_py = trace_straight
integrate_straight_py = integrate_straight

COMPILED = False
if os.environ.get("GARSA_OMPL_NO_NUMBA", "") in ("", "0"):
    try:
        import numba
    except ImportError:  # the `fast` extra is not installed: plain Python
        pass
    else:
        _jit = numba.njit(cache=True, nogil=True)
        trace_straight = _jit(trace_straight_py)
        integrate_straight = _jit(integrate_straight_py)
        COMPILED = True


def _finish(header: list[float], data: np.ndarray) -> Any:
    out = np.empty(HEADER + data.size)
    out[:len(header)] = header
    out[len(header):HEADER] = 0.0
    out[HEADER:] = data
    return out if COMPILED else out.tolist()


def margin_table(margin: np.ndarray, x0: float, y0: float, res: float, min_step: float,
                 max_step: float, slope: float) -> Any:
    """The table ``trace_straight`` reads: a node grid of margins (m; < 0 invalid)."""
    ny, nx = margin.shape
    return _finish([nx, ny, x0, y0, 1.0 / res, min_step, max_step, slope],
                   np.ascontiguousarray(margin, dtype=np.float64).ravel())


def integrand_table(f: np.ndarray, zone: np.ndarray, x0: float, y0: float, res: float,
                    base: float, outside: float, step: float, slack: float) -> Any:
    """The table ``integrate_straight`` reads: integrand and free-zone node grids, interleaved."""
    ny, nx = f.shape
    both = np.stack([np.asarray(f, np.float64), np.asarray(zone, np.float64)], axis=-1)
    return _finish([nx, ny, x0, y0, 1.0 / res, base, outside, step, slack], both.ravel())
