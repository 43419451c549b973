"""Network build time and peak memory against boundary size, beside the bare Voronoi.

Each case runs in a fresh subprocess (so peak RSS is its own) and times, side by side in that
process: (a) the bare Boost.Polygon segment Voronoi (adding the segments and ``Construct``),
(b) the whole ``build_network`` (simplification, Voronoi, extraction, filtering, pruning,
sampling at ds, graph). Reports medians over ``--repeat`` runs.

    python benchmarks/bench_network.py                 # 1e3 ... 1e5 segments + Chesapeake
    python benchmarks/bench_network.py --sizes 1e3,1e4,1e5,1e6 --repeat 3
    python benchmarks/bench_network.py --stages          # and what each stage costs

``--stages`` times every stage of the build (the functions the build calls, wrapped with a
clock) in the runs after the side-by-side ones, and prints each stage's cost per segment.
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


#: the build's stages, in the order data flows: (name, module, attribute); a stage's time
#: excludes the stages timed inside it
STAGES = (
    ("simplify", "garsa_ompl.water.waterway", "Waterway.simplification"),
    ("grid boundary", "garsa_ompl.width.medial_axis", "_grid_boundary"),
    ("voronoi", "garsa_ompl.width.medial_axis", "_construct"),
    ("read diagram", "garsa_ompl.width.medial_axis", "_read_diagram"),
    ("primary edges", "garsa_ompl.width.medial_axis", "_primary_edges"),
    ("in water", "garsa_ompl.width.medial_axis", "_in_water"),
    ("edge geometry", "garsa_ompl.width.medial_axis", "_edge_geometry"),
    ("axis", "garsa_ompl.network.graph", "medial_axis"),
    ("prune", "garsa_ompl.network.graph", "prune"),
    ("sample", "garsa_ompl.width.medial_axis", "MedialAxis.sample"),
    ("graph", "garsa_ompl.network.graph", "_pathway_graph"),
    ("whole build", "garsa_ompl.network.graph", "build_network"),
)


def _stage_times(ww, repeat: int) -> dict[str, float]:
    """Median seconds of every stage over ``repeat`` builds (self time: nested stages
    subtracted), by wrapping each stage's function with a clock."""
    import functools
    import importlib

    from garsa_ompl.network import graph

    runs: list[dict[str, float]] = []
    own: dict[str, float] = {}
    stack: list[float] = []

    def clocked(name, fn):
        @functools.wraps(fn)
        def run(*a, **k):
            stack.append(0.0)
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                dt = time.perf_counter() - t0
                inner = stack.pop()
                own[name] = own.get(name, 0.0) + dt - inner
                if stack:
                    stack[-1] += dt
        return run

    undo = []
    for name, mod, attr in STAGES:
        owner = importlib.import_module(mod)
        if "." in attr:
            cls, attr = attr.split(".")
            owner = getattr(owner, cls)
        fn = getattr(owner, attr, None)
        if fn is None:  # an older build without this stage: its time is in its caller's
            continue
        undo.append((owner, attr, fn))
        setattr(owner, attr, clocked(name, fn))
    try:
        for _ in range(repeat):
            own.clear()
            graph.build_network(ww)
            runs.append(dict(own))
    finally:
        for owner, attr, fn in undo:
            setattr(owner, attr, fn)
    return {name: statistics.median(r[name] for r in runs) for name, _, _ in STAGES
            if name in runs[0]}


def _run_case(case: str, repeat: int, stages: bool = False) -> dict:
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
    row = {"case": case, "segments": len(ints), "voronoi_s": statistics.median(bare),
           "build_s": statistics.median(full), "ratio": statistics.median(full) /
           statistics.median(bare), "peak_rss_mib": rss_kib / 1024,
           "junctions": net.count("junction"), "pathways": net.graph.number_of_edges()}
    if stages:
        row["stages_s"] = _stage_times(ww, repeat)
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1e3,1e4,1e5")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--stages", action="store_true",
                    help="also time every stage of the build (us per segment)")
    ap.add_argument("--case", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.case:
        print(json.dumps(_run_case(args.case, args.repeat, args.stages)))
        return
    cases = args.sizes.split(",") + (["chesapeake"] if CHESAPEAKE.is_file() else [])
    rows = []
    for case in cases:
        reps = args.repeat if float(case if case != "chesapeake" else 1) < 5e5 else 1
        out = subprocess.run([sys.executable, __file__, "--case", case, "--repeat", str(reps)]
                             + (["--stages"] if args.stages else []),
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
    if args.stages:
        print("\nstage costs, us per segment (self time, medians of the runs after those above)")
        print("| stage | " + " | ".join(r["case"] for r in rows) + " |")
        print("|---|" + "---:|" * len(rows))
        for name, _, _ in STAGES:
            print(f"| {name} | " + " | ".join(
                f"{1e6 * r['stages_s'][name] / r['segments']:.2f}" if name in r["stages_s"]
                else "-" for r in rows) + " |")
    syn = [r for r in rows if r["case"] != "chesapeake"]
    if len(syn) >= 2:
        a, b = syn[0], syn[-1]
        ratio_n = b["segments"] / a["segments"]
        k = math.log(b["build_s"] / a["build_s"]) / math.log(ratio_n)
        nlogn = math.log(ratio_n * math.log(b["segments"]) / math.log(a["segments"]))
        kv = math.log(b["voronoi_s"] / a["voronoi_s"]) / math.log(ratio_n)
        print(f"\ngrowth exponent, {a['segments']} -> {b['segments']} segments: whole build "
              f"{k:.2f}, bare Voronoi {kv:.2f} (n log n over that range: "
              f"{nlogn / math.log(ratio_n):.2f})")


if __name__ == "__main__":
    main()
