"""Encounters in real charted channels (issue 35): head-on, overtaking and crossing on Tacoma's
waterways, Kachemak Bay and the Kiel Fjord, for GARSA + ruckig, DWA and VO side by side, and
the synthetic narrows where two cannot pass and the meeting must be timed.

Own ship (100 x 16 m, 10 kn, the chart's draft) follows its plan between two places on each
map; the targets are scripted from that plan, as a pilot would meet them: the head-on ship
sails the same passage the other way on its own starboard side, the overtaken one sails ahead
at 4 kn, the crossing one crosses the passage's middle at right angles (where the water is
wide enough to cross) timed to meet own ship there. Each run is judged by the same
evaluator: collisions, least hull distance, verdicts, the DWC where the ships met, time lost.

    python benchmarks/bench_channels.py                      # every map, every follower
    python benchmarks/bench_channels.py --only kiel --followers ruckig
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import resource
import sys
import time
from pathlib import Path

import numpy as np
import shapely

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from garsa_ompl import ShipProfile, Target, Waterway, build_network  # noqa: E402
from garsa_ompl.encounter import KN, EncounterSettings, encounter, planned_path  # noqa: E402
from garsa_ompl.geometric.request import PlanRequest  # noqa: E402
from garsa_ompl.io import read_map  # noqa: E402
from garsa_ompl.polyline import arc_length  # noqa: E402

#: name, map files, draft (m), own start and goal (lon, lat)
MAPS = [
    ("kiel", [DATA / "ais_kiel_fjord" / "kiel_fjord_water.geojson"], None,
     (10.16, 54.35), (10.20, 54.42)),
    ("tacoma", [DATA / "noaa_us5wa22m_tacoma"], 8.0, (-122.45066, 47.2879),
     (-122.37887, 47.25658)),
    ("kachemak", [DATA / "noaa_alaska_kachemak_bay"], 4.0, (-151.413568, 59.604770),
     (-151.72, 59.44)),
]
FOLLOWERS = ("ruckig", "dwa", "vo")
SPEED = 10 * KN


def _normal(xy: np.ndarray) -> np.ndarray:
    d = np.gradient(xy, axis=0)
    n = np.hypot(*d.T)
    n[n == 0] = 1.0
    return np.column_stack([d[:, 1] / n, -d[:, 0] / n])  # to starboard of the direction


def _along(xy: np.ndarray, s0: float, s1: float) -> np.ndarray:
    s = arc_length(xy)
    keep = (s > s0) & (s < s1)
    ends = [np.array([np.interp(v, s, xy[:, 0]), np.interp(v, s, xy[:, 1])]) for v in (s0, s1)]
    return np.vstack([ends[0], xy[keep], ends[1]])


def scenarios(ww: Waterway, path: np.ndarray) -> dict[str, list[Target]]:
    """The scripted targets of one map, from own ship's planned path (m)."""
    s = arc_length(path)
    total = float(s[-1])
    out: dict[str, list[Target]] = {}
    # head-on: the passage the other way, 20 m (or a third of the room) to its starboard
    back = path[::-1][::10]
    shift = np.minimum(20.0, ww.clearance(back[:, 0], back[:, 1]) / 3.0)
    route = back + _normal(back) * shift[:, None]
    head = math.atan2(*(route[1] - route[0])[::-1])
    out["head-on"] = [Target("Meeting", tuple(route[0]), head, 8 * KN, 100, 16,
                             route=route[1:])]
    # overtaking: a slower ship ahead on the same passage
    ahead = _along(path, min(1500.0, 0.2 * total), total)[::10]
    head = math.atan2(*(ahead[1] - ahead[0])[::-1])
    out["overtaking"] = [Target("Slow", tuple(ahead[0]), head, 4 * KN, 100, 16,
                                route=ahead[1:])]
    # crossing from starboard at the middle, where the water is wide enough to cross
    k = int(np.searchsorted(s, 0.5 * total))
    mid, n = path[k], _normal(path)[k]
    reach = 1500.0
    a, b = mid + n * reach, mid - n * reach
    line = shapely.LineString([a, b])
    if ww.water.covers(line.buffer(30.0)):
        t_meet = s[k] / SPEED
        run = reach / (8 * KN)
        out["crossing"] = [Target("Crosser", tuple(a), math.atan2(*(b - a)[::-1]), 8 * KN, 100,
                                  16, start_s=max(0.0, t_meet - run))]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", default=[m[0] for m in MAPS])
    ap.add_argument("--followers", nargs="*", default=list(FOLLOWERS))
    ap.add_argument("--safe-distance", type=float, default=300.0)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    rows = []
    for name, files, draft, start_ll, goal_ll in MAPS:
        if name not in args.only:
            continue
        if not all(Path(f).exists() for f in files):
            print(f"{name}: data not present at {files[0]}: skipped")
            continue
        t0 = time.perf_counter()
        ship = ShipProfile(beam=16, length=100, v_max=SPEED, **(
            {"draft": draft} if draft else {}))
        ww = read_map([str(f) for f in files], ship=ship)
        net = build_network(ww)
        start, goal = (tuple(map(float, p)) for p in ww.to_local(np.array([start_ll, goal_ll])))
        path = planned_path(net, PlanRequest(start=start, goal=goal, ship=ship,
                                             iterations=1500, seed=1))
        alone = float(arc_length(path)[-1])
        print(f"{name}: network and plan {time.perf_counter() - t0:.1f} s, passage "
              f"{alone / 1000:.1f} km", flush=True)
        for scen, targets in scenarios(ww, path).items():
            for fol in args.followers:
                t1 = time.perf_counter()
                e = encounter(net, start, goal, targets, ship, fol, path=path,
                              settings=EncounterSettings(safe_distance=args.safe_distance))
                wall = time.perf_counter() - t1
                enc = e.encounters[0]
                row = {"map": name, "scenario": scen, "follower": fol, "arrived": e.arrived,
                       "collisions": len(e.collisions),
                       "min_distance_m": round(e.min_distance_m, 1),
                       "situation": enc.situation, "passing_side": enc.passing_side,
                       "meeting_dwc_m": round(enc.meeting_dwc_m, 1), "verdict": enc.verdict,
                       "time_lost_s": None if e.arrival_s is None else
                       round(e.arrival_s - alone / SPEED, 1),
                       "cycle_p95_ms": e.cycle_ms["p95"], "wall_s": round(wall, 1)}
                rows.append(row)
                print(f"  {scen:10s} {fol:6s} arrived={e.arrived!s:5s} coll={row['collisions']}"
                      f" min={row['min_distance_m']:7.1f} m {enc.situation:18s} "
                      f"{enc.passing_side:9s} DWC {row['meeting_dwc_m']:6.1f} m "
                      f"lost {row['time_lost_s']} s p95 {row['cycle_p95_ms']} ms "
                      f"wall {wall:.1f} s: {enc.verdict}", flush=True)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak RSS {peak:.0f} MB")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps({"machine": platform.platform(), "rows": rows,
                                        "peak_rss_mb": peak}, indent=1))


if __name__ == "__main__":
    main()
