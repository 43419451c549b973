"""Where another ship will be: a predicted track over a horizon, refreshed every cycle from what
the ship actually did.

In open water a ship keeps its course and speed: the prediction is the straight line. In a
channel it follows the channel, not its instantaneous course (which swings with every bend):
where the straight line would take it out of the water within the horizon (closer to the shore
than half its beam), the prediction follows the route network's pathways instead, from the
ridge point nearest the ship, in the direction nearest its course, at its speed, on its own
side of the ridge (its lateral offset kept, within the water's room). At a junction it may
take any pathway that turns less than ``MAX_TURN_DEG``: each is a prediction of its own
(least turn first), so that own ship keeps clear of every way the other may go. Where the
straight line stays afloat for a third of the horizon or more (wide water, where a ship need
not follow the ridge), it is one more prediction, held where it would reach the shore.

A ship that is turning (her heading changed by ``TURN_RATE_DEG_S`` or more a second over the
last ``TURN_WINDOW_S``: a ferry swinging off her pier, a ship rounding a point) may go on
turning: one more prediction keeps her rate of turn for up to ``TURN_MORE_DEG`` more, then her
new heading, held where it would reach the shore. All are sampled every ``step`` seconds.

A ship under way may also come back to a course she steered of late: :meth:`Predictor.spread`
gives straight tracks on her most port and most starboard course of the last
``STEERED_WINDOW_S`` (the loop asks for them for a ship in an encounter in open water).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..network.graph import RouteNetwork
from ..polyline import arc_length
from .seen import SeenWays
from .targets import TargetState

#: Seconds between a prediction's samples.
PREDICTION_STEP_S = 5.0
#: A ship's predictions are reused for up to REUSE_S seconds while the most likely one
#: holds her within REUSE_M metres and REUSE_DEG degrees of where she is.
REUSE_S = 10.0
REUSE_M = 5.0
REUSE_DEG = 5.0
#: Ways a ship in a channel is predicted to take at most, and the largest turn (deg) onto a
#: pathway at a junction that a ship under way is taken to make.
MAX_BRANCHES = 4
MAX_TURN_DEG = 100.0
#: A ship whose course stays afloat for this share of the horizon is in wide water: its
#: straight course is one of its predictions beside the pathways'.
WIDE_SHARE = 1.0 / 3.0
#: A ship whose heading changed at this rate (deg/s) or more over the last TURN_WINDOW_S
#: seconds is turning, and predicted also to go on turning, for up to TURN_MORE_DEG more.
TURN_RATE_DEG_S = 0.5
TURN_WINDOW_S = 20.0
TURN_MORE_DEG = 90.0
#: A ship whose course is this far (deg) off the line of the pathway beside her is crossing
#: the water, not following it: her straight course is her most likely prediction.
CROSSING_DEG = 30.0
#: A ship under way may come back to any course she has steered over the last
#: STEERED_WINDOW_S seconds (a harbour ferry's heading swings by 30 deg and back within
#: two minutes): her most port and most starboard courses of that window, where they are
#: SPREAD_MIN_DEG or more off her heading (at most SPREAD_MAX_DEG), are courses own ship
#: also keeps clear of in open water (:meth:`Predictor.spread`).
STEERED_WINDOW_S = 120.0
SPREAD_MIN_DEG = 5.0
SPREAD_MAX_DEG = 60.0
#: A ship slower than this (m/s) steers no course (her heading is the one she lies at).
STEERS_MS = 1.0


@dataclass(frozen=True)
class Prediction:
    """A predicted track: times ``t`` (s, absolute), positions ``xy`` (m), headings (rad);
    ``channel`` says whether it follows the network (else it is the straight line)."""

    t: np.ndarray
    xy: np.ndarray
    heading: np.ndarray
    channel: bool

    def at(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """Positions (m) and headings (rad) at times ``t`` (held at the ends); the last
        times asked are remembered (every candidate manoeuvre asks for the same)."""
        tt = np.asarray(t, float)
        memo = self.__dict__.get("_memo")
        if memo is not None and (memo[0] is tt or memo[0].shape == tt.shape
                                 and np.array_equal(memo[0], tt)):
            return memo[1], memo[2]
        out = self._at(tt)
        object.__setattr__(self, "_memo", (tt if not tt.flags.writeable else tt.copy(), *out))
        return out

    def ahead(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`at` the times ``tau`` (s) from the prediction's first; the last ``tau``
        asked is remembered by identity (every candidate manoeuvre asks the same array)."""
        memo = self.__dict__.get("_ahead")
        if memo is not None and memo[0] is tau:
            return memo[1], memo[2]
        out = self.at(self.t[0] + tau)
        if not tau.flags.writeable:
            object.__setattr__(self, "_ahead", (tau, *out))
        return out

    def _at(self, tt: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x = np.interp(tt, self.t, self.xy[:, 0])
        y = np.interp(tt, self.t, self.xy[:, 1])
        h = np.interp(tt, self.t, self._unwrapped())
        return np.stack([x, y], axis=-1), h

    def _unwrapped(self) -> np.ndarray:
        """The headings (rad) unwrapped (once per prediction: it is asked every step)."""
        out = self.__dict__.get("_unwrap")
        if out is None:
            out = np.unwrap(self.heading)
            object.__setattr__(self, "_unwrap", out)
        return out


    def since(self, now: float, horizon: float) -> Prediction:
        """The prediction from ``now`` (s) on for ``horizon`` s, on its own step. Its
        positions and headings are interpolated when first asked for (a ship is predicted
        every step, her track asked for only at a decision)."""
        step = float(self.t[1] - self.t[0]) if len(self.t) > 1 else PREDICTION_STEP_S
        t = now + np.arange(0.0, horizon + 1e-9, step)
        out = object.__new__(Prediction)
        object.__setattr__(out, "t", t)
        object.__setattr__(out, "channel", self.channel)
        object.__setattr__(out, "_source", self)
        return out

    def __getattr__(self, name: str) -> Any:
        # (only for what is not set: the positions and headings of a prediction made by
        # :meth:`since`, from the one it was made from, which never changes)
        source = self.__dict__.get("_source") if name in ("xy", "heading") else None
        if source is None:
            raise AttributeError(name)
        xy, h = source._at(self.t)
        object.__setattr__(self, "xy", xy)
        object.__setattr__(self, "heading", h)
        return xy if name == "xy" else h


class Predictor:
    """Predicts ships on one network (its pathways indexed once)."""

    def __init__(self, network: RouteNetwork, step: float = PREDICTION_STEP_S,
                 seen: SeenWays | None = None) -> None:
        self.network = network
        #: the ways ships were seen to sail (AIS logged before now), or None
        self.seen = seen
        self.step = float(step)
        self.water = network.waterway
        edges = list(network.graph.edges(keys=True, data="pathway"))
        self._edges = [(u, v, pw.xy) for u, v, _, pw in edges if len(pw.xy) >= 2]
        #: each pathway's DWC at its points (m): the room a ship beside the ridge has there
        self._widths = [np.asarray(pw.width, float) for _, _, _, pw in edges if len(pw.xy) >= 2]
        self._lengths = [float(arc_length(xy)[-1]) for _, _, xy in self._edges]
        segs, owner = [], []
        for k, (_, _, xy) in enumerate(self._edges):
            segs.append(shapely.linestrings(np.stack([xy[:-1], xy[1:]], axis=1)))
            owner.append(np.full(len(xy) - 1, k))
        self._segs = np.concatenate(segs) if segs else np.zeros(0, object)
        self._owner = np.concatenate(owner) if owner else np.zeros(0, np.int64)
        self._tree = shapely.STRtree(self._segs) if len(self._segs) else None
        self._out: dict[object, list[int]] = {}
        self._made: dict[object, tuple[float, list[Prediction]]] = {}
        #: each ship's headings as seen (time s, heading rad), over the last TURN_WINDOW_S
        self._seen: dict[object, list[tuple[float, float]]] = {}
        #: each ship's courses steered under way (time s, heading rad), over the last
        #: STEERED_WINDOW_S
        self._steered: dict[object, list[tuple[float, float]]] = {}
        for k, (u, v, _) in enumerate(self._edges):
            self._out.setdefault(u, []).append(k)
            self._out.setdefault(v, []).append(k)

    def predict(self, now: float, state: TargetState, horizon: float, beam: float
                ) -> Prediction:
        """The most likely predicted track (see :meth:`predict_all`)."""
        return self.predict_all(now, state, horizon, beam)[0]

    def predict_fresh(self, key: object, now: float, state: TargetState, horizon: float,
                      beam: float, name: str | None = None) -> list[Prediction]:
        """:meth:`predict_all` for ship ``key``, seen in ``state`` at ``now`` (s; called at
        every step: her rate of turn is taken from the headings seen), and after them, with
        :attr:`seen` and her trip's ``name``, the ways ships were seen to sail from where
        she is (:meth:`~garsa_ompl.encounter.seen.SeenWays.ways`); reusing its last
        predictions while they hold: made under ``REUSE_S`` ago, and the most likely one
        puts the ship within ``REUSE_M`` of where it is, heading within ``REUSE_DEG`` (a
        ship that keeps to its predicted track is not predicted anew every step; one that
        leaves it is at once)."""
        rate = self.turn_rate(key, now, state.heading)
        self._steer(key, now, state)
        last = self._made.get(key)
        if last is not None and now - last[0] < REUSE_S:
            xy, h = last[1][0]._at(np.array([now]))
            if (math.hypot(xy[0, 0] - state.x, xy[0, 1] - state.y) <= REUSE_M
                    and abs(math.remainder(float(h[0]) - state.heading, 2.0 * math.pi))
                    <= math.radians(REUSE_DEG)):
                return [p.since(now, horizon) for p in last[1]]
        made = self.predict_all(now, state, horizon + REUSE_S, beam, rate)
        if self.seen is not None and name is not None:
            t = made[0].t
            for xy in self.seen.ways(name, now, state, t, [p.xy for p in made]):
                h = _headings_along(xy, state.heading)
                made.append(Prediction(t, *self._held_afloat(xy, h, beam), False))
        self._made[key] = (now, made)
        return [p.since(now, horizon) for p in made]

    def turn_rate(self, key: object, now: float, heading: float) -> float:
        """Ship ``key``'s rate of turn (rad/s, + to port) over the last ``TURN_WINDOW_S``,
        her ``heading`` (rad) seen at ``now`` (s) added to what was seen before; 0 until
        half the window has been seen."""
        seen = self._seen.setdefault(key, [])
        if seen and now - seen[-1][0] > TURN_WINDOW_S:
            seen.clear()  # out of sight for a while: her turn is not known
        seen.append((now, heading))
        while len(seen) > 2 and now - seen[1][0] >= TURN_WINDOW_S:
            seen.pop(0)
        t0, h0 = seen[0]
        if now - t0 < 0.5 * TURN_WINDOW_S:
            return 0.0
        return math.remainder(heading - h0, 2.0 * math.pi) / (now - t0)

    def _steer(self, key: object, now: float, state: TargetState) -> None:
        """Ship ``key`` seen steering ``state``'s heading at ``now`` (s), if under way."""
        kept = self._steered.setdefault(key, [])
        if kept and now - kept[-1][0] > TURN_WINDOW_S:
            kept.clear()  # out of sight (or stopped) for a while: her courses are not known
        if state.speed < STEERS_MS:
            return
        kept.append((now, state.heading))
        while kept and now - kept[0][0] > STEERED_WINDOW_S:
            kept.pop(0)

    def spread(self, key: object, state: TargetState, p: Prediction, beam: float
               ) -> list[Prediction]:
        """Straight tracks on the courses ship ``key`` (now in ``state``) steered over the
        last ``STEERED_WINDOW_S``, other than her present one: her most port and most
        starboard course where ``SPREAD_MIN_DEG`` or more off her heading (clipped to
        ``SPREAD_MAX_DEG``), from where she is at her speed, at the times of prediction
        ``p``, each held where it would be aground (half ``beam`` m from the shore); none
        for a ship not under way (see :meth:`predict_fresh`, which records the courses)."""
        kept = self._steered.get(key, [])
        if state.speed < STEERS_MS or not kept:
            return []
        rel = [math.remainder(h - state.heading, 2.0 * math.pi) for _, h in kept]
        low, high = math.radians(SPREAD_MIN_DEG), math.radians(SPREAD_MAX_DEG)
        tau = p.t - p.t[0]
        out = []
        for r in (min(rel), max(rel)):
            if abs(r) < low:
                continue
            h = state.heading + max(-high, min(high, r))
            xy = state.xy + np.outer(state.speed * tau, [math.cos(h), math.sin(h)])
            out.append(Prediction(p.t, *self._held_afloat(xy, np.full(len(p.t), h), beam),
                                  False))
        return out

    def _held_afloat(self, xy: np.ndarray, heading: np.ndarray, beam: float
                     ) -> tuple[np.ndarray, np.ndarray]:
        """A track's positions (m) and headings (rad), held from the first point where it
        would be aground (half ``beam`` m from the shore) at the one before (in place)."""
        afloat = self.water.kept(xy, 0.5 * beam)
        if not afloat.all():
            dry = int(np.argmax(~afloat))
            xy[dry:] = xy[max(dry - 1, 0)]
            heading[dry:] = heading[max(dry - 1, 0)]
        return xy, heading

    def predict_all(self, now: float, state: TargetState, horizon: float, beam: float,
                    rate: float = 0.0) -> list[Prediction]:
        """The predicted tracks of a ship in ``state`` at time ``now`` (s) for ``horizon`` s
        (see the module doc), most likely first: one in open water; in a channel one per
        way it may take at the junctions ahead (``MAX_BRANCHES`` at most: a ship's AIS
        carries no route, so each way is met safely); and, where she turns at ``rate``
        (rad/s, + to port) of ``TURN_RATE_DEG_S`` or more, one that goes on turning, last.
        ``beam`` (m) decides where a track leaves the water."""
        out = self._courses(now, state, horizon, beam)
        if state.speed >= 0.2 and abs(rate) >= math.radians(TURN_RATE_DEG_S):
            out.append(self._turning(out[0].t, state, rate, beam))
        return out

    def _turning(self, t: np.ndarray, state: TargetState, rate: float, beam: float
                 ) -> Prediction:
        """The track (at times ``t``, s) of a ship that keeps turning at ``rate`` (rad/s)
        for up to ``TURN_MORE_DEG`` more, then holds her heading: an arc of radius
        ``speed / rate``, then its tangent; held where it would be aground (half ``beam``
        from the shore)."""
        tau = t - t[0]
        turn_for = math.radians(TURN_MORE_DEG) / abs(rate)
        arc = np.minimum(tau, turn_for)
        heading = state.heading + rate * arc
        radius = state.speed / rate
        x = state.x + radius * (np.sin(heading) - math.sin(state.heading))
        y = state.y - radius * (np.cos(heading) - math.cos(state.heading))
        on = state.speed * np.maximum(tau - turn_for, 0.0)
        xy = np.column_stack([x + on * np.cos(heading), y + on * np.sin(heading)])
        return Prediction(t, *self._held_afloat(xy, heading, beam), False)

    def _courses(self, now: float, state: TargetState, horizon: float, beam: float
                 ) -> list[Prediction]:
        """The predictions of :meth:`predict_all` from the ship's course: straight, or along
        the pathways (and straight as far as the water goes)."""
        t = now + np.arange(0.0, horizon + 1e-9, self.step)
        if len(t) < 2:
            t = np.array([now, now + max(horizon, self.step)])
        run = state.speed * (t - now)
        straight = state.xy + np.outer(run, [math.cos(state.heading), math.sin(state.heading)])
        line = Prediction(t, straight, np.full(len(t), state.heading), False)
        if state.speed < 0.2 or self._tree is None:  # (nearly) still: where it is
            return [line]
        afloat = self.water.kept(straight, 0.5 * beam)  # an R-tree query, no nearest search
        if afloat.all():
            return [line]
        out = []
        for path in self._along(state.xy, state.heading, float(run[-1]) + 1.0, beam):
            s = arc_length(path)
            xy = np.stack([np.interp(run, s, path[:, 0]), np.interp(run, s, path[:, 1])],
                          axis=-1)
            out.append(Prediction(t, xy, _headings_along(xy, state.heading), True))
        dry = int(np.argmax(~afloat))  # the first point the line is aground
        across = self._across(state.xy, state.heading)
        if out and (dry >= WIDE_SHARE * len(t) or across >= CROSSING_DEG):
            # in wide water a ship need not follow the ridge, and one heading across it (a
            # ferry crossing a fjord) is not following it: its present course too, as far
            # as the water goes (held there), is met safely; first for a ship crossing
            held = straight.copy()
            held[dry:] = straight[max(dry - 1, 0)]
            keep = Prediction(t, held, np.full(len(t), state.heading), False)
            if across >= CROSSING_DEG:
                out.insert(0, keep)
            else:
                out.append(keep)
        return out or [line]

    def _across(self, xy: np.ndarray, heading: float) -> float:
        """The angle (deg, 0-90) between ``heading`` (rad) and the line of the pathway
        nearest ``xy`` (m)."""
        assert self._tree is not None
        seg = self._segs[int(self._tree.nearest(shapely.Point(xy)))]
        a, b = shapely.get_coordinates(seg)[:2]
        rel = abs(math.remainder(math.atan2(b[1] - a[1], b[0] - a[0]) - heading, math.pi))
        return math.degrees(rel)

    def _along(self, xy: np.ndarray, heading: float, distance: float, beam: float
               ) -> list[np.ndarray]:
        """Polylines from ``xy`` along the pathways for ``distance`` m, starting the way
        nearest ``heading`` and keeping the ship's side of the ridge (its lateral offset,
        held within the water's room for its beam), one per way at the junctions ahead
        (see :meth:`predict_all`); empty where no pathway is near."""
        assert self._tree is not None
        k = int(self._tree.nearest(shapely.Point(xy)))
        edge = int(self._owner[k])
        u, v, pxy = self._edges[edge]
        first = int(np.searchsorted(self._owner, edge))  # owners ascend, edge by edge
        i = k - first  # the segment's index on its pathway
        a, b = pxy[i], pxy[i + 1]
        seg = b - a
        f = float(np.clip(np.dot(xy - a, seg) / max(np.dot(seg, seg), 1e-12), 0.0, 1.0))
        foot = a + f * seg
        forward = math.cos(math.atan2(seg[1], seg[0]) - heading) >= 0.0
        pw_w = self._widths[edge]
        rest = pxy[i + 1:] if forward else pxy[:i + 1][::-1]
        rest_w = pw_w[i + 1:] if forward else pw_w[:i + 1][::-1]
        node = v if forward else u
        u_dir = (seg if forward else -seg) / max(float(np.hypot(*seg)), 1e-12)
        r = np.asarray(xy, float) - foot
        side = float(r[0] * u_dir[1] - r[1] * u_dir[0])  # + starboard of the ridge
        # every way is a list of point chunks (and their widths), joined once at the end
        start = [foot[None, :], rest]
        # the foot's room: the lesser of its segment's ends (an interpolated DWC can
        # overstate a point's own clearance)
        start_w = [np.array([min(float(pw_w[i]), float(pw_w[i + 1]))]), rest_w]
        ways: list[_Way] = [(start, start_w, node, edge,
                            float(arc_length(np.concatenate(start))[-1]))]
        done: list[tuple[list[np.ndarray], list[np.ndarray]]] = []
        guard = 0
        while ways and guard < 400:
            guard += 1
            pts, wid, node, edge, total = ways.pop(0)
            if total >= distance:
                done.append((pts, wid))
                continue
            tail = _last_two(pts)
            last = tail[1] - tail[0] if tail is not None else u_dir
            h_in = math.atan2(last[1], last[0])
            nexts = []
            for j in self._out.get(node, []):
                if j == edge:
                    continue
                ju, jv, jxy = self._edges[j]
                nxt = jxy if ju == node else jxy[::-1]
                nxt_w = self._widths[j] if ju == node else self._widths[j][::-1]
                d = nxt[min(3, len(nxt) - 1)] - nxt[0]
                turn = abs(math.remainder(math.atan2(d[1], d[0]) - h_in, 2 * math.pi))
                if turn <= math.radians(MAX_TURN_DEG):
                    nexts.append((turn, j, nxt, nxt_w, jv if ju == node else ju))
            if not nexts:  # a dead end or a turn no ship takes: straight on from here
                done.append((pts, wid))
                continue
            nexts.sort(key=lambda n: n[0])
            room = MAX_BRANCHES - len(done) - len(ways)
            for _turn, j, nxt, nxt_w, far in nexts[:max(1, room)]:
                # the way so far and the next pathway (from the node they share)
                ways.append(([*pts, nxt[1:]], [*wid, nxt_w[1:]], far, j,
                             total + self._lengths[j]))
        done.extend((p, w) for p, w, _, _, _ in ways)
        out = []
        for pts, wid in done[:MAX_BRANCHES]:
            path = np.concatenate(pts).astype(float, copy=False)
            width = np.concatenate(wid).astype(float, copy=False)
            keep = np.r_[True, np.any(np.diff(path, axis=0) != 0.0, axis=1)]
            path, width = path[keep], width[keep]
            if len(path) < 2:
                continue
            total = float(arc_length(path)[-1])
            if total < distance:  # straight on along the last direction
                d = path[-1] - path[-2]
                n = float(np.hypot(*d)) or 1.0
                end = path[-1] + d / n * (distance - total + 1.0)
                path = np.vstack([path, end])
                width = np.r_[width, float(self.water.clearance(end[0], end[1]))]
            out.append(np.vstack([np.asarray(xy, float), _shifted(path, side, width, beam)]))
        return out


#: a way along the pathways: its point chunks, their widths, the node and the pathway it
#: has reached, and its length (m)
_Way = tuple[list[np.ndarray], list[np.ndarray], object, int, float]


def _headings_along(xy: np.ndarray, still: float) -> np.ndarray:
    """The heading (rad) at each point of a predicted track ``xy`` (m): towards the next
    point, ``still`` where the ship does not move there; the last the one before it."""
    d = np.diff(xy, axis=0)
    h = np.r_[np.arctan2(d[:, 1], d[:, 0]), 0.0]
    h[:-1] = np.where(np.hypot(d[:, 0], d[:, 1]) > 1e-6, h[:-1], still)
    h[-1] = h[-2] if len(h) > 1 else still
    return h


def _last_two(chunks: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray] | None:
    """The last two points of a polyline held as chunks of points (None: fewer than two)."""
    last: list[np.ndarray] = []
    for c in reversed(chunks):
        for row in c[::-1][:2 - len(last)]:
            last.append(row)
        if len(last) == 2:
            return last[1], last[0]
    return None


def _shifted(path: np.ndarray, side: float, room: np.ndarray, beam: float) -> np.ndarray:
    """``path`` moved ``side`` m to its starboard (negative: port), each point no further
    than its ``room`` (m: the clearance there, the ridge's DWC) less half ``beam`` allows."""
    if abs(side) < 1.0:
        return path
    d = np.gradient(path, axis=0)
    n = np.hypot(d[:, 0], d[:, 1])
    n[n == 0] = 1.0
    rx, ry = d[:, 1] / n, -d[:, 0] / n
    lim = np.maximum(np.asarray(room, float) - 0.5 * beam, 0.0)
    off = np.clip(side, -lim, lim)
    return np.column_stack([path[:, 0] + off * rx, path[:, 1] + off * ry])
