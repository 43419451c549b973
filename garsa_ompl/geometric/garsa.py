"""The GARSA answer, one implementation for :func:`~garsa_ompl.geometric.pipeline.plan` and
:class:`~garsa_ompl.geometric.garsa_planner.GarsaPlanner`: the best-ranked route the ship fits,
and that route as a polyline whose legs pass the motion checks, or, for a ship with a turning
radius, as poses joined by the space's curves that pass them."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..base.spaces import set_pose
from ..errors import NoRouteError
from ..network.graph import RouteNetwork
from ..network.ranking import MAX_DETOUR
from ..network.routes import Route, assess, route_limit
from ..polyline import arc_length
from ..ship import ShipProfile
from .simplification import valid_simplification

#: Douglas-Peucker tolerance (m) the route's polyline starts from (halved until valid).
ROUTE_TOLERANCE_M = 20.0


def ship_route(network: RouteNetwork, start: tuple[float, float], goal: tuple[float, float],
               ship: ShipProfile, xi: float, max_routes: int,
               max_detour: float = MAX_DETOUR) -> Route:
    """The best-ranked of the ``max_routes`` shortest routes from ``start`` to ``goal``
    (local m; ranked by the navigator's rule, :mod:`garsa_ompl.network.ranking`) whose min DWC
    is at least the ship's ``min_clearance`` (m); a NoRouteError when none is."""
    routes = assess(network, start, goal, xi=xi, max_routes=max_routes, ship=ship,
                    max_detour=max_detour).routes
    need = ship.min_clearance
    for route in routes:
        if route.min_dwc >= need:
            return route
    widest = max(routes, key=lambda r: r.min_dwc)
    limit = route_limit(network.waterway, widest)
    raise NoRouteError(
        f"no route is wide enough for this ship: it needs a DWC of {need:g} m (half "
        f"beam + margin), the widest route's narrowest point is {limit.width:.1f} m at "
        f"{network.waterway.where(limit.xy)}, bounded by {limit.text}")


def route_polyline(si: Any, xy: np.ndarray, unit: float) -> np.ndarray | None:
    """A route's polyline ``xy`` (local m) as the fewest-vertex version whose legs pass
    ``si``'s motion checks, in state units (``unit`` m each); None where even the dense
    polyline fails."""
    return valid_simplification(si, np.asarray(xy, float) / unit,
                                tolerance=ROUTE_TOLERANCE_M / unit)


def route_headings(xy: np.ndarray, reach_m: float) -> np.ndarray:
    """The route's direction (rad, counter-clockwise from +x) at each vertex of ``xy``
    (local m): the chord from ``reach_m`` behind to ``reach_m`` ahead along it."""
    xy = np.asarray(xy, float)
    s = arc_length(xy)
    ahead = np.column_stack([np.interp(np.minimum(s + reach_m, s[-1]), s, xy[:, k])
                             for k in (0, 1)])
    behind = np.column_stack([np.interp(np.maximum(s - reach_m, 0.0), s, xy[:, k])
                              for k in (0, 1)])
    d = ahead - behind
    return np.arctan2(d[:, 1], d[:, 0])


def route_candidates(xy: np.ndarray, reach_m: float, unit: float) -> np.ndarray:
    """Poses (n, 3; state units, rad) on a route's polyline ``xy`` (local m) every
    ``reach_m / 2`` m, heading along it (read over ``reach_m``), its ends included."""
    xy = np.asarray(xy, float)
    yaw = route_headings(xy, reach_m)
    s = arc_length(xy)
    keep = np.unique(np.searchsorted(s, np.arange(0.0, s[-1], 0.5 * reach_m)))
    keep = np.append(keep[keep < len(xy) - 1], len(xy) - 1)
    return np.column_stack([xy[keep] / unit, yaw[keep]])


def route_curves(si: Any, xy: np.ndarray, start_yaw: float, goal_yaw: float,
                 unit: float, reach_m: float) -> np.ndarray | None:
    """:func:`route_curve_search`'s poses, or None where it gets stuck."""
    poses, _ = route_curve_search(si, xy, start_yaw, goal_yaw, unit, reach_m)
    return poses


def route_curve_search(si: Any, xy: np.ndarray, start_yaw: float, goal_yaw: float,
                       unit: float, reach_m: float) -> tuple[np.ndarray | None, np.ndarray]:
    """A curvature-feasible version of a route: poses (n, 3; state units, rad) on the
    route's polyline ``xy`` (local m) from its start, heading ``start_yaw``, to its end,
    heading ``goal_yaw``, the inner ones heading along the route (read over ``reach_m``),
    each joined to the next by the space's own curve (Dubins, Reeds-Shepp) and chosen as far
    along the route as ``si``'s motion checks allow. The candidates lie ``reach_m / 2``
    apart (two poses a metre apart whose headings differ by a degree need a whole turning
    circle between them); from each pose every candidate a power of two ahead is tried, then
    the gap after the farthest that passes is bisected. Returns the poses, or None where
    some pose can reach no later one, and the last pose reached (local m, rad)."""
    poses = route_candidates(xy, reach_m, unit)
    poses[0, 2], poses[-1, 2] = start_yaw, goal_yaw
    space = si.getStateSpace()
    a, b = space.allocState(), space.allocState()

    def valid(i: int, j: int) -> bool:
        set_pose(a, *poses[i])
        set_pose(b, *poses[j])
        return bool(si.checkMotion(a, b))

    last = len(poses) - 1
    out, i = [0], 0
    while i < last:
        good, bad, step = None, None, 1
        while True:
            j = min(i + step, last)
            if valid(i, j):
                good, bad = j, None
            elif bad is None:
                bad = j
            if j == last:
                break
            step *= 2
        if good is None:
            return None, poses[i] * np.array([unit, unit, 1.0])
        if bad is not None and bad > good:  # bisect between the farthest pass and the next
            lo, hi = good, bad
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if valid(i, mid):
                    lo = mid
                else:
                    hi = mid
            good = lo
        out.append(good)
        i = good
    return poses[out], poses[-1] * np.array([unit, unit, 1.0])
