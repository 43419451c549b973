"""``plan()``: network -> SPI-best route -> OMPL in its corridor with the DWC objective -> path.

The route is the best-ranked one the ship fits (minimum DWC at least its ``min_clearance``).
The width field covers a window round that route; states are restricted to its corridor
(:class:`~garsa_ompl.base.CorridorValidityChecker`, unless ``corridor=False``); the objective is
:class:`~garsa_ompl.base.DynamicWidthObjective`. The solution is shortcut by OMPL's
``PathSimplifier`` (which uses the same motion validator, so it stays valid) and every returned
path is re-checked against the water polygon itself.

Planning runs under an iteration budget (reproducible with a seed) or a time limit (not
reproducible under load); PRM and PRM* would deadlock with a Python objective (their solve
holds the GIL across threads) and are refused.
"""

from __future__ import annotations

import gc
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ..base.corridor import Corridor, CorridorValidityChecker
from ..base.objectives import DEFAULT_LENGTH_WEIGHT, DynamicWidthObjective
from ..base.validity import ClearanceMotionValidator, WidthValidityChecker, bounded
from ..errors import GarsaError, NoRouteError, ParameterError, PointError
from ..evaluate import PathMetrics, evaluate_path
from ..field import WidthField
from ..network import RouteNetwork
from ..routes import Route, assess
from ..ship import ShipProfile
from ..spi import DEFAULT_XI_M
from .garsa_planner import valid_simplification

#: Planners that work with a Python objective (each tested) and the GARSA planner itself.
PLANNERS = ("RRTstar", "InformedRRTstar", "SORRTstar", "BITstar", "AORRTC", "FMT", "RRT",
            "RRTConnect", "GARSA")
#: Planners whose solve deadlocks with Python callbacks in these bindings.
REFUSED = {"PRM": "deadlocks with a Python objective", "PRMstar":
           "deadlocks with a Python objective", "LazyPRMstar": "not in the OMPL wheel",
           "AITstar": "not in the OMPL wheel", "ABITstar": "not in the OMPL wheel",
           "EITstar": "not in the OMPL wheel"}


#: Planners that crash the process in OMPL 2.0.1 (AORRTC segfaults after its initial search in
#: most runs here, an upstream bug); they run in a forked child and are retried with the
#: next random streams.
CRASHY = {"AORRTC"}
CRASH_RETRIES = 4


def _solve_isolated(args: tuple[Any, ...]) -> PlanResult:
    """Run ``_solve`` in a forked child so an OMPL crash cannot take the caller down."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    for attempt in range(CRASH_RETRIES):
        parent, child = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_child_solve, args=(child, args, attempt))
        proc.start()
        child.close()
        try:
            kind, payload = parent.recv()
        except EOFError:  # the child died without an answer: the OMPL crash
            proc.join()
            continue
        proc.join()
        if kind == "ok":
            return payload  # type: ignore[no-any-return]
        raise payload
    raise PlanningError(f"{args[5]} crashed {CRASH_RETRIES} times (an OMPL 2.0.1 bug); "
                        "use another planner")


def _child_solve(conn: Any, args: tuple[Any, ...], attempt: int) -> None:
    import faulthandler

    faulthandler.disable()  # a crash here is expected and handled by the parent
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    for _ in range(attempt):  # draw fresh seeds: each retry sees other random streams
        ou.RNG()
    try:
        conn.send(("ok", _solve(*args)))
    except GarsaError as exc:
        conn.send(("error", exc))
    conn.close()


class PlanningError(GarsaError):
    """No valid path was found within the budget, or the planner is unusable."""


@dataclass(frozen=True)
class PlanResult:
    """A planned path (local m) with the route it refines and the evaluator's scores;
    ``vertices`` is the planner's tree size (for BIT*, the samples it drew)."""

    route: Route
    xy: np.ndarray
    planner: str
    metrics: PathMetrics
    solve_time_s: float
    vertices: int
    corridor: Any


def _make_planner(name: str, si: Any) -> Any:
    if name in REFUSED:
        raise ParameterError(f"planner {name} is refused: it {REFUSED[name]}")
    if name not in PLANNERS:
        raise ParameterError(f"unknown planner {name!r}; choose one of {', '.join(PLANNERS)}")
    if name == "GARSA":
        return None  # answered with the route itself (see garsa_planner)
    return getattr(og, name)(si)


def _counting_ptc(limit: int) -> Any:
    count = [0]

    def done() -> bool:
        count[0] += 1
        return count[0] > limit

    return ob.PlannerTerminationCondition(done)


def plan(
    network: RouteNetwork,
    start: tuple[float, float],
    goal: tuple[float, float],
    ship: ShipProfile | None = None,
    planner: str = "RRTstar",
    time_limit: float = 1.0,
    iterations: int | None = None,
    seed: int | None = None,
    xi: float = DEFAULT_XI_M,
    corridor: bool = True,
    length_weight: float = DEFAULT_LENGTH_WEIGHT,
    field_res: float | None = None,
    simplify: bool = True,
    objective: str = "dwc",
    start_heading: float | None = None,
    goal_heading: float | None = None,
) -> PlanResult:
    """Plan a path from ``start`` to ``goal`` (local m) for ``ship``; see the module doc.

    ``iterations`` bounds the planner by termination-condition checks (deterministic with a
    ``seed``); otherwise ``time_limit`` seconds. ``objective="length"`` swaps in OMPL's own
    path-length objective (the plain baseline; use it with ``corridor=False``). Headings
    (radians, counter-clockwise from +x) plan in a Dubins space whose turning radius is
    ``ship.v_max / ship.r_max``.
    """
    ship = ship or ShipProfile()
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    if iterations is not None and not (isinstance(iterations, int) and iterations > 0):
        raise ParameterError(f"iterations must be a positive integer, got {iterations}")
    if not (time_limit > 0 and math.isfinite(time_limit)):
        raise ParameterError(f"time limit must be a positive number of seconds, got {time_limit}")
    if planner in REFUSED or planner not in PLANNERS:
        _make_planner(planner, None)  # raises the clear error
    result = assess(network, start, goal, xi=xi)
    fits = [r for r in result.routes if r.min_dwc >= ship.min_clearance]
    if not fits:
        widest = max(r.min_dwc for r in result.routes)
        raise NoRouteError(
            f"no route is wide enough for this ship: it needs a DWC of {ship.min_clearance:g} m "
            f"(half beam + margin), the widest route's narrowest point is {widest:.1f} m")
    route = fits[0]
    if objective not in ("dwc", "length"):
        raise ParameterError(f"objective must be 'dwc' or 'length', got {objective!r}")
    if (start_heading is None) != (goal_heading is None):
        raise ParameterError("give both headings or neither")
    headings = ((float(start_heading), float(goal_heading))
                if start_heading is not None and goal_heading is not None else None)
    args: tuple[Any, ...] = (network, route, start, goal, ship, planner, time_limit, iterations,
                             seed, xi, corridor, length_weight, field_res, simplify, objective,
                             headings)
    out = _solve_isolated(args) if planner in CRASHY else _solve(*args)
    gc.collect()  # OMPL objects die here, not at interpreter exit (nanobind's leak report)
    return out


def _solve(network: RouteNetwork, route: Route, start: tuple[float, float],
           goal: tuple[float, float], ship: ShipProfile, planner_name: str,
           time_limit: float, iterations: int | None, seed: int | None, xi: float,
           use_corridor: bool, length_weight: float, field_res: float | None,
           simplify: bool, objective_kind: str,
           headings: tuple[float, float] | None) -> PlanResult:
    reach = float(route.width.max()) + 4 * ship.min_clearance
    lo, hi = route.xy.min(axis=0) - reach, route.xy.max(axis=0) + reach
    if not use_corridor:
        wb = network.waterway.water.bounds
        lo, hi = np.array(wb[:2]), np.array(wb[2:])
    field = WidthField.from_network(network, res=field_res, window=(lo[0], lo[1], hi[0], hi[1]))
    space: Any
    if headings is None:
        space = ob.RealVectorStateSpace(2)
    else:
        if planner_name == "GARSA":
            raise ParameterError("the GARSA planner returns polylines: plan without headings")
        space = ob.DubinsStateSpace(ship.v_max / ship.r_max)
    bounded(space, field)
    si = ob.SpaceInformation(space)
    corridor = None
    if use_corridor:
        corridor = Corridor.of_route(route.xy, field, 0.5 * ship.beam)
        checker: WidthValidityChecker = CorridorValidityChecker(si, field, ship.min_clearance,
                                                                corridor)
    else:
        checker = WidthValidityChecker(si, field, ship.min_clearance)
    si.setStateValidityChecker(checker)
    validator = ClearanceMotionValidator(si, checker)
    si.setMotionValidator(validator)
    si.setup()
    for name, p in (("start", start), ("goal", goal)):
        m = checker.margin_at(*p)
        if m < 0:
            exact = float(network.waterway.clearance(*p))
            raise PointError(
                f"{name} is too close to the shore for this ship: clearance {exact:.1f} m, it "
                f"needs {ship.min_clearance:g} m (+{field.error_m:.1f} m field tolerance)")
    s_state, g_state = space.allocState(), space.allocState()
    if headings is None:
        s_state[0], s_state[1] = float(start[0]), float(start[1])
        g_state[0], g_state[1] = float(goal[0]), float(goal[1])
    else:
        s_state.setXY(float(start[0]), float(start[1]))
        s_state.setYaw(float(headings[0]))
        g_state.setXY(float(goal[0]), float(goal[1]))
        g_state.setYaw(float(headings[1]))
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(s_state, g_state, 1e-6)  # copies the states
    objective: Any
    if objective_kind == "length":
        objective = ob.PathLengthOptimizationObjective(si)
    else:
        objective = DynamicWidthObjective(si, field, xi=xi, length_weight=length_weight)
    pdef.setOptimizationObjective(objective)
    if seed is not None and ou.RNG.getSeed() != int(seed):
        ou.RNG.setSeed(int(seed))  # effective once per process, before any sampling
    if planner_name == "GARSA":
        t0 = time.perf_counter()
        fewer = valid_simplification(si, route.xy)
        solve_time = time.perf_counter() - t0
        if fewer is None:
            raise PlanningError("the GARSA route does not pass the ship's validity checks")
        xy, vertices = fewer, len(fewer)
        del si, space, s_state, g_state, pdef, objective, validator, checker
    else:
        xy, solve_time, vertices = _ompl_solve(si, pdef, objective, planner_name, iterations,
                                               time_limit, field, headings, objective_kind,
                                               simplify)
        validator.release()
        if isinstance(objective, DynamicWidthObjective):
            objective.release()
        del pdef, objective, validator, checker, si, space, s_state, g_state
    metrics = evaluate_path(network, xy, xi=xi, ds=network.ds)
    if not metrics.in_water or metrics.min_clearance_m < ship.min_clearance - 1e-6:
        raise PlanningError(  # the conservative checks make this unreachable; never hide it
            f"internal check failed: path clearance {metrics.min_clearance_m:.2f} m < "
            f"{ship.min_clearance:g} m")
    return PlanResult(route, xy, planner_name, metrics, solve_time, vertices,
                      corridor.polygon if corridor is not None else None)


def _ompl_solve(si: Any, pdef: Any, objective: Any, planner_name: str, iterations: int | None,
                time_limit: float, field: WidthField, headings: tuple[float, float] | None,
                objective_kind: str, simplify: bool) -> tuple[np.ndarray, float, int]:
    """Run an OMPL planner on a set-up problem; the path (local m), solve time and tree size."""
    planner = _make_planner(planner_name, si)
    if planner_name == "FMT" and iterations is not None:
        planner.setNumSamples(max(100, iterations))
    planner.setProblemDefinition(pdef)
    planner.setup()
    if iterations is not None:
        # FMT* draws its samples up front (numSamples = iterations) and checks the condition
        # once per expanded node and neighbour: give it room to finish its batch.
        ptc = _counting_ptc(iterations * (200 if planner_name == "FMT" else 1))
    else:
        ptc = ob.timedPlannerTerminationCondition(float(time_limit))
    t0 = time.perf_counter()
    status = planner.solve(ptc)
    solve_time = time.perf_counter() - t0
    if not pdef.hasExactSolution():
        budget = f"{iterations} iterations" if iterations is not None else f"{time_limit:g} s"
        raise PlanningError(f"{planner_name} found no valid path within {budget} "
                            f"(status: {status}); give it more time or iterations")
    path = pdef.getSolutionPath()
    raw = og.PathGeometric(path)
    if simplify:
        # Shortcuts are taken only where they do not raise the objective's cost: OMPL's
        # vertex reduction checks validity alone and would cut through a narrow shortcut.
        simplifier = og.PathSimplifier(si, pdef.getGoal(), objective)
        simplifier.reduceVertices(path)
        simplifier.collapseCloseVertices(path)
        if objective.isCostBetterThan(raw.cost(objective), path.cost(objective)):
            path = raw
    if headings is None:
        xy = np.array([(path.getState(i)[0], path.getState(i)[1])
                       for i in range(path.getStateCount())])
        if simplify and objective_kind == "dwc":
            fewer = valid_simplification(si, xy, tolerance=field.res)
            if fewer is not None and objective.path_cost(fewer) <= objective.path_cost(xy):
                xy = fewer
    else:  # Dubins curves: dense samples along them
        path.interpolate(max(2, int(path.length() / 2.0) + 1))
        xy = np.array([(path.getState(i).getX(), path.getState(i).getY())
                       for i in range(path.getStateCount())])
    if planner_name == "BITstar":
        # BIT*'s getPlannerData keeps the space information alive to the end of the process
        # (nanobind's leak report at exit): count the samples it drew instead.
        vertices = int(planner.numBatches() * planner.getSamplesPerBatch())
    else:
        data = ob.PlannerData(si)
        planner.getPlannerData(data)
        vertices = int(data.numVertices())
        del data
    del planner, path, raw
    return xy, solve_time, vertices


def path_widths(network: RouteNetwork, xy: np.ndarray) -> np.ndarray:
    """Smallest DWC (m) met on each leg of a polyline (for RTZ cross-track limits)."""
    from ..field import ridge_dwc

    out = []
    for a, b in zip(xy[:-1], xy[1:], strict=True):
        n = max(2, int(np.hypot(*(b - a)) / 2.0) + 1)
        pts = a + np.linspace(0, 1, n)[:, None] * (b - a)
        own = shapely.distance(network.waterway.water.boundary, shapely.points(pts))
        out.append(float(ridge_dwc(network, pts, own).min()))
    return np.asarray(out)


def exact_clearance(network: RouteNetwork, xy: np.ndarray, step: float = 0.5) -> float:
    """Smallest exact clearance (m) along a polyline, sampled every ``step`` m."""
    line = shapely.LineString(np.asarray(xy, float))
    n = max(2, int(line.length / step) + 1)
    pts = shapely.line_interpolate_point(line, np.linspace(0, line.length, n))
    return float(shapely.distance(network.waterway.water.boundary, pts).min())
