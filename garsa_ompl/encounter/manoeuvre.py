"""The manoeuvres own ship may make, and which one the rules and the water ask for.

A manoeuvre is a lateral offset of the planned path to starboard (or, where only that is safe,
to port: never for a vessel on own ship's port side when standing on, Rule 17(c)) and a speed
factor on the cruising speed (1 keeps it, 0 waits; while it moves aside a ship keeps steerage
way, a third of its speed, and waits where the offset holds, unless the manoeuvre is to stop
on the way, Rule 8(e)). The offset ramps in along a cubic
whose curvature stays within the ship's turn rate at its speed (so the alteration is large and
readily apparent, Rule 8, and the ship can sail it; from where the ship is, heading as it
heads), then holds; the path keeps the ship's clearance need from the shore or the manoeuvre is
not possible there (in a channel it is speed, not course, that gives way).

Each candidate is judged against the other ships' predicted tracks over the horizon:

* **safe**: own ship's hull keeps the required distance from each (the safe distance in open
  water; in a channel narrower than that, their margins, and the meeting must happen where
  the channel's DWC holds both ships: ``W >= (B_own + B_other + 3 margin) / 2``);
* **the rules** (:mod:`garsa_ompl.encounter.colreg`): head-on passes port to port; a give-way
  ship does not cross ahead of the other; a stand-on ship keeps its course and speed until
  the give-way ship's action alone would no longer keep the distance (Rule 17(b)).

The cheapest safe and lawful candidate wins (small offsets and little speed lost first, the
current manoeuvre kept where it is as good); where none is both, the safest lawful one, then
the safest.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..polyline import arc_length
from ..ship import ShipProfile
from ..water.waterway import Waterway
from .colreg import GIVES_WAY
from .cpa import relative_bearing
from .domain import hull_gap
from .kernels import run_along
from .prediction import Prediction

#: Lateral offsets (m, + starboard) tried, in order of preference.
OFFSETS_M = (0.0, 25.0, 50.0, 100.0, 200.0, 350.0, 500.0, 750.0, 1000.0, 1500.0, -25.0,
             -50.0, -100.0, -200.0, -350.0)
#: An offset path's spacing (m) along its base (:func:`offset_path`).
OFFSET_STEP_M = 5.0
#: Speed factors tried.
SPEEDS = (1.0, 0.8, 0.6, 0.4, 0.2, 0.0)
#: What the judge adds to the distance kept (a share of it) for its own model's error: own
#: ship's motion is judged at constant acceleration every JUDGE_STEP_S, sailed with jerk
#: limits every dt.
MODEL_ALLOWANCE = 0.05
#: A ship moving aside keeps this share of its cruising speed at least (:func:`steerage`).
STEERAGE_SHARE = 1.0 / 3.0
#: A candidate is judged over this many horizons (past the CPAs the horizon sees: a
#: speed reduction must not just push the CPA out of sight).
JUDGE_OVER = 1.5
#: What a candidate that only defers an encounter costs (as a kilometre's offset).
DEFER_COST = 1.0
#: What slowing down costs a stand-on ship (per unit of speed factor lost, beside the 1.5
#: any candidate pays): free to act (Rule 17(a)(ii)), she alters course to starboard rather
#: than slows, for the ship giving way keeps clear by passing astern of her where she would
#: be at her speed.
STAND_ON_SLOW_COST = 1.5
#: Seconds between the samples a candidate is judged at.
JUDGE_STEP_S = 5.0


@dataclass(frozen=True)
class Manoeuvre:
    """A lateral offset (m, + to starboard) and a speed factor (0-1); ``way``: the ship
    keeps steerage way while it moves aside (False: it may stop on the way, Rule 8(e))."""

    offset: float = 0.0
    speed: float = 1.0
    way: bool = True
    #: a way through in time (:mod:`~garsa_ompl.encounter.spacetime`): its own path and
    #: speeds, ``offset`` where it ends
    timed: bool = False

    @property
    def keeps(self) -> bool:
        """Course and speed as planned."""
        return self.offset == 0.0 and self.speed == 1.0 and not self.timed


@dataclass(frozen=True)
class Other:
    """Another ship as a manoeuvre is judged against it: its predicted track, size, the
    situation with own ship (or "none") and the distance own ship keeps from it (m);
    ``spread``: the track is one of the courses she steered of late, which she may steer
    again (:meth:`~garsa_ompl.encounter.prediction.Predictor.spread`): kept clear of, not
    judged by the rules."""

    name: str
    prediction: Prediction
    length: float
    beam: float
    situation: str
    required: float
    spread: bool = False


def ramp_length(offset: float, ship: ShipProfile, speed: float) -> float:
    """Length (m) of the ramp of a lateral ``offset`` (m) whose curvature stays within the
    ship's turn rate at ``speed`` (m/s): a smoothstep of length L bends at most
    ``6 |d| / L^2``; at least three ship lengths."""
    kappa = ship.r_max / max(speed, 0.5)
    return max(3.0 * ship.length, math.sqrt(6.0 * abs(offset) / kappa))


def lateral(base_xy: np.ndarray, base_s: np.ndarray, xy: np.ndarray, heading: float
            ) -> tuple[float, float, float]:
    """Where a ship at ``xy`` heading ``heading`` (rad) is against a path: the arc position
    (m) of its foot on the path, its lateral offset (m, + to starboard) and the slope of its
    heading across the path (d offset / d s)."""
    seg = np.diff(base_xy, axis=0)
    ll = np.einsum("ij,ij->i", seg, seg)
    ll[ll == 0] = 1e-12
    f = np.clip(np.einsum("ij,ij->i", xy - base_xy[:-1], seg) / ll, 0.0, 1.0)
    foot = base_xy[:-1] + seg * f[:, None]
    k = int(np.argmin(np.hypot(*(foot - xy).T)))
    u = seg[k] / math.sqrt(ll[k])
    r = xy - foot[k]
    offset = float(r[0] * u[1] - r[1] * u[0])  # starboard: right of the direction of travel
    rel = math.remainder(heading - math.atan2(u[1], u[0]), 2.0 * math.pi)
    rel = float(np.clip(rel, -1.2, 1.2))  # a ship crosses the path at up to ~70 deg
    return float(base_s[k] + f[k] * math.sqrt(ll[k])), offset, -math.tan(rel)


def offset_path(base_xy: np.ndarray, base_s: np.ndarray, s0: float, d0: float, d1: float,
                ramp: float, slope0: float = 0.0, step: float = OFFSET_STEP_M,
                room: np.ndarray | None = None, upto: float | None = None) -> np.ndarray:
    """The path (m) that leaves ``base_xy`` (arc positions ``base_s``) at arc position ``s0``
    offset ``d0`` m to starboard with slope ``slope0`` (d offset / d s: the ship's heading
    across it) and reaches ``d1`` after ``ramp`` m along a cubic Hermite curve (heading
    continuous, level at the end), then holds it to the base path's end. With ``room`` (m
    at every base sample: the shore's clearance there less the ship's need) the offset is
    held within it, and on the inside of the base's bends within half their radius (beyond
    it an offset curve folds back): capped by the least within a ramp's length, averaged
    over half a ramp (so it stays under the cap everywhere and bends no more than the ramp
    does), opened to the present offset ``d0`` over the ramp (the ship is where it is); a
    point ``d`` off the base keeps at least the base's clearance less ``|d|``. ``upto``
    (m): only the path's first ``upto`` m of base (its points there are the whole path's
    but for the last ``ramp_probe`` ones: the caps look a ramp and a half ahead)."""
    end = float(base_s[-1]) if upto is None else min(float(base_s[-1]), s0 + upto)
    s = np.arange(s0, end + 1e-9, step)
    if len(s) < 2:
        s = np.array([s0, end])
    length = max(ramp, 1e-9)
    w = max(1, int(length / step))
    h = max(1, w // 2)
    x = np.interp(s, base_s, base_xy[:, 0])
    y = np.interp(s, base_s, base_xy[:, 1])
    dx, dy = np.gradient(x), np.gradient(y)
    n = np.hypot(dx, dy)
    n[n == 0] = 1.0
    # starboard is to the right of the direction of travel: (dy, -dx)
    rx, ry = dy / n, -dx / n
    u = np.clip((s - s0) / length, 0.0, 1.0)
    h00, h10, h01 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2
    d = h00 * d0 + h10 * length * slope0 + h01 * d1
    # on the inside of a bend an offset beyond the bend's radius folds back on itself: at
    # most half the radius there (the base path turning to starboard bounds + offsets)
    heading = np.unwrap(np.arctan2(dy, dx))
    kappa = np.gradient(heading) / step
    with np.errstate(divide="ignore"):
        radius = np.where(np.abs(kappa) > 1e-9, 0.5 / np.abs(kappa), np.inf)
    cap_stbd = np.where(kappa < 0.0, radius, np.inf)
    cap_port = np.where(kappa > 0.0, radius, np.inf)
    if room is not None:
        wet = np.maximum(np.interp(s, base_s, np.asarray(room, float)), 0.0)
        cap_stbd, cap_port = np.minimum(cap_stbd, wet), np.minimum(cap_port, wet)
    kernel = np.ones(2 * h + 1) / (2 * h + 1)

    def smooth(cap: np.ndarray) -> np.ndarray:
        cap = np.minimum(cap, 1e6)
        low = _sliding_min(np.pad(cap, w, mode="edge"), 2 * w + 1)
        return np.convolve(np.pad(low, h, mode="edge"), kernel, mode="valid")

    # from where the ship is: the caps open to its present offset over the ramp
    fade = np.abs(d0) * np.clip(1.0 - u, 0.0, 1.0)
    # (the caps are never negative: an offset that stays on one side of the base is never
    # held by the other side's cap, which is not computed; the same numbers)
    port = -np.maximum(smooth(cap_port), fade) if d.min() < 0.0 else -np.inf
    stbd = np.maximum(smooth(cap_stbd), fade) if d.max() > 0.0 else np.inf
    d = np.clip(d, port, stbd)
    return np.column_stack([x + d * rx, y + d * ry])


def ramp_probe(ramp: float, step: float = OFFSET_STEP_M) -> float:
    """How far (m) beyond ``ramp`` m an :func:`offset_path` cut short with ``upto`` differs
    from the whole path's: the caps' least over a ramp each way, their mean over half a
    ramp each way, the bends' curvature two points each way (and a few points spare)."""
    w = max(1, int(max(ramp, 1e-9) / step))
    return (w + max(1, w // 2) + 8) * step


@dataclass(frozen=True)
class Judgement:
    """How a candidate fares: the least margin (m) beyond the required distance over every
    other ship (negative: too close), whether it keeps the rules, and its cost."""

    manoeuvre: Manoeuvre
    path: np.ndarray
    margin: float
    lawful: bool
    cost: float
    why: str = ""
    #: each ship's least margin (m), ascending (the first is ``margin``; a ship far off by
    #: its lower bound): where one ship is already too close whatever own ship does, the
    #: next decides
    margins: tuple[float, ...] = ()


def steerage(cruise: float) -> float:
    """The least speed (m/s) a ship keeps while it moves aside: a third of its cruising
    speed, at least 1 m/s (a ship that stops where it stands cannot move out of the way)."""
    return min(cruise, max(1.0, STEERAGE_SHARE * cruise))


def path_facts(path: np.ndarray, r_max: float | None) -> tuple[np.ndarray, np.ndarray | None]:
    """A path's arc length (m) at each point and, with ``r_max`` (rad/s), the speed (m/s) at
    which each vertex's bend is within the turn rate (:func:`own_positions` needs both; the
    candidates of one offset share a path, so the last path's are remembered)."""
    memo = _FACTS_MEMO[0]
    if memo is not None and memo[0] is path and memo[1] == r_max:
        return memo[2], memo[3]
    s = arc_length(path)
    v_turn = _turn_limits(path, s, r_max) if r_max is not None else None
    _FACTS_MEMO[0] = (path, r_max, s, v_turn)  # (one tuple: a reader sees all or nothing)
    return s, v_turn


_FACTS_MEMO: list[tuple[np.ndarray, float | None, np.ndarray, np.ndarray | None] | None] = [None]


@lru_cache(maxsize=8)
def judge_times(horizon: float) -> np.ndarray:
    """The times (s from now) a candidate is judged at over ``horizon`` s: every
    ``JUDGE_STEP_S`` for ``JUDGE_OVER`` horizons (one read-only array per horizon, so the
    predictions' memo of the times last asked knows it at once)."""
    times = np.arange(0.0, JUDGE_OVER * horizon + 1e-9, JUDGE_STEP_S)
    times.setflags(write=False)
    return times


def own_positions(path: np.ndarray, v0: float, v1: float, a_max: float, times: np.ndarray,
                  aside: float = 0.0, v_aside: float = 0.0, r_max: float | None = None
                  ) -> np.ndarray:
    """Positions (m) along ``path`` at ``times`` (s from now, evenly spaced) of a ship at
    ``v0`` m/s changing to ``v1`` at ``a_max``, from the path's first point; over the first
    ``aside`` m of the path (a manoeuvre's ramp) it keeps at least ``v_aside`` m/s; with
    ``r_max`` (rad/s) it slows, in time, to the speed at which each bend of the path is
    within its turn rate (as the follower's profile does)."""
    t = np.asarray(times, float)
    s, v_turn = path_facts(path, r_max)
    bends = v_turn is not None and float(np.min(v_turn)) < max(v0, v1) - 1e-9
    if not bends and (aside <= 0.0 or v1 >= v_aside):
        dv = v1 - v0
        ta = abs(dv) / max(a_max, 1e-9)
        sign = 1.0 if dv >= 0 else -1.0
        run = np.where(t <= ta, v0 * t + 0.5 * sign * a_max * t * t,
                       v0 * ta + 0.5 * sign * a_max * ta * ta + v1 * (t - ta))
    else:  # step it: the target speed changes where the ramp ends and at the bends
        # only a bend sharper than the fastest speed wanted can lower it (exactly: each
        # bend's limit is at least its own turn speed)
        cap = max(v1, v_aside)
        sb, vb2 = np.zeros(0), np.zeros(0)
        if bends and v_turn is not None:
            sharp = v_turn < cap
            sb, vb2 = s[sharp], v_turn[sharp] ** 2
        run = run_along(t, aside, v0, v_aside, v1, sb, vb2, a_max)
    run = np.clip(run, 0.0, s[-1])
    return np.column_stack([np.interp(run, s, path[:, 0]), np.interp(run, s, path[:, 1])])


def _turn_limits(path: np.ndarray, s: np.ndarray, r_max: float) -> np.ndarray:
    """At each vertex of ``path``: the speed (m/s) at which its bend (turn over the mean of
    the two legs) is sailed at turn rate ``r_max`` (rad/s); inf on the straight."""
    out = np.full(len(path), np.inf)
    if len(path) < 3:
        return out
    d = np.diff(path, axis=0)
    h = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs(np.remainder(np.diff(h) + math.pi, 2.0 * math.pi) - math.pi)
    ds = 0.5 * (np.diff(s)[1:] + np.diff(s)[:-1])
    with np.errstate(divide="ignore"):
        out[1:-1] = np.where(turn > 1e-9, r_max * np.maximum(ds, 1e-9) / turn, np.inf)
    return out


def in_water(path: np.ndarray, water: Waterway, ship: ShipProfile, reach: float,
             lower: np.ndarray | None = None) -> bool:
    """Whether the first ``reach`` m of ``path`` keep the ship's clearance need from the
    shore; ``lower``: a lower bound of the shore's clearance (m) at each point, where known
    (a point it holds for is not asked of the water)."""
    s = arc_length(path)
    ahead = s <= reach
    if lower is not None:
        ahead &= ~(np.asarray(lower, float) > ship.min_clearance)
    if not ahead.any():
        return True
    return water.keeps(path[ahead], ship.min_clearance)


def _sliding_min(a: np.ndarray, k: int) -> np.ndarray:
    """The least of each ``k`` consecutive values of ``a`` (len(a) - k + 1 of them), in
    linear time: within blocks of ``k``, the running least from each block's start and from
    its end; a window spans at most two blocks."""
    n = len(a)
    padded = np.full(-(-n // k) * k, np.inf)
    padded[:n] = a
    blocks = padded.reshape(-1, k)
    ahead = np.minimum.accumulate(blocks, axis=1).ravel()
    behind = np.minimum.accumulate(blocks[:, ::-1], axis=1)[:, ::-1].ravel()
    first = np.arange(n - k + 1)
    return np.minimum(behind[first], ahead[first + k - 1])


def judge(candidate: Manoeuvre, path: np.ndarray, ship: ShipProfile, own_speed: float,
          cruise: float, others: list[Other], horizon: float, dwc_at: Callable[[np.ndarray],
                                                                              np.ndarray],
          current: Manoeuvre, stand_on_free: bool, water_ok: bool = True,
          gives_way: bool = False, d_now: float = 0.0, aside: float = 0.0,
          own_xy: np.ndarray | None = None) -> Judgement:
    """A candidate against every other ship (see the module doc). ``dwc_at(xy)`` gives the
    DWC (m) at points; ``water_ok``: the path keeps the shore's clearance (:func:`in_water`);
    ``stand_on_free``: a stand-on own ship may act (Rule 17(a)(ii)); ``gives_way``: own ship
    gives way to some ship, which frees it from standing on for another (it must act);
    ``d_now``: the ship's lateral offset now (m): a smaller one is an alteration to port;
    ``aside``: the length (m) of the path's ramp, sailed at steerage speed at least;
    ``own_xy``: own ship's positions (m) at :func:`judge_times` where they are known (a way
    through in time), instead of the path sailed at the candidate's speed."""
    if not water_ok:
        return Judgement(candidate, path, -math.inf, False, math.inf, "leaves the water")
    times = judge_times(float(horizon))
    own = own_xy if own_xy is not None else own_positions(
        path, own_speed, cruise * candidate.speed, ship.a_max, times, aside,
        steerage(cruise), ship.r_max)
    margin, lawful, why, deferred, stand_on = math.inf, True, "", False, False
    step = np.diff(own, axis=0)
    own_h = np.arctan2(step[:, 1], step[:, 0])
    own_h = np.r_[own_h, own_h[-1:]] if len(own_h) else np.zeros(len(own))
    still = np.r_[np.hypot(step[:, 0], step[:, 1]) < 1e-6, True] if len(step) else np.ones(1, bool)
    if still.any():  # a ship that stands keeps the heading it had
        idx = np.where(~still, np.arange(len(own)), 0)
        np.maximum.accumulate(idx, out=idx)
        own_h = own_h[idx] if (~still).any() else np.full(len(own), _heading(path))
    # the ships in an encounter first, then the others nearest first; one whose centre
    # never comes near enough to lower the margin is passed over (exact: its hull distance
    # is at least the centres' less the two half diagonals, and the margin at most any
    # ship's least centre distance less the distance kept from it)
    scene = _scene(others, times, ship)
    sampled, diagonals, kept, margin_only = scene.sampled, scene.diagonals, scene.kept, \
        scene.margin_only
    # (every ship's centre distances at once: (ships, samples))
    centres = np.hypot(own[None, :, 0] - scene.x, own[None, :, 1] - scene.y)
    least_centre = centres.min(axis=1).tolist() if len(others) else []
    bound = [c - g for c, g in zip(least_centre, diagonals, strict=True)]
    most = min((c - k for c, k in zip(least_centre, kept, strict=True)), default=math.inf)
    order = sorted(range(len(others)), key=lambda i: (margin_only[i],
                                                      bound[i] if margin_only[i] else 0.0, i))
    asked = [i for i in order if not margin_only[i] or bound[i] - max(
        others[i].required, ship.margin) * (1.0 + MODEL_ALLOWANCE) < most or (
        others[i].required < 0 and bound[i] < 4.0 * ship.length)]
    gaps = dict(zip(asked, _least_gaps(own, own_h, ship, [sampled[i] for i in asked],
                                       [others[i] for i in asked],
                                       [centres[i] for i in asked],
                                       [diagonals[i] for i in asked]), strict=True))
    each: dict[str, float] = {}
    for i in order:
        o = others[i]
        if i not in gaps:
            each[o.name] = min(each.get(o.name, math.inf), bound[i] - kept[i])
            continue
        oxy, oh = sampled[i]
        need = o.required
        least, k, closing = gaps[i]
        if need < 0:  # in a channel: their margins, and a meeting where the DWC holds both
            need = ship.margin
            both = 0.5 * (ship.beam + o.beam) + 1.5 * ship.margin
            if least < 4.0 * ship.length:
                w = float(dwc_at(own[k:k + 1])[0])
                if w < both:
                    margin = min(margin, w - both)
                    each[o.name] = min(each.get(o.name, math.inf), w - both)
                    why = why or f"meets {o.name} where the channel is too narrow for two"
        margin = min(margin, least - need * (1.0 + MODEL_ALLOWANCE))
        each[o.name] = min(each.get(o.name, math.inf), least - need * (1.0 + MODEL_ALLOWANCE))
        if margin_only[i]:
            continue
        if k == len(own) - 1 and closing:
            deferred = True  # still closing at the window's end: the encounter only waits
        if o.situation == "head-on" and candidate.offset <= 0.0:
            lawful, why = False, f"does not alter to starboard for {o.name} (Rule 14)"
        if o.situation == "head-on" and least < 3.0 * max(need, ship.length) and k > 0:
            head = math.atan2(*(own[k] - own[k - 1])[::-1])
            side = float(relative_bearing(own[k], head, oxy[k:k + 1])[0])
            if side < 180.0:
                lawful, why = False, f"passes {o.name} starboard to starboard (Rule 14)"
        if o.situation == "crossing-give-way" and _crosses_ahead(own, oxy):
            lawful, why = False, f"crosses ahead of {o.name} (Rule 15)"
        if o.situation == "crossing-stand-on":
            stand_on = True
        if not GIVES_WAY[o.situation]:
            if not candidate.keeps and not (stand_on_free or gives_way):
                lawful, why = False, f"stands on for {o.name}: keeps course and speed (Rule 17)"
            if candidate.offset < d_now - 5.0 and o.situation == "crossing-stand-on":
                here = float(relative_bearing(own[0], _heading(own), oxy[:1])[0])
                if here > 180.0:
                    lawful, why = False, (f"turns to port for {o.name} on its port side "
                                          "(Rule 17(c))")
    cost = (abs(candidate.offset) / 1000.0 + 1.5 * (1.0 - candidate.speed)
            + (0.0 if candidate == current else 0.05) + (0.3 if candidate.offset < 0 else 0.0))
    if deferred:
        cost += DEFER_COST
    if stand_on:  # the give-way ship passes astern of where a stand-on ship would be
        cost += STAND_ON_SLOW_COST * (1.0 - candidate.speed)
    return Judgement(candidate, path, margin, lawful, cost, why,
                     (margin, *sorted(each.values())[1:]) if each else ())


@dataclass(frozen=True)
class _Scene:
    """What judging a candidate asks of the other ships that is the same for every
    candidate of a decision: their predicted positions and headings at the judging times
    (and the positions stacked, (ships, samples)), the sum of the two half diagonals (m),
    the distance kept from each (m, the model's allowance added), and whether a ship is
    kept clear of only (no situation, or one of her other courses: not judged by the
    rules)."""

    others: list[Other]
    times: np.ndarray
    ship: ShipProfile
    sampled: list[tuple[np.ndarray, np.ndarray]]
    x: np.ndarray
    y: np.ndarray
    diagonals: list[float]
    kept: list[float]
    margin_only: list[bool]


_SCENE_MEMO: list[_Scene | None] = [None]


def _scene(others: list[Other], times: np.ndarray, ship: ShipProfile) -> _Scene:
    """The :class:`_Scene` of ``others`` (one list per decision: the last one's is kept)."""
    memo = _SCENE_MEMO[0]
    if memo is not None and memo.others is others and memo.times is times and \
            memo.ship is ship:
        return memo
    half = 0.5 * math.hypot(ship.length, ship.beam)
    sampled = [o.prediction.ahead(times) for o in others]
    xy = np.stack([oxy for oxy, _ in sampled]) if sampled else np.zeros((0, len(times), 2))
    scene = _Scene(others, times, ship, sampled, xy[:, :, 0], xy[:, :, 1],
                   [half + 0.5 * math.hypot(o.length, o.beam) for o in others],
                   [(o.required if o.required >= 0 else ship.margin) * (1.0 + MODEL_ALLOWANCE)
                    for o in others],
                   [o.situation == "none" or o.spread for o in others])
    _SCENE_MEMO[0] = scene
    return scene


def _least_gaps(own: np.ndarray, own_h: np.ndarray, ship: ShipProfile,
                sampled: list[tuple[np.ndarray, np.ndarray]], others: list[Other],
                centres: list[np.ndarray], diagonals: list[float]
                ) -> list[tuple[float, int, bool]]:
    """For each other ship (its positions and headings at own ship's samples): the least
    hull distance (m) over the samples, the first sample where it is least, and whether the
    hulls still close at the last sample. Exact: a hull distance lies between the centres'
    distance less the two half ``diagonals`` and the centres' distance, so a sample whose
    lower bound exceeds the least centre distance is no least, and is not computed (all
    ships' samples in one vectorised call)."""
    n = len(own)
    if not others:
        return []
    asks = []
    for c, half_diagonals in zip(centres, diagonals, strict=True):
        mask = c - half_diagonals <= float(c.min())
        mask[-2:] = True  # (the last two: whether they still close)
        asks.append(np.flatnonzero(mask))
    sizes = [len(a) for a in asks]
    at = np.concatenate(asks)
    oxy = np.concatenate([xy[a] for (xy, _), a in zip(sampled, asks, strict=True)])
    oh = np.concatenate([h[a] for (_, h), a in zip(sampled, asks, strict=True)])
    gap = hull_gap(own[at, 0], own[at, 1], own_h[at], ship.length, ship.beam, oxy[:, 0],
                   oxy[:, 1], oh, np.repeat([o.length for o in others], sizes),
                   np.repeat([o.beam for o in others], sizes))
    out = []
    start = 0
    for a, m in zip(asks, sizes, strict=True):
        g = gap[start:start + m]
        j = int(np.argmin(g))
        out.append((float(g[j]), int(a[j]), bool(n >= 2 and g[-1] < g[-2])))
        start += m
    return out


def _heading(xy: np.ndarray) -> float:
    d = xy[min(1, len(xy) - 1)] - xy[0]
    return math.atan2(d[1], d[0])


def _crosses_ahead(own: np.ndarray, other: np.ndarray) -> bool:
    """Whether own ship's track crosses the other's track ahead of it: at the time own ship
    crosses the line of the other's track, the other has not yet reached the crossing."""
    if len(own) < 2:
        return False
    a, b = other[0], other[-1]
    d = b - a
    n = float(np.hypot(*d))
    if n < 1.0:
        return False
    u = d / n
    side = (own[:, 0] - a[0]) * u[1] - (own[:, 1] - a[1]) * u[0]
    change = np.flatnonzero(np.sign(side[1:]) != np.sign(side[:-1]))
    if len(change) == 0:
        return False
    k = int(change[0])
    f = side[k] / (side[k] - side[k + 1])
    cross = own[k] + f * (own[k + 1] - own[k])
    along = float(np.dot(cross - a, u))
    other_along = float(np.dot(other[k] + f * (other[k + 1] - other[k]) - a, u))
    return other_along < along  # the other is still short of the crossing point


def choose(judgements: list[Judgement], current: Manoeuvre | None = None,
           switch: float = 25.0, resume: float = 0.0, hold: float = 0.0) -> Judgement:
    """The candidate to take (see the module doc): a change from the ``current`` manoeuvre
    must clear by ``switch`` m more than keeping it (no dithering on the edge; the loop
    takes 2 m and a twentieth of the distance kept), and one faster than the current by
    ``resume`` m more (a ship that has slowed for another keeps her speed down until
    speeding up again clears with room to spare, Rule 8(e): not faster and slower every
    few seconds as the other's predicted track changes). Where none clears, the safest is
    taken, but the current manoeuvre is kept unless another's margin is ``hold`` m larger
    (the loop takes a twentieth of the distance kept in open water: a new offset restarts
    its ramp from where the ship is, and one changed every decision is never sailed)."""

    def needs(j: Judgement) -> float:
        if current is None or j.manoeuvre == current:
            return 0.0
        return switch + (resume if j.manoeuvre.speed > current.speed else 0.0)

    good = [j for j in judgements if j.lawful and j.margin >= needs(j)]
    if good:
        return min(good, key=lambda j: j.cost)
    lawful = [j for j in judgements if j.lawful and math.isfinite(j.margin)]
    pool = lawful or judgements
    best = max(pool, key=lambda j: (j.margins or (j.margin,), -j.cost))
    held = [j for j in pool if j.manoeuvre == current]
    if hold > 0.0 and held:
        # the first ship (closest first) by which the two differ decides
        for a, b in zip(best.margins or (best.margin,), held[0].margins or (held[0].margin,),
                        strict=False):
            if a != b:
                return best if a >= b + hold else held[0]
        return held[0]
    return best
