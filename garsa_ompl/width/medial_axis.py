"""Exact medial axis of the water with its clearance radius: the dynamic width characteristic.

The ridge of a waterway, where the paper's virtual ship is equidistant to two boundary elements,
is the set of interior *primary* edges of the Voronoi diagram of the boundary's line features
(segments) and point features (their endpoints). Boost.Polygon's segment Voronoi (through
``pyvoronoi``) builds it exactly on an integer grid (0.1 mm by default). Every edge is then sampled
in closed form, vectorised over all edges:

* segment-segment and point-point edges are straight; the clearance (the radius of the largest
  inscribed circle centred there, i.e. the DWC) is the distance to either site;
* point-segment edges are parabolic arcs ``w = (u**2 + h**2) / (2 h)`` in the frame of the
  segment's line, with ``h`` the distance from the point to that line; the clearance is ``w``.

So the DWC at every sample is exact to floating point, and samples are at most ``ds`` metres
apart along the curve.
"""

from __future__ import annotations

import contextlib
import gc
import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass, fields

import numpy as np
import pyvoronoi
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.polygon import orient

from ..errors import GeometryError, ParameterError
from ..water.polygons import ring_count
from ..water.waterway import boundary_features

# Boost.Polygon's input coordinates are 32-bit integers: keep |coordinate| below 2**30
# (they are >= 0 here, so (x << 31) + y is a unique int64 key of a point).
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
class EdgeGeometry:
    """Closed-form geometry of every axis edge, in grid units: straight from ``p0`` to
    ``p1``, or (``curved``) a parabola with focus ``point`` and directrix through ``foot``
    along ``t_dir`` (``n_dir`` towards the focus, ``hs`` the focus's height, ``u0``/``u1``
    the end points' positions along the directrix); ``sa`` a point of the segment site,
    ``has_pt`` whether a point site exists, ``span`` (m) an upper bound of the length."""

    p0: np.ndarray
    p1: np.ndarray
    curved: np.ndarray
    foot: np.ndarray
    t_dir: np.ndarray
    n_dir: np.ndarray
    hs: np.ndarray
    u0: np.ndarray
    u1: np.ndarray
    point: np.ndarray
    sa: np.ndarray
    has_pt: np.ndarray
    span: np.ndarray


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
    #: every edge's closed-form geometry (grid units)
    geometry: EdgeGeometry
    #: the grid's origin (m): local = grid units * grid_m + origin
    origin: np.ndarray

    @property
    def n_edges(self) -> int:
        return int(self.edge_uv.shape[0])

    def sample(self, edges: np.ndarray | None = None, ds: float | None = None,
               reverse: np.ndarray | None = None,
               skip_first: np.ndarray | None = None) -> Samples:
        """Sample ``edges`` (default all) every ``ds`` m at most (default the axis' ``ds``),
        each from its first vertex to its last, or backwards where ``reverse``; where
        ``skip_first``, without the sample at the vertex it starts from."""
        step = self.ds if ds is None else float(ds)
        ids = np.arange(self.n_edges) if edges is None else np.asarray(edges, dtype=np.int64)
        g = self.geometry
        pieces = np.maximum(1, np.ceil(g.span[ids] / step - 1e-9)).astype(np.int64)
        skip = np.zeros(len(ids), np.int64) if skip_first is None else skip_first.astype(np.int64)
        counts = pieces + 1 - skip
        offset = np.zeros(len(ids) + 1, dtype=np.int64)
        np.cumsum(counts, out=offset[1:])
        n = int(offset[-1])
        frac = (np.arange(n) - np.repeat(offset[:-1] - skip, counts)) / np.repeat(pieces, counts)
        if reverse is not None:
            back = np.repeat(reverse, counts)
            frac[back] = 1.0 - frac[back]
        x = np.empty(n)
        y = np.empty(n)
        r = np.empty(n)
        curved, has_pt = g.curved[ids], g.has_pt[ids]
        # Per kind of edge, per-edge values repeated over its samples (cheaper than gathers).
        groups = (("lines", ~curved & ~has_pt), ("points", ~curved & has_pt),
                  ("parabola", curved))
        for name, kind in groups:
            k = np.flatnonzero(kind)
            if k.size == 0:
                continue
            e, c = ids[k], counts[k]
            rows = np.flatnonzero(np.repeat(kind, counts))
            f = frac[rows]

            def rep(col: np.ndarray, e: np.ndarray = e, c: np.ndarray = c) -> np.ndarray:
                return np.repeat(col[e], c)

            if name == "parabola":
                u0 = g.u0
                uu = rep(u0) + f * rep(g.u1 - u0)
                hh = rep(g.hs)
                ww = (uu * uu + hh * hh) / (2.0 * hh)  # = distance to focus and directrix
                x[rows] = rep(g.foot[:, 0]) + uu * rep(g.t_dir[:, 0]) + ww * rep(
                    g.n_dir[:, 0])
                y[rows] = rep(g.foot[:, 1]) + uu * rep(g.t_dir[:, 1]) + ww * rep(
                    g.n_dir[:, 1])
                r[rows] = ww
                # exact end vertices, clearance from them
                for end, pend in ((0.0, g.p0), (1.0, g.p1)):
                    at = rows[f == end]
                    ee = np.repeat(e, c)[f == end]
                    x[at], y[at] = pend[ee, 0], pend[ee, 1]
                    r[at] = np.hypot(x[at] - g.point[ee, 0], y[at] - g.point[ee, 1])
                continue
            p0, p1 = g.p0, g.p1
            x[rows] = rep(p0[:, 0]) + f * rep(p1[:, 0] - p0[:, 0])
            y[rows] = rep(p0[:, 1]) + f * rep(p1[:, 1] - p0[:, 1])
            if name == "points":  # between two points: the distance to either
                r[rows] = np.hypot(x[rows] - rep(g.point[:, 0]),
                                   y[rows] - rep(g.point[:, 1]))
            else:  # between two lines: the distance to either is affine along the edge
                ends = np.r_[e, e]
                r_end = _clearance(np.r_[p0[e], p1[e]], ends, g).reshape(2, -1)
                r[rows] = np.repeat(r_end[0], c) + f * np.repeat(r_end[1] - r_end[0], c)
        xy = np.column_stack([x, y])
        return Samples(ids, offset, xy * self.grid_m + self.origin, r * self.grid_m)

    def bounds(self) -> np.ndarray:
        """(n, 4) boxes (xmin, ymin, xmax, ymax) in m that contain each edge.

        A parabolic arc lies in the triangle of its end points and the meeting point of its
        end tangents, ``u = (u0 + u1) / 2``, ``w = (u0 u1 + h**2) / (2 h)``.
        """
        g = self.geometry
        um = 0.5 * (g.u0 + g.u1)
        wm = (g.u0 * g.u1 + g.hs ** 2) / (2.0 * g.hs)
        apex = g.foot + um[:, None] * g.t_dir + wm[:, None] * g.n_dir
        apex = np.where(g.curved[:, None], apex, g.p0)
        pts = np.stack([g.p0, g.p1, apex], axis=0)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        return np.c_[lo, hi] * self.grid_m + np.r_[self.origin, self.origin]

    def edge_samples(self, e: int) -> tuple[np.ndarray, np.ndarray]:
        """Samples (k, 2) and clearances (k,) of edge ``e`` from its first to its last vertex."""
        return self.sample(np.array([e])).of(0)


@contextlib.contextmanager
def paused_gc() -> Iterator[None]:
    """Pause the cyclic garbage collector: building an axis makes millions of short-lived,
    acyclic objects (pyvoronoi's wrappers, lists), and collections only slow them down."""
    was_on = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_on:
            gc.enable()


def medial_axis(
    water: Polygon | MultiPolygon, ds: float = 1.0, grid_m: float = 1e-4
) -> MedialAxis:
    """Exact medial axis of the water: every point's clearance is the DWC there.

    Parameters
    ----------
    water : Polygon or MultiPolygon
        Local metres, islands as holes.
    ds : float
        Largest spacing (m) of the samples :meth:`MedialAxis.sample` gives.
    grid_m : float
        The integer grid of the Voronoi construction (m); coarsened automatically for maps
        too large for 32-bit coordinates at that grid.

    Returns
    -------
    MedialAxis
        Vertices with their exact clearance (m), edges with exact length (m) and closed-form
        geometry (straight bisectors and parabolic arcs).

    Four steps: the boundary on the integer grid (:func:`_grid_boundary`), the primary edges of
    its segment Voronoi diagram (:func:`_primary_edges`), those in water (:func:`_in_water`),
    and their closed-form geometry (:func:`_edge_geometry`).
    """
    if not (ds > 0.0 and math.isfinite(ds)):
        raise ParameterError(f"ds must be a positive number of metres, got {ds}")
    if not isinstance(water, (Polygon, MultiPolygon)):
        raise GeometryError(f"water must be a shapely Polygon or MultiPolygon, got "
                            f"{type(water).__name__}")
    if water.is_empty or water.area <= 0.0:
        raise GeometryError("the water has zero area")
    bnd = _grid_boundary(water, grid_m)
    edges = _primary_edges(bnd)
    sel = np.flatnonzero(_in_water(bnd, edges))
    if sel.size == 0:
        raise GeometryError("the water has no medial axis (degenerate geometry)")
    edges = edges.subset(sel)
    geom, length = _edge_geometry(edges, bnd.grid)
    # Renumber the vertices used by kept edges; clearance at a vertex from its edge's site.
    u, v = edges.u, edges.v
    verts, inv = np.unique(np.r_[u, v], return_inverse=True)
    uv = inv.reshape(2, -1).T
    ends = np.r_[geom.p0, geom.p1]
    r_end = _clearance(ends, np.r_[np.arange(len(u)), np.arange(len(u))], geom) * bnd.grid
    vr = np.empty(len(verts))
    vr[uv.T.ravel()] = r_end
    v_xy = np.empty((len(verts), 2))
    v_xy[uv.T.ravel()] = ends * bnd.grid + bnd.origin
    return MedialAxis(
        vertex_xy=v_xy,
        vertex_r=vr,
        edge_uv=uv,
        edge_length=length,
        edge_curved=geom.curved,
        ds=float(ds),
        grid_m=float(bnd.grid),
        n_segments=int(len(bnd.segs)),
        geometry=geom,
        origin=bnd.origin,
    )


@dataclass(frozen=True)
class _GridBoundary:
    """The water's boundary on the Voronoi's integer grid: water-left rings shifted by
    ``origin`` (m) and scaled by ``grid`` (m per unit); ``segs`` (n, 2, 2) integer segments,
    ``nxt``/``prv`` each segment's neighbours along its ring, ``key`` one integer per end."""

    origin: np.ndarray
    grid: float
    water: Polygon | MultiPolygon
    segs: np.ndarray
    nxt: np.ndarray
    prv: np.ndarray
    key: np.ndarray


def _grid_boundary(water: Polygon | MultiPolygon, grid_m: float) -> _GridBoundary:
    xmin, ymin, xmax, ymax = water.bounds
    extent = max(xmax - xmin, ymax - ymin, 1.0)
    grid = max(grid_m, extent / _MAX_INT_EXTENT)
    origin = np.array([math.floor(xmin), math.floor(ymin)], dtype=float)
    shifted = shapely.transform(water, lambda xy: xy - origin)
    # Boost needs segments that meet only at end points: snap to the grid, and where plain
    # rounding breaks validity, or rings touch (valid, but a corner may then lie inside
    # another ring's segment), let GEOS snap-round and node (slower) instead.
    snapped = shapely.set_precision(shifted, grid, mode="pointwise")
    if (not shapely.is_valid(snapped) or ring_count(snapped) != ring_count(shifted)
            or _rings_touch(snapped)):
        snapped = shapely.set_precision(shifted, grid, mode="valid_output")
    shifted = _water_on_the_left(snapped)
    feats = boundary_features(shifted)
    seg_ok = np.any(np.rint(feats.segments[:, 0] / grid) != np.rint(feats.segments[:, 1] / grid),
                    axis=1)
    segs = np.rint(feats.segments[seg_ok] / grid).astype(np.int64)
    nxt, prv = _ring_neighbours(feats.ring[seg_ok])
    key = segs[:, :, 0] * (1 << 31) + segs[:, :, 1]  # (n, 2): start and end of every segment
    return _GridBoundary(origin, float(grid), shifted, segs, nxt, prv, key)


@dataclass(frozen=True)
class _Edges:
    """Finite primary Voronoi edges (grid units): end vertices ``u``, ``v`` at ``p0``, ``p1``;
    per edge the point site (``point``, segment index ``pt_site`` and end ``pt_cat``), if any,
    and the segment site ``sa -> sb``; ``curved`` for a point and a segment (a parabola)."""

    u: np.ndarray
    v: np.ndarray
    p0: np.ndarray
    p1: np.ndarray
    point: np.ndarray
    pt_site: np.ndarray
    pt_cat: np.ndarray
    sa: np.ndarray
    sb: np.ndarray
    has_pt: np.ndarray
    both_pt: np.ndarray
    curved: np.ndarray

    def subset(self, i: np.ndarray) -> _Edges:
        return _Edges(*(getattr(self, f.name)[i] for f in fields(self)))


def _construct(segs: np.ndarray) -> pyvoronoi.Pyvoronoi:
    """Boost's segment Voronoi diagram of integer segments ``segs`` (n, 2, 2)."""
    pv = pyvoronoi.Pyvoronoi(1)
    for seg in segs.tolist():
        pv.AddSegment(seg)
    pv.Construct()
    return pv


def _primary_edges(bnd: _GridBoundary) -> _Edges:
    segs, key = bnd.segs, bnd.key
    pv = _construct(segs)
    vxy, site, cat, start, end, cell = _read_diagram(pv)
    del pv
    # Sites of both cells of every half-edge 2k (its twin is 2k + 1).
    ea = np.arange(0, len(cell), 2)
    ca, cb = cell[ea], cell[ea + 1]
    site_a, cat_a, site_b, cat_b = site[ca], cat[ca], site[cb], cat[cb]
    a_is_pt = (cat_a == _CAT_START_POINT) | (cat_a == _CAT_END_POINT)
    b_is_pt = (cat_b == _CAT_START_POINT) | (cat_b == _CAT_END_POINT)
    # Secondary edges join a segment to one of its own end points (Boost's definition);
    # points compared by one integer key each.
    pt_a = key[site_a, np.where(cat_a == _CAT_END_POINT, 1, 0)]
    pt_b = key[site_b, np.where(cat_b == _CAT_END_POINT, 1, 0)]
    secondary = (a_is_pt & ~b_is_pt & ((pt_a == key[site_b, 0]) | (pt_a == key[site_b, 1]))) | (
        b_is_pt & ~a_is_pt & ((pt_b == key[site_a, 0]) | (pt_b == key[site_a, 1])))
    keep = ~secondary & (start[ea] >= 0) & (end[ea] >= 0)
    e_keep = ea[keep]
    u, v = start[e_keep], end[e_keep]
    site_a, cat_a, site_b, cat_b = site_a[keep], cat_a[keep], site_b[keep], cat_b[keep]
    a_is_pt, b_is_pt = a_is_pt[keep], b_is_pt[keep]
    del start, end, cell, ea, ca, cb, pt_a, pt_b, secondary
    segf = segs.astype(float)
    # Per edge: a point site (if any) and a segment site, in grid units.
    pt_site = np.where(a_is_pt, site_a, site_b)
    pt_cat = np.where(a_is_pt, cat_a, cat_b)
    point = segf[pt_site, np.where(pt_cat == _CAT_START_POINT, 0, 1)]
    seg_site = np.where(a_is_pt, site_b, site_a)
    return _Edges(u, v, vxy[u], vxy[v], point, pt_site, pt_cat, segf[seg_site, 0],
                  segf[seg_site, 1], a_is_pt | b_is_pt, a_is_pt & b_is_pt,
                  a_is_pt ^ b_is_pt)


def _in_water(bnd: _GridBoundary, e: _Edges) -> np.ndarray:
    """Which edges lie in water, by the side of their sites they lie on.

    Every point of a Voronoi edge is nearer its two sites than any other boundary point, so
    the straight line to its nearest point on a segment site crosses no boundary: the edge is
    in water iff it lies on the segment's left (the water's side). It cannot cross its
    segment's line inside the segment's cell, so the sum of its end points' sides tells (one
    end may lie on the line, at a corner). An edge between two point sites is straight, and in
    water iff its middle leaves the corner into the water's wedge there. Corners shared by
    more than two segments (rings touching at a point) are tested against the polygon.
    """
    segf = bnd.segs.astype(float)
    inside = np.empty(len(e.u), bool)
    one = ~e.both_pt
    d = e.sb[one] - e.sa[one]
    inside[one] = _cross(d, e.p0[one] - e.sa[one]) + _cross(d, e.p1[one] - e.sa[one]) > 0.0
    i2 = np.flatnonzero(e.both_pt)
    if i2.size:
        mid = 0.5 * (e.p0[i2] + e.p1[i2])
        ps, pc = e.pt_site[i2], e.pt_cat[i2]
        s_out = np.where(pc == _CAT_START_POINT, ps, bnd.nxt[ps])
        s_in = np.where(pc == _CAT_START_POINT, bnd.prv[ps], ps)
        corner = e.point[i2]
        inside[i2] = _in_wedge(segf[s_out, 1] - corner, segf[s_in, 0] - corner, mid - corner)
        shared = _shared_corners(bnd.key, bnd.nxt)
        pinch = shared[ps, np.where(pc == _CAT_START_POINT, 0, 1)]
        if pinch.any():
            grid_water = shapely.transform(bnd.water, lambda xy: np.rint(xy / bnd.grid))
            inside[i2[pinch]] = shapely.contains_xy(grid_water, mid[pinch, 0], mid[pinch, 1])
    return inside


def _edge_geometry(e: _Edges, grid: float) -> tuple[EdgeGeometry, np.ndarray]:
    """The closed-form geometry of every edge (grid units) and its exact length (m)."""
    p0, p1, point, sa, sb, curved = e.p0, e.p1, e.point, e.sa, e.sb, e.curved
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
    return EdgeGeometry(p0, p1, curved, foot, t_dir, n_dir, hs, u0, u1, point, sa, e.has_pt,
                        span), length


def _read_diagram(pv: pyvoronoi.Pyvoronoi) -> tuple[np.ndarray, ...]:
    """Vertex coordinates (grid units), each cell's site and source category, and each
    half-edge's start and end vertex (-1: at infinity) and cell, from a constructed diagram.

    Everything comes from the cells: pyvoronoi hands out one Python object per vertex, edge
    and cell, and the cells (a sixth of the edges in number) list their edges and those edges'
    start vertices. Half-edges 2k and 2k + 1 are twins (Boost stores them in pairs).
    """
    with paused_gc():
        n_vertices = pv.CountVertices()
        vxy = np.fromiter(itertools.chain.from_iterable((v.X, v.Y) for v in pv.GetVertices()),
                          float, 2 * n_vertices).reshape(-1, 2)
        cells = pv.GetCells()
        n_cells = len(cells)
        site = np.fromiter((c.site for c in cells), np.int64, n_cells)
        cat = np.fromiter((c.source_category for c in cells), np.int64, n_cells)
        edge_lists = [c.edges for c in cells]
        vertex_lists = [c.vertices for c in cells]
        del cells
        n_per_cell = np.fromiter(map(len, edge_lists), np.int64, n_cells)
        n_edges = int(n_per_cell.sum())
        edge_id = np.fromiter(itertools.chain.from_iterable(edge_lists), np.int64, n_edges)
        n_v = np.fromiter(map(len, vertex_lists), np.int64, n_cells)
        ring_v = np.fromiter(itertools.chain.from_iterable(vertex_lists), np.int64,
                             int(n_v.sum()))
        del edge_lists, vertex_lists
    # a cell's vertex list is its edges' start vertices, closed by the first again (empty for
    # a cell without edges)
    of_cell = np.repeat(np.arange(n_cells), n_per_cell)
    pos = (np.cumsum(n_v) - n_v)[of_cell] + (np.arange(n_edges)
                                             - (np.cumsum(n_per_cell) - n_per_cell)[of_cell])
    start = np.empty(n_edges, np.int64)
    end = np.empty(n_edges, np.int64)
    cell = np.empty(n_edges, np.int64)
    start[edge_id] = ring_v[pos]
    end[edge_id] = ring_v[pos + 1]
    cell[edge_id] = of_cell
    return vxy, site, cat, start, end, cell


def _clearance(xy: np.ndarray, which: np.ndarray, g: EdgeGeometry) -> np.ndarray:
    """Distance (grid units) from points on edges ``which`` to the edges' sites: to the point
    site where there is one, else to the segment site's line (the point lies in its slab)."""
    out = np.empty(len(which))
    has_pt = g.has_pt[which]
    i = np.flatnonzero(has_pt)
    d = xy[i] - g.point[which[i]]
    out[i] = np.hypot(d[:, 0], d[:, 1])
    i = np.flatnonzero(~has_pt)
    e = which[i]
    rel = xy[i] - g.sa[e]
    ta = g.t_dir[e]
    out[i] = np.abs(rel[:, 0] * ta[:, 1] - rel[:, 1] * ta[:, 0])
    return out


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]


def _water_on_the_left(water: Polygon | MultiPolygon) -> Polygon | MultiPolygon:
    """The same water with exterior rings counter-clockwise and holes clockwise."""
    if isinstance(water, Polygon):
        return orient(water, 1.0)
    return MultiPolygon([orient(p, 1.0) for p in water.geoms])


def _ring_neighbours(ring: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Next and previous segment of every segment along its ring (rings are contiguous)."""
    n = len(ring)
    idx = np.arange(n)
    first = np.r_[True, ring[1:] != ring[:-1]]
    last = np.r_[ring[1:] != ring[:-1], True]
    start_of = np.maximum.accumulate(np.where(first, idx, 0))
    end_of = np.minimum.accumulate(np.where(last, idx, n)[::-1])[::-1]
    nxt = np.where(last, start_of, idx + 1)
    prv = np.where(first, end_of, idx - 1)
    return nxt, prv


def _in_wedge(out_dir: np.ndarray, in_dir: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Whether direction ``d`` lies strictly inside the counter-clockwise sweep from
    ``out_dir`` to ``in_dir`` (the water's side of a corner with water on the left)."""
    a = _cross(out_dir, d) > 0.0
    b = _cross(d, in_dir) > 0.0
    convex = _cross(out_dir, in_dir) >= 0.0
    return np.where(convex, a & b, a | b)


def _shared_corners(key: np.ndarray, nxt: np.ndarray) -> np.ndarray:
    """(n, 2) flags: whether each segment's start / end point (integer keys ``key``) starts
    more than one segment (rings touching there); a segment's end is the next one's start."""
    _, inv, counts = np.unique(key[:, 0], return_inverse=True, return_counts=True)
    shared_start = counts[inv] > 1
    return np.column_stack([shared_start, shared_start[nxt]])


def _rings_touch(water: Polygon | MultiPolygon) -> bool:
    """Whether any two rings of ``water`` (of any parts) share a point."""
    rings = shapely.get_rings(shapely.get_parts(water))
    if len(rings) < 2:
        return False
    a, b = shapely.STRtree(rings).query(rings, predicate="intersects")
    return bool(np.any(a != b))
