"""Baselines for comparison: 8-connected grid A* on the rasterised water, as in the paper.

The grid holds the cells (``res`` m) whose centre lies in water with clearance at least
``min_clearance`` (0: any water, the paper's A*) and, optionally, DWC at least ``min_dwc``
(the shortest path that keeps a given width: the length any method must pay for that
safety, up to the grid); moves go to the 8 neighbours (diagonals cost sqrt 2, and may not cut
a blocked corner); the path is a shortest grid path (the one A* with the octile heuristic
finds; solved by scipy's compiled Dijkstra, bounded by the window's length).

At chart scale a baseline plans where the passage is, as the plan does: a :class:`Window`
is the ellipse with the start and goal as foci that holds the GARSA route (every path no
longer than its string lies inside it), and :func:`grid_resolution` picks the finest cell
that keeps the grid within a node budget. The plain OMPL RRT* baseline is
``geometric.plain_request`` in the same window.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from ..errors import NoRouteError, ParameterError, PointError, ResourceError
from ..field.axis import axis_discs
from ..network.graph import RouteNetwork
from ..water.waterway import Waterway

#: Grid cells (of the window's bounding box) a baseline grid may have: a bool, an index and
#: a few edges each, some 0.3 GB at the limit.
GRID_NODES = 4_000_000
#: The finest baseline cell (m), the paper's A* resolution.
FINEST_CELL_M = 5.0
#: How much longer than the longest path it must hold a window's string is (and + 2 cells).
WINDOW_SLACK = 1.05
#: Erosion radius excess: buffer arcs are chords inside the true circle (quad_segs 16 cuts
#: at most 0.12 % of the radius), so the eroded water is eroded a little more, never less.
_EROSION_EXCESS = 0.002
_EROSION_QUAD_SEGS = 16


@dataclass(frozen=True)
class Window:
    """Where a baseline plans (local m): the ellipse with foci ``start`` and ``goal`` whose
    string (the sum of distances to the foci) is ``string_m``, and its bounding box."""

    start: tuple[float, float]
    goal: tuple[float, float]
    string_m: float

    @classmethod
    def of_passage(cls, start: tuple[float, float], goal: tuple[float, float],
                   through: Sequence[np.ndarray], slack: float = WINDOW_SLACK,
                   margin_m: float = 0.0) -> Window:
        """The ellipse that holds every polyline of ``through`` ((n, 2) m, e.g. the GARSA
        route and path) with its string ``slack`` times theirs plus ``margin_m`` m."""
        s, g = np.asarray(start, float), np.asarray(goal, float)
        string = float(np.linalg.norm(g - s))
        for xy in through:
            xy = np.asarray(xy, float).reshape(-1, 2)
            if len(xy):
                far = np.linalg.norm(xy - s, axis=1) + np.linalg.norm(xy - g, axis=1)
                string = max(string, float(far.max()))
        if not (math.isfinite(string) and slack >= 1.0 and margin_m >= 0.0):
            raise ParameterError("a window needs finite points, slack >= 1 and margin >= 0")
        # never thinner than a metre round the segment from start to goal
        string = max(string * slack + margin_m, float(np.linalg.norm(g - s)) + 1.0)
        return cls((float(s[0]), float(s[1])), (float(g[0]), float(g[1])), string)

    @property
    def axes(self) -> tuple[float, float]:
        """Semi-major and semi-minor axes (m)."""
        c = 0.5 * math.dist(self.start, self.goal)
        a = max(0.5 * self.string_m, c)
        return a, math.sqrt(max(a * a - c * c, 0.0))

    @property
    def box(self) -> tuple[float, float, float, float]:
        """The ellipse's bounding box (xmin, ymin, xmax, ymax), m."""
        a, b = self.axes
        th = math.atan2(self.goal[1] - self.start[1], self.goal[0] - self.start[0])
        hx = math.hypot(a * math.cos(th), b * math.sin(th))
        hy = math.hypot(a * math.sin(th), b * math.cos(th))
        cx, cy = 0.5 * (self.start[0] + self.goal[0]), 0.5 * (self.start[1] + self.goal[1])
        return cx - hx, cy - hy, cx + hx, cy + hy

    def polygon(self, vertices: int = 256) -> shapely.Polygon:
        """The ellipse as a polygon whose edges lie outside the true ellipse (m)."""
        a, b = self.axes
        th = math.atan2(self.goal[1] - self.start[1], self.goal[0] - self.start[0])
        t = np.linspace(0.0, 2 * math.pi, vertices, endpoint=False)
        grow = 1.0 / math.cos(math.pi / vertices)  # vertices on a larger ellipse: edges outside
        ex, ey = a * grow * np.cos(t), b * grow * np.sin(t)
        cx, cy = 0.5 * (self.start[0] + self.goal[0]), 0.5 * (self.start[1] + self.goal[1])
        x = cx + ex * math.cos(th) - ey * math.sin(th)
        y = cy + ex * math.sin(th) + ey * math.cos(th)
        return shapely.Polygon(np.column_stack([x, y]))

    def text(self) -> str:
        """The window as a reader sees it: its axes in km."""
        a, b = self.axes
        return f"{2 * a / 1000:.1f} x {2 * b / 1000:.1f} km ellipse round start and goal"


def grid_resolution(box: tuple[float, float, float, float], nodes: int = GRID_NODES,
                    finest: float = FINEST_CELL_M) -> float:
    """The finest cell (m, at least ``finest``) whose grid over ``box`` (m) has at most
    ``nodes`` cells."""
    w, h = box[2] - box[0], box[3] - box[1]
    if not (w >= 0 and h >= 0 and nodes >= 1 and finest > 0):
        raise ParameterError(f"grid_resolution needs a box, nodes >= 1, finest > 0; got {box}")
    res = max(finest, math.sqrt(max(w * h, 0.0) / nodes))
    while (math.ceil(w / res) + 1) * (math.ceil(h / res) + 1) > nodes:
        res *= 1.01
    return res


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

    def text(self) -> str:
        """Its resolution and size, as a reader sees them."""
        ny, nx = self.free.shape
        return f"{self.res:.3g} m cells, {nx} x {ny} = {nx * ny:,} nodes"


def _eroded(polygon: shapely.Geometry, radius: float) -> shapely.Geometry:
    """The points of ``polygon`` at least ``radius`` m from its boundary, or a subset of them."""
    if radius <= 0:
        return polygon
    return polygon.buffer(-(radius * (1 + _EROSION_EXCESS) + 1e-3),
                          quad_segs=_EROSION_QUAD_SEGS)


def rasterise(waterway: Waterway, res: float, min_clearance: float = 0.0, *,
              min_dwc: float = 0.0, network: RouteNetwork | None = None,
              window: Window | None = None, max_nodes: int = GRID_NODES) -> Grid:
    """The free-cell grid of a waterway at ``res`` m: cells in water with clearance >=
    ``min_clearance`` m and, where ``min_dwc`` > 0, DWC >= ``min_dwc`` m (the DWC of the
    evaluator, from ``network``); within ``window`` (default: the whole water). A grid of
    more than ``max_nodes`` cells is refused with a ResourceError, before it is built."""
    if not (res > 0 and math.isfinite(res)):
        raise ParameterError(f"res must be a positive number of metres, got {res}")
    if min_dwc > 0 and network is None:
        raise ParameterError("min_dwc needs the route network (the DWC comes from its axis)")
    water = waterway.water
    xmin, ymin, xmax, ymax = (water.bounds if window is None
                              else window_box(window, water.bounds))
    nx, ny = int(math.ceil((xmax - xmin) / res)) + 1, int(math.ceil((ymax - ymin) / res)) + 1
    if nx * ny > max_nodes:
        raise ResourceError(f"A*: a {res:g} m grid over {(xmax - xmin) / 1000:.1f} x "
                            f"{(ymax - ymin) / 1000:.1f} km would have {nx * ny:.2g} cells "
                            f"(limit {max_nodes:.2g}); choose a coarser cell or a window")
    if window is not None:
        box = shapely.box(xmin - res, ymin - res, xmax + res, ymax + res)
        water = shapely.intersection(shapely.intersection(water, box), window.polygon())
    gx, gy = np.meshgrid(xmin + res * np.arange(nx), ymin + res * np.arange(ny))
    # clearance >= c  <=>  in the water eroded by c (a little more: conservative)
    free = shapely.contains_xy(_eroded(water, min_clearance), gx, gy)
    if min_dwc > 0:
        assert network is not None
        wide = _in_wide_discs(network, min_dwc, float(xmin), float(ymin), res, free.shape)
        # DWC >= min_dwc: own clearance that large, or inside an axis disc that large
        own = shapely.contains_xy(_eroded(water, min_dwc), gx, gy)
        free &= own | wide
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


def astar(grid: Grid, start: tuple[float, float], goal: tuple[float, float],
          limit_m: float = math.inf) -> np.ndarray:
    """Shortest 8-connected grid path (local m, cell centres, start and goal included), no
    longer than ``limit_m`` m on the grid (a NoRouteError beyond it)."""
    ny, nx = grid.free.shape
    s, g = grid.cell(start), grid.cell(goal)
    for name, (i, j) in (("start", s), ("goal", g)):
        if not (0 <= i < nx and 0 <= j < ny and grid.free[j, i]):
            raise PointError(f"A*: the {name} cell is not free water")
    free = grid.free
    node = np.full(free.shape, -1, dtype=np.int64)
    fj, fi = np.nonzero(free)
    node[fj, fi] = np.arange(len(fj))
    rows, cols, w = [], [], []
    # the four forward moves (the graph is undirected); diagonals need both sides free
    for di, dj in ((1, 0), (0, 1), (1, 1), (-1, 1)):
        i0, i1 = max(0, -di), nx - max(0, di)  # the sources whose target is on the grid
        if i1 <= i0 or ny - dj <= 0:
            continue
        src_free = free[0:ny - dj, i0:i1]
        ok = src_free & free[dj:ny, i0 + di:i1 + di]
        if di and dj:  # the two cells beside a diagonal
            ok &= free[0:ny - dj, i0 + di:i1 + di] & free[dj:ny, i0:i1]
        jj, ii = np.nonzero(ok)
        ii = ii + i0
        rows.append(node[jj, ii])
        cols.append(node[jj + dj, ii + di])
        w.append(np.full(len(jj), math.hypot(di, dj)))
    n = len(fj)
    graph = coo_matrix((np.concatenate(w), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(n, n)).tocsr()
    src, dst = int(node[s[1], s[0]]), int(node[g[1], g[0]])
    limit = limit_m / grid.res if math.isfinite(limit_m) else np.inf
    dist, pred = dijkstra(graph, directed=False, indices=src, return_predecessors=True,
                          limit=limit)
    if not np.isfinite(dist[dst]):
        where = "" if not math.isfinite(limit_m) else f" within {limit_m / 1000:.1f} km"
        raise NoRouteError(f"A*: start and goal are not connected on the grid{where}")
    chain = [dst]
    while chain[-1] != src:
        chain.append(int(pred[chain[-1]]))
    chain.reverse()
    idx = np.asarray(chain)
    pts = np.column_stack([grid.x0 + grid.res * fi[idx], grid.y0 + grid.res * fj[idx]])
    if len(pts) <= 2:
        return np.array([start, goal], dtype=float)
    return np.vstack([np.asarray(start, float), pts[1:-1], np.asarray(goal, float)])


@dataclass(frozen=True)
class GridPath:
    """A bounded grid A* baseline: its path (local m), the grid it ran on and the window."""

    xy: np.ndarray
    grid: Grid
    window: Window

    def text(self) -> str:
        """What ran, where and at what resolution, as the page and the tables print it."""
        return f"{self.grid.text()} in the {self.window.text()}"


def window_box(window: Window, bounds: tuple[float, float, float, float],
               ) -> tuple[float, float, float, float]:
    """The part of ``window``'s box inside ``bounds`` (m), never empty."""
    wx0, wy0, wx1, wy1 = window.box
    xmin, ymin = max(wx0, bounds[0]), max(wy0, bounds[1])
    return xmin, ymin, max(min(wx1, bounds[2]), xmin), max(min(wy1, bounds[3]), ymin)


def bounded_astar(waterway: Waterway, start: tuple[float, float], goal: tuple[float, float],
                  window: Window, min_clearance: float, narrowest: float,
                  nodes: int = GRID_NODES) -> GridPath:
    """Grid A* on the water of ``window`` at the finest cell (>= 5 m) within ``nodes`` cells,
    keeping ``min_clearance`` m; refused up front (ResourceError) where that cell is coarser
    than the free width, 2 (``narrowest`` - ``min_clearance``) m, of the narrowest water the
    passage needs (``narrowest``: the route's least DWC, m)."""
    res = grid_resolution(window_box(window, waterway.water.bounds), nodes)
    free_width = 2.0 * (narrowest - min_clearance)
    if res > free_width:
        raise ResourceError(f"A*: within {nodes:.2g} nodes the grid over the {window.text()} "
                            f"needs {res:.0f} m cells, coarser than the {free_width:.1f} m of "
                            "free width at the passage's narrowest point")
    grid = rasterise(waterway, res, min_clearance, window=window, max_nodes=nodes)
    return GridPath(astar(grid, start, goal, limit_m=window.string_m + 4 * res), grid, window)
