"""Baselines for comparison: 8-connected grid A* on the rasterised water, as in the paper.

The grid holds the cells (``res`` m) whose centre lies in water with clearance at least
``min_clearance`` (0: any water, the paper's A*) and, optionally, DWC at least ``min_dwc``
(the shortest path that keeps a given width: the length any method must pay for that
safety, up to the grid); moves go to the 8 neighbours (diagonals cost sqrt 2, and may not cut
a blocked corner); the octile distance is the admissible heuristic, so the path is a shortest
grid path. The plain OMPL RRT* baseline is ``plan(..., objective="length", corridor=False)``.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np
import shapely

from ..errors import NoRouteError, ParameterError, PointError
from ..field.width_field import axis_discs
from ..network.graph import RouteNetwork
from ..water.waterway import Waterway

_MOVES = [(1, 0, 1.0), (-1, 0, 1.0), (0, 1, 1.0), (0, -1, 1.0),
          (1, 1, math.sqrt(2)), (1, -1, math.sqrt(2)), (-1, 1, math.sqrt(2)),
          (-1, -1, math.sqrt(2))]


@dataclass(frozen=True)
class Grid:
    """Free cells of a raster: ``free[j, i]`` for the cell centred at (x0 + i res, y0 + j res)."""

    free: np.ndarray
    x0: float
    y0: float
    res: float

    def cell(self, xy: tuple[float, float]) -> tuple[int, int]:
        return (int(round((xy[0] - self.x0) / self.res)), int(round((xy[1] - self.y0) / self.res)))

    def centre(self, i: int, j: int) -> tuple[float, float]:
        return self.x0 + i * self.res, self.y0 + j * self.res


def rasterise(waterway: Waterway, res: float, min_clearance: float = 0.0, *,
              min_dwc: float = 0.0, network: RouteNetwork | None = None) -> Grid:
    """The free-cell grid of a waterway at ``res`` m: cells in water with clearance >=
    ``min_clearance`` m and, where ``min_dwc`` > 0, DWC >= ``min_dwc`` m (the DWC of the
    evaluator, from ``network``)."""
    if not (res > 0 and math.isfinite(res)):
        raise ParameterError(f"res must be a positive number of metres, got {res}")
    if min_dwc > 0 and network is None:
        raise ParameterError("min_dwc needs the route network (the DWC comes from its axis)")
    xmin, ymin, xmax, ymax = waterway.water.bounds
    nx, ny = int(math.ceil((xmax - xmin) / res)) + 1, int(math.ceil((ymax - ymin) / res)) + 1
    gx, gy = np.meshgrid(xmin + res * np.arange(nx), ymin + res * np.arange(ny))
    free = shapely.contains_xy(waterway.water, gx, gy)
    if min_clearance > 0 or min_dwc > 0:
        idx = np.flatnonzero(free)
        pts = np.column_stack([gx.ravel()[idx], gy.ravel()[idx]])
        d = waterway.boundary_distance(pts[:, 0], pts[:, 1])
        blocked = d < min_clearance
        if min_dwc > 0:
            assert network is not None
            wide = _in_wide_discs(network, min_dwc, float(xmin), float(ymin), res, free.shape)
            # DWC >= min_dwc: own clearance that large, or inside an axis disc that large
            blocked |= (d < min_dwc) & ~wide.ravel()[idx]
        flat = free.ravel()
        flat[idx[blocked]] = False
        free = flat.reshape(free.shape)
    return Grid(free, float(xmin), float(ymin), float(res))


def _in_wide_discs(network: RouteNetwork, radius: float, x0: float, y0: float, res: float,
                   shape: tuple[int, ...]) -> np.ndarray:
    """Grid mask of the nodes inside a maximal disc of the medial axis of radius >= ``radius``
    (the discs ``ridge_dwc`` uses, painted disc by disc over their bounding boxes)."""
    cxy, cr = axis_discs(network, 2.0)
    cx, cy = cxy[:, 0], cxy[:, 1]
    keep = cr >= radius
    out = np.zeros(shape, bool)
    ny, nx = shape
    for x, y, r in zip(cx[keep].tolist(), cy[keep].tolist(), cr[keep].tolist(), strict=True):
        i0, i1 = max(0, int(math.ceil((x - r - x0) / res))), min(nx, int((x + r - x0) / res) + 1)
        j0, j1 = max(0, int(math.ceil((y - r - y0) / res))), min(ny, int((y + r - y0) / res) + 1)
        if i0 >= i1 or j0 >= j1:
            continue
        dx = x0 + res * np.arange(i0, i1) - x
        dy = y0 + res * np.arange(j0, j1) - y
        out[j0:j1, i0:i1] |= dy[:, None] ** 2 + dx[None, :] ** 2 <= r * r
    return out


def astar(grid: Grid, start: tuple[float, float], goal: tuple[float, float]) -> np.ndarray:
    """Shortest 8-connected grid path (local m, cell centres, start and goal included)."""
    ny, nx = grid.free.shape
    s, g = grid.cell(start), grid.cell(goal)
    for name, (i, j) in (("start", s), ("goal", g)):
        if not (0 <= i < nx and 0 <= j < ny and grid.free[j, i]):
            raise PointError(f"A*: the {name} cell is not free water")
    free = grid.free
    gi, gj = g
    best = {s: 0.0}
    parent: dict[tuple[int, int], tuple[int, int]] = {}
    heap = [(_octile(s, g), 0.0, s)]
    closed = set()
    while heap:
        _, cost, cur = heapq.heappop(heap)
        if cur in closed:
            continue
        if cur == g:
            break
        closed.add(cur)
        ci, cj = cur
        for di, dj, step in _MOVES:
            ni, nj = ci + di, cj + dj
            if not (0 <= ni < nx and 0 <= nj < ny) or not free[nj, ni]:
                continue
            if di and dj and not (free[cj, ni] and free[nj, ci]):
                continue  # no corner cutting
            nc = cost + step
            nxt = (ni, nj)
            if nc < best.get(nxt, math.inf):
                best[nxt] = nc
                parent[nxt] = cur
                heapq.heappush(heap, (nc + _octile(nxt, (gi, gj)), nc, nxt))
    else:  # the heap ran dry before the goal was reached
        raise NoRouteError("A*: start and goal are not connected on the grid")
    cells = [g]
    while cells[-1] != s:
        cells.append(parent[cells[-1]])
    cells.reverse()
    pts = [grid.centre(i, j) for i, j in cells]
    return np.array([start, *pts[1:-1], goal], dtype=float) if len(pts) > 2 else np.array(
        [start, goal], dtype=float)


def _octile(a: tuple[int, int], b: tuple[int, int]) -> float:
    dx, dy = abs(a[0] - b[0]), abs(a[1] - b[1])
    return (dx + dy) + (math.sqrt(2) - 2) * min(dx, dy)
