"""OMPL plugin throughput: callbacks per second through OMPL, RRT* tree size in a fixed time
with DynamicWidthObjective against OMPL's C++ path-length objective, and plan() wall time.

    python benchmarks/bench_ompl.py --seconds 2 --repeat 3
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import time

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from garsa_ompl import assess, build_network, bundled_map
from garsa_ompl.base import (
    ClearanceMotionValidator,
    DynamicWidthObjective,
    WidthValidityChecker,
    bounded,
    kernels,
)
from garsa_ompl.field.width_field import WidthField
from garsa_ompl.geometric import plan
from garsa_ompl.io import read_geojson
from garsa_ompl.ship import ShipProfile


class CountingChecker(WidthValidityChecker):
    n = 0

    def isValid(self, state):  # noqa: N802
        CountingChecker.n += 1
        return super().isValid(state)


class CountingValidator(ClearanceMotionValidator):
    n = 0

    def checkMotion(self, s1, s2, *a):  # noqa: N802
        CountingValidator.n += 1
        return super().checkMotion(s1, s2, *a)


class CountingObjective(DynamicWidthObjective):
    n = 0

    def motionCost(self, s1, s2):  # noqa: N802
        CountingObjective.n += 1
        return super().motionCost(s1, s2)


class PythonLength(ob.OptimizationObjective):
    """The floor of any Python objective: the straight length, nothing else (one crossing
    from C++ into Python per call, two state reads, one ob.Cost)."""

    def __init__(self, si):
        super().__init__(si)

    def stateCost(self, s):  # noqa: N802
        return ob.Cost(0.0)

    def motionCost(self, s1, s2):  # noqa: N802
        return ob.Cost(math.hypot(s2[0] - s1[0], s2[1] - s1[1]))

    def motionCostHeuristic(self, s1, s2):  # noqa: N802
        return ob.Cost(math.hypot(s2[0] - s1[0], s2[1] - s1[1]))


def rrt_star(net, field, start, goal, seconds: float, objective: str,
             counting: bool = False) -> dict:
    """One RRT* run on the whole map. With ``counting`` the callbacks go through counting
    subclasses (slower: each call gets one more Python frame), for the rates only."""
    ship = ShipProfile()
    space = bounded(ob.RealVectorStateSpace(2), field)
    si = ob.SpaceInformation(space)
    checker = (CountingChecker if counting else WidthValidityChecker)(
        si, field, ship.min_clearance)
    si.setStateValidityChecker(checker)
    validator = (CountingValidator if counting else ClearanceMotionValidator)(si, checker)
    si.setMotionValidator(validator)
    si.setup()
    pdef = ob.ProblemDefinition(si)
    s, g = space.allocState(), space.allocState()
    s[0], s[1], g[0], g[1] = *start, *goal
    pdef.setStartAndGoalStates(s, g, 1e-6)
    if objective == "dwc":
        obj = (CountingObjective if counting else DynamicWidthObjective)(si, field)
    elif objective == "pylength":
        obj = PythonLength(si)
    else:
        obj = ob.PathLengthOptimizationObjective(si)
    pdef.setOptimizationObjective(obj)
    planner = og.RRTstar(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    CountingChecker.n = CountingValidator.n = CountingObjective.n = 0
    t0 = time.perf_counter()
    planner.solve(ob.timedPlannerTerminationCondition(seconds))
    dt = time.perf_counter() - t0
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    out = {"vertices": data.numVertices(), "validity_per_s": CountingChecker.n / dt,
           "motions_per_s": CountingValidator.n / dt,
           "objective_per_s": (CountingObjective.n / dt) if objective == "dwc"
           else float("nan")}
    del planner, pdef, obj, validator, checker, si, space, data, s, g
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    ww = read_geojson(bundled_map())
    net = build_network(ww)
    s, g = (tuple(p) for p in ww.to_local(np.array([ww.default_start, ww.default_goal])))
    field = WidthField.from_network(net)
    kinds = ("length", "pylength", "dwc")
    rows = {k: [] for k in kinds}
    counted = {k: [] for k in kinds}
    for _ in range(args.repeat):  # alternate so all see the same machine load
        for kind in kinds:
            rows[kind].append(rrt_star(net, field, s, g, args.seconds, kind))
            counted[kind].append(rrt_star(net, field, s, g, args.seconds, kind, True))
    print(f"machine: {platform.machine()}, python {platform.python_version()}, "
          f"numba kernels: {kernels.COMPILED}; RRT* for {args.seconds:g} s on the harbour "
          f"(whole map, field res {field.res:.1f} m), medians of {args.repeat} alternating runs")
    print("| objective | RRT* vertices | per run | motion checks/s | objective calls/s |")
    print("|---|---:|---|---:|---:|")
    for kind, label in (("length", "PathLength (C++)"),
                        ("pylength", "Python objective returning the length (floor)"),
                        ("dwc", "DynamicWidthObjective")):
        verts = [x["vertices"] for x in rows[kind]]
        c = counted[kind]
        rate = {k: statistics.median(x[k] for x in c) for k in c[0]}
        print(f"| {label} | {statistics.median(verts):.0f} | {', '.join(map(str, verts))} | "
              f"{rate['motions_per_s']:.0f} | {rate['objective_per_s']:.0f} |")
    ratios = [a["vertices"] / b["vertices"] for a, b in zip(rows["length"], rows["dwc"],
                                                             strict=True)]
    ratio = statistics.median(x["vertices"] for x in rows["length"]) / statistics.median(
        x["vertices"] for x in rows["dwc"])
    floor = statistics.median(x["vertices"] for x in rows["length"]) / statistics.median(
        x["vertices"] for x in rows["pylength"])
    print(f"\nvertex ratio length / Python length (floor): {floor:.2f}x")
    print(f"\nvertex ratio length / DWC: {ratio:.2f}x (ratio of medians; per alternating "
          f"pair: {', '.join(f'{r:.2f}' for r in ratios)}). Rates from separate runs "
          "through counting subclasses.")
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        b = build_network(ww)
        assess(b, s, g)
        plan(b, s, g, time_limit=1.0)
        times.append(time.perf_counter() - t0)
    t_assess = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        assess(build_network(ww), s, g)
        t_assess.append(time.perf_counter() - t0)
    print(f"build + assess on the harbour: median {statistics.median(t_assess):.3f} s; "
          f"build + assess + plan (RRT*, 1 s budget): median {statistics.median(times):.2f} s")


if __name__ == "__main__":
    main()
