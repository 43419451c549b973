"""Reading real NOAA charts and building their network (skips cells that are not present).

    python benchmarks/bench_charts.py --repeat 3
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from pathlib import Path

import shapely

from garsa_ompl import build_network
from garsa_ompl.io.s57 import read_enc

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
CELLS = [("Chesapeake US4MD81M", DATA / "noaa_us4md81m_chesapeake" / "US4MD81M.000", 3.0),
         ("Tacoma US5WA22M", DATA / "noaa_us5wa22m_tacoma" / "ENC_ROOT", 8.0),
         ("Boston US5BOSBE", DATA / "noaa_us5bosbe_boston_weymouth", 6.0)]
#: Air draft (m) of the overhead-structure timing (issue 15): read with and without it.
AIR_DRAFT_M = 10.0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, python {platform.python_version()}, medians of "
          f"{args.repeat}; draft as given, UKC 1 m, hazard buffer 20 m")
    print("| chart | draft (m) | read (s) | read with air draft (s) | overheads (blocking) | "
          "network (s) | boundary vertices | navigable km2 | junctions |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, path, draft in CELLS:
        if not path.exists():
            print(f"| {name} | - | skipped: {path} not present | | | | | | |")
            continue
        reads, airs, builds = [], [], []
        for _ in range(args.repeat):  # side by side, alternating
            t0 = time.perf_counter()
            ww = read_enc(path, draft=draft)
            reads.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            tall = read_enc(path, draft=draft, air_draft=AIR_DRAFT_M)
            airs.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            net = build_network(ww)
            builds.append(time.perf_counter() - t0)
        blocking = sum(o.blocks for o in tall.overheads)
        verts = len(shapely.get_coordinates(ww.water))
        print(f"| {name} | {draft:g} | {statistics.median(reads):.2f} | "
              f"{statistics.median(airs):.2f} | {len(tall.overheads)} ({blocking}) | "
              f"{statistics.median(builds):.2f} | {verts} | {ww.water.area / 1e6:.1f} | "
              f"{net.count('junction')} |")


if __name__ == "__main__":
    main()
