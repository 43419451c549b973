"""A way through moving ships where no offset of the route clears them: a search in time.

Where every offset and speed of :mod:`~garsa_ompl.encounter.manoeuvre` leaves own ship too
close to some ship (two ships meeting her at once, a ferry crossing as another comes on),
a pilot times the passage: eases down now, sheers out there, passes astern of one and
then abreast of the other. :func:`way_through` looks for such a way on a lattice along the
planned path: cells of arc position x lateral offset (m, + to starboard), ``c`` m apart (a
3.2th of what the ship runs at cruising speed in a ``step``); from the cell she is in, each
step she may stay, or move one to three cells along and at most one across (never faster
than her cruising speed, never more than 1 in 2 across the route: 27 deg; never further to
port than the route or where she is, for alterations are to starboard). A cell is open
at a step where it keeps her clearance need (and half a cell) from the shore and a margin
beyond the distance she keeps from every other ship's predicted track, plus half of what
the two ships run in a step (so that it holds between the steps too). The margins of
``LEVELS_M`` are tried from the highest; the highest whose way ends no more than
``PROGRESS_SHARE`` of a horizon's run short of the best way of any level that keeps the
distance is taken: a margin is not bought by turning back. Own ship's hull in a cell lies
along the route there (her heading across it is not modelled: the loop judges the way
found with her heading as sailed, beside every other candidate).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..ship import ShipProfile
from ..water.waterway import Waterway
from .domain import hull_gap
from .manoeuvre import Other

#: Seconds between the lattice's steps.
STEP_S = 5.0
#: The margins (m, beyond the distance kept) tried, highest first.
LEVELS_M = (150.0, 100.0, 50.0, 25.0, 0.0, -25.0, -50.0, -100.0, -150.0, -250.0)
#: A higher margin is taken where its way ends within this share of a horizon's run (at
#: cruising speed) of the best way that keeps the distance.
PROGRESS_SHARE = 0.25
#: What a metre off the route at the way's end costs, in metres along it (the way back);
#: a metre to port costs this much more (Rules 14, 15, 17(c): alterations are to starboard).
RETURN_COST = 0.5
PORT_COST = 0.5
#: The lattice's cells along per step at cruising speed (moves of 1-3 along, 0 or 1 across
#: keep within it: sqrt(3^2 + 1) < 3.2).
ALONG = 3.2
#: The least and largest lateral offsets (m) of the lattice.
OFFSET_LIMITS_M = (-350.0, 1500.0)
#: The margin (m) a cell far from every ship is given (no more is asked of it).
CAP_M = 1e4
#: What the judge adds to the distance kept (the same share as the manoeuvres').
ALLOWANCE = 0.05

_MOVES = ((0, 0), (1, 0), (2, 0), (3, 0), (2, 1), (2, -1), (3, 1), (3, -1))


@dataclass(frozen=True)
class Way:
    """A way through found on the lattice: at times ``t`` (s from now, one a step) the arc
    position ``s`` (m) along the planned path, the lateral offset ``d`` (m, + starboard)
    and the position ``xy`` (m); ``level``: the margin (m) kept beyond the distance asked
    of every ship, in the lattice's model."""

    t: np.ndarray
    s: np.ndarray
    d: np.ndarray
    xy: np.ndarray
    level: float


def frame(base_xy: np.ndarray, base_s: np.ndarray, s: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points (m), starboard normals and headings (rad) of the path at arc positions ``s``."""
    x = np.interp(s, base_s, base_xy[:, 0])
    y = np.interp(s, base_s, base_xy[:, 1])
    ahead = np.clip(s + 1.0, base_s[0], base_s[-1])
    behind = np.clip(s - 1.0, base_s[0], base_s[-1])
    dx = np.interp(ahead, base_s, base_xy[:, 0]) - np.interp(behind, base_s, base_xy[:, 0])
    dy = np.interp(ahead, base_s, base_xy[:, 1]) - np.interp(behind, base_s, base_xy[:, 1])
    n = np.hypot(dx, dy)
    n[n == 0] = 1.0
    return np.column_stack([x, y]), np.column_stack([dy / n, -dx / n]), np.arctan2(dy, dx)


def _dilate(a: np.ndarray) -> np.ndarray:
    """Every lattice cell (along, across) one of the moves reaches from a True one."""
    out = np.zeros_like(a)
    ns, nd = a.shape
    for di, dj in _MOVES:
        if di >= ns or abs(dj) >= nd:
            continue
        src_j = slice(0, nd - dj) if dj >= 0 else slice(-dj, nd)
        dst_j = slice(dj, nd) if dj >= 0 else slice(0, nd + dj)
        out[di:, dst_j] |= a[:ns - di, src_j]
    return out


def margins(xy: np.ndarray, heading: np.ndarray, ship: ShipProfile, cruise: float,
            others: list[Other], times: np.ndarray) -> np.ndarray:
    """The margin (m) beyond the distance kept from every ship in ``others``
    (:class:`~garsa_ompl.encounter.manoeuvre.Other`) of own ship's hull at each lattice
    point ``xy`` (along, across, 2), lying along ``heading`` (rad, per row along), at each
    of ``times`` (s from the predictions' first): (times, along, across); less half of what
    the two run in a step."""
    ns, nd = xy.shape[:2]
    out = np.full((len(times), ns * nd), CAP_M)
    half = 0.5 * math.hypot(ship.length, ship.beam)
    flat = xy.reshape(-1, 2)
    tree = cKDTree(flat)
    lo, hi = flat.min(axis=0), flat.max(axis=0)
    step = float(times[1] - times[0]) if len(times) > 1 else STEP_S
    h_own = np.repeat(heading, nd)
    for o in others:
        need = (o.required if o.required >= 0 else ship.margin) * (1.0 + ALLOWANCE)
        oxy, oh = o.prediction.ahead(times)
        run = np.hypot(*np.diff(oxy, axis=0).T)
        v_o = float(run.max()) / step if len(run) else 0.0
        pad = 0.5 * (cruise + v_o) * step
        # a cell whose centre is farther than this keeps every level tried
        radius = half + 0.5 * math.hypot(o.length, o.beam) + need + pad + max(LEVELS_M)
        off = np.maximum(np.maximum(lo - oxy, oxy - hi), 0.0)
        if float(np.hypot(off[:, 0], off[:, 1]).min()) > radius:
            continue
        hits = tree.query_ball_point(oxy, radius, return_sorted=False)
        sizes = [len(h) for h in hits]
        if sum(sizes) == 0:
            continue
        k = np.repeat(np.arange(len(times)), sizes)
        idx = np.concatenate([np.asarray(h, dtype=np.intp) for h in hits])
        gap = hull_gap(flat[idx, 0], flat[idx, 1], h_own[idx], ship.length, ship.beam,
                       oxy[k, 0], oxy[k, 1], oh[k], o.length, o.beam)
        # (one ship's cells at a step are distinct: a plain assignment is exact)
        out[k, idx] = np.minimum(out[k, idx], gap - need - pad)
    return out.reshape(len(times), ns, nd)


def way_through(base_xy: np.ndarray, base_s: np.ndarray, water: Waterway, ship: ShipProfile,
                cruise: float, s0: float, d0: float, others: list[Other], horizon: float,
                step: float = STEP_S) -> Way | None:
    """The way through ``others`` (see the module doc) from arc position ``s0`` (m) and
    lateral offset ``d0`` (m) of the path ``base_xy`` (arc positions ``base_s``) over
    ``horizon`` s at up to ``cruise`` m/s; None where the lattice has no room (the path's
    end within a cell, or no level reached)."""
    if cruise <= 0.0 or horizon < step:
        return None
    c = cruise * step / ALONG
    k_max = int(horizon // step)
    ns = min(3 * k_max + 1, int((float(base_s[-1]) - s0) // c) + 1)
    if ns < 2:
        return None
    # (never further to port than the route or where she is: alterations are to starboard)
    lo, hi = max(OFFSET_LIMITS_M[0], min(d0, 0.0)), OFFSET_LIMITS_M[1]
    j_lo = max(-k_max, math.ceil((min(lo, d0) - d0) / c))
    j_hi = min(k_max, math.floor((max(hi, d0) - d0) / c))
    d_grid = d0 + c * np.arange(j_lo, j_hi + 1)
    j0 = -j_lo
    s_grid = s0 + c * np.arange(ns)
    pts, normal, heading = frame(base_xy, base_s, s_grid)
    xy = pts[:, None, :] + d_grid[None, :, None] * normal[:, None, :]
    wet = water.kept(xy.reshape(-1, 2), ship.min_clearance + 0.5 * c).reshape(ns, len(d_grid))
    times = np.arange(k_max + 1) * step
    m = margins(xy, heading, ship, cruise, others, times)
    along = (s_grid - s0)[:, None] - RETURN_COST * np.abs(d_grid)[None, :] \
        - PORT_COST * np.maximum(-d_grid, 0.0)[None, :]

    found: list[tuple[float, float, list[np.ndarray]]] = []
    for level in LEVELS_M:
        reach = np.zeros((ns, len(d_grid)), bool)
        reach[0, j0] = True
        masks = [reach]
        for k in range(1, k_max + 1):
            reach = _dilate(reach) & wet & (m[k] >= level)
            if not reach.any():
                break
            masks.append(reach)
        if len(masks) == k_max + 1:
            found.append((level, float(along[reach].max()), masks))
            if level <= 0.0:
                break
    if not found:
        return None
    keeping = [f for f in found if f[0] >= 0.0]
    if keeping:
        best = max(f[1] for f in keeping)
        level, _, masks = next(f for f in keeping
                               if f[1] >= best - PROGRESS_SHARE * cruise * horizon)
    else:
        level, _, masks = found[0]
    last = masks[-1]
    score = np.where(last, along, -np.inf)
    end = np.unravel_index(int(np.argmax(score)), score.shape)
    cells = [(int(end[0]), int(end[1]))]
    for k in range(len(masks) - 1, 0, -1):
        i, j = cells[-1]
        for di, dj in _MOVES:
            pi, pj = i - di, j - dj
            if 0 <= pi < ns and 0 <= pj < len(d_grid) and masks[k - 1][pi, pj]:
                cells.append((pi, pj))
                break
    cells.reverse()
    ii = np.array([a for a, _ in cells])
    jj = np.array([b for _, b in cells])
    return Way(times[:len(cells)], s_grid[ii], d_grid[jj], xy[ii, jj], float(level))
