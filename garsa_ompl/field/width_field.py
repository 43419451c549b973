"""WidthField: O(1) clearance and DWC at any point, from precomputed tiled grids.

The grids are node grids ``res`` metres apart, stored in square tiles of ``TILE`` cells; only
the tiles a plan needs exist (those the corridor of one route touches, or those of a window
that meet the water), so memory grows with the corridor's area, not with the chart's. Three
quantities, each a 1-Lipschitz function sampled at the nodes:

* **clearance** — the signed distance to the original water boundary (positive in water), from
  the nearest of the boundary segments met by a k-d tree of points sampled every ``res / 2``
  along them (node error <= ``res / 4``), saturated at ``saturation`` m (the field stores
  ``min(c, saturation)``: a plan needs no more, and the search stays local). Between nodes it
  is interpolated bilinearly, within ``error_m = res`` of the true (saturated) clearance
  (bilinear error <= res / sqrt(2) plus node error): the validity checks add ``error_m`` to
  their threshold and are conservative.
* **dwc** — the DWC of the cross-section through a point: the radius of the largest of the
  painted maximal discs that contains it, at least the point's own clearance. The discs are
  those of the corridor's route (or, without a corridor, of the whole medial axis), so the
  value is a lower bound of the true DWC.
* **corridor** (optional) — ``max_k (R_k - |x - c_k|)`` over the corridor discs (centre c_k,
  radius R_k), cut off at ``-band``: exactly the signed distance outside the union of the discs
  and a lower bound of it inside, positive exactly inside.

Scalar calls (:meth:`clearance`, :meth:`dwc`) go through the compiled kernels (O(1), no
allocation); :meth:`clearance_many`, :meth:`dwc_many` and :meth:`corridor_many` are vectorised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely

from ..errors import ParameterError, ResourceError
from ..network.graph import RouteNetwork
from ..validate import of_type
from ..water.waterway import boundary_features
from . import kernels
from .axis import axis_discs, disc_boxes
from .corridor import CorridorDiscs

#: Cells per tile side.
TILE = 32
#: Grid nodes at most (every grid the planner uses is a few float64 values per node: ~60 bytes
#: a node in all, 0.7 GB at this limit).
MAX_NODES = 12_000_000
#: Resolution limits (m) when it is chosen automatically.
RES_MIN, RES_MAX = 0.5, 5.0




@dataclass
class WidthField:
    """Tiled clearance, DWC and (optionally) corridor grids in metres.

    Node ``(i, j)`` is at ``(x0 + i res, y0 + j res)``; tile ``(ti, tj)`` holds nodes
    ``ti T .. ti T + T`` by ``tj T .. tj T + T`` and is stored at ``tiles[tile_index[tj, ti]]``
    (-1: not stored, off the grid).
    """

    x0: float
    y0: float
    res: float
    tile_index: np.ndarray
    clearance_tiles: np.ndarray
    dwc_tiles: np.ndarray
    corridor_tiles: np.ndarray | None = None
    corridor: CorridorDiscs | None = None
    saturation: float = math.inf
    #: grid tiles that share the one stored tile at index 0 (see ``from_network``)
    flat_tiles: int = 0
    _tables: dict[Any, Any] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        self._kernels = kernels

    # -- geometry ---------------------------------------------------------------------------
    @property
    def tile(self) -> int:
        """Cells per tile side."""
        return int(self.clearance_tiles.shape[1]) - 1

    @property
    def error_m(self) -> float:
        """Bound (m) on |interpolated clearance - exact clearance|."""
        return self.res

    @property
    def nodes(self) -> int:
        """Grid nodes stored."""
        return int(self.clearance_tiles.size)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) m of the grid's window."""
        nty, ntx = self.tile_index.shape
        span = self.tile * self.res
        return (self.x0, self.y0, self.x0 + ntx * span, self.y0 + nty * span)

    def node_xy(self) -> tuple[np.ndarray, np.ndarray]:
        """Coordinates (m) of every stored node: two (tiles, T + 1, T + 1) arrays (NaN for
        the shared tile of flat open water, which has no place of its own)."""
        if not self.flat_tiles:
            return _node_xy(self.tile_index, self.tile, self.x0, self.y0, self.res)
        own = np.where(self.tile_index > 0, self.tile_index - 1, -1)
        gx, gy = _node_xy(own, self.tile, self.x0, self.y0, self.res)
        nan = np.full((1, self.tile + 1, self.tile + 1), np.nan)
        return np.concatenate([nan, gx]), np.concatenate([nan, gy])

    def cached(self, key: tuple[Any, ...], make: Any) -> Any:
        """``make()`` once per ``key`` for this field (tables shared by the checkers,
        validators and objectives of several problems on it, e.g. the legs of one plan)."""
        if key not in self._tables:
            self._tables[key] = make()
        return self._tables[key]

    def table(self, values: np.ndarray, params: tuple[float, ...] = (),
              unit: float = 1.0) -> Any:
        """A kernel table (:mod:`garsa_ompl.field.kernels`) of per-node ``values`` shaped like the
        tiles (optionally with a last axis of values per node), for coordinates in units of
        ``unit`` metres (1000: states in km)."""
        return self._kernels.make_table(self.tile_index, values, self.x0 / unit,
                                        self.y0 / unit, self.res / unit, params)

    # -- construction -----------------------------------------------------------------------
    @classmethod
    def from_network(cls, network: RouteNetwork, res: float | None = None,
                     window: tuple[float, float, float, float] | None = None,
                     corridor: CorridorDiscs | None = None,
                     max_nodes: int = MAX_NODES,
                     saturation: float = math.inf,
                     region: Any = None, flat_tiles: bool = False) -> WidthField:
        """The clearance and DWC grids of a network's waterway.

        Parameters
        ----------
        network : the route network.
        res : float, optional
            Node spacing (m); default from the window's area (1-5 m). The field's error
            bound is its resolution.
        window : (xmin, ymin, xmax, ymax), optional
            Metres; default the water's bounds. Only tiles that meet the water are stored,
            with the DWC of the whole medial axis.
        corridor : CorridorDiscs, optional
            Store only the tiles its discs (grown by a band of a few cells) touch, with the
            DWC painted from its discs.
        max_nodes : int
            A grid of more nodes is refused with a :class:`~garsa_ompl.errors.ResourceError`.
        saturation : float
            Clearances (m) above this are stored as this.
        region : shapely polygon, optional
            Without a corridor: store only the tiles that meet it (m), in its bounds (or
            ``window``); the clearances stay those of the whole water.
        flat_tiles : bool
            With a corridor and a finite ``saturation``: tiles whose every node is further
            than the saturation from the shore and that deep in the corridor hold one value
            throughout, and share one stored tile (open water costs no memory). Their nodes
            have no coordinates of their own, so per-node extras (a fairway discount, a
            starboard lane) need a field without them.

        Returns
        -------
        WidthField
            O(1) ``clearance(x, y)`` and ``dwc(x, y)`` (m), vectorised ``*_many``.
        """
        of_type(network, RouteNetwork, "network")
        if not (saturation > 0):
            raise ParameterError(f"saturation must be positive, got {saturation}")
        water = network.waterway.water
        if region is not None and window is None:
            rb, wb = region.bounds, water.bounds
            window = (max(rb[0], wb[0]), max(rb[1], wb[1]), min(rb[2], wb[2]),
                      min(rb[3], wb[3]))
        res, (xmin, ymin, xmax, ymax) = _window(water, res, window, corridor)
        band = 4.0 * res
        span = TILE * res
        x0, y0 = xmin - band, ymin - band
        ntx = max(1, int(math.ceil((xmax + band - x0) / span)))
        nty = max(1, int(math.ceil((ymax + band - y0) / span)))
        used = _used_tiles(water, corridor, x0, y0, res, band, ntx, nty, max_nodes, region)
        # a node lies within c_rad of a disc centre whose clearance is at most dwc + the
        # simplification tolerance: its nearest boundary point is within this reach
        if corridor is not None:
            cxy, c_rad, c_dwc = corridor.xy, corridor.radius + band, corridor.dwc
        else:
            far = _far_corner(np.zeros((nty, ntx)), x0, y0, span)
            cxy, c_dwc = axis_discs(network, res, (x0, y0, *far))
            c_rad = c_dwc
        reach = (float(c_dwc.max() + c_rad.max()) + network.deviation + 2 * res
                 if len(c_dwc) else math.inf)
        window_box = (x0, y0, x0 + ntx * span, y0 + nty * span)
        flat = np.zeros_like(used)
        if corridor is not None and flat_tiles and math.isfinite(saturation):
            flat = _flat_tiles(water, corridor, used, x0, y0, res, band, float(saturation),
                               window_box, reach)
        stored = used & ~flat
        ntiles = int(stored.sum())
        n_nodes = (ntiles + bool(flat.any())) * (TILE + 1) ** 2
        if n_nodes > max_nodes:
            raise _too_big(n_nodes, res)
        tile_index = np.full((nty, ntx), -1, dtype=np.int64)
        tile_index[stored] = np.arange(ntiles)
        # paint the discs: corridor depth (corridor) and the DWC lower bound
        depth, dwc = _paint(tile_index, x0, y0, res, cxy, c_rad, c_dwc,
                            with_depth=corridor is not None)
        gx, gy = _node_xy(tile_index, TILE, x0, y0, res)
        clear, inside = _signed_clearance(water, gx, gy, depth, band, res, window_box,
                                          reach, float(saturation))
        dwc = np.where(inside, np.maximum(dwc, clear), 0.0)
        corridor_tiles = None
        if depth is not None:
            # capped at the saturation: the checks' margin is the least of the shore's
            # (saturated there) and the corridor's, so it does not change, and tiles deep
            # in open water are one value throughout
            corridor_tiles = np.minimum(np.maximum(depth - band, -band), float(saturation))
        n_flat = int(flat.sum())
        if n_flat:
            # every flat tile shares one stored tile: the clearance saturated, the corridor
            # capped, the DWC its lower bound (the clearance)
            one = np.full((1, TILE + 1, TILE + 1), float(saturation))
            clear = np.concatenate([one, clear])
            dwc = np.concatenate([one, dwc])
            if corridor_tiles is not None:
                corridor_tiles = np.concatenate([one, corridor_tiles])
            tile_index[stored] += 1
            tile_index[flat] = 0
        return cls(float(x0), float(y0), res, tile_index, clear, dwc, corridor_tiles, corridor,
                   float(saturation), flat_tiles=n_flat)

    # -- scalar queries (OMPL callbacks) ------------------------------------------------------
    def clearance(self, x: float, y: float) -> float:
        """Interpolated signed clearance (m) at local point (x, y); -inf off the grid."""
        table = self.cached(("clearance",), lambda: self.table(self.clearance_tiles))
        return float(self._kernels.fast.value_at(table, x, y, -math.inf))

    def dwc(self, x: float, y: float) -> float:
        """Interpolated DWC (m) at local point (x, y); 0 off the grid."""
        table = self.cached(("dwc",), lambda: self.table(self.dwc_tiles))
        return float(self._kernels.fast.value_at(table, x, y, 0.0))

    # -- vectorised queries ----------------------------------------------------------------------
    def clearance_many(self, xy: np.ndarray) -> np.ndarray:
        """Interpolated signed clearance (m) at (n, 2) local points; -inf off the grid."""
        return self.sample(self.clearance_tiles, xy, -math.inf)

    def dwc_many(self, xy: np.ndarray) -> np.ndarray:
        """Interpolated DWC (m) at (n, 2) local points; 0 off the grid."""
        return self.sample(self.dwc_tiles, xy, 0.0)

    def corridor_many(self, xy: np.ndarray) -> np.ndarray:
        """Interpolated depth (m) into the corridor at (n, 2) points; < 0 outside."""
        if self.corridor_tiles is None:
            raise ParameterError("this field has no corridor")
        return self.sample(self.corridor_tiles, xy, -math.inf)

    def sample(self, tiles: np.ndarray, xy: np.ndarray, outside: float) -> np.ndarray:
        """Bilinear values of per-node ``tiles`` at (n, 2) points; ``outside`` off the grid."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        t = self.tile
        with np.errstate(invalid="ignore"):
            fx = (xy[:, 0] - self.x0) / self.res
            fy = (xy[:, 1] - self.y0) / self.res
            ok = (fx >= 0) & (fy >= 0)
        i = np.where(ok, fx, 0).astype(np.int64)
        j = np.where(ok, fy, 0).astype(np.int64)
        ti, tj = i // t, j // t
        nty, ntx = self.tile_index.shape
        ok &= (ti < ntx) & (tj < nty)
        k = np.where(ok, self.tile_index[np.minimum(tj, nty - 1), np.minimum(ti, ntx - 1)], -1)
        ok &= k >= 0
        k = np.where(ok, k, 0)
        li, lj = i - ti * t, j - tj * t
        li, lj = np.where(ok, li, 0), np.where(ok, lj, 0)
        tx, ty = fx - i, fy - j
        a, b = tiles[k, lj, li], tiles[k, lj, li + 1]
        c, d = tiles[k, lj + 1, li], tiles[k, lj + 1, li + 1]
        val = (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty
        return np.where(ok, val, outside)


def _window(water: Any, res: float | None, window: tuple[float, float, float, float] | None,
            corridor: CorridorDiscs | None) -> tuple[float, tuple[float, float, float, float]]:
    """A field's resolution (m) and the window (xmin, ymin, xmax, ymax, m) its nodes cover:
    the one given, the corridor's (grown by the band of four cells) or the water's."""
    if window is not None:
        xmin, ymin, xmax, ymax = (float(v) for v in window)
        if not (xmax > xmin and ymax > ymin and all(math.isfinite(v) for v in window)):
            raise ParameterError(f"field window must be (xmin, ymin, xmax, ymax) with "
                                 f"xmin < xmax and ymin < ymax, got {window}")
    elif corridor is not None:
        xmin, ymin, xmax, ymax = corridor.window(0.0)
    else:
        xmin, ymin, xmax, ymax = water.bounds
    if res is None:
        res = float(np.clip(math.sqrt((xmax - xmin) * (ymax - ymin) / 400_000), 1.0, 5.0))
    if not (isinstance(res, (int, float)) and res > 0 and math.isfinite(res)):
        raise ParameterError(f"field resolution must be a positive number of metres, "
                             f"got {res}")
    res = float(res)
    if corridor is not None:
        return res, corridor.window(4.0 * res)
    return res, (xmin, ymin, xmax, ymax)


def _used_tiles(water: Any, corridor: CorridorDiscs | None, x0: float, y0: float, res: float,
                band: float, ntx: int, nty: int, max_nodes: int,
                region: Any = None) -> np.ndarray:
    """Which tiles of the window are stored: those the corridor's discs (grown by ``band``
    m) touch, else those within ``band`` of the water (and of ``region``, where given)."""
    span = TILE * res
    if corridor is not None:
        boxes = disc_boxes(corridor.xy, corridor.radius + band)
        used = np.zeros((nty, ntx), bool)
        _, tiles = _box_tiles(boxes, x0, y0, span, ntx, nty)
        used.ravel()[tiles] = True
        return used
    if ntx * nty > 4 * max_nodes // (TILE * TILE):
        raise _too_big(ntx * nty * (TILE + 1) ** 2, res)
    ti, tj = np.meshgrid(np.arange(ntx), np.arange(nty))
    tb = shapely.box(x0 + ti * span - band, y0 + tj * span - band,
                     x0 + (ti + 1) * span + band, y0 + (tj + 1) * span + band)
    shapely.prepare(water)
    used = np.asarray(shapely.intersects(water, tb))
    if region is not None:
        shapely.prepare(region)
        used &= np.asarray(shapely.intersects(region, tb))
    return used


def _flat_tiles(water: Any, corridor: CorridorDiscs, used: np.ndarray, x0: float, y0: float,
                res: float, band: float, saturation: float,
                window: tuple[float, float, float, float], reach: float) -> np.ndarray:
    """Which used tiles hold one value throughout: their centre is in the water, further than
    ``saturation`` plus the half diagonal (and the distance's error) from the shore, and as
    deep in one corridor disc (the distance is 1-Lipschitz, so every node of the tile is
    saturated in both)."""
    span = TILE * res
    half = 0.5 * math.sqrt(2.0) * span + res  # half the tile's diagonal, and the error
    tj, ti = np.nonzero(used)
    cx, cy = x0 + (ti + 0.5) * span, y0 + (tj + 0.5) * span
    flat = np.zeros_like(used)
    if len(ti) == 0:
        return flat
    # corridor depth at the centres, disc by disc over the tiles in each disc's box
    need = saturation + half
    deep = np.zeros(len(ti), bool)
    rad = corridor.radius
    big = rad > need
    if not big.any():
        return flat
    order = np.argsort(cx)
    xs = cx[order]
    for (dx, dy), r in zip(corridor.xy[big], rad[big], strict=True):
        a, b = np.searchsorted(xs, [dx - r, dx + r])
        k = order[a:b]
        k = k[~deep[k]]
        inside = np.hypot(cx[k] - dx, cy[k] - dy) <= r - need
        deep[k[inside]] = True
    if not deep.any():
        return flat
    k = np.flatnonzero(deep)
    segs = _segments_near(boundary_features(water).segments, window, reach)
    d = _boundary_distance(segs, np.column_stack([cx[k], cy[k]]), res / 2,
                           upper=need + res)
    wet = shapely.contains_xy(water, cx[k], cy[k])
    far = wet & (d >= need)
    flat[tj[k[far]], ti[k[far]]] = True
    return flat


def _signed_clearance(water: Any, gx: np.ndarray, gy: np.ndarray, depth: np.ndarray | None,
                      band: float, res: float, window: tuple[float, float, float, float],
                      reach: float, saturation: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact signed distance (m; > 0 in the water) of every node to the water's boundary,
    saturated at ``saturation``, and which nodes are in the water (both shaped like ``gx``);
    nodes deep in a corridor disc are known to be wet and at least that deep (``depth``),
    which spares their distance queries."""
    px, py = gx.ravel(), gy.ravel()
    segs = _segments_near(boundary_features(water).segments, window, reach)
    dist = np.full(len(px), saturation)
    ask = np.ones(len(px), bool) if depth is None else depth.ravel() - band < saturation
    dist[ask] = _boundary_distance(segs, np.column_stack([px[ask], py[ask]]), res / 2,
                                   upper=saturation)
    if depth is not None:
        inside = depth.ravel() - band > 0.0  # inside a disc that lies in the water
        rest = ~inside
        inside[rest] = shapely.contains_xy(water, px[rest], py[rest])
    else:
        inside = shapely.contains_xy(water, px, py)
    return np.where(inside, dist, -dist).reshape(gx.shape), inside.reshape(gx.shape)


def _too_big(nodes: int, res: float) -> ResourceError:
    return ResourceError(
        f"the planning grid would need {nodes:.2g} nodes at {res:g} m resolution (limit "
        f"{MAX_NODES:.2g})")


def _far_corner(tile_index: np.ndarray, x0: float, y0: float, span: float) -> tuple[float,
                                                                                       float]:
    nty, ntx = tile_index.shape
    return x0 + ntx * span, y0 + nty * span


def _node_xy(tile_index: np.ndarray, t: int, x0: float, y0: float,
             res: float) -> tuple[np.ndarray, np.ndarray]:
    tj, ti = np.nonzero(tile_index >= 0)
    order = np.argsort(tile_index[tj, ti])
    tj, ti = tj[order], ti[order]
    k = np.arange(t + 1)
    xs = x0 + (ti[:, None] * t + k[None, :]) * res
    ys = y0 + (tj[:, None] * t + k[None, :]) * res
    n = len(ti)
    gx = np.broadcast_to(xs[:, None, :], (n, t + 1, t + 1))
    gy = np.broadcast_to(ys[:, :, None], (n, t + 1, t + 1))
    return np.ascontiguousarray(gx), np.ascontiguousarray(gy)




def _box_tiles(boxes: np.ndarray, x0: float, y0: float, span: float, ntx: int,
               nty: int) -> tuple[np.ndarray, np.ndarray]:
    """Every (box, flat tile position) pair where a box overlaps a tile of the window."""
    i0 = np.clip(np.floor((boxes[:, 0] - x0) / span), 0, ntx - 1).astype(np.int64)
    j0 = np.clip(np.floor((boxes[:, 1] - y0) / span), 0, nty - 1).astype(np.int64)
    i1 = np.clip(np.floor((boxes[:, 2] - x0) / span), 0, ntx - 1).astype(np.int64)
    j1 = np.clip(np.floor((boxes[:, 3] - y0) / span), 0, nty - 1).astype(np.int64)
    w, h = i1 - i0 + 1, j1 - j0 + 1
    counts = w * h
    box = np.repeat(np.arange(len(boxes)), counts)
    local = np.arange(int(counts.sum())) - np.repeat(np.cumsum(counts) - counts, counts)
    ww = w[box]
    ti = i0[box] + local % ww
    tj = j0[box] + local // ww
    return box, tj * ntx + ti


def _paint(tile_index: np.ndarray, x0: float, y0: float, res: float, cxy: np.ndarray,
           radius: np.ndarray, dwc: np.ndarray, with_depth: bool,
           chunk: int = 1024) -> tuple[np.ndarray | None, np.ndarray]:
    """Per stored node: ``max_k (radius_k - d_k)`` (if ``with_depth``; -inf where no disc's
    box reaches) and ``max_k dwc_k`` over discs with ``d_k <= min(radius_k, dwc_k)``, over
    the discs' boxes of half side ``radius``."""
    ntiles = int((tile_index >= 0).sum())
    n1 = TILE + 1
    nty, ntx = tile_index.shape
    depth = np.full((ntiles, n1, n1), -np.inf) if with_depth else None
    best = np.zeros((ntiles, n1, n1))
    if len(cxy) == 0:
        return depth, best
    span = TILE * res
    disc, pos = _box_tiles(disc_boxes(cxy, radius), x0, y0, span, ntx, nty)
    tile = tile_index.ravel()[pos]
    keep = tile >= 0
    disc, pos, tile = disc[keep], pos[keep], tile[keep]
    order = np.argsort(tile, kind="stable")
    disc, pos, tile = disc[order], pos[order], tile[order]
    k = np.arange(n1)
    reach2 = np.minimum(radius, dwc) ** 2
    for a in range(0, len(tile), chunk):
        d, p, t = disc[a:a + chunk], pos[a:a + chunk], tile[a:a + chunk]
        xs = x0 + ((p % ntx)[:, None] * TILE + k) * res - cxy[d, 0][:, None]
        ys = y0 + ((p // ntx)[:, None] * TILE + k) * res - cxy[d, 1][:, None]
        d2 = ys[:, :, None] ** 2 + xs[:, None, :] ** 2
        starts = np.flatnonzero(np.r_[True, t[1:] != t[:-1]])
        tiles_here = t[starts]
        val = np.where(d2 <= reach2[d][:, None, None], dwc[d][:, None, None], 0.0)
        best[tiles_here] = np.maximum(best[tiles_here],
                                      np.maximum.reduceat(val, starts, axis=0))
        if depth is not None:
            dep = radius[d][:, None, None] - np.sqrt(d2)
            depth[tiles_here] = np.maximum(depth[tiles_here],
                                           np.maximum.reduceat(dep, starts, axis=0))
    return depth, best










def _segments_near(segments: np.ndarray, window: tuple[float, float, float, float],
                   reach: float) -> np.ndarray:
    """The segments whose box comes within ``reach`` m of ``window`` (all when none does)."""
    if not math.isfinite(reach):
        return segments
    x0, y0, x1, y1 = window
    lo = segments.min(axis=1)
    hi = segments.max(axis=1)
    near = ((hi[:, 0] >= x0 - reach) & (lo[:, 0] <= x1 + reach) & (hi[:, 1] >= y0 - reach)
            & (lo[:, 1] <= y1 + reach))
    return segments[near] if near.any() else segments


def _boundary_distance(segments: np.ndarray, pts: np.ndarray, h: float, k: int = 4,
                       chunk: int = 500_000, upper: float = math.inf) -> np.ndarray:
    """Distance (m) from ``pts`` to the nearest of ``segments``, via a k-d tree of points
    every ``h`` m along them (exact when the nearest segment has a sample among the k
    nearest; otherwise within h / 2), saturated at ``upper`` m."""
    from scipy.spatial import cKDTree  # here, not at import: 0.2 s that plan() preloads

    a, b = segments[:, 0], segments[:, 1]
    seg_len = np.linalg.norm(b - a, axis=1)
    n = np.maximum(1, np.ceil(seg_len / h)).astype(np.int64)
    sid = np.repeat(np.arange(len(segments)), n + 1)
    start = np.repeat(np.r_[0, np.cumsum(n + 1)[:-1]], n + 1)
    t = (np.arange(len(sid)) - start) / np.repeat(n, n + 1)
    samples = a[sid] + t[:, None] * (b - a)[sid]
    tree = cKDTree(samples)
    kk = min(k, len(samples))
    out = np.empty(len(pts))
    for c in range(0, len(pts), chunk):
        p = pts[c:c + chunk]
        bound = upper + h if math.isfinite(upper) else math.inf
        dk, j = tree.query(p, k=kk, workers=-1, distance_upper_bound=bound)
        j = np.asarray(j).reshape(len(p), kk)
        missing = j >= len(samples)  # fewer than k samples within the bound
        # a point with no sample within the bound is at least the bound away: saturated
        near = np.flatnonzero(~missing.all(axis=1))
        out[c:c + chunk] = upper
        j, missing, p = j[near], missing[near], p[near]
        s = sid[np.where(missing, 0, j)]
        sa, sd = a[s], (b - a)[s]
        rel = p[:, None, :] - sa
        tt = np.clip(np.einsum("nkj,nkj->nk", rel, sd) / np.maximum(
            np.einsum("nkj,nkj->nk", sd, sd), 1e-300), 0.0, 1.0)
        diff = rel - tt[..., None] * sd
        dist = np.sqrt(np.einsum("nkj,nkj->nk", diff, diff))
        out[c + near] = np.where(missing, upper, dist).min(axis=1)
    return np.minimum(out, upper)
