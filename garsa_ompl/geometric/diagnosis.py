"""Why a plan failed where more time would not help: the ends that cannot turn onto or off the
route at their headings, the bend a turning radius cannot follow, the narrowest point that
leaves the ship no room; each in one line, with what would help."""

from __future__ import annotations

import numpy as np

from ..base.spaces import set_pose
from ..field.width_field import WidthField
from ..network.graph import RouteNetwork
from ..network.routes import Route, route_limit
from ..water.waterway import Waterway
from .garsa import (
    route_candidates,
    route_curve_search,
)
from .legs import heading_reach, leg_setup, traffic_near
from .request import UNIT, PlanRequest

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
    with leg_setup(field, None, request.ship, required, request.corridor, request.headings,
                   traffic_near(network, field), request.reverse,
                   request.obstacles) as problem:
        poses = route_candidates(guide, heading_reach(request.ship), UNIT)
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
                                              request.headings[1], UNIT,
                                              heading_reach(request.ship))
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
