"""One large Kiel passage replayed (as in ``bench_replay.py``), its row and an md5 of every
pose of own ship: two versions of the code give the same track where the md5s agree.

    python benchmarks/replay_one.py 266343000 --dt 1
    python benchmarks/replay_one.py 266343000 --tree /tmp/old   # another checkout's code

(``git worktree add /tmp/old REV`` makes one; the data is looked for beside it, in
``../shared``, so link that there; run both at once, one per core, to compare their walls
side by side.)
"""

from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trip")
    ap.add_argument("--dt", type=float, default=1.0)
    ap.add_argument("--horizon", type=float, default=600.0)
    ap.add_argument("--seen-ways", action="store_true",
                    help="predict ships also along the ways ships were seen to sail")
    ap.add_argument("--follower", default="ruckig")
    ap.add_argument("--tree", type=Path, default=Path(__file__).resolve().parents[1],
                    help="the checkout whose garsa_ompl and benchmarks run")
    args = ap.parse_args()
    tree = args.tree.resolve()
    sys.path[:0] = [str(tree / "benchmarks"), str(tree)]
    import numpy as np
    from bench_replay import tasks_of

    from garsa_ompl.fleet.replay import run_replay_task

    ns = argparse.Namespace(passages=args.trip, dt=args.dt, horizon=args.horizon,
                            follower=args.follower, seen_ways=args.seen_ways)
    out = run_replay_task(tasks_of(ns)[0])
    row = out.row
    print({k: row[k] for k in ("trip", "collisions", "min_distance_m",
                               "min_distance_past_ends_m", "passage_s", "real_passage_s",
                               "wall_s", "error")})
    if out.replay is not None:
        own = np.array(out.replay.result.record.own)
        print("md5 of own ship's poses", hashlib.md5(np.round(own, 3).tobytes()).hexdigest())


if __name__ == "__main__":
    main()
