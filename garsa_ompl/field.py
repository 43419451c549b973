"""WidthField: O(1) clearance and DWC at any point, from precomputed grids.

Two grids over the waterway (or a window of it), ``res`` metres apart:

* **clearance** — the exact signed distance to the water boundary at every grid node
  (positive in water), from the nearest of the boundary segments met by a k-d tree of points
  sampled every ``res / 2`` along them. Between nodes it is interpolated bilinearly. The
  distance is 1-Lipschitz, so the interpolated value is within ``error_m = res`` of the true
  clearance (bilinear error <= res / sqrt(2) plus node error <= res / 4): validity checks add
  ``error_m`` to their threshold and are conservative.
* **dwc** — the DWC of the cross-section through a point: the radius of the largest inscribed
  circle that contains it, over the maximal discs of the whole medial axis (every ``res`` m,
  painted onto the grid), at least the point's own clearance. On the ridge it is the ridge's
  clearance W(s), except where a wider part's disc also contains the point (at junctions and
  where a channel widens quickly): there the larger circle counts.

Scalar calls (:meth:`clearance`, :meth:`dwc`) are pure-Python bilinear lookups on lists (no
numpy, no allocation: a few hundred nanoseconds, for OMPL callbacks); :meth:`clearance_many`
and :meth:`dwc_many` are vectorised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import shapely
from scipy.ndimage import binary_dilation
from scipy.spatial import cKDTree

from .errors import ParameterError
from .waterway import boundary_features

if TYPE_CHECKING:
    from .network import RouteNetwork

#: Grid nodes aimed at when no resolution is given (res between 1 and 5 m).
DEFAULT_NODES = 400_000
#: Grid nodes at most this many (a 32 MB float32 grid pair); res grows to stay under it.
MAX_NODES = 4_000_000


@dataclass
class WidthField:
    """Clearance and DWC grids (metres) with origin ``(x0, y0)`` and spacing ``res``."""

    x0: float
    y0: float
    res: float
    nx: int
    ny: int
    clearance_grid: np.ndarray
    dwc_grid: np.ndarray

    def __post_init__(self) -> None:
        self._c = self.clearance_grid.ravel().tolist()
        self._w = self.dwc_grid.ravel().tolist()
        self._inv = 1.0 / self.res

    @property
    def error_m(self) -> float:
        """Bound (m) on |interpolated clearance - exact clearance|."""
        return self.res

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return (self.x0, self.y0, self.x0 + (self.nx - 1) * self.res,
                self.y0 + (self.ny - 1) * self.res)

    # -- construction -----------------------------------------------------------------------
    @classmethod
    def from_network(cls, network: RouteNetwork, res: float | None = None,
                     window: tuple[float, float, float, float] | None = None) -> WidthField:
        """Grids for a network's waterway; ``window`` (xmin, ymin, xmax, ymax, m) limits them."""
        water = network.waterway.water
        xmin, ymin, xmax, ymax = window if window is not None else water.bounds
        if res is None:
            res = float(np.clip(math.sqrt((xmax - xmin) * (ymax - ymin) / DEFAULT_NODES), 1.0,
                                5.0))
        if not (res > 0 and math.isfinite(res)):
            raise ParameterError(f"field resolution must be positive, got {res}")
        while (xmax - xmin) * (ymax - ymin) / res**2 > MAX_NODES:
            res *= 1.25
        pad = 3 * res
        x0, y0 = xmin - pad, ymin - pad
        nx = int(math.ceil((xmax - xmin + 2 * pad) / res)) + 1
        ny = int(math.ceil((ymax - ymin + 2 * pad) / res)) + 1
        gx, gy = np.meshgrid(x0 + res * np.arange(nx), y0 + res * np.arange(ny))
        inside = shapely.contains_xy(water, gx, gy)
        near = binary_dilation(inside, iterations=3) | inside
        px, py = gx[near], gy[near]
        pts = np.column_stack([px, py])
        dist = _boundary_distance(boundary_features(water).segments, pts, res / 2)
        clear = np.full((ny, nx), -3.0 * res)
        clear[near] = np.where(inside[near], dist, -dist)
        # DWC: paint every maximal disc of the ridge (every ``res`` m) with its radius; keep
        # the largest at each node, and at least the node's own clearance.
        dwc = np.where(inside, np.maximum(clear, 0.0), 0.0)
        cx, cy, cr = _ridge_discs(network, res)
        for x, y, r in zip(cx.tolist(), cy.tolist(), cr.tolist(), strict=True):
            i0 = max(int((x - r - x0) / res), 0)
            i1 = min(int((x + r - x0) / res) + 2, nx)
            j0 = max(int((y - r - y0) / res), 0)
            j1 = min(int((y + r - y0) / res) + 2, ny)
            if i0 >= i1 or j0 >= j1:
                continue
            dx = x0 + res * np.arange(i0, i1) - x
            dy = y0 + res * np.arange(j0, j1) - y
            disc = dy[:, None] ** 2 + dx[None, :] ** 2 <= r * r
            block = dwc[j0:j1, i0:i1]
            np.maximum(block, np.where(disc, r, 0.0), out=block)
        dwc[~inside] = 0.0
        return cls(float(x0), float(y0), float(res), nx, ny, clear.astype(np.float64), dwc)

    # -- scalar queries (OMPL callbacks) ------------------------------------------------------
    def clearance(self, x: float, y: float) -> float:
        """Interpolated signed clearance (m) at local point (x, y); -inf off the grid."""
        return self._bilinear(self._c, x, y)

    def dwc(self, x: float, y: float) -> float:
        """Interpolated DWC (m) at local point (x, y); 0 off the grid."""
        v = self._bilinear(self._w, x, y)
        return 0.0 if v == -math.inf else v

    def _bilinear(self, grid: list[float], x: float, y: float) -> float:
        fx = (x - self.x0) * self._inv
        fy = (y - self.y0) * self._inv
        i = int(fx)
        j = int(fy)
        if fx < 0.0 or fy < 0.0 or i >= self.nx - 1 or j >= self.ny - 1:
            return -math.inf
        tx = fx - i
        ty = fy - j
        k = j * self.nx + i
        a = grid[k]
        b = grid[k + 1]
        c = grid[k + self.nx]
        d = grid[k + self.nx + 1]
        return (a + (b - a) * tx) * (1.0 - ty) + (c + (d - c) * tx) * ty

    # -- vectorised queries ----------------------------------------------------------------------
    def clearance_many(self, xy: np.ndarray) -> np.ndarray:
        """Interpolated signed clearance (m) at (n, 2) local points; -inf off the grid."""
        return self._bilinear_many(self.clearance_grid, xy, -math.inf)

    def dwc_many(self, xy: np.ndarray) -> np.ndarray:
        """Interpolated DWC (m) at (n, 2) local points; 0 off the grid."""
        return self._bilinear_many(self.dwc_grid, xy, 0.0)

    def _bilinear_many(self, grid: np.ndarray, xy: np.ndarray, outside: float) -> np.ndarray:
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        fx = (xy[:, 0] - self.x0) * self._inv
        fy = (xy[:, 1] - self.y0) * self._inv
        i = np.floor(fx).astype(np.int64)
        j = np.floor(fy).astype(np.int64)
        ok = (i >= 0) & (j >= 0) & (i < self.nx - 1) & (j < self.ny - 1)
        ic, jc = np.where(ok, i, 0), np.where(ok, j, 0)
        tx, ty = fx - ic, fy - jc
        a, b = grid[jc, ic], grid[jc, ic + 1]
        c, d = grid[jc + 1, ic], grid[jc + 1, ic + 1]
        val = (a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty
        return np.where(ok, val, outside)


def _ridge_discs(network: RouteNetwork, spacing: float) -> tuple[np.ndarray, np.ndarray,
                                                                  np.ndarray]:
    """Centres (x, y) and radii (m) of the maximal discs of the whole medial axis (pruned
    branches included: a corner's discs are real inscribed circles), ``spacing`` m apart."""
    samples = network.axis.sample(ds=spacing)
    keep = samples.r > 0
    return samples.xy[keep, 0], samples.xy[keep, 1], samples.r[keep]


def ridge_dwc(network: RouteNetwork, pts: np.ndarray, own: np.ndarray,
              spacing: float = 2.0) -> np.ndarray:
    """DWC (m) at points in water: the radius of the largest maximal disc of the medial axis
    (discs every ``spacing`` m) that contains each point, at least its own clearance ``own``
    (m)."""
    pts = np.asarray(pts, float).reshape(-1, 2)
    out = np.asarray(own, float).copy()
    if len(pts) == 0:
        return out
    cx, cy, cr = _ridge_discs(network, spacing)
    tree = cKDTree(np.column_stack([cx, cy]))
    hits = tree.query_ball_point(pts, float(cr.max()), workers=-1)
    counts = np.array([len(h) for h in hits])
    if counts.sum() == 0:
        return out
    who = np.repeat(np.arange(len(pts)), counts)
    idx = np.concatenate([np.asarray(h, dtype=np.int64) for h in hits if len(h)])
    d2 = (cx[idx] - pts[who, 0]) ** 2 + (cy[idx] - pts[who, 1]) ** 2
    val = np.where(d2 <= cr[idx] ** 2, cr[idx], 0.0)
    best = np.zeros(len(pts))
    np.maximum.at(best, who, val)
    return np.maximum(out, best)


def _boundary_distance(segments: np.ndarray, pts: np.ndarray, h: float, k: int = 4) -> np.ndarray:
    """Distance (m) from ``pts`` to the nearest of ``segments``, via a k-d tree of points
    every ``h`` m along them (exact when the nearest segment has a sample among the k
    nearest; otherwise within h / 2)."""
    a, b = segments[:, 0], segments[:, 1]
    seg_len = np.linalg.norm(b - a, axis=1)
    n = np.maximum(1, np.ceil(seg_len / h)).astype(np.int64)
    sid = np.repeat(np.arange(len(segments)), n + 1)
    start = np.repeat(np.r_[0, np.cumsum(n + 1)[:-1]], n + 1)
    t = (np.arange(len(sid)) - start) / np.repeat(n, n + 1)
    samples = a[sid] + t[:, None] * (b - a)[sid]
    kk = min(k, len(samples))
    _, j = cKDTree(samples).query(pts, k=kk, workers=-1)
    s = sid[np.asarray(j).reshape(len(pts), kk)]
    sa, sd = a[s], (b - a)[s]
    rel = pts[:, None, :] - sa
    tt = np.clip(np.einsum("nkj,nkj->nk", rel, sd) / np.maximum(
        np.einsum("nkj,nkj->nk", sd, sd), 1e-300), 0.0, 1.0)
    diff = rel - tt[..., None] * sd
    return np.sqrt(np.einsum("nkj,nkj->nk", diff, diff)).min(axis=1)
