"""The route's taut strings: the shortest paths in the route's own channel that keep a
clearance, the candidates a plan's answer is judged against.

Where the water keeps the clearance the route offers, the objective is length alone, so the
best path there is the taut string, not a line round the ridge. For a few clearance levels
(the plan's floor, the clearance the route offers, xi), the region is the route's corridor
(its inscribed discs at full radius, the ship's half beam off, less the field's tolerance)
where the water keeps that clearance (:func:`garsa_ompl.network.taut.channel_region`), and the
candidate is the shortest path homotopic to the route in it
(:func:`garsa_ompl.network.taut.shortest_homotopic`). Start and goal may lie closer to the
shore than a level: the route's own line joins them to the region. Each level is checked by
the motion checks before it counts; the plan keeps whichever candidate costs least.
"""

from __future__ import annotations

import numpy as np

from ..field.corridor import CorridorDiscs
from ..field.width_field import WidthField
from ..network.graph import RouteNetwork
from ..network.taut import channel_region, shortest_homotopic, with_ends

#: Margin (m) beyond a level's clearance, and beyond the field's tolerance twice over.
LEVEL_SLACK_M = 0.5


def levels(required: float, offered: float, xi: float, error_m: float) -> list[float]:
    """The clearance levels (m) of the taut candidates: what every state keeps, what the route
    offers, xi; each grown by the field's tolerance twice (the checks' and the
    interpolation's) and a little slack, duplicates dropped, smallest first."""
    out: list[float] = []
    for t in sorted({required, offered, xi}):
        level = t + 2.0 * error_m + LEVEL_SLACK_M
        if not out or level > out[-1] + error_m:
            out.append(level)
    return out


def taut_candidates(network: RouteNetwork, guide: np.ndarray, discs: CorridorDiscs,
                    field: WidthField, clearances: list[float]) -> list[np.ndarray]:
    """The taut string of the route (``guide``, local m, its polyline from start to goal) in
    its corridor ``discs`` at each of ``clearances`` (m) where the route's line lies in that
    region (start and goal joined by the line itself); the corridor is shrunk by the field's
    tolerance twice, so the strings pass the corridor checks too."""
    water = network.waterway.water
    out = []
    for t in clearances:
        region = channel_region(water, discs.xy, discs.radius, t,
                                margin=2.0 * field.error_m + LEVEL_SLACK_M)
        if region.is_empty:
            continue
        region = with_ends(region, guide)
        path = shortest_homotopic(region, guide)
        if path is not None and len(path) >= 2:
            out.append(path)
    return out
