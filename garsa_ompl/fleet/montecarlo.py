"""A Monte Carlo of encounters: randomised open-water encounters of own ship with one to three
ships, each run for every follower and judged alike, as one batch on the fleet's engine (in
this process, on a Dask ``LocalCluster``, or on a cluster's scheduler: :func:`run_study`).

Every encounter is drawn from its own seeded generator, so a batch is the same wherever it
runs. Own ship sails from (-6, 0) NM to (6, 0) NM at 10 kn as in the Imazu cases; each target
is met near own ship's track: it passes a point within 2 NM of the middle of it, off the track
by up to a few hundred metres and early or late by up to two minutes, from any direction
(slower when it comes from astern, so that it is overtaken), at 6-16 kn, 50-250 m long.
"""

from __future__ import annotations

import math
import resource
import time
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from ..encounter.imazu import NM, OWN_GOAL, OWN_SPEED_KN, OWN_START, open_sea
from ..encounter.record import EncounterSettings
from ..encounter.run import encounter
from ..encounter.simulate import FOLLOWERS
from ..encounter.targets import KN, Target
from ..errors import ParameterError
from ..network.graph import RouteNetwork, build_network
from ..ship import ShipProfile
from ..validate import is_int
from ..water.waterway import Waterway

#: A Monte Carlo task's memory (bytes): the interpreter, the open sea's network, one run.
TASK_BYTES = 600 * 2**20
#: Encounters a batch holds at most.
MAX_ENCOUNTERS = 100_000


@dataclass(frozen=True)
class EncounterTask:
    """One randomised encounter (``index`` in the batch, drawn from ``seed``), run for each
    of ``followers`` with loop step ``dt`` (s) and ``safe_distance`` (m)."""

    index: int
    seed: int
    followers: tuple[str, ...] = FOLLOWERS
    dt: float = 1.0
    safe_distance: float = 500.0


@dataclass
class EncounterOutcome:
    """What one encounter gave for each follower: arrived, collisions, least hull distance
    (m), the rules broken (one text per target whose verdict is not ``ok``), the situations
    met, the time lost (s) and the loop's p95 cycle (ms); with the targets drawn, the wall
    time (s) and the worker's peak RSS (kB)."""

    index: int
    targets: list[dict[str, float]]
    results: dict[str, dict[str, Any]] = field(default_factory=dict)
    seconds: float = 0.0
    peak_rss_kb: int = 0


def own_ship() -> ShipProfile:
    """Own ship of the batch: 100 x 16 m at 10 kn, 1 deg/s, the Imazu benchmark's."""
    return ShipProfile(beam=16, length=100, v_max=OWN_SPEED_KN * KN, r_max=math.radians(1.0),
                       a_max=0.05, j_max=0.01)


def draw_targets(seed: int) -> list[Target]:
    """The targets of the encounter drawn from ``seed`` (see the module doc), local m."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 4))
    v_own = OWN_SPEED_KN * KN
    out = []
    for k in range(n):
        rel = float(rng.uniform(0.0, 360.0))  # the target's course against own ship's, deg
        astern = min(rel, 360.0 - rel) < 30.0  # same way: own ship comes up on it
        speed = (float(rng.uniform(0.3, 0.7)) * v_own if astern
                 else float(rng.uniform(6.0, 16.0)) * KN)
        length = float(rng.uniform(50.0, 250.0))
        meet_x = float(rng.uniform(-2.0, 2.0)) * NM
        miss = float(rng.uniform(-300.0, 300.0))
        late = float(rng.uniform(-120.0, 120.0))
        t_meet = (meet_x - OWN_START[0]) / v_own + late
        course = -math.radians(rel)  # counter-clockwise from +x (own ship heads +x)
        run = speed * t_meet
        mx, my = meet_x - miss * math.sin(course), miss * math.cos(course)
        x0, y0 = mx - run * math.cos(course), my - run * math.sin(course)
        out.append(Target(f"T{k + 1}", (x0, y0), course, speed, length, length / 6.5))
    return out


@lru_cache(maxsize=1)
def _sea() -> RouteNetwork:
    # 40 NM across: the fastest target starts some 13 NM from the meeting point
    return build_network(Waterway.from_geometry(open_sea(20.0), name="open sea"), ds=50.0)


def run_encounter_task(task: EncounterTask) -> EncounterOutcome:
    """Run one encounter for every follower (on a worker)."""
    t0 = time.perf_counter()
    net = _sea()
    ship = own_ship()
    targets = draw_targets(task.seed)
    path = np.array([OWN_START, OWN_GOAL])
    settings = EncounterSettings(safe_distance=task.safe_distance, dt=task.dt,
                                 start_speed=ship.v_max)
    out = EncounterOutcome(task.index, [
        {"x": round(t.position[0], 1), "y": round(t.position[1], 1),
         "course_deg": round(math.degrees(t.course), 1), "speed_kn": round(t.speed / KN, 2),
         "length_m": round(t.length, 1)} for t in targets])
    for fol in task.followers:
        e = encounter(net, OWN_START, OWN_GOAL, targets, ship, fol, settings=settings,
                      path=path)
        end = float(e.record.own[-1][0]) - OWN_START[0]
        out.results[fol] = {
            "arrived": e.arrived, "collisions": len(e.collisions),
            "min_distance_m": round(e.min_distance_m, 1),
            "broken": [f"{x.target}: {x.verdict}" for x in e.encounters if x.verdict != "ok"],
            "situations": [x.situation for x in e.encounters],
            "time_lost_s": None if e.arrival_s is None else round(
                e.arrival_s - end / ship.v_max, 1),
            "cycle_p95_ms": e.cycle_ms["p95"]}
    out.seconds = time.perf_counter() - t0
    out.peak_rss_kb = int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
    return out


def encounter_tasks(n: int, seed: int = 0, followers: tuple[str, ...] = FOLLOWERS,
                    dt: float = 1.0, safe_distance: float = 500.0) -> list[EncounterTask]:
    """``n`` randomised encounters (seeds ``seed``, ``seed + 1``, ...)."""
    if not (is_int(n) and 1 <= n <= MAX_ENCOUNTERS):
        raise ParameterError(f"n must be 1-{MAX_ENCOUNTERS}, got {n!r}")
    bad = [f for f in followers if f not in FOLLOWERS]
    if bad or not followers:
        raise ParameterError(f"followers must be some of {', '.join(FOLLOWERS)}, got "
                             f"{list(followers)!r}")
    EncounterSettings(safe_distance=safe_distance, dt=dt)  # checks both
    return [EncounterTask(k, int(seed) + k, tuple(followers), float(dt), float(safe_distance))
            for k in range(int(n))]


def run_monte_carlo(tasks: list[EncounterTask], workers: int = 1,
                    scheduler: str | None = None, progress: Any = None
                    ) -> list[EncounterOutcome]:
    """Run a batch on the fleet's engine (:func:`~garsa_ompl.fleet.study.run_study`):
    in this process, on ``workers`` local Dask workers, or on ``scheduler``'s cluster."""
    from .study import run_study

    return run_study(tasks, workers=workers, scheduler=scheduler, progress=progress,
                     fn=run_encounter_task, need_bytes=TASK_BYTES)


__all__ = ["EncounterOutcome", "EncounterTask", "draw_targets", "encounter_tasks",
           "own_ship", "run_encounter_task", "run_monte_carlo"]
