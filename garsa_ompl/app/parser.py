"""The command line's parser: every subcommand's options, the map and chart options they share,
and the plan's options read off the request's own fields (one declaration each: see
:func:`garsa_ompl.geometric.request.request_options`)."""

from __future__ import annotations

import argparse
import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from ..network.graph import DEFAULT_PRUNE_MIN_M, DEFAULT_PRUNE_RATIO
from ..network.ranking import MAX_DETOUR
from ..network.routes import DEFAULT_MAX_ROUTES
from ..ship import DEFAULT_AIR_MARGIN_M, DEFAULT_UKC_M, DEFAULT_XI_M, ShipProfile
from ..water.charts import (
    DEFAULT_BUOY_BUFFER_M,
    DEFAULT_HAZARD_BUFFER_M,
    DEFAULT_STRUCTURE_BUFFER_M,
)
from ..water.waterway import DEFAULT_TOLERANCE_M
from . import options

PROG = "garsa-ompl"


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
    a.add_argument("--max-detour", type=float, default=MAX_DETOUR,
                   help="the largest ratio of a route's taut length to the shortest route the "
                   "ship fits (and that is not narrower than half its PIANC width) before "
                   "SPI stops buying the detour (default %(default)s)")
    a.add_argument("--json", type=_output, help="write the ranking as JSON")
    a.add_argument("--plot", type=_output, help="write a PNG: network heat map, routes, W(s)")
    a.add_argument("--gpx", type=_output, help="write the best route as GPX (WGS84 waypoints)")
    a.add_argument("--rtz", type=_output, help="write the best route as RTZ 1.0 (ECDIS import)")
    a.add_argument("--speed", type=float, default=6.0,
                   help="leg speed written to RTZ (kn, default %(default)s)")


def _planning_options(pl: argparse.ArgumentParser) -> None:
    """What a plan is asked for (plan and report): the ends with headings, the ship's turning
    radius, and every option the request declares on its fields (planner, budget, seed, the
    clearance kept, the lane, the objective, ...: ``request_options``)."""
    library = _plan_library()
    planners, objectives, keep = library if library is not None else ((), (), None)
    pl.add_argument("--start", type=_pose, help="X,Y[,HEADING] in the map's CRS; heading in "
                    "degrees clockwise from north (plans with Dubins curves)")
    pl.add_argument("--goal", type=_pose, help="X,Y[,HEADING] in the map's CRS")
    pl.add_argument("--turning-radius", type=float, help="with headings: the ship's turning "
                    "radius (m; default v_max / r_max = "
                    f"{ShipProfile.v_max / ShipProfile.r_max:.0f} m)")
    fill = {"planners": ", ".join(planners), "default_planner": planners[0] if planners
            else "RRTstar", "objectives": ", ".join(objectives), "keep": keep,
            "max_detour": MAX_DETOUR}
    from ..geometric.request import PlanRequest, request_options

    defaults = {f.name: f.default for f in dataclasses.fields(PlanRequest)}
    for dest, (name, opt) in request_options().items():
        kw: dict[str, Any] = {"help": opt.help.format(**fill), "dest": dest}
        if opt.action is not None:
            kw["action"] = opt.action
        else:
            kw["type"] = opt.type
        if opt.choices == ("{objectives}",):
            kw["choices"] = objectives or None
            kw["default"] = defaults[name]
        elif opt.choices is not None:
            kw["choices"] = opt.choices
            kw["default"] = defaults[name]
        pl.add_argument(opt.flag, **kw)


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
        if action.dest == "map":
            action.help = ("the study's charts (S-57 cells or ENC folders) or water map: "
                           "required (a study has no default map)")
        elif action.dest in ("draft", "air_draft", "geojson"):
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


def _encounter_parser(sub: Any) -> None:
    e = sub.add_parser("encounter", help="own ship from start to goal among moving ships "
                       "(a traffic file), with COLREG, timed every --dt: own.csv, "
                       "targets.csv, summary.json and an animated index.html")
    _map_options(e)
    _ship_options(e)
    _planning_options(e)
    for action in e._actions:
        if action.dest == "geojson":
            action.help = argparse.SUPPRESS
    e.add_argument("--traffic", required=True, help="the other ships: JSON {\"targets\": "
                   "[{name, position [x, y], course_deg, speed_kn, length_m, beam_m, route "
                   "(optional), start_s (optional)}], crs (optional)}; coordinates as --start "
                   "takes them unless crs names a CRS; or real AIS traffic, told apart by "
                   "content: an NMEA !AIVDM log with times, a NOAA MarineCadastre or DMA "
                   "CSV, or a folder of per-ship CSVs (<day>_<MMSI>_own.csv)")
    e.add_argument("--depart", help="with AIS traffic: own ship's departure, ISO 8601 UTC "
                   "(e.g. 2022-07-05T17:00:00Z; default the file's first fix, or with "
                   "--own-mmsi when that ship gets under way)")
    e.add_argument("--own-mmsi", help="with AIS traffic: own ship is this real ship (its "
                   "position at --depart to its last fix, its length and beam; --start, "
                   "--goal and the ship options override), held against what it really did; "
                   "'all': every ship that sails 1 km or more, one folder each and an "
                   "index.csv, on the fleet's Dask engine")
    e.add_argument("--workers", type=int, help="with --own-mmsi all: worker processes of "
                   "an embedded Dask LocalCluster (default one per core; 1: in this process)")
    e.add_argument("--scheduler", help="with --own-mmsi all: address of a running Dask "
                   "scheduler (tcp://HOST:PORT)")
    e.add_argument("--speed", type=float, help="own ship's speed (kn; default the ship's "
                   f"v_max, {ShipProfile.v_max / (1852 / 3600):.1f} kn)")
    e.add_argument("--follower", choices=("ruckig", "timed", "dwa", "vo"), default="ruckig",
                   help="ruckig: the planned path with COLREG manoeuvres and online ruckig "
                   "profiles (default); timed: the same, with a way through in time where "
                   "no manoeuvre clears (experimental: see RESULTS); dwa: the paper's "
                   "Dynamic Window Approach; vo: velocity obstacles (the baselines)")
    e.add_argument("--seen-ways", action="store_true", help="with AIS traffic: predict "
                   "ships also along the ways ships were seen to sail, from the log's fixes "
                   "before each moment (experimental: see RESULTS)")
    e.add_argument("--safe-distance", type=float, default=500.0, help="hull-to-hull "
                   "distance kept from other ships in open water (m, default %(default)s; "
                   "with --own-mmsi 150 for a ship over 100 m, else 1.5 lengths, at least "
                   "30; in a channel the ships pass by their margins)")
    e.add_argument("--horizon", type=float, default=600.0, help="how far ahead the other "
                   "ships are predicted and risks looked for (s, default %(default)s)")
    e.add_argument("--dt", type=float, default=1.0, help="the loop's step and the outputs' "
                   "sample step (s, default %(default)s)")
    e.add_argument("--max-time", type=float, help="end the run after this long (s; default "
                   "four times the planned passage at speed, plus 30 min)")
    e.add_argument("--out", type=_folder, required=True, help="output folder: own.csv, "
                   "targets.csv, summary.json, index.html (with --own-mmsi all: one folder "
                   "per passage and index.csv)")


def _network_parser(sub: Any) -> None:
    n = sub.add_parser("network", help="build the route network of a map")
    _map_options(n)
    n.add_argument("--plot", type=_output, help="write a PNG of the network heat map")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description="Safety-first route assessment in restricted waters "
                "(GARSA: dynamic width characteristic and SPI).")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for build in (_assess_parser, _plan_parser, _report_parser, _encounter_parser,
                  _network_parser, _fleet_parser):
        build(sub)
    options.annotate(p)
    return p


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


def join_negative_points(argv: Sequence[str]) -> list[str]:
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


def defaults_of(parser: argparse.ArgumentParser, command: str) -> dict[str, Any]:
    """Each option's default in subcommand ``command``."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return {a.dest: a.default for a in action.choices[command]._actions}
    return {}
