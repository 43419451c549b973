"""The whole pipeline stage by stage, for the three passages a user runs first: the bundled
harbour, Tacoma (bay -> Blair Waterway) and Kachemak (Homer -> Seldovia), each as a user runs
it (`garsa-ompl plan ... --trajectory T --json J --verbose`, a fresh process), its wall time
and peak RSS from `/usr/bin/time`, and every stage's time from the CLI's own `timings` line:
read, network, routes (assess), field, setup, solve, simplify, taut, evaluate, trajectory,
export, and "start-up" (the rest of the wall: the interpreter, imports, the kernels' load).

    python benchmarks/bench_pipeline.py --repeat 3
    python benchmarks/bench_pipeline.py --repeat 3 --only harbour,tacoma

Chart passages are skipped (and say so) where ../shared/data does not hold the cells.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"

#: name, chart folder (None: the bundled harbour), options
CASES = [
    ("harbour", None, ["--time", "2", "--seed", "1"]),
    ("tacoma", DATA / "noaa_us5wa22m_tacoma",
     ["--draft", "8", "--start", "-122.45066,47.2879", "--goal", "-122.37887,47.25658",
      "--time", "2", "--seed", "1"]),
    ("kachemak", DATA / "noaa_alaska_kachemak_bay",
     ["--draft", "4", "--start", "-151.413568,59.604770", "--goal", "-151.72,59.44", "--time", "5",
      "--seed", "1"]),
]
TIMINGS = re.compile(r"^timings \(s\): (.*?)(;|$)", re.M)


def run_once(name: str, chart: Path | None, options: list[str]) -> dict[str, float]:
    """One run of the case in a fresh process: stage seconds, wall (s) and peak RSS (MB)."""
    exe = shutil.which("garsa-ompl") or sys.executable
    cmd = ([exe] if exe != sys.executable else [exe, "-m", "garsa_ompl.app.cli"]) + ["plan"]
    with tempfile.TemporaryDirectory() as tmp:
        cmd += ([str(chart)] if chart is not None else []) + options + [
            "--trajectory", os.path.join(tmp, "t.csv"), "--json", os.path.join(tmp, "p.json"),
            "--verbose"]
        out = subprocess.run(["/usr/bin/time", "-f", "TIME %e %M", *cmd], capture_output=True,
                             text=True)
    if out.returncode != 0:
        raise SystemExit(f"{name}: {' '.join(cmd)} failed:\n{out.stderr[-2000:]}")
    m = TIMINGS.search(out.stdout)
    if m is None:
        raise SystemExit(f"{name}: no timings line in the output:\n{out.stdout[-2000:]}")
    row = {k: float(v) for k, v in (part.rsplit(" ", 1) for part in m.group(1).split(", "))}
    wall, rss = re.findall(r"TIME ([0-9.]+) ([0-9]+)", out.stderr)[-1]
    row["wall"] = float(wall)
    row["rss_mb"] = float(rss) / 1024.0
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", help="comma-separated case names")
    args = ap.parse_args()
    only = set(args.only.split(",")) if args.only else None
    results: dict[str, dict[str, float]] = {}
    for name, path, options in CASES:
        if only and name not in only:
            continue
        chart = path
        if path is not None and not any(path.rglob("*.000")):
            print(f"{name}: skipped ({path} is not here)")
            continue
        runs = []
        for _ in range(args.repeat):  # cases in turn, so all see the same machine load
            runs.append(run_once(name, chart, options))
        keys = list(dict.fromkeys(k for r in runs for k in r))
        results[name] = {k: statistics.median(r.get(k, 0.0) for r in runs) for k in keys}
        print(name, {k: round(v, 2) for k, v in results[name].items()}, flush=True)
    if not results:
        return
    stages = list(dict.fromkeys(k for r in results.values() for k in r
                                if k not in ("wall", "rss_mb")))
    print(f"\nmachine: {platform.machine()}, python {platform.python_version()}, medians of "
          f"{args.repeat} runs")
    print("| stage | " + " | ".join(f"{n} s | share" for n in results) + " |")
    print("|---|" + "---:|---:|" * len(results))
    for st in [*stages, "start-up"]:
        cells = []
        for r in results.values():
            v = (r["wall"] - sum(r.get(s, 0.0) for s in stages)) if st == "start-up" \
                else r.get(st, 0.0)
            cells.append(f"{v:.2f} | {100.0 * v / r['wall']:.0f} %")
        print(f"| {st} | " + " | ".join(cells) + " |")
    print("| **wall** | " + " | ".join(f"**{r['wall']:.2f}** | 100 %" for r in results.values())
          + " |")
    print("| peak RSS | " + " | ".join(f"{r['rss_mb']:.0f} MB | " for r in results.values())
          + " |")


if __name__ == "__main__":
    main()
