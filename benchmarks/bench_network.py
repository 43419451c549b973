"""Network build time and peak memory against boundary size, beside the bare Voronoi.

Each case runs in a fresh subprocess (so peak RSS is its own) and times, side by side in that
process: (a) the bare Boost.Polygon segment Voronoi (adding the segments and ``Construct``),
(b) the whole ``build_network`` (simplification, Voronoi, extraction, filtering, pruning,
sampling at ds, graph). Reports medians over ``--repeat`` runs.

    python benchmarks/bench_network.py                 # 1e3 ... 1e5 segments + Chesapeake
    python benchmarks/bench_network.py --sizes 1e3,1e4,1e5,1e6 --repeat 3
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

CHESAPEAKE = (Path(__file__).resolve().parents[2] / "shared" / "data" /
              "noaa_us4md81m_chesapeake" / "US4MD81M.000")


def synthetic_harbour(n_segments: int):
    """A square lake with a grid of jittered islands: about ``n_segments`` boundary segments."""
    import numpy as np
    import shapely
    from shapely.geometry import Polygon, box

    per_island = 40
    k = max(1, int(math.sqrt(n_segments / per_island)))
    spacing = 200.0
    rng = np.random.default_rng(0)
    holes = []
    t = np.linspace(0, 2 * math.pi, per_island, endpoint=False)
    for i in range(k):
        for j in range(k):
            r = 60 + 15 * np.sin(3 * t + rng.uniform(0, 6)) + rng.uniform(-2, 2, per_island)
            cx, cy = (i + 0.5) * spacing, (j + 0.5) * spacing
            holes.append(np.c_[cx + r * np.cos(t), cy + r * np.sin(t)])
    size = k * spacing
    outer = np.asarray(shapely.segmentize(box(0, 0, size, size), 10.0).exterior.coords)
    water = Polygon(outer, holes)
    assert water.is_valid
    return water


def _run_case(case: str, repeat: int) -> dict:
    import numpy as np
    import pyvoronoi

    from garsa_ompl import Waterway, build_network
    from garsa_ompl.water.waterway import boundary_features

    if case == "chesapeake":
        from garsa_ompl.io.s57 import read_enc

        ww = read_enc(CHESAPEAKE, draft=3.0, ukc=0.0, hazard_buffer=0.0, structure_buffer=0.0)
    else:
        ww = Waterway.from_geometry(synthetic_harbour(int(float(case))))
    segs = boundary_features(ww.simplified()).segments
    origin = segs.reshape(-1, 2).min(axis=0)
    ints = np.rint((segs - origin) / 1e-4).astype(np.int64).tolist()
    bare, full = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        pv = pyvoronoi.Pyvoronoi(1)
        for s in ints:
            pv.AddSegment(s)
        pv.Construct()
        bare.append(time.perf_counter() - t0)
        del pv
        t0 = time.perf_counter()
        net = build_network(ww)
        full.append(time.perf_counter() - t0)
    rss_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {"case": case, "segments": len(ints), "voronoi_s": statistics.median(bare),
            "build_s": statistics.median(full), "ratio": statistics.median(full) /
            statistics.median(bare), "peak_rss_mib": rss_kib / 1024,
            "junctions": net.count("junction"), "pathways": net.graph.number_of_edges()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1e3,1e4,1e5")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--case", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.case:
        print(json.dumps(_run_case(args.case, args.repeat)))
        return
    cases = args.sizes.split(",") + (["chesapeake"] if CHESAPEAKE.is_file() else [])
    rows = []
    for case in cases:
        reps = args.repeat if float(case if case != "chesapeake" else 1) < 5e5 else 1
        out = subprocess.run([sys.executable, __file__, "--case", case, "--repeat", str(reps)],
                             capture_output=True, text=True, check=True)
        rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
        print(rows[-1], flush=True)
    print(f"\nmachine: {platform.processor() or platform.machine()}, python "
          f"{platform.python_version()}, medians of {args.repeat} runs (1 above 5e5 segments)")
    print("| case | segments | bare Voronoi (s) | whole build (s) | build / Voronoi | "
          "peak RSS (MiB) | junctions |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['case']} | {r['segments']} | {r['voronoi_s']:.3f} | {r['build_s']:.3f} | "
              f"{r['ratio']:.2f} | {r['peak_rss_mib']:.0f} | {r['junctions']} |")
    syn = [r for r in rows if r["case"] != "chesapeake"]
    if len(syn) >= 2:
        a, b = syn[0], syn[-1]
        ratio_n = b["segments"] / a["segments"]
        k = math.log(b["build_s"] / a["build_s"]) / math.log(ratio_n)
        nlogn = math.log(ratio_n * math.log(b["segments"]) / math.log(a["segments"]))
        print(f"\ngrowth exponent of the whole build, {a['segments']} -> {b['segments']} "
              f"segments: {k:.2f} (n log n over that range: {nlogn / math.log(ratio_n):.2f})")


if __name__ == "__main__":
    main()
