"""OMPL plugin throughput: callbacks per second through OMPL, RRT* tree size in a fixed time
with DynamicWidthObjective against OMPL's C++ path-length objective, and plan() wall time;
with ``--curves``, the same for Dubins motions (a curved motion's check and cost per call
beside a straight one's, Dubins RRT* trees, and plans with headings over ten seeds).

    python benchmarks/bench_ompl.py --seconds 2 --repeat 3
    python benchmarks/bench_ompl.py --curves --seconds 2 --repeat 3
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import time

import numpy as np

# measure the kernels a user's runs have after the first one: on a fresh clone the first run
# builds the ahead-of-time module in the background (on the other core) and uses the JIT
os.environ.setdefault("GARSA_OMPL_AOT_WAIT", "1")

from ompl import base as ob  # noqa: E402
from ompl import geometric as og
from ompl import util as ou

from garsa_ompl import assess, build_network, bundled_map
from garsa_ompl.base import (
    ClearanceMotionValidator,
    DynamicWidthObjective,
    WidthValidityChecker,
    bounded,
)
from garsa_ompl.field import kernels
from garsa_ompl.field.width_field import WidthField
from garsa_ompl.geometric import plan
from garsa_ompl.geometric.setup import PlanningSetup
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


def per_call(field, pairs_xy, yaws, rho_km: float, repeat: int) -> dict:
    """Median microseconds per check and per cost call through the OMPL objects (states in
    km, as plan() has them) for the same motions straight (RealVector) and as Dubins
    curves."""
    ship = ShipProfile()
    out = {}
    for kind in ("straight", "dubins"):
        space = (ob.RealVectorStateSpace(2) if kind == "straight"
                 else ob.DubinsStateSpace(rho_km))
        bounded(space, field, 1000.0)
        setup = PlanningSetup(space, field, ship.min_clearance, unit=1000.0)
        si, checker, validator = setup.si, setup.checker, setup.validator
        obj = DynamicWidthObjective(si, field, unit=1000.0)
        states = []
        for (x1, y1, x2, y2), (h1, h2) in zip(pairs_xy / 1000.0, yaws, strict=True):
            a, b = space.allocState(), space.allocState()
            if kind == "straight":
                a[0], a[1], b[0], b[1] = x1, y1, x2, y2
            else:
                a.setXY(x1, y1), a.setYaw(h1), b.setXY(x2, y2), b.setYaw(h2)
            states.append((a, b))
        check, cost = validator.checkMotion, obj.motionCost
        times = {"check": [], "cost": []}
        for _ in range(repeat):
            t0 = time.perf_counter()
            for a, b in states:
                check(a, b)
            times["check"].append((time.perf_counter() - t0) / len(states) * 1e6)
            t0 = time.perf_counter()
            for a, b in states:
                cost(a, b)
            times["cost"].append((time.perf_counter() - t0) / len(states) * 1e6)
        out[kind] = {k: statistics.median(v) for k, v in times.items()}
        del states, obj, validator, checker, si, space
    return out


def dubins_tree(field, start, goal, headings, rho_km: float, seconds: float,
                setup: str, seed: int, k_nearest: bool = True) -> int:
    """RRT* vertices in ``seconds`` on a Dubins space over the field (km): ``project``
    (this package's validator and objective), ``user`` (what an OMPL user would write:
    OMPL's C++ path length and its DiscreteMotionValidator calling the project's checker
    per state) or ``floor`` (validity and cost that cost nothing: OMPL's own RRT* work)."""
    ship = ShipProfile()
    space = bounded(ob.DubinsStateSpace(rho_km), field, 1000.0)
    si = ob.SpaceInformation(space)
    if setup == "floor":
        checker = None
        si.setStateValidityChecker(lambda s: True)
        validator = _Free(si)
        si.setMotionValidator(validator)
    else:
        checker = WidthValidityChecker(si, field, ship.min_clearance, unit=1000.0)
        si.setStateValidityChecker(checker)
        if setup == "project":
            validator = ClearanceMotionValidator(si, checker)
            si.setMotionValidator(validator)
        else:
            validator = None
            si.setStateValidityCheckingResolution(field.res / 4 / space.getMaximumExtent()
                                                  / 1000.0)
    si.setup()
    pdef = ob.ProblemDefinition(si)
    s, g = space.allocState(), space.allocState()
    s.setXY(start[0] / 1000.0, start[1] / 1000.0), s.setYaw(headings[0])
    g.setXY(goal[0] / 1000.0, goal[1] / 1000.0), g.setYaw(headings[1])
    pdef.setStartAndGoalStates(s, g, 1e-9)
    obj = (DynamicWidthObjective(si, field, unit=1000.0) if setup == "project"
           else ob.PathLengthOptimizationObjective(si))
    pdef.setOptimizationObjective(obj)
    ou.RNG.setSeed(seed)
    planner = og.RRTstar(si)
    planner.setKNearest(k_nearest)
    planner.setProblemDefinition(pdef)
    planner.setup()
    planner.solve(ob.timedPlannerTerminationCondition(seconds))
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    n = int(data.numVertices())
    del planner, pdef, obj, validator, checker, si, space, data, s, g
    return n


class _Free(ob.MotionValidator):
    def __init__(self, si):
        super().__init__(si)

    def checkMotion(self, s1, s2, *a):  # noqa: N802
        return True


def curves_main(args) -> None:
    """The ``--curves`` tables."""
    from garsa_ompl.geometric.pipeline import plan as plan_fn

    ww = read_geojson(bundled_map())
    net = build_network(ww)
    s, g = (tuple(p) for p in ww.to_local(np.array([ww.default_start, ww.default_goal])))
    ship = ShipProfile()
    rho = ship.v_max / ship.r_max
    headings = (math.pi / 2, -math.pi / 2)  # north out of the basin, south into the east basin
    field = WidthField.from_network(net)
    route = assess(net, s, g).routes[0]
    rng = np.random.default_rng(1)
    # motions as RRT* asks them: between points near the route, 20 m to 1 km apart
    idx = rng.integers(0, len(route.xy), 4000)
    a = route.xy[idx] + rng.normal(0, 20, (len(idx), 2))
    d = rng.normal(size=(len(idx), 2))
    d *= (rng.uniform(20, 1000, len(idx)) / np.hypot(*d.T))[:, None]
    pairs = np.hstack([a, a + d])
    yaws = rng.uniform(-math.pi, math.pi, (len(idx), 2))
    calls = per_call(field, pairs, yaws, rho / 1000.0, args.repeat)
    print(f"machine: {platform.machine()}, python {platform.python_version()}, kernels: "
          f"{kernels.ENGINE}; harbour, field res {field.res:.1f} m, turning radius {rho:.0f} m")
    print("\n| motion (4,000 near the route, 20 m-1 km) | check, us/call | cost, us/call |")
    print("|---|---:|---:|")
    for kind in ("straight", "dubins"):
        print(f"| {kind} | {calls[kind]['check']:.2f} | {calls[kind]['cost']:.2f} |")
    trees = {k: [] for k in ("project", "user", "floor", "project r", "floor r")}
    for rep in range(args.repeat):  # alternate so all see the same machine load
        for k in trees:
            trees[k].append(dubins_tree(field, s, g, headings, rho / 1000.0, args.seconds,
                                        k.split()[0], rep + 1, k_nearest=" r" not in k))
    print(f"\nDubins RRT* on the whole harbour for {args.seconds:g} s, headings 0 -> 180, "
          f"seeds 1..{args.repeat}, alternating (k-nearest, OMPL's default, unless 'radius'):")
    print("| set-up | median vertices | per run |")
    print("|---|---:|---|")
    for k, label in (("project", "this package's validator and objective (kernels)"),
                     ("user", "OMPL user's own: C++ length, DiscreteMotionValidator + checker"),
                     ("floor", "OMPL alone: validity and cost that cost nothing"),
                     ("project r", "this package, radius RRT* (as plan() runs it)"),
                     ("floor r", "OMPL alone, radius RRT*")):
        print(f"| {label} | {statistics.median(trees[k]):.0f} | "
              f"{', '.join(map(str, trees[k]))} |")
    ok, verts, walls = 0, [], []
    for seed in range(1, 11):
        t0 = time.perf_counter()
        try:
            res = plan_fn(net, s, g, time_limit=args.seconds, seed=seed,
                          start_heading=headings[0], goal_heading=headings[1])
            ok += 1
            verts.append(res.vertices)
        except Exception as exc:  # noqa: BLE001 (a failed plan is a result here)
            print(f"seed {seed}: {exc}")
        walls.append(time.perf_counter() - t0)
    print(f"\nplan() with headings 0 -> 180, --time {args.seconds:g}: {ok} of 10 seeds plan; "
          f"median tree {statistics.median(verts) if verts else 0:.0f} vertices "
          f"({', '.join(map(str, verts))}); median wall {statistics.median(walls):.2f} s")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--curves", action="store_true", help="Dubins motions instead")
    args = ap.parse_args()
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    if args.curves:
        curves_main(args)
        return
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
