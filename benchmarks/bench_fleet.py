"""Fleet study at port scale: Tacoma (NOAA US5WA22M), 8 ship classes x 10 places, serial
against an embedded Dask LocalCluster of 2 workers, side by side in one run.

    python benchmarks/bench_fleet.py            # 2 rounds, serial and 2 workers alternating
    python benchmarks/bench_fleet.py --rounds 3 --workers 2

The places are the chart's named sea areas and anchorage (SEAARE, ACHARE) of the port: each
one's representative point, moved 30 m inside the water of the shallowest class where it lies
outside it (a waterway's name sits on its quays); the classes span a 2 m launch to a 12 m
tanker. Prints wall times (median of the rounds), the speed-up, each task's time and pairs,
and the peak RSS of each worker process; writes benchmarks/results/bench_fleet.json.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import shapely
from shapely.ops import nearest_points

from garsa_ompl.fleet import StudyMap, make_tasks, run_study
from garsa_ompl.io import read_map
from garsa_ompl.io.fleet import read_fleet, read_places
from garsa_ompl.io.s57 import read_class
from garsa_ompl.ship import ShipProfile

ROOT = Path(__file__).resolve().parents[1]
CELL = (ROOT.parent / "shared" / "data" / "noaa_us5wa22m_tacoma" / "ENC_ROOT" / "US5WA22M"
        / "US5WA22M.000")
FLEET = """name,draft,beam,air_draft,length,margin
launch,2,6,8,15,2
workboat,3,10,12,30,3
tug,4,12,18,35,4
ferry,4.5,20,25,110,5
coaster,6,16,28,90,5
feeder,8,25,35,150,6
bulker,10,32,40,190,8
tanker,12,44,45,250,10
"""


def tacoma_places(n: int = 10) -> dict[str, tuple[float, float]]:
    """``n`` named places of the port (lon/lat), in the water of a 2 m draft."""
    ww = read_map(CELL, ship=ShipProfile(draft=2.0))
    inner = ww.water.buffer(-30.0)
    out: dict[str, tuple[float, float]] = {}
    for cls in ("ACHARE", "SEAARE"):
        layer = read_class(CELL, cls)
        for geom, name in zip(layer.geometries, layer.column("OBJNAM"), strict=True):
            if geom is None or not isinstance(name, str) or name in out:
                continue
            p = geom.representative_point()
            xy = ww.to_local(np.array([[p.x, p.y]]))[0]
            q = shapely.Point(xy)
            if not inner.covers(q):
                q = nearest_points(inner, q)[0]
            if q.distance(shapely.Point(xy)) > 2000:  # named far outside the port's water
                continue
            lon, lat = ww.to_map(np.array([[q.x, q.y]]))[0]
            out[name] = (float(lon), float(lat))
            if len(out) == n:
                return out
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    if not CELL.exists():
        raise SystemExit(f"{CELL} is not present (see ../shared/data/README.md)")
    with tempfile.TemporaryDirectory() as tmp:
        fleet = Path(tmp) / "fleet.csv"
        fleet.write_text(FLEET)
        places_doc = {"type": "FeatureCollection", "features": [
            {"type": "Feature", "properties": {"name": k},
             "geometry": {"type": "Point", "coordinates": list(v)}}
            for k, v in tacoma_places().items()]}
        places_file = Path(tmp) / "places.geojson"
        places_file.write_text(json.dumps(places_doc))
        classes, places = read_fleet(fleet), read_places(places_file)
    tasks = make_tasks(StudyMap((str(CELL),)), classes, places)
    n_pairs = len(places) * (len(places) - 1) // 2
    print(f"Tacoma: {len(classes)} classes x {len(places)} places = {len(classes) * n_pairs} "
          f"rows, {len(tasks)} tasks; {platform.machine()}, Python {platform.python_version()}")
    walls: dict[str, list[float]] = {"serial": [], f"{args.workers} workers": []}
    last: dict[str, list] = {}
    tables = []
    for r in range(args.rounds):
        order = [1, args.workers] if r % 2 == 0 else [args.workers, 1]
        for w in order:
            t0 = time.perf_counter()
            res = run_study(tasks, workers=w)
            dt = time.perf_counter() - t0
            key = "serial" if w == 1 else f"{args.workers} workers"
            walls[key].append(dt)
            last[key] = res
            tables.append([row for x in res for row in x.rows])
            print(f"round {r + 1}: {key}: {dt:.2f} s", flush=True)
    same = all(t == tables[0] for t in tables)
    med = {k: statistics.median(v) for k, v in walls.items()}
    speed = med["serial"] / med[f"{args.workers} workers"]
    print(f"median wall: serial {med['serial']:.2f} s, {args.workers} workers "
          f"{med[f'{args.workers} workers']:.2f} s: {speed:.2f}x; tables identical: {same}")
    per_worker: dict[str, int] = {}
    for x in last[f"{args.workers} workers"]:
        per_worker[x.worker] = max(per_worker.get(x.worker, 0), x.peak_rss_kb)
    for x in last["serial"]:
        made = sum(row["reachable"] for row in x.rows)
        print(f"  task {x.ship}: {x.seconds:.2f} s serial, {len(x.rows)} pairs ({made} made), "
              f"{x.seconds / len(x.rows):.3f} s a pair")
    for w, kb in per_worker.items():
        print(f"  worker {w}: peak RSS {kb / 1024:.0f} MB")
    rows_bytes = len(json.dumps(tables[0]))
    print(f"  result size: {rows_bytes / 1e3:.0f} kB of rows with routes "
          f"({rows_bytes / len(tables[0]):.0f} B a row)")
    out = ROOT / "benchmarks" / "results" / "bench_fleet.json"
    out.write_text(json.dumps({
        "walls_s": walls, "median_s": med, "speedup": speed, "identical": same,
        "tasks": [{"ship": x.ship, "seconds": x.seconds, "pairs": len(x.rows)}
                  for x in last["serial"]],
        "worker_peak_rss_kb": per_worker, "row_bytes": rows_bytes / len(tables[0]),
        "places": [p.name for p in places]}, indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
