"""OMPL's own Benchmark on the harbour, with the GARSA corridor, validity and DWC objective,
turned into a Planner Arena database by OMPL's ompl_benchmark_statistics tool.

    python benchmarks/ompl_benchmark.py --runs 5 --time 1.0

Writes benchmarks/results/ompl_benchmark.log and .db (open the .db in Planner Arena). AORRTC is
left out: it crashes the process intermittently in OMPL 2.0.1 (garsa's plan() isolates it in a
child process, which Benchmark cannot do).
"""

from __future__ import annotations

import argparse
import gc
import shutil
import sqlite3
import subprocess
from pathlib import Path

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import tools as ot
from ompl import util as ou

from garsa_ompl import assess, build_network, bundled_map
from garsa_ompl.base import (
    ClearanceMotionValidator,
    CorridorValidityChecker,
    DynamicWidthObjective,
    bounded,
)
from garsa_ompl.field.corridor import CORRIDOR_CAP_XI, CorridorDiscs
from garsa_ompl.field.width_field import WidthField
from garsa_ompl.geometric import BestCosts, GarsaPlanner
from garsa_ompl.io import read_geojson
from garsa_ompl.ship import DEFAULT_XI_M, ShipProfile

OUT = Path(__file__).resolve().parent / "results"


def run(runs: int, seconds: float) -> Path:
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    ww = read_geojson(bundled_map())
    net = build_network(ww)
    s, g = (tuple(p) for p in ww.to_local(np.array([ww.default_start, ww.default_goal])))
    ship = ShipProfile()
    route = next(r for r in assess(net, s, g).routes if r.min_dwc >= ship.min_clearance)
    res = 3.0
    discs = CorridorDiscs.of_route(route.xy, route.width, ship.beam / 2,
                                   CORRIDOR_CAP_XI * DEFAULT_XI_M, res,
                                   clearance=ww.clearance(route.xy[:, 0], route.xy[:, 1]))
    field = WidthField.from_network(net, res=res, corridor=discs)
    space = bounded(ob.RealVectorStateSpace(2), field)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    checker = CorridorValidityChecker(si, field, ship.min_clearance)
    ss.setStateValidityChecker(checker)
    validator = ClearanceMotionValidator(si, checker)
    si.setMotionValidator(validator)
    st, gl = space.allocState(), space.allocState()
    st[0], st[1], gl[0], gl[1] = *s, *g
    ss.setStartAndGoalStates(st, gl, 1e-6)
    objective = DynamicWidthObjective(si, field)
    ss.setOptimizationObjective(objective)
    ss.setup()
    # one word: OMPL's log parser keeps only the last word of an experiment name
    bench = ot.Benchmark(ss, "garsa_harbour_dwc_objective_in_the_spi_best_corridor")
    planners = [GarsaPlanner(si, net, ship), og.RRTstar(si), og.InformedRRTstar(si),
                og.SORRTstar(si), og.BITstar(si)]
    for p in planners:
        bench.addPlanner(p)
    costs = BestCosts()  # GARSA's runs get a best cost, as RRT*'s have
    bench.setPostRunEvent(costs)
    req = ot.Request()
    req.maxTime = seconds
    req.runCount = runs
    req.displayProgress = False
    req.saveConsoleOutput = False  # else an ompl_vm_*.console file lands in the cwd
    bench.benchmark(req)
    costs.apply(bench)
    OUT.mkdir(parents=True, exist_ok=True)
    log = OUT / "ompl_benchmark.log"
    bench.saveResultsToFile(str(log))
    del bench, planners, ss, si, checker, validator, objective, st, gl, space
    gc.collect()
    return log


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--time", type=float, default=1.0)
    args = ap.parse_args()
    log = run(args.runs, args.time)
    db = log.with_suffix(".db")
    tool = shutil.which("ompl_benchmark_statistics")
    if tool is None:
        raise SystemExit("ompl_benchmark_statistics not found (it comes with the ompl wheel)")
    subprocess.run([tool, str(log), "-d", str(db)], check=True)
    con = sqlite3.connect(db)
    rows = con.execute("SELECT plannerConfigs.name, COUNT(*), AVG(runs.solved), "
                       "AVG(runs.time), AVG(runs.best_cost) FROM runs JOIN plannerConfigs ON "
                       "runs.plannerid = plannerConfigs.id GROUP BY plannerConfigs.name"
                       ).fetchall()
    print("| planner | runs | solved | mean time (s) | mean best cost |")
    print("|---|---:|---:|---:|---:|")
    for name, n, solved, t, cost in rows:
        best = "-" if cost is None else f"{cost:.1f}"
        print(f"| {name} | {n} | {solved:.2f} | {t:.2f} | {best} |")
    print(f"database: {db}")


if __name__ == "__main__":
    main()
