"""The per-motion loops behind the OMPL callbacks, on straight and curved motions over a tiled
grid.

OMPL calls a motion validator and an objective hundreds of thousands of times per second of
planning, one motion at a time, so the loop along a motion is what a planner's tree size
depends on. Both loops are written once, over flat *tables*; with numba installed (the
``fast`` extra) they are compiled (ahead of time into a cached extension module,
:mod:`garsa_ompl.field.aot`, else by numba's JIT), otherwise they run as plain Python over lists.
Every version computes the same numbers.

A table is a tiled node grid (the layout of :class:`~garsa_ompl.field.WidthField`): square
tiles of ``T`` cells (``T + 1`` nodes a side, neighbours sharing their edge nodes) are stored
only where the field was computed; the others are off the grid. Layout, all float64:

* ``table[0:HEADER]``: ``T + 1``, ``T``, ``x0``, ``y0``, ``1 / res``, four kernel parameters
  (``P0 .. P3``), tiles across, tiles up, values per node, offset of the node data;
* then one entry per tile position (row-major, ``tj * tiles_across + ti``): the stored tile's
  number, or -1;
* then the nodes, tile after tile, row-major inside a tile, ``values per node`` each.

Node ``(i, j)`` of the whole grid is at ``(x0 + i res, y0 + j res)`` metres; values between
nodes are bilinear.

Curved motions (Dubins and Reeds-Shepp, :mod:`garsa_ompl.field.curves`) choose their word once
per motion and then walk along it by arc length: the same sphere tracing and the same midpoint
integral as the straight ones. An arc is never shorter than its chord, so a step that is safe
along a chord is safe along the arc.
"""

from __future__ import annotations

import importlib
import importlib.util
import math
import os
import threading
import types
from pathlib import Path
from typing import Any

import numpy as np

from . import curves
from .curves import curve_word, point_on, segment, word_length

#: Index of the first tile-index entry in a table; the header before it holds the layout.
HEADER = 16
#: Header slots of the four kernel parameters.
P0, P1, P2, P3 = 5, 6, 7, 8


def locate(table: Any, x: float, y: float) -> tuple[int, float, float]:
    """Index of the lower-left node of the cell holding (x, y) m, and the position (tx, ty)
    in [0, 1) inside the cell; index -1 off the grid."""
    gx = (x - table[2]) * table[4]
    gy = (y - table[3]) * table[4]
    if not (gx >= 0.0 and gy >= 0.0):  # also false for NaN
        return -1, 0.0, 0.0
    i = int(gx)
    j = int(gy)
    t = int(table[1])
    ti = i // t
    tj = j // t
    ntx = int(table[9])
    if ti >= ntx or tj >= int(table[10]):
        return -1, 0.0, 0.0
    tile = int(table[HEADER + tj * ntx + ti])
    if tile < 0:
        return -1, 0.0, 0.0
    n1 = int(table[0])
    k = int(table[12]) + int(table[11]) * (tile * n1 * n1 + (j - tj * t) * n1 + (i - ti * t))
    return k, gx - i, gy - j


def value_at(table: Any, x: float, y: float, outside: float) -> float:
    """Bilinear value at (x, y) m of a one-value-per-node table; ``outside`` off the grid."""
    k, tx, ty = locate(table, x, y)
    if k < 0:
        return outside
    row = int(table[0])
    a = table[k]
    b = table[k + 1]
    c = table[k + row]
    d = table[k + row + 1]
    return (a + (b - a) * tx) * (1.0 - ty) + (c + (d - c) * tx) * ty


def margin_at(table: Any, x: float, y: float) -> float:
    """Bilinear margin (m) at (x, y) m from a ``margin_table``; -inf off the grid."""
    return value_at(table, x, y, -math.inf)


def trace_step(table: Any, margin: float) -> float:
    """How far (m) a point with ``margin`` m may move before the next check: ``margin /
    slope`` (a field of slope at most ``slope`` cannot cross zero sooner), clipped to
    [min_step, max_step]."""
    step = margin / table[P2]
    if step < table[P0]:
        return table[P0]
    return table[P1] if step > table[P1] else step


def trace_straight(table: Any, x1: float, y1: float, x2: float, y2: float) -> bool:
    """Sphere tracing from (x1, y1) to (x2, y2) m: True if the margin stays >= 0 on the way.

    ``table`` comes from ``margin_table``. Checks the end point first, then steps from the
    start by ``trace_step``; off the grid is invalid.
    """
    if not (margin_at(table, x2, y2) >= 0.0):
        return False
    return trace_fraction(table, x1, y1, x2, y2) >= 1.0


def trace_fraction(table: Any, x1: float, y1: float, x2: float, y2: float) -> float:
    """The fraction of the motion (x1, y1)-(x2, y2) m known valid by sphere tracing: 1.0 when
    the margin stays >= 0 all the way to a valid end point, else the position of the last
    valid check (0.0 when the start itself is invalid)."""
    end_ok = margin_at(table, x2, y2) >= 0.0
    dx = x2 - x1
    dy = y2 - y1
    length = math.hypot(dx, dy)
    t = 0.0
    x = x1
    y = y1
    last = 0.0
    while True:
        m = margin_at(table, x, y)
        if not (m >= 0.0):
            return last
        last = t
        if length == 0.0:
            return 1.0 if end_ok else 0.0
        t += trace_step(table, m) / length
        if t >= 1.0:
            return 1.0 if end_ok else last
        x = x1 + dx * t
        y = y1 + dy * t


def integrand_step(table: Any, x: float, y: float, run: float,
                   rest: float) -> tuple[float, float]:
    """One midpoint step of the integral in an ``integrand_table``: the midpoint (x, y) m of a
    step of ``run`` m with ``rest`` m left from the step's start. Returns the step's cost and
    its length, which is longer than ``run`` (up to ``rest``) where ``zone`` says the integrand
    is exactly ``base`` all round: every point within ``zone`` of the midpoint costs ``base``.
    Off the grid the integrand is ``outside``."""
    k, tx, ty = locate(table, x, y)
    if k < 0:
        return table[P1] * run, run
    row = 2 * int(table[0])  # f at k, zone at k + 1 (interleaved)
    za = table[k + 1]
    zb = table[k + 3]
    zc = table[k + row + 1]
    zd = table[k + row + 3]
    free = (za + (zb - za) * tx) * (1.0 - ty) + (zc + (zd - zc) * tx) * ty - table[P3]
    if free > run:
        run = 0.5 * run + free
        if run > rest:
            run = rest
        return table[P0] * run, run
    fa = table[k]
    fb = table[k + 2]
    fc = table[k + row]
    fd = table[k + row + 2]
    return ((fa + (fb - fa) * tx) * (1.0 - ty) + (fc + (fd - fc) * tx) * ty) * run, run


def free_at(table: Any, x: float, y: float) -> float:
    """How far (m) from (x, y) m the integrand of an ``integrand_table`` is ``base`` all
    round: the bilinear ``zone`` less its slack (-inf off the grid)."""
    k, tx, ty = locate(table, x, y)
    if k < 0:
        return -math.inf
    row = 2 * int(table[0])
    za = table[k + 1]
    zb = table[k + 3]
    zc = table[k + row + 1]
    zd = table[k + row + 3]
    return (za + (zb - za) * tx) * (1.0 - ty) + (zc + (zd - zc) * tx) * ty - table[P3]


def integrate_straight(table: Any, x1: float, y1: float, x2: float, y2: float) -> float:
    """Integral along the segment (x1, y1)-(x2, y2) m of the integrand in ``table``.

    ``table`` comes from ``integrand_table``: the bilinear integrand ``f`` (per metre) and
    ``zone``, a lower bound (m) of the distance to the nearest point where ``f`` exceeds
    ``base``, before its interpolation slack. Midpoint rule at ``step`` m, by
    ``integrand_step``.
    """
    dx = x2 - x1
    dy = y2 - y1
    length = math.hypot(dx, dy)
    if length == 0.0:
        return 0.0
    step = table[P2]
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


def on_segment(turn: int, length: float, xs: float, ys: float, cs: float, ss: float,
               phs: float, rho: float, a: float) -> tuple[float, float]:
    """:func:`~garsa_ompl.field.curves.point_on`'s position, the same numbers, with the
    segment's start heading's cosine ``cs`` and sine ``ss`` given (a walk computes them once
    per segment, not once per step)."""
    if turn == 9:
        return xs, ys
    v = a / rho if length >= 0.0 else -a / rho
    if turn == 0:
        return xs + v * rho * cs, ys + v * rho * ss
    if turn == 1:
        phi = phs + v
        return xs + rho * (math.sin(phi) - ss), ys + rho * (cs - math.cos(phi))
    phi = phs - v
    return xs + rho * (ss - math.sin(phi)), ys + rho * (math.cos(phi) - cs)


def advance(word: float, l0: float, l1: float, l2: float, l3: float, l4: float, rho: float,
            k: int, turn: int, seg: float, xs: float, ys: float, phs: float, s0: float,
            s1: float, at: float) -> tuple[int, int, float, float, float, float, float, float,
                                           float, float]:
    """A walk along a word moved on to the segment that holds arc length ``at``: from
    segment ``k`` (``turn``, signed length ``seg``, starting at pose (xs, ys, phs) and arc
    length ``s0``, ending at ``s1``) to the new one, its start and end, and the cosine and sine
    of its start heading."""
    while at > s1 and k < 4:
        xs, ys, phs = point_on(turn, seg, xs, ys, phs, rho, s1 - s0)
        k += 1
        turn, seg = segment(word, l0, l1, l2, l3, l4, k)
        s0 = s1
        s1 = s0 + abs(seg) * rho
    return k, turn, seg, xs, ys, phs, s0, s1, math.cos(phs), math.sin(phs)


def trace_curve(table: Any, kind: int, rho: float, x1: float, y1: float, yaw1: float,
                x2: float, y2: float, yaw2: float) -> float:
    """The fraction (of its length) of the curve of ``kind`` (``curves.DUBINS`` or
    ``curves.REEDS_SHEPP``, turning radius ``rho``) from pose 1 to pose 2 known valid by
    sphere tracing along its arc length: as :func:`trace_fraction` for a straight motion.
    The word is chosen once; the walk goes segment by segment, one sine and cosine a step."""
    end_ok = margin_at(table, x2, y2) >= 0.0
    word, l0, l1, l2, l3, l4 = curve_word(kind, x1, y1, yaw1, x2, y2, yaw2, rho)
    length = word_length(l0, l1, l2, l3, l4) * rho
    if length == 0.0:
        return 1.0 if end_ok and margin_at(table, x1, y1) >= 0.0 else 0.0
    # the segment being walked: its index, turn, signed length, start pose, arc span
    k = 0
    turn, seg = segment(word, l0, l1, l2, l3, l4, 0)
    xs, ys, phs = x1, y1, yaw1
    cs = math.cos(phs)
    ss = math.sin(phs)
    s0 = 0.0
    s1 = abs(seg) * rho
    s = 0.0
    x = x1
    y = y1
    last = 0.0
    while True:
        m = margin_at(table, x, y)
        if not (m >= 0.0):
            return last / length
        last = s
        s += trace_step(table, m)
        if s >= length:
            return 1.0 if end_ok else last / length
        if s > s1 and k < 4:
            k, turn, seg, xs, ys, phs, s0, s1, cs, ss = advance(
                word, l0, l1, l2, l3, l4, rho, k, turn, seg, xs, ys, phs, s0, s1, s)
        x, y = on_segment(turn, seg, xs, ys, cs, ss, phs, rho, s - s0)


def integrate_curve(table: Any, kind: int, rho: float, x1: float, y1: float, yaw1: float,
                    x2: float, y2: float, yaw2: float) -> float:
    """Integral along the curve of ``kind`` from pose 1 to pose 2 of the integrand in
    ``table``: :func:`integrate_straight`'s midpoint rule and jumps, along the arc, walked
    segment by segment as in :func:`trace_curve`. A point at arc length ``s`` lies within
    ``s`` of the start and ``length - s`` of the goal, so where the free distances at the two
    ends add up to the length, the whole curve is free: its cost is ``base`` times its
    length, without a walk."""
    word, l0, l1, l2, l3, l4 = curve_word(kind, x1, y1, yaw1, x2, y2, yaw2, rho)
    length = word_length(l0, l1, l2, l3, l4) * rho
    if length == 0.0:
        return 0.0
    if free_at(table, x1, y1) + free_at(table, x2, y2) >= length:
        return table[P0] * length
    step = table[P2]
    k = 0
    turn, seg = segment(word, l0, l1, l2, l3, l4, 0)
    xs, ys, phs = x1, y1, yaw1
    cs = math.cos(phs)
    ss = math.sin(phs)
    s0 = 0.0
    s1 = abs(seg) * rho
    total = 0.0
    s = 0.0
    while s < length:
        run = step if step < length - s else length - s
        mid = s + 0.5 * run
        if mid > s1 and k < 4:
            k, turn, seg, xs, ys, phs, s0, s1, cs, ss = advance(
                word, l0, l1, l2, l3, l4, rho, k, turn, seg, xs, ys, phs, s0, s1, mid)
        x, y = on_segment(turn, seg, xs, ys, cs, ss, phs, rho, mid - s0)
        cost, run = integrand_step(table, x, y, run, length - s)
        total += cost
        s += run
    return total


#: numba signatures of the kernels by name (``table`` is a contiguous float64 array); the
#: curves' functions are compiled with them.
SIGNATURES = {
    "locate": "Tuple((i8, f8, f8))(f8[::1], f8, f8)",
    "value_at": "f8(f8[::1], f8, f8, f8)",
    "margin_at": "f8(f8[::1], f8, f8)",
    "trace_step": "f8(f8[::1], f8)",
    "trace_fraction": "f8(f8[::1], f8, f8, f8, f8)",
    "trace_straight": "b1(f8[::1], f8, f8, f8, f8)",
    "integrand_step": "UniTuple(f8, 2)(f8[::1], f8, f8, f8, f8)",
    "free_at": "f8(f8[::1], f8, f8)",
    "on_segment": "UniTuple(f8, 2)(i8, f8, f8, f8, f8, f8, f8, f8, f8)",
    "advance": "Tuple((i8, i8, f8, f8, f8, f8, f8, f8, f8, f8))"
               "(f8, f8, f8, f8, f8, f8, f8, i8, i8, f8, f8, f8, f8, f8, f8, f8)",
    "integrate_straight": "f8(f8[::1], f8, f8, f8, f8)",
    "trace_curve": "f8(f8[::1], i8, f8, f8, f8, f8, f8, f8, f8)",
    "integrate_curve": "f8(f8[::1], i8, f8, f8, f8, f8, f8, f8, f8)",
    **curves.SIGNATURES,
}
#: The kernels by name.
NAMES = tuple(SIGNATURES)
#: The pure-Python kernels (this module's own functions, which call each other), always
#: available; the tests compare the compiled ones against them.
PYTHON: dict[str, Any] = {name: globals().get(name) or getattr(curves, name)
                          for name in NAMES}


def _compiled() -> dict[str, Any] | None:
    """Compiled copies of the kernels: the ahead-of-time extension module
    (:mod:`garsa_ompl.field.aot`, built on first use), else numba's JIT copies bound to a namespace
    of their own in which every kernel name leads to its compiled copy (so that they call
    each other compiled), leaving this module's names as they are; None without numba (or
    with GARSA_OMPL_NO_NUMBA=1)."""
    global ENGINE
    if os.environ.get("GARSA_OMPL_NO_NUMBA", "") not in ("", "0"):
        return None
    from . import aot

    try:
        source = "".join(Path(f).read_text(encoding="utf-8")
                         for f in (__file__, curves.__file__))
    except OSError:
        source = None
    ahead = aot.load(__name__, source, SIGNATURES) if source is not None else None
    if ahead is not None:
        ENGINE = "aot"
        return ahead
    try:
        import numba
    except ImportError:  # the `fast` extra is not installed: plain Python
        return None
    ENGINE = "jit"
    return aot.bound_copies({name: PYTHON[name] for name in NAMES}, compile_namespace(),
                            numba.njit(cache=True, nogil=True))


def compile_namespace() -> dict[str, Any]:
    """The globals the kernels are compiled in: this module's (its ``__name__`` too, which
    numba's cache rebuilds a kernel's environment from) and the curves' functions and
    constants (compiled with them)."""
    own = {k: v for k, v in vars(curves).items() if not k.startswith("__")}
    return {**own, **globals()}


def _numba_wanted() -> bool:
    """Whether numba is installed and not switched off (GARSA_OMPL_NO_NUMBA=1), without
    importing it."""
    if os.environ.get("GARSA_OMPL_NO_NUMBA", "") not in ("", "0"):
        return False
    return importlib.util.find_spec("numba") is not None


#: Whether the kernels run compiled (numba installed and not switched off).
COMPILED = _numba_wanted()
#: How they run once warmed: "aot" (the ahead-of-time module), "jit" (numba's JIT) or
#: "python".
ENGINE = "python"
#: The kernels to call: compiled where numba is installed, else the pure ones
#: (``kernels.fast.trace_straight(table, x1, y1, x2, y2)``; tables from :func:`make_table`
#: only). Bound on first use (or by :func:`warm_up`): the ahead-of-time module loads in a
#: millisecond; numba's JIT takes ~0.6 s (import, LLVM, its cache), which
#: :func:`warm_up_in_background` overlaps with reading the map.
fast: types.SimpleNamespace


def __getattr__(name: str) -> Any:
    if name == "fast":
        warm_up()
        return globals()["fast"]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def make_table(tile_index: np.ndarray, values: np.ndarray, x0: float, y0: float, res: float,
               params: tuple[float, ...] = ()) -> Any:
    """A kernel table from a tiled grid: ``tile_index`` (tiles up, tiles across; -1 where no
    tile), ``values`` (tiles, T + 1, T + 1[, values per node]) and up to four parameters."""
    nty, ntx = tile_index.shape
    ntiles, n1 = values.shape[0], values.shape[1]
    width = 1 if values.ndim == 3 else values.shape[3]
    offset = HEADER + ntx * nty
    out = np.zeros(offset + values.size)
    out[:P0] = [n1, n1 - 1, x0, y0, 1.0 / res]
    out[P0:P0 + len(params)] = params
    out[9:13] = [ntx, nty, width, offset]
    out[HEADER:offset] = tile_index.ravel()
    out[offset:] = np.ascontiguousarray(values, dtype=np.float64).ravel()
    assert ntiles == 0 or int(tile_index.max()) < ntiles
    return out if COMPILED else out.tolist()


_WARM = False
_WARMING: threading.Thread | None = None


def warm_up_in_background(preload: tuple[str, ...] = ()) -> None:
    """Start :func:`warm_up` on a daemon thread (importing numba and loading the kernels from
    its cache takes ~0.5 s, which can overlap reading the map); :func:`warm_up` then waits for
    it. The modules named in ``preload`` are imported on that thread first."""
    global _WARMING
    if _WARM or _WARMING is not None:
        return

    def work() -> None:
        for name in preload:
            importlib.import_module(name)
        _warm()

    _WARMING = threading.Thread(target=work, name="garsa-kernels", daemon=True)
    _WARMING.start()


def warm_up() -> None:
    """Compile (or load from numba's cache) every kernel now, on a tiny table, so that the
    first real call inside a planning budget costs nothing extra."""
    if _WARMING is not None:
        _WARMING.join()
    _warm()


def _warm() -> None:
    global _WARM, COMPILED, fast
    if _WARM:
        return
    compiled = _compiled() if COMPILED else None
    if compiled is None:  # no numba, or it failed to import: the pure kernels
        COMPILED = False
        fast = types.SimpleNamespace(**PYTHON)
        _WARM = True
        return
    ready = types.SimpleNamespace(**compiled)
    index = np.zeros((1, 1))
    one = make_table(index, np.ones((1, 3, 3)), 0.0, 0.0, 1.0, (0.1, 10.0, 2.2))
    two = make_table(index, np.ones((1, 3, 3, 2)), 0.0, 0.0, 1.0, (0.1, 10.0, 1.0, 0.0))
    ready.trace_straight(one, 0.1, 0.1, 1.5, 1.5)
    ready.trace_fraction(one, 0.1, 0.1, 1.5, 1.5)
    ready.value_at(one, 0.5, 0.5, 0.0)
    ready.integrate_straight(two, 0.1, 0.1, 1.5, 1.5)
    fast = ready  # bound only once every kernel is loaded: a reader never sees it half-warm
    _WARM = True
