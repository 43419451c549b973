"""Real traffic replayed round own ship: one real ship's passage sailed by own ship among the
others as recorded (:func:`replay`), and a day's passages as a study on the fleet's engine
(:class:`ReplayTask`, :func:`run_replay_task`: one task per passage, results in task order).

Own ship is the real ship: its length and beam from its static data (each overridable), its
cruising speed the real ship's median speed under way, its start its position at the
departure time and its goal its last fix under way, both moved along the real track to where
a plan's clearance need is met (:mod:`~garsa_ompl.encounter.real`). The encounter's clock
starts when the real ship is at that start: the other ships are where they really were.
"""

from __future__ import annotations

import dataclasses
import math
import resource
import time
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from ..encounter.real import PassageEnds, held_against, passage_ends
from ..encounter.record import EncounterSettings
from ..encounter.run import encounter
from ..encounter.targets import KN
from ..encounter.verdict import Encounter
from ..errors import GarsaError, ParameterError
from ..io import read_map
from ..io.ais import AisTraffic, Trip, iso, read_ais
from ..network.graph import RouteNetwork, build_network
from ..ship import ShipProfile
from .study import StudyMap

#: Own ship's speed under way is the median of the real ship's fixes above this (kn).
UNDERWAY_KN = 1.0
#: A passage of a day's study: a trip that sails at least this far under way (m).
PASSAGE_M = 1000.0


def replay_safe_distance(length: float) -> float:
    """The hull-to-hull distance (m) a replay keeps by default: 150 m for a ship over
    100 m, one and a half ship lengths for a smaller one, at least 30 m."""
    return 150.0 if length > 100.0 else float(max(30.0, 1.5 * length))


@dataclass(frozen=True)
class Replay:
    """A real ship's passage sailed by own ship: the judged run, the ``real`` block of
    ``summary.json``, the passage's ends on the real track, the real trip, own ship and
    the departure (unix s: the encounter's time 0)."""

    result: Encounter
    real: dict[str, Any]
    ends: PassageEnds
    trip: Trip
    ship: ShipProfile
    depart: float
    settings: EncounterSettings


def own_trip(traffic: AisTraffic, mmsi: int | str, depart: float | None) -> Trip:
    """The trip of ``mmsi`` (an MMSI, or a trip's name ``MMSI#k``) own ship sails: the one
    under way at ``depart`` (unix s), else the next to start, else (no ``depart``) the first
    that is a passage. A ParameterError naming the ship and its trips' times otherwise."""
    text = str(mmsi)
    base = int(text.split("#")[0]) if text.split("#")[0].isdigit() else -1
    trips = traffic.trips_of(base)
    if "#" in text:
        named = [tr for tr in trips if tr.name == text]
        if not named:
            raise ParameterError(f"MMSI {base} has no trip {text!r} (its trips: "
                                 + ", ".join(tr.name for tr in trips) + ")")
        return named[0]
    moving = [tr for tr in trips if tr.underway[0] >= 0] or trips
    if depart is None:
        passages = {tr.name for tr in traffic.passages(PASSAGE_M)}
        long = [tr for tr in moving if tr.name in passages]
        return (long or moving)[0]
    for tr in moving:
        a, b = tr.underway
        if tr.t[max(a, 0)] - 1e-6 <= depart <= tr.t[b] or tr.t[0] >= depart:
            return tr
    spans = ", ".join(f"{iso(tr.t[0])}-{iso(tr.t[-1])[11:]}" for tr in trips)
    raise ParameterError(f"MMSI {base} is not under way at or after --depart {iso(depart)} "
                         f"(its trips on the map: {spans})")


def own_ship(trip: Trip, base: ShipProfile, length: float | None = None,
             beam: float | None = None, speed_kn: float | None = None) -> ShipProfile:
    """``base`` with the real ship's length and beam (unless given) and its cruising speed
    (``speed_kn``, else the median of its speeds under way) as ``v_max``."""
    if speed_kn is None:
        a, b = trip.underway
        sog = trip.sog[max(a, 0):b + 1] / KN
        sog = sog[sog >= UNDERWAY_KN]
        speed_kn = float(np.median(sog)) if len(sog) else base.v_max / KN
    v = float(np.clip(speed_kn * KN, 0.5, 25.7))
    return dataclasses.replace(base, length=float(length or trip.length),
                               beam=float(beam or trip.beam), v_max=v)


def replay(network: RouteNetwork, traffic: AisTraffic, trip: Trip, ship: ShipProfile,
           depart: float | None = None, follower: str = "ruckig",
           settings: EncounterSettings | None = None,
           start: tuple[float, float] | None = None, goal: tuple[float, float] | None = None,
           **plan_options: Any) -> Replay:
    """Own ship (``ship``, see :func:`own_ship`) sails ``trip``'s passage from ``depart``
    (unix s; default when it first gets under way) among every other trip of ``traffic``;
    ``start``/``goal`` (local m) replace the real ends. ``settings.safe_distance`` None:
    :func:`replay_safe_distance`."""
    a, _ = trip.underway
    first = float(trip.t[max(a, 0)])
    t0 = first if depart is None else max(float(depart), first)
    track = trip.track(0.0)
    ends = passage_ends(track, network.waterway, ship, t0, last=trip.underway[1])
    depart_at = ends.t_start if start is None else t0
    cfg = settings or EncounterSettings(safe_distance=replay_safe_distance(ship.length))
    speed_then = float(np.interp(depart_at, trip.t, trip.sog))
    cfg = dataclasses.replace(cfg, start_speed=float(min(speed_then, ship.v_max, 30.0)))
    targets = traffic.targets(depart_at, without=trip.name)
    s = ends.start if start is None else start
    g = ends.goal if goal is None else goal
    result = encounter(network, s, g, targets, ship, follower, speed=ship.v_max,
                       settings=cfg,
                       history=traffic.seen(depart_at, without=trip.name) if cfg.seen_ways
                       else (),
                       **plan_options)
    shifted = dataclasses.replace(ends, t_start=ends.t_start - depart_at,
                                  t_goal=ends.t_goal - depart_at)
    real = held_against(result, trip.track(depart_at), shifted, network.waterway,
                        ship.length, ship.beam, cfg.dt)
    real["departed"] = iso(depart_at)
    return Replay(result, real, shifted, trip, ship, depart_at, cfg)


# -- a day's passages as a study ----------------------------------------------------------------
@dataclass(frozen=True)
class ReplayTask:
    """One passage of a day's study: own ship sails trip ``trip`` of the AIS file
    ``traffic`` on ``map`` (ship, settings and plan options as given: ``ship`` None fields
    taken from the real ship)."""

    index: int
    map: StudyMap
    traffic: str
    trip: str
    base: ShipProfile
    follower: str = "ruckig"
    settings: tuple[tuple[str, Any], ...] = ()
    plan_options: tuple[tuple[str, Any], ...] = ()
    length: float | None = None
    beam: float | None = None
    speed_kn: float | None = None
    depart: float | None = None
    #: the passage's expected cost (:func:`replay_cost`): a study starts the costliest first
    cost: float = 0.0


def replay_cost(traffic: AisTraffic, trip: Trip, depart: float | None = None) -> float:
    """A passage's expected cost (ship-seconds): its duration (s, from ``depart`` where that
    is later than its first fix) times the ships on the scene with it (itself and every other
    trip whose recorded span overlaps its own); the encounter loop's steps each predict and
    judge the ships on the scene."""
    t0, t1 = float(trip.t[0]), float(trip.t[-1])
    if depart is not None:
        t0 = min(max(t0, float(depart)), t1)
    others = sum(1 for tr in traffic.trips if tr is not trip
                 and float(tr.t[0]) <= t1 and float(tr.t[-1]) >= t0)
    return (t1 - t0) * (1 + others)


@dataclass
class ReplayOutcome:
    """A passage's row of ``index.csv`` (and the replay itself, for its folder, or the
    reason it failed), its wall time (s) and its worker's peak RSS (kB)."""

    index: int
    row: dict[str, Any]
    replay: Replay | None = None
    error: str = ""
    wall_s: float = 0.0
    peak_rss_kb: int = 0
    extra: dict[str, Any] = field(default_factory=dict)


#: The columns of a day's ``index.csv``.
INDEX_COLUMNS = ("mmsi", "trip", "length_m", "departed", "arrived", "collisions",
                 "min_distance_m", "min_distance_past_ends_m", "safe_distance_m",
                 "passage_s", "real_passage_s", "real_min_distance_m",
                 "real_min_distance_past_ends_m", "lateral_offset_median_m",
                 "lateral_offset_p95_m", "wall_s", "error")


def outcome_row(task: ReplayTask, rp: Replay | None, error: str, wall: float
                ) -> dict[str, Any]:
    """One ``index.csv`` row (see :data:`INDEX_COLUMNS`)."""
    mmsi = task.trip.split("#")[0]
    if rp is None:
        row: dict[str, Any] = dict.fromkeys(INDEX_COLUMNS, "")
        row.update(mmsi=mmsi, trip=task.trip, arrived=False, wall_s=round(wall, 1),
                   error=error)
        return row
    r, real = rp.result, rp.real
    return {"mmsi": mmsi, "trip": task.trip, "length_m": round(rp.ship.length, 1),
            "departed": real["departed"], "arrived": r.arrived,
            "collisions": len(r.collisions),
            "min_distance_m": "" if not math.isfinite(r.min_distance_m)
            else round(r.min_distance_m, 1),
            "min_distance_past_ends_m": "" if not math.isfinite(r.min_distance_past_ends_m)
            else round(r.min_distance_past_ends_m, 1),
            "safe_distance_m": rp.settings.safe_distance,
            "passage_s": "" if r.arrival_s is None else round(r.arrival_s, 1),
            "real_passage_s": real["passage_s"],
            "real_min_distance_m": "" if real["min_distance_m"] is None
            else real["min_distance_m"],
            "real_min_distance_past_ends_m": "" if real["min_distance_past_ends_m"] is None
            else real["min_distance_past_ends_m"],
            "lateral_offset_median_m": real["lateral_offset_m"]["median"],
            "lateral_offset_p95_m": real["lateral_offset_m"]["p95"],
            "wall_s": round(wall, 1), "error": error or ("" if r.arrived else r.reason)}


@lru_cache(maxsize=2)
def _network(study_map: StudyMap) -> RouteNetwork:
    """A worker's network of the study's map (read and built once per worker)."""
    water = read_map(list(study_map.paths), **dict(study_map.read))
    return build_network(water, **dict(study_map.network))


@lru_cache(maxsize=2)
def _traffic(path: str, study_map: StudyMap) -> AisTraffic:
    return read_ais(path, _network(study_map).waterway)


def run_replay_task(task: ReplayTask) -> ReplayOutcome:
    """Run one passage (on a worker); a failure is the outcome's reason, not an error."""
    t0 = time.perf_counter()
    try:
        net = _network(task.map)
        traffic = _traffic(task.traffic, task.map)
        trip = own_trip(traffic, task.trip, task.depart)
        ship = own_ship(trip, task.base, task.length, task.beam, task.speed_kn)
        given = dict(task.settings)
        if given.get("safe_distance") is None:
            given["safe_distance"] = replay_safe_distance(ship.length)
        rp = replay(net, traffic, trip, ship, task.depart, task.follower,
                    EncounterSettings(**given), **dict(task.plan_options))
        error = ""
    except GarsaError as exc:
        rp, error = None, " ".join(str(exc).split())
    wall = time.perf_counter() - t0
    return ReplayOutcome(task.index, outcome_row(task, rp, error, wall), rp, error, wall,
                         resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
