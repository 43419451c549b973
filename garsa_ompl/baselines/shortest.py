"""The yardstick of a navigator: the shortest passage through water deep enough for the ship.

The shortest path from start to goal that keeps the ship's own clearance need (half beam and
margin, m) from every shore and obstacle, in any topology: grid A* on the eroded water of a
window round the passage finds the topology (which side of every island), and the taut string
in that topology (:func:`garsa_ompl.network.taut.shortest_homotopic`, in the water eroded by the
need) makes it exact up to the grid's choice between near-equal topologies. A planned path is
judged by its length against this one's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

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
                     nodes: int = GRID_NODES) -> Passage:
    """The shortest passage from ``start`` to ``goal`` (local m) keeping ``clearance`` m in
    ``window`` (which must hold it: every path shorter than the window's string does)."""
    res = grid_resolution(window_box(window, waterway.water.bounds), nodes)
    grid = rasterise(waterway, res, clearance, window=window, max_nodes=nodes)
    found = astar(grid, start, goal, limit_m=window.string_m + 4 * res)
    guide = np.vstack([np.asarray(start, float), found[1:-1], np.asarray(goal, float)])
    area = shapely.intersection(waterway.water, shapely.buffer(window.polygon(),
                                                              clearance + 1.0))
    region = shapely.buffer(area, -clearance)
    # start and goal may lie a little closer to the shore than the need (at a berth): the
    # region takes them in with a disc each
    ends = shapely.union_all(shapely.buffer(shapely.points([start, goal]), clearance))
    region = shapely.union_all([region, shapely.intersection(area, ends)])
    taut = shortest_homotopic(region, guide)
    xy = guide if taut is None else taut
    return Passage(xy, float(arc_length(xy)[-1]), found, res)
