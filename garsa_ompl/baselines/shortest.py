"""The yardstick of a navigator: the shortest passage through water deep enough for the ship.

The shortest path from start to goal that keeps the ship's own clearance need (half beam and
margin, m) from every shore and obstacle, in any topology: grid A* on the eroded water of a
window round the passage finds the topology (which side of every island), and the taut string
in that topology (:func:`garsa_ompl.network.taut.shortest_homotopic`, in the water eroded by the
need) makes it exact up to the grid's choice between near-equal topologies. A planned path is
judged by its length against this one's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from ..errors import GarsaError, NoRouteError
from ..network.taut import shortest_homotopic
from ..polyline import arc_length
from ..water.waterway import Waterway
from .grid_astar import GRID_NODES, Window, astar, grid_resolution, rasterise, window_box


@dataclass(frozen=True)
class Passage:
    """The shortest passage: ``xy`` (local m), its ``length_m``, the A* path that found its
    topology and the grid's cell (m)."""

    xy: np.ndarray
    length_m: float
    grid_xy: np.ndarray
    cell_m: float


def shortest_passage(waterway: Waterway, start: tuple[float, float],
                     goal: tuple[float, float], clearance: float, window: Window,
                     guides: Sequence[np.ndarray] = (), nodes: int = GRID_NODES) -> Passage:
    """The shortest passage from ``start`` to ``goal`` (local m) keeping ``clearance`` m in
    ``window`` (which must hold it: every path shorter than the window's string does): the
    shortest of the taut strings in the topologies of grid A*'s path and of each of
    ``guides`` (paths from start to goal that keep the clearance, e.g. a planned route),
    so that a grid too coarse for a narrow passage does not make the yardstick fail."""
    area = shapely.intersection(waterway.water, shapely.buffer(window.polygon(),
                                                              clearance + 1.0))
    region = shapely.buffer(area, -clearance)
    # start and goal may lie a little closer to the shore than the need (at a berth): the
    # region takes them in with a disc each
    ends = shapely.union_all(shapely.buffer(shapely.points([start, goal]), clearance))
    region = shapely.union_all([region, shapely.intersection(area, ends)])
    res = grid_resolution(window_box(window, waterway.water.bounds), nodes)
    tops: list[np.ndarray] = [np.asarray(g, float) for g in guides]
    grid_xy = np.zeros((0, 2))
    try:
        grid = rasterise(waterway, res, clearance, window=window, max_nodes=nodes)
        grid_xy = astar(grid, start, goal, limit_m=window.string_m + 4 * res)
        tops.insert(0, np.vstack([np.asarray(start, float), grid_xy[1:-1],
                                  np.asarray(goal, float)]))
    except GarsaError:  # the grid cannot see the passage: the guides' topologies stand
        pass
    best: np.ndarray | None = None
    for guide in tops:
        taut = shortest_homotopic(region, guide)
        if taut is not None and (best is None or arc_length(taut)[-1] < arc_length(best)[-1]):
            best = taut
    if best is None:
        raise NoRouteError("no passage keeping the clearance was found for the yardstick")
    return Passage(best, float(arc_length(best)[-1]), grid_xy, res)
