"""``garsa-ompl encounter``: own ship from start to goal among the ships of a traffic file,
with the plan's ship, chart and planning options, written as ``DIR/own.csv``,
``DIR/targets.csv``, ``DIR/summary.json`` and ``DIR/index.html``.

The traffic is scripted (JSON) or real (AIS: an NMEA log, a MarineCadastre or DMA CSV, a
folder of per-ship CSVs, told apart by content). With AIS, ``--depart`` sets the clock and
``--own-mmsi`` makes own ship one of the real ships, held against what it did (the
``real`` block of ``summary.json``); ``--own-mmsi all`` sails every real passage in turn,
one folder each and ``index.csv``, on the fleet's Dask engine.

Everything is checked before the run: the options' ranges, the output folder, the traffic
file (target and field named). The outputs appear together. A run that does not reach
the goal, or in which a ship was touched, still writes what it simulated, says why in one
line and exits 1; bad input exits 2.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import math
import sys
from typing import Any

import numpy as np

from ..encounter.record import EncounterSettings
from ..encounter.run import encounter
from ..encounter.targets import KN
from ..encounter.verdict import Encounter
from ..errors import ParameterError
from ..fleet.replay import (
    INDEX_COLUMNS,
    Replay,
    ReplayTask,
    own_ship,
    own_trip,
    replay,
    replay_cost,
    replay_safe_distance,
    run_replay_task,
)
from ..fleet.study import StudyMap, probe_scheduler, run_study
from ..geometric.request import PlanRequest
from ..io import write_text
from ..io.ais import AisTraffic, Trip, iso, parse_depart, read_ais
from ..io.ais_read import is_json
from ..io.atomic import Outputs, output_folder
from ..io.fleet import csv_cell
from ..io.inputs import input_path
from ..io.tracks import write_encounter
from ..io.traffic import read_traffic
from ..network.graph import RouteNetwork
from ..ship import ShipProfile
from ..water.waterway import Waterway
from .encounter_page import encounter_data, encounter_page
from .fleet_cli import default_workers
from .load import load_network, network_options, plan_request_of, ship_of, with_ends, xi_of
from .parser import PROG
from .text import Stages

OUTPUTS = ("own.csv", "targets.csv", "summary.json", "index.html")
#: Plan iterations (and seed) of a replay without --iterations/--time: the same traffic
#: gives the same replay.
REPLAY_ITERATIONS = 1500


def cmd_encounter(args: argparse.Namespace) -> int:
    ship = ship_of(args)
    if args.speed is not None:  # own ship sails at --speed: its v_max for the run
        ship = dataclasses.replace(ship, v_max=args.speed * KN)
    xi = xi_of(args)
    request = plan_request_of(args, ship, xi)
    settings = EncounterSettings(safe_distance=args.safe_distance, horizon=args.horizon,
                                 dt=args.dt, max_time=args.max_time,
                                 seen_ways=bool(getattr(args, "seen_ways", False)))
    made = not output_folder(args.out, OUTPUTS).exists()
    try:
        return _run(args, ship, xi, request, settings)
    except BaseException:
        if made and args.out.is_dir() and not any(args.out.iterdir()):
            args.out.rmdir()  # a failed run leaves no empty folder behind
        raise


def given(args: argparse.Namespace, dest: str) -> bool:
    """Whether an option was given (its value differs from its default)."""
    return bool(getattr(args, dest, None) != getattr(args, "defaults", {}).get(dest))


def _check_ais_options(args: argparse.Namespace, ais: bool) -> None:
    if not ais:
        if getattr(args, "seen_ways", False):
            raise ParameterError("--seen-ways applies to AIS traffic, not to a JSON "
                                 "traffic file")
        for dest in ("depart", "own_mmsi", "workers", "scheduler"):
            if getattr(args, dest, None) is not None:
                raise ParameterError(f"--{dest.replace('_', '-')} applies to AIS traffic, "
                                     "not to a JSON traffic file")
    elif args.own_mmsi != "all":
        for dest in ("workers", "scheduler"):
            if getattr(args, dest, None) is not None:
                raise ParameterError(f"--{dest} applies with --own-mmsi all")
    if args.own_mmsi is not None and args.own_mmsi != "all":
        text = str(args.own_mmsi)
        head = text.split("#")[0]
        if not (head.isdigit() and len(head) <= 9):
            raise ParameterError(f"--own-mmsi must be an MMSI (up to 9 digits), a trip "
                                 f"(MMSI#k) or 'all', got {text!r}")
    if args.own_mmsi == "all" and (args.start or args.goal):
        raise ParameterError("--start and --goal do not apply with --own-mmsi all (each "
                             "passage has its own)")
    if args.workers is not None and args.scheduler is not None:
        raise ParameterError("give --workers or --scheduler, not both")
    if args.workers is not None and not 1 <= args.workers <= 1024:
        raise ParameterError(f"--workers must be from 1 to 1024, got {args.workers}")


def _run(args: argparse.Namespace, ship: ShipProfile, xi: float, request: PlanRequest,
         settings: EncounterSettings) -> int:
    ais = not is_json(input_path(args.traffic, "traffic", folder_ok=True))
    _check_ais_options(args, ais)
    depart = parse_depart(args.depart) if args.depart is not None else None
    if args.scheduler is not None:
        probe_scheduler(args.scheduler)
    stages = Stages(show=True if args.verbose else None)
    waterway, net = load_network(args, stages)
    if not ais:
        request = with_ends(args, waterway, request)
        with stages("traffic"):
            targets = read_traffic(args.traffic, waterway)
        with stages("encounter"):
            result = encounter(net, request.start, request.goal, targets, ship, args.follower,
                               speed=ship.v_max, settings=settings, **_options(request))
        return _finish(args, stages, waterway, net, result, ship, xi, settings)
    with stages("traffic"):
        traffic = read_ais(args.traffic, waterway)
    if args.verbose:
        print(f"{PROG}: traffic: {traffic.line()}", file=sys.stderr)
    if args.own_mmsi == "all":
        return _study(args, stages, waterway, net, traffic, ship, xi, request, settings,
                      depart)
    if args.own_mmsi is None:
        request = with_ends(args, waterway, request)
        t0 = traffic.span[0] if depart is None else depart
        targets = traffic.targets(t0)
        with stages("encounter"):
            result = encounter(net, request.start, request.goal, targets, ship, args.follower,
                               speed=ship.v_max, settings=settings,
                               history=traffic.seen(t0) if settings.seen_ways else (),
                               **_options(request))
        return _finish(args, stages, waterway, net, result, ship, xi, settings,
                       extra={"departed": iso(t0)})
    trip = own_trip(traffic, args.own_mmsi, depart)
    ship = _own_ship(args, trip, ship)
    if not given(args, "safe_distance"):
        settings = dataclasses.replace(settings,
                                       safe_distance=replay_safe_distance(ship.length))
    ends: dict[str, tuple[float, float] | None] = {}
    for end in ("start", "goal"):  # --start/--goal replace the real ship's ends
        p = getattr(args, end)
        if p is not None:
            xy = waterway.to_local(np.array([p[:2]]))[0]
            ends[end] = (float(xy[0]), float(xy[1]))
    with stages("encounter"):
        rp = replay(net, traffic, trip, ship, depart, args.follower, settings, **ends,
                    **_replay_options(request))
    return _finish(args, stages, waterway, net, rp.result, rp.ship, xi, rp.settings, rp)


def _own_ship(args: argparse.Namespace, trip: Trip, ship: ShipProfile) -> ShipProfile:
    """Own ship as the real ship, but for the ship options given."""
    return own_ship(trip, ship, length=args.length if given(args, "length") else None,
                    beam=args.beam if given(args, "beam") else None,
                    speed_kn=args.speed)


def _options(request: PlanRequest) -> dict[str, Any]:
    return {f.name: getattr(request, f.name) for f in dataclasses.fields(request)
            if f.name not in ("start", "goal", "ship")}


def _replay_options(request: PlanRequest) -> dict[str, Any]:
    """The plan options of a replay: reproducible unless --time or --iterations says."""
    opts = _options(request)
    for k in ("start_heading", "goal_heading"):
        opts.pop(k, None)
    if opts.get("iterations") is None and opts.get("time_limit") is None:
        opts["iterations"] = REPLAY_ITERATIONS
        opts["seed"] = 1 if opts.get("seed") is None else opts["seed"]
    return opts


def _finish(args: argparse.Namespace, stages: Stages, waterway: Waterway, net: RouteNetwork,
            result: Encounter, ship: ShipProfile, xi: float, settings: EncounterSettings,
            rp: Replay | None = None, extra: dict[str, Any] | None = None) -> int:
    with stages("export"):
        args.out.mkdir(exist_ok=True)  # its parent must exist (checked up front)
        _write(args.out, waterway, net, result, ship, xi, rp, extra)
        Outputs.flush()  # all four in place, or none, before the summary says so
    _say(waterway, result, settings, len(result.targets), args.follower)
    if rp is not None:
        _say_real(rp)
    if args.verbose:
        print(stages.line())
    print(f"encounter: {args.out / 'index.html'}")
    if result.collisions:
        print(f"{PROG}: encounter: collision with {', '.join(result.collisions)}",
              file=sys.stderr)
        return 1
    if not result.arrived:
        print(f"{PROG}: encounter: {result.reason}", file=sys.stderr)
        return 1
    return 0


def _write(out: Any, waterway: Waterway, net: RouteNetwork, result: Encounter,
           ship: ShipProfile, xi: float, rp: Replay | None,
           extra: dict[str, Any] | None = None) -> None:
    """One run's four outputs into folder ``out``."""
    more = dict(extra or {})
    if rp is not None:
        more["real"] = rp.real
    write_encounter(out, waterway, result, more)
    real = rp.trip.track(rp.depart) if rp is not None else None
    data = encounter_data(net, result, ship, waterway.name, xi, real,
                          rp.real if rp is not None else None)
    write_text(out / "index.html", encounter_page(data))


def _say(waterway: Waterway, result: Encounter, settings: EncounterSettings, n: int,
         follower: str) -> None:
    least = result.min_distance_m
    print(f"{waterway.name} ({waterway.epsg}): {follower}, {n} target"
          f"{'s' if n != 1 else ''}; " + (
              f"arrived after {result.arrival_s / 60:.1f} min" if result.arrived and
              result.arrival_s is not None else f"did not arrive ({result.status})")
          + f", path {result.path_length_m / 1000:.2f} km, least hull distance "
          + ("-" if least == float("inf") else f"{least:.0f} m")
          + _past(least, result.min_distance_past_ends_m)
          + f" (safe distance {settings.safe_distance:g} m), cycle median "
          f"{result.cycle_ms['median']:.1f} ms, p95 {result.cycle_ms['p95']:.1f} ms")
    for e in result.encounters:
        if e.situation == "none" and e.verdict == "ok":
            continue
        print(f"  {e.target}: {e.situation}{' (' + e.rule + ')' if e.rule else ''}, CPA "
              f"{e.cpa_m:.0f} m at {e.t_cpa_s:.0f} s on own ship's {e.passing_side}, crossed "
              f"{e.crossed}, alterations starboard {e.own_max_starboard_deg:.0f} deg / port "
              f"{e.own_max_port_deg:.0f} deg, DWC {e.meeting_dwc_m:.0f} m: {e.verdict}")


def _past(least: float | None, past: float | None) -> str:
    """What the least distance is past the passage's ends, where it differs (m)."""
    if least is None or not math.isfinite(least) or past == least:
        return ""
    return (", none nearer than at the ends" if past is None or not math.isfinite(past)
            else f", {past:.0f} m past the ends")


def _say_real(rp: Replay) -> None:
    r = rp.real
    least = r["min_distance_m"]
    print(f"  real ship {r['mmsi']} from {r['departed']}: passage {r['passage_s'] / 60:.1f} "
          f"min, {r['path_length_m'] / 1000:.2f} km, least hull distance "
          + ("-" if least is None else f"{least:.0f} m")
          + _past(least, r["min_distance_past_ends_m"])
          + f"; own ship {rp.ship.length:g} x {rp.ship.beam:g} m at "
          f"{rp.ship.v_max / KN:.1f} kn, its track {r['lateral_offset_m']['median']:.0f} m "
          f"(median) / {r['lateral_offset_m']['p95']:.0f} m (p95) off the real one; left "
          f"along the real track over {r['departed_along_track_m']:.0f} m, arrived along "
          f"it over {r['arrived_along_track_m']:.0f} m")


# -- every passage of a day ------------------------------------------------------------------
def _study(args: argparse.Namespace, stages: Stages, waterway: Waterway, net: RouteNetwork,
           traffic: AisTraffic, ship: ShipProfile, xi: float, request: PlanRequest,
           settings: EncounterSettings, depart: float | None) -> int:
    passages = [tr for tr in traffic.passages()
                if depart is None or tr.t[-1] >= depart]
    if not passages:
        raise ParameterError(f"{traffic.source}: no ship sails 1 km or more on the map"
                             + ("" if depart is None else f" after {iso(depart)}"))
    study_map = StudyMap(tuple(str(p) for p in args.map) if args.map else
                         (str(_bundled()),), _read_options(args, ship),
                         tuple(sorted(network_options(args).items())))
    given_settings = {"horizon": settings.horizon, "dt": settings.dt,
                      "max_time": settings.max_time,
                      "safe_distance": settings.safe_distance
                      if given(args, "safe_distance") else None,
                      "seen_ways": settings.seen_ways}
    tasks = [ReplayTask(k, study_map, str(args.traffic), tr.name, ship, args.follower,
                        tuple(given_settings.items()),
                        tuple(sorted(_replay_options(request).items())),
                        length=args.length if given(args, "length") else None,
                        beam=args.beam if given(args, "beam") else None,
                        speed_kn=args.speed, depart=depart,
                        cost=replay_cost(traffic, tr, depart))
             for k, tr in enumerate(passages)]
    workers = (default_workers() if args.workers is None else args.workers)
    with stages("encounter"):
        outcomes = run_study(tasks, workers=workers, scheduler=args.scheduler,
                             fn=run_replay_task, need_bytes=1 << 30,
                             priority=lambda task: task.cost)
    with stages("export"):
        args.out.mkdir(exist_ok=True)
        for task, oc in zip(tasks, outcomes, strict=True):
            if oc.replay is None:
                continue
            folder = args.out / task.trip.replace("#", "-")
            folder.mkdir(exist_ok=True)
            _write(folder, waterway, net, oc.replay.result, oc.replay.ship, xi, oc.replay)
        write_text(args.out / "index.csv", index_csv([oc.row for oc in outcomes]))
        Outputs.flush()
    done = [oc for oc in outcomes if oc.replay is not None]
    hit = [oc for oc in done if oc.replay is not None and oc.replay.result.collisions]
    print(f"{waterway.name}: {len(outcomes)} passages of {traffic.source}, {len(done)} run, "
          f"{len(outcomes) - len(done)} refused, {len(hit)} with a collision; "
          f"{args.out / 'index.csv'}")
    for oc in outcomes:
        if oc.error:
            print(f"  {oc.row['trip']}: {oc.error}")
    if args.verbose:
        print(stages.line())
    return 1 if hit else 0


def _bundled() -> Any:
    from ..io.bundled import bundled_map

    return bundled_map()


def _read_options(args: argparse.Namespace, ship: ShipProfile) -> tuple[tuple[str, Any], ...]:
    """read_map's options of the command line (the ship's own draught stays the
    command line's: a study's map is read once per worker)."""
    opts: dict[str, Any] = {"repair": args.repair, "layer": args.layer, "where": args.where,
                            "hazard_buffer": args.hazard_buffer,
                            "structure_buffer": args.structure_buffer,
                            "bridge_openings": args.bridge_openings, "tide": args.tide,
                            "buoy_buffer": args.buoy_buffer,
                            "through_locks": args.through_locks,
                            "assume_depth": args.assume_depth, "ship": ship}
    return tuple(sorted(opts.items()))


def index_csv(rows: list[dict[str, Any]]) -> str:
    """``index.csv`` as text: one row per passage (:data:`INDEX_COLUMNS`)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(INDEX_COLUMNS)
    for row in rows:
        w.writerow([csv_cell(row.get(c, "")) for c in INDEX_COLUMNS])
    return buf.getvalue()


__all__ = ["cmd_encounter", "index_csv"]
