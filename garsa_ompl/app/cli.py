"""Command line: ``garsa-ompl assess | plan | report | network | fleet``.

Every failure on bad input prints one line ``garsa-ompl: error: ...`` on stderr and exits 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import gc
import math
import os
import sys
import threading
import time
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from ..errors import GarsaError, ParameterError
from ..field.lane import LANES
from ..io import Outputs, read_map, write_gpx, write_json, write_rtz, write_trajectory
from ..io.atomic import output_folder, output_target
from ..io.bundled import bundled_map
from ..io.records import (
    assessment_json,
    fairway_share,
    feature_collection,
    leg_speeds_kn,
    network_features,
    overhead_clearance,
    path_record,
    plan_features,
    route_features,
    route_record,
    waypoints,
)
from ..network.graph import DEFAULT_PRUNE_MIN_M, DEFAULT_PRUNE_RATIO, RouteNetwork, build_network
from ..network.routes import DEFAULT_MAX_ROUTES, Assessment, assess, route_limit
from ..network.spi import spi_text
from ..ship import DEFAULT_AIR_MARGIN_M, DEFAULT_UKC_M, DEFAULT_XI_M, ShipProfile, check_xi
from ..water.charts import (
    DEFAULT_BUOY_BUFFER_M,
    DEFAULT_HAZARD_BUFFER_M,
    DEFAULT_STRUCTURE_BUFFER_M,
)
from ..water.waterway import DEFAULT_TOLERANCE_M, Waterway
from . import options

PROG = "garsa-ompl"


class Stages:
    """Wall time of each stage of a command (s); a stage still running after ``notice`` s
    says so on stderr, and how long it took when it ends."""

    def __init__(self, notice: float = 2.0, show: bool | None = None) -> None:
        self.times: dict[str, float] = {}
        self.notice = notice
        # progress lines are for a person watching: a terminal, or --verbose
        self.show = sys.stderr.isatty() if show is None else show

    @contextmanager
    def __call__(self, name: str) -> Iterator[None]:
        slow = threading.Event()

        def announce() -> None:
            slow.set()
            print(f"{PROG}: {name} ...", file=sys.stderr, flush=True)

        timer = threading.Timer(self.notice, announce)
        timer.daemon = True
        t0 = time.perf_counter()
        if self.show:
            timer.start()
        try:
            yield
        finally:
            timer.cancel()
            dt = time.perf_counter() - t0
            self.times[name] = self.times.get(name, 0.0) + dt
            if slow.is_set():
                print(f"{PROG}: {name} done in {dt:.1f} s", file=sys.stderr, flush=True)

    def line(self) -> str:
        return "timings (s): " + ", ".join(f"{k} {v:.2f}" for k, v in self.times.items())


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{PROG}: error: {message}\n")


def _point(text: str) -> tuple[float, float]:
    parts = text.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        x, y = float(parts[0]), float(parts[1])
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y (two numbers), got {text!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise argparse.ArgumentTypeError(f"expected finite coordinates, got {text!r}")
    return x, y


def _pose(text: str) -> tuple[float, ...]:
    parts = text.split(",")
    if len(parts) == 3:
        try:
            x, y, h = (float(v) for v in parts)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected X,Y[,HEADING], got {text!r}") from None
        if not all(math.isfinite(v) for v in (x, y, h)):
            raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
        return x, y, h
    try:
        return _point(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"expected X,Y[,HEADING], got {text!r}") from None


def _plan_library() -> tuple[tuple[str, ...], tuple[str, ...], float] | None:
    """The planners, the registered objectives and the default kept fraction, from the
    library; None without the 'plan' extra (``plan`` then refuses to run, naming it)."""
    try:
        from ..base.registry import objective_names
        from ..geometric.request import PLANNERS
        from ..ship import KEEP_FRACTION
    except ImportError:
        return None
    return PLANNERS, objective_names(), KEEP_FRACTION


def _map_options(sp: argparse.ArgumentParser) -> None:
    """The map, chart and network options every subcommand has."""
    sp.add_argument("map", nargs="*", help="water polygons (GeoJSON or any OGR file), or "
                    "S-57 ENC cells/folders (with --draft); default: the bundled harbour")
    sp.add_argument("--draft", type=float, help="ENC: the ship's draft (m)")
    sp.add_argument("--ukc", type=float, default=DEFAULT_UKC_M,
                    help="ENC: under-keel clearance (m, default %(default)s)")
    sp.add_argument("--air-draft", type=float, help="ENC: the ship's air draft (m above "
                    "the waterline); water under lower bridges, cables, pipelines and "
                    "conveyors (or where their clearance is not charted) is refused")
    sp.add_argument("--air-margin", type=float, default=DEFAULT_AIR_MARGIN_M,
                    help="ENC: clearance kept under overhead structures beyond the air "
                    "draft (m, default %(default)s)")
    sp.add_argument("--tide", type=float, default=0.0, help="ENC: height of tide at "
                    "passage, added to every charted depth (m, default 0)")
    sp.add_argument("--bridge-openings", action="store_true", help="ENC: opening bridges "
                    "open for the ship (their open clearance VERCOP counts)")
    sp.add_argument("--hazard-buffer", type=float, default=DEFAULT_HAZARD_BUFFER_M,
                    help="ENC: safety radius round shallow hazards (m, default %(default)s)")
    sp.add_argument("--structure-buffer", type=float, default=DEFAULT_STRUCTURE_BUFFER_M,
                    help="ENC: safety radius round fixed structures and objects in the water "
                    "(piers, pontoons, dolphins, piles, beacons, platforms, pylons, dams; m, "
                    "default %(default)s)")
    sp.add_argument("--buoy-buffer", type=float, default=DEFAULT_BUOY_BUFFER_M,
                    help="ENC: safety radius round floating aids (buoys, light floats and "
                    "vessels, mooring buoys; m, default %(default)s: a buoy swings round its "
                    "sinker)")
    sp.add_argument("--through-locks", action="store_true", help="ENC: pass locks (lock "
                    "gates open; a lock basin the ship fits by its charted width, length and "
                    "depth is water); without it gates and lock basins close the water")
    sp.add_argument("--assume-depth", type=float, help="ENC: take canals and rivers charted "
                    "without depth areas as this deep (m; default: not navigable)")
    sp.add_argument("--layer", help="GIS file: the layer holding the water polygons")
    sp.add_argument("--where", help="GIS file: OGR SQL filter, e.g. \"natural = 'water'\"")
    sp.add_argument("--ds", type=float, default=1.0, help="sample spacing along the ridge "
                    "(m, default 1)")
    sp.add_argument("--tolerance", type=float, default=DEFAULT_TOLERANCE_M,
                    help="width tolerance: reported widths understate the truth by at "
                    "most this (m, default %(default)s; the boundary moves 0.48 of it)")
    sp.add_argument("--prune-ratio", type=float, default=DEFAULT_PRUNE_RATIO,
                    help="pruning rule: relative reach beyond the junction disc "
                    "(default %(default)s)")
    sp.add_argument("--prune-min", type=float, default=DEFAULT_PRUNE_MIN_M,
                    help="pruning rule: absolute reach (m, default %(default)s)")
    sp.add_argument("--method", choices=("exact", "march"), default="exact",
                    help="DWC engine: exact segment Voronoi (default) or the paper's "
                    "virtual-ship march (reference, slow)")
    sp.add_argument("--repair", action="store_true", help="repair invalid polygons "
                    "instead of rejecting them")
    sp.add_argument("--geojson", type=_output, help="write features (GeoJSON, map CRS)")
    sp.add_argument("--verbose", action="store_true", help="print what the chart rules cut "
                    "and repaired, and the time of each stage")


def _ship_options(sp: argparse.ArgumentParser) -> None:
    """The ship's beam and margin, and the SPI's threshold xi."""
    sp.add_argument("--beam", type=float, default=ShipProfile.beam,
                    help="ship beam (m, default %(default)s)")
    sp.add_argument("--margin", type=float, default=ShipProfile.margin,
                    help="clearance beyond half the beam (m, default %(default)s)")
    sp.add_argument("--length", type=float, default=ShipProfile.length,
                    help="ship length (m, default %(default)s; checked against locks)")
    sp.add_argument("--xi", type=_xi_arg, default=DEFAULT_XI_M,
                    help="DWC threshold of the SPI (m, default %(default)s, the paper's), "
                    "or 'pianc': half the ship's PIANC one-way channel width")


def _ends(sp: argparse.ArgumentParser) -> None:
    """--start and --goal as X,Y in the map's CRS (default: the map's own, where it has them)."""
    for end in ("start", "goal"):
        sp.add_argument(f"--{end}", type=_point, help="X,Y in the map's CRS (lon,lat for "
                        "RFC 7946)")


def _assess_parser(sub: Any) -> None:
    a = sub.add_parser("assess", help="rank every candidate route between start and goal")
    _map_options(a)
    _ship_options(a)
    _ends(a)
    a.add_argument("--max-routes", type=int, default=DEFAULT_MAX_ROUTES,
                   help="cap on enumerated routes, shortest first (default %(default)s)")
    a.add_argument("--all-variants", action="store_true", help="list every route, also those "
                   "that differ only by the side of islands under 1 ha they pass")
    a.add_argument("--json", type=_output, help="write the ranking as JSON")
    a.add_argument("--plot", type=_output, help="write a PNG: network heat map, routes, W(s)")
    a.add_argument("--gpx", type=_output, help="write the best route as GPX (WGS84 waypoints)")
    a.add_argument("--rtz", type=_output, help="write the best route as RTZ 1.0 (ECDIS import)")
    a.add_argument("--speed", type=float, default=6.0,
                   help="leg speed written to RTZ (kn, default %(default)s)")


def _planning_options(pl: argparse.ArgumentParser) -> None:
    """What a plan is asked for (plan and report): ends with headings, planner, budget,
    seed, the clearance kept, the lane, the objective."""
    library = _plan_library()
    planners, objectives, keep = library if library is not None else ((), None, None)
    pl.add_argument("--start", type=_pose, help="X,Y[,HEADING] in the map's CRS; heading in "
                    "degrees clockwise from north (plans with Dubins curves)")
    pl.add_argument("--goal", type=_pose, help="X,Y[,HEADING] in the map's CRS")
    pl.add_argument("--planner", help="OMPL planner, or GARSA (the route itself): "
                    + ", ".join(planners) + (f" (default {planners[0]})" if planners else ""))
    pl.add_argument("--time", type=float, help="planning time (s, default 1; with "
                    "--iterations, whichever ends first)")
    pl.add_argument("--iterations", type=int, help="planner iterations (reproducible with "
                    "--seed; bounded by --time too, 600 s when --time is not given)")
    pl.add_argument("--keep", type=float, help="fraction of the clearance the route offers "
                    f"that every point of the path keeps (default {keep})")
    pl.add_argument("--seed", type=int, help="OMPL random seed")
    pl.add_argument("--prefer-fairways", action="store_true", help="ENC: water in fairways "
                    "and along recommended tracks costs less (the planner leans towards them)")
    pl.add_argument("--lane", choices=LANES, default=LANES[0], help="centre (the paper's, "
                    "default) or starboard: keep to the starboard half where the channel is "
                    "narrower than 2 xi (COLREG Rule 9)")
    pl.add_argument("--objective", choices=objectives, default="dwc",
                    help="optimisation objective: dwc (clearance and DWC, default) or length "
                    "(OMPL's path length, the plain baseline; with --no-corridor), or one "
                    "registered with base.register_objective")
    pl.add_argument("--no-corridor", action="store_true", help="plan in the whole waterway")
    pl.add_argument("--turning-radius", type=float, help="with headings: the ship's turning "
                    "radius (m; default v_max / r_max = "
                    f"{ShipProfile.v_max / ShipProfile.r_max:.0f} m)")
    pl.add_argument("--reverse", action="store_true", help="with headings: Reeds-Shepp "
                    "curves, astern allowed (berthing); off by default")


def _plan_parser(sub: Any) -> None:
    pl = sub.add_parser("plan", help="plan a path along the SPI-best route with OMPL")
    _map_options(pl)
    _ship_options(pl)
    _planning_options(pl)
    pl.add_argument("--json", type=_output, help="write route and path as JSON")
    pl.add_argument("--gpx", type=_output, help="write the path as GPX")
    pl.add_argument("--rtz", type=_output, help="write the path as RTZ 1.0")
    pl.add_argument("--trajectory", type=_output, help="time-parameterise the path and write the "
                    "samples: .csv, .json, or .geojson (with times)")
    pl.add_argument("--follower", choices=("ruckig", "dwa"), default="ruckig",
                    help="ruckig jerk-limited profile (default) or the paper's DWA baseline")
    pl.add_argument("--dt", type=float, default=1.0, help="trajectory sample step (s)")


def _report_parser(sub: Any) -> None:
    rp = sub.add_parser("report", help="write a self-contained HTML report (the plan's own "
                        "options; without --time or --iterations, 1500 iterations)")
    _map_options(rp)
    _ship_options(rp)
    _planning_options(rp)
    rp.add_argument("--out", type=_folder, required=True, help="output folder")
    rp.add_argument("--follower", choices=("ruckig", "dwa"), default="ruckig",
                    help="ruckig jerk-limited profile (default) or the paper's DWA baseline")
    rp.add_argument("--dt", type=float, default=1.0, help="trajectory sample step (s)")


def _fleet_parser(sub: Any) -> None:
    f = sub.add_parser("fleet", help="which ship classes reach which places: every class of "
                       "a fleet file against every pair of places (on Dask with --workers or "
                       "--scheduler)")
    _map_options(f)
    for action in f._actions:  # the ship's own sizes come from the fleet file's rows
        if action.dest in ("draft", "air_draft", "geojson"):
            action.help = argparse.SUPPRESS
        elif action.dest == "ukc":
            action.help = ("ENC: under-keel clearance of the classes whose row gives none "
                           "(m, default %(default)s)")
        elif action.dest == "air_margin":
            action.help = ("ENC: clearance kept under overhead structures beyond each "
                           "class's air draft (m, default %(default)s)")
    f.add_argument("--fleet", required=True, help="ship classes: CSV or JSON, columns name, "
                   "draft, beam and optionally air_draft, length, ukc, margin, "
                   "block_coefficient, v_max")
    f.add_argument("--places", required=True, help="GeoJSON Point features with a unique "
                   "'name', or 'chart': the charts' named harbour facilities, berths and "
                   "anchorages (HRBFAC, BERTHS, ACHARE, ACHBRT)")
    f.add_argument("--out", required=True, help="output folder: access.csv, access.json, "
                   "index.html")
    f.add_argument("--workers", type=int, help="worker processes of an embedded Dask "
                   "LocalCluster (default: one per core; 1: in this process, as without the "
                   "'fleet' extra)")
    f.add_argument("--scheduler", help="address of a running Dask scheduler "
                   "(tcp://HOST:PORT): the study runs on its workers")
    f.add_argument("--xi", type=_xi_arg, default=DEFAULT_XI_M,
                   help="DWC threshold of the SPI (m, default %(default)s), or 'pianc': each "
                   "class's own")
    f.add_argument("--max-routes", type=int, default=20, help="routes enumerated per pair, "
                   "shortest first (default %(default)s)")


def _cmd_fleet(args: argparse.Namespace) -> int:
    from .fleet_cli import run_fleet

    read = {"repair": args.repair, "layer": args.layer, "where": args.where,
            "hazard_buffer": args.hazard_buffer, "structure_buffer": args.structure_buffer,
            "bridge_openings": args.bridge_openings, "tide": args.tide,
            "buoy_buffer": args.buoy_buffer, "through_locks": args.through_locks,
            "assume_depth": args.assume_depth}
    return run_fleet(args, read, _network_options(args))


def _network_parser(sub: Any) -> None:
    n = sub.add_parser("network", help="build the route network of a map")
    _map_options(n)
    n.add_argument("--plot", type=_output, help="write a PNG of the network heat map")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description="Safety-first route assessment in restricted waters "
                "(GARSA: dynamic width characteristic and SPI).")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for build in (_assess_parser, _plan_parser, _report_parser, _network_parser, _fleet_parser):
        build(sub)
    options.annotate(p)
    return p


def _network_options(args: argparse.Namespace) -> dict[str, Any]:
    """build_network's options from --ds, --tolerance, --prune-ratio, --prune-min, --method,
    each checked."""
    for name in ("ds", "tolerance", "prune_ratio", "prune_min"):
        val = getattr(args, name)
        positive = name in ("ds", "prune_ratio")
        if not math.isfinite(val) or val < 0 or (val == 0 and positive):
            raise ParameterError(f"--{name.replace('_', '-')} must be a "
                                 f"{'positive' if positive else 'non-negative'} number, "
                                 f"got {val}")
    return {"ds": args.ds, "tolerance": args.tolerance, "prune_ratio": args.prune_ratio,
            "prune_min_m": args.prune_min, "method": args.method}


def _load(args: argparse.Namespace, stages: Stages | None = None) -> tuple[Waterway,
                                                                         RouteNetwork]:
    stages = stages or Stages()
    network_options = _network_options(args)
    paths = [Path(p) for p in args.map] or [bundled_map()]
    with stages("read"):
        waterway = read_map(paths, ship=_ship(args), repair=args.repair, layer=args.layer,
                            where=args.where, hazard_buffer=args.hazard_buffer,
                            structure_buffer=args.structure_buffer,
                            bridge_openings=args.bridge_openings, tide=args.tide,
                            buoy_buffer=args.buoy_buffer, through_locks=args.through_locks,
                            assume_depth=args.assume_depth)
    chart = waterway.chart
    if args.verbose and chart is not None and chart.summary():
        print(f"{PROG}: chart: {chart.summary()}", file=sys.stderr)
    with stages("network"):
        net = build_network(waterway, **network_options)
    return waterway, net


def _ship(args: argparse.Namespace) -> ShipProfile:
    """The one ShipProfile of a run, from --beam, --margin, --draft and --ukc."""
    for name in ("beam", "margin", "length", "draft", "ukc", "air_draft", "air_margin"):
        val = getattr(args, name, None)
        if val is not None and not math.isfinite(val):
            raise ParameterError(f"--{name} must be a finite number, got {val}")
    radius = getattr(args, "turning_radius", None)
    turning = {} if radius is None else {"r_max": ShipProfile.v_max / radius}
    try:
        return ShipProfile(beam=getattr(args, "beam", ShipProfile.beam),
                           margin=getattr(args, "margin", ShipProfile.margin),
                           length=getattr(args, "length", ShipProfile.length),
                           draft=args.draft, ukc=args.ukc, air_draft=args.air_draft,
                           air_margin=args.air_margin, **turning)
    except ParameterError as exc:  # name the option, not the field
        raise ParameterError(str(exc).replace("ship ", "--", 1).replace("_", "-")) from None


def _xi(args: argparse.Namespace) -> float:
    """--xi in metres: a number, or 'pianc' for the ship's PIANC one-way channel half-width."""
    xi = _ship(args).pianc_xi() if args.xi == "pianc" else args.xi
    try:
        check_xi(xi)
    except ParameterError as exc:  # name the option
        raise ParameterError(f"--{exc}") from None
    return float(xi)


def _output(text: str) -> Any:
    """An output's name as a Path; an empty one stays ``""`` (``Path("")`` would be the
    current folder), for the output rule to refuse in the CLI's words."""
    return Path(text) if text else ""


def _folder(text: str) -> Any:
    """An output folder's name, likewise."""
    return Path(text) if text else ""


def _xi_arg(text: str) -> float | str:
    if text.strip().lower() == "pianc":
        return "pianc"
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected metres or 'pianc', got {text!r}") from None


def _endpoints(args: argparse.Namespace, waterway: Waterway) -> tuple[tuple[float, float],
                                                                      tuple[float, float]]:
    """--start/--goal (or the map's defaults) in local metres."""
    start = args.start or waterway.default_start
    goal = args.goal or waterway.default_goal
    if start is None or goal is None:
        raise ParameterError("give --start and --goal (this map has no default start/goal)")
    s_local, g_local = waterway.to_local(np.array([start[:2], goal[:2]]))
    return (float(s_local[0]), float(s_local[1])), (float(g_local[0]), float(g_local[1]))


#: The report's plans without --time or --iterations: reproducible with --seed.
REPORT_ITERATIONS = 1500
#: Routes whose narrowest point the table explains.
LIMITS_SHOWN = 3
#: File types ``--plot`` writes (matplotlib's, by suffix).
PLOT_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg", ".eps", ".ps", ".tif", ".tiff",
                 ".webp")


def _check_outputs(paths: Sequence[Path | None], plot: Path | None = None) -> None:
    """Refuse, before any work, outputs that cannot be written (the rules of
    :func:`garsa_ompl.io.atomic.output_target`: no name, a folder, a missing or read-only
    folder, a read-only file, a FIFO), one file named twice, a plot of a type matplotlib
    does not write."""
    seen: set[Path] = set()
    for out in [*paths, plot]:
        if out is None:
            continue
        target = output_target(out)
        if not target.device:
            if target.path.resolve() in seen:
                raise ParameterError(f"{out}: named for two outputs")
            seen.add(target.path.resolve())
    if plot is not None and plot.suffix.lower() not in PLOT_SUFFIXES:
        raise ParameterError(f"{plot}: --plot must end in one of {', '.join(PLOT_SUFFIXES)}")


def _cmd_assess(args: argparse.Namespace) -> int:
    xi = _xi(args)
    if args.max_routes < 1:
        raise ParameterError(f"--max-routes must be at least 1, got {args.max_routes}")
    if not (math.isfinite(args.speed) and args.speed > 0):
        raise ParameterError(f"--speed must be a positive number of knots, got {args.speed}")
    _check_outputs([args.json, args.geojson, args.gpx, args.rtz], plot=args.plot)
    waterway, net = _load(args)
    s_local, g_local = _endpoints(args, waterway)
    result = assess(net, s_local, g_local, xi=xi, max_routes=args.max_routes,
                    all_variants=args.all_variants)
    _print_table(waterway, net, result, xi)
    if args.json:
        write_json(args.json, assessment_json(net, result))
    if args.geojson:
        write_json(args.geojson, feature_collection(
            waterway, network_features(net) + route_features(net, result)))
    if args.plot:
        from .plot import plot_assessment

        plot_assessment(net, result, Outputs.temporary(args.plot))
    if args.gpx or args.rtz:
        best = result.routes[0]
        wps, _ = waypoints(waterway, best.xy, best.width)
        if args.gpx:
            write_gpx(args.gpx, waterway, wps, name=f"{waterway.name} route 1")
        if args.rtz:
            write_rtz(args.rtz, waterway, wps, args.speed, name=f"{waterway.name} route 1")
    return 0


#: PlanRequest's fields set from plan's options of other names.
_PLAN_FIELDS = {"planner": "planner", "time_limit": "time", "iterations": "iterations",
                "seed": "seed", "keep": "keep", "objective": "objective", "lane": "lane",
                "prefer_fairways": "prefer_fairways"}


def _plan_request(args: argparse.Namespace, ship: ShipProfile, xi: float) -> Any:
    """The plan's options as one PlanRequest (validated once, before the map is read), its
    ends still to be set."""
    from ..geometric import PlanRequest

    options = {f: getattr(args, o) for f, o in _PLAN_FIELDS.items()
               if getattr(args, o) is not None}
    try:
        return PlanRequest((0.0, 0.0), (0.0, 0.0), ship, xi=xi,
                           corridor=not args.no_corridor, **options)
    except ParameterError as exc:  # name the option the user gave
        option = _PLAN_FIELDS.get(exc.field or "")
        if option is None or not exc.subject or not str(exc).startswith(exc.subject):
            raise
        flag = "--" + option.replace("_", "-")
        raise ParameterError(flag + str(exc)[len(exc.subject):], field=exc.field,
                             subject=flag) from None


def _headings(start: tuple[float, ...], goal: tuple[float, ...]) -> dict[str, float]:
    """--start/--goal headings (degrees clockwise from north) as the request's (radians
    counter-clockwise from +x), or none."""
    if (len(start) == 3) != (len(goal) == 3):
        raise ParameterError("give a heading for both --start and --goal, or for neither")
    if len(start) != 3:
        return {}
    return {"start_heading": math.radians(90.0 - float(start[2])),
            "goal_heading": math.radians(90.0 - float(goal[2]))}


def _ends_of(args: argparse.Namespace, waterway: Waterway, request: Any) -> Any:
    """The request with --start/--goal (or the map's defaults) in local metres and their
    headings."""
    start: tuple[float, ...] | None = args.start or waterway.default_start
    goal: tuple[float, ...] | None = args.goal or waterway.default_goal
    if start is None or goal is None:
        raise ParameterError("give --start and --goal (this map has no default start/goal)")
    s_local, g_local = waterway.to_local(np.array([start[:2], goal[:2]]))
    headings = _headings(start, goal)
    if not headings:
        for dest in ("turning_radius", "reverse"):
            if getattr(args, dest, None):
                raise ParameterError(f"{options.option(dest)} applies with headings (give "
                                     "--start X,Y,HEADING and --goal X,Y,HEADING)")
    return dataclasses.replace(request, start=tuple(s_local), goal=tuple(g_local),
                               reverse=bool(getattr(args, "reverse", False)), **headings)


def _cmd_plan(args: argparse.Namespace) -> int:
    from ..geometric import plan_request

    ship, xi = _ship(args), _xi(args)
    request = _plan_request(args, ship, xi)
    _check_outputs([args.json, args.geojson, args.gpx, args.rtz, args.trajectory])
    if args.trajectory is None:
        for dest, default in (("follower", "ruckig"), ("dt", 1.0)):
            if getattr(args, dest) != default:
                raise ParameterError(f"{options.option(dest)} applies with --trajectory "
                                     "(the time-parameterised path it writes)")
    if args.trajectory is not None and args.trajectory.suffix.lower() not in (
            ".csv", ".json", ".geojson"):
        raise ParameterError("--trajectory must end in .csv, .json or .geojson")
    from ..field import kernels

    # overlaps reading the map and building the network: the field's k-d tree module, numba
    # and the compiled kernels
    kernels.warm_up_in_background(preload=("scipy.spatial",))
    stages = Stages(show=True if args.verbose else None)
    waterway, net = _load(args, stages)
    request = _ends_of(args, waterway, request)
    with stages("plan"):
        res = plan_request(net, request)
    stages.times.pop("plan")
    stages.times.update({k: v for k, v in (res.timings or {}).items() if k != "checks"})
    m = res.metrics
    print(f"{waterway.name} ({waterway.epsg}): {res.planner} in the corridor of the SPI-best "
          f"route ({res.route.length:.0f} m, min DWC {res.route.min_dwc:.1f} m, SPI "
          f"{spi_text(res.route.spi)})")
    print(f"path: {m.length_m:.0f} m, min clearance {m.min_clearance_m:.1f} m (5th percentile "
          f"{m.p5_clearance_m:.1f} m; the route offers {res.c_offer:.1f} m, every point keeps "
          f"{res.required_clearance:.1f} m), clearance SPI {spi_text(m.clearance_spi)}, solved "
          f"in {res.solve_time_s:.2f} s ({res.vertices} vertices"
          + (("; the route's own curves cost less and are returned"
               if res.request is not None and res.request.headings
              else "; the route's own polyline cost less and is returned") if res.from_route
             else "")
          + ")")
    if res.starboard_share is not None:
        share = res.starboard_share
        print("starboard keeping: " + (
            f"the path meets no stretch narrower than 2 xi ({2 * xi:g} m) more than "
            f"{2 * xi:g} m from its ends" if math.isnan(share) else
            f"{100 * share:.0f}% of the path where the channel is narrower than 2 xi "
            f"({2 * xi:g} m) lies on its starboard half (the route offers it "
            f"{res.c_offer:.1f} m)"))
        if not math.isnan(share) and res.c_offer < ship.min_clearance:
            print(f"starboard keeping: the ship needs {ship.min_clearance:g} m from the shore, "
                  f"more than the starboard half offers ({res.c_offer:.1f} m at its narrowest): "
                  "its centre keeps to starboard as far as its clearance allows, its hull "
                  "does not fit the half there")
    locks = waterway.locks_on(res.xy)
    if locks:
        print(f"locks: the path passes {len(locks)}: " + "; ".join(locks))
    if waterway.traffic:
        rules = waterway.traffic_rules
        for area, dev in rules.passages(res.xy):
            print(f"traffic: {area.label()}: {rules.rule_of(area)}; the path's largest "
                  f"deviation {math.degrees(dev):.0f} deg")
    path_rec = path_record(waterway, res)
    traj = None
    if args.trajectory:
        with stages("trajectory"):
            traj, traj_text = _trajectory(args, waterway, net, res, ship)
        path_rec["trajectory_min_clearance_m"] = round(float(traj_text["min_clearance_m"]), 3)
    with stages("export"):
        if traj is not None:
            write_trajectory(args.trajectory, waterway, traj, follower=args.follower,
                             **traj_text)
        if args.json:
            write_json(args.json, {"route": route_record(waterway, res.route, 1),
                                   "path": path_rec})
        if args.geojson:
            write_json(args.geojson, feature_collection(waterway, plan_features(
                waterway, res, path_rec)))
        if args.gpx:  # with --trajectory, the timed track goes in too
            track = (traj.xy, traj.t) if traj is not None else None
            write_gpx(args.gpx, waterway, res.xy, name=f"{waterway.name} path", track=track)
        if args.rtz:  # leg speeds from the trajectory where there is one, else v_max
            write_rtz(args.rtz, waterway, res.xy, leg_speeds_kn(res.xy, traj, ship.v_max),
                      name=f"{waterway.name} path", half_beam=0.5 * ship.beam)
    if args.verbose:
        print(stages.line() + f"; {res.legs} leg{'s' if res.legs > 1 else ''}")
    return 0


def _trajectory(args: argparse.Namespace, waterway: Waterway, net: RouteNetwork,
                res: Any, ship: ShipProfile) -> tuple[Any, dict[str, Any]]:
    """Time-parameterise a plan (ruckig along the smoothed path, or the DWA baseline) and
    report it; the smoothing keeps the path's own clearance less 1 m."""
    from ..baselines import dwa_follow
    from ..trajectory import follow_path, verify

    if args.follower == "ruckig":
        smooth, traj = follow_path(net, res.xy, ship, xi=res.request.xi, dt=args.dt)
        status = f"smoothed, max curvature {smooth.max_curvature:.4f} 1/m"
    else:
        result = dwa_follow(res.route.xy, res.field, ship, dt=args.dt)
        traj, status = result.trajectory, result.status
    problems = verify(traj, ship, waterway)
    clear = float(waterway.clearance(traj.x, traj.y).min())
    print(f"trajectory ({args.follower}, {status}): {traj.duration:.0f} s, max speed "
          f"{traj.speed.max():.2f} m/s, min clearance {clear:.1f} m, {len(problems)} limit "
          "violations" + (f": {problems[0]}" if problems else ""))
    stretches = traj.stretches()
    if stretches:
        total: dict[str, float] = {}
        for s0, s1, limit in stretches:
            total[limit] = total.get(limit, 0.0) + (s1 - s0)
        print("binding speed limit, by distance: " + ", ".join(
            f"{k} {v / 1000:.2f} km" for k, v in sorted(total.items(), key=lambda kv: -kv[1])))
    return traj, {"status": status, "violations": problems, "min_clearance_m": clear}


def _cmd_report(args: argparse.Namespace) -> int:
    from .report import write_report

    if args.time is None and args.iterations is None:
        args.iterations = REPORT_ITERATIONS
    request = _plan_request(args, _ship(args), _xi(args))  # refused before the folder is made
    made = not output_folder(args.out, ("index.html",)).exists()
    try:
        return _report(args, write_report, request)
    except BaseException:
        if made and args.out.is_dir() and not any(args.out.iterdir()):
            args.out.rmdir()  # a failed run leaves no empty folder behind
        raise


def _report(args: argparse.Namespace, write_report: Any, request: Any) -> int:
    stages = Stages(show=True if args.verbose else None)
    waterway, net = _load(args, stages)
    request = _ends_of(args, waterway, request)
    index = write_report(net, request.start, request.goal, args.out, request=request,
                         follower=args.follower, dt=args.dt, stages=stages)
    if args.verbose:
        print(stages.line())
    print(f"report: {index}")
    return 0


def _cmd_network(args: argparse.Namespace) -> int:
    _check_outputs([args.geojson], plot=args.plot)
    waterway, net = _load(args)
    s = net.summary()
    print(f"{waterway.name} ({waterway.epsg}): {s['junctions']} junctions, {s['dead_ends']} "
          f"dead ends, {s['edges']} pathways, {s['length_m']:.0f} m of ridge")
    if args.geojson:
        write_json(args.geojson, feature_collection(waterway, network_features(net)))
    if args.plot:
        from .plot import plot_assessment

        plot_assessment(net, None, Outputs.temporary(args.plot))
    return 0


def _print_table(waterway: Waterway, net: RouteNetwork, result: Assessment, xi: float) -> None:
    s = net.summary()
    print(f"{waterway.name} ({waterway.epsg}), xi = {xi:g} m, ds = {net.ds:g} m")
    print(f"network: {s['junctions']} junctions, {s['dead_ends']} dead ends, "
          f"{s['edges']} pathways, {s['length_m']:.0f} m of ridge")
    more = f" (capped at {result.max_routes}: more exist)" if result.truncated else ""
    fam = "" if sum(result.variants) == len(result.routes) else (
        f" (one per family of {sum(result.variants)} variants round islets under 1 ha)")
    print(f"{len(result.routes)} candidate routes{more}{fam}, best first "
          "(* dominated: another is at least as safe and shorter):")
    lows = [overhead_clearance(waterway, r.xy) for r in result.routes]
    under = any(low is not None for low in lows)
    charted = waterway.has_depths
    shares = [fairway_share(waterway, r.xy) for r in result.routes]
    lanes = any(v is not None for v in shares)
    depths = [float(np.nanmin(waterway.depth_at(r.xy))) if charted else math.nan
              for r in result.routes]
    print(f"{'route':>5}  {'mean DWC (m)':>12}  {'min DWC (m)':>11}  {'length (m)':>10}  "
          f"{'SPI':>9}  {'variants':>8}" + (f"  {'depth (m)':>9}" if charted else "")
          + (f"  {'under (m)':>9}" if under else "") + (f"  {'fairway':>7}" if lanes else ""))
    for i, r in enumerate(result.routes):
        spi = spi_text(r.spi)
        mark = "*" if result.dominated and result.dominated[i] else " "
        n = result.variants[i] if result.variants else 1
        extra = f"  {depths[i]:>9.1f}" if charted else ""
        if under:
            low = lows[i]
            extra += "  " + ("-" if low is None else "n/c" if not math.isfinite(low[0])
                            else f"{low[0]:.1f}").rjust(9)
        print(f"{i + 1:>5}  {r.mean_dwc:>12.0f}  {r.min_dwc:>11.0f}  {r.length:>10.0f}  "
              f"{spi:>9}{mark} {n:>8}{extra}"
              + (f"  {100 * (shares[i] or 0.0):>6.0f}%" if lanes else ""))
    if charted:
        print("depth: the least charted depth under the route (DRVAL1, plus --tide)")
    if lanes:
        print("fairway: share of the route in charted fairways or along recommended tracks")
    if under:
        print("under: the lowest charted vertical clearance the route passes under (m above "
              "the chart's vertical datum; n/c: not charted)")
    shown = result.routes[:LIMITS_SHOWN]
    for i, r in enumerate(shown):
        limit = route_limit(waterway, r)
        print(f"route {i + 1} is narrowest ({limit.width:.1f} m) at {waterway.where(limit.xy)}: "
              f"{limit.text}")
        locks = waterway.locks_on(r.xy)
        if locks:
            print(f"route {i + 1} passes {len(locks)} lock{'s' if len(locks) > 1 else ''}: "
                  + "; ".join(locks))
        off = waterway.axis_offset(r.xy)
        if off is not None:
            print(f"route {i + 1} keeps {off[0]:.0f} m from the charted waterway axis on "
                  f"average, {off[1]:.0f} m at most")


def _join_negative_points(argv: Sequence[str]) -> list[str]:
    """Let ``--start -122.4,47.2`` through: argparse would read the value as an option."""
    out: list[str] = []
    it = iter(argv)
    for arg in it:
        if arg in ("--start", "--goal"):
            nxt = next(it, None)
            if nxt is None:
                out.append(arg)
            else:
                out.append(f"{arg}={nxt}")
        else:
            out.append(arg)
    return out


def _is_chart(args: argparse.Namespace) -> bool:
    """Whether the maps named are S-57 charts (cells or folders), by content."""
    from ..io.s57 import is_s57

    return any(Path(p).is_dir() or is_s57(p) for p in args.map)


def _defaults(parser: argparse.ArgumentParser, command: str) -> dict[str, Any]:
    """Each option's default in subcommand ``command``."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return {a.dest: a.default for a in action.choices[command]._actions}
    return {}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (0 ok, 2 bad input)."""
    parser = _parser()
    args = parser.parse_args(_join_negative_points(sys.argv[1:] if argv is None else argv))
    commands = {"assess": _cmd_assess, "plan": _cmd_plan, "report": _cmd_report,
                "network": _cmd_network, "fleet": _cmd_fleet}
    try:
        options.check(args)
        options.check_applies(args, _defaults(parser, args.command), _is_chart(args))
        # all outputs of a run appear together, or none does
        with warnings.catch_warnings(), Outputs():
            warnings.simplefilter("ignore", RuntimeWarning)  # e.g. shapely on NaN input
            return commands[args.command](args)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except GarsaError as exc:
        print(f"{PROG}: error: {options.one_line(str(exc))}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"{PROG}: error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except ImportError as exc:  # an optional extra is missing
        print(f"{PROG}: error: {exc.name or exc} is not installed (pip install "
              "'garsa-ompl[all]')", file=sys.stderr)
        return 2


def run() -> None:
    """The ``garsa-ompl`` command: :func:`main`, then exit without tearing the interpreter
    down. Every output is written, closed and moved into place inside ``main``; unloading
    numba, OMPL and scipy module by module would add 0.2-0.3 s to every run for nothing.
    The objects the imports made are frozen out of the garbage collector first: they live to
    the end, and every full collection (plan() runs one after planning) skips them."""
    gc.freeze()
    code = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: nothing left to tell
            pass
    os._exit(code)


if __name__ == "__main__":
    run()
