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
import types
from typing import Any

import numpy as np

#: Index of the first grid value in a table; the header before it holds the parameters.
HEADER = 16


def margin_at(table: Any, x: float, y: float) -> float:
    """Bilinear margin (m) at (x, y) m from a ``margin_table``; -inf off the grid."""
    nx = int(table[0])
    gx = (x - table[2]) * table[4]
    gy = (y - table[3]) * table[4]
    if gx < 0.0 or gy < 0.0:
        return -math.inf
    i = int(gx)
    j = int(gy)
    if i >= nx - 1 or j >= int(table[1]) - 1:
        return -math.inf
    tx = gx - i
    ty = gy - j
    k = HEADER + j * nx + i
    a = table[k]
    b = table[k + 1]
    c = table[k + nx]
    d = table[k + nx + 1]
    return (a + (b - a) * tx) * (1.0 - ty) + (c + (d - c) * tx) * ty


def trace_step(table: Any, margin: float) -> float:
    """How far (m) a point with ``margin`` m may move before the next check: ``margin /
    slope`` (a field of slope at most ``slope`` cannot cross zero sooner), clipped to
    [min_step, max_step]."""
    step = margin / table[7]
    if step < table[5]:
        return table[5]
    return table[6] if step > table[6] else step


def trace_straight(table: Any, x1: float, y1: float, x2: float, y2: float) -> bool:
    """Sphere tracing from (x1, y1) to (x2, y2) m: True if the margin stays >= 0 on the way.

    ``table`` comes from ``margin_table``. Checks the end point first, then steps from the
    start by ``trace_step``; off the grid is invalid.
    """
    if margin_at(table, x2, y2) < 0.0:
        return False
    dx = x2 - x1
    dy = y2 - y1
    length = math.hypot(dx, dy)
    t = 0.0
    x = x1
    y = y1
    while True:
        m = margin_at(table, x, y)
        if m < 0.0:
            return False
        if length == 0.0:
            return True
        t += trace_step(table, m) / length
        if t >= 1.0:
            return True
        x = x1 + dx * t
        y = y1 + dy * t


def integrand_step(table: Any, x: float, y: float, run: float,
                   rest: float) -> tuple[float, float]:
    """One midpoint step of the integral in an ``integrand_table``: the midpoint (x, y) m of a
    step of ``run`` m with ``rest`` m left from the step's start. Returns the step's cost and
    its length, which is longer than ``run`` (up to ``rest``) where ``zone`` says the integrand
    is exactly ``base`` all round: every point within ``zone`` of the midpoint costs ``base``.
    Off the grid the integrand is ``outside``."""
    nx = int(table[0])
    gx = (x - table[2]) * table[4]
    gy = (y - table[3]) * table[4]
    if gx < 0.0 or gy < 0.0:
        return table[6] * run, run
    i = int(gx)
    j = int(gy)
    if i >= nx - 1 or j >= int(table[1]) - 1:
        return table[6] * run, run
    tx = gx - i
    ty = gy - j
    row = 2 * nx
    k = HEADER + 2 * (j * nx + i)  # f at k, zone at k + 1 (interleaved)
    za = table[k + 1]
    zb = table[k + 3]
    zc = table[k + row + 1]
    zd = table[k + row + 3]
    free = (za + (zb - za) * tx) * (1.0 - ty) + (zc + (zd - zc) * tx) * ty - table[8]
    if free > run:
        run = 0.5 * run + free
        if run > rest:
            run = rest
        return table[5] * run, run
    fa = table[k]
    fb = table[k + 2]
    fc = table[k + row]
    fd = table[k + row + 2]
    return ((fa + (fb - fa) * tx) * (1.0 - ty) + (fc + (fd - fc) * tx) * ty) * run, run


def integrate_straight(table: Any, x1: float, y1: float, x2: float, y2: float) -> float:
    """Integral along the segment (x1, y1)-(x2, y2) m of the integrand in ``table``.

    ``table`` comes from ``integrand_table``: the bilinear integrand ``f`` (per metre) and
    ``zone``, the distance (m) to the nearest node where ``f`` exceeds ``base``, less its
    interpolation slack. Midpoint rule at ``step`` m, by ``integrand_step``.
    """
    dx = x2 - x1
    dy = y2 - y1
    length = math.hypot(dx, dy)
    if length == 0.0:
        return 0.0
    step = table[7]
    inv_len = 1.0 / length
    total = 0.0
    s = 0.0
    while s < length:
        run = step if step < length - s else length - s
        t = (s + 0.5 * run) * inv_len
        cost, run = integrand_step(table, x1 + dx * t, y1 + dy * t, run, length - s)
        total += cost
        s += run
    return total


# Pure-Python versions, always available (tests compare the compiled ones against them):
# bound to a snapshot of this module's names, so that they keep calling each other, not the
# compiled pieces that replace the module's names below.
_PURE = dict(globals())


def _python(f: Any) -> Any:
    return types.FunctionType(f.__code__, _PURE, f.__name__, f.__defaults__)


margin_at_py = _python(margin_at)
trace_step_py = _python(trace_step)
trace_straight_py = _python(trace_straight)
integrand_step_py = _python(integrand_step)
integrate_straight_py = _python(integrate_straight)

COMPILED = False
if os.environ.get("GARSA_OMPL_NO_NUMBA", "") in ("", "0"):
    try:
        import numba
    except ImportError:  # the `fast` extra is not installed: plain Python
        pass
    else:
        _jit = numba.njit(cache=True, nogil=True)
        # the module's own functions, whose names now lead to the compiled pieces
        margin_at = _jit(margin_at)
        trace_step = _jit(trace_step)
        integrand_step = _jit(integrand_step)
        trace_straight = _jit(trace_straight)
        integrate_straight = _jit(integrate_straight)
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
