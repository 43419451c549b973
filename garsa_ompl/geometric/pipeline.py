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

import dataclasses
import gc
import time
from dataclasses import fields
from typing import Any

import numpy as np

from ..errors import ParameterError, PlanningError, PointError
from ..evaluation.evaluate import evaluate_path
from ..field.lane import starboard_line, starboard_offer, starboard_share
from ..network.graph import RouteNetwork
from ..network.routes import Route
from ..polyline import densify, point_at
from ..ship import ShipProfile, offered_clearance, required_clearance
from .corridor_field import open_resolution, plan_field, plan_resolution
from .diagnosis import _cannot_turn, _too_tight
from .garsa import (
    route_headings,
    ship_route,
)
from .legs import _best_path, _Leg, _solve_leg, _yaw_at, heading_reach, traffic_near
from .request import PLAN_MAX_ROUTES, PlanRequest, PlanResult
from .setup import ompl_log_level
from .taut import levels, taut_candidates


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
    with ompl_log_level():  # every failure is told in our own words
        t0 = time.perf_counter()
        route = ship_route(network, request.start, request.goal, request.ship, request.xi,
                           PLAN_MAX_ROUTES,
                           request.max_detour)
        timings = {"routes": time.perf_counter() - t0}
        out = _solve(network, route, request, timings)
    gc.collect()  # OMPL objects die here, not at interpreter exit (nanobind's leak report)
    return out










def _solve(network: RouteNetwork, route: Route, request: PlanRequest,
           timings: dict[str, float]) -> PlanResult:
    clock = time.perf_counter
    t0 = clock()
    ww, ship, xi = network.waterway, request.ship, request.xi
    c_start, c_goal = (float(ww.clearance(*p)) for p in (request.start, request.goal))
    # with starboard keeping the route offers its starboard half where it is narrow
    offer = route.min_dwc if request.lane == "centre" else float(
        starboard_offer(route.width, xi).min())
    c_offer = offered_clearance(xi, offer, c_start, c_goal)
    # the floor keeps what the route offers; planning outside a corridor (the plain
    # baselines) answers to the ship's own minimum alone
    required = required_clearance(ship, c_offer, request.keep, request.corridor)
    res = request.field_res if request.field_res is not None else plan_resolution(
        c_offer, min(c_start, c_goal) - required)
    _check_obstacle_ends(request)
    for name, c, p in (("start", c_start, request.start), ("goal", c_goal, request.goal)):
        if c < required + res:  # refused before any grid is built
            why, _ = ww.limit_at(p)
            raise PointError(
                f"{name} is too close to the shore for this ship: clearance {c:.1f} m (the "
                f"water's edge there: {why}), it needs {required:.1f} m (+{res:.1f} m field "
                "tolerance)")
    field, discs = plan_field(network, route, ship, xi, float(res), request.corridor,
                               request.field_res is not None, c_offer, required,
                              request.window,
                              flat=not (request.prefer_fairways or request.lane != "centre"),
                              open_res=open_resolution(route.min_dwc,
                                                       min(c_start, c_goal) - required))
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
    yaw_at = None if headings is None else route_headings(guide, heading_reach(request.ship))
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
    from_taut = False
    if request.corridor and headings is None and discs is not None:
        # (with headings the legs meet at a shared pose: the curves join smoothly there)
        t1 = clock()
        tauts = [] if request.planner == "GARSA" else taut_candidates(
            network, guide, discs, field,
            levels(required, c_offer, xi, field.error_m))
        xy, from_taut = _best_path(network, field, route, xy, request, required, tauts,
                                   joins=len(spans) > 1)
        from_route = from_route and not from_taut
        timings["taut"] = clock() - t1
    t0 = clock()
    metrics = evaluate_path(network, xy, xi=xi, ds=network.ds)
    timings["evaluate"] = clock() - t0
    if not metrics.in_water or metrics.min_clearance_m < required - 1e-6:
        raise PlanningError(  # the conservative checks make this unreachable; never hide it
            f"internal check failed: path clearance {metrics.min_clearance_m:.2f} m < "
            f"{required:.2f} m")
    _check_obstacles(xy, request)
    rules = traffic_near(network)
    broken = rules.violations(xy) if rules is not None else []
    if broken:
        raise PlanningError(  # the motion validator refuses these: never hide one
            f"internal check failed: leg {broken[0][0]} of the path runs against "
            f"{broken[0][1].label()}")
    on_starboard = None if request.lane == "centre" else starboard_share(
        route.xy, route.width, xi, xy, skip_m=2 * xi)
    return PlanResult(route, xy, request.planner, metrics, solve_time, vertices, discs,
                      c_offer=c_offer, required_clearance=required, from_route=from_route,
                      from_taut=from_taut,
                      field=field, timings=timings, legs=len(spans), request=request,
                      starboard_share=on_starboard)


def _check_obstacle_ends(request: PlanRequest) -> None:
    """A PointError for a start or goal within the ship's clearance need of an obstacle."""
    obstacles = request.obstacles
    if not obstacles:
        return
    need = request.ship.min_clearance
    for name, p in (("start", request.start), ("goal", request.goal)):
        obstacle, d = obstacles.nearest(p[0], p[1])
        if d < need:
            raise PointError(f"{name} is {max(d, 0.0):.1f} m from {obstacle.name}, closer than "
                             f"the {need:g} m the ship keeps (half beam + margin)")


#: Spacing (m) of the samples the returned path is checked at against obstacles.
OBSTACLE_CHECK_M = 1.0


def _check_obstacles(xy: np.ndarray, request: PlanRequest) -> None:
    """The returned path keeps the ship's need from every obstacle at every time (checked on
    samples every ``OBSTACLE_CHECK_M`` m; the motion checks make a failure unreachable)."""
    obstacles = request.obstacles
    if not obstacles:
        return
    dense, _ = densify(xy, OBSTACLE_CHECK_M)
    d = obstacles.distance(dense[:, 0], dense[:, 1])
    need = request.ship.min_clearance
    if float(d.min()) < need - 1e-6:
        k = int(np.argmin(d))
        obstacle, _ = obstacles.nearest(float(dense[k, 0]), float(dense[k, 1]))
        raise PlanningError(  # never hide one
            f"internal check failed: the path comes {float(d[k]):.1f} m from {obstacle.name}, "
            f"the ship keeps {need:g} m")
