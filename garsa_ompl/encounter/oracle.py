"""What own ship could keep from the traffic of a replay with the future known: bounds.

A replay's other ships sail their recorded tracks and do not react to own ship. Whether a
passage can keep a distance from all of them is then a question about the tracks alone,
answered here by a forward search in time on a grid of ``cell`` m every ``step`` s: the
cells own ship's centre may be in at each step, carried forward from the start until one
within ``end_radius`` m of the goal is reached (the loop's arrival) or ``t_max`` passes, one
set per distance tried. Within ``end_radius`` of the start and the goal no distance is asked
(own ship leaves and arrives at berths beside other ships; the replay's own figure is taken
past the ends). The other ships' hulls are the ones the product judges: rectangles of
length and beam about the reported position, at the reported heading.

Two searches, one each side of the truth:

* **relaxed** (an upper bound): own ship is the disc of its half beam (which its hull
  contains), its centre moving at up to ``speed`` m/s in any direction, starting, stopping
  and turning at once; a cell is reached where *some* point of it may be (a step reaches
  every cell whose centre is within the step's run and a cell's diagonal), it is water where
  some point of it is afloat, and it keeps a distance ``D`` at a step where its centre is
  ``D`` + the half beam - half a diagonal from every hull (between steps nothing is asked).
  What no relaxed passage keeps, no passage of the real ship keeps: a target above it
  cannot be met on that traffic by any planner. The cells' rounding lets the relaxed ship
  gain up to a diagonal a step: it sails at most ``speed`` x (1 + 1.41 ``cell`` /
  (``speed`` ``step``)).
* **sure** (a lower bound for a ship that can change her velocity at once): own ship is the
  disc of her half diagonal (which holds her hull at any heading), her centre moving from
  cell centre to cell centre at most ``speed`` x ``step`` m a step, each centre ``clearance``
  + half a step's run from the shore (so the straight legs between keep ``clearance``), and
  ``D`` + the half diagonal + half of what the two ships run in a step from every hull
  (so it holds between steps too). A distance it keeps is kept by a passage of straight legs
  sailed at up to ``speed``: a real ship, which accelerates and turns at finite rates, may
  keep less. (Between steps the other ships' hulls are taken to move with their centres,
  not to turn; :func:`sailed_distance` checks a passage found at every second with the
  exact hulls.)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from ..errors import ParameterError
from ..water.waterway import Waterway
from .targets import Target
from .verdict import hulls

#: The distances (m) tried by default.
DISTANCES_M = (0.0, 25.0, 50.0, 75.0, 100.0, 125.0, 150.0, 175.0, 200.0, 250.0, 300.0)
#: The largest grid searched (cells): a larger one is refused, not swapped to disk.
MAX_CELLS = 40_000_000


@dataclass(frozen=True)
class OracleResult:
    """Per distance tried (m, ascending), the earliest arrival (s) that keeps it, None where
    no passage within the time allowed does; the largest kept (m, -inf where none), and
    the grid's cell (m) and step (s), and with ``path`` one passage."""

    distances_m: tuple[float, ...]
    arrival_s: tuple[float | None, ...]
    cell_m: float
    step_s: float
    #: a passage keeping the last distance tried, where it arrives: (t s, x m, y m) rows,
    #: one a step (with ``path=True``)
    path: np.ndarray | None = None

    @property
    def best_m(self) -> float:
        """The largest distance (m) some passage keeps (``-inf`` where none arrives)."""
        kept = [d for d, a in zip(self.distances_m, self.arrival_s, strict=True)
                if a is not None]
        return max(kept, default=-math.inf)


def hull_distance_grid(x: np.ndarray, y: np.ndarray, cx: float, cy: float, heading: float,
                       length: float, beam: float) -> np.ndarray:
    """Distance (m, 0 inside) from points (``x``, ``y``, any shape) to the rectangle of
    ``length`` x ``beam`` m centred at (``cx``, ``cy``) along ``heading`` (rad)."""
    c, s = math.cos(heading), math.sin(heading)
    dx, dy = x - cx, y - cy
    u = np.maximum(np.abs(dx * c + dy * s) - 0.5 * length, 0.0)
    w = np.maximum(np.abs(dy * c - dx * s) - 0.5 * beam, 0.0)
    return np.hypot(u, w)


def _moves(reach: float) -> list[tuple[int, int]]:
    """The cell offsets (rows, columns) whose centres are within ``reach`` cells."""
    r = int(math.floor(reach))
    return [(i, j) for i in range(-r, r + 1) for j in range(-r, r + 1)
            if i * i + j * j <= reach * reach]


def _dilate(a: np.ndarray, moves: list[tuple[int, int]]) -> np.ndarray:
    """Every cell of the last two axes of ``a`` within one of ``moves`` of a True one."""
    out = np.zeros_like(a)
    ny, nx = a.shape[-2:]
    for i, j in moves:
        if abs(i) >= ny or abs(j) >= nx:  # (beyond a grid this small)
            continue
        ys, yd = (slice(0, ny - i), slice(i, ny)) if i >= 0 else (slice(-i, ny),
                                                                   slice(0, ny + i))
        xs, xd = (slice(0, nx - j), slice(j, nx)) if j >= 0 else (slice(-j, nx),
                                                                   slice(0, nx + j))
        out[..., yd, xd] |= a[..., ys, xs]
    return out


def best_distance(water: Waterway, start: tuple[float, float], goal: tuple[float, float],
                  targets: Sequence[Target], length: float, beam: float, speed: float,
                  t_max: float, distances: Sequence[float] = DISTANCES_M, cell: float = 25.0,
                  step: float = 5.0, end_radius: float = 0.0, sure: bool = False,
                  clearance: float = 0.0, path: bool = False) -> OracleResult:
    """The earliest arrival keeping each of ``distances`` (m, hull to hull) from every
    target, in the relaxed search of the module doc (``sure``: the sure one): own ship of
    ``length`` x ``beam`` m at up to ``speed`` m/s from ``start`` at time 0 to within
    ``end_radius`` m of ``goal`` (local m) by ``t_max`` s, on a grid of ``cell`` m every
    ``step`` s; ``clearance`` (m): what the sure search keeps from the shore; ``path``: also
    one passage keeping the largest distance tried (each step's cells kept, packed: an
    eighth of a byte a cell a step)."""
    for name, value in (("length", length), ("beam", beam), ("speed", speed),
                        ("t_max", t_max), ("cell", cell), ("step", step)):
        if not (math.isfinite(value) and value > 0.0):
            raise ParameterError(f"{name} must be a positive number, got {value!r}",
                                 field=name)
    for name, value in (("end_radius", end_radius), ("clearance", clearance)):
        if not (math.isfinite(value) and value >= 0.0):
            raise ParameterError(f"{name} must be a number >= 0, got {value!r}", field=name)
    if sure and speed * step < cell:
        raise ParameterError(f"the sure search moves from cell centre to cell centre: a "
                             f"step's run ({speed * step:g} m) must span a cell ({cell:g} m)",
                             field="step")
    ds = np.array(sorted(float(d) for d in distances))
    if not len(ds) or not np.isfinite(ds).all() or ds[0] < 0.0:
        raise ParameterError("distances must be numbers >= 0", field="distances")
    sx, sy = map(float, start)
    gx, gy = map(float, goal)
    for name, (px, py) in (("start", (sx, sy)), ("goal", (gx, gy))):
        if not bool(water.contains(px, py)):
            raise ParameterError(f"the {name} ({px:.1f}, {py:.1f}) is not in the water",
                                 field=name)
    run = speed * step
    diagonal = math.sqrt(2.0) * cell
    # the water any passage within t_max can reach: no further from the start and the goal
    # together than it can sail (the relaxed ship a little faster)
    reach = (speed + diagonal / step) * t_max
    # (the ends themselves always on the grid: a goal too far for t_max is not reached)
    cx, cy = 0.5 * (sx + gx), 0.5 * (sy + gy)
    half = 0.5 * max(reach, math.hypot(gx - sx, gy - sy)) + cell
    x0, y0, x1, y1 = water.water.bounds
    x0, y0 = max(x0, cx - half), max(y0, cy - half)
    x1, y1 = min(x1, cx + half), min(y1, cy + half)
    nx, ny = int(math.ceil((x1 - x0) / cell)) + 1, int(math.ceil((y1 - y0) / cell)) + 1
    if nx * ny * len(ds) > MAX_CELLS:
        raise ParameterError(f"the search would take {nx} x {ny} cells for {len(ds)} "
                             f"distances (at most {MAX_CELLS:,}): a larger cell or fewer "
                             f"distances", field="cell")
    xs = x0 + cell * np.arange(nx)
    ys = y0 + cell * np.arange(ny)
    gxx, gyy = np.meshgrid(xs, ys)
    flat_x, flat_y = gxx.ravel(), gyy.ravel()
    inside = water.contains(flat_x, flat_y)
    wet = inside.copy()
    if sure:  # the centre keeps the clearance and half a step's run
        wet[inside] = water.boundary_distance(flat_x[inside], flat_y[inside]) >= (
            clearance + 0.5 * run)
        own_r, slack = 0.5 * math.hypot(length, beam), 0.0
        reach_cells = run / cell
    else:  # some point of the cell is afloat
        wet[~inside] = water.boundary_distance(flat_x[~inside], flat_y[~inside]) <= (
            0.5 * diagonal)
        own_r, slack = 0.5 * beam, 0.5 * diagonal
        reach_cells = (run + diagonal) / cell
    wet = wet.reshape(ny, nx)
    round_off = 0.0 if sure else 0.5 * diagonal
    free = ((np.hypot(gxx - sx, gyy - sy) <= end_radius + round_off)
            | (np.hypot(gxx - gx, gyy - gy) <= end_radius + round_off))
    at_goal = np.hypot(gxx - gx, gyy - gy) <= end_radius + round_off
    i0 = int(round((sy - y0) / cell))
    j0 = int(round((sx - x0) / cell))
    need = ds + own_r - slack  # centre to hull, per distance
    moves = _moves(reach_cells)
    spread = max(abs(i) for i, _ in moves)
    reached = np.zeros((len(ds), ny, nx), bool)
    reached[:, i0, j0] = True
    arrival: list[float | None] = [None] * len(ds)
    live = np.ones(len(ds), bool)
    kept: list[tuple[int, int, int, int, np.ndarray]] = []  # the last distance's, per step
    k = 0
    while True:
        t = k * step
        for d in np.flatnonzero(live):
            if (reached[d] & at_goal).any():
                arrival[d] = t
                live[d] = False
        if not live.any() or t >= t_max:
            break
        k += 1
        t = k * step
        # the cells any live distance may have reached: a box about them, one step wider
        rows = np.flatnonzero(reached[live].any(axis=(0, 2)))
        cols = np.flatnonzero(reached[live].any(axis=(0, 1)))
        if not len(rows):
            break
        r0, r1 = max(rows[0] - spread, 0), min(rows[-1] + spread + 1, ny)
        c0, c1 = max(cols[0] - spread, 0), min(cols[-1] + spread + 1, nx)
        grown = _dilate(reached[:, r0:r1, c0:c1], moves) & wet[r0:r1, c0:c1]
        gap = np.full((r1 - r0, c1 - c0), np.inf)
        bx, by = gxx[r0:r1, c0:c1], gyy[r0:r1, c0:c1]
        for tg in targets:
            st = tg.state(t)
            if st is None:
                continue
            # what the two run in half a step (the sure search holds between steps)
            extra = 0.5 * (speed + st.speed) * step if sure else 0.0
            # only the cells a ship's hull is within the largest distance of
            far = float(need[-1]) + extra + cell + 0.5 * math.hypot(tg.length, tg.beam)
            a0 = max(int((st.y - far - y0) / cell) - r0, 0)
            a1 = min(int((st.y + far - y0) / cell) + 2 - r0, r1 - r0)
            b0 = max(int((st.x - far - x0) / cell) - c0, 0)
            b1 = min(int((st.x + far - x0) / cell) + 2 - c0, c1 - c0)
            if a0 >= a1 or b0 >= b1:
                continue
            d = hull_distance_grid(bx[a0:a1, b0:b1], by[a0:a1, b0:b1], st.x, st.y,
                                   st.heading, tg.length, tg.beam) - extra
            np.minimum(gap[a0:a1, b0:b1], d, out=gap[a0:a1, b0:b1])
        grown &= (gap[None, :, :] >= need[:, None, None]) | free[None, r0:r1, c0:c1]
        grown[~live] = False
        reached[:] = False
        reached[:, r0:r1, c0:c1] = grown
        live &= grown.any(axis=(1, 2))
        if path:
            kept.append((r0, r1, c0, c1, np.packbits(grown[-1])))
    track = None
    if path and arrival[-1] is not None:
        track = _back(kept, at_goal, (i0, j0), moves, xs, ys, step, (gx, gy))
    return OracleResult(tuple(float(d) for d in ds), tuple(arrival), float(cell), float(step),
                        track)


def _back(kept: list[tuple[int, int, int, int, np.ndarray]], at_goal: np.ndarray,
          first: tuple[int, int], moves: list[tuple[int, int]], xs: np.ndarray,
          ys: np.ndarray, step: float, goal: tuple[float, float]) -> np.ndarray:
    """A passage back from the first step a kept cell is at the goal: at each step before,
    a kept cell one move from the one after (the nearest: a ship waits where she can);
    (t s, x m, y m) rows from the start."""

    def cells(k: int) -> np.ndarray:
        r0, r1, c0, c1, bits = kept[k - 1]
        out = np.zeros(at_goal.shape, bool)
        n = (r1 - r0) * (c1 - c0)
        out[r0:r1, c0:c1] = np.unpackbits(bits, count=n).reshape(r1 - r0, c1 - c0).astype(bool)
        return out

    last = len(kept)
    if last == 0:  # the start is within reach of the goal already
        return np.array([(0.0, float(xs[first[1]]), float(ys[first[0]]))])
    here_set = cells(last) & at_goal
    gi = int(np.argmin(np.abs(ys - goal[1])))
    gj = int(np.argmin(np.abs(xs - goal[0])))
    ii, jj = np.nonzero(here_set)
    q = int(np.argmin((ii - gi) ** 2 + (jj - gj) ** 2))
    here = (int(ii[q]), int(jj[q]))
    rows = [(last * step, float(xs[here[1]]), float(ys[here[0]]))]
    order = sorted(moves, key=lambda m: m[0] * m[0] + m[1] * m[1])
    for k in range(last - 1, -1, -1):
        before = cells(k) if k > 0 else None
        for i, j in order:
            a, b = here[0] - i, here[1] - j
            if before is None:
                if (a, b) == first:
                    here = (a, b)
                    break
            elif 0 <= a < at_goal.shape[0] and 0 <= b < at_goal.shape[1] and before[a, b]:
                here = (a, b)
                break
        else:  # (cannot be: every kept cell was reached from one a move away)
            raise AssertionError("a kept cell with no kept cell a move before it")
        rows.append((k * step, float(xs[here[1]]), float(ys[here[0]])))
    return np.array(rows[::-1])


def sailed_distance(track: np.ndarray, targets: Sequence[Target], length: float, beam: float,
                    dt: float = 1.0, exempt: Sequence[tuple[float, float]] = (),
                    end_radius: float = 0.0) -> float:
    """The least hull-to-hull distance (m) from every target of a passage of straight legs
    (``track``: (t s, x m, y m) rows) sailed by a ship of ``length`` x ``beam`` m, her hull
    along each leg (held where she waits), every ``dt`` s; not asked within ``end_radius`` m
    of the points ``exempt`` (the search's ends). Exact: the product's hulls, shapely's
    distance (a check of the sure search)."""
    t = np.arange(float(track[0, 0]), float(track[-1, 0]) + 1e-9, dt)
    x = np.interp(t, track[:, 0], track[:, 1])
    y = np.interp(t, track[:, 0], track[:, 2])
    leg = np.diff(track[:, 1:], axis=0)
    moving = np.hypot(leg[:, 0], leg[:, 1]) > 1e-9
    head = np.arctan2(leg[:, 1], leg[:, 0])
    if moving.any():  # a wait keeps the heading of the leg before it (the first: the next)
        idx = np.where(moving, np.arange(len(leg)), -1)
        idx = np.maximum.accumulate(idx)
        first = int(np.argmax(moving))
        idx[idx < 0] = first
        head = head[idx]
    else:
        head = np.zeros(len(leg))
    if len(leg):
        k = np.clip(np.searchsorted(track[:, 0], t, side="right") - 1, 0, len(leg) - 1)
        h = head[k]
    else:  # (a passage of one point: the ship lies there, at no heading known)
        h = np.zeros(len(t))
    asked = np.ones(len(t), bool)
    for ex, ey in exempt:
        asked &= np.hypot(x - ex, y - ey) > end_radius
    own = hulls(x, y, h, length, beam)
    least = math.inf
    for tg in targets:
        states = [tg.state(float(tt)) for tt in t]
        on = np.array([st is not None for st in states]) & asked
        if not on.any():
            continue
        st = np.array([(s.x, s.y, s.heading) for s, o in zip(states, on, strict=True)
                       if o and s is not None])
        d = shapely.distance(own[on], hulls(st[:, 0], st[:, 1], st[:, 2], tg.length,
                                             tg.beam))
        least = min(least, float(np.min(d)))
    return least
