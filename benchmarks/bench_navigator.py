"""Would a pilot sail it? Every planned path against the shortest passage through water deep
enough for the ship (issue 33), on every chart set in ../shared/data.

For each set, the passages are the development ones (those of bench_charts.py) and a held-out
set nobody tuned to: seeded random pairs of points in the set's deep-enough water, at least
2 x the ship's need from the shore, 5-50 km apart where the chart is that large (else at
least half its extent). Each passage is planned by the CLI as a user runs it (``plan --json``,
wall time and peak RSS by /usr/bin/time), then measured here: path length against the
shortest passage keeping the ship's own clearance need (``baselines.shortest``), the largest
turn between consecutive legs more than 100 m from either end, and whether the path keeps
the need from the (deep-enough, obstacle-cut) water everywhere.

    python benchmarks/bench_navigator.py                    # every set, 3 held-out passages
    python benchmarks/bench_navigator.py --only kachemak --held-out 5 --out results/x.json
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import shapely

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from garsa_ompl import ShipProfile, build_network  # noqa: E402
from garsa_ompl.baselines.grid_astar import Window  # noqa: E402
from garsa_ompl.baselines.shortest import shortest_passage  # noqa: E402
from garsa_ompl.io import read_map  # noqa: E402
from garsa_ompl.polyline import arc_length, densify  # noqa: E402

#: name, folder, draft (m), development passages (lon,lat pairs), extra options
SETS = [
    ("tacoma", "noaa_us5wa22m_tacoma", 8.0,
     [("-122.45066,47.2879", "-122.37887,47.25658")], []),
    ("chesapeake", "noaa_us4md81m_chesapeake", 3.0,
     [("-76.42998,38.69888", "-76.33821,38.82381")], []),
    ("kachemak", "noaa_alaska_kachemak_bay", 4.0, [("-151.413568,59.604770", "-151.72,59.44")],
     []),
    ("boston", "noaa_us5bosbe_boston_weymouth", 3.0,
     [("-70.918170,42.298672", "-70.931403,42.271331")], []),
    ("skidaway", "noaa_us5ga1ki_skidaway_icw", 3.0,
     [("-81.001275,31.951228", "-81.010194,32.010956")], []),
    ("erie", "noaa_us_erie_canal_mohawk", 2.0, [("-73.96001,42.81714", "-73.90446,42.84928")],
     []),
    ("lauwersmeer", "ienc_nl_lauwersmeer", 4.0, [("6.17383,53.38989", "6.21040,53.35908")],
     []),
]
#: Turns measured this far (m) from either end and beyond.
END_SKIP_M = 100.0


def held_out(ww, net, need: float, n: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """``n`` seeded random pairs of points (local m) in the same water, each with clearance
    at least 2 x ``need``, 5-50 km apart (or at least half the chart's extent)."""
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = ww.water.bounds
    extent = math.hypot(x1 - x0, y1 - y0)
    lo, hi = min(5000.0, 0.5 * extent), 50_000.0
    pts = []
    while len(pts) < 4000:
        xy = rng.uniform([x0, y0], [x1, y1], (20_000, 2))
        ok = shapely.contains_xy(ww.water, xy[:, 0], xy[:, 1])
        xy = xy[ok]
        if len(xy) == 0:
            continue
        c = ww.clearance(xy[:, 0], xy[:, 1])
        pts.extend(xy[c >= 2 * need].tolist())
    pts = np.asarray(pts)
    out = []
    tries = 0
    while len(out) < n and tries < 20_000:
        tries += 1
        a, b = pts[rng.integers(len(pts))], pts[rng.integers(len(pts))]
        d = math.dist(a, b)
        if not (lo <= d <= hi):
            continue
        if ww.part_index(tuple(a)) != ww.part_index(tuple(b)):
            continue
        out.append((a, b))
    return out


def max_turn(xy: np.ndarray, skip: float = END_SKIP_M) -> float:
    """The largest turn (deg) between consecutive legs of ``xy`` whose vertex lies more than
    ``skip`` m along the path from either end (collinear vertices dropped first)."""
    line = shapely.simplify(shapely.LineString(xy), 0.5)
    p = shapely.get_coordinates(line)
    if len(p) < 3:
        return 0.0
    s = arc_length(p)
    d = np.diff(p, axis=0)
    h = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs((np.diff(h) + np.pi) % (2 * np.pi) - np.pi)
    inner = (s[1:-1] > skip) & (s[1:-1] < s[-1] - skip)
    return float(np.degrees(turn[inner]).max()) if inner.any() else 0.0


def run_plan(cell: Path, draft: float, start: str, goal: str, extra: list[str]) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "p.json"
        cmd = ["/usr/bin/time", "-f", "%e %M", sys.executable, "-m", "garsa_ompl.app.cli",
               "plan", str(cell), "--draft", str(draft), "--start", start, "--goal", goal,
               "--seed", "1", "--json", str(out), *extra]
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp)
        tail = proc.stderr.strip().splitlines()[-1].split()
        wall, rss = float(tail[0]), int(tail[1])
        rec = {"wall_s": wall, "rss_mb": rss / 1024, "code": proc.returncode}
        if proc.returncode == 0:
            rec["doc"] = json.loads(out.read_text())
        else:
            rec["error"] = " ".join(proc.stderr.strip().splitlines()[:-1])[-400:]
        return rec


def measure(name: str, folder: str, draft: float, dev, extra, n_held: int, seed: int) -> list:
    cell = DATA / folder
    ship = ShipProfile(draft=draft)
    need = ship.min_clearance
    ww = read_map([cell], ship=ship)
    net = build_network(ww)
    passages = [("dev", ww.to_local(np.array([[float(v) for v in s.split(",")],
                                              [float(v) for v in g.split(",")]])))
                for s, g in dev]
    passages += [("held-out", np.array([a, b])) for a, b in held_out(ww, net, need, n_held,
                                                                      seed)]
    rows = []
    for kind, ends in passages:
        s_map, g_map = ww.to_map(ends)
        fmt = "{:.6f},{:.6f}" if ww.epsg in ("EPSG:4326",) or abs(s_map[0]) < 360 else \
            "{:.2f},{:.2f}"
        start, goal = fmt.format(*s_map), fmt.format(*g_map)
        rec = run_plan(cell, draft, start, goal, extra)
        row = {"set": name, "kind": kind, "start": start, "goal": goal,
               "straight_m": float(np.linalg.norm(ends[1] - ends[0])), **{
                   k: v for k, v in rec.items() if k != "doc"}}
        if "doc" in rec:
            path = np.asarray(ww.to_local(np.asarray(rec["doc"]["path"]["geometry"])))
            route = np.asarray(ww.to_local(np.asarray(rec["doc"]["route"]["geometry"])))
            window = Window.of_passage(tuple(ends[0]), tuple(ends[1]), [route, path])
            t0 = time.perf_counter()
            best = shortest_passage(ww, tuple(ends[0]), tuple(ends[1]), need, window,
                                    guides=[route])
            dense, _ = densify(path, 1.0)
            clear = ww.clearance(dense[:, 0], dense[:, 1])
            row.update({
                "path_m": float(arc_length(path)[-1]),
                "route_m": float(arc_length(route)[-1]),
                "shortest_m": best.length_m, "shortest_cell_m": best.cell_m,
                "ratio": float(arc_length(path)[-1]) / best.length_m,
                "max_turn_deg": max_turn(path),
                "min_clearance_m": float(clear.min()), "need_m": need,
                "clean": bool(clear.min() >= need - 1e-6),
                "oracle_s": time.perf_counter() - t0})
        rows.append(row)
        print(json.dumps({k: (round(v, 3) if isinstance(v, float) else v)
                          for k, v in row.items()}), flush=True)
    return rows


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", help="comma-separated set names")
    ap.add_argument("--held-out", type=int, default=3)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    only = set(args.only.split(",")) if args.only else None
    rows = []
    print(f"# {platform.node()} {platform.processor() or platform.machine()}, "
          f"python {platform.python_version()}", flush=True)
    for name, folder, draft, dev, extra in SETS:
        if only and name not in only:
            continue
        if not (DATA / folder).exists():
            print(f"# {name}: not present, skipped")
            continue
        rows += measure(name, folder, draft, dev, extra, args.held_out, args.seed)
    if args.out:
        args.out.write_text(json.dumps(rows, indent=1))
    ok = [r for r in rows if "ratio" in r]
    if ok:
        print(f"# {len(ok)} planned of {len(rows)}; ratio median "
              f"{np.median([r['ratio'] for r in ok]):.3f}, max {max(r['ratio'] for r in ok):.3f};"
              f" turns > 150 deg: {sum(r['max_turn_deg'] > 150 for r in ok)}; unclean: "
              f"{sum(not r['clean'] for r in ok)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
