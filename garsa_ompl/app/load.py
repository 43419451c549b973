"""From parsed options to the library's inputs: the map and its network, the ship, xi, the
ends in local metres, the plan's request, and the outputs checked before any work."""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ParameterError
from ..geometric.request import PlanRequest
from ..io import read_map
from ..io.atomic import output_target
from ..io.bundled import bundled_map
from ..network.graph import RouteNetwork, build_network
from ..ship import ShipProfile, check_xi
from ..water.waterway import Waterway
from . import options
from .parser import (
    PROG,
)
from .text import Stages


def network_options(args: argparse.Namespace) -> dict[str, Any]:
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


def load_network(args: argparse.Namespace, stages: Stages | None = None) -> tuple[Waterway,
                                                                         RouteNetwork]:
    stages = stages or Stages()
    net_options = network_options(args)
    paths = [Path(p) for p in args.map] or [bundled_map()]
    with stages("read"):
        waterway = read_map(paths, ship=ship_of(args), repair=args.repair, layer=args.layer,
                            where=args.where, hazard_buffer=args.hazard_buffer,
                            structure_buffer=args.structure_buffer,
                            bridge_openings=args.bridge_openings, tide=args.tide,
                            buoy_buffer=args.buoy_buffer, through_locks=args.through_locks,
                            assume_depth=args.assume_depth)
    chart = waterway.chart
    if args.verbose and chart is not None and chart.summary():
        print(f"{PROG}: chart: {chart.summary()}", file=sys.stderr)
    with stages("network"):
        net = build_network(waterway, **net_options)
    return waterway, net


def ship_of(args: argparse.Namespace) -> ShipProfile:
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


def xi_of(args: argparse.Namespace) -> float:
    """--xi in metres: a number, or 'pianc' for the ship's PIANC one-way channel half-width."""
    xi = ship_of(args).pianc_xi() if args.xi == "pianc" else args.xi
    try:
        check_xi(xi)
    except ParameterError as exc:  # name the option
        raise ParameterError(f"--{exc}") from None
    return float(xi)


def endpoints(args: argparse.Namespace, waterway: Waterway) -> tuple[tuple[float, float],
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


#: File types ``--plot`` writes (matplotlib's, by suffix).
PLOT_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg", ".eps", ".ps", ".tif", ".tiff",
                 ".webp")


def check_outputs(paths: Sequence[Path | None], plot: Path | None = None) -> None:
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


#: Request options set later, with the ends (they apply with headings only).
_WITH_ENDS = ("reverse",)


def plan_request_of(args: argparse.Namespace, ship: ShipProfile, xi: float) -> PlanRequest:
    """The plan's options as one PlanRequest (validated once, before the map is read), its
    ends still to be set: every option the request declares (``request_options``)."""
    from ..geometric.request import request_options

    fields = request_options()
    given = {name: getattr(args, dest) for dest, (name, _) in fields.items()
             if dest not in _WITH_ENDS and getattr(args, dest, None) is not None}
    try:
        return PlanRequest((0.0, 0.0), (0.0, 0.0), ship, xi=xi, **given)
    except ParameterError as exc:  # name the option the user gave
        flag = next((opt.flag for name, opt in fields.values() if name == exc.field), None)
        if flag is None or not exc.subject or not str(exc).startswith(exc.subject):
            raise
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


def with_ends(args: argparse.Namespace, waterway: Waterway,
              request: PlanRequest) -> PlanRequest:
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
    return dataclasses.replace(request, start=(float(s_local[0]), float(s_local[1])),
                               goal=(float(g_local[0]), float(g_local[1])),
                               reverse=bool(getattr(args, "reverse", False)),
                               start_heading=headings.get("start_heading"),
                               goal_heading=headings.get("goal_heading"))


def is_chart(args: argparse.Namespace) -> bool:
    """Whether the maps named are S-57 charts (cells or folders), by content."""
    from ..io.s57 import is_s57

    return any(Path(p).is_dir() or is_s57(p) for p in args.map)
