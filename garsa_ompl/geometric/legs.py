"""One leg of a plan: its OMPL set-up, any OMPL planner (or the route itself) on it under an
iteration and time budget, the route's own line as a candidate and fallback, the legs' joins
smoothed where the objective allows; each returned path in local metres."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ..base.objectives import PathCostObjective, fairway_discount
from ..base.spaces import Motions, pose_of
from ..base.validity import WidthValidityChecker
from ..errors import PlanningError, PointError
from ..field.lane import starboard_clearance
from ..field.obstacles import Obstacles
from ..field.width_field import WidthField
from ..network.graph import RouteNetwork
from ..network.routes import Route
from ..ship import ShipProfile
from ..water.traffic import TrafficRules
from ..water.waterway import Waterway
from .garsa import (
    route_curves,
    route_polyline,
)
from .request import UNIT, PlanRequest, check_planner
from .setup import PlanningSetup, state_space
from .simplification import legs_valid, valid_simplification, without_hairpins


def _make_planner(name: str, si: Any) -> Any:
    """The OMPL planner ``name`` (one of :data:`PLANNERS` but GARSA) on ``si``."""
    return getattr(og, check_planner(name))(si)


def _counting_ptc(limit: int | None, seconds: float, count: list[int],
                  solved: Callable[[], bool] | None = None, extend: int | None = None) -> Any:
    """Ends after ``limit`` checks (None: no count limit) or ``seconds``, whichever comes
    first; with ``extend``, goes on past that until ``solved()``, up to ``extend`` checks in
    all. ``count[0]`` counts the checks."""
    deadline = time.perf_counter() + seconds
    clock = time.perf_counter

    def done() -> bool:
        count[0] += 1
        if not ((limit is not None and count[0] > limit) or clock() > deadline):
            return False
        return extend is None or solved is None or count[0] > extend or solved()

    return ob.PlannerTerminationCondition(done)


@dataclass(frozen=True)
class _Leg:
    """One leg of a plan: its end points (m), budget and place among the legs."""

    start: np.ndarray
    goal: np.ndarray
    time_limit: float
    iterations: int | None
    seed: int | None
    window: tuple[float, float, float, float] | None
    first: bool
    last: bool
    #: headings (rad) at the leg's start and goal where the plan has headings
    start_yaw: float | None = None
    goal_yaw: float | None = None


def leg_setup(field: WidthField, window: tuple[float, float, float, float] | None,
              ship: ShipProfile, required: float, use_corridor: bool,
              headings: tuple[float, float] | None, traffic: TrafficRules | None = None,
              reverse: bool = False, obstacles: Obstacles | None = None) -> PlanningSetup:
    """The OMPL set-up of one leg (states in km): a plane, or with headings the ship's Dubins
    (``reverse``: Reeds-Shepp) space, bounded by ``window`` or the field; ``obstacles`` are
    kept the ship's own clearance need from (the states carry no clock: every time)."""
    space = state_space(ship, headings is not None, reverse, UNIT)
    return PlanningSetup(space, field, required, corridor=use_corridor, traffic=traffic,
                         obstacles=obstacles, obstacle_need=ship.min_clearance,
                         window=window, unit=UNIT)


def _solve_leg(network: RouteNetwork, field: WidthField, route: Route, guide: np.ndarray,
               request: PlanRequest, leg: _Leg, required: float, c_ends: tuple[float, float],
               timings: dict[str, float]) -> tuple[np.ndarray, float, int, bool]:
    """Plan one leg of the route (the whole route when it is one leg): path (m), solve time,
    tree size, and whether the route's own candidate (``guide``: its polyline, or with a
    lane the lane's line, vertex for vertex) won."""
    t0 = time.perf_counter()
    headings = request.headings
    with leg_setup(field, leg.window, request.ship, required, request.corridor, headings,
                   traffic_near(network, field), request.reverse,
                   request.obstacles) as problem:
        _check_ends(network.waterway, field, problem.checker, request, leg, required, c_ends)
        problem.set_objective(request.objective, xi=request.xi,
                              length_weight=request.length_weight,
                              **_extra(network, field, route, request))
        pdef = problem.problem(leg.start, leg.goal, leg.start_yaw, leg.goal_yaw)
        if leg.seed is not None:
            # OMPL's seed generator is process-wide; setSeed reseeds it every time (and logs
            # that generators made before keep their seeds: none of this plan's exist yet),
            # so a seeded request gives the same path however many plans ran before it
            ou.RNG.setSeed(int(leg.seed))
        timings["setup"] += time.perf_counter() - t0
        own_line = _leg_route(route, guide, leg)
        if request.planner == "GARSA":
            xy, solve_time, vertices = _garsa_leg(problem, own_line, timings)
            return xy, solve_time, vertices, False
        out = _ompl_leg(problem, pdef, own_line, request, leg, field, timings)
        del pdef
    return out


def _check_ends(waterway: Waterway, field: WidthField, checker: WidthValidityChecker,
                request: PlanRequest,
                leg: _Leg, required: float, c_ends: tuple[float, float]) -> None:
    """A PointError for the plan's start or goal (where the leg has it) without the
    clearance every state keeps."""
    for name, p, c, end in (("start", leg.start, c_ends[0], leg.first),
                            ("goal", leg.goal, c_ends[1], leg.last)):
        if end and checker.margin_at(*p) < 0:
            if c >= required + field.error_m:  # room enough: it is off the planning field
                raise PointError(
                    f"{name} lies outside the corridor of the SPI-best route, which the plan "
                    f"keeps to (its clearance, {c:.1f} m, is enough); --no-corridor plans in "
                    "the whole waterway")
            why, _ = waterway.limit_at((float(p[0]), float(p[1])))
            raise PointError(
                f"{name} is too close to the shore for this ship: clearance {c:.1f} m (the "
                f"water's edge there: {why}), it needs {required:.1f} m "
                f"(+{field.error_m:.1f} m field tolerance)")


def _leg_route(route: Route, guide: np.ndarray, leg: _Leg) -> np.ndarray:
    """The route's own line over this leg (m): ``guide`` from the leg's start to its goal."""
    if leg.window is None:
        return guide
    s = route.s
    a_s = float(s[np.argmin(np.hypot(*(guide - leg.start).T))])
    b_s = float(s[np.argmin(np.hypot(*(guide - leg.goal).T))])
    inner = (s > a_s) & (s < b_s)
    return np.vstack([leg.start, guide[inner], leg.goal])


def _garsa_leg(problem: PlanningSetup, own_line: np.ndarray,
               timings: dict[str, float]) -> tuple[np.ndarray, float, int]:
    """The GARSA planner's answer: the route's own line, as few vertices as the motion
    checks allow (m), with the time it took and its vertex count."""
    t0 = time.perf_counter()
    fewer = route_polyline(problem.si, own_line, UNIT)
    solve_time = time.perf_counter() - t0
    timings["solve"] += solve_time
    if fewer is None:
        raise PlanningError("the GARSA route does not pass the ship's validity checks")
    return fewer * UNIT, solve_time, len(fewer)


def _ompl_leg(problem: PlanningSetup, pdef: Any, own_line: np.ndarray, request: PlanRequest,
              leg: _Leg, field: WidthField,
              timings: dict[str, float]) -> tuple[np.ndarray, float, int, bool]:
    """An OMPL planner's answer on a leg (m), with its solve time and tree size; in the
    corridor with an objective that prices polylines (and no headings), the route's own
    line is a candidate too, and the answer where the planner found nothing."""
    objective = problem.objective
    refine = request.corridor and isinstance(objective, PathCostObjective)
    started = time.perf_counter()
    xy: np.ndarray | None
    try:
        xy, solve_time, vertices = _ompl_solve(problem.si, pdef, objective, request, leg,
                                               field, timings)
        xy = xy * UNIT
    except PlanningError:
        if not refine:
            raise
        # the time it took, not its budget (an iteration-bounded leg ends long before)
        xy, solve_time, vertices = None, time.perf_counter() - started, 0
    from_route = False
    if refine:
        own = _own_candidate(problem, own_line, request, leg)
        if own is not None and (xy is None or objective.path_cost(own)
                                < objective.path_cost(xy)):
            xy, from_route = own, True
        if xy is None:
            raise PlanningError(f"{request.planner} found no valid path and the route does "
                                "not pass the ship's validity checks")
    assert xy is not None
    return xy, solve_time, vertices, from_route


def _own_candidate(problem: PlanningSetup, own_line: np.ndarray, request: PlanRequest,
                   leg: _Leg) -> np.ndarray | None:
    """The route's own line over the leg as a path (m) that passes the motion checks: the
    fewest-vertex polyline, or with headings the route's poses joined by the space's curves,
    sampled every 2 m along them; None where it does not pass."""
    if request.headings is None:
        own = route_polyline(problem.si, own_line, UNIT)
        return None if own is None else own * UNIT
    assert leg.start_yaw is not None and leg.goal_yaw is not None
    poses = route_curves(problem.si, own_line, leg.start_yaw, leg.goal_yaw, UNIT,
                         heading_reach(request.ship))
    if poses is None:
        return None
    return problem.validator.motions.sample(poses, 2.0 / UNIT) * UNIT


def heading_reach(ship: ShipProfile) -> float:
    """How far (m) ahead and behind the route's direction is read at a pose: half the
    ship's turning radius."""
    return 0.5 * ship.v_max / ship.r_max


def _yaw_at(s: np.ndarray, yaw: np.ndarray, at: float) -> float:
    """The route's direction (rad) at arc length ``at`` (m): that of its nearest vertex."""
    return float(yaw[int(np.clip(np.searchsorted(s, at), 0, len(yaw) - 1))])


def traffic_near(network: RouteNetwork, field: WidthField | None = None) -> TrafficRules | None:
    """The waterway's traffic rules, or None where it has no traffic areas (within the
    field's bounds, which bound every state, when ``field`` is given)."""
    ww = network.waterway
    if not ww.traffic:
        return None
    rules = ww.traffic_rules
    if field is not None and not rules.near(*field.bounds):
        return None
    return rules


def _extra(network: RouteNetwork, field: WidthField, route: Route,
           request: PlanRequest) -> dict[str, Any]:
    """The objective's extra inputs: the fairway discount with ``prefer_fairways``, the
    starboard half's clearance with ``lane="starboard"``."""
    out: dict[str, Any] = {}
    fairways = network.waterway.fairways
    if request.prefer_fairways and fairways is not None:
        out["discount"] = field.cached(("fairway discount",),
                                       lambda: fairway_discount(field, fairways))
    if request.lane == "starboard":
        out["clearance"] = field.cached(
            ("starboard clearance", request.xi),
            lambda: starboard_clearance(field, route.xy, route.width, request.xi))
    return out


def _best_path(network: RouteNetwork, field: WidthField, route: Route, xy: np.ndarray,
               request: PlanRequest, required: float, candidates: list[np.ndarray],
               joins: bool) -> tuple[np.ndarray, bool]:
    """The whole path the plan answers with: the legs' path (with ``joins``, its fewest-vertex
    valid simplification where that costs no more), or the cheapest of the ``candidates``
    (the route's taut strings, m) that passes the motion checks; whether a candidate won.
    Objectives that cannot price a polyline keep the legs' path."""
    with leg_setup(field, None, request.ship, required, True, None,
                   traffic_near(network, field), obstacles=request.obstacles) as problem:
        objective = problem.set_objective(request.objective, xi=request.xi,
                                          length_weight=request.length_weight,
                                          **_extra(network, field, route, request))
        if not isinstance(objective, PathCostObjective):
            return xy, False
        best, cost, won = xy, objective.path_cost(xy), False
        if joins:
            fewer = valid_simplification(problem.si, xy / UNIT, tolerance=field.res / UNIT)
            if fewer is not None and objective.path_cost(fewer * UNIT) <= cost:
                best, cost = fewer * UNIT, objective.path_cost(fewer * UNIT)
        for cand in candidates:
            c = objective.path_cost(cand)
            if c < cost and legs_valid(problem.si, cand / UNIT):
                best, cost, won = cand, c, True
        return without_hairpins(problem.si, best), won


def _solved(planner: Any, pdef: Any) -> tuple[Callable[[], bool], list[Any]]:
    """Whether a running planner has an exact solution: RRT* and its kin add theirs to the
    problem definition only when the solve ends, but their best cost is finite from the
    first one on. With the test, the cell it reads the planner and problem from: clear it
    after the solve, since a planner may keep its termination condition (AORRTC does), and a
    condition that holds the planner would keep both alive through C++ for good (nanobind's
    leak report at exit)."""
    cell: list[Any] = [getattr(planner, "bestCost", None), pdef]

    def solved() -> bool:
        if not cell:
            return True
        best, problem = cell
        return bool(problem.hasExactSolution()) or (best is not None
                                                    and math.isfinite(best().value()))

    return solved, cell


def _ompl_solve(si: Any, pdef: Any, objective: Any, request: PlanRequest, leg: _Leg,
                field: WidthField, timings: dict[str, float]) -> tuple[np.ndarray, float, int]:
    """Run an OMPL planner on a set-up problem; the path (state units), solve time and tree
    size."""
    planner_name, iterations, time_limit = request.planner, leg.iterations, leg.time_limit
    headings, simplify = request.headings, request.simplify
    planner = _make_planner(planner_name, si)
    if headings is not None and hasattr(planner, "setKNearest"):
        # On a Dubins or Reeds-Shepp space (not a metric: OMPL's nearest-neighbour search is
        # a scan) k-nearest RRT* rewires k = 2^(d+1) e (1 + 1/d) log n ~ 400 neighbours a
        # vertex, two motion costs each: OMPL alone grows ~800 vertices in 2 s with free
        # checks. Its radius variant (also asymptotically optimal) asks far fewer.
        planner.setKNearest(False)
    if planner_name == "FMT" and iterations is not None:
        planner.setNumSamples(max(100, iterations))
    planner.setProblemDefinition(pdef)
    planner.setup()
    count = [0]
    held: list[Any] = []
    extend = request.until_solved
    if iterations is not None or extend is not None:
        # FMT* draws its samples up front (numSamples = iterations) and checks the condition
        # once per expanded node and neighbour: give it room to finish its batch.
        limit = None if iterations is None else iterations * (200 if planner_name == "FMT"
                                                              else 1)
        solved, held = _solved(planner, pdef)
        ptc = _counting_ptc(limit, time_limit, count, solved, extend)
    else:
        ptc = ob.timedPlannerTerminationCondition(float(time_limit))
    t0 = time.perf_counter()
    status = planner.solve(ptc)
    held.clear()
    solve_time = time.perf_counter() - t0
    timings["checks"] = timings.get("checks", 0.0) + count[0]
    if not pdef.hasExactSolution():
        budget = f"{iterations} iterations" if iterations is not None else f"{time_limit:g} s"
        if extend is not None:
            budget += f", extended to {extend} until a first solution"
        raise PlanningError(f"{planner_name} found no valid path within {budget} "
                            f"(status: {status})")
    timings["solve"] = timings.get("solve", 0.0) + solve_time
    t0 = time.perf_counter()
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
        if simplify and isinstance(objective, PathCostObjective):
            u = objective.unit
            fewer = valid_simplification(si, xy, tolerance=field.res / u)
            if fewer is not None and objective.path_cost(fewer * u) <= objective.path_cost(
                    xy * u):
                xy = fewer
    else:  # curves: dense samples along the very curves the kernels checked, every 2 m
        poses = np.array([pose_of(path.getState(i)) for i in range(path.getStateCount())])
        xy = Motions.of(si.getStateSpace()).sample(poses, 2.0 / UNIT)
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
    timings["simplify"] = timings.get("simplify", 0.0) + time.perf_counter() - t0
    return xy, solve_time, vertices
