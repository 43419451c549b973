"""``garsa-ompl encounter``: own ship from start to goal among the ships of a traffic file,
with the plan's ship, chart and planning options, written as ``DIR/own.csv``,
``DIR/targets.csv``, ``DIR/summary.json`` and ``DIR/index.html``.

Everything is checked before the run: the options' ranges, the output folder, the traffic
file (target and field named). The four outputs appear together. A run that does not reach
the goal, or in which a ship was touched, still writes what it simulated, says why in one
line and exits 1; bad input exits 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

from ..encounter.record import EncounterSettings
from ..encounter.run import encounter
from ..encounter.targets import KN
from ..geometric.request import PlanRequest
from ..io import write_text
from ..io.atomic import Outputs, output_folder
from ..io.tracks import write_encounter
from ..io.traffic import read_traffic
from ..ship import ShipProfile
from .encounter_page import encounter_data, encounter_page
from .load import load_network, plan_request_of, ship_of, with_ends, xi_of
from .parser import PROG
from .text import Stages

OUTPUTS = ("own.csv", "targets.csv", "summary.json", "index.html")


def cmd_encounter(args: argparse.Namespace) -> int:
    ship = ship_of(args)
    if args.speed is not None:  # own ship sails at --speed: its v_max for the run
        ship = dataclasses.replace(ship, v_max=args.speed * KN)
    xi = xi_of(args)
    request = plan_request_of(args, ship, xi)
    settings = EncounterSettings(safe_distance=args.safe_distance, horizon=args.horizon,
                                 dt=args.dt, max_time=args.max_time)
    made = not output_folder(args.out, OUTPUTS).exists()
    try:
        return _run(args, ship, xi, request, settings)
    except BaseException:
        if made and args.out.is_dir() and not any(args.out.iterdir()):
            args.out.rmdir()  # a failed run leaves no empty folder behind
        raise


def _run(args: argparse.Namespace, ship: ShipProfile, xi: float, request: PlanRequest,
         settings: EncounterSettings) -> int:
    stages = Stages(show=True if args.verbose else None)
    waterway, net = load_network(args, stages)
    request = with_ends(args, waterway, request)
    with stages("traffic"):
        targets = read_traffic(args.traffic, waterway)
    options = {f.name: getattr(request, f.name) for f in dataclasses.fields(request)
               if f.name not in ("start", "goal", "ship")}
    with stages("encounter"):
        result = encounter(net, request.start, request.goal, targets, ship, args.follower,
                           speed=ship.v_max, settings=settings, **options)
    with stages("export"):
        args.out.mkdir(exist_ok=True)  # its parent must exist (checked up front)
        write_encounter(args.out, waterway, result)
        data = encounter_data(net, result, ship, waterway.name, xi)
        write_text(args.out / "index.html", encounter_page(data))
        Outputs.flush()  # all four in place, or none, before the summary says so
    least = result.min_distance_m
    print(f"{waterway.name} ({waterway.epsg}): {args.follower}, {len(targets)} target"
          f"{'s' if len(targets) != 1 else ''}; " + (
              f"arrived after {result.arrival_s / 60:.1f} min" if result.arrived and
              result.arrival_s is not None else f"did not arrive ({result.status})")
          + f", path {result.path_length_m / 1000:.2f} km, least hull distance "
          + ("-" if least == float("inf") else f"{least:.0f} m")
          + f" (safe distance {settings.safe_distance:g} m), cycle median "
          f"{result.cycle_ms['median']:.1f} ms, p95 {result.cycle_ms['p95']:.1f} ms")
    for e in result.encounters:
        print(f"  {e.target}: {e.situation}{' (' + e.rule + ')' if e.rule else ''}, CPA "
              f"{e.cpa_m:.0f} m at {e.t_cpa_s:.0f} s on own ship's {e.passing_side}, crossed "
              f"{e.crossed}, alterations starboard {e.own_max_starboard_deg:.0f} deg / port "
              f"{e.own_max_port_deg:.0f} deg, DWC {e.meeting_dwc_m:.0f} m: {e.verdict}")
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

