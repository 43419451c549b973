"""``garsa-ompl fleet``: every ship class of a fleet file against every pair of places, on
Dask when asked, written as ``DIR/access.csv``, ``DIR/access.json`` and ``DIR/index.html``.

By default the study runs on an embedded Dask LocalCluster of one worker process per core
(``--workers 1``: in this process, as it does where Dask is not installed); ``--scheduler``
makes it a client of a running cluster. Everything the study needs is checked before a
worker starts: the fleet and places files
(row and column named), places off every chart, the output folder, the memory of a task. An
unreachable pair, or a place a class cannot use, is a row of the result. The three outputs
appear together when the study succeeds, or not at all.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from pyproj import CRS

from ..errors import ParameterError
from ..fleet.study import StudyMap, TaskResult, make_tasks, probe_scheduler, run_study
from ..io import read_map, write_json, write_text
from ..io.atomic import Outputs, output_folder
from ..io.fleet import chart_coverage, chart_places, read_fleet, read_places, write_access_csv
from ..io.s57 import is_s57
from ..ship import ShipClass
from ..water.places import Place
from .fleet_page import fleet_page

#: Ship options a study refuses on its command line (map options every command has): each
#: class's come from the fleet file.
PER_CLASS = ("draft", "air_draft")


def default_workers() -> int:
    """Without --workers or --scheduler: one worker process per core this process may use
    on an embedded LocalCluster, or this process alone where Dask is not installed."""
    try:
        import distributed  # noqa: F401
    except ImportError:
        return 1
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _chart_set(paths: list[str]) -> bool:
    return bool(paths) and all(Path(p).is_dir() or is_s57(p) for p in paths)


def _check_places(paths: list[str], places: list[Place], chart: bool) -> str:
    """A ParameterError for the first place off every chart (or off the map); the map's CRS
    name for the page."""
    if chart:
        cover = chart_coverage(paths)
        crs = CRS.from_epsg(4326)
        if cover is None:
            return "EPSG:4326"
        import shapely

        shapely.prepare(cover)
        for p in places:
            lon, lat = p.in_crs(crs)
            if not cover.covers(shapely.Point(lon, lat)):
                raise ParameterError(f"place {p.name!r} ({lon:.6f},{lat:.6f}) lies off every "
                                     "chart of the study (outside the cells' coverage)")
        return "EPSG:4326"
    ww = read_map(paths)
    xmin, ymin, xmax, ymax = ww.water.bounds
    for p in places:
        x, y = ww.to_local(np.array([p.in_crs(ww.map_crs)]))[0]
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            raise ParameterError(f"place {p.name!r} lies off the map (outside its water's "
                                 "bounds)")
    return ww.epsg


def run_fleet(args: argparse.Namespace, read_options: dict[str, Any],
              network_options: dict[str, Any]) -> int:
    """The ``fleet`` command (its arguments parsed and range-checked by the CLI)."""
    for dest in PER_CLASS:
        if getattr(args, dest, None) is not None:
            raise ParameterError(f"--{dest.replace('_', '-')}: a study takes each class's "
                                 "from the fleet file (columns name, draft, beam, air_draft, "
                                 "length, ukc, margin, block_coefficient, v_max)")
    if args.geojson is not None:
        raise ParameterError("--geojson: a study writes its routes to DIR/access.json")
    if args.workers is not None and args.scheduler is not None:
        raise ParameterError("give --workers or --scheduler, not both")
    if args.scheduler is not None:  # what is there, before any chart is read
        probe_scheduler(args.scheduler)
    workers = default_workers() if args.workers is None else args.workers
    if not (1 <= workers <= 1024):
        raise ParameterError(f"--workers must be from 1 to 1024, got {workers}")
    if args.max_routes < 1 or args.max_routes > 1000:
        raise ParameterError(f"--max-routes must be from 1 to 1000, got {args.max_routes}")
    if not args.map:
        raise ParameterError("give the study's charts (S-57 cells or folders) or map")
    out = output_folder(args.out, ("access.csv", "access.json", "index.html"))
    # --ukc and --air-margin: for every class whose row does not give its own
    classes: list[ShipClass] = read_fleet(args.fleet, defaults={
        "ukc": args.ukc, "air_margin": args.air_margin})
    paths = [str(p) for p in args.map]
    chart = _chart_set(paths)
    if args.places == "chart":
        if not chart:
            raise ParameterError("--places chart takes the places from S-57 charts; this map "
                                 "is not one: give a places file")
        places = chart_places(paths)
    else:
        places = read_places(args.places)
    crs = _check_places(paths, places, chart)
    xi: float | str = args.xi
    tasks = make_tasks(StudyMap(tuple(paths), tuple(sorted(read_options.items())),
                                tuple(sorted(network_options.items()))),
                       classes, places, xi, args.max_routes)
    show = sys.stderr.isatty() or args.verbose
    t0 = time.perf_counter()

    def progress(done: int, total: int) -> None:
        if show:
            end = "\n" if done == total or not sys.stderr.isatty() else ""
            print(f"\rgarsa-ompl: fleet: {done}/{total} tasks ({time.perf_counter() - t0:.0f} s)",
                  end=end, file=sys.stderr, flush=True)

    results = run_study(tasks, workers=workers, scheduler=args.scheduler, progress=progress)
    wall = time.perf_counter() - t0
    doc = study_document(results, classes, places, crs, xi, "+".join(Path(p).name
                                                                       for p in paths))
    made = not out.exists()
    try:
        out.mkdir(exist_ok=True)
        write_access_csv(out / "access.csv", doc["rows"])
        write_json(out / "access.json", doc)
        write_text(out / "index.html", fleet_page(doc))
        Outputs.flush()  # all three in place, or none, before the summary says so
    except BaseException:
        if made and out.is_dir() and not any(out.iterdir()):
            out.rmdir()  # a failed run leaves no empty folder behind
        raise
    reached = sum(1 for r in doc["rows"] if r["reachable"])
    print(f"fleet: {len(classes)} classes x {len(places)} places: {reached} of "
          f"{len(doc['rows'])} "
          f"class-pairs reachable; {out / 'access.csv'}, {out / 'access.json'}, "
          f"{out / 'index.html'}")
    for c in doc["classes"]:
        rows = [r for r in doc["rows"] if r["ship"] == c["name"]]
        n = sum(1 for r in rows if r["reachable"])
        print(f"  {c['name']}: {n}/{len(rows)} pairs" + (
            "" if n == len(rows) else "; first limit: " + next(
                r["limit"] for r in rows if not r["reachable"])))
    if args.verbose:
        rss = max((r.peak_rss_kb for r in results), default=0)
        print(f"timings (s): study {wall:.2f} on {workers if args.scheduler is None else 'the'} "
              f"worker{'s' if workers > 1 or args.scheduler else ''}; tasks "
              + ", ".join(f"{r.ship} {r.seconds:.2f}" for r in results)
              + f"; peak RSS of a task's process {rss / 1024:.0f} MB")
    return 0


def study_document(results: list[TaskResult], classes: list[ShipClass], places: list[Place],
                   crs: str, xi: float | str, title: str) -> dict[str, Any]:
    """The ``access.json`` document: classes (with each one's water outline), places (map
    CRS), rows (with routes); the page draws it."""
    map_crs = CRS.from_user_input(crs)
    rows = [row for res in results for row in res.rows]  # spi: a number or "inf" already
    return {
        "title": title, "crs": crs, "geographic": bool(map_crs.is_geographic),
        "xi": xi,
        "classes": [{"name": c.name, "draft": c.ship.draft, "beam": c.ship.beam,
                     "air_draft": c.ship.air_draft, "length": c.ship.length,
                     "ukc": c.ship.ukc, "margin": c.ship.margin,
                     "outline": res.outline, "task_s": round(res.seconds, 3)}
                    for c, res in zip(classes, results, strict=True)],
        "places": [{"name": p.name, "x": x, "y": y, "source": p.source}
                   for p in places for x, y in [p.in_crs(map_crs)]],
        "rows": rows,
    }


__all__ = ["run_fleet", "study_document"]
