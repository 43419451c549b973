"""Compare GARSA with grid A* and plain OMPL RRT* on the bundled maps, scored by one evaluator.

    python benchmarks/compare.py                     # 3 seeds, 1500 iterations per OMPL run
    python benchmarks/compare.py --seeds 5 --iterations 3000

Maps: the bundled ones, and (when ../shared/data is there) the Port of Amsterdam from
OpenStreetMap water areas (ODbL), clipped to a window round each pair: real basins, locks and
side canals, where the narrow way is sometimes a short cut and sometimes a long one; and two
chart passages read from NOAA ENC cells as ``plan`` reads them: Tacoma (Commencement Bay ->
Blair Waterway, draft 8 m) and Kachemak Bay (Homer Spit -> Seldovia, 40 km, draft 4 m).

The baselines are bounded as the report bounds them: every one plans in the ellipse round
start and goal that holds the GARSA route (``evaluation.baselines.Window``); grid A* at the
finest cell (>= 5 m) within ``GRID_NODES`` cells; the plain OMPL planners on a field of the
finest resolution within ``PLAIN_FIELD_NODES`` nodes, their iteration budget extended until
a first solution (the iterations they ran are a column). The last table says which baseline
ran at what resolution in what window.

Methods, per map and start/goal pair (PAIRS below) and seed:
  A* (grid)            8-connected A* on a raster (>= 5 m) of the cells with clearance >= the ship's
  A* (DWC >= 2x A*)    the same on the cells whose DWC is at least twice the A* path's minimum:
                       the shortest path with the safety target, the length any method must pay
  RRT* (length)        OMPL RRT*, path-length objective, the window, same validity checks
  BIT* (length)        OMPL BIT*, the same
  RRT* (DWC)           OMPL RRT*, DynamicWidthObjective, the window
  GARSA route          the SPI-best route the ship fits, as a valid polyline
  GARSA + RRT*         RRT* with the DWC objective in that route's corridor
  GARSA + RRT* + ruckig   ...then smoothed and time-parameterised (travel time reported)
  GARSA + Dubins RRT* + ruckig   the same with headings: Dubins curves of the ship's turning
                       radius, leaving the start and reaching the goal along the route
  GARSA + DWA          the route followed by the paper's DWA baseline
Every path is scored by garsa_ompl.evaluation.evaluate.evaluate_path. Writes
benchmarks/results/compare.csv and compare.md, and the network/comparison figures under
benchmarks/results/.
"""

from __future__ import annotations

import argparse
import csv
import functools
import platform
import statistics
import time
from pathlib import Path

import numpy as np
import shapely

from garsa_ompl import NoRouteError, ResourceError, Waterway, build_network
from garsa_ompl.baselines import dwa_follow, plain_resolution
from garsa_ompl.baselines.grid_astar import Window, astar, bounded_astar, rasterise
from garsa_ompl.evaluation.evaluate import evaluate_path
from garsa_ompl.field.width_field import WidthField
from garsa_ompl.geometric import PlanRequest, plan, plan_request
from garsa_ompl.geometric.garsa import route_headings
from garsa_ompl.io import read_geojson
from garsa_ompl.ship import ShipProfile
from garsa_ompl.trajectory import follow_path, verify

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results"
#: Start/goal pairs per map (map CRS); None: the map's own default pair.
PAIRS = {
    "harbour.geojson": [("default", None),
                        ("dock 2 -> dock 3, mid-dock", ((562200.0, 5931000.0),
                                                         (564200.0, 5931150.0))),
                        ("river west -> east", ((560300.0, 5931505.0),
                                                (564800.0, 5931625.0)))],
    "shortcut.geojson": [("default", None)],
    # local UTM 31N metres (EPSG:32631): the three pairs of a seeded sample of junction pairs
    # where A*'s way is the narrow one and a route with twice its DWC exists
    "amsterdam": [("Westpoort basins, north -> south", ((624164.0, 5811359.0),
                                                        (623204.0, 5809453.0))),
                  ("IJ by the centre, east -> west", ((628497.0, 5806390.0),
                                                      (627886.0, 5806891.0))),
                  ("IJmuiden lock complex, west -> east", ((607990.0, 5813852.0),
                                                          (610081.0, 5814100.0)))],
}
AMSTERDAM = ROOT.parent / "shared" / "data" / "amsterdam_port_osm" / "water_areas_merged.geojson"
DATA = ROOT.parent / "shared" / "data"
#: Chart passages: cells, the ship, and the pair (lon/lat), as the README's plan examples.
CHARTS = {
    "tacoma": ([DATA / "noaa_us5wa22m_tacoma" / "ENC_ROOT" / "US5WA22M" / "US5WA22M.000"],
               8.0, "Commencement Bay -> Blair Waterway", ((-122.45066, 47.2879),
                                                           (-122.37887, 47.25658))),
    "kachemak": (sorted((DATA / "noaa_alaska_kachemak_bay").glob("*/*/*.000")), 4.0,
                 "Homer Spit -> Seldovia", ((-151.413568, 59.604770), (-151.72, 59.44))),
}
#: The plain OMPL baselines' budgets extend until a first solution, up to this many.
UNTIL_SOLVED = 200_000


def _passages(maps: list[str] | None):
    """(map key, pair name, waterway, ship, start, goal in local m) of every pair to run."""
    geo_ship = ShipProfile(beam=6.0, margin=2.0)  # fits the 30 m shortcut: the honest dilemma
    for map_name, pairs in PAIRS.items():
        if (map_name == "amsterdam" and not AMSTERDAM.is_file()) or (maps and map_name not in
                                                                      maps):
            continue
        for pair_name, pair in pairs:
            ww = (_amsterdam_window(pair) if map_name == "amsterdam"
                  else read_geojson(ROOT / "maps" / map_name))
            ends = pair if pair is not None else (ww.default_start, ww.default_goal)
            s, g = (tuple(p) for p in ww.to_local(np.array(ends)))
            yield map_name, pair_name, ww, geo_ship, s, g
    for key, (cells, draft, pair_name, ends) in CHARTS.items():
        if not cells or not all(c.is_file() for c in cells) or (maps and key not in maps):
            continue
        from garsa_ompl.io import read_map

        ship = ShipProfile(draft=draft)
        ww = read_map(cells if len(cells) > 1 else cells[0], ship=ship)
        s, g = (tuple(p) for p in ww.to_local(np.array(ends)))
        yield key, pair_name, ww, ship, s, g


def run(seeds: int, iterations: int, maps: list[str] | None = None) -> list[dict]:
    from ompl import util as ou

    ou.RNG.setSeed(1)
    rows: list[dict] = []
    for (map_name, pair_name, ww, ship, s, g) in _passages(maps):
        t0 = time.perf_counter()
        net = build_network(ww)
        build_s = time.perf_counter() - t0
        name = f"{Path(map_name).stem}: {pair_name}"

        paths: dict[str, np.ndarray] = {}
        record = _Recorder(rows, paths, net, name)

        t0 = time.perf_counter()
        garsa = plan(net, s, g, ship=ship, planner="GARSA")
        record("GARSA route", 0, garsa.xy, time.perf_counter() - t0 + build_s,
               {"assess_s": build_s})
        # every baseline plans in the ellipse round start and goal that holds the route
        window = Window.of_passage(s, g, [garsa.route.xy, garsa.xy])
        t0 = time.perf_counter()
        try:
            bounded = bounded_astar(ww, s, g, window, ship.min_clearance, garsa.route.min_dwc)
            grid, path = bounded.grid, bounded.xy
            how = bounded.text()
        except Exception as exc:  # noqa: BLE001 - a refused baseline is a result
            print("   failed:", exc)
            grid, path, how = None, None, str(exc)
        record("A* (grid)", 0, path, time.perf_counter() - t0, {"baseline": how})
        t0 = time.perf_counter()
        wide = None
        need = 2.0 * evaluate_path(net, path).min_dwc_m if path is not None else float("nan")
        if grid is not None:
            wide_grid = rasterise(ww, grid.res, min_clearance=ship.min_clearance, min_dwc=need,
                                  network=net, window=window)
            # the ends are where they are: near them, any water the ship fits will do
            jj, ii = np.mgrid[0:grid.free.shape[0], 0:grid.free.shape[1]]
            for p in (s, g):
                near = np.hypot(grid.x0 + ii * grid.res - p[0], grid.y0 + jj * grid.res - p[1])
                wide_grid.free[near <= need] |= grid.free[near <= need]
            try:
                wide = astar(wide_grid, s, g)
            except NoRouteError:
                wide = None
        record("A* (DWC >= 2x A*)", 0, wide, time.perf_counter() - t0,
               {"min_dwc_asked_m": need, "baseline": how})
        ellipse = window.polygon()
        area = float(shapely.intersection(ww.water, ellipse).area)
        spare = min(float(ww.clearance(*p)) for p in (s, g)) - ship.min_clearance
        for seed in range(seeds):
            for method, kw in (("RRT* (length)", {"objective": "length", "corridor": False}),
                               ("BIT* (length)", {"objective": "length", "corridor": False,
                                                  "planner": "BITstar"}),
                               ("RRT* (DWC)", {"objective": "dwc", "corridor": False}),
                               ("GARSA + RRT*", {})):
                t0 = time.perf_counter()
                extra: dict = {}
                try:
                    its = iterations * (4 if kw.get("planner") == "BITstar" else 1)
                    if kw.get("corridor") is False:
                        res_m = plain_resolution(area, garsa.field.res if garsa.field
                                                 else 1.0, 0.9 * spare)
                        extra = {"baseline": f"{res_m:.3g} m field in the {window.text()}"}
                        res = plan_request(net, PlanRequest(
                            s, g, ship, iterations=its, window=ellipse, field_res=res_m,
                            until_solved=UNTIL_SOLVED * (4 if kw.get("planner") == "BITstar"
                                                         else 1), **kw))
                        extra["iterations_run"] = int((res.timings or {}).get("checks", 0))
                    else:
                        res = plan(net, s, g, ship=ship, iterations=its, **kw)
                    xy = res.xy
                except Exception as exc:  # noqa: BLE001 - a failed run is a result
                    print("   failed:", exc)
                    res, xy = None, None
                record(method, seed, xy, time.perf_counter() - t0, extra)
                offer = {}
                if res is not None and method == "GARSA + RRT*":
                    offer = {"c_offer_m": res.c_offer, "route_length_m": res.route.length,
                             "from_route": res.from_route}
                    rows[-1].update(offer)
                if method == "GARSA + RRT*" and res is not None:
                    t0 = time.perf_counter()
                    _, traj = follow_path(net, res.xy, ship)
                    bad = verify(traj, ship, ww)
                    record("GARSA + RRT* + ruckig", seed, traj.xy, time.perf_counter() - t0,
                           {**_traj_stats(traj, res.route.xy, len(bad)), **offer})
            # with headings: the ship leaves and arrives along the route, Dubins curves
            reach = 0.5 * ship.v_max / ship.r_max
            yaw = route_headings(garsa.route.xy, reach)
            t0 = time.perf_counter()
            try:
                res = plan(net, s, g, ship=ship, iterations=iterations,
                           start_heading=float(yaw[0]), goal_heading=float(yaw[-1]))
                _, traj = follow_path(net, res.xy, ship)
                record("GARSA + Dubins RRT* + ruckig", seed, traj.xy,
                       time.perf_counter() - t0,
                       {**_traj_stats(traj, res.route.xy, len(verify(traj, ship, ww))),
                        "from_route": res.from_route})
            except Exception as exc:  # noqa: BLE001 - a failed run is a result
                print("   failed:", exc)
                record("GARSA + Dubins RRT* + ruckig", seed, None, time.perf_counter() - t0)
        lo, hi = garsa.route.xy.min(axis=0) - 300, garsa.route.xy.max(axis=0) + 300
        try:
            field = WidthField.from_network(net, window=(lo[0], lo[1], hi[0], hi[1]))
        except ResourceError:  # a chart passage's box: the route's own corridor field
            field = garsa.field
        t0 = time.perf_counter()
        d = dwa_follow(garsa.route.xy, field, ship)
        # a follower that stops short of the goal has not succeeded
        record("GARSA + DWA", 0, d.trajectory.xy if d.reached else None,
               time.perf_counter() - t0,
               {**_traj_stats(d.trajectory, garsa.route.xy,
                              len(verify(d.trajectory, ship, ww))), "status": d.status})
        _figures(net, name, paths)
    return rows


@functools.cache
def _amsterdam_water():
    """The Port of Amsterdam's OSM water polygons, unioned, in UTM 31N, and that CRS."""
    from garsa_ompl.io import read_gis

    osm = read_gis(AMSTERDAM, repair=True)
    return osm.water, osm.crs


def _amsterdam_window(pair) -> Waterway:
    """The Port of Amsterdam water within 1.5 km of the pair's box, the part that holds the
    start."""
    from shapely.geometry import Point, box

    water, crs = _amsterdam_water()
    (x0, y0), (x1, y1) = np.min(pair, axis=0), np.max(pair, axis=0)
    clip = water.intersection(box(x0 - 1500, y0 - 1500, x1 + 1500, y1 + 1500))
    part = next(p for p in getattr(clip, "geoms", [clip]) if p.covers(Point(pair[0])))
    return Waterway.from_geometry(part, crs, name="amsterdam port")


class _Recorder:
    """Scores one result with the evaluator and appends it as a row."""

    def __init__(self, rows: list[dict], paths: dict[str, np.ndarray], net, name: str) -> None:
        self.rows, self.paths, self.net, self.name = rows, paths, net, name

    def __call__(self, method: str, seed: int, xy: np.ndarray | None, secs: float,
                 extra: dict | None = None) -> None:
        if xy is not None and seed == 0:
            self.paths[method] = xy
        row = {"map": self.name, "method": method, "seed": seed, "ok": xy is not None,
               "time_s": secs}
        if xy is not None:
            row.update(evaluate_path(self.net, xy).as_dict())
        row.update(extra or {})
        self.rows.append(row)
        print(f"{self.name:34s} {method:24s} seed {seed} ok={row['ok']} "
              f"len={row.get('length_m', float('nan')):.0f} "
              f"minDWC={row.get('min_dwc_m', float('nan')):.1f} t={secs:.2f}s", flush=True)


def _traj_stats(traj, route_xy: np.ndarray, violations: int) -> dict:
    route = shapely.LineString(route_xy)
    xte = shapely.distance(route, shapely.points(traj.xy))
    return {"travel_s": traj.duration, "max_jerk": float(np.abs(traj.jerk).max()),
            "max_turn_rate": float(np.abs(traj.turn_rate).max()),
            "max_xte_m": float(xte.max()), "violations": violations}


def _figures(net, name: str, paths: dict[str, np.ndarray]) -> None:
    try:
        from garsa_ompl.app.plot import plot_comparison
    except ImportError:  # the plot extra is not installed
        return
    keep = ("A* (grid)", "RRT* (length)", "GARSA + RRT* + ruckig")
    slug = "".join(c if c.isalnum() else "_" for c in name).strip("_").lower()
    plot_comparison(net, {k: v for k, v in paths.items() if k in keep},
                    OUT / f"compare_{slug}.png")


def summarise(rows: list[dict], seeds: int, iterations: int) -> str:
    lines = [f"machine: {platform.machine()}, {platform.python_version()}; {seeds} seeds, "
             f"{iterations} iterations per OMPL run; medians over seeds (time: median [min-max])",
             "",
             "| map | method | success | length (m) | min clearance (m) | p5 clearance (m) | "
             "clearance SPI | min DWC (m) | mean DWC (m) | SPI | time (s) | travel (s) | "
             "violations |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    keys = []
    for r in rows:
        k = (r["map"], r["method"])
        if k not in keys:
            keys.append(k)
    for k in keys:
        rs = [r for r in rows if (r["map"], r["method"]) == k]
        ok = [r for r in rs if r["ok"]]

        def med(f: str, rs: list[dict] = ok) -> str:
            vals = [r[f] for r in rs if f in r and r[f] != "inf"]
            infs = sum(1 for r in rs if r.get(f) == "inf")
            if infs > len(vals):
                return "inf"
            return f"{statistics.median(vals):.2f}" if vals else "-"

        times = [r["time_s"] for r in rs]
        tt = (f"{statistics.median(times):.2f} [{min(times):.2f}-{max(times):.2f}]"
              if times else "-")
        lines.append(f"| {k[0]} | {k[1]} | {len(ok)}/{len(rs)} | {med('length_m')} | "
                     f"{med('min_clearance_m')} | {med('p5_clearance_m')} | "
                     f"{med('clearance_spi')} | {med('min_dwc_m')} | {med('mean_dwc_m')} | "
                     f"{med('spi')} | {tt} | {med('travel_s')} | {med('violations')} |")
    lines += ["", "Safe-path targets (issue 17), every run: path min clearance >= 0.8 c_offer, "
              "trajectory >= 0.75 c_offer, path length <= the route's ridge length.", "",
              "| map | method | runs | min clearance / c_offer (worst) | length / route "
              "(worst) | meets |", "|---|---|---:|---:|---:|---|"]
    for k in keys:
        if k[1] not in ("GARSA + RRT*", "GARSA + RRT* + ruckig"):
            continue
        rs = [r for r in rows if (r["map"], r["method"]) == k and r["ok"] and "c_offer_m" in r]
        if not rs:
            continue
        ratio = min(r["min_clearance_m"] / r["c_offer_m"] for r in rs)
        longer = max(r["length_m"] / r["route_length_m"] for r in rs)
        need = 0.8 if k[1] == "GARSA + RRT*" else 0.75
        meets = ratio >= need and (k[1] != "GARSA + RRT*" or longer <= 1.0 + 1e-9)
        lines.append(f"| {k[0]} | {k[1]} | {len(rs)} | {ratio:.2f} | {longer:.3f} | "
                     f"{'yes' if meets else 'no'} |")
    lines += ["", "Baselines: where and at what resolution each ran (and the median iterations "
              "the plain OMPL planners ran until their first solution, budget "
              f"{iterations}).", "", "| map | method | grid or field | iterations run |",
              "|---|---|---|---:|"]
    for k in keys:
        rs = [r for r in rows if (r["map"], r["method"]) == k and r.get("baseline")]
        if not rs:
            continue
        runs = [r["iterations_run"] for r in rs if "iterations_run" in r]
        lines.append(f"| {k[0]} | {k[1]} | {rs[0]['baseline']} | "
                     f"{statistics.median(runs) if runs else '-'} |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--iterations", type=int, default=1500)
    ap.add_argument("--maps", help="comma-separated keys of PAIRS to run (default: all)")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    rows = run(args.seeds, args.iterations, args.maps.split(",") if args.maps else None)
    fields = sorted({k for r in rows for k in r})
    with open(OUT / "compare.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    table = summarise(rows, args.seeds, args.iterations)
    (OUT / "compare.md").write_text(table + "\n")
    print()
    print(table)


if __name__ == "__main__":
    main()
