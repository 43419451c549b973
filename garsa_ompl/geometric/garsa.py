"""The GARSA answer, one implementation for :func:`~garsa_ompl.geometric.plan.plan` and
:class:`~garsa_ompl.geometric.garsa_planner.GarsaPlanner`: the best-ranked route the ship fits,
and that route as a polyline whose legs pass the motion checks."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import NoRouteError
from ..network.graph import RouteNetwork
from ..network.routes import Route, assess, route_limit
from ..ship import ShipProfile
from .simplification import valid_simplification

#: Douglas-Peucker tolerance (m) the route's polyline starts from (halved until valid).
ROUTE_TOLERANCE_M = 20.0


def ship_route(network: RouteNetwork, start: tuple[float, float], goal: tuple[float, float],
               ship: ShipProfile, xi: float, max_routes: int) -> Route:
    """The SPI-best of the ``max_routes`` shortest routes from ``start`` to ``goal`` (local m)
    whose min DWC is at least the ship's ``min_clearance`` (m); a NoRouteError when none is."""
    routes = assess(network, start, goal, xi=xi, max_routes=max_routes).routes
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
