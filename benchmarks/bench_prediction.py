"""How well the encounter loop foresees real ships (issue 36): every passage of the Kiel
afternoon, every minute a ship is under way, her predictions for the next ten minutes
against where she really went. The loop keeps clear of every prediction of a ship, so what
matters is the best of them: the error (m) of the nearest prediction at 1, 2, 5 and 10 min,
for the predictor's own tracks (course, pathways, turning) and with the ways ships were seen
to sail added (:mod:`garsa_ompl.encounter.seen`, only fixes logged before the moment), and,
as the control that any added track lowers the best error, as many straight tracks fanned
at +-20, +-40 deg off her heading instead (``best_with_fan``): the seen ways carry
information only where they beat the fan.
Open loop, deterministic, a few seconds: it judges a prediction without the replay's
sensitivity to every choice (``bench_sensitivity.py``).

    python benchmarks/bench_prediction.py --out benchmarks/results/prediction.json
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT.parent))

from garsa_ompl.encounter.prediction import Predictor  # noqa: E402
from garsa_ompl.encounter.seen import SeenWays  # noqa: E402
from garsa_ompl.encounter.targets import TargetState  # noqa: E402
from garsa_ompl.io import read_map  # noqa: E402
from garsa_ompl.io.ais import read_ais  # noqa: E402
from garsa_ompl.network.graph import build_network  # noqa: E402

KIEL = ROOT.parent.parent / "shared" / "data" / "ais_kiel_fjord"
#: Look-aheads (s) at which the errors are read, and the seconds between two samples.
AHEAD_S = (60.0, 120.0, 300.0, 600.0)
EVERY_S = 60.0
#: The control's courses (deg off the heading), as many as the sample has seen ways.
FAN_DEG = (20.0, -20.0, 40.0, -40.0)


def _straight(state: TargetState, tau: np.ndarray, off_deg: float) -> np.ndarray:
    """Positions (m) at ``tau`` s on a straight course ``off_deg`` off ``state``'s heading."""
    h = state.heading + math.radians(off_deg)
    return state.xy + np.outer(state.speed * tau, [math.cos(h), math.sin(h)])


def errors(small_m: float = 25.0) -> dict[str, dict[str, list[float]]]:
    """Per class of ship (under / at least ``small_m`` m long, and all) and per predictor:
    the median and 90th percentile error (m) at each of ``AHEAD_S``, the samples and the
    seen ways per sample."""
    water = read_map([str(KIEL / "kiel_fjord_water.geojson")])
    traffic = read_ais(KIEL / "tracks", water)
    predictor = Predictor(build_network(water))
    seen = SeenWays([tr.fixes for tr in traffic.trips])  # unix seconds: one clock for all
    horizon = max(AHEAD_S)
    rows: dict[str, list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]]] = {
        "small": [], "large": []}
    for trip in traffic.passages():
        f = trip.fixes
        for t in np.arange(float(f.t[0]) + EVERY_S, float(f.t[-1]) - horizon, EVERY_S):
            state = f.state(float(t))
            if state is None or state.speed < 1.0:
                continue
            preds = predictor.predict_all(float(t), state, horizon, trip.beam)
            times = preds[0].t
            at = np.searchsorted(times, times[0] + np.array(AHEAD_S) - 1e-6)
            truth = np.column_stack([np.interp(times[at], f.t, f.xy[:, 0]),
                                     np.interp(times[at], f.t, f.xy[:, 1])])
            own = np.array([np.hypot(*(p.xy[at] - truth).T) for p in preds])
            ways = seen.ways(trip.name, float(t), state, times, [p.xy for p in preds])
            more = np.array([np.hypot(*(w[at] - truth).T) for w in ways]).reshape(-1, len(at))
            fan = np.array([np.hypot(*(_straight(state, times[at] - times[0], off) - truth).T)
                            for off in FAN_DEG[:len(ways)]]).reshape(-1, len(at))
            rows["small" if trip.length < small_m else "large"].append(
                (own[0], own.min(axis=0), np.vstack([own, more]).min(axis=0),
                 np.vstack([own, fan]).min(axis=0), len(ways)))
    rows["all"] = rows["small"] + rows["large"]
    out: dict[str, dict[str, list[float]]] = {}
    for cls, rs in rows.items():
        entry: dict[str, list[float]] = {"samples": [float(len(rs))],
                                         "seen_ways_per_sample": [
                                             round(float(np.mean([r[4] for r in rs])), 2)]}
        for k, name in enumerate(("most_likely", "best_own", "best_with_seen",
                                  "best_with_fan")):
            a = np.array([r[k] for r in rs])
            entry[f"{name}_median_m"] = np.median(a, axis=0).round(1).tolist()
            entry[f"{name}_p90_m"] = np.percentile(a, 90, axis=0).round(1).tolist()
        out[cls] = entry
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None, help="write the table as JSON")
    args = ap.parse_args()
    if not KIEL.is_dir():
        sys.exit(f"bench_prediction: the Kiel data is not at {KIEL}")
    table = errors()
    print("error (m) of the nearest prediction at " + ", ".join(f"{a:g}" for a in AHEAD_S)
          + " s ahead: median / p90")
    for cls, e in table.items():
        print(f"{cls}: {int(e['samples'][0])} samples, "
              f"{e['seen_ways_per_sample'][0]} seen ways a sample")
        for name in ("most_likely", "best_own", "best_with_seen", "best_with_fan"):
            med, p90 = e[f"{name}_median_m"], e[f"{name}_p90_m"]
            print(f"  {name:15s} " + "  ".join(f"{m:6.0f} / {p:6.0f}"
                                              for m, p in zip(med, p90, strict=True)))
    if args.out is not None:
        args.out.write_text(json.dumps(table, indent=1))


if __name__ == "__main__":
    main()
