"""Exact medial axis of the water with its clearance radius: the dynamic width characteristic.

The ridge of a waterway, where the paper's virtual ship is equidistant to two boundary elements,
is the set of interior *primary* edges of the Voronoi diagram of the boundary's line features
(segments) and point features (their endpoints). Boost.Polygon's segment Voronoi (through
``pyvoronoi``) builds it exactly on an integer grid (1 mm by default). Every edge is then sampled
in closed form, vectorised over all edges:

* segment-segment and point-point edges are straight; the clearance (the radius of the largest
  inscribed circle centred there, i.e. the DWC) is the distance to either site;
* point-segment edges are parabolic arcs ``w = (u**2 + h**2) / (2 h)`` in the frame of the
  segment's line, with ``h`` the distance from the point to that line; the clearance is ``w``.

So the DWC at every sample is exact to floating point, and samples are at most ``ds`` metres
apart along the curve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pyvoronoi
import shapely
from shapely.geometry import MultiPolygon, Polygon

from .errors import GeometryError, ParameterError
from .waterway import boundary_features

# Boost.Polygon's input coordinates are 32-bit integers: keep |coordinate| below 2**30.
_MAX_INT_EXTENT = float(2**30)

_CAT_START_POINT = 1
_CAT_END_POINT = 2


@dataclass(frozen=True)
class MedialAxis:
    """Interior primary Voronoi edges of the boundary, sampled with their exact clearance.

    All lengths in metres, local CRS. Edge ``e`` runs from vertex ``edge_uv[e, 0]`` to
    ``edge_uv[e, 1]``; its samples are ``sample_xy[sample_offset[e]:sample_offset[e + 1]]``
    (both end vertices included) with clearance ``sample_r`` (the DWC on the ridge).
    """

    vertex_xy: np.ndarray
    vertex_r: np.ndarray
    edge_uv: np.ndarray
    edge_length: np.ndarray
    edge_curved: np.ndarray
    sample_offset: np.ndarray
    sample_xy: np.ndarray
    sample_r: np.ndarray
    ds: float
    grid_m: float
    n_segments: int

    @property
    def n_edges(self) -> int:
        return int(self.edge_uv.shape[0])

    def edge_samples(self, e: int) -> tuple[np.ndarray, np.ndarray]:
        """Samples (k, 2) and clearances (k,) of edge ``e`` from its first to its last vertex."""
        a, b = self.sample_offset[e], self.sample_offset[e + 1]
        return self.sample_xy[a:b], self.sample_r[a:b]

    def segments(self, mask: np.ndarray | None = None) -> np.ndarray:
        """The sampled axis as (n, 2, 2) straight pieces, optionally only for edges in ``mask``."""
        edge_of = np.repeat(np.arange(self.n_edges), np.diff(self.sample_offset))
        last = np.r_[self.sample_offset[1:] - 1]
        not_last = np.ones(len(edge_of), bool)
        not_last[last] = False
        if mask is not None:
            not_last &= mask[edge_of]
        i = np.flatnonzero(not_last)
        return np.stack([self.sample_xy[i], self.sample_xy[i + 1]], axis=1)


def medial_axis(
    water: Polygon | MultiPolygon, ds: float = 1.0, grid_m: float = 1e-4
) -> MedialAxis:
    """Exact medial axis of ``water`` (local metres) sampled every ``ds`` m at most.

    ``grid_m`` is the integer grid of the Voronoi construction (m); it is coarsened
    automatically for maps too large for 32-bit coordinates at that grid.
    """
    if not (ds > 0.0 and math.isfinite(ds)):
        raise ParameterError(f"ds must be a positive number of metres, got {ds}")
    if water.is_empty or water.area <= 0.0:
        raise GeometryError("the water has zero area")
    xmin, ymin, xmax, ymax = water.bounds
    extent = max(xmax - xmin, ymax - ymin, 1.0)
    grid = max(grid_m, extent / _MAX_INT_EXTENT)
    origin = np.array([math.floor(xmin), math.floor(ymin)], dtype=float)
    shifted = shapely.set_precision(
        shapely.transform(water, lambda xy: xy - origin), grid, mode="valid_output"
    )
    feats = boundary_features(shifted)
    segs = np.rint(feats.segments / grid).astype(np.int64)
    segs = segs[np.any(segs[:, 0] != segs[:, 1], axis=1)]

    pv = pyvoronoi.Pyvoronoi(1)
    for seg in segs.tolist():
        pv.AddSegment(seg)
    pv.Construct()

    vxy = np.array([(v.X, v.Y) for v in pv.GetVertices()], dtype=float).reshape(-1, 2)
    edges = np.array(
        [(e.start, e.end, e.cell, e.twin, e.is_linear, e.is_primary) for e in pv.GetEdges()],
        dtype=np.int64,
    ).reshape(-1, 6)
    cells = np.array([(c.site, c.source_category) for c in pv.GetCells()], dtype=np.int64)
    cells = cells.reshape(-1, 2)
    del pv

    start, end, cell, twin, linear, primary = edges.T
    idx = np.arange(len(edges))
    keep = (primary == 1) & (start >= 0) & (end >= 0) & (idx < twin)

    u, v = start[keep], end[keep]
    site_a, cat_a = cells[cell[keep]].T
    site_b, cat_b = cells[cell[twin[keep]]].T
    curved = linear[keep] == 0

    segf = segs.astype(float)
    p0, p1 = vxy[u], vxy[v]

    # Per edge: a point site (if any) and a segment site, in grid units.
    a_is_pt = (cat_a == _CAT_START_POINT) | (cat_a == _CAT_END_POINT)
    b_is_pt = (cat_b == _CAT_START_POINT) | (cat_b == _CAT_END_POINT)
    pt_site = np.where(a_is_pt, site_a, site_b)
    pt_cat = np.where(a_is_pt, cat_a, cat_b)
    point = segf[pt_site, np.where(pt_cat == _CAT_START_POINT, 0, 1)]
    seg_site = np.where(a_is_pt, site_b, site_a)
    sa, sb = segf[seg_site, 0], segf[seg_site, 1]
    has_pt = a_is_pt | b_is_pt

    # Parabola frame for curved edges (focus = point site, directrix = segment line).
    t_dir = sb - sa
    t_dir /= np.linalg.norm(t_dir, axis=1, keepdims=True)
    n_dir = np.column_stack([-t_dir[:, 1], t_dir[:, 0]])
    h = np.einsum("ij,ij->i", point - sa, n_dir)
    n_dir[h < 0] *= -1.0
    h = np.abs(h)
    foot = sa + np.einsum("ij,ij->i", point - sa, t_dir)[:, None] * t_dir
    u0 = np.einsum("ij,ij->i", p0 - foot, t_dir)
    u1 = np.einsum("ij,ij->i", p1 - foot, t_dir)
    hs = np.where(curved, h, 1.0)

    def _arc(uu: np.ndarray) -> np.ndarray:
        q = uu / hs
        return 0.5 * hs * (q * np.sqrt(1.0 + q * q) + np.arcsinh(q))

    chord = np.linalg.norm(p1 - p0, axis=1)
    length = np.where(curved, np.abs(_arc(u1) - _arc(u0)), chord) * grid
    slope = np.sqrt(1.0 + (np.maximum(np.abs(u0), np.abs(u1)) / hs) ** 2)
    span = np.where(curved, np.abs(u1 - u0) * slope, chord) * grid
    pieces = np.maximum(1, np.ceil(span / ds - 1e-9)).astype(np.int64)

    # Inside test at each edge's middle.
    mid = _points_on_edges(np.full(len(u), 0.5), np.arange(len(u)), p0, p1, curved, foot,
                           t_dir, n_dir, hs, u0, u1)
    inside = shapely.contains_xy(shifted, mid[:, 0] * grid, mid[:, 1] * grid)
    sel = np.flatnonzero(inside)
    if sel.size == 0:
        raise GeometryError("the water has no medial axis (degenerate geometry)")

    # Sample every kept edge, vectorised.
    counts = pieces[sel] + 1
    offset = np.zeros(len(sel) + 1, dtype=np.int64)
    np.cumsum(counts, out=offset[1:])
    local = np.repeat(np.arange(len(sel)), counts)
    k = np.arange(offset[-1]) - offset[local]
    frac = k / pieces[sel][local]
    which = sel[local]
    sxy = _points_on_edges(frac, which, p0, p1, curved, foot, t_dir, n_dir, hs, u0, u1)
    # Clearance: to the point site when there is one, else to segment site a's line.
    dist_pt = np.linalg.norm(sxy - point[which], axis=1)
    ta = t_dir[which]
    rel = sxy - sa[which]
    dist_line = np.abs(rel[:, 0] * ta[:, 1] - rel[:, 1] * ta[:, 0])
    sr = np.where(has_pt[which], dist_pt, dist_line) * grid
    sxy = sxy * grid + origin

    # Renumber the vertices used by kept edges.
    used_u, used_v = u[sel], v[sel]
    verts, inv = np.unique(np.r_[used_u, used_v], return_inverse=True)
    uv = inv.reshape(2, -1).T
    vr = np.empty(len(verts))
    vr[uv[:, 0]] = sr[offset[:-1]]
    vr[uv[:, 1]] = sr[offset[1:] - 1]
    v_xy = np.empty((len(verts), 2))
    v_xy[uv[:, 0]] = sxy[offset[:-1]]
    v_xy[uv[:, 1]] = sxy[offset[1:] - 1]
    return MedialAxis(
        vertex_xy=v_xy,
        vertex_r=vr,
        edge_uv=uv,
        edge_length=length[sel],
        edge_curved=curved[sel],
        sample_offset=offset,
        sample_xy=sxy,
        sample_r=sr,
        ds=float(ds),
        grid_m=float(grid),
        n_segments=int(len(segs)),
    )


def _points_on_edges(
    frac: np.ndarray,
    which: np.ndarray,
    p0: np.ndarray,
    p1: np.ndarray,
    curved: np.ndarray,
    foot: np.ndarray,
    t_dir: np.ndarray,
    n_dir: np.ndarray,
    hs: np.ndarray,
    u0: np.ndarray,
    u1: np.ndarray,
) -> np.ndarray:
    """Points at parameter ``frac`` in [0, 1] on edges ``which`` (grid units)."""
    lin = p0[which] + frac[:, None] * (p1[which] - p0[which])
    uu = u0[which] + frac * (u1[which] - u0[which])
    hh = hs[which]
    ww = (uu * uu + hh * hh) / (2.0 * hh)
    par = foot[which] + uu[:, None] * t_dir[which] + ww[:, None] * n_dir[which]
    out = np.where(curved[which][:, None], par, lin)
    # Exact end vertices (avoid round-off of the parabola at its ends).
    out[frac == 0.0] = p0[which][frac == 0.0]
    out[frac == 1.0] = p1[which][frac == 1.0]
    return out
