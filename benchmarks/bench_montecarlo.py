"""A Monte Carlo of randomised open-water encounters (issue 35) as one batch on the fleet's Dask
engine: one to three ships met near own ship's track from any direction at 6-16 kn (slower from
astern), 50-250 m long; every encounter run for GARSA + ruckig, DWA and VO and judged alike.

    python benchmarks/bench_montecarlo.py                         # 40 encounters, 2 local workers
    python benchmarks/bench_montecarlo.py --n 200 --scheduler tcp://HOST:8786
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from garsa_ompl.fleet.montecarlo import encounter_tasks, run_monte_carlo  # noqa: E402

FOLLOWERS = ("ruckig", "dwa", "vo")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scheduler", default=None)
    ap.add_argument("--dt", type=float, default=2.0)
    ap.add_argument("--safe-distance", type=float, default=500.0)
    ap.add_argument("--followers", nargs="*", default=list(FOLLOWERS))
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    tasks = encounter_tasks(args.n, args.seed, tuple(args.followers), args.dt,
                            args.safe_distance)
    t0 = time.perf_counter()
    done = run_monte_carlo(tasks, workers=args.workers, scheduler=args.scheduler,
                           progress=lambda d, n: print(f"\r{d}/{n}", end="", file=sys.stderr))
    wall = time.perf_counter() - t0
    print(file=sys.stderr)
    print(f"{len(done)} encounters ({sum(len(o.targets) for o in done)} targets), "
          f"{args.workers if args.scheduler is None else 'cluster'} workers, wall {wall:.0f} s, "
          f"task median {statistics.median(o.seconds for o in done):.1f} s, "
          f"peak RSS {max(o.peak_rss_kb for o in done) / 1024:.0f} MB")
    print("| follower | collisions | below safe distance | rules broken | not arrived | "
          "least distance (m) | median least (m) | median time lost (s) | max p95 cycle (ms) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for fol in args.followers:
        r = [o.results[fol] for o in done]
        lost = [x["time_lost_s"] for x in r if x["time_lost_s"] is not None]
        print(f"| {fol} | {sum(x['collisions'] > 0 for x in r)} | "
              f"{sum(x['min_distance_m'] < args.safe_distance for x in r)} | "
              f"{sum(bool(x['broken']) for x in r)} | {sum(not x['arrived'] for x in r)} | "
              f"{min(x['min_distance_m'] for x in r):.0f} | "
              f"{statistics.median(x['min_distance_m'] for x in r):.0f} | "
              f"{statistics.median(lost) if lost else float('nan'):.0f} | "
              f"{max(x['cycle_p95_ms'] for x in r):.1f} |")
    for fol in args.followers:
        for o in done:
            for b in o.results[fol]["broken"]:
                print(f"  {fol} encounter {o.index}: {b}")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps({
            "machine": platform.platform(), "wall_s": wall, "args": vars(args) | {
                "out": str(args.out)},
            "outcomes": [{"index": o.index, "targets": o.targets, "results": o.results,
                          "seconds": o.seconds} for o in done]}, indent=1))


if __name__ == "__main__":
    main()
