"""Exact segment-Voronoi DWC versus the paper's virtual-ship march, side by side in one run.

    python benchmarks/bench_engines.py --repeat 3

Cases: the default harbour, a 20 km meandering channel, a larger synthetic harbour (grid of
islands). Accuracy against closed form on a straight channel (DWC = w/2) and a tapering channel
(DWC = (a + k x) / sqrt(1 + k^2)) on their centre lines.
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from shapely.geometry import LineString, Polygon, box

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_network import synthetic_harbour  # noqa: E402

from garsa_ompl import Waterway, build_network, bundled_map  # noqa: E402
from garsa_ompl.io import read_geojson  # noqa: E402


def _time(ww: Waterway, method: str, repeat: int) -> tuple[float, object]:
    times, net = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        net = build_network(ww, method=method)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), net


def _centre_error(ww: Waterway, method: str, expected, xlim: tuple[float, float]) -> float:
    net = build_network(ww, method=method, tolerance=0.0)
    xy = np.concatenate([p.xy for _, _, p in net.graph.edges(data="pathway")])
    w = np.concatenate([p.width for _, _, p in net.graph.edges(data="pathway")])
    sel = (xy[:, 0] > xlim[0]) & (xy[:, 0] < xlim[1])
    return float(np.abs(w[sel] - expected(xy[sel, 0])).max())


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    meander = LineString([(x, 300 * math.sin(x / 1500)) for x in np.linspace(0, 20000, 200)])
    cases = {
        "default harbour": read_geojson(bundled_map()),
        "20 km channel (120 m)": Waterway.from_geometry(meander.buffer(60, cap_style="flat")),
        "synthetic harbour (~5k segments)": Waterway.from_geometry(synthetic_harbour(5000)),
    }
    print(f"machine: {platform.machine()}, python {platform.python_version()}, medians of "
          f"{args.repeat} runs, both engines in the same process, one after the other")
    print("| case | exact (s) | march (s) | march / exact | junctions exact / march |")
    print("|---|---:|---:|---:|---:|")
    for name, ww in cases.items():
        te, ne = _time(ww, "exact", args.repeat)
        tm, nm = _time(ww, "march", max(1, args.repeat // 3))
        print(f"| {name} | {te:.4f} | {tm:.2f} | {tm / te:.0f} | "
              f"{ne.count('junction')} / {nm.count('junction')} |", flush=True)
    w = 80.0
    straight = Waterway.from_geometry(box(0, 0, 3000, w))
    a, k = 20.0, 0.04
    taper = Waterway.from_geometry(Polygon([(0, -a), (3000, -(a + 3000 * k)),
                                            (3000, a + 3000 * k), (0, a)]))
    print("\n| closed form | exact max error (m) | march max error (m) |")
    print("|---|---:|---:|")
    for name, ww, f, lim in (
            ("straight channel, w = 80 m", straight, lambda x: np.full_like(x, w / 2),
             (100, 2900)),
            ("tapering channel", taper, lambda x: (a + k * x) / math.sqrt(1 + k * k),
             (300, 2600))):
        print(f"| {name} | {_centre_error(ww, 'exact', f, lim):.2e} | "
              f"{_centre_error(ww, 'march', f, lim):.2e} |")


if __name__ == "__main__":
    main()
