"""GARSA's follower in the loop: the planned path, offset to starboard (or slowed, or held
in a wide reach) as the rules and the water ask, its speed a ruckig profile regenerated online
from the ship's current speed and acceleration; a path replanned with OMPL only round a ship
that does not move."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import shapely
import shapely.affinity

from ..field.axis import ridge_dwc
from ..field.obstacles import Obstacles, StaticObstacle
from ..geometric.request import PlanRequest
from ..network.graph import RouteNetwork
from ..polyline import arc_length, point_at
from ..ship import ShipProfile
from .colreg import GIVES_WAY
from .cpa import cpa, velocity
from .manoeuvre import (
    OFFSET_STEP_M,
    OFFSETS_M,
    SPEEDS,
    Judgement,
    Manoeuvre,
    Other,
    choose,
    in_water,
    judge,
    judge_times,
    lateral,
    offset_path,
    ramp_length,
    ramp_probe,
    steerage,
)
from .own_path import OnlineSpeed, OwnPath
from .prediction import Prediction
from .record import EncounterSettings, Record
from .replan import replan
from .spacetime import frame, way_through

#: Seconds between decisions while a risk lasts.
DECIDE_S = 5.0
#: A ship slower than this (m/s) does not move: a moored or anchored ship.
STILL_MS = 0.3
#: A stand-on ship acts when the give-way ship has not acted this many seconds before the
#: CPA (Rule 17(a)(ii)): at 10 kn, time for a starboard alteration that opens the CPA to
#: half a nautical mile.
STAND_ON_LEAD_S = 480.0
#: The way back to the route is taken when it keeps this share of the distance kept (open
#: water) beyond that distance from every ship.
RETURN_SPARE = 0.5
#: While an encounter lasts, a faster manoeuvre than the one held is taken only when it
#: keeps this share of the distance kept beyond it (and the switch's own margin).
RESUME_SPARE = 0.25
#: Where no manoeuvre clears, the one held is kept unless another keeps this share of the
#: distance kept (open water) more (:func:`~garsa_ompl.encounter.manoeuvre.choose`).
HOLD_SHARE = 0.05
#: The speed factors of stopping on the way in a move aside.
STOP_SPEEDS = (0.4, 0.2, 0.0)
#: Where nothing clears, a way through in time is looked for this far ahead (s).
WAY_HORIZON_S = 300.0
#: A way through not taken is looked for again this many seconds later at the soonest (but
#: at a second alteration).
WAY_AGAIN_S = 15.0
#: Sailing a way through: the speed (m/s) added per metre behind its schedule.
SCHEDULE_GAIN = 0.2


class RuckigFollower:
    """GARSA's follower: the planned path, offset to starboard where the rules ask, its
    speed a ruckig profile regenerated every step."""

    #: look for a way through in time where nothing clears or a second alteration is due
    #: (:class:`TimedFollower`)
    ways = False

    def __init__(self, network: RouteNetwork, base: OwnPath, ship: ShipProfile, cruise: float,
                 cfg: EncounterSettings, request: PlanRequest) -> None:
        self.network, self.base, self.ship, self.cruise = network, base, ship, cruise
        self.cfg, self.request = cfg, request
        self.path = base
        self.s = 0.0
        self.speed = OnlineSpeed(ship, cfg.dt, min(cfg.start_speed, ship.v_max))
        self.manoeuvre = Manoeuvre()
        self.free = False  # standing on, free to act (Rule 17(a)(ii)) until the encounter ends
        self.offset = 0.0  # the offset the current path holds, m
        self.frame = (0.0, 0.0)  # the ship's lateral offset (m) and slope across the base
        self.aside = 0.0  # the current path's ramp (m): sailed at steerage way at least
        self.ramps: dict[float, float] = {}  # each candidate offset's ramp (m)
        # a way through in time: its times (s) and arc positions (m) along the path
        self.schedule: tuple[np.ndarray, np.ndarray] | None = None
        self.way: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # (judged one)
        self.next_way = 0.0
        self.next_decision = 0.0
        self.replan_failures = 0
        self.accel = 0.0
        self.last_heading = base.at(0.0)[2]
        self.turn = 0.0

    def pose(self) -> tuple[float, float, float, float]:
        x, y, h = self.path.at(self.s)
        return (x, y, h, self.speed.v)

    def arrived(self) -> bool:
        return self.path is self.base and self.s >= self.base.length - 1.0

    def _dwc(self, xy: np.ndarray) -> np.ndarray:
        own = self.network.waterway.clearance(xy[:, 0], xy[:, 1])
        return ridge_dwc(self.network, xy, own)

    def step(self, t: float, dt: float, others: list[Other], rec: Record) -> None:
        risky = any(o.situation != "none" for o in others)
        if t >= self.next_decision and (risky or not self.manoeuvre.keeps):
            self._decide(t, others, risky, rec)
            self.next_decision = t + DECIDE_S
        limit = self.path.limit_ahead(self.s, self.speed.v, self.ship.a_max)
        want = self.cruise * self.manoeuvre.speed
        if self.schedule is not None and t + dt <= self.schedule[0][-1]:
            times, arc = self.schedule  # a way through in time: its speeds, kept to
            ahead = float(np.interp(t + dt, times, arc))
            feed = (float(np.interp(t + dt + DECIDE_S, times, arc)) - ahead) / DECIDE_S
            want = min(self.cruise, max(0.0, feed + SCHEDULE_GAIN * (ahead - self.s)))
        elif self.s < self.aside and self.manoeuvre.way:  # moving aside: steerage way
            want = max(want, steerage(self.cruise))
        run, v, a = self.speed.step(min(want, limit))
        self.s = min(self.s + run, self.path.length)
        self.accel = a

    def _decide(self, t: float, others: list[Other], risky: bool, rec: Record) -> None:
        x, y, h, v = self.pose()
        here = np.array([x, y])
        s_base, d_now, slope = lateral(self.base.xy, self.base.s, here, h)
        self.frame = (d_now, slope)
        current = self.manoeuvre
        # every encounter over: back to the route, when that keeps clear of every ship
        offsets = OFFSETS_M if risky else (0.0,)
        speeds = SPEEDS if risky else (1.0,)
        stand_on_free = self.free or self._stand_on_free(here, v, others)
        self.free = stand_on_free and risky
        gives_way = any(GIVES_WAY[o.situation] for o in others)
        reach = self.cruise * self.cfg.horizon + 2.0 * ramp_length(
            max(abs(d) for d in OFFSETS_M), self.ship, self.cruise)
        judged: dict[float, list[Judgement]] = {}
        if risky and current.timed:  # on a way through in time: held while it clears
            held_way = self._held_way(t, v, others, current, stand_on_free, gives_way)
            if held_way is not None and held_way.lawful and held_way.margin >= 0.0:
                return

        # moving aside, a ship keeps steerage way; she may also stop on the way (Rule 8(e):
        # take all way off), judged so: on the path she sails, no steerage way to keep
        stop = risky and self.s < self.aside

        def judged_at(d: float) -> list[Judgement]:
            if d not in judged:
                path = self._candidate_path(s_base, d)
                ok = d == self.offset == 0.0 or in_water(path, self.network.waterway,
                                                         self.ship, reach,
                                                         self._clear_below(path, s_base))
                aside = self.ramps.get(d, 0.0)
                judged[d] = [judge(Manoeuvre(d, f), path, self.ship, v, self.cruise, others,
                                   self.cfg.horizon, self._dwc, current, stand_on_free, ok,
                                   gives_way, self.frame[0], aside) for f in speeds]
                if stop and d == self.offset:
                    judged[d] += [judge(Manoeuvre(d, f, way=False), path, self.ship, v,
                                        self.cruise, others, self.cfg.horizon, self._dwc,
                                        current, stand_on_free, ok, gives_way,
                                        self.frame[0], 0.0) for f in STOP_SPEEDS]
            return judged[d]

        # while an encounter lasts an alteration is held or grown, not undone by steps
        # (Rule 8(b), (d): large, readily apparent, until past and clear)
        held = [d for d in offsets if not risky or current.offset == 0.0
                or d * current.offset > 0.0 and abs(d) >= abs(current.offset)] or list(offsets)
        kept = max((o.required for o in others), default=0.0)
        switch = 2.0 + 0.05 * kept
        # (in a channel, where ships pass by their margins, a share of the margin)
        resume = RESUME_SPARE * max(kept, self.ship.margin) if risky else 0.0
        hold = HOLD_SHARE * kept  # (none in a channel: there a metre counts)
        best = choose([j for d in held for j in judged_at(d)], current, switch, resume, hold)
        if best.margin < 0.0 or not best.lawful:
            best = choose([j for d in offsets for j in judged_at(d)], current, switch, resume,
                          hold)
        # nothing clears, or a second alteration of course while the encounter lasts (one
        # that undoes the last is seldom sailed), in open water: a way through in time,
        # taken only where it clears with room to spare (a share of the distance kept, as
        # for speeding up again: a way is sailed on a schedule the ship keeps only
        # roughly), held while it clears
        flip = current.offset != 0.0 and not current.timed and \
            best.manoeuvre.offset != current.offset
        open_water = all(o.required >= 0.0 for o in others if o.situation != "none")
        if self.ways and risky and open_water and (
                best.margin < 0.0 and t >= self.next_way or flip):
            way = self._way_through(t, s_base, v, others, current, stand_on_free, gives_way,
                                    reach)
            if way is not None and way.lawful and way.margin >= RESUME_SPARE * kept:
                best = way
            else:
                self.next_way = t + WAY_AGAIN_S
        spare = RETURN_SPARE * kept
        if not risky and best.margin < spare:
            # not yet clear to return: keep the manoeuvre (a return that passes a ship by
            # just the distance kept would turn it into a new encounter on the way)
            return
        if best.manoeuvre != current or best.manoeuvre.timed:
            self._take(best)
            rec.decisions.append((t, best.manoeuvre.offset, best.manoeuvre.speed, best.why))
        if risky and (best.margin < 0.0 or best.manoeuvre.speed == 0.0):
            # nothing clears, or only waiting does: where a ship that does not move is in
            # the way, waiting will not clear it
            self._maybe_replan(t, others, rec)

    def _way_through(self, t: float, s_base: float, v: float, others: list[Other],
                     current: Manoeuvre, stand_on_free: bool, gives_way: bool, reach: float
                     ) -> Judgement | None:
        """A way through the ships in time (:func:`~garsa_ompl.encounter.spacetime.way_through`)
        from where the ship is, judged as every candidate is: its offsets along the route
        smoothed over a ship's length (at most 200 m), then held where it ends; its schedule
        kept to, then the cruising speed."""
        d_now = self.frame[0]
        found = way_through(self.base.xy, self.base.s, self.network.waterway, self.ship,
                            self.cruise, s_base, d_now, others,
                            min(self.cfg.horizon, WAY_HORIZON_S))
        if found is None:
            return None
        step = OFFSET_STEP_M
        moved = np.r_[True, np.diff(found.s) > 0.0]
        dense = s_base + step * np.arange(int((found.s[-1] - s_base) // step) + 1)
        d = np.interp(dense, found.s[moved], found.d[moved])
        w = max(1, int(min(self.ship.length, 200.0) / step) // 2)
        d = np.convolve(np.pad(d, w, mode="edge"), np.ones(2 * w + 1) / (2 * w + 1), "valid")
        pts, normal, _ = frame(self.base.xy, self.base.s, dense)
        part = pts + d[:, None] * normal
        part[0] = self.pose()[:2]
        rest = np.zeros((0, 2))
        if dense[-1] + step < self.base.s[-1]:
            room = self.base.clear - self.ship.min_clearance - 1.0
            rest = offset_path(self.base.xy, self.base.s, dense[-1] + step, d[-1], d[-1],
                               ramp_length(0.0, self.ship, self.cruise), room=room)
        path = np.vstack([part, rest])
        arc = arc_length(path)
        at = arc[np.clip(np.searchsorted(dense, found.s - 1e-6), 0, len(dense) - 1)]
        at = np.maximum.accumulate(at)
        run = _scheduled(judge_times(float(self.cfg.horizon)), found.t, at, self.cruise)
        own_xy = point_at(path, arc, np.clip(run, 0.0, arc[-1])).T
        ok = in_water(path, self.network.waterway, self.ship, reach,
                      self._clear_below(path, s_base))
        candidate = Manoeuvre(float(round(d[-1])), 1.0, timed=True)
        j = judge(candidate, path, self.ship, v, self.cruise, others, self.cfg.horizon,
                  self._dwc, current, stand_on_free, ok, gives_way, d_now, 0.0, own_xy)
        self.way = (t + found.t, at, path)
        return dataclasses.replace(j, why=j.why or f"a way through in time ({found.level:+.0f} m)")

    def _held_way(self, t: float, v: float, others: list[Other], current: Manoeuvre,
                  stand_on_free: bool, gives_way: bool) -> Judgement | None:
        """The way through in time being sailed, judged from where the ship is: its schedule
        kept from now on (then the cruising speed)."""
        if self.schedule is None:
            return None
        st, sa = self.schedule
        later = _scheduled(t + judge_times(float(self.cfg.horizon)), st, sa, self.cruise)
        run = np.clip(self.s + later - float(np.interp(t, st, sa)), 0.0, self.path.length)
        own_xy = point_at(self.path.xy, self.path.s, run).T  # (from where she is)
        sel = self.path.s > self.s
        path = np.vstack([self.pose()[:2], self.path.xy[sel]])
        return judge(current, path, self.ship, v, self.cruise, others, self.cfg.horizon,
                     self._dwc, current, stand_on_free, True, gives_way, self.frame[0], 0.0,
                     own_xy)

    def _candidate_path(self, s_base: float, offset: float) -> np.ndarray:
        d_now, slope = self.frame
        self.ramps[offset] = 0.0
        if offset == self.offset:  # keeping the offset: the path sailed now, as it is
            self.ramps[offset] = max(0.0, self.aside - self.s)
            sel = self.path.s > self.s
            return np.vstack([self.pose()[:2], self.path.xy[sel]])
        if offset == 0.0 and abs(d_now) < 1.0 and abs(slope) < 0.02:
            sel = self.base.s > s_base
            return np.vstack([self.pose()[:2], self.base.xy[sel]])
        ramp = ramp_length(offset - d_now, self.ship, self.cruise)
        room = self.base.clear - self.ship.min_clearance - 1.0
        for _ in range(6):  # the ship's own heading across the path bends it more
            # (the ramp's bends are asked of the path's first points only)
            sailed = ramp
            head = int(ramp / OFFSET_STEP_M) + 3
            upto = head * OFFSET_STEP_M + ramp_probe(ramp)
            path = offset_path(self.base.xy, self.base.s, s_base, d_now, offset, ramp, slope,
                               room=room, upto=upto)
            if _max_curvature(path[:head]) <= self.ship.r_max / max(self.cruise, 0.5) * 1.05:
                break
            ramp *= 1.4
        if s_base + upto < self.base.s[-1]:  # (else the part is the whole)
            path = offset_path(self.base.xy, self.base.s, s_base, d_now, offset, sailed, slope,
                               room=room)
        path[0] = self.pose()[:2]
        self.ramps[offset] = ramp
        return path

    def _clear_below(self, path: np.ndarray, s_base: float) -> np.ndarray:
        """A lower bound (m) of the shore's clearance at each point of a candidate ``path``
        (offset from the base every ``OFFSET_STEP_M`` from ``s_base``): the clearance is
        1-Lipschitz, so a point keeps that of a base sample less its distance from it (the
        two samples about its arc position; for any other path, the path sailed now, the
        bound holds too, only looser)."""
        base = self.base
        k = np.searchsorted(base.s, s_base + OFFSET_STEP_M * np.arange(len(path)))
        a, b = np.clip(k - 1, 0, len(base.s) - 1), np.clip(k, 0, len(base.s) - 1)
        return np.maximum(base.clear[a] - np.hypot(*(path - base.xy[a]).T),
                          base.clear[b] - np.hypot(*(path - base.xy[b]).T))

    def _take(self, best: Judgement) -> None:
        """Take a manoeuvre: a new offset gets its path (from where the ship is, heading as it
        heads); a new speed alone keeps the path. Back at offset 0, the way back is the new
        planned path."""
        self.manoeuvre = best.manoeuvre
        if best.manoeuvre.timed and self.way is not None:
            times, arc, path = self.way
            self.path = OwnPath(path, self.network, self.ship, self.request.xi)
            self.s, self.aside, self.offset = 0.0, 0.0, math.nan
            self.schedule = (times, arc)
            return
        if best.manoeuvre.offset == self.offset:
            return
        self.schedule = None
        self.path = OwnPath(best.path, self.network, self.ship, self.request.xi)
        self.s = 0.0
        self.aside = self.ramps.get(best.manoeuvre.offset, 0.0)
        self.offset = best.manoeuvre.offset
        if self.offset == 0.0:
            self.base = self.path

    def _stand_on_free(self, here: np.ndarray, v: float, others: list[Other]) -> bool:
        """Rule 17(a)(ii): own ship, standing on, may act as soon as it is apparent that the
        give-way ship is not acting: its CPA on the present courses is still under the
        distance own ship keeps, though the CPA is no more than ``STAND_ON_LEAD_S`` ahead
        (by then a ship keeping out of the way would have acted)."""
        _, _, h, _ = self.pose()
        for o in others:
            if o.situation in ("crossing-stand-on", "overtaken") and not o.spread:
                oxy, oh = o.prediction.at(o.prediction.t[:2])
                ov = np.hypot(*(oxy[1] - oxy[0])) / max(o.prediction.t[1] - o.prediction.t[0],
                                                        1e-9)
                d, tc = cpa(here, velocity(h, max(v, 0.1)), oxy[:1],
                            velocity(oh[0], ov)[None, :])
                need = o.required if o.required >= 0 else self.ship.margin
                if d[0] - 0.5 * (self.ship.length + o.length) < need and \
                        0.0 <= tc[0] <= STAND_ON_LEAD_S:
                    return True
        return False

    def _maybe_replan(self, t: float, others: list[Other], rec: Record) -> None:
        """No manoeuvre clears the ships but waiting, or none at all: where one of them does
        not move (moored, at anchor) and is in the way, plan round it (OMPL, the ship as an
        obstacle grown by the distance the manoeuvres keep from it)."""
        still = [o for o in others if _speed(o.prediction) < STILL_MS and o.situation != "none"]
        if not still or rec.replans >= 3 or self.replan_failures >= 2:
            return
        x, y, h, _ = self.pose()
        obstacles = []
        for o in still:
            ox, oy = o.prediction.xy[0]
            hull = shapely.affinity.rotate(shapely.box(ox - 0.5 * o.length, oy - 0.5 * o.beam,
                                                       ox + 0.5 * o.length, oy + 0.5 * o.beam),
                                           float(o.prediction.heading[0]), origin=(ox, oy),
                                           use_radians=True)
            # kept as far from as the manoeuvres are judged to keep (the distance in open
            # water, the margin in a channel)
            keep = o.required if o.required >= 0.0 else self.ship.margin
            obstacles.append(StaticObstacle(hull.buffer(max(keep * 1.1, 10.0)),
                                            name=f"the ship {o.name}"))
        req = dataclasses.replace(self.request, start=(x, y), obstacles=Obstacles.of(obstacles),
                                  start_heading=None, goal_heading=None, reverse=False)
        try:
            res = replan(self.network, req)
        except Exception:  # noqa: BLE001 - the route's corridor may be what the ship blocks
            try:  # the whole water: another route round it
                res = replan(self.network, dataclasses.replace(req, corridor=False))
            except Exception as exc:  # noqa: BLE001 - the loop goes on, the record says why
                self.replan_failures += 1
                rec.decisions.append((t, 0.0, 0.0, f"replanning failed: {exc}"))
                return
        rec.replans += 1
        self.base = OwnPath(res.xy, self.network, self.ship, self.request.xi)
        self.path, self.s, self.offset, self.schedule = self.base, 0.0, 0.0, None
        self.manoeuvre = Manoeuvre()
        rec.decisions.append((t, 0.0, 1.0, "replanned round " + ", ".join(o.name for o in still)))


class TimedFollower(RuckigFollower):
    """GARSA's follower with a way through in time (:mod:`~garsa_ompl.encounter.spacetime`)
    where no offset of the route clears the ships, or where a second alteration would undo
    the first while the encounter lasts: held while it clears."""

    ways = True


def _scheduled(times: np.ndarray, st: np.ndarray, sa: np.ndarray, cruise: float
               ) -> np.ndarray:
    """The arc positions (m) at ``times`` (s) of a schedule (times ``st`` s, arc positions
    ``sa`` m): kept to while it lasts, then sailed on at ``cruise`` m/s."""
    return np.where(times <= st[-1], np.interp(times, st, sa),
                    sa[-1] + cruise * (times - st[-1]))


def _max_curvature(xy: np.ndarray) -> float:
    """The largest curvature (1/m) of a polyline sampled evenly (vertex turn / spacing)."""
    d = np.diff(xy, axis=0)
    if len(d) < 2:
        return 0.0
    h = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs(np.remainder(np.diff(h) + math.pi, 2 * math.pi) - math.pi)
    ds = 0.5 * (np.hypot(*d[1:].T) + np.hypot(*d[:-1].T))
    return float(np.max(turn / np.maximum(ds, 1e-9)))


def _speed(p: Prediction) -> float:
    if len(p.t) < 2:
        return 0.0
    return float(np.hypot(*(p.xy[1] - p.xy[0])) / max(p.t[1] - p.t[0], 1e-9))
