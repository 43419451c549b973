"""Start and goal onto the route network, the way the paper's virtual ship moves (II-C).

From the point, straight away from the nearest boundary element until it is equidistant to two
(the first hit of the ridge of the full, unpruned medial axis); that straight move is one
cross-section, whose DWC is the ridge's clearance there. Then along the ridge, if the hit is
on a pruned branch, to the nearest network vertex. :func:`anchor` records where the point
joins (an :class:`Anchor`); :func:`attach` joins anchors into a copy of the network graph,
cutting pathways where they join mid-way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import networkx as nx
import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from ..errors import PointError
from ..polyline import arc_length, project
from ..water.traffic import ZONE
from ..water.waterway import Waterway
from .graph import Pathway, RouteNetwork, separation_zones


@dataclass(frozen=True)
class Anchor:
    """Where a point joins the network: on ``edge`` at arc length ``s`` (m) from the edge's
    pathway's tail node (its ``tail`` attribute)."""

    point: tuple[float, float]
    edge: tuple[Any, Any, int]
    s: float
    connector: Pathway


def off_water(waterway: Any, x: float, y: float) -> str | None:
    """Where a local point (m) lies when it is not in the water ("outside the map", "on
    land", or a chart's reason: "in water charted 3.6 m deep, too shallow for ..."); None
    in water."""
    if bool(waterway.contains(x, y)):
        return None
    xmin, ymin, xmax, ymax = waterway.water.bounds
    where = "outside the map" if not (xmin <= x <= xmax and ymin <= y <= ymax) else "on land"
    if waterway.explain is not None:
        where = waterway.explain(x, y) or where
    return str(where)


def anchor(network: RouteNetwork, point: tuple[float, float]) -> Anchor:
    """Attach a local point (m) the way the paper's virtual ship moves; see module doc."""
    x, y = float(point[0]), float(point[1])
    if not (math.isfinite(x) and math.isfinite(y)):
        raise PointError(f"point {x},{y} is not a finite coordinate")
    ww = network.waterway
    where = off_water(ww, x, y)
    if where is not None:
        raise PointError(f"point {_fmt(ww, (x, y))} is {where}")
    for area in ww.traffic:
        if area.kind == ZONE and area.geometry.contains(shapely.Point(x, y)):
            raise PointError(f"point {_fmt(ww, (x, y))} is inside {area.label()}, which ships "
                             "may only cross (COLREG Rule 10): start and end outside it")
    p = np.array([x, y])
    zones = separation_zones(ww)  # the network's own boundary has them
    boundary = ww.water.boundary if zones is None else shapely.union(ww.water.boundary,
                                                                     zones.boundary)
    q = np.asarray(shapely.shortest_line(shapely.Point(x, y), boundary).coords[1])
    away = p - q
    dist = float(np.hypot(*away))
    hit, r_hit, edge = _first_ridge_hit(network, p, away / dist if dist > 0 else None)
    # The straight move away from the boundary is one cross-section whose DWC is r_hit.
    legs_xy = [p, hit]
    legs_w = [r_hit, r_hit]
    if not network.kept[edge]:
        path_xy, path_w = _ridge_to_network(network, edge, hit)
        legs_xy.extend(path_xy)
        legs_w.extend(path_w)
    junction_xy = np.asarray(legs_xy[-1])
    e, s = _locate_on_network(network, junction_xy)
    # widths against the original water: less the simplification's deviation
    w = np.maximum(np.asarray(legs_w, float) - network.deviation, 0.0)
    connector = Pathway(np.asarray(legs_xy, float), w)
    return Anchor((x, y), e, s, connector)


@dataclass(frozen=True)
class PathwaySegments:
    """One pathway's polyline as segments (n, 2, 2) with the arc length (m) of its vertices."""

    edge: tuple[Any, Any, int]
    segments: np.ndarray
    s: np.ndarray


@dataclass(frozen=True)
class RidgeIndex:
    """R-tree of the full (unpruned) axis's edges, and the network's pathways as segments:
    where a ray from a point first meets the ridge, and where a ridge point lies on the
    network."""

    tree: shapely.STRtree
    pathways: list[PathwaySegments]

    @classmethod
    def of(cls, network: RouteNetwork) -> RidgeIndex:
        """Build the index of ``network``."""
        pathways = [PathwaySegments((u, v, k), np.stack([p.xy[:-1], p.xy[1:]], axis=1), p.s)
                    for u, v, k, p in network.graph.edges(keys=True, data="pathway")]
        return cls(shapely.STRtree(shapely.box(*network.axis.bounds().T)), pathways)


def _index(network: RouteNetwork) -> RidgeIndex:
    """The network's ridge index, built on first use."""
    return network.indexes.get(RidgeIndex, None, lambda: RidgeIndex.of(network))


def _first_ridge_hit(network: RouteNetwork, p: np.ndarray,
                     direction: np.ndarray | None) -> tuple[np.ndarray, float, int]:
    """First point of the full ridge on the ray from ``p``: (xy, clearance, axis edge)."""
    tree = _index(network).tree
    if direction is not None:
        reach = float(network.axis.vertex_r.max()) * 2.0 + 10.0 * network.ds
        ray = shapely.LineString([p, p + direction * reach])
        cand = tree.query(ray)
        if cand.size:
            seg, rr, edge_of = network.axis.sample(cand).pieces()
            a, e = seg[:, 0], seg[:, 1] - seg[:, 0]
            d = direction
            w = a - p
            denom = d[0] * e[:, 1] - d[1] * e[:, 0]
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]) / denom
                f = (w[:, 0] * d[1] - w[:, 1] * d[0]) / denom
            ok = np.isfinite(t) & (t >= -1e-9) & (f >= -1e-9) & (f <= 1 + 1e-9)
            if ok.any():
                j = int(np.flatnonzero(ok)[np.argmin(t[ok])])
                fj = float(np.clip(f[j], 0.0, 1.0))
                hit = p + d * max(float(t[j]), 0.0)
                return hit, float(rr[j, 0] + fj * (rr[j, 1] - rr[j, 0])), int(edge_of[j])
    return _nearest_ridge(network, p)


def _nearest_ridge(network: RouteNetwork, p: np.ndarray) -> tuple[np.ndarray, float, int]:
    tree = _index(network).tree
    pt = shapely.Point(p)
    cand = tree.query(pt)
    if cand.size == 0:
        cand = np.atleast_1d(tree.nearest(pt))
    seg, rr, edge_of = network.axis.sample(cand).pieces()
    j, f, _ = project(seg[:, 0], seg[:, 1], p)
    return (seg[j, 0] + f * (seg[j, 1] - seg[j, 0]), float(rr[j, 0] + f * (rr[j, 1] - rr[j, 0])),
            int(edge_of[j]))


def _ridge_to_network(network: RouteNetwork, edge: int,
                      hit: np.ndarray) -> tuple[list[np.ndarray], list[float]]:
    """Follow the (pruned) ridge from ``hit`` on ``edge`` to the nearest network vertex."""
    ax = network.axis
    nv = len(ax.vertex_xy)
    uv = ax.edge_uv
    graph = coo_matrix((np.r_[ax.edge_length, ax.edge_length] + 1e-12,
                        (np.r_[uv[:, 0], uv[:, 1]], np.r_[uv[:, 1], uv[:, 0]])),
                       shape=(nv, nv)).tocsr()
    on_net = np.zeros(nv, bool)
    on_net[uv[network.kept].ravel()] = True
    xy, r = ax.edge_samples(edge)
    s = arc_length(xy)
    s_hit = _arc_position(xy, s, hit)
    dist, pred = dijkstra(graph, indices=[uv[edge, 0], uv[edge, 1]], return_predecessors=True)
    dist[0] += s_hit
    dist[1] += s[-1] - s_hit
    target = np.where(on_net, dist, np.inf)
    end_idx = np.unravel_index(np.argmin(target), target.shape)
    side, goal = int(end_idx[0]), int(end_idx[1])
    # From hit to the end vertex of this edge on the chosen side.
    if side == 0:
        inner = s < s_hit
        out_xy = list(xy[inner][::-1])
        out_w = list(r[inner][::-1])
    else:
        inner = s > s_hit
        out_xy = list(xy[inner])
        out_w = list(r[inner])
    chain = []
    v = goal
    while v != uv[edge, side] and v >= 0:
        chain.append(v)
        v = pred[side, v]
    chain.append(uv[edge, side])
    chain.reverse()
    for k in range(len(chain) - 1):
        a, b = chain[k], chain[k + 1]
        cand = np.flatnonzero(((uv[:, 0] == a) & (uv[:, 1] == b)) |
                              ((uv[:, 0] == b) & (uv[:, 1] == a)))
        e2 = int(cand[np.argmin(ax.edge_length[cand])])
        exy, er = ax.edge_samples(e2)
        if uv[e2, 0] != a:
            exy, er = exy[::-1], er[::-1]
        out_xy.extend(exy[1:])
        out_w.extend(er[1:])
    return out_xy, out_w


def _locate_on_network(network: RouteNetwork,
                       pt: np.ndarray) -> tuple[tuple[Any, Any, int], float]:
    best: tuple[float, tuple[Any, Any, int] | None, float] = (math.inf, None, 0.0)
    for piece in _index(network).pathways:
        seg, s = piece.segments, piece.s
        j, f, d = project(seg[:, 0], seg[:, 1], pt)
        if d < best[0]:
            best = (d, piece.edge, float(s[j] + f * (s[j + 1] - s[j])))
    assert best[1] is not None
    return best[1], best[2]


def attach(network: RouteNetwork, anchors: list[tuple[str, Anchor]]) -> nx.MultiGraph:
    """A copy of the network graph with each anchor's node joined by its connector."""
    g = network.graph.copy()
    ww = network.waterway

    def exact(xy: np.ndarray) -> float:
        """The join point's own clearance (m) against the original water."""
        return float(ww.clearance(xy[0], xy[1]))

    by_edge: dict[tuple[Any, Any, int], list[tuple[float, str, Anchor]]] = {}
    for name, anc in anchors:
        by_edge.setdefault(anc.edge, []).append((anc.s, name, anc))
    for (u, v, k), items in by_edge.items():
        data = g.edges[u, v, k]
        pw: Pathway = data["pathway"]
        tail = data["tail"]
        head = v if tail == u else u
        total = pw.length
        items.sort(key=lambda t: t[0])
        eps = 1e-6
        cuts, cut_nodes = [], []
        for s, name, anc in items:
            if s <= eps:
                join = tail
            elif s >= total - eps:
                join = head
            else:
                join = ("on", name)
                cuts.append(s)
                cut_nodes.append(join)
                g.add_node(join, kind="split", xy=tuple(anc.connector.xy[-1]),
                           dwc=float(anc.connector.width[-1]))
            g.add_node(name, kind=name, xy=anc.point, dwc=float(anc.connector.width[0]))
            g.add_edge(name, join, pathway=anc.connector, tail=name)
        if cuts:
            g.remove_edge(u, v, k)
            chain = [tail, *cut_nodes, head]
            for piece, a, b in zip(pw.cut(cuts, exact), chain[:-1], chain[1:], strict=True):
                g.add_edge(a, b, pathway=piece, tail=a)
    return g


def _arc_position(xy: np.ndarray, s: np.ndarray, p: np.ndarray) -> float:
    """Arc position (m) of the point of polyline ``xy`` (arc positions ``s``) nearest ``p``."""
    j, f, _ = project(xy[:-1], xy[1:], p)
    return float(s[j] + f * (s[j + 1] - s[j]))


def _fmt(ww: Waterway, xy: tuple[float, float]) -> str:
    m = ww.to_map(np.array([xy]))[0]
    digits = 6 if ww.map_crs.is_geographic else 2
    return f"{m[0]:.{digits}f},{m[1]:.{digits}f}"
