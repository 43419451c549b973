"""Real traffic replayed round own ship (issue 36): every large passage of the Kiel Fjord
afternoon (../shared/data/ais_kiel_fjord) sailed by own ship as the real ship, among the
other 44 ships as recorded; each held against the real ship: collisions, least hull
distance against the safe distance, passage time against the real one, lateral offset
from the real track, wall time; then the passages as a study on 1 and 2 workers (rows
compared).

    python benchmarks/bench_replay.py                       # ships over 100 m, dt 1 s
    python benchmarks/bench_replay.py --passages all --workers 1,2 --dt 2
    python benchmarks/bench_replay.py --passages all --dt 2 --study-only 2   # outcomes only
    python benchmarks/bench_replay.py --horizon 540 --study-only 2            # sensitivity
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from garsa_ompl.fleet.replay import (  # noqa: E402
    ReplayOutcome,
    ReplayTask,
    replay_cost,
    run_replay_task,
)
from garsa_ompl.fleet.study import StudyMap, run_study  # noqa: E402
from garsa_ompl.io import read_map  # noqa: E402
from garsa_ompl.io.ais import AisTraffic, Trip, read_ais  # noqa: E402
from garsa_ompl.ship import ShipProfile  # noqa: E402

KIEL = ROOT.parent / "shared" / "data" / "ais_kiel_fjord"


def _or_dash(value: object) -> object:
    """A row's value, or "-" where it has none (no ship nearer than at the ends)."""
    return "-" if value == "" else value


def select(traffic: AisTraffic, which: str) -> list[Trip]:
    """The afternoon's passages ``which`` names: big (ships over 100 m), all, or trip names
    (MMSI, MMSI#k) separated by commas."""
    trips = traffic.passages()
    if which == "big":
        return [tr for tr in trips if tr.length > 100.0]
    if which == "all":
        return trips
    names = set(which.split(","))
    return [tr for tr in trips if tr.name in names]


def tasks_of(args: argparse.Namespace) -> list[ReplayTask]:
    water = KIEL / "kiel_fjord_water.geojson"
    traffic = read_ais(KIEL / "tracks", read_map([str(water)]))
    trips = select(traffic, args.passages)
    settings = (("dt", args.dt), ("horizon", args.horizon),
                ("max_time", None), ("safe_distance", None),
                ("seen_ways", bool(getattr(args, "seen_ways", False))))
    plan = (("iterations", 1500), ("seed", 1))
    return [ReplayTask(k, StudyMap((str(water),)), str(KIEL / "tracks"), tr.name,
                       ShipProfile(), args.follower, settings, plan,
                       cost=replay_cost(traffic, tr))
            for k, tr in enumerate(trips)]


def _row(oc: ReplayOutcome) -> dict[str, Any]:
    """A passage's table line, printed, and its row (with the time ratio and peak RSS)."""
    r = oc.row
    ratio = (float(r["passage_s"]) / float(r["real_passage_s"])
             if r["passage_s"] != "" and r["real_passage_s"] else float("nan"))
    print(f"| {r['trip']} | {r['length_m']} | {r['collisions']} | {r['min_distance_m']} | "
          f"{_or_dash(r['min_distance_past_ends_m'])} | {r['safe_distance_m']} | "
          f"{r['real_min_distance_m']} | {_or_dash(r['real_min_distance_past_ends_m'])} | "
          f"{ratio:.2f} | "
          f"{r['lateral_offset_median_m']} / {r['lateral_offset_p95_m']} | "
          f"{oc.wall_s:.0f} | {oc.peak_rss_kb / 1024:.0f} | {r['error'][:80]} |",
          flush=True)
    return {**r, "time_ratio": ratio, "peak_rss_kb": oc.peak_rss_kb}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--passages", default="big", help="big (ships over 100 m), all, or "
                    "trip names (MMSI, MMSI#k) separated by commas")
    ap.add_argument("--dt", type=float, default=1.0)
    ap.add_argument("--horizon", type=float, default=600.0,
                    help="the encounter loop's look-ahead (s; the product's default 600)")
    ap.add_argument("--follower", default="ruckig")
    ap.add_argument("--seen-ways", action="store_true",
                    help="predict ships also along the ways ships were seen to sail")
    ap.add_argument("--workers", default="", help="also time the study on these worker "
                    "counts (e.g. 1,2)")
    ap.add_argument("--study-only", type=int, default=0, metavar="N",
                    help="run the passages only as one study on N workers (their outcomes, "
                    "no serial run to time it against)")
    ap.add_argument("--out", type=Path, default=None, help="write the rows as JSON")
    args = ap.parse_args()
    if not (KIEL / "tracks").is_dir():
        sys.exit(f"the Kiel Fjord AIS data is not at {KIEL}")
    tasks = tasks_of(args)
    print(f"# {len(tasks)} passages, dt {args.dt:g} s, horizon {args.horizon:g} s, "
          f"{args.follower}; "
          f"{platform.processor() or platform.machine()}, python {platform.python_version()}")
    print("| trip | length m | collisions | least hull m | past the ends m | safe m | "
          "real least m | real past the ends m | time / real | lateral median / p95 m | "
          "wall s | peak RSS MB | note |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    t_serial = time.perf_counter()
    outcomes: Iterable[ReplayOutcome] = (
        run_study(tasks, workers=args.study_only, fn=run_replay_task, need_bytes=1 << 30,
                  priority=lambda task: task.cost) if args.study_only
        else (run_replay_task(task) for task in tasks))
    for oc in outcomes:
        rows.append(_row(oc))
    serial = time.perf_counter() - t_serial
    if args.study_only:
        print(f"\none study on {args.study_only} workers: {serial:.0f} s")
        args.workers = ""
    else:
        print(f"\nserial, in this process: {serial:.0f} s")
    done = [r for r in rows if r["passage_s"] != ""]
    if done:
        print(f"\nmedian wall {statistics.median(r['wall_s'] for r in rows):.0f} s, max "
              f"{max(r['wall_s'] for r in rows):.0f} s; collisions "
              f"{sum(int(r['collisions'] or 0) for r in rows)}; below the safe distance "
              f"{sum(1 for r in done if r['min_distance_m'] != '' and float(r['min_distance_m']) < float(r['safe_distance_m']))}"  # noqa: E501
              f" of {len(done)} (past the ends "
              f"{sum(1 for r in done if r['min_distance_past_ends_m'] != '' and float(r['min_distance_past_ends_m']) < float(r['safe_distance_m']))}"  # noqa: E501
              f"); time ratio median "
              f"{statistics.median(r['time_ratio'] for r in done):.2f}, max "
              f"{max(r['time_ratio'] for r in done):.2f}")
    for w in [int(x) for x in args.workers.split(",") if x]:
        t0 = time.perf_counter()
        out = run_study(tasks, workers=w, fn=run_replay_task, need_bytes=1 << 30,
                        priority=lambda task: task.cost)
        wall = time.perf_counter() - t0
        same = [{k: v for k, v in o.row.items() if k != "wall_s"} for o in out] == [
            {k: v for k, v in r.items() if k not in ("wall_s", "time_ratio", "peak_rss_kb")}
            for r in rows]
        walls = ", ".join(f"{o.row['trip']} {o.wall_s:.0f}" for o in out)
        print(f"study on {w} worker{'s' if w > 1 else ''}: {wall:.0f} s ({serial / wall:.2f}x "
              f"the serial run), rows identical to the serial run: {same}; task walls (s): "
              f"{walls}", flush=True)
    if args.out is not None:
        args.out.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
