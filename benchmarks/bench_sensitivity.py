"""How far the replay's outcome moves when only the simulation's step or the encounter loop's
look-ahead changes (issue 36): every large Kiel passage, as in ``bench_replay.py``, under
each (dt, horizon) pair; one study on N workers a pair. A planner whose least distance to
the traffic swings by a factor between neighbouring settings is not judged by one run: a
change to the choice is a gain only where it holds across the pairs.

    python benchmarks/bench_sensitivity.py                         # 5 pairs, 2 workers
    python benchmarks/bench_sensitivity.py --pairs 1:600,2:600 --out s.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))

from bench_replay import KIEL, tasks_of  # noqa: E402

from garsa_ompl.fleet.replay import run_replay_task  # noqa: E402
from garsa_ompl.fleet.study import run_study  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", default="1:600,2:600,0.5:600,1:540,1:660",
                    help="dt:horizon pairs (s) separated by commas")
    ap.add_argument("--passages", default="big")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seen-ways", action="store_true",
                    help="predict ships also along the ways ships were seen to sail")
    ap.add_argument("--follower", default="ruckig", help="ruckig (default) or timed")
    ap.add_argument("--out", type=Path, default=None, help="write every row as JSON")
    args = ap.parse_args()
    if not (KIEL / "tracks").is_dir():
        sys.exit(f"the Kiel Fjord AIS data is not at {KIEL}")
    pairs = [(float(dt), float(h)) for dt, h in (p.split(":") for p in args.pairs.split(","))]
    table: dict[str, dict[str, dict]] = {}
    for dt, horizon in pairs:
        ns = argparse.Namespace(passages=args.passages, dt=dt, horizon=horizon,
                                follower=args.follower, seen_ways=args.seen_ways)
        t0 = time.perf_counter()
        out = run_study(tasks_of(ns), workers=args.workers, fn=run_replay_task,
                        need_bytes=1 << 30, priority=lambda task: task.cost)
        key = f"dt {dt:g} s, horizon {horizon:g} s"
        table[key] = {o.row["trip"]: o.row for o in out}
        print(f"# {key}: {time.perf_counter() - t0:.0f} s on {args.workers} workers",
              flush=True)
    trips = list(next(iter(table.values())))
    print("\nleast hull distance past the ends (m; * a collision, ! under the safe "
          "distance)\n")
    print("| trip | real | " + " | ".join(table) + " | least | median |")
    print("|---|---:|" + "---:|" * (len(table) + 2))
    for trip in trips:
        cells, values = [], []
        for rows in table.values():
            r = rows[trip]
            if r["min_distance_past_ends_m"] == "":
                cells.append(r["error"] or "-")
                continue
            d = float(r["min_distance_past_ends_m"])
            values.append(d)
            mark = "*" if int(r["collisions"] or 0) else (
                "!" if d < float(r["safe_distance_m"]) else "")
            cells.append(f"{d:.1f}{mark}")
        real = next(iter(table.values()))[trip]["real_min_distance_past_ends_m"]
        print(f"| {trip} | {real} | " + " | ".join(cells) + " | "
              + (f"{min(values):.1f} | {statistics.median(values):.1f} |" if values
                 else "- | - |"))
    for key, rows in table.items():
        done = [r for r in rows.values() if r["passage_s"] != ""]
        under = sum(1 for r in done if float(r["min_distance_past_ends_m"])
                    < float(r["safe_distance_m"]))
        ratio = max((float(r["passage_s"]) / float(r["real_passage_s"]) for r in done),
                    default=float("nan"))
        # collisions over every run, also one that stalled or reached the time cap
        print(f"\n{key}: collisions {sum(int(r['collisions'] or 0) for r in rows.values())}, "
              f"under the safe distance past the ends {under} of {len(done)}, time / real "
              f"max {ratio:.2f}", end="")
    print()
    if args.out is not None:
        args.out.write_text(json.dumps(table, indent=1))


if __name__ == "__main__":
    main()
