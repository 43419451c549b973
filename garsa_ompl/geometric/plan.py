"""``plan()``: network -> SPI-best route -> OMPL in its corridor with the DWC objective -> path.

The route is the best-ranked one the ship fits (minimum DWC at least its ``min_clearance``).
What the route offers the ship is ``c_offer = min(xi, the route's min DWC, the clearance of the
start, the clearance of the goal)``; every state of the path must keep ``max(min_clearance,
keep * c_offer)`` from the shore (``keep`` 0.8 by default; in the corridor only: without it,
the ship's ``min_clearance`` alone), so the path keeps the clearance its route offers. The
width field covers only the route's corridor (:class:`~garsa_ompl.field.width_field.CorridorDiscs`) at a
resolution chosen from ``c_offer`` (a tenth of it, 0.5-5 m; the field's error bound is its
resolution), so memory grows with the corridor's area, not with the chart's; a grid past
:data:`~garsa_ompl.field.width_field.MAX_NODES` nodes is refused up front. States are restricted to the corridor
(:class:`~garsa_ompl.base.CorridorValidityChecker`, unless ``corridor=False``); the objective
is :class:`~garsa_ompl.base.DynamicWidthObjective`. OMPL works in kilometres (``UNIT``): OMPL
2.0.1's AORRTC loses its neighbours to float rounding at coordinates of thousands of units.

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
import gc
import math
import time
from collections.abc import Iterator
from dataclasses import dataclass, fields
from dataclasses import field as dc_field
from typing import Any

import numpy as np
import shapely
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ..base.corridor import CorridorValidityChecker
from ..base.objectives import (
    DEFAULT_LENGTH_WEIGHT,
    OBJECTIVES,
    fairway_discount,
    make_objective,
)
from ..base.validity import ClearanceMotionValidator, WidthValidityChecker, bounded
from ..errors import (
    GarsaError,
    NoRouteError,
    ParameterError,
    PointError,
    ResourceError,
    is_int,
    is_number,
    point,
)
from ..evaluation.evaluate import PathMetrics, evaluate_path
from ..field.lane import (
    check_lane,
    starboard_clearance,
    starboard_line,
    starboard_offer,
    starboard_share,
)
from ..field.width_field import CORRIDOR_CAP_XI, RES_MAX, RES_MIN, CorridorDiscs, WidthField
from ..network.graph import RouteNetwork
from ..network.routes import Route, assess
from ..network.spi import DEFAULT_XI_M, check_xi
from ..polyline import densify, point_at
from ..ship import ShipProfile
from ..water.traffic import TrafficRules
from .garsa_planner import valid_simplification

#: Planners that work with a Python objective (each tested) and the GARSA planner itself.
PLANNERS = ("RRTstar", "InformedRRTstar", "SORRTstar", "BITstar", "AORRTC", "FMT", "RRT",
            "RRTConnect", "GARSA")
#: Planners whose solve deadlocks with Python callbacks in these bindings.
_UNBOUND = "compiled into the OMPL 2.0.1 wheel's libompl.so but not bound in its Python module"
REFUSED = {"PRM": "deadlocks with a Python objective", "PRMstar":
           "deadlocks with a Python objective", "LazyPRMstar": _UNBOUND,
           "AITstar": _UNBOUND, "ABITstar": _UNBOUND, "EITstar": _UNBOUND, "TRRT": _UNBOUND,
           "CForest": _UNBOUND}
#: Metres per OMPL state coordinate in plan(): states are in km.
UNIT = 1000.0
#: Fraction of the clearance the route offers that every state of the path keeps.
KEEP_FRACTION = 0.8
#: plan() picks the SPI-best of this many shortest candidate routes (Yen's enumeration is
#: the cost on charts with many islets).
PLAN_MAX_ROUTES = 100
#: Time cap (s) of a solve bounded by iterations alone.
MAX_SOLVE_S = 600.0


class PlanningError(GarsaError):
    """No valid path was found within the budget, or the planner is unusable."""


@dataclass(frozen=True)
class PlanResult:
    """A planned path (local m) with the route it refines and the evaluator's scores.

    ``vertices`` is the planner's tree size (for BIT*, the samples it drew); ``corridor`` the
    corridor's discs (``corridor.polygon()`` draws it); ``c_offer`` (m)
    the clearance the route offers and ``required_clearance`` (m) what every state kept;
    ``from_route`` is True when the route's own polyline cost less than the planner's path
    and was returned; ``field`` is the width field planned on; ``timings`` the seconds of
    each stage (routes, field, setup, solve, simplify, evaluate); ``request`` the request.
    """

    route: Route
    xy: np.ndarray
    planner: str
    metrics: PathMetrics
    solve_time_s: float
    vertices: int
    corridor: CorridorDiscs | None
    c_offer: float = math.nan
    required_clearance: float = math.nan
    from_route: bool = False
    field: WidthField | None = None
    timings: dict[str, float] | None = None
    #: what was asked for
    request: PlanRequest | None = None
    #: with ``lane="starboard"``: the share (0-1) of the path, 2 xi from its ends, on the
    #: starboard half where the route is narrower than 2 xi (NaN: nowhere that narrow)
    starboard_share: float | None = None


def _make_planner(name: str, si: Any) -> Any:
    if name in REFUSED:
        raise ParameterError(f"planner {name} is refused: it {REFUSED[name]}")
    if name not in PLANNERS:
        raise ParameterError(f"unknown planner {name!r}; choose one of {', '.join(PLANNERS)}")
    if name == "GARSA":
        return None  # answered with the route itself (see garsa_planner)
    return getattr(og, name)(si)


def _counting_ptc(limit: int, seconds: float) -> Any:
    """Ends after ``limit`` checks or ``seconds``, whichever comes first."""
    count = [0]
    deadline = time.perf_counter() + seconds
    clock = time.perf_counter

    def done() -> bool:
        count[0] += 1
        return count[0] > limit or clock() > deadline

    return ob.PlannerTerminationCondition(done)


@dataclass(frozen=True)
class PlanRequest:
    """What one plan is asked for, validated once on construction (local metres, seconds,
    radians); see :func:`plan` for the meaning of each field.

    ``time_limit`` None becomes 1 s alone, or the cap ``MAX_SOLVE_S`` beside ``iterations``;
    headings are wrapped into (-pi, pi].
    """

    start: tuple[float, float]
    goal: tuple[float, float]
    ship: ShipProfile = dc_field(default_factory=ShipProfile)
    planner: str = "RRTstar"
    time_limit: float | None = None
    iterations: int | None = None
    seed: int | None = None
    xi: float = DEFAULT_XI_M
    corridor: bool = True
    length_weight: float = DEFAULT_LENGTH_WEIGHT
    field_res: float | None = None
    simplify: bool = True
    objective: str = "dwc"
    start_heading: float | None = None
    goal_heading: float | None = None
    keep: float = KEEP_FRACTION
    prefer_fairways: bool = False
    lane: str = "centre"

    def __post_init__(self) -> None:
        put = object.__setattr__
        put(self, "start", point(self.start, "start"))
        put(self, "goal", point(self.goal, "goal"))
        if not isinstance(self.ship, ShipProfile):
            raise ParameterError(f"ship must be a ShipProfile, got {type(self.ship).__name__}")
        check_xi(self.xi)
        put(self, "xi", float(self.xi))
        it = self.iterations
        if it is not None and not (is_int(it) and it > 0):
            raise ParameterError(f"iterations must be a positive integer, got {it!r}")
        limit = self.time_limit
        if limit is None:
            limit = 1.0 if it is None else MAX_SOLVE_S
        if not (is_number(limit) and limit > 0 and math.isfinite(limit)):
            raise ParameterError(f"time limit must be a positive number of seconds, got "
                                 f"{limit!r}")
        put(self, "time_limit", float(limit))
        if self.seed is not None and not (is_int(self.seed) and 0 <= self.seed < 2**32):
            raise ParameterError(f"seed must be an integer from 0 to 2**32 - 1, got "
                                 f"{self.seed!r}")
        if not (is_number(self.keep) and 0.0 <= self.keep < 1.0):
            raise ParameterError(f"keep must be a fraction in [0, 1), got {self.keep!r}")
        put(self, "keep", float(self.keep))
        res = self.field_res
        if res is not None and not (is_number(res) and res > 0 and math.isfinite(res)):
            raise ParameterError(f"field_res must be a positive number of metres, got {res!r}")
        lw = self.length_weight
        if not (is_number(lw) and lw > 0 and math.isfinite(lw)):
            raise ParameterError(f"length_weight must be a positive number, got {lw!r}")
        if not isinstance(self.planner, str) or self.planner in REFUSED \
                or self.planner not in PLANNERS:
            _make_planner(str(self.planner), None)  # raises the clear error
        if not isinstance(self.objective, str) or self.objective not in OBJECTIVES:
            raise ParameterError(f"unknown objective {self.objective!r}; choose one of "
                                 f"{', '.join(OBJECTIVES)}")
        check_lane(self.lane)
        if self.lane != "centre" and (self.objective == "length" or not self.corridor):
            raise ParameterError(f"lane {self.lane} needs the dwc objective in the route's "
                                 "corridor (it steers by the clearance the objective sees)")
        if (self.start_heading is None) != (self.goal_heading is None):
            raise ParameterError("give both headings or neither")
        for name in ("start_heading", "goal_heading"):
            h = getattr(self, name)
            if h is None:
                continue
            if not (is_number(h) and math.isfinite(h)):
                raise ParameterError("headings must be finite numbers of radians")
            put(self, name, math.remainder(float(h), 2 * math.pi))

    @property
    def headings(self) -> tuple[float, float] | None:
        """(start, goal) headings (rad, counter-clockwise from +x), or None."""
        if self.start_heading is None or self.goal_heading is None:
            return None
        return (self.start_heading, self.goal_heading)

    @property
    def solve_limit(self) -> float:
        """The solve's time limit (s)."""
        assert self.time_limit is not None  # set in __post_init__
        return self.time_limit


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
        ``simplify``, ``objective`` (a name in ``base.OBJECTIVES``: "dwc", or "length", the
        plain baseline, best with ``corridor=False``), ``start_heading``/``goal_heading``
        (rad, counter-clockwise from +x, wrapped; plan in a Dubins space whose turning radius
        is ``ship.v_max / ship.r_max``), ``keep`` (0-1, the share of the offered clearance
        every state keeps), ``prefer_fairways`` (charts: water in fairways and along
        recommended tracks costs ``base.objectives.FAIRWAY_DISCOUNT`` of elsewhere),
        ``lane`` ("centre", the paper's, or "starboard": keep to the starboard half where
        the cross-section is narrower than 2 xi, COLREG Rule 9; see ``base.lane``).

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
    with _ompl_log_level(ou.LogLevel.LOG_ERROR):
        t0 = time.perf_counter()
        result = assess(network, request.start, request.goal, xi=request.xi,
                        max_routes=PLAN_MAX_ROUTES)
        need = request.ship.min_clearance
        fits = [r for r in result.routes if r.min_dwc >= need]
        if not fits:
            widest = max(r.min_dwc for r in result.routes)
            raise NoRouteError(
                f"no route is wide enough for this ship: it needs a DWC of {need:g} m (half "
                f"beam + margin), the widest route's narrowest point is {widest:.1f} m")
        timings = {"routes": time.perf_counter() - t0}
        out = _solve(network, fits[0], request, timings)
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


def _plan_field(network: RouteNetwork, route: Route, ship: ShipProfile, xi: float, res: float,
                use_corridor: bool, fixed: bool, c_offer: float,
                required: float) -> tuple[WidthField, CorridorDiscs | None]:
    """The width field of a plan: the route's corridor (or the whole waterway); a grid over
    the node limit is retried at coarser resolutions while the resolution stays within a
    quarter of the clearance the route offers (and RES_MAX), then refused."""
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
                                               CORRIDOR_CAP_XI * xi, res,
                                               clearance=own)
                return WidthField.from_network(network, res=res, corridor=discs,
                                               saturation=saturation), discs
            return WidthField.from_network(network, res=res, saturation=saturation), None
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
    for name, c in (("start", c_start), ("goal", c_goal)):
        if c < required + res:  # refused before any grid is built
            raise PointError(
                f"{name} is too close to the shore for this ship: clearance {c:.1f} m, it "
                f"needs {required:.1f} m (+{res:.1f} m field tolerance)")
    field, discs = _plan_field(network, route, ship, xi, float(res), request.corridor,
                               request.field_res is not None, c_offer, required)
    timings["field"] = clock() - t0
    if request.planner == "GARSA" or discs is None or request.headings is not None:
        spans = [(0.0, route.length)]
    else:
        spans = discs.legs()
    route_s = route.s
    guide = route.xy  # the line the legs' ends lie on and the route's own candidate
    if request.lane == "starboard":
        guide = starboard_line(route.xy, route.width, xi, keep_clear=required + 2 * field.res)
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
            first=k == 0, last=last)
        xy, dt, n, own = _solve_leg(network, field, route, guide, request, leg, required,
                                    (c_start, c_goal), timings)
        xy_parts.append(xy if k == 0 else xy[1:])
        solve_time += dt
        vertices += n
        from_route = from_route or own
    xy = np.concatenate(xy_parts)
    if len(spans) > 1 and request.corridor:
        xy, _ = _join_legs(network, field, route, xy, request, required)
    timings["legs"] = float(len(spans))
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
                      field=field, timings=timings, request=request,
                      starboard_share=on_starboard)


def _problem(field: WidthField, window: tuple[float, float, float, float] | None,
             ship: ShipProfile, required: float, use_corridor: bool,
             headings: tuple[float, float] | None,
             traffic: TrafficRules | None = None) -> tuple[Any, Any, Any, Any]:
    """Space (km), space information, checker and validator of one planning problem."""
    u = UNIT
    space: Any
    if headings is None:
        space = ob.RealVectorStateSpace(2)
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
    return space, si, checker, validator


def _solve_leg(network: RouteNetwork, field: WidthField, route: Route, guide: np.ndarray,
               request: PlanRequest, leg: _Leg, required: float, c_ends: tuple[float, float],
               timings: dict[str, float]) -> tuple[np.ndarray, float, int, bool]:
    """Plan one leg of the route (the whole route when it is one leg): path (m), solve time,
    tree size, and whether the route's own candidate (``guide``: its polyline, or with a
    lane the lane's line, vertex for vertex) won."""
    clock = time.perf_counter
    t0 = clock()
    u = UNIT
    planner_name, headings = request.planner, request.headings
    use_corridor, window = request.corridor, leg.window
    start, goal = leg.start, leg.goal
    if planner_name == "GARSA" and headings is not None:
        raise ParameterError("the GARSA planner returns polylines: plan without headings")
    space, si, checker, validator = _problem(field, window, request.ship, required,
                                             use_corridor, headings, _traffic(network, field))
    for name, p, c, end in (("start", start, c_ends[0], leg.first),
                            ("goal", goal, c_ends[1], leg.last)):
        if end and checker.margin_at(*p) < 0:
            where = "" if not use_corridor or float(field.corridor_many(np.array(p))[0]) >= 0 \
                else " (or outside the route's corridor)"
            raise PointError(
                f"{name} is too close to the shore for this ship{where}: clearance {c:.1f} m, "
                f"it needs {required:.1f} m (+{field.error_m:.1f} m field tolerance)")
    s_state, g_state = space.allocState(), space.allocState()
    if headings is None:
        s_state[0], s_state[1] = float(start[0]) / u, float(start[1]) / u
        g_state[0], g_state[1] = float(goal[0]) / u, float(goal[1]) / u
    else:
        s_state.setXY(float(start[0]) / u, float(start[1]) / u)
        s_state.setYaw(float(headings[0]))
        g_state.setXY(float(goal[0]) / u, float(goal[1]) / u)
        g_state.setYaw(float(headings[1]))
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(s_state, g_state, 1e-9)  # copies the states
    objective = make_objective(request.objective, si, field, xi=request.xi,
                               length_weight=request.length_weight, unit=u,
                               **_extra(network, field, route, request))
    pdef.setOptimizationObjective(objective)
    if leg.seed is not None and ou.RNG.getSeed() != int(leg.seed):
        ou.RNG.setSeed(int(leg.seed))  # effective once per process, before any sampling
    timings["setup"] += clock() - t0
    from_route = False
    leg_route = guide
    if window is not None:  # the route's own stretch of this leg
        s = route.s
        a_s = float(s[np.argmin(np.hypot(*(guide - start).T))])
        b_s = float(s[np.argmin(np.hypot(*(guide - goal).T))])
        inner = (s > a_s) & (s < b_s)
        leg_route = np.vstack([start, guide[inner], goal])
    if planner_name == "GARSA":
        t0 = clock()
        fewer = valid_simplification(si, leg_route / u, tolerance=20.0 / u)
        solve_time = clock() - t0
        timings["solve"] += solve_time
        if fewer is None:
            raise PlanningError("the GARSA route does not pass the ship's validity checks")
        xy, vertices = fewer * u, len(fewer)
    else:
        refine = use_corridor and hasattr(objective, "path_cost") and headings is None
        started = clock()
        try:
            xy, solve_time, vertices = _ompl_solve(si, pdef, objective, request, leg, field,
                                                   timings)
            xy = xy * u
        except PlanningError:
            if not refine:
                raise
            # the time it took, not its budget (an iteration-bounded leg ends long before)
            xy, solve_time, vertices = None, clock() - started, 0  # type: ignore[assignment]
        if refine:
            # the route itself, simplified as far as the motion checks allow, is a candidate
            # (and the answer where the planner found no path within its budget)
            own = valid_simplification(si, leg_route / u, tolerance=20.0 / u)
            if own is not None and (xy is None or objective.path_cost(own * u)
                                    < objective.path_cost(xy)):
                xy, from_route = own * u, True
            if xy is None:
                raise PlanningError(f"{planner_name} found no valid path and the route does "
                                    "not pass the ship's validity checks")
        validator.release()
        if hasattr(objective, "release"):
            objective.release()
    del pdef, objective, validator, checker, si, space, s_state, g_state
    assert xy is not None
    return xy, solve_time, vertices, from_route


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
    simplification, kept where it does not cost more under the objective (objectives without
    a ``path_cost`` keep the joins)."""
    space, si, checker, validator = _problem(field, None, request.ship, required, True, None,
                                             _traffic(network, field))
    objective = make_objective(request.objective, si, field, xi=request.xi,
                               length_weight=request.length_weight, unit=UNIT,
                               **_extra(network, field, route, request))
    out, better = xy, False
    if hasattr(objective, "path_cost"):
        fewer = valid_simplification(si, xy / UNIT, tolerance=field.res / UNIT)
        better = fewer is not None and objective.path_cost(fewer * UNIT) <= objective.path_cost(
            xy)
        out = fewer * UNIT if better and fewer is not None else xy
        objective.release()
    validator.release()
    del objective, validator, checker, si, space
    return out, better


def _ompl_solve(si: Any, pdef: Any, objective: Any, request: PlanRequest, leg: _Leg,
                field: WidthField, timings: dict[str, float]) -> tuple[np.ndarray, float, int]:
    """Run an OMPL planner on a set-up problem; the path (state units), solve time and tree
    size."""
    planner_name, iterations, time_limit = request.planner, leg.iterations, leg.time_limit
    headings, simplify = request.headings, request.simplify
    planner = _make_planner(planner_name, si)
    if planner_name == "FMT" and iterations is not None:
        planner.setNumSamples(max(100, iterations))
    planner.setProblemDefinition(pdef)
    planner.setup()
    if iterations is not None:
        # FMT* draws its samples up front (numSamples = iterations) and checks the condition
        # once per expanded node and neighbour: give it room to finish its batch.
        ptc = _counting_ptc(iterations * (200 if planner_name == "FMT" else 1), time_limit)
    else:
        ptc = ob.timedPlannerTerminationCondition(float(time_limit))
    t0 = time.perf_counter()
    status = planner.solve(ptc)
    solve_time = time.perf_counter() - t0
    if not pdef.hasExactSolution():
        budget = f"{iterations} iterations" if iterations is not None else f"{time_limit:g} s"
        raise PlanningError(f"{planner_name} found no valid path within {budget} "
                            f"(status: {status}); give it more time or iterations")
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
        if simplify and hasattr(objective, "path_cost"):
            u = objective.unit
            fewer = valid_simplification(si, xy, tolerance=field.res / u)
            if fewer is not None and objective.path_cost(fewer * u) <= objective.path_cost(
                    xy * u):
                xy = fewer
    else:  # Dubins curves: dense samples along them
        path.interpolate(max(2, int(path.length() * UNIT / 2.0) + 1))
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
    timings["simplify"] = timings.get("simplify", 0.0) + time.perf_counter() - t0
    return xy, solve_time, vertices


def exact_clearance(network: RouteNetwork, xy: np.ndarray, step: float = 0.5) -> float:
    """Smallest exact clearance (m) along a polyline, sampled every ``step`` m."""
    line = shapely.LineString(np.asarray(xy, float))
    n = max(2, int(line.length / step) + 1)
    pts = shapely.line_interpolate_point(line, np.linspace(0, line.length, n))
    xy_s = shapely.get_coordinates(pts)
    return float(network.waterway.boundary_distance(xy_s[:, 0], xy_s[:, 1]).min())
