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

import gc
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
class Samples:
    """Samples of a set of axis edges: edge ``edges[i]`` has samples
    ``xy[offset[i]:offset[i + 1]]`` (both end vertices included) with clearance ``r`` (m)."""

    edges: np.ndarray
    offset: np.ndarray
    xy: np.ndarray
    r: np.ndarray

    def of(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """Samples and clearances of the ``i``-th sampled edge."""
        a, b = self.offset[i], self.offset[i + 1]
        return self.xy[a:b], self.r[a:b]

    def pieces(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Straight pieces between consecutive samples: (n, 2, 2) xy, (n, 2) r, (n,) edge id."""
        edge_of = np.repeat(self.edges, np.diff(self.offset))
        last = np.zeros(len(edge_of), bool)
        last[self.offset[1:] - 1] = True
        i = np.flatnonzero(~last)
        return (np.stack([self.xy[i], self.xy[i + 1]], axis=1),
                np.stack([self.r[i], self.r[i + 1]], axis=1), edge_of[i])


@dataclass(frozen=True)
class MedialAxis:
    """Interior primary Voronoi edges of the boundary, with their closed-form geometry.

    Lengths in metres, local CRS. Edge ``e`` runs from vertex ``edge_uv[e, 0]`` to
    ``edge_uv[e, 1]``; ``vertex_r`` is the exact clearance (DWC) at each vertex and
    ``edge_length`` the exact arc length. :meth:`sample` gives points at most ``ds`` apart
    with their exact clearance, for any subset of edges.
    """

    vertex_xy: np.ndarray
    vertex_r: np.ndarray
    edge_uv: np.ndarray
    edge_length: np.ndarray
    edge_curved: np.ndarray
    ds: float
    grid_m: float
    n_segments: int
    _geom: dict[str, np.ndarray]
    _origin: np.ndarray

    @property
    def n_edges(self) -> int:
        return int(self.edge_uv.shape[0])

    def sample(self, edges: np.ndarray | None = None, ds: float | None = None) -> Samples:
        """Sample ``edges`` (default all) every ``ds`` m at most (default the axis' ``ds``)."""
        step = self.ds if ds is None else float(ds)
        ids = np.arange(self.n_edges) if edges is None else np.asarray(edges, dtype=np.int64)
        g = self._geom
        pieces = np.maximum(1, np.ceil(g["span"][ids] / step - 1e-9)).astype(np.int64)
        counts = pieces + 1
        offset = np.zeros(len(ids) + 1, dtype=np.int64)
        np.cumsum(counts, out=offset[1:])
        local = np.repeat(np.arange(len(ids)), counts)
        frac = (np.arange(offset[-1]) - offset[local]) / pieces[local]
        which = ids[local]
        xy = _points_on_edges(frac, which, g)
        r = _clearance(xy, which, g) * self.grid_m
        return Samples(ids, offset, xy * self.grid_m + self._origin, r)

    def bounds(self) -> np.ndarray:
        """(n, 4) boxes (xmin, ymin, xmax, ymax) in m that contain each edge.

        A parabolic arc lies in the triangle of its end points and the meeting point of its
        end tangents, ``u = (u0 + u1) / 2``, ``w = (u0 u1 + h**2) / (2 h)``.
        """
        g = self._geom
        um = 0.5 * (g["u0"] + g["u1"])
        wm = (g["u0"] * g["u1"] + g["hs"] ** 2) / (2.0 * g["hs"])
        apex = g["foot"] + um[:, None] * g["t_dir"] + wm[:, None] * g["n_dir"]
        apex = np.where(g["curved"][:, None], apex, g["p0"])
        pts = np.stack([g["p0"], g["p1"], apex], axis=0)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        return np.c_[lo, hi] * self.grid_m + np.r_[self._origin, self._origin]

    def edge_samples(self, e: int) -> tuple[np.ndarray, np.ndarray]:
        """Samples (k, 2) and clearances (k,) of edge ``e`` from its first to its last vertex."""
        return self.sample(np.array([e])).of(0)


def medial_axis(
    water: Polygon | MultiPolygon, ds: float = 1.0, grid_m: float = 1e-4
) -> MedialAxis:
    """Exact medial axis of ``water`` (local metres), to be sampled every ``ds`` m at most.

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

    gc_was_on = gc.isenabled()
    gc.disable()  # millions of short-lived wrapper objects: the collector only slows them down
    try:
        vxy = np.fromiter(((v.X, v.Y) for _, v in pv.EnumerateVertices()),
                          dtype=np.dtype((float, 2)), count=pv.CountVertices()).reshape(-1, 2)
        edges = np.fromiter(
            ((e.start, e.end, e.cell, e.twin, e.is_linear, e.is_primary)
             for _, e in pv.EnumerateEdges()),
            dtype=np.dtype((np.int64, 6)), count=pv.CountEdges()).reshape(-1, 6)
        start, end, cell, twin, linear, primary = np.asarray(edges, dtype=np.int64).T
        # Candidate interior edges: an end vertex in water (Voronoi edges never cross a site).
        # (in grid units, where boundary vertices are exact integers and test as not inside)
        grid_water = shapely.transform(shifted, lambda xy: np.rint(xy / grid))
        shapely.prepare(grid_water)
        v_in = shapely.contains_xy(grid_water, vxy[:, 0], vxy[:, 1])
        idx = np.arange(len(edges))
        finite = (start >= 0) & (end >= 0)
        keep = (primary == 1) & finite & (idx < twin)
        keep[keep] &= v_in[start[keep]] | v_in[end[keep]]
        # Site of each needed cell, fetched one cell at a time (cheaper than all of them).
        need = np.unique(np.r_[cell[keep], cell[twin[keep]]])
        cells = np.zeros((len(cell) and int(cell.max()) + 1, 2), dtype=np.int64)
        cells[need] = np.fromiter(((c.site, c.source_category) for c in map(pv.GetCell,
                                                                             need.tolist())),
                                  dtype=np.dtype((np.int64, 2)), count=len(need)).reshape(-1, 2)
    finally:
        if gc_was_on:
            gc.enable()
    del pv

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
    geom = {"p0": p0, "p1": p1, "curved": curved, "foot": foot, "t_dir": t_dir,
            "n_dir": n_dir, "hs": hs, "u0": u0, "u1": u1, "point": point, "sa": sa,
            "has_pt": has_pt, "span": span}

    # Exact test at each edge's middle (the cheap vertex test above lets through edges that
    # meet the shore at a vertex computed a hair inside it).
    mid = _points_on_edges(np.full(len(u), 0.5), np.arange(len(u)), geom)
    sel = np.flatnonzero(shapely.contains_xy(grid_water, mid[:, 0], mid[:, 1]))
    if sel.size == 0:
        raise GeometryError("the water has no medial axis (degenerate geometry)")
    geom = {k: v[sel] for k, v in geom.items()}

    # Renumber the vertices used by kept edges; clearance at a vertex from its edge's site.
    verts, inv = np.unique(np.r_[u[sel], v[sel]], return_inverse=True)
    uv = inv.reshape(2, -1).T
    ends = np.r_[geom["p0"], geom["p1"]]
    r_end = _clearance(ends, np.r_[np.arange(len(sel)), np.arange(len(sel))], geom) * grid
    vr = np.empty(len(verts))
    vr[uv.T.ravel()] = r_end
    v_xy = np.empty((len(verts), 2))
    v_xy[uv.T.ravel()] = ends * grid + origin
    return MedialAxis(
        vertex_xy=v_xy,
        vertex_r=vr,
        edge_uv=uv,
        edge_length=length[sel],
        edge_curved=curved[sel],
        ds=float(ds),
        grid_m=float(grid),
        n_segments=int(len(segs)),
        _geom=geom,
        _origin=origin,
    )


def _points_on_edges(frac: np.ndarray, which: np.ndarray, g: dict[str, np.ndarray]) -> np.ndarray:
    """Points at parameter ``frac`` in [0, 1] on edges ``which`` (grid units)."""
    out = np.empty((len(which), 2))
    bent = g["curved"][which]
    i = np.flatnonzero(~bent)
    e = which[i]
    p0 = g["p0"][e]
    out[i] = p0 + frac[i, None] * (g["p1"][e] - p0)
    i = np.flatnonzero(bent)
    if i.size:
        e = which[i]
        u0 = g["u0"][e]
        uu = u0 + frac[i] * (g["u1"][e] - u0)
        hh = g["hs"][e]
        ww = (uu * uu + hh * hh) / (2.0 * hh)
        out[i] = g["foot"][e] + uu[:, None] * g["t_dir"][e] + ww[:, None] * g["n_dir"][e]
        # Exact end vertices (no round-off of the parabola at its ends).
        for end, key in ((0.0, "p0"), (1.0, "p1")):
            k = i[frac[i] == end]
            out[k] = g[key][which[k]]
    return out


def _clearance(xy: np.ndarray, which: np.ndarray, g: dict[str, np.ndarray]) -> np.ndarray:
    """Distance (grid units) from points on edges ``which`` to the edges' sites: to the point
    site where there is one, else to the segment site's line (the point lies in its slab)."""
    out = np.empty(len(which))
    has_pt = g["has_pt"][which]
    i = np.flatnonzero(has_pt)
    d = xy[i] - g["point"][which[i]]
    out[i] = np.hypot(d[:, 0], d[:, 1])
    i = np.flatnonzero(~has_pt)
    e = which[i]
    rel = xy[i] - g["sa"][e]
    ta = g["t_dir"][e]
    out[i] = np.abs(rel[:, 0] * ta[:, 1] - rel[:, 1] * ta[:, 0])
    return out
