"""Own ship among moving ships, at a fixed step: predict, classify, choose, regenerate.

Every ``dt`` seconds the loop

1. observes every target (its true state: scripted, or its AIS track) and refreshes its
   predicted tracks (:mod:`~garsa_ompl.encounter.prediction`; for a ship in an encounter in
   open water also the courses she steered of late, which GARSA's follower keeps clear of);
2. computes CPA and TCPA with own ship's current velocity and, where a risk of collision
   appears (the CPA, less the two hulls' half lengths, below the distance own ship keeps,
   within the horizon), judges the situation (:mod:`~garsa_ompl.encounter.colreg`): once
   where own ship gives way (it acts at once, and the situation holds until the ships are
   past and clear); where it stands on, again every step until it would have to act (a ship
   first seen crossing round a bend of a fairway is met head-on in the reach);
3. every ``decide`` seconds while a risk lasts, chooses the manoeuvre the rules and the water
   ask for (:mod:`~garsa_ompl.encounter.manoeuvre`: a starboard offset of the planned path, a
   speed reduction, waiting), and once every encounter is over, the way back to the route;
4. moves own ship: with the ``ruckig`` follower along the (offset) path, its speed a
   jerk-limited ruckig profile regenerated online from the ship's current speed and
   acceleration towards the manoeuvre's speed (never above the path's own limits: turn rate,
   lateral acceleration, the DWC); with ``dwa`` the paper's Dynamic Window Approach with the
   other ships' predicted hulls in its clearance term; with ``vo`` a velocity-obstacle
   avoider over the same predictions. DWA and VO steer for the planned path's waypoints.

A path is replanned (OMPL, :func:`~garsa_ompl.encounter.replan.replan`, with the ship as an
obstacle) only where no manoeuvre clears a ship that does not move: a moored or anchored
ship in the way. The loop ends at the goal, when own ship can make no progress for
``STALL_S``, or at the time cap.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np

from ..errors import ParameterError, PlanningError
from ..field.axis import ridge_dwc
from ..geometric.request import PlanRequest
from ..network.graph import RouteNetwork
from ..ship import ShipProfile
from ..trajectory.smoothing import smooth_path
from .avoiders import DwaFollower, VoFollower
from .colreg import GIVES_WAY, channel_situation
from .colreg import situation as classify
from .cpa import cpa, velocity
from .follower import STAND_ON_LEAD_S, RuckigFollower, TimedFollower
from .manoeuvre import (
    JUDGE_OVER,
    Other,
)
from .own_path import OwnPath
from .prediction import Predictor
from .record import PREDICTION_EVERY_S, EncounterSettings, Follower, Record
from .replan import replan
from .seen import SeenWays
from .targets import Target, TargetState, Track

FOLLOWERS = ("ruckig", "timed", "dwa", "vo")
#: An encounter past and clear opens again only if the other ship turns this much (deg).
REOPEN_DEG = 30.0
#: A ship slower than this (m/s) is not under way: the heading it reports is the one it lies
#: at, not a course (a situation judged on it is judged again once it sails).
UNDER_WAY_MS = 1.0
#: Seconds without progress that end a run as stalled.
STALL_S = 900.0


def simulate(network: RouteNetwork, request: PlanRequest, targets: list[Target],
             follower: str = "ruckig", settings: EncounterSettings | None = None,
             cruise: float | None = None, path: np.ndarray | None = None,
             history: Sequence[Track] = ()) -> tuple[Record, np.ndarray]:
    """Run the loop of the module doc for own ship's ``request`` (start, goal, ship, plan
    options) among ``targets``; the record and the planned path (m). ``cruise`` (m/s): own
    ship's speed (default its ``v_max``); ``path``: the planned path (m) when it is known
    (else it is planned here, as ``plan`` would); ``history``: tracks recorded on the
    encounter's clock (AIS), whose fixes up to each moment predict where ships go where
    ``settings.seen_ways`` (:mod:`~garsa_ompl.encounter.seen`)."""
    if follower not in FOLLOWERS:
        raise ParameterError(f"follower must be one of {', '.join(FOLLOWERS)}, got "
                             f"{follower!r}", field="follower", subject="follower")
    cfg = settings or EncounterSettings()
    ship = request.ship
    cruise = float(ship.v_max if cruise is None else cruise)
    base_xy = planned_path(network, request) if path is None else np.asarray(path, float)
    base = OwnPath(base_xy, network, ship, request.xi)
    predictor = Predictor(network, seen=SeenWays(history) if cfg.seen_ways else None)
    rec = Record()
    rec.targets = [[] for _ in targets]
    dt = cfg.dt
    cap = cfg.max_time if cfg.max_time is not None else (
        4.0 * base.length / max(cruise, 0.1) + 1800.0)
    kinds: dict[str, type[RuckigFollower] | type[DwaFollower] | type[VoFollower]] = {
        "ruckig": RuckigFollower, "timed": TimedFollower, "dwa": DwaFollower,
        "vo": VoFollower}
    stepper: Follower = kinds[follower](network, base, ship, cruise, cfg, request)
    t, stall, best_left, next_prediction = 0.0, 0.0, math.inf, 0.0
    while True:
        t0 = time.perf_counter()
        states = [tg.state(t) for tg in targets]
        own = stepper.pose()
        rec.t.append(t)
        rec.own.append(own)
        rec.planned_heading.append(base.at(base.project(np.array(own[:2])))[2])
        for k, st in enumerate(states):
            rec.targets[k].append((math.nan,) * 4 if st is None else
                                  (st.x, st.y, st.heading, st.speed))
        left = math.hypot(own[0] - request.goal[0], own[1] - request.goal[1])
        if left <= max(2.0 * ship.length, 50.0) or stepper.arrived():
            rec.status = "arrived"
            break
        if t >= cap:
            rec.status = "time cap"
            break
        if left < best_left - 1.0:
            best_left, stall = left, 0.0
        else:
            stall += dt
            if stall > STALL_S:
                rec.status = "stalled"
                break
        others = _others(predictor, own, states, targets, ship, cfg, t, rec,
                         velocity(rec.planned_heading[-1], cruise))
        if t >= next_prediction:
            next_prediction = t + PREDICTION_EVERY_S
            for o in others:  # the most likely of each ship's predictions
                kept = rec.predictions.setdefault(o.name, [])
                if not kept or kept[-1][0] != t:
                    keep = np.arange(0, len(o.prediction.t), 6)
                    kept.append((t, o.prediction.xy[keep]))
        stepper.step(t, dt, others, rec)
        rec.cycle_ms.append(1000.0 * (time.perf_counter() - t0))
        t += dt
    return rec, base.xy


def planned_path(network: RouteNetwork, request: PlanRequest) -> np.ndarray:
    """The path (m) own ship follows when no other ship is in the way: the plan, smoothed
    as the trajectory stage smooths it (keeping the plan's clearance, less a metre)."""
    planned = replan(network, request)
    keep = max(request.ship.min_clearance, planned.metrics.min_clearance_m - 1.0)
    try:
        return smooth_path(network.waterway, planned.xy, keep).xy
    except PlanningError:  # the planned polyline itself is valid to follow
        return planned.xy


def _others(predictor: Predictor, own: tuple[float, float, float, float],
            states: list[TargetState | None], targets: list[Target], ship: ShipProfile,
            cfg: EncounterSettings, t: float, rec: Record, planned: np.ndarray
            ) -> list[Other]:
    """The targets on the scene as the manoeuvres are judged against them, with the
    situation each is in (judged where its risk first appears, over when the ships are past
    and clear: diverging and apart by the distance kept, also were own ship back on its
    planned course at its cruising speed, ``planned`` m/s)."""
    out: list[Other] = []
    ox, oy, oh, ov = own
    over = JUDGE_OVER * cfg.horizon
    fastest = max(ov, math.hypot(planned[0], planned[1]))
    # the room where own ship is and where each ship within reach is, at once
    within = [(k, (st.x, st.y)) for k, (st, tg) in enumerate(zip(states, targets, strict=True))
              if st is not None and not _beyond_reach(own, st, tg, ship, cfg, fastest, over)]
    rooms = dict(zip([-1, *(k for k, _ in within)], room_at(predictor.network, np.array(
        [(ox, oy), *(xy for _, xy in within)])).tolist(), strict=True))
    for k, (st, tg) in enumerate(zip(states, targets, strict=True)):
        if st is None:
            continue
        if k not in rooms:
            if k in rec.situations and k not in rec.cleared:
                rec.cleared[k] = st.heading  # far past: the encounter is over
                rec.ended[k] = t
            continue
        preds = predictor.predict_fresh(k, t, st, over, tg.beam, tg.name)
        dist, tcpa = cpa(np.array([ox, oy]), velocity(oh, ov), st.xy[None, :],
                         st.velocity[None, :])
        hulls = 0.5 * (ship.length + tg.length)
        in_open = min(rooms[-1], rooms[k]) >= _open_room(cfg.safe_distance, ship, tg.beam)
        required = cfg.safe_distance if in_open else -1.0
        limit = cfg.safe_distance if in_open else \
            0.5 * (ship.beam + tg.beam) + 3.0 * ship.margin
        near = math.hypot(st.x - ox, st.y - oy) - hulls
        risky = (dist[0] - hulls < limit and 0.0 <= tcpa[0] <= cfg.horizon) or near < limit
        cleared = rec.cleared.get(k)
        if cleared is not None and risky:
            # an encounter past and clear stays over unless the other ship changes course
            turned = abs(math.remainder(st.heading - cleared, 2.0 * math.pi))
            risky = turned > math.radians(REOPEN_DEG)
            if risky:
                del rec.cleared[k]
                rec.situations.pop(k, None)
        if k not in rec.situations and risky and k not in rec.cleared:
            # own ship's course is the planned one (not a heading swung by a manoeuvre)
            course = math.atan2(planned[1], planned[0])
            sit = classify(np.array([ox, oy]), course, st.xy, st.heading)
            if not in_open:
                sit = channel_situation(sit, course, st.heading, np.array([ox, oy]), st.xy)
            rec.situations[k] = (sit, t)
            rec.channel[k] = not in_open
            _judged(rec.stopped, k, st)
        elif k in rec.situations and k not in rec.cleared and (
                not GIVES_WAY[rec.situations[k][0]] and tcpa[0] > STAND_ON_LEAD_S
                or k in rec.stopped and st.speed >= UNDER_WAY_MS):
            # a ship that stands on has not acted yet: the situation is the one of the
            # ships as they now lie (a ship round a bend of the fairway, first seen crossing,
            # is met head-on once both are in the reach where they meet); so too, at any
            # time, once a ship judged while not under way gets under way (a ferry judged
            # at its pier, then leaving it: the heading it lay at said nothing of the
            # course it sails)
            course = math.atan2(planned[1], planned[0])
            now = classify(np.array([ox, oy]), course, st.xy, st.heading)
            if not in_open:
                now = channel_situation(now, course, st.heading, np.array([ox, oy]), st.xy)
            rec.situations[k] = (now, rec.situations[k][1])
            rec.channel[k] = not in_open
            _judged(rec.stopped, k, st)
        if k in rec.situations and st.speed < UNDER_WAY_MS:
            # stopped (at a pier, waiting): once under way again she is judged again
            rec.stopped.add(k)
        sit = rec.situations.get(k, ("none", t))[0]
        back, t_back = cpa(np.array([ox, oy]), planned, st.xy[None, :], st.velocity[None, :])
        if k in rec.situations and k not in rec.cleared and tcpa[0] < 0.0 and near > limit \
                and (t_back[0] < 0.0 or back[0] - hulls > limit) \
                and _passed(sit, own, st, hulls + limit):
            rec.cleared[k] = st.heading  # past and clear (Rule 13(d))
            rec.ended[k] = t
        if k in rec.cleared:
            sit = "none"
        out.extend(Other(tg.name, p, tg.length, tg.beam, sit, required) for p in preds)
        if sit != "none" and required >= 0.0:  # in open water she may steer another course
            out.extend(Other(tg.name, p, tg.length, tg.beam, sit, required, spread=True)
                       for p in predictor.spread(k, st, preds[0], tg.beam))
    return out


def _judged(stopped: set[int], k: int, st: TargetState) -> None:
    """Target ``k``'s situation was just judged on ``st``: it is judged again once under way
    only if it is not under way now (slower than ``UNDER_WAY_MS``: her heading the one she
    lies at, not a course). A turn of a ship under way is not judged again: it may be her
    action to keep clear."""
    if st.speed < UNDER_WAY_MS:
        stopped.add(k)
    else:
        stopped.discard(k)


def _beyond_reach(own: tuple[float, float, float, float], st: TargetState, tg: Target,
                  ship: ShipProfile, cfg: EncounterSettings, fastest: float, over: float
                  ) -> bool:
    """Whether a ship is too far to matter to any manoeuvre judged over ``over`` s: were
    both to sail straight at each other (own ship at ``fastest`` m/s, the other at its
    speed, as its predictions move it), they would still be apart by more than twice the
    safe distance and their hulls' diagonals."""
    near = math.hypot(st.x - own[0], st.y - own[1])
    hulls = math.hypot(ship.length, ship.beam) + math.hypot(tg.length, tg.beam)
    return near - (fastest + st.speed) * over > 2.0 * cfg.safe_distance + hulls + 4.0 * ship.length


def _passed(sit: str, own: tuple[float, float, float, float], st: TargetState,
            clear: float) -> bool:
    """Whether one ship has passed the other where one overtakes (Rule 13(d): until finally
    past and clear): the one overtaken astern of the other by ``clear`` m (the hulls and
    the distance kept), so that the way back to the route ahead of it opens no new risk. A
    slower ship ahead that own ship waits behind is not passed, however the two diverge
    for a while. Other situations: True."""
    if sit not in ("overtaking", "overtaken"):
        return True
    ox, oy, oh, _ = own
    ahead = (st.x - ox) * math.cos(oh) + (st.y - oy) * math.sin(oh)
    if sit == "overtaking":  # own ship passed it: the other now well astern of own ship
        return ahead < -clear
    behind = (ox - st.x) * math.cos(st.heading) + (oy - st.y) * math.sin(st.heading)
    return behind < -clear  # the other passed own ship: own now well astern of her


def open_water(network: RouteNetwork, own_xy: tuple[float, float],
               other_xy: tuple[float, float], safe: float, ship: ShipProfile,
               other_beam: float) -> bool:
    """Whether two ships meet in open water: the water where each is is wide enough for the
    two to pass the ``safe`` distance (m) apart, its DWC there (the half width of its
    cross-section) at least the safe distance, the larger half beam and own ship's margin
    (else they are in a channel, where ships pass by their margins and meet only where the
    DWC holds both). A ship near the shore of a wide reach (a ferry at her pier across a
    fjord) is in open water: the room is the reach's, not her own clearance."""
    w = room_at(network, np.array([own_xy, other_xy], float))
    return bool(np.min(w) >= _open_room(safe, ship, other_beam))


def room_at(network: RouteNetwork, xy: np.ndarray) -> np.ndarray:
    """The room (m) at points (n, 2) in water: the DWC there, at least their own clearance."""
    return ridge_dwc(network, xy, network.waterway.clearance(xy[:, 0], xy[:, 1]))


def _open_room(safe: float, ship: ShipProfile, other_beam: float) -> float:
    """The room (m, DWC) where two ships pass ``safe`` m apart (see :func:`open_water`)."""
    return safe + 0.5 * max(ship.beam, other_beam) + ship.margin


__all__ = ["EncounterSettings", "FOLLOWERS", "Record", "simulate"]

