"""Route realism (issue 36): for every passage of the Kiel Fjord afternoon
(../shared/data/ais_kiel_fjord; a ship sailing 1 km or more under way), the GARSA route and
plan, a length-optimal OMPL RRT* and grid A* between the real ship's own ends, each held
against the real track: lateral offset (m; each path's points, every 10 m, to the real
track: median, p95, max), least clearance to the shore (m), the least DWC along it against
the real track's, length against the real track's, and the time at the real ship's median
speed under way against its real passage time. Round trips (ends closer than half the
trip's length: sails, fishing, harbour tours) are listed and left out.

    python benchmarks/bench_realism.py                    # every passage
    python benchmarks/bench_realism.py --big              # ships over 100 m only
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import shapely

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from garsa_ompl.baselines.grid_astar import Window, bounded_astar  # noqa: E402
from garsa_ompl.baselines.plain_rrt import plain_baseline, plain_resolution  # noqa: E402
from garsa_ompl.encounter.real import passage_ends  # noqa: E402
from garsa_ompl.errors import GarsaError  # noqa: E402
from garsa_ompl.field.axis import ridge_dwc  # noqa: E402
from garsa_ompl.fleet.replay import own_ship  # noqa: E402
from garsa_ompl.geometric.pipeline import plan_request  # noqa: E402
from garsa_ompl.geometric.request import PlanRequest  # noqa: E402
from garsa_ompl.io import read_map  # noqa: E402
from garsa_ompl.io.ais import read_ais  # noqa: E402
from garsa_ompl.network.graph import build_network  # noqa: E402
from garsa_ompl.polyline import arc_length, resample  # noqa: E402
from garsa_ompl.ship import ShipProfile  # noqa: E402

KIEL = ROOT.parent / "shared" / "data" / "ais_kiel_fjord"
#: A trip whose ends are closer than this share of its length is a round trip (a sail, a
#: fishing trip, a harbour tour), not a passage a planner is asked for.
ROUND_TRIP = 0.5


def held(net, xy: np.ndarray, real: np.ndarray) -> dict:
    """A path (m) against the real track: offsets, least clearance and DWC, length."""
    xy = np.asarray(xy, float)
    pts = resample(xy, int(arc_length(xy)[-1] / 10.0) + 2)
    off = shapely.distance(shapely.points(pts), shapely.LineString(real))
    clear = net.waterway.clearance(pts[:, 0], pts[:, 1])
    dwc = ridge_dwc(net, pts, clear)
    return {"offset_median": float(np.median(off)), "offset_p95": float(np.percentile(off, 95)),
            "offset_max": float(off.max()), "min_clearance": float(clear.min()),
            "min_dwc": float(dwc.min()), "length": float(arc_length(pts)[-1])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--big", action="store_true", help="ships over 100 m only")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    if not (KIEL / "tracks").is_dir():
        sys.exit(f"the Kiel Fjord AIS data is not at {KIEL}")
    ww = read_map([str(KIEL / "kiel_fjord_water.geojson")])
    net = build_network(ww)
    traffic = read_ais(KIEL / "tracks", ww)
    trips = [tr for tr in traffic.passages() if not args.big or tr.length > 100.0]
    rows = []
    print("| trip | length m | planner | offset median / p95 / max m | least clearance m | "
          "least DWC m (real) | length / real | time / real |")
    print("|---|---|---|---|---|---|---|---|")
    for tr in trips:
        ship = own_ship(tr, ShipProfile())
        a, b = tr.underway
        try:
            ends = passage_ends(tr.track(0.0), ww, ship, float(tr.t[a]), last=b)
        except GarsaError as exc:
            print(f"| {tr.name} | {tr.length:g} | - | refused: {exc} | | | | |")
            continue
        real = tr.xy[ends.first:ends.last + 1]
        net_m = float(np.hypot(*(real[-1] - real[0])))
        if net_m < ROUND_TRIP * float(arc_length(real)[-1]):
            print(f"| {tr.name} | {tr.length:g} | - | a round trip ({net_m:.0f} m from where "
                  f"it set out after {arc_length(real)[-1]:.0f} m): no passage to plan | | | | |")
            continue
        real_held = held(net, real, real)
        real_time = ends.t_goal - ends.t_start
        request = PlanRequest(ends.start, ends.goal, ship, iterations=1500, seed=1)
        paths: dict[str, np.ndarray] = {}
        t0 = time.perf_counter()
        try:
            garsa = plan_request(net, request)
        except GarsaError as exc:
            print(f"| {tr.name} | {tr.length:g} | GARSA | refused: {exc} | | | | |")
            continue
        paths["GARSA route"] = garsa.route.xy
        paths["GARSA plan"] = garsa.xy
        window = Window.of_passage(ends.start, ends.goal, [garsa.route.xy, garsa.xy, real])
        try:
            ellipse = window.polygon()
            area = float(shapely.intersection(ww.water, ellipse).area)
            spare = min(float(ww.clearance(*p)) for p in (ends.start, ends.goal)) - \
                ship.min_clearance
            assert garsa.field is not None
            res = plain_resolution(area, garsa.field.res, 0.9 * spare)
            paths["RRT* (length)"] = plan_request(
                net, plain_baseline(request, ellipse, res, 20_000)).xy
        except GarsaError as exc:
            print(f"| {tr.name} | {tr.length:g} | RRT* | refused: {exc} | | | | |")
        try:
            paths["A* (grid)"] = bounded_astar(ww, ends.start, ends.goal, window,
                                               ship.min_clearance, garsa.route.min_dwc).xy
        except GarsaError as exc:
            print(f"| {tr.name} | {tr.length:g} | A* | refused: {exc} | | | | |")
        wall = time.perf_counter() - t0
        for name, xy in paths.items():
            h = held(net, xy, real)
            ratio = h["length"] / max(real_held["length"], 1.0)
            time_ratio = h["length"] / ship.v_max / max(real_time, 1.0)
            print(f"| {tr.name} | {tr.length:g} | {name} | {h['offset_median']:.0f} / "
                  f"{h['offset_p95']:.0f} / {h['offset_max']:.0f} | {h['min_clearance']:.0f} | "
                  f"{h['min_dwc']:.0f} ({real_held['min_dwc']:.0f}) | {ratio:.2f} | "
                  f"{time_ratio:.2f} |", flush=True)
            rows.append({"trip": tr.name, "length_m": tr.length, "planner": name, **h,
                         "real_length": real_held["length"],
                         "real_min_dwc": real_held["min_dwc"],
                         "real_min_clearance": real_held["min_clearance"],
                         "length_ratio": ratio, "time_ratio": time_ratio, "wall_s": wall})
    print()
    for name in ("GARSA route", "GARSA plan", "RRT* (length)", "A* (grid)"):
        sel = [r for r in rows if r["planner"] == name]
        if sel:
            print(f"{name}: {len(sel)} passages, offset median of medians "
                  f"{statistics.median(r['offset_median'] for r in sel):.0f} m, of p95 "
                  f"{statistics.median(r['offset_p95'] for r in sel):.0f} m; length / real "
                  f"median {statistics.median(r['length_ratio'] for r in sel):.2f}; least "
                  f"clearance median {statistics.median(r['min_clearance'] for r in sel):.0f}"
                  f" m (real {statistics.median(r['real_min_clearance'] for r in sel):.0f} m)")
    if args.out is not None:
        args.out.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
