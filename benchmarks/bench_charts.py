"""Every chart set in ../shared/data: read time, what the chart rules cut and repaired, the
network, and `assess` on a passage of each (wall time and peak RSS of the command as a user
runs it). Sets that are not present are listed as skipped.

    python benchmarks/bench_charts.py --repeat 3
    python benchmarks/bench_charts.py --repeat 5 --baseline OLD_CHECKOUT --only tacoma,kachemak

With ``--baseline``, the chart read of an older checkout (its ``garsa_ompl`` on PYTHONPATH)
is timed in alternating child processes beside this one's, and the ratio of the medians is
printed: the read-time target of issue 23 (within 1.3x of before) is measured so.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
ROOT = Path(__file__).resolve().parents[1]

#: name, folder, draft (m), passage (lon,lat -> lon,lat), extra assess options
CHARTS = [
    ("tacoma", "noaa_us5wa22m_tacoma", 8.0, "-122.45066,47.2879", "-122.37887,47.25658", []),
    ("chesapeake", "noaa_us4md81m_chesapeake", 3.0, "-76.42998,38.69888", "-76.33821,38.82381",
     []),
    ("kachemak", "noaa_alaska_kachemak_bay", 4.0, "-151.414,59.605", "-151.72,59.44", []),
    ("boston", "noaa_us5bosbe_boston_weymouth", 3.0, "-70.918170,42.298672",
     "-70.931403,42.271331", []),
    ("skidaway", "noaa_us5ga1ki_skidaway_icw", 3.0, "-81.001275,31.951228",
     "-81.010194,32.010956", []),
    ("erie", "noaa_us_erie_canal_mohawk", 2.0, "-73.96001,42.81714", "-73.90446,42.84928",
     ["--max-routes", "50"]),
    ("erie, through a lock", "noaa_us_erie_canal_mohawk", 2.0, "-74.045064,42.880541",
     "-74.037374,42.876430", ["--through-locks"]),
    ("lauwersmeer (Inland ENC)", "ienc_nl_lauwersmeer", 4.0, "6.17383,53.38989",
     "6.21040,53.35908", []),
]

READ = ("import sys, time\nsys.path.insert(0, sys.argv[1])\n"
        "try:\n    from garsa_ompl.io.s57 import read_enc\n"
        "except ImportError:\n    from garsa_ompl.charts import read_enc\n"
        "t = time.perf_counter(); read_enc(sys.argv[2], draft=float(sys.argv[3]))\n"
        "print(time.perf_counter() - t)\n")


def _read_seconds(checkout: Path, path: Path, draft: float) -> float:
    out = subprocess.run([sys.executable, "-c", READ, str(checkout), str(path), str(draft)],
                         capture_output=True, text=True, check=True, cwd="/tmp")
    return float(out.stdout.strip())


def _assess(path: Path, draft: float, start: str, goal: str,
            extra: list[str]) -> tuple[float, int, str]:
    """Wall time (s) and peak RSS (KB) of `garsa-ompl assess` as a user runs it, and its
    last line (the refusal, or the best route's limit)."""
    cmd = ["/usr/bin/time", "-f", "%e %M", sys.executable, "-m", "garsa_ompl.app.cli",
           "assess", str(path), "--draft", str(draft), f"--start={start}", f"--goal={goal}",
           *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd="/tmp",
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    wall, rss = proc.stderr.strip().splitlines()[-1].split()
    lines = [ln for ln in (proc.stdout + proc.stderr).splitlines()
             if "narrowest" in ln or "error" in ln]
    return float(wall), int(rss), (lines[0] if lines else "")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--baseline", type=Path, help="an older checkout to time side by side")
    ap.add_argument("--only", help="comma-separated chart names (prefixes)")
    args = ap.parse_args()
    sys.path.insert(0, str(ROOT))
    from garsa_ompl import build_network
    from garsa_ompl.io.s57 import read_enc

    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, python "
          f"{platform.python_version()}; medians of {args.repeat}; UKC 1 m, buffers: hazard "
          "20 m, structure 3 m, buoy 5 m")
    print("| chart | draft (m) | read (s) | cut (obstacles, hazards, structures) | "
          "polygons repaired | navigable km2 | network (s) | assess wall (s) | peak RSS (MB) "
          "| the best route's limit, or the refusal |")
    print("|---|---:|---:|---|---:|---:|---:|---:|---:|---|")
    ratios = []
    for name, folder, draft, start, goal, extra in CHARTS:
        if args.only and not any(name.startswith(o) for o in args.only.split(",")):
            continue
        path = DATA / folder
        if not path.exists():
            print(f"| {name} | - | skipped: {path} not present | | | | | | | |")
            continue
        reads, builds = [], []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            ww = read_enc(path, draft=draft, through_locks="--through-locks" in extra)
            reads.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            build_network(ww)
            builds.append(time.perf_counter() - t0)
        chart = ww.chart
        assert chart is not None
        cut = sum(chart.cut.values())
        kinds = ", ".join(f"{n} {k}" for k, n in chart.cut.most_common(4))
        wall, rss, last = _assess(path, draft, start, goal, extra)
        last = re.sub(r"\s+", " ", last.replace("|", "/"))[:160]
        print(f"| {name} | {draft:g} | {statistics.median(reads):.2f} | {cut}: {kinds} | "
              f"{chart.repaired} | {ww.water.area / 1e6:.1f} | "
              f"{statistics.median(builds):.2f} | {wall:.2f} | {rss / 1024:.0f} | {last} |")
        if args.baseline is not None and "through" not in name:
            old, new = [], []
            for _ in range(args.repeat):  # alternating child processes
                old.append(_read_seconds(args.baseline, path, draft))
                new.append(_read_seconds(ROOT, path, draft))
            ratios.append((name, statistics.median(old), statistics.median(new)))
    for name, old, new in ratios:
        print(f"read side by side, {name}: baseline median {old:.2f} s, this {new:.2f} s, "
              f"ratio {new / old:.2f}")


if __name__ == "__main__":
    main()
