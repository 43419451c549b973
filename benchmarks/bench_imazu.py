"""The 22 Imazu encounters for GARSA + ruckig, the paper's DWA and a velocity-obstacle
avoider side by side (issue 35): collisions, least hull-to-hull distance, COLREG verdicts,
time and path lost against sailing the planned path alone (as far as own ship sailed: a
run ends within two ship lengths of the goal), and the loop's cycle time.

Own ship and targets are 100 x 16 m at 10 kn (overtaken targets at 5 kn), own ship from
(-6, 0) NM to (6, 0) NM in open water, safe distance 500 m, one plan (seeded) shared by
every follower, the loop at 1 s. Wall time per case includes the whole loop and judging.

    python benchmarks/bench_imazu.py                         # every case, every follower
    python benchmarks/bench_imazu.py --cases 1 13 --followers ruckig --out results/x.json
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from garsa_ompl import ShipProfile, Waterway, build_network  # noqa: E402
from garsa_ompl.encounter import (  # noqa: E402
    KN,
    EncounterSettings,
    encounter,
    imazu_case,
    open_sea,
    planned_path,
)
from garsa_ompl.encounter.imazu import OWN_GOAL, OWN_SPEED_KN, OWN_START  # noqa: E402
from garsa_ompl.geometric.request import PlanRequest  # noqa: E402
from garsa_ompl.polyline import arc_length, densify  # noqa: E402

FOLLOWERS = ("ruckig", "timed", "dwa", "vo")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, nargs="*", default=list(range(1, 23)))
    ap.add_argument("--followers", nargs="*", default=list(FOLLOWERS))
    ap.add_argument("--safe-distance", type=float, default=500.0)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()

    net = build_network(Waterway.from_geometry(open_sea(), name="open sea"), ds=50.0)
    ship = ShipProfile(beam=16, length=100, v_max=OWN_SPEED_KN * KN,
                       r_max=math.radians(1.0), a_max=0.05, j_max=0.01)
    path = planned_path(net, PlanRequest(start=OWN_START, goal=OWN_GOAL, ship=ship,
                                         iterations=2000, seed=1))
    alone_m = arc_length(path)[-1]
    settings = EncounterSettings(start_speed=OWN_SPEED_KN * KN,
                                 safe_distance=args.safe_distance)
    rows = []
    for case in args.cases:
        for fol in args.followers:
            t0 = time.perf_counter()
            e = encounter(net, OWN_START, OWN_GOAL, imazu_case(case), ship, fol,
                          settings=settings, path=path)
            wall = time.perf_counter() - t0
            bad = [f"{x.target}: {x.verdict}" for x in e.encounters if x.verdict != "ok"]
            # the run ends within the arrival radius of the goal: compare with the planned
            # path as far as the point abreast own ship's last position
            end = np.asarray(e.record.own[-1][:2])
            dense, _ = densify(path, 5.0)
            s_end = float(arc_length(dense)[int(np.argmin(np.hypot(*(dense - end).T)))])
            rows.append({
                "case": case, "follower": fol, "targets": len(e.encounters),
                "arrived": e.arrived, "collisions": len(e.collisions),
                "min_distance_m": round(e.min_distance_m, 1),
                "verdicts_ok": not bad, "broken": bad,
                "time_lost_s": None if e.arrival_s is None else
                round(e.arrival_s - s_end / (OWN_SPEED_KN * KN), 1),
                "path_lost_m": round(e.path_length_m - s_end, 1),
                "cycle_ms": e.cycle_ms, "wall_s": round(wall, 2)})
            r = rows[-1]
            print(f"case {case:2d} {fol:6s} arrived={r['arrived']!s:5s} "
                  f"coll={r['collisions']} min={r['min_distance_m']:7.1f} m "
                  f"ok={r['verdicts_ok']!s:5s} lost={r['time_lost_s']} s "
                  f"{r['path_lost_m']} m  p95={e.cycle_ms['p95']} ms wall={wall:.1f} s "
                  + "; ".join(bad), flush=True)
    print()
    print("| case | " + " | ".join(f"{f} min m / ok / lost s" for f in args.followers) + " |")
    print("|---|" + "---|" * len(args.followers))
    for case in args.cases:
        cells = []
        for fol in args.followers:
            r = next(x for x in rows if x["case"] == case and x["follower"] == fol)
            mark = "COLLISION " if r["collisions"] else ""
            mark += "" if r["arrived"] else "not arrived "
            cells.append(f"{mark}{r['min_distance_m']:.0f} / "
                         f"{'ok' if r['verdicts_ok'] else 'broken'} / {r['time_lost_s']}")
        print(f"| {case} | " + " | ".join(cells) + " |")
    print()
    for fol in args.followers:
        mine = [x for x in rows if x["follower"] == fol]
        print(f"{fol}: collisions {sum(x['collisions'] for x in mine)}, "
              f"below safe distance {sum(x['min_distance_m'] < args.safe_distance for x in mine)}"
              f", verdicts broken {sum(not x['verdicts_ok'] for x in mine)}, "
              f"not arrived {sum(not x['arrived'] for x in mine)}, "
              f"least distance {min(x['min_distance_m'] for x in mine):.0f} m, "
              f"median wall {statistics.median(x['wall_s'] for x in mine):.1f} s, "
              f"max p95 cycle {max(x['cycle_ms']['p95'] for x in mine):.1f} ms")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps({"machine": platform.platform(),
                                        "python": sys.version.split()[0],
                                        "alone_m": alone_m, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
