"""Coastal scale (issue 33, item 4): ``assess`` and ``plan`` on a coastal sea of the size and
detail of a 1:180,000 cell, which ../shared/data has none of: a 120 x 60 km sea, a ragged coast
(a random walk of 2 km steps), an island chain 40 km off, and 2,500 islets and rocks of
0.1-5 ha scattered near the coast. Generated from a seed, written as GeoJSON in UTM, and run by
the CLI as a user runs it (wall time and peak RSS by /usr/bin/time); with ``--baseline
CHECKOUT`` an older checkout runs the same commands alternately in the same run.

    python benchmarks/bench_coastal.py
    python benchmarks/bench_coastal.py --baseline /path/to/old/checkout --repeat 1
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import mapping

ROOT = Path(__file__).resolve().parents[1]


def coastal_sea(seed: int = 3) -> shapely.Geometry:
    """The synthetic coastal sea (local m, UTM zone 32 metres)."""
    rng = np.random.default_rng(seed)
    x = np.arange(0.0, 120_001.0, 2000.0)
    y = np.cumsum(rng.normal(0.0, 900.0, len(x)))
    y = 4000.0 + y - y.min()
    land = shapely.Polygon(np.vstack([[0, -5000], np.column_stack([x, y]), [120_000, -5000]]))
    sea = shapely.box(0, 0, 120_000, 60_000).difference(land)
    chain = [shapely.box(cx, 44_000 + rng.uniform(-2000, 2000),
                         cx + rng.uniform(2000, 6000), 46_000 + rng.uniform(-2000, 2000))
             for cx in np.arange(3000, 117_000, 9000)]
    coast_y = np.interp(np.arange(0, 120_000, 1.0), x, y)
    islets = []
    for _ in range(2500):
        cx = rng.uniform(1000, 119_000)
        cy = coast_y[int(cx)] + rng.uniform(300, 12_000)
        islets.append(shapely.Point(cx, cy).buffer(math.sqrt(rng.uniform(1e3, 5e4) / math.pi),
                                                   quad_segs=4))
    sea = sea.difference(shapely.union_all(chain + islets))
    return max(shapely.get_parts(sea), key=lambda p: p.area)


def run(cmd: list[str], env: dict[str, str]) -> tuple[float, float, int, str]:
    proc = subprocess.run(["/usr/bin/time", "-f", "%e %M", *cmd], capture_output=True,
                          text=True, env=env, cwd=tempfile.gettempdir())
    wall, rss = proc.stderr.strip().splitlines()[-1].split()
    return float(wall), int(rss) / 1024, proc.returncode, proc.stdout + proc.stderr


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", type=Path)
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    sea = coastal_sea()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "coastal.geojson"
        path.write_text(json.dumps({"type": "FeatureCollection", "crs": {
            "type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32632"}},
            "features": [{"type": "Feature", "properties": {}, "geometry": mapping(sea)}]}))
        # a 100 km passage along the coast, 1.5 km off it at both ends
        ends = []
        for x in (8000.0, 108_000.0):
            y = next(y for y in np.arange(0.0, 40_000.0, 50.0)
                     if sea.contains(shapely.Point(x, y)))
            ends.append(f"{x:.0f},{y + 1500.0:.0f}")
        start, goal = ends
        checkouts = [("this", ROOT)] + ([("baseline", args.baseline)] if args.baseline else [])
        print(f"# synthetic coastal sea: {len(shapely.get_coordinates(sea))} vertices, "
              f"{len(sea.interiors)} islands; passage {start} -> {goal}")
        results: dict[tuple[str, str], list[tuple[float, float, int]]] = {}
        for _ in range(args.repeat):
            for name, checkout in checkouts:
                env = {**os.environ, "PYTHONPATH": str(checkout)}
                for what, extra in (("assess", []), ("plan", ["--seed", "1"])):
                    cmd = [sys.executable, "-m", "garsa_ompl.app.cli", what, str(path),
                           "--start", start, "--goal", goal, *extra]
                    wall, rss, code, out = run(cmd, env)
                    results.setdefault((name, what), []).append((wall, rss, code))
                    last = [ln for ln in out.splitlines()
                            if ln.startswith(("path:", "1 ", "    1"))]
                    print(f"{name:8} {what:6} {wall:7.1f} s {rss:7.0f} MB exit {code} "
                          + (last[0][:120] if last else out.strip().splitlines()[-1][:160]),
                          flush=True)
        for key, vals in results.items():
            print(f"# {key[0]} {key[1]}: median {statistics.median(v[0] for v in vals):.1f} s, "
                  f"{statistics.median(v[1] for v in vals):.0f} MB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
