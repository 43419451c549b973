"""The taut string: the shortest path homotopic to a given one inside a region.

A navigator in wide water does not follow the medial axis: he keeps a safe distance from
whatever is near and otherwise sails the shortest line. Given a region a ship may be in (a
polygon, holes allowed: the channel of a route, at the clearance it keeps) and a path inside it
that fixes the topology (the route: which side of every island), :func:`shortest_homotopic`
returns the shortest path from the path's first point to its last that can be deformed into it
inside the region:

1. the region is triangulated (constrained Delaunay, GEOS);
2. the *sleeve* is the sequence of triangles the path crosses, with every immediate doubling
   back removed, so that only its topology remains;
3. the funnel algorithm (Lee and Preparata 1984; the "simple stupid funnel" form) pulls the
   string taut through the sleeve's portals, the edges shared by consecutive triangles.

The answer bends only at the region's vertices, so it lies in the region wherever the region
is exact. :func:`channel_region` makes the region of a route: the union of its corridor discs,
shrunk by a margin, cut to the water where the clearance is at least ``clearance`` (the water
eroded by a radius that makes the buffer's chords conservative: every point of the region
keeps at least ``clearance`` from the original shore).
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import numpy as np
import shapely

from ..errors import ParameterError
from ..polyline import arc_length, densify

#: Segments per quarter circle of the buffers made here; the erosion radius is grown by
#: 1 / cos(pi / (4 QUAD_SEGS)) so that the chords of its arcs keep the clearance asked.
QUAD_SEGS = 8
#: Spacing (m, at most) of the guide's samples located in the triangulation.
GUIDE_STEP_M = 5.0


def thin_discs(xy: np.ndarray, radius: np.ndarray, spacing: float) -> np.ndarray:
    """Which of a route's discs (centres ``xy`` along it, radii ``radius``, m) to keep: at most
    one per ``max(spacing, radius / 4)`` metres of route, the last one always, none without
    room (radius <= 0). The union's edge dips by at most 1/128 of a radius between kept
    discs."""
    seg = arc_length(np.asarray(xy, float))
    keep = np.zeros(len(seg), bool)
    last = -math.inf
    gap = np.maximum(spacing, np.asarray(radius, float) / 4.0)
    for i in range(len(seg)):  # one pass; routes have at most a few 1e5 samples
        if seg[i] - last >= gap[i] or i == len(seg) - 1:
            keep[i] = True
            last = seg[i]
    return keep & (np.asarray(radius, float) > 0)


def conservative_radius(clearance: float, quad_segs: int = QUAD_SEGS) -> float:
    """The erosion radius (m) whose polygonal arcs (``quad_segs`` per quarter) keep every
    point at least ``clearance`` m from the eroded boundary's source."""
    return float(clearance) / math.cos(math.pi / (4 * quad_segs))


def channel_region(water: Any, discs_xy: np.ndarray, discs_r: np.ndarray, clearance: float,
                   margin: float = 0.0) -> Any:
    """The region (local m) a ship keeping ``clearance`` m from the shore may sail in the
    channel of a route: the union of its discs (centres ``discs_xy``, radii ``discs_r``, m)
    shrunk by ``margin``, where the water's clearance is at least ``clearance``."""
    if not (math.isfinite(clearance) and clearance >= 0):
        raise ParameterError(f"clearance must be a number >= 0 m, got {clearance!r}")
    xy = np.asarray(discs_xy, float).reshape(-1, 2)
    r = np.asarray(discs_r, float).reshape(-1) - margin
    keep = r > 0
    if not keep.any():
        return shapely.Polygon()
    discs = shapely.union_all(shapely.buffer(shapely.points(xy[keep]), r[keep],
                                             quad_segs=QUAD_SEGS))
    radius = conservative_radius(clearance)
    local = shapely.intersection(water, shapely.buffer(discs, radius + 1.0,
                                                       quad_segs=QUAD_SEGS))
    eroded = shapely.buffer(local, -radius, quad_segs=QUAD_SEGS)
    return shapely.make_valid(shapely.intersection(discs, eroded))


def _triangles(region: Any) -> tuple[np.ndarray, np.ndarray]:
    """Vertex coordinates (m, 2) and triangles (t, 3 vertex ids, counter-clockwise) of a
    constrained Delaunay triangulation of ``region``."""
    tri = shapely.constrained_delaunay_triangles(region)
    parts = shapely.get_parts(tri)
    if len(parts) == 0:
        return np.zeros((0, 2)), np.zeros((0, 3), np.int64)
    coords = shapely.get_coordinates(shapely.get_exterior_ring(parts))
    corners = coords.reshape(len(parts), 4, 2)[:, :3]  # rings close on their first point
    flat = corners.reshape(-1, 2)
    vertices, ids = np.unique(flat, axis=0, return_inverse=True)
    tris = ids.reshape(-1, 3)
    a, b, c = (vertices[tris[:, k]] for k in range(3))
    cw = ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
          - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])) < 0
    tris[cw] = tris[cw][:, [0, 2, 1]]
    return vertices, tris


def _neighbours(tris: np.ndarray) -> list[list[int]]:
    """Per triangle: the triangles sharing an edge with it (numpy: each edge as a sorted
    vertex pair, equal pairs found by sorting)."""
    n = len(tris)
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    e.sort(axis=1)
    owner = np.tile(np.arange(n), 3)
    order = np.lexsort((e[:, 1], e[:, 0]))
    e, owner = e[order], owner[order]
    same = np.flatnonzero(np.all(e[1:] == e[:-1], axis=1))
    a, b = owner[same], owner[same + 1]
    out: list[list[int]] = [[] for _ in range(n)]
    for x, y in zip(a.tolist(), b.tolist(), strict=True):
        out[x].append(y)
        out[y].append(x)
    return out


def _bridge(nbrs: list[list[int]], a: int, b: int, limit: int = 64) -> list[int] | None:
    """The fewest triangles from ``a`` to ``b`` (both ends included), searching at most
    ``limit`` steps out: the triangles a short guide segment crosses."""
    prev = {a: -1}
    queue = deque([(a, 0)])
    while queue:
        t, d = queue.popleft()
        if t == b:
            path = [b]
            while prev[path[-1]] != -1:
                path.append(prev[path[-1]])
            return path[::-1]
        if d >= limit:
            continue
        for n in nbrs[t]:
            if n not in prev:
                prev[n] = t
                queue.append((n, d + 1))
    return None


def _sleeve(vertices: np.ndarray, tris: np.ndarray, guide: np.ndarray) -> list[int] | None:
    """The triangles the guide crosses, its topology only (no doubling back); None where a
    guide point lies outside the triangulation."""
    polys = shapely.polygons(vertices[tris])
    tree = shapely.STRtree(polys)
    pts = shapely.points(guide)
    who, idx = tree.query(pts, predicate="intersects")
    if len(who) == 0:
        return None
    first = np.full(len(guide), -1, np.int64)
    order = np.argsort(who, kind="stable")
    who, idx = who[order], idx[order]
    starts = np.r_[0, np.flatnonzero(np.diff(who)) + 1]
    first[who[starts]] = idx[starts]
    if (first < 0).any():
        return None
    nbrs = _neighbours(tris)
    seq: list[int] = []
    for t in first.tolist():
        if seq and seq[-1] == t:
            continue
        if seq and t not in nbrs[seq[-1]]:
            link = _bridge(nbrs, seq[-1], t)
            if link is None:
                return None
            steps = link[1:]
        else:
            steps = [t]
        for s in steps:
            if len(seq) >= 2 and seq[-2] == s:
                seq.pop()  # doubling back: the topology does not change
            elif not seq or seq[-1] != s:
                seq.append(s)
    return seq


def _portals(vertices: np.ndarray, tris: np.ndarray, sleeve: list[int]
             ) -> list[tuple[np.ndarray, np.ndarray]]:
    """(left, right) end points of the edge shared by each pair of consecutive triangles,
    as seen travelling along the sleeve."""
    out = []
    for a, b in zip(sleeve[:-1], sleeve[1:], strict=True):
        ta, tb = tris[a].tolist(), set(tris[b].tolist())
        shared = [v for v in ta if v in tb]
        if len(shared) != 2:
            raise ParameterError("sleeve triangles do not share an edge")
        w = next(v for v in ta if v not in shared)
        u, v = shared
        pw, pu, pv = vertices[w], vertices[u], vertices[v]
        ccw = (pu[0] - pw[0]) * (pv[1] - pw[1]) - (pu[1] - pw[1]) * (pv[0] - pw[0]) > 0
        out.append((pv, pu) if ccw else (pu, pv))  # (left, right)
    return out


def _area2(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """Twice the signed area of (a, b, c): > 0 when c lies left of a -> b."""
    return float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


def _funnel(start: np.ndarray, goal: np.ndarray,
            portals: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """The taut string from ``start`` to ``goal`` through ``portals`` (left, right)."""
    gates = [(start, start)] + portals + [(goal, goal)]
    out = [start]
    apex, left, right = start, start, start
    i_apex = i_left = i_right = 0
    i = 1
    while i < len(gates):
        pl, pr = gates[i]
        # tighten the right side
        if _area2(apex, right, pr) >= 0.0:
            if np.array_equal(apex, right) or _area2(apex, left, pr) < 0.0:
                right, i_right = pr, i
            else:  # the right crosses the left: the left point is a corner
                out.append(left)
                apex, i_apex = left, i_left
                left = right = apex
                i_left = i_right = i_apex
                i = i_apex + 1
                continue
        # tighten the left side
        if _area2(apex, left, pl) <= 0.0:
            if np.array_equal(apex, left) or _area2(apex, right, pl) > 0.0:
                left, i_left = pl, i
            else:  # the left crosses the right: the right point is a corner
                out.append(right)
                apex, i_apex = right, i_right
                left = right = apex
                i_left = i_right = i_apex
                i = i_apex + 1
                continue
        i += 1
    if not np.array_equal(out[-1], goal):
        out.append(goal)
    xy = np.asarray(out, float)
    keep = np.r_[True, np.any(np.diff(xy, axis=0) != 0.0, axis=1)]
    return xy[keep]


def shortest_homotopic(region: Any, guide: np.ndarray) -> np.ndarray | None:
    """The shortest path (m, (n, 2)) inside ``region`` from the first point of ``guide`` to
    its last, homotopic to ``guide`` there; None where the guide leaves the region (or the
    region is empty)."""
    guide = np.asarray(guide, float)
    if len(guide) < 2 or region is None or region.is_empty:
        return None
    polys = [p for p in shapely.get_parts(region) if p.geom_type == "Polygon" and p.area > 0]
    if not polys:
        return None
    dense, _ = densify(guide, GUIDE_STEP_M)
    # the part of the region the guide lies in (its start's)
    start = shapely.Point(dense[0])
    part = next((p for p in polys if p.covers(start)), None)
    if part is None:
        return None
    vertices, tris = _triangles(part)
    if len(tris) == 0:
        return None
    sleeve = _sleeve(vertices, tris, dense)
    if sleeve is None:
        return None
    return _funnel(dense[0], dense[-1], _portals(vertices, tris, sleeve))


def route_taut_length(water: Any, xy: np.ndarray, width: np.ndarray, clearance: float,
                      half_beam: float, spacing: float = 1.0) -> float:
    """The length (m) of a route's taut string: the shortest path homotopic to the route
    (``xy``, its W(s) ``width``, m) in its channel (its discs at full radius less
    ``half_beam``) where the water keeps ``clearance`` m; the route's own length where the
    route itself leaves that region (a stretch narrower than the clearance)."""
    xy = np.asarray(xy, float)
    radius = np.asarray(width, float) - half_beam
    keep = thin_discs(xy, radius, spacing)
    region = with_ends(channel_region(water, xy[keep], radius[keep], clearance), xy)
    return taut_length(region, xy)


def with_ends(region: Any, guide: np.ndarray) -> Any:
    """``region`` and the guide's own line from its start until it first lies in the region,
    and from where it last does to its goal (as thin strips): start and goal may lie closer
    to the shore than the region's clearance (a berth), and the route's line joins them."""
    dense, _ = densify(np.asarray(guide, float), 1.0)
    inside = np.asarray(shapely.contains_xy(region, dense[:, 0], dense[:, 1]))
    if not inside.any():
        return region
    first, last = int(np.argmax(inside)), len(inside) - 1 - int(np.argmax(inside[::-1]))
    strips = [shapely.buffer(shapely.LineString(piece), 0.05, quad_segs=2)
              for piece in (dense[:first + 2], dense[last - 1:]) if len(piece) >= 2]
    return shapely.union_all([region, *strips])


def taut_length(region: Any, guide: np.ndarray) -> float:
    """The length (m) of :func:`shortest_homotopic`, or the guide's own where there is none."""
    path = shortest_homotopic(region, guide)
    xy = guide if path is None else path
    return float(arc_length(np.asarray(xy, float))[-1])
