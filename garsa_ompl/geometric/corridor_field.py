"""The width field a plan runs on: the route's corridor discs at a resolution chosen from the
clearance the route offers (a grid over the node limit retried coarser within bounds, then
refused), or the whole water within a window for the plain baselines."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import ResourceError
from ..field.corridor import CorridorDiscs
from ..field.width_field import RES_MAX, RES_MIN, WidthField
from ..network.graph import RouteNetwork
from ..network.routes import Route
from ..polyline import densify
from ..ship import ShipProfile


def plan_resolution(c_offer: float, spare: float) -> float:
    """Field resolution (m) for a plan: a tenth of the clearance the route offers, and at most
    half the ``spare`` clearance (m) start and goal have beyond the required one, within
    [RES_MIN, RES_MAX]."""
    return float(np.clip(min(c_offer / 10.0, max(spare, 0.0) / 2.0), RES_MIN, RES_MAX))


def open_resolution(route_min_dwc: float, spare: float) -> float:
    """The coarsest resolution (m) a plan in open water may fall back to: a tenth of the
    route's narrowest DWC (not capped at xi) and at most half the ``spare`` clearance (m)
    start and goal have beyond the required one. In a sea whose shores are kilometres away
    the grid's size is the shores' length, not the precision the passage needs."""
    return float(max(0.0, min(route_min_dwc / 10.0, spare / 2.0)))


#: Clearance (in field resolutions, beyond xi or the required clearance) the plan's field
#: saturates at: the objective and the checks are flat beyond it.
SATURATION_CELLS = 6


def corridor_cap(xi: float, ship: ShipProfile) -> float:
    """The corridor discs' radius cap (m): none. The corridor is the route's whole channel
    (every inscribed disc at its full radius), so that in wide water the path can take the
    shortest line the clearance allows instead of a band round the ridge; the field's tiles
    in open water are flat (one shared tile), so memory follows the shore, not the channel."""
    return math.inf


def plan_field(network: RouteNetwork, route: Route, ship: ShipProfile, xi: float, res: float,
                use_corridor: bool, fixed: bool, c_offer: float, required: float,
                window: Any = None, flat: bool = True, open_res: float = 0.0
                ) -> tuple[WidthField, CorridorDiscs | None]:
    """The width field of a plan: the route's corridor (or the whole waterway); a grid over
    the node limit is retried at coarser resolutions while the resolution stays within a
    quarter of the clearance the route offers and RES_MAX (or within ``open_res``, m, where
    that is coarser: :func:`open_resolution`), then refused; without the
    corridor, only its tiles meeting the ``window`` polygon (m) are stored."""
    limit = res if fixed else max(res, min(RES_MAX, c_offer / 4.0), open_res)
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
                                               corridor_cap(xi, ship), res,
                                               clearance=own)
                return WidthField.from_network(network, res=res, corridor=discs,
                                               saturation=saturation, flat_tiles=flat), discs
            return WidthField.from_network(network, res=res, region=window,
                                           saturation=saturation), None
        except ResourceError as exc:
            if res * 1.5 > limit:
                raise ResourceError(f"{exc}: {_coarser(use_corridor, fixed, res, c_offer)}"
                                    ) from None
            res *= 1.5


def _coarser(use_corridor: bool, fixed: bool, res: float, c_offer: float) -> str:
    """What would let a plan's grid fit, in the options a user has."""
    if fixed:
        return "a coarser field resolution (field_res) would fit it"
    if not use_corridor:
        return "plan in the route's corridor (leave out --no-corridor), which stores only " \
               "the tiles round the route"
    if res < c_offer / 10.0 - 1e-9:
        return (f"the resolution is {res:g} m because start or goal keeps little clearance "
                "beyond the ship's need (half the spare sets it): start and goal further from "
                "the shore, or a smaller --margin or --keep, make it coarser")
    return "plan a shorter passage (its corridor holds too much water near the shore)"
