"""The whole medial axis as maximal discs: thinned discs with an R-tree of their boxes, and the
DWC at any point in water (the largest disc that holds it), a lower bound of the true DWC."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from ..errors import ParameterError
from ..network.graph import RouteNetwork
from ..validate import polyline


@dataclass(frozen=True)
class AxisDiscs:
    """Maximal discs of a network's whole medial axis, thinned (see :func:`axis_discs`):
    centres (n, 2) and radii (m), with an R-tree of their boxes."""

    xy: np.ndarray
    r: np.ndarray
    tree: shapely.STRtree

    @classmethod
    def of(cls, network: RouteNetwork, spacing: float) -> AxisDiscs:
        """Sample the axis every ``spacing`` m and keep one disc per cell and radius octave."""
        samples = network.axis.sample(ds=spacing)
        r = samples.r - network.deviation
        keep = r > 0
        xy, r = samples.xy[keep], r[keep]
        cell = np.maximum(spacing, 2.0 ** np.floor(np.log2(np.maximum(r, 1e-9))) / 8.0)
        key_xy = np.floor(xy / cell[:, None]).astype(np.int64)
        octave = np.floor(np.log2(np.maximum(r, 1e-9))).astype(np.int64)
        keys = np.column_stack([octave, key_xy])
        order = np.lexsort((-r, *keys.T[::-1]))
        ks = keys[order]
        first = np.r_[True, np.any(ks[1:] != ks[:-1], axis=1)]
        chosen = order[first]
        xy, r = xy[chosen], r[chosen]
        return cls(xy, r, shapely.STRtree(shapely.box(*disc_boxes(xy, r).T)))


def _axis_discs(network: RouteNetwork, spacing: float) -> AxisDiscs:
    return network.indexes.get(AxisDiscs, round(spacing, 6),
                               lambda: AxisDiscs.of(network, spacing))


def axis_discs(network: RouteNetwork, spacing: float,
                window: tuple[float, float, float, float] | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """Centres (n, 2) and radii (m) of maximal discs of the whole medial axis (pruned branches
    included: a corner's discs are real inscribed circles), thinned to one per
    ``max(spacing, r / 8)`` m cell and per radius octave, and shrunk by the network's
    simplification tolerance so that they lie in the original water; with ``window``
    (xmin, ymin, xmax, ymax), only discs that reach into it."""
    discs = _axis_discs(network, spacing)
    xy, r = discs.xy, discs.r
    if window is not None:
        x0, y0, x1, y1 = window
        near = ((xy[:, 0] + r >= x0) & (xy[:, 0] - r <= x1) & (xy[:, 1] + r >= y0)
                & (xy[:, 1] - r <= y1))
        xy, r = xy[near], r[near]
    return xy, r


def ridge_dwc(network: RouteNetwork, pts: np.ndarray, own: np.ndarray,
              spacing: float = 2.0, chunk: int = 20_000) -> np.ndarray:
    """DWC (m) at points in water: the radius of the largest maximal disc of the medial axis
    (thinned, see :func:`axis_discs`) that contains each point, at least its own clearance
    ``own`` (m). The search is bounded: an R-tree of the discs' boxes gives each point only
    the discs whose box holds it."""
    pts = polyline(pts, "pts", min_points=0)
    try:
        out = np.asarray(own, float).reshape(-1).copy()
    except (TypeError, ValueError):
        raise ParameterError("own must be the points' clearances in metres") from None
    if len(out) != len(pts):
        raise ParameterError(f"own has {len(out)} values for {len(pts)} points")
    if len(pts) == 0:
        return out
    discs = _axis_discs(network, spacing)
    cxy, cr, tree = discs.xy, discs.r, discs.tree
    if len(cr) == 0:
        return out
    for a in range(0, len(pts), chunk):
        p = pts[a:a + chunk]
        who, idx = tree.query(shapely.points(p))
        if len(who) == 0:
            continue
        d2 = (cxy[idx, 0] - p[who, 0]) ** 2 + (cxy[idx, 1] - p[who, 1]) ** 2
        val = np.where(d2 <= cr[idx] ** 2, cr[idx], 0.0)
        best = np.zeros(len(p))
        np.maximum.at(best, who, val)
        out[a:a + chunk] = np.maximum(out[a:a + chunk], best)
    return out


def disc_boxes(xy: np.ndarray, r: np.ndarray) -> np.ndarray:
    return np.column_stack([xy[:, 0] - r, xy[:, 1] - r, xy[:, 0] + r, xy[:, 1] + r])
