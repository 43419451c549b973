"""``plan()``: network -> SPI-best route -> OMPL in its corridor with the DWC objective -> path.

The route is the best-ranked one the ship fits (minimum DWC at least its ``min_clearance``).
What the route offers the ship is ``c_offer = min(xi, the route's min DWC, the clearance of the
start, the clearance of the goal)``; every state of the path must keep ``max(min_clearance, keep
* c_offer)`` from the shore (``keep`` 0.8 by default; in the corridor only: without it, the
ship's ``min_clearance`` alone), so the path keeps the clearance its route offers. The width
field covers only the route's corridor (:class:`~garsa_ompl.field.CorridorDiscs`) at a
resolution chosen from ``c_offer`` (a tenth of it, 0.5-5 m; the field's error bound is its
resolution), so memory grows with the corridor's area, not with the chart's; a grid past
:data:`~garsa_ompl.field.width_field.MAX_NODES` nodes is refused up front. States are restricted
to the corridor (:class:`~garsa_ompl.base.CorridorValidityChecker`, unless ``corridor=False``);
the objective is :class:`~garsa_ompl.base.DynamicWidthObjective`. OMPL works in kilometres
(``UNIT``): OMPL 2.0.1's AORRTC loses its neighbours to float rounding at coordinates of
thousands of units.

The solution is shortcut by OMPL's ``PathSimplifier`` (which uses the same motion validator, so
it stays valid). In the corridor with the DWC objective, the route's own polyline (simplified
as far as the motion checks allow) is a candidate too: the answer is whichever costs less, so
the path is never worse than the assessed route under the objective, and it is the answer
(``from_route``) where the planner found no path within its budget. Every returned path is
re-checked against the water polygon itself.

Planning runs under an iteration budget (reproducible with a seed) and a time limit (not
reproducible under load), whichever ends first; PRM and PRM* would deadlock with a Python
objective (their solve holds the GIL across threads) and are refused.
"""

from __future__ import annotations

import contextlib
import dataclasses
import gc
import math
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ..base.corridor import CorridorValidityChecker
from ..base.objectives import PathCostObjective, fairway_discount, make_objective
from ..base.spaces import Motions, pose_of, set_pose
from ..base.validity import ClearanceMotionValidator, WidthValidityChecker, bounded
from ..errors import ParameterError, PlanningError, PointError, ResourceError
from ..evaluation.evaluate import evaluate_path
from ..field.lane import starboard_clearance, starboard_line, starboard_offer, starboard_share
from ..field.width_field import CORRIDOR_CAP_XI, RES_MAX, RES_MIN, CorridorDiscs, WidthField
from ..network.graph import RouteNetwork
from ..network.routes import Route, route_limit
from ..polyline import densify, point_at
from ..ship import ShipProfile
from ..water.traffic import TrafficRules
from ..water.waterway import Waterway
from .garsa import (
    route_candidates,
    route_curve_search,
    route_curves,
    route_headings,
    route_polyline,
    ship_route,
)
from .request import PLAN_MAX_ROUTES, UNIT, PlanRequest, PlanResult, check_planner
from .simplification import valid_simplification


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


def plan(
    network: RouteNetwork,
    start: tuple[float, float],
    goal: tuple[float, float],
    ship: ShipProfile | None = None,
    **options: Any,
) -> PlanResult:
    """Plan a path from ``start`` to ``goal`` (local m) for ``ship``; see the module doc.

    Parameters
    ----------
    network : the route network of the waterway.
    start, goal : (x, y) in local metres.
    ship : the ship (default ``ShipProfile()``).
    **options : the other fields of :class:`PlanRequest`:
        ``planner`` (an OMPL planner name or "GARSA"), ``time_limit`` (s), ``iterations``
        (termination-condition checks, deterministic with a ``seed``; with ``time_limit``,
        whichever ends first), ``xi`` (m), ``corridor`` (plan in the route's corridor),
        ``length_weight`` (per m), ``field_res`` (m, overrides the field's resolution),
        ``simplify``, ``objective`` (a registered name, ``base.objective_names()``: "dwc",
        or "length", the plain baseline, best with ``corridor=False``),
        ``start_heading``/``goal_heading``
        (rad, counter-clockwise from +x, wrapped; plan in a Dubins space whose turning radius
        is ``ship.v_max / ship.r_max``, the legs meeting at poses heading along the route),
        ``reverse`` (with headings: a Reeds-Shepp space, astern allowed), ``keep`` (0-1,
        the share of the offered clearance every state keeps), ``prefer_fairways`` (charts:
        water in fairways and along recommended tracks costs
        ``base.objectives.FAIRWAY_DISCOUNT`` of elsewhere),
        ``lane`` ("centre", the paper's, or "starboard": keep to the starboard half where
        the cross-section is narrower than 2 xi, COLREG Rule 9; see ``field.lane``),
        ``window`` (without the corridor: a shapely polygon, m, the field and the states keep
        to; the baselines' window round a passage), ``until_solved`` (the budget goes on until
        a first exact solution, up to this many iterations; ``timings["checks"]`` says how
        many ran).

    Returns
    -------
    PlanResult : the path (m), its route, metrics and timings.
    """
    unknown = set(options) - {f.name for f in fields(PlanRequest)}
    if unknown:
        raise ParameterError(f"unknown plan option(s): {', '.join(sorted(unknown))}")
    return plan_request(network, PlanRequest(start, goal, ship or ShipProfile(), **options))


def plan_request(network: RouteNetwork, request: PlanRequest) -> PlanResult:
    """Carry out a :class:`PlanRequest` on ``network``; see :func:`plan`."""
    if not isinstance(request, PlanRequest):
        raise ParameterError(f"request must be a PlanRequest, got {type(request).__name__}")
    with _ompl_log_level(ou.LogLevel.LOG_NONE):  # every failure is told in our own words
        t0 = time.perf_counter()
        route = ship_route(network, request.start, request.goal, request.ship, request.xi,
                           PLAN_MAX_ROUTES)
        timings = {"routes": time.perf_counter() - t0}
        out = _solve(network, route, request, timings)
    gc.collect()  # OMPL objects die here, not at interpreter exit (nanobind's leak report)
    return out


@contextlib.contextmanager
def _ompl_log_level(level: Any) -> Iterator[None]:
    """OMPL's (process-wide) log level set for the duration of a plan, then restored."""
    previous = ou.getLogLevel()
    ou.setLogLevel(level)
    try:
        yield
    finally:
        ou.setLogLevel(previous)


def plan_resolution(c_offer: float, spare: float) -> float:
    """Field resolution (m) for a plan: a tenth of the clearance the route offers, and at most
    half the ``spare`` clearance (m) start and goal have beyond the required one, within
    [RES_MIN, RES_MAX]."""
    return float(np.clip(min(c_offer / 10.0, max(spare, 0.0) / 2.0), RES_MIN, RES_MAX))


#: Clearance (in field resolutions, beyond xi or the required clearance) the plan's field
#: saturates at: the objective and the checks are flat beyond it.
SATURATION_CELLS = 40


def _corridor_cap(xi: float, ship: ShipProfile) -> float:
    """The corridor discs' radius cap (m): CORRIDOR_CAP_XI times xi, and never less than
    twice the ship's own clearance need (a tiny xi would leave the ship no corridor)."""
    return max(CORRIDOR_CAP_XI * xi, 2.0 * ship.min_clearance)


def _plan_field(network: RouteNetwork, route: Route, ship: ShipProfile, xi: float, res: float,
                use_corridor: bool, fixed: bool, c_offer: float, required: float,
                window: Any = None) -> tuple[WidthField, CorridorDiscs | None]:
    """The width field of a plan: the route's corridor (or the whole waterway); a grid over
    the node limit is retried at coarser resolutions while the resolution stays within a
    quarter of the clearance the route offers (and RES_MAX), then refused; without the
    corridor, only its tiles meeting the ``window`` polygon (m) are stored."""
    limit = res if fixed else max(res, min(RES_MAX, c_offer / 4.0))
    # the discs sit on the route's vertices: long straight stretches (a start's or goal's
    # attachment to the ridge) get vertices every ds (as the ridge has), their exact
    # clearance capping the widths interpolated along them, so the corridor has no gaps
    xy, s = densify(route.xy, max(RES_MIN, network.ds))
    width = np.interp(s, route.s, route.width)
    own = network.waterway.clearance(xy[:, 0], xy[:, 1]) if use_corridor else None
    while True:
        discs = None
        saturation = max(xi, required) + SATURATION_CELLS * res
        try:
            if use_corridor:
                discs = CorridorDiscs.of_route(xy, width, 0.5 * ship.beam,
                                               _corridor_cap(xi, ship), res,
                                               clearance=own)
                return WidthField.from_network(network, res=res, corridor=discs,
                                               saturation=saturation), discs
            return WidthField.from_network(network, res=res, region=window,
                                           saturation=saturation), None
        except ResourceError:
            if res * 1.5 > limit:
                raise
            res *= 1.5


def _solve(network: RouteNetwork, route: Route, request: PlanRequest,
           timings: dict[str, float]) -> PlanResult:
    clock = time.perf_counter
    t0 = clock()
    ww, ship, xi = network.waterway, request.ship, request.xi
    c_start, c_goal = (float(ww.clearance(*p)) for p in (request.start, request.goal))
    # with starboard keeping the route offers its starboard half where it is narrow
    offer = route.min_dwc if request.lane == "centre" else float(
        starboard_offer(route.width, xi).min())
    c_offer = min(xi, offer, c_start, c_goal)
    # the floor keeps what the route offers; planning outside a corridor (the plain
    # baselines) answers to the ship's own minimum alone
    required = max(ship.min_clearance, request.keep * c_offer if request.corridor else 0.0)
    res = request.field_res if request.field_res is not None else plan_resolution(
        c_offer, min(c_start, c_goal) - required)
    for name, c, p in (("start", c_start, request.start), ("goal", c_goal, request.goal)):
        if c < required + res:  # refused before any grid is built
            why, _ = ww.limit_at(p)
            raise PointError(
                f"{name} is too close to the shore for this ship: clearance {c:.1f} m (the "
                f"water's edge there: {why}), it needs {required:.1f} m (+{res:.1f} m field "
                "tolerance)")
    field, discs = _plan_field(network, route, ship, xi, float(res), request.corridor,
                               request.field_res is not None, c_offer, required,
                               request.window)
    timings["field"] = clock() - t0
    if request.planner == "GARSA" or discs is None or not request.split:
        spans = [(0.0, route.length)]
    else:
        spans = discs.legs()
    route_s = route.s
    guide = route.xy  # the line the legs' ends lie on and the route's own candidate
    if request.lane == "starboard":
        guide = starboard_line(route.xy, route.width, xi, keep_clear=required + 2 * field.res)
    headings = request.headings
    # with headings, the legs meet at poses heading along the route
    yaw_at = None if headings is None else route_headings(guide, _reach(request.ship))
    xy_parts, solve_time, vertices, from_route = [], 0.0, 0, False
    timings["setup"] = timings["solve"] = timings["simplify"] = 0.0
    for k, (s0, s1) in enumerate(spans):
        last = k == len(spans) - 1
        share = (s1 - s0) / max(route.length, 1e-9)
        its = request.iterations
        leg = _Leg(
            start=np.asarray(request.start, float) if k == 0 else point_at(guide, route_s, s0),
            goal=np.asarray(request.goal, float) if last else point_at(guide, route_s, s1),
            time_limit=request.solve_limit * share,
            iterations=None if its is None else max(1, int(round(its * share))),
            seed=request.seed if k == 0 else None,
            window=None if len(spans) == 1 or discs is None
            else discs.window(4 * field.res, s0, s1),
            first=k == 0, last=last,
            start_yaw=None if headings is None or yaw_at is None else
            headings[0] if k == 0 else _yaw_at(route_s, yaw_at, s0),
            goal_yaw=None if headings is None or yaw_at is None else
            headings[1] if last else _yaw_at(route_s, yaw_at, s1))
        try:
            xy, dt, n, own = _solve_leg(network, field, route, guide, request, leg, required,
                                        (c_start, c_goal), timings)
        except PlanningError as exc:
            if headings is None or len(spans) == 1:
                why = _cannot_turn(network, field, guide, request, required) if (
                    headings is not None) else ""
                raise PlanningError(str(exc) + (why or _too_tight(network, route, required,
                                                                 field))) from None
            # a leg's window can cut a curve the whole route's water allows: plan it whole
            # (its curves are the candidate where the planner finds none)
            left = max(request.solve_limit - solve_time, 0.1 * request.solve_limit)
            return _solve(network, route, dataclasses.replace(request, split=False,
                                                              time_limit=left), timings)
        xy_parts.append(xy if k == 0 else xy[1:])
        solve_time += dt
        vertices += n
        from_route = from_route or own
    xy = np.concatenate(xy_parts)
    if len(spans) > 1 and request.corridor and headings is None:
        # (with headings the legs meet at a shared pose: the curves join smoothly there)
        xy, _ = _join_legs(network, field, route, xy, request, required)
    t0 = clock()
    metrics = evaluate_path(network, xy, xi=xi, ds=network.ds)
    timings["evaluate"] = clock() - t0
    if not metrics.in_water or metrics.min_clearance_m < required - 1e-6:
        raise PlanningError(  # the conservative checks make this unreachable; never hide it
            f"internal check failed: path clearance {metrics.min_clearance_m:.2f} m < "
            f"{required:.2f} m")
    rules = _traffic(network)
    broken = rules.violations(xy) if rules is not None else []
    if broken:
        raise PlanningError(  # the motion validator refuses these: never hide one
            f"internal check failed: leg {broken[0][0]} of the path runs against "
            f"{broken[0][1].label()}")
    on_starboard = None if request.lane == "centre" else starboard_share(
        route.xy, route.width, xi, xy, skip_m=2 * xi)
    return PlanResult(route, xy, request.planner, metrics, solve_time, vertices, discs,
                      c_offer=c_offer, required_clearance=required, from_route=from_route,
                      field=field, timings=timings, legs=len(spans), request=request,
                      starboard_share=on_starboard)


@dataclass
class _Problem:
    """One planning problem's OMPL objects (states in km), alive inside :func:`_problem`."""

    space: Any
    si: Any
    checker: WidthValidityChecker
    validator: ClearanceMotionValidator
    objective: Any = None


@contextlib.contextmanager
def _problem(field: WidthField, window: tuple[float, float, float, float] | None,
             ship: ShipProfile, required: float, use_corridor: bool,
             headings: tuple[float, float] | None,
             traffic: TrafficRules | None = None, reverse: bool = False) -> Iterator[_Problem]:
    """Space (km), space information, checker and validator of one planning problem (with
    headings a Dubins space, or with ``reverse`` a Reeds-Shepp one, of the ship's turning
    radius); on exit the scratch states Python owns are dropped before the space goes."""
    u = UNIT
    space: Any
    if headings is None:
        space = ob.RealVectorStateSpace(2)
    elif reverse:
        space = ob.ReedsSheppStateSpace(ship.v_max / ship.r_max / u)
    else:
        space = ob.DubinsStateSpace(ship.v_max / ship.r_max / u)
    if window is None:
        bounded(space, field, u)
    else:
        bounds = ob.RealVectorBounds(2)
        for axis, (lo, hi) in enumerate(((window[0], window[2]), (window[1], window[3]))):
            bounds.setLow(axis, lo / u)
            bounds.setHigh(axis, hi / u)
        space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    checker: WidthValidityChecker
    if use_corridor:
        checker = CorridorValidityChecker(si, field, required, unit=u)
    else:
        checker = WidthValidityChecker(si, field, required, unit=u)
    si.setStateValidityChecker(checker)
    validator = ClearanceMotionValidator(si, checker, traffic=traffic)
    si.setMotionValidator(validator)
    si.setup()
    problem = _Problem(space, si, checker, validator)
    try:
        yield problem
    finally:
        if isinstance(problem.objective, PathCostObjective):
            problem.objective.release()
        validator.release()
        del problem, checker, validator, si, space


def _solve_leg(network: RouteNetwork, field: WidthField, route: Route, guide: np.ndarray,
               request: PlanRequest, leg: _Leg, required: float, c_ends: tuple[float, float],
               timings: dict[str, float]) -> tuple[np.ndarray, float, int, bool]:
    """Plan one leg of the route (the whole route when it is one leg): path (m), solve time,
    tree size, and whether the route's own candidate (``guide``: its polyline, or with a
    lane the lane's line, vertex for vertex) won."""
    t0 = time.perf_counter()
    headings = request.headings
    if request.planner == "GARSA" and headings is not None:
        raise ParameterError("the GARSA planner returns polylines: plan without headings")
    with _problem(field, leg.window, request.ship, required, request.corridor, headings,
                  _traffic(network, field), request.reverse) as problem:
        _check_ends(network.waterway, field, problem.checker, request, leg, required, c_ends)
        pdef = _problem_definition(problem, leg, headings)
        problem.objective = make_objective(request.objective, problem.si, field,
                                           xi=request.xi,
                                           length_weight=request.length_weight, unit=UNIT,
                                           **_extra(network, field, route, request))
        pdef.setOptimizationObjective(problem.objective)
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


def _problem_definition(problem: _Problem, leg: _Leg,
                        headings: tuple[float, float] | None) -> Any:
    """The leg's start and goal states (km; with headings, Dubins poses) in a problem
    definition (which copies them)."""
    u, space = UNIT, problem.space
    s_state, g_state = space.allocState(), space.allocState()
    if headings is None:
        s_state[0], s_state[1] = float(leg.start[0]) / u, float(leg.start[1]) / u
        g_state[0], g_state[1] = float(leg.goal[0]) / u, float(leg.goal[1]) / u
    else:
        assert leg.start_yaw is not None and leg.goal_yaw is not None
        set_pose(s_state, float(leg.start[0]) / u, float(leg.start[1]) / u, leg.start_yaw)
        set_pose(g_state, float(leg.goal[0]) / u, float(leg.goal[1]) / u, leg.goal_yaw)
    pdef = ob.ProblemDefinition(problem.si)
    pdef.setStartAndGoalStates(s_state, g_state, 1e-9)
    return pdef


def _leg_route(route: Route, guide: np.ndarray, leg: _Leg) -> np.ndarray:
    """The route's own line over this leg (m): ``guide`` from the leg's start to its goal."""
    if leg.window is None:
        return guide
    s = route.s
    a_s = float(s[np.argmin(np.hypot(*(guide - leg.start).T))])
    b_s = float(s[np.argmin(np.hypot(*(guide - leg.goal).T))])
    inner = (s > a_s) & (s < b_s)
    return np.vstack([leg.start, guide[inner], leg.goal])


def _garsa_leg(problem: _Problem, own_line: np.ndarray,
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


def _ompl_leg(problem: _Problem, pdef: Any, own_line: np.ndarray, request: PlanRequest,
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


def _own_candidate(problem: _Problem, own_line: np.ndarray, request: PlanRequest,
                   leg: _Leg) -> np.ndarray | None:
    """The route's own line over the leg as a path (m) that passes the motion checks: the
    fewest-vertex polyline, or with headings the route's poses joined by the space's curves,
    sampled every 2 m along them; None where it does not pass."""
    if request.headings is None:
        own = route_polyline(problem.si, own_line, UNIT)
        return None if own is None else own * UNIT
    assert leg.start_yaw is not None and leg.goal_yaw is not None
    poses = route_curves(problem.si, own_line, leg.start_yaw, leg.goal_yaw, UNIT,
                         _reach(request.ship))
    if poses is None:
        return None
    return problem.validator.motions.sample(poses, 2.0 / UNIT) * UNIT


def _reach(ship: ShipProfile) -> float:
    """How far (m) ahead and behind the route's direction is read at a pose: half the
    ship's turning radius."""
    return 0.5 * ship.v_max / ship.r_max


def _yaw_at(s: np.ndarray, yaw: np.ndarray, at: float) -> float:
    """The route's direction (rad) at arc length ``at`` (m): that of its nearest vertex."""
    return float(yaw[int(np.clip(np.searchsorted(s, at), 0, len(yaw) - 1))])


#: Points a turning circle is checked at.
TURN_CIRCLE_POINTS = 72


def turning_room(waterway: Waterway, xy: tuple[float, float], yaw: float, radius: float,
                 required: float) -> tuple[bool, bool, float]:
    """Whether the ship's left and right turning circles (``radius`` m) at pose ``xy``
    (local m), ``yaw`` (rad), keep ``required`` m of clearance all round (exactly, at
    ``TURN_CIRCLE_POINTS`` points each), and the least clearance (m) on the better one."""
    t = np.linspace(0.0, 2.0 * np.pi, TURN_CIRCLE_POINTS, endpoint=False)
    out: list[float] = []
    for side in (1.0, -1.0):  # left, right: the centre a radius to that side
        cx = xy[0] - side * radius * np.sin(yaw)
        cy = xy[1] + side * radius * np.cos(yaw)
        c = waterway.clearance(cx + radius * np.cos(t), cy + radius * np.sin(t))
        out.append(float(np.min(c)))
    return out[0] >= required, out[1] >= required, max(out)


def _cannot_turn(network: RouteNetwork, field: WidthField, guide: np.ndarray,
                 request: PlanRequest, required: float) -> str:
    """Why a plan with headings failed where more budget would not help: the ends from which
    no curve of the ship's turning radius that passes the motion checks reaches the route
    (heading along it) anywhere, or to which none arrives from it, with the room the turning
    circles have there and what would help; "" where both ends reach the route."""
    assert request.headings is not None
    radius = request.ship.v_max / request.ship.r_max
    need = required + field.error_m
    with _problem(field, None, request.ship, required, request.corridor, request.headings,
                  _traffic(network, field), request.reverse) as problem:
        poses = route_candidates(guide, _reach(request.ship), UNIT)
        space = problem.space
        a, b = space.allocState(), space.allocState()

        def reaches(p: tuple[float, float, float], to_route: bool) -> bool:
            set_pose(a if to_route else b, *p)
            for q in poses[1:-1]:
                set_pose(b if to_route else a, *q)
                if problem.si.checkMotion(a, b):
                    return True
            return False

        ends: list[str] = []
        for name, p, yaw, out in (("start", request.start, request.headings[0], True),
                                  ("goal", request.goal, request.headings[1], False)):
            if reaches((p[0] / UNIT, p[1] / UNIT, yaw), out):
                continue
            _, _, room = turning_room(network.waterway, p, yaw, radius, need)
            way = "from the start to the route" if out else "from the route to the goal"
            ends.append(f"no curve of radius {radius:.0f} m that keeps {need:.1f} m from the "
                        f"shore leads {way} at the {name}'s heading (its turning circles "
                        f"come within {room:.1f} m of the shore)")
        if not ends:  # both ends reach the route: does a bend of it stop the curves?
            found, stuck = route_curve_search(problem.si, guide, request.headings[0],
                                              request.headings[1], UNIT, _reach(request.ship))
            if found is None:
                at = network.waterway.where((float(stuck[0]), float(stuck[1])))
                ends.append(f"the route bends at {at} more tightly than a curve of radius "
                            f"{radius:.0f} m keeping {need:.1f} m from the shore can follow")
    if not ends:
        return ""
    return ("; " + " and ".join(ends) + ": more time would not change that; another "
            "heading (one the water ahead allows), a smaller --keep or --margin, a smaller "
            "--turning-radius, or --reverse (astern allowed) may make room")


def _too_tight(network: RouteNetwork, route: Route, required: float,
               field: WidthField) -> str:
    """Why no time would help, where the route leaves no room: its narrowest point, what
    bounds it, and what the ship keeps there; "" where the route has room."""
    room = route.min_dwc - required - field.error_m
    if room > 0:
        return "; give it more time or iterations"  # the route has room: the budget is short
    limit = route_limit(network.waterway, route)
    return (f": the route is narrowest ({limit.width:.1f} m) at "
            f"{network.waterway.where(limit.xy)}, bounded by {limit.text}, where the ship "
            f"keeps {required:.1f} m (+{field.error_m:.1f} m field tolerance); a smaller "
            "--margin or --keep, or a smaller safety buffer, would make room")


def _traffic(network: RouteNetwork, field: WidthField | None = None) -> TrafficRules | None:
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


def _join_legs(network: RouteNetwork, field: WidthField, route: Route, xy: np.ndarray,
               request: PlanRequest, required: float) -> tuple[np.ndarray, bool]:
    """Smooth the joins of a path planned leg by leg: the whole path's fewest-vertex valid
    simplification, kept where it does not cost more under the objective (objectives that
    cannot price a polyline keep the joins)."""
    with _problem(field, None, request.ship, required, True, None,
                  _traffic(network, field)) as problem:
        objective = problem.objective = make_objective(
            request.objective, problem.si, field, xi=request.xi,
            length_weight=request.length_weight, unit=UNIT,
            **_extra(network, field, route, request))
        if not isinstance(objective, PathCostObjective):
            return xy, False
        fewer = valid_simplification(problem.si, xy / UNIT, tolerance=field.res / UNIT)
        if fewer is not None and objective.path_cost(fewer * UNIT) <= objective.path_cost(xy):
            return fewer * UNIT, True
        return xy, False


def _solved(planner: Any, pdef: Any) -> Callable[[], bool]:
    """Whether a running planner has an exact solution: RRT* and its kin add theirs to the
    problem definition only when the solve ends, but their best cost is finite from the
    first one on."""
    best = getattr(planner, "bestCost", None)

    def solved() -> bool:
        return bool(pdef.hasExactSolution()) or (best is not None
                                                 and math.isfinite(best().value()))

    return solved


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
    extend = request.until_solved
    if iterations is not None or extend is not None:
        # FMT* draws its samples up front (numSamples = iterations) and checks the condition
        # once per expanded node and neighbour: give it room to finish its batch.
        limit = None if iterations is None else iterations * (200 if planner_name == "FMT"
                                                              else 1)
        ptc = _counting_ptc(limit, time_limit, count, _solved(planner, pdef), extend)
    else:
        ptc = ob.timedPlannerTerminationCondition(float(time_limit))
    t0 = time.perf_counter()
    status = planner.solve(ptc)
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
