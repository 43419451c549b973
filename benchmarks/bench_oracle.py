"""The most any own ship could keep from the real traffic of each large Kiel passage, with
the traffic's future known (:mod:`garsa_ompl.encounter.oracle`: an upper bound over a
relaxed own ship), beside what the replay keeps and what the real ship kept (issue 36).

    python benchmarks/bench_oracle.py                      # the large passages
    python benchmarks/bench_oracle.py --passages 266343000 --cell 25 --out o.json
"""

from __future__ import annotations

import argparse
import json
import platform
import resource
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))

from bench_replay import KIEL, select  # noqa: E402

from garsa_ompl.encounter.oracle import best_distance, sailed_distance  # noqa: E402
from garsa_ompl.encounter.real import passage_ends  # noqa: E402
from garsa_ompl.fleet.replay import own_ship, own_trip, replay_safe_distance  # noqa: E402
from garsa_ompl.io import read_map  # noqa: E402
from garsa_ompl.io.ais import read_ais  # noqa: E402
from garsa_ompl.ship import ShipProfile  # noqa: E402

#: The issue's time target: own ship's passage within this share of the real ship's.
TIME_SHARE = 1.5


def _s(value: float | None) -> str:
    return "-" if value is None else f"{value:.0f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--passages", default="big", help="big (ships over 100 m), all, or trip "
                    "names separated by commas")
    ap.add_argument("--cell", type=float, default=25.0, help="grid cell (m)")
    ap.add_argument("--step", type=float, default=5.0, help="time step (s)")
    ap.add_argument("--distances", default="0,50,100,125,150,200,300",
                    help="hull distances (m) tried, separated by commas")
    ap.add_argument("--speed-share", type=float, default=1.0, help="own ship's top speed as "
                    "a share of her cruising speed (the replay's own ship: 1)")
    ap.add_argument("--sure", action="store_true", help="the sure search (a lower bound) "
                    "instead of the relaxed one (an upper bound)")
    ap.add_argument("--out", type=Path, default=None, help="write the rows as JSON")
    args = ap.parse_args()
    if not (KIEL / "tracks").is_dir():
        sys.exit(f"the Kiel Fjord AIS data is not at {KIEL}")
    water = read_map([str(KIEL / "kiel_fjord_water.geojson")])
    traffic = read_ais(KIEL / "tracks", water)
    trips = select(traffic, args.passages)
    print(f"# {len(trips)} passages, the {'sure' if args.sure else 'relaxed'} search; cell "
          f"{args.cell:g} m, step {args.step:g} s (longer for a slow ship), time within "
          f"{TIME_SHARE:g}x the real ship's, speed {args.speed_share:g}x cruise; "
          f"{platform.processor() or platform.machine()}, python {platform.python_version()}")
    bound = "a lower bound" if args.sure else "an upper bound"
    print(f"| trip | length m | safe m | real passage s | best kept m ({bound}) | "
          "its earliest arrival s | earliest keeping the safe distance s | that passage "
          "sailed: least hull m, length m, stopped s | wall s |")
    print("|---|---:|---:|---:|---:|---:|---:|---|---:|")
    rows = []
    for tr in trips:
        t0 = time.perf_counter()
        trip = own_trip(traffic, tr.name, None)
        ship = own_ship(trip, ShipProfile(), None, None, None)
        a, _ = trip.underway
        first = float(trip.t[max(a, 0)])
        ends = passage_ends(trip.track(0.0), water, ship, first, last=trip.underway[1])
        targets = traffic.targets(ends.t_start, without=trip.name)
        real_s = ends.t_goal - ends.t_start
        safe = replay_safe_distance(ship.length)
        speed = args.speed_share * ship.v_max
        # (a slow ship's step is longer: the sure search moves a cell or more a step)
        step = max(args.step, float(np.ceil(2.0 * args.cell / speed)))
        common = {"cell": args.cell, "step": step, "sure": args.sure,
                  "end_radius": max(2.0 * ship.length, 50.0),
                  "clearance": ship.min_clearance}
        res = best_distance(water, ends.start, ends.goal, targets, ship.length, ship.beam,
                            speed, TIME_SHARE * real_s,
                            distances=sorted({safe, *(float(d) for d in
                                                      args.distances.split(","))}),
                            **common)
        best = res.best_m
        arrivals = dict(zip(res.distances_m, res.arrival_s, strict=True))
        at_safe = arrivals.get(safe)
        sailed = ""
        row: dict = {}
        if at_safe is not None and args.sure:  # the passage, sailed with the exact hulls
            one = best_distance(water, ends.start, ends.goal, targets, ship.length,
                                ship.beam, speed, TIME_SHARE * real_s, distances=[safe],
                                path=True, **common)
            assert one.path is not None
            least = sailed_distance(one.path, targets, ship.length, ship.beam,
                                    exempt=(ends.start, ends.goal),
                                    end_radius=common["end_radius"])
            legs = np.hypot(*np.diff(one.path[:, 1:], axis=0).T)
            stopped = float(step * np.sum(legs < 1e-9))
            sailed = f"{least:.1f}, {legs.sum():.0f}, {stopped:.0f}"
            row = {"sailed_least_m": round(least, 1), "sailed_length_m": round(
                float(legs.sum()), 1), "stopped_s": stopped,
                "path": np.round(one.path, 1).tolist()}
        wall = time.perf_counter() - t0
        row = {"trip": tr.name, "length_m": ship.length, "safe_m": safe,
               "real_passage_s": round(real_s, 1), "best_m": best,
               "arrival_at_best_s": arrivals.get(best), "arrival_at_safe_s": at_safe,
               "step_s": step, "distances_m": res.distances_m, "arrival_s": res.arrival_s,
               **row,
               "wall_s": round(wall, 1)}
        rows.append(row)
        print(f"| {tr.name} | {ship.length:.0f} | {safe:.0f} | {real_s:.0f} | {best:g} | "
              f"{_s(arrivals.get(best))} | {_s(at_safe)} | {sailed or '-'} | {wall:.0f} |",
              flush=True)
    print(f"\npeak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
    if args.out:
        args.out.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
