"""Where the replay's own ship came closest to another ship, drawn beside the real ship's
track and the sure search's passage that kept the safe distance with the traffic known
(``bench_oracle.py --sure --out``): one picture per passage, round that moment.

    python benchmarks/oracle_pictures.py benchmarks/results/oracle_sure_session20.json \
        --trips 245546000,266343000,277291000 --out-dir benchmarks/results
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import shapely

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))

from bench_replay import tasks_of  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from garsa_ompl.encounter.verdict import hulls  # noqa: E402
from garsa_ompl.fleet.replay import _network, run_replay_task  # noqa: E402

#: Half the side of the picture (m) round the closest moment, and the time (s) either side
#: of it the other ship's track is drawn.
HALF_M = 1500.0
WINDOW_S = 600.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("oracle", type=Path, help="bench_oracle.py's JSON (the sure search)")
    ap.add_argument("--trips", default="245546000,266343000,277291000")
    ap.add_argument("--out-dir", type=Path, default=Path("."))
    args = ap.parse_args()
    rows = {r["trip"]: r for r in json.loads(args.oracle.read_text())}
    for trip in args.trips.split(","):
        ns = argparse.Namespace(passages=trip, dt=1.0, horizon=600.0, follower="ruckig")
        task = tasks_of(ns)[0]
        out = run_replay_task(task)
        rp = out.replay
        if rp is None:
            print(f"{trip}: {out.error}")
            continue
        res, rec = rp.result, rp.result.record
        t = np.asarray(rec.t)
        own = np.asarray(rec.own)
        oh = hulls(own[:, 0], own[:, 1], own[:, 2], rp.ship.length, rp.ship.beam)
        worst, who, at = np.inf, None, 0
        for tg in res.targets:
            st = [tg.state(float(x)) for x in t]
            on = np.array([s is not None for s in st])
            if not on.any():
                continue
            a = np.array([(s.x, s.y, s.heading) for s in st if s is not None])
            d = np.full(len(t), np.inf)
            d[on] = shapely.distance(oh[on], hulls(a[:, 0], a[:, 1], a[:, 2], tg.length,
                                                   tg.beam))
            k = int(np.argmin(d))
            if d[k] < worst:
                worst, who, at = float(d[k]), tg, k
        assert who is not None
        t0 = float(t[at])
        cx, cy = own[at, 0], own[at, 1]
        fig = Figure(figsize=(7.5, 7.5), dpi=110)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(1, 1, 1)
        water = _network(task.map).waterway.water
        box = shapely.box(cx - HALF_M, cy - HALF_M, cx + HALF_M, cy + HALF_M)
        for part in getattr(water.intersection(box), "geoms", [water.intersection(box)]):
            if part.geom_type == "Polygon":
                ax.fill(*part.exterior.xy, color="#dcebf7", lw=0)
                for ring in part.interiors:
                    ax.fill(*ring.xy, color="white", lw=0)
        # whole tracks (clipped by the picture), each one's position at the closest moment
        # marked: the three ships are at different places at the same time
        real = rp.trip.track(rp.depart)
        ax.plot(real.xy[:, 0], real.xy[:, 1], color="#7a7a7a", lw=1.5,
                label=f"the real {trip}")
        ax.plot(own[:, 0], own[:, 1], color="#1f5fa8", lw=2.0,
                label=f"own ship in the replay (least {worst:.0f} m)")
        rx, ry = np.interp(t0, real.t, real.xy[:, 0]), np.interp(t0, real.t, real.xy[:, 1])
        ax.plot([rx], [ry], "o", color="#7a7a7a", ms=5)
        row = rows.get(trip)
        if row and row.get("path"):
            p = np.asarray(row["path"])
            ax.plot(p[:, 1], p[:, 2], color="#2e8b57", lw=1.5, ls="--",
                    label=f"the sure search's passage (least {row['sailed_least_m']:.0f} m)")
            px, py = np.interp(t0, p[:, 0], p[:, 1]), np.interp(t0, p[:, 0], p[:, 2])
            ax.plot([px], [py], "o", color="#2e8b57", ms=5)
        sel = np.abs(t - t0) <= WINDOW_S
        ot = [who.state(float(x)) for x in t[sel]]
        oxy = np.array([(s.x, s.y) for s in ot if s is not None])
        if len(oxy):
            ax.plot(oxy[:, 0], oxy[:, 1], color="#c0392b", lw=1.2,
                    label=f"{who.name} ({who.length:.0f} m), {WINDOW_S:.0f} s each side")
        ax.fill(*shapely.get_coordinates(oh[at]).T, color="#1f5fa8")
        there = who.state(t0)
        if there is not None:
            th = hulls(np.array([there.x]), np.array([there.y]), np.array([there.heading]),
                       who.length, who.beam)[0]
            ax.fill(*shapely.get_coordinates(th).T, color="#c0392b")
        ax.set_xlim(cx - HALF_M, cx + HALF_M)
        ax.set_ylim(cy - HALF_M, cy + HALF_M)
        ax.set_aspect("equal")
        ax.set_title(f"{trip}: own ship closest at {t0:.0f} s after departure (hulls "
                     "filled; dots: the real ship and the sure passage then)", fontsize=9)
        ticks = np.arange(-HALF_M, HALF_M + 1.0, 500.0)
        ax.set_xticks(cx + ticks, [f"{v / 1000:+.1f}" for v in ticks])
        ax.set_yticks(cy + ticks, [f"{v / 1000:+.1f}" for v in ticks])
        ax.set_xlabel("km east", fontsize=8)
        ax.set_ylabel("km north", fontsize=8)
        ax.legend(loc="lower left", fontsize=8)
        ax.tick_params(labelsize=7)
        target = args.out_dir / f"oracle_{trip}.png"
        fig.savefig(target)
        print(f"{trip}: {target} (closest {worst:.1f} m to {who.name} at {t0:.0f} s)")


if __name__ == "__main__":
    main()
