"""Where ships were seen to sail: the ways of the tracks recorded before now, as predictions of
a ship that is where one of them was, on the same course.

A harbour ferry turns for the same pier on every crossing, a ship leaving a basin takes the
same way out as the one before her, and neither is told by her course and speed alone. Given
the tracks seen so far (AIS, the same clock as the encounter's), :class:`SeenWays` finds,
for a ship under way, the tracks that passed within ``MATCH_M`` of where she is on a course
within ``MATCH_DEG`` of hers (one point per track, the nearest; never her own trip, never a
fix later than ``now``: what a receiver had logged by then), and follows each from there on
its own timing, scaled to her speed (the ship that was seen gathered way or slowed where the
way asked for it). The way starts where she is and joins the seen track over ``BLEND_S``.
Where the seen track ends before the horizon (it was still being recorded at ``now``, or
the ship berthed) it holds its last position if it had stopped, else runs straight on at its
last course and speed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.spatial import cKDTree

from .targets import TargetState, Track

#: A seen track matches a ship that is within MATCH_M (m) of one of its fixes, on a course
#: within MATCH_DEG (deg) of that fix's.
MATCH_M = 150.0
MATCH_DEG = 25.0
#: Only ships (and fixes) at this speed (m/s) or more are under way: matched, and matching.
UNDER_WAY_MS = 1.0
#: A seen track's timing is scaled to the ship's speed by at most this factor either way.
SCALE_MAX = 2.0
#: Seconds over which a way moves from where the ship is onto the seen track.
BLEND_S = 120.0
#: A seen track gives a way only if it goes on for this many seconds past the match by now.
MIN_SEEN_S = 120.0
#: Ways kept per ship at most, and how far apart (m, at some time of the horizon) two ways
#: (or a way and another prediction) must come to be two ways, not one.
MAX_WAYS = 2
DISTINCT_M = 150.0
#: A seen track slower than this (m/s) at its end had stopped there.
STOPPED_MS = 0.3


class SeenWays:
    """The ways of ``tracks`` (recorded, on the encounter's clock: s, local m, rad), each
    named by its trip (a ship's own trip is never matched to her)."""

    def __init__(self, tracks: Sequence[Track]) -> None:
        self.tracks = [tr for tr in tracks if len(tr.t) >= 2]
        self._number = {tr.name: k for k, tr in enumerate(self.tracks)}
        #: each track's course at each fix (rad)
        self._course = [tr.headings() for tr in self.tracks]
        # every fix under way of every track, flat: its track, index, position, time, course
        owner, index, xy, t, c = [], [], [], [], []
        for k, tr in enumerate(self.tracks):
            i = np.flatnonzero(np.asarray(tr.sog, float) >= UNDER_WAY_MS)
            owner.append(np.full(len(i), k))
            index.append(i)
            xy.append(np.asarray(tr.xy, float)[i])
            t.append(np.asarray(tr.t, float)[i])
            c.append(self._course[k][i])
        flat = bool(owner)
        self._owner = np.concatenate(owner) if flat else np.zeros(0, np.int64)
        self._index = np.concatenate(index) if flat else np.zeros(0, np.int64)
        self._xy = np.concatenate(xy) if flat else np.zeros((0, 2))
        self._t = np.concatenate(t) if flat else np.zeros(0)
        self._c = np.concatenate(c) if flat else np.zeros(0)
        self._tree = cKDTree(self._xy) if len(self._xy) else None

    def ways(self, name: str, now: float, state: TargetState, times: np.ndarray,
             avoid: Sequence[np.ndarray] = ()) -> list[np.ndarray]:
        """Positions (m, one row per time of ``times``, s) of ship ``name`` seen in
        ``state`` at ``now`` (s) on the seen ways (see the module doc), nearest match
        first, at most ``MAX_WAYS``, each ``DISTINCT_M`` or more from every other and from
        ``avoid`` (the ship's other predictions, positions at ``times``) somewhere; none
        for a ship not under way."""
        if self._tree is None or state.speed < UNDER_WAY_MS:
            return []
        near = np.asarray(self._tree.query_ball_point([state.x, state.y], MATCH_M), np.int64)
        own = self._number.get(name, -1)
        turn = np.abs(np.remainder(self._c[near] - state.heading + math.pi, 2.0 * math.pi)
                      - math.pi)
        near = near[(self._owner[near] != own) & (self._t[near] + MIN_SEEN_S <= now)
                    & (turn <= math.radians(MATCH_DEG))]
        d = np.hypot(*(self._xy[near] - state.xy).T)
        owners = self._owner[near]
        order = np.lexsort((d, owners))  # by track, nearest first
        first = order[np.unique(owners[order], return_index=True)[1]]
        first = first[np.argsort(d[first], kind="stable")]  # one fix a track, nearest first
        kept: list[np.ndarray] = []
        for k, i in zip(owners[first].tolist(), self._index[near][first].tolist(),
                        strict=True):
            way = self._follow(k, i, now, state, times)
            if all(np.max(np.hypot(*(way - o).T)) >= DISTINCT_M for o in [*avoid, *kept]):
                kept.append(way)
                if len(kept) == MAX_WAYS:
                    break
        return kept

    def _follow(self, k: int, i: int, now: float, state: TargetState, times: np.ndarray
                ) -> np.ndarray:
        """Track ``k`` from its fix ``i`` on, as ship ``state`` would sail it at ``times``
        (see the module doc); only its fixes up to ``now`` are used."""
        tr = self.tracks[k]
        scale = float(np.clip(state.speed / max(float(tr.sog[i]), 1e-3), 1.0 / SCALE_MAX,
                              SCALE_MAX))
        t0 = float(tr.t[i])
        last = int(np.searchsorted(tr.t, now, side="right")) - 1
        tt, xy = np.asarray(tr.t[i:last + 1], float), np.asarray(tr.xy[i:last + 1], float)
        when = t0 + scale * (times - times[0])  # the seen ship's times
        x = np.interp(when, tt, xy[:, 0])
        y = np.interp(when, tt, xy[:, 1])
        beyond = when > tt[-1]
        if beyond.any() and float(tr.sog[last]) >= STOPPED_MS:
            c = float(self._course[k][last])
            run = float(tr.sog[last]) * (when[beyond] - tt[-1])
            x[beyond] += run * math.cos(c)
            y[beyond] += run * math.sin(c)
        way = np.column_stack([x, y])
        fade = np.clip(1.0 - (times - times[0]) / BLEND_S, 0.0, 1.0)[:, None]
        return way + fade * (state.xy - xy[0])
