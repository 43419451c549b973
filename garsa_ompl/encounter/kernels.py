"""The judge's loops, compiled with numba where it is installed.

Every candidate manoeuvre is judged on where own ship would be every few seconds over the
horizon and how far her hull is from each other ship's there, tens of thousands of times in
a replay: where the path bends or the manoeuvre's ramp asks for another speed, own ship's run
is a loop over the samples (:func:`~garsa_ompl.encounter.manoeuvre.own_positions`), and the
hull distances a few dozen small array operations
(:func:`~garsa_ompl.encounter.domain.hull_gap`). Each is written once, over flat sequences:
numba compiles it (ahead of time into a cached extension module, as the field's kernels,
:mod:`garsa_ompl.field.aot`, else by its JIT; ``GARSA_OMPL_NO_NUMBA=1`` switches it off).
Without numba the run loop runs as plain Python over lists and the hull distances as numpy.
The compiled copies compute those numbers bit for bit (the same operations in the same
order, no fast-math; the hulls' cosines and sines are numpy's, their ``hypot`` the C
library's as numpy's is): ``tests/encounter/test_kernels.py`` compares them.
"""

from __future__ import annotations

import math
import os
import threading
from pathlib import Path
from typing import Any

import numpy as np


def first_at_least(a: Any, n: int, x: float) -> int:
    """The first index of sorted ``a`` (its first ``n`` entries) whose value is >= ``x``
    (``bisect_left``)."""
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if a[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    return lo


def first_above(a: Any, n: int, x: float) -> int:
    """The first index of sorted ``a`` (its first ``n`` entries) whose value is > ``x``
    (``bisect_right``)."""
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if x < a[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


def speed_run(times: Any, aside: float, v0: float, v_ramp: float, v1: float, bend_s: Any,
              bend_v2: Any, a_max: float, out: Any) -> None:
    """Own ship's run (m) along a path at each of ``times`` (s, ascending, the first 0),
    written to ``out``: from ``v0`` m/s it changes speed at ``a_max`` m/s^2 towards
    ``v_ramp`` over the first ``aside`` m (a manoeuvre's ramp) and ``v1`` beyond, and
    brakes in time for each bend at arc position ``bend_s`` (m, ascending) to be passed at
    no more than its speed (``bend_v2``, its square); a constant acceleration over each
    step."""
    n = len(times)
    m = len(bend_s)
    a2 = 2.0 * a_max
    brake = 1.0 / max(a2, 1e-9)
    x, v = 0.0, v0
    out[0] = 0.0
    for i in range(1, n):
        h = times[i] - times[i - 1]
        want = v_ramp if x < aside else v1
        if m > 0:  # the bends within braking distance ahead
            lo = first_at_least(bend_s, m, x)
            hi = first_above(bend_s, m, x + v * v * brake + v * h + 10.0)
            for j in range(lo, hi):
                want = min(want, math.sqrt(bend_v2[j] + a2 * max(bend_s[j] - x - v * h, 0.0)))
        dv = min(max(want - v, -a_max * h), a_max * h)
        x += (v + 0.5 * dv) * h
        v += dv
        out[i] = x


def least(a: float, b: float) -> float:
    """The lesser of two numbers, NaN if either is (as ``numpy.minimum``)."""
    return a if a != a or a < b else b


def most(a: float, b: float) -> float:
    """The larger of two numbers, NaN if either is (as ``numpy.maximum``)."""
    return a if a != a or a > b else b


def corner_distance(px: float, py: float, cx: float, cy: float, c: float, s: float,
                    half_l: float, half_b: float) -> float:
    """Signed distance (m, negative inside) from point (px, py) to the rectangle of half
    sides ``half_l`` x ``half_b`` centred at (cx, cy) whose heading has cosine ``c`` and
    sine ``s`` (:func:`~garsa_ompl.encounter.domain.rectangle_distance`, one point)."""
    dx, dy = px - cx, py - cy
    u = abs(dx * c + dy * s) - half_l
    w = abs(-dx * s + dy * c) - half_b
    if u > 0 or w > 0:
        return math.hypot(most(u, 0.0), most(w, 0.0))
    return most(u, w)


def hull_gaps(xa: Any, ya: Any, ca: Any, sa: Any, la: Any, ba: Any, xb: Any, yb: Any,
              cb: Any, sb: Any, lb: Any, bb: Any, out: Any) -> None:
    """:func:`~garsa_ompl.encounter.domain.hull_gap` of every pair (positions m, headings
    by their cosine and sine, lengths and beams m, one of each per pair), written to
    ``out``: the least signed distance of either hull's corners to the other, and a hair
    inside where no corner is inside yet two edges cross."""
    n = len(xa)
    ka = (1.0, -1.0, -1.0, 1.0)
    kb = (1.0, 1.0, -1.0, -1.0)
    ax = [0.0, 0.0, 0.0, 0.0]
    ay = [0.0, 0.0, 0.0, 0.0]
    bx = [0.0, 0.0, 0.0, 0.0]
    by = [0.0, 0.0, 0.0, 0.0]
    for i in range(n):
        hla, hba, hlb, hbb = 0.5 * la[i], 0.5 * ba[i], 0.5 * lb[i], 0.5 * bb[i]
        d1 = math.inf
        d2 = math.inf
        for k in range(4):
            a, b = hla * ka[k], hba * kb[k]
            ax[k] = xa[i] + a * ca[i] - b * sa[i]
            ay[k] = ya[i] + a * sa[i] + b * ca[i]
            a, b = hlb * ka[k], hbb * kb[k]
            bx[k] = xb[i] + a * cb[i] - b * sb[i]
            by[k] = yb[i] + a * sb[i] + b * cb[i]
        for k in range(4):
            e1 = corner_distance(ax[k], ay[k], xb[i], yb[i], cb[i], sb[i], hlb, hbb)
            e2 = corner_distance(bx[k], by[k], xa[i], ya[i], ca[i], sa[i], hla, hba)
            d1 = e1 if k == 0 else least(d1, e1)
            d2 = e2 if k == 0 else least(d2, e2)
        d = least(d1, d2)
        out[i] = d
        reach = 0.5 * (math.hypot(la[i], ba[i]) + math.hypot(lb[i], bb[i])) + 1e-6
        if not (d > -1e-9 and math.hypot(xa[i] - xb[i], ya[i] - yb[i]) <= reach):
            continue
        crossing = False  # an edge of one crossing an edge of the other (a plus)
        for p in range(4):
            rx, ry = ax[(p + 1) % 4] - ax[p], ay[(p + 1) % 4] - ay[p]
            for q in range(4):
                qx, qy = bx[(q + 1) % 4] - bx[q], by[(q + 1) % 4] - by[q]
                wx, wy = bx[q] - ax[p], by[q] - ay[p]
                den = rx * qy - ry * qx
                if abs(den) > 1e-12:
                    t = (wx * qy - wy * qx) / den
                    u = (wx * ry - wy * rx) / den
                    if 0 <= t <= 1 and 0 <= u <= 1:
                        crossing = True
        if crossing:
            out[i] = least(d, -1e-9)


#: numba's signature of each kernel (the ahead-of-time build exports them all).
SIGNATURES: dict[str, str] = {
    "first_at_least": "i8(f8[::1], i8, f8)",
    "first_above": "i8(f8[::1], i8, f8)",
    "speed_run": "void(f8[::1], f8, f8, f8, f8, f8[::1], f8[::1], f8, f8[::1])",
    "least": "f8(f8, f8)",
    "most": "f8(f8, f8)",
    "corner_distance": "f8(f8, f8, f8, f8, f8, f8, f8, f8)",
    "hull_gaps": "void(" + ", ".join(["f8[::1]"] * 13) + ")",
}
#: The kernels by name, as plain Python (they call each other by these names).
PYTHON: dict[str, Any] = {name: globals()[name] for name in SIGNATURES}

_LOCK = threading.Lock()
_COMPILED: dict[str, Any] | None = None
_TRIED = False


def compiled() -> dict[str, Any] | None:
    """The compiled kernels: the ahead-of-time extension module
    (:mod:`garsa_ompl.field.aot`: built once in the background, then loaded without
    importing numba), else numba's JIT copies (from its disk cache after the first run);
    None without numba or with ``GARSA_OMPL_NO_NUMBA=1``."""
    global _COMPILED, _TRIED
    if _TRIED:
        return _COMPILED
    with _LOCK:
        if not _TRIED:
            _COMPILED = _compile()
            _TRIED = True
    return _COMPILED


def _compile() -> dict[str, Any] | None:
    if os.environ.get("GARSA_OMPL_NO_NUMBA", "") not in ("", "0"):
        return None
    from ..field import aot

    try:
        source = Path(__file__).read_text(encoding="utf-8")
    except OSError:
        source = None
    ahead = aot.load(__name__, source, SIGNATURES) if source is not None else None
    if ahead is not None:
        return ahead
    try:
        import numba
    except ImportError:
        return None
    return aot.bound_copies(PYTHON, dict(globals()), numba.njit(cache=True, nogil=True))


def run_along(times: np.ndarray, aside: float, v0: float, v_ramp: float, v1: float,
              bend_s: np.ndarray, bend_v2: np.ndarray, a_max: float) -> np.ndarray:
    """:func:`speed_run` on the fastest engine at hand: the run (m) at each of ``times``."""
    fast = compiled()
    if fast is None:
        out = [0.0] * len(times)
        speed_run(np.asarray(times, float).tolist(), aside, v0, v_ramp, v1,
                  np.asarray(bend_s, float).tolist(), np.asarray(bend_v2, float).tolist(),
                  a_max, out)
        return np.asarray(out)
    arr = np.zeros(len(times))
    fast["speed_run"](np.ascontiguousarray(times, dtype=float), float(aside), float(v0),
                      float(v_ramp), float(v1), np.asarray(bend_s, float),
                      np.asarray(bend_v2, float), float(a_max), arr)
    return arr
