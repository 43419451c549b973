"""The route network: junctions and dead ends joined by pathways that carry their W(s) profile.

Built from the exact medial axis (:mod:`garsa_ompl.width.medial_axis`) in three vectorised steps:

1. **Chains.** Axis edges meeting at vertices of degree 2 are joined into chains; chain ends are
   the vertices of degree 1 (dead ends) and of degree >= 3 (junctions: three or more nearest
   boundary elements, the paper's intersections).
2. **Pruning** (one rule, scale-aware). A dead-end chain from leaf ``l`` to junction ``j`` is
   spurious when the inscribed disc at its leaf reaches less than
   ``max(prune_ratio * r_j, prune_min_m)`` beyond the disc at its junction, i.e. when
   ``length + r_l - r_j < max(prune_ratio * r_j, prune_min_m)``. Convex corners (a 90 degree
   corner gives ``0.41 r_j``) and boundary noise (a bump of height ``h`` gives about ``h``) are
   removed; a real side basin reaches far beyond the junction's disc and stays. The rule is
   applied repeatedly until nothing changes; a junction never loses all of its branches.
3. **Pathways.** Every remaining chain becomes a graph edge holding its polyline and exact DWC
   samples; a closed chain without a junction (a basin round an island) gets one ``loop`` node.

Start and goal attach as the paper's virtual ship moves (section II-C): see
:mod:`garsa_ompl.network.attach`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol, TypeVar

import networkx as nx
import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order, connected_components

from ..errors import ParameterError, ResourceError
from ..polyline import arc_length, segment_lengths
from ..water.polygons import polygonal_part
from ..water.traffic import ZONE
from ..water.waterway import DEFAULT_TOLERANCE_M, Waterway
from ..width.medial_axis import Samples, medial_axis, paused_gc

DEFAULT_PRUNE_RATIO = 0.5
#: Ridge samples at most (about 24 bytes each in the network, a few times that while built).
MAX_RIDGE_SAMPLES = 50_000_000


class AxisLike(Protocol):
    """What the network needs of a ridge: the exact axis or the march's."""

    @property
    def vertex_xy(self) -> np.ndarray: ...

    @property
    def vertex_r(self) -> np.ndarray: ...

    @property
    def edge_uv(self) -> np.ndarray: ...

    @property
    def edge_length(self) -> np.ndarray: ...

    @property
    def n_edges(self) -> int: ...

    def sample(self, edges: np.ndarray | None = None, ds: float | None = None,
               reverse: np.ndarray | None = None,
               skip_first: np.ndarray | None = None) -> Samples: ...

    def edge_samples(self, e: int) -> tuple[np.ndarray, np.ndarray]: ...

    def bounds(self) -> np.ndarray: ...


DEFAULT_PRUNE_MIN_M = 5.0


@dataclass(frozen=True)
class Pathway:
    """A polyline on the ridge (local m) with its DWC samples ``width`` (m), from ``u`` to ``v``."""

    xy: np.ndarray
    width: np.ndarray

    @property
    def s(self) -> np.ndarray:
        """Cumulative arc length (m) at every sample."""
        return arc_length(self.xy)

    @property
    def length(self) -> float:
        """Length (m)."""
        return float(segment_lengths(self.xy).sum())

    def reversed(self) -> Pathway:
        return Pathway(self.xy[::-1], self.width[::-1])

    def cut(self, s_cuts: list[float],
            clearance: Callable[[np.ndarray], float] | None = None) -> list[Pathway]:
        """Split at increasing arc lengths ``s_cuts`` (m) into ``len(s_cuts) + 1`` pathways;
        the width at a cut is interpolated, and at most ``clearance(xy)`` (m) where given
        (interpolating a ridge's widths can overstate the point's own clearance)."""
        s = self.s
        pieces: list[Pathway] = []
        lo_s, lo_xy, lo_w = 0.0, self.xy[0], self.width[0]
        for sc in [*s_cuts, s[-1]]:
            inner = (s > lo_s) & (s < sc)
            xy_c = np.array([np.interp(sc, s, self.xy[:, 0]), np.interp(sc, s, self.xy[:, 1])])
            w_c = float(np.interp(sc, s, self.width))
            if clearance is not None and sc < s[-1]:
                w_c = min(w_c, float(clearance(xy_c)))
            xy = np.vstack([lo_xy, self.xy[inner], xy_c])
            w = np.r_[lo_w, self.width[inner], w_c]
            pieces.append(Pathway(xy, w))
            lo_s, lo_xy, lo_w = sc, xy_c, w_c
        return pieces


T = TypeVar("T")


class Indexes:
    """Indexes derived from one network, each built once on first use: one per type and key
    (e.g. the ridge's R-tree for attachment, the axis's discs per spacing for the field)."""

    def __init__(self) -> None:
        self._built: dict[tuple[type, Hashable], object] = {}

    def get(self, kind: type[T], key: Hashable, build: Callable[[], T]) -> T:
        """The ``kind`` index for ``key``, built by ``build()`` the first time."""
        slot = (kind, key)
        if slot not in self._built:
            self._built[slot] = build()
        found = self._built[slot]
        assert isinstance(found, kind)
        return found


@dataclass
class RouteNetwork:
    """The waterway's route network (networkx MultiGraph) in local metres.

    Nodes carry ``kind`` ('junction', 'dead_end' or 'loop'), ``xy`` and ``dwc`` (m); edges carry
    ``pathway`` (a :class:`Pathway` oriented from the edge's ``tail`` node).
    """

    waterway: Waterway
    axis: AxisLike
    kept: np.ndarray
    graph: nx.MultiGraph
    ds: float
    tolerance: float
    #: Taken off every width (m): the largest distance from an original boundary vertex to
    #: the simplified boundary the network was built on, so that each width is at most the
    #: original water's clearance and at least it less ``tolerance``.
    deviation: float = 0.0
    #: derived indexes (the ridge's R-tree, the axis's discs), built on first use by the
    #: stages that need them
    indexes: Indexes = field(default_factory=lambda: Indexes(), repr=False, compare=False)

    # -- summary ---------------------------------------------------------------------------
    def count(self, kind: str) -> int:
        return sum(1 for _, k in self.graph.nodes(data="kind") if k == kind)

    @property
    def length_m(self) -> float:
        """Total pathway length (m)."""
        return float(sum(p.length for _, _, p in self.graph.edges(data="pathway")))

    def summary(self) -> dict[str, Any]:
        """Counts of the waterway's own network (no start/goal attachments)."""
        return {
            "junctions": self.count("junction"),
            "dead_ends": self.count("dead_end"),
            "edges": self.graph.number_of_edges(),
            "length_m": round(self.length_m, 3),
        }

    def pathway(self, u: Any, v: Any, key: int) -> Pathway:
        """The pathway of edge (u, v, key) oriented from ``u`` to ``v``."""
        data = self.graph.edges[u, v, key]
        p: Pathway = data["pathway"]
        return p if data["tail"] == u else p.reversed()


def build_network(
    waterway: Waterway,
    ds: float = 1.0,
    tolerance: float = DEFAULT_TOLERANCE_M,
    prune_ratio: float = DEFAULT_PRUNE_RATIO,
    prune_min_m: float = DEFAULT_PRUNE_MIN_M,
    method: str = "exact",
) -> RouteNetwork:
    """Build the route network of a waterway (see the module doc).

    Parameters
    ----------
    waterway : the navigable water, in its local metric frame.
    ds : float
        Largest spacing (m) of the W(s) samples along the ridge.
    tolerance : float
        Largest amount (m) by which a reported width may understate the original water's
        clearance; the boundary is simplified by about half of it.
    prune_ratio, prune_min_m : float
        The pruning rule: a dead-end branch stays when its leaf disc reaches more than
        ``max(prune_ratio * r_junction, prune_min_m)`` (m) beyond its junction's disc.
    method : {"exact", "march"}
        The segment Voronoi (:mod:`garsa_ompl.width.medial_axis`), or the paper's virtual ship
        (:mod:`garsa_ompl.width.march`) with v = 1 m/s and dt = ``ds`` s.

    Returns
    -------
    RouteNetwork
        Junctions, dead ends and pathways carrying W(s) in m, every width a lower bound.
    """
    for name, val, least in (("ds", ds, 0.0), ("tolerance", tolerance, None),
                             ("prune_ratio", prune_ratio, 0.0), ("prune_min_m", prune_min_m,
                                                                 None)):
        ok = isinstance(val, (int, float, np.integer, np.floating)) and not isinstance(
            val, bool) and math.isfinite(val) and (val > least if least is not None
                                                   else val >= 0)
        if not ok:
            need = "a positive number" if least is not None else "a number >= 0"
            raise ParameterError(f"{name} must be {need}, got {val!r}")
    if method not in ("exact", "march"):
        raise ParameterError(f"unknown method {method!r} (use 'exact' or 'march')")
    if not isinstance(waterway, Waterway):
        raise ParameterError(f"waterway must be a Waterway, got {type(waterway).__name__}")
    # the ridge is about as long as half the boundary: refuse a spacing that would sample it
    # past the limit before building anything
    est = 0.5 * float(waterway.water.length) / ds
    if est > MAX_RIDGE_SAMPLES:
        raise ResourceError(
            f"ds = {ds:g} m would sample the ridge about {est:.2g} times (limit "
            f"{MAX_RIDGE_SAMPLES:.2g}); raise --ds")
    simple = waterway.simplification(tolerance)
    # Widths are measured in the simplified water and lowered by its measured deviation: at
    # most the original's clearance, and at least it less twice the deviation (<= tolerance).
    water, deviation = simple.water, simple.deviation
    if 2.0 * deviation > tolerance + 0.01:
        # a topology repair moved the boundary further: clip to the original water instead
        # (clearances in water inside the original are lower bounds with no shift)
        water = polygonal_part(shapely.intersection(water, waterway.water))
        deviation = 0.0
    zones = separation_zones(waterway)
    if zones is not None:
        # a separation zone is a barrier for the network (COLREG 10): the ridge runs down each
        # lane beside it, not along the zone's centre line; widths measured to its edge are
        # lower bounds of the water's
        water = polygonal_part(shapely.difference(water, zones))
    axis: AxisLike
    with paused_gc():
        if method == "exact":
            axis = medial_axis(water, ds=ds)
        else:
            from ..width.march import march_axis

            axis = march_axis(water, v=1.0, dt=ds)
        kept = prune(axis, prune_ratio, prune_min_m)
        graph = _pathway_graph(axis, kept, deviation)
    return RouteNetwork(waterway, axis, kept, graph, float(ds), float(tolerance),
                        deviation=deviation)


def separation_zones(waterway: Waterway) -> Any:
    """The waterway's traffic separation zones as one geometry (local m), or None."""
    zones = [a.geometry for a in waterway.traffic if a.kind == ZONE]
    return shapely.union_all(zones) if zones else None


def _chains(uv: np.ndarray, nv: int) -> tuple[np.ndarray, np.ndarray]:
    """Chain id of every edge (edges joined through degree-2 vertices) and vertex degrees."""
    m = len(uv)
    deg = np.bincount(uv.ravel(), minlength=nv)
    inc_v = uv.ravel()
    inc_e = np.repeat(np.arange(m), 2)
    order = np.argsort(inc_v, kind="stable")
    inc_v, inc_e = inc_v[order], inc_e[order]
    two = deg[inc_v] == 2
    first = two & np.r_[True, inc_v[1:] != inc_v[:-1]]
    i = np.flatnonzero(first)
    links = coo_matrix((np.ones(len(i)), (inc_e[i], inc_e[i + 1])), shape=(m, m))
    _, chain = connected_components(links, directed=False)
    return chain, deg


def prune(axis: AxisLike, prune_ratio: float = DEFAULT_PRUNE_RATIO,
          prune_min_m: float = DEFAULT_PRUNE_MIN_M) -> np.ndarray:
    """Mask of the axis edges that survive the pruning rule of the module docstring."""
    nv = len(axis.vertex_xy)
    r = axis.vertex_r
    alive = np.ones(axis.n_edges, bool)
    for _ in range(10_000):
        ids = np.flatnonzero(alive)
        uv = axis.edge_uv[ids]
        chain, deg = _chains(uv, nv)
        nc = int(chain.max()) + 1 if len(chain) else 0
        length = np.bincount(chain, weights=axis.edge_length[ids], minlength=nc)
        # Chain ends: incidences at vertices of degree != 2.
        inc_v = uv.ravel()
        inc_c = np.repeat(chain, 2)
        end = deg[inc_v] != 2
        end_v, end_c = inc_v[end], inc_c[end]
        leaf_v = np.full(nc, -1)
        root_v = np.full(nc, -1)
        n_leaf = np.bincount(end_c[deg[end_v] == 1], minlength=nc)
        n_root = np.bincount(end_c[deg[end_v] >= 3], minlength=nc)
        leaf_v[end_c[deg[end_v] == 1]] = end_v[deg[end_v] == 1]
        root_v[end_c[deg[end_v] >= 3]] = end_v[deg[end_v] >= 3]
        cand = np.flatnonzero((n_leaf == 1) & (n_root == 1))
        if cand.size == 0:
            break
        rr, rl = r[root_v[cand]], r[leaf_v[cand]]
        ext = length[cand] + rl - rr
        spurious = ext < np.maximum(prune_ratio * rr, prune_min_m)
        cand, ext = cand[spurious], ext[spurious]
        if cand.size == 0:
            break
        # Never strip a junction of every branch: keep its most significant leaf chain.
        roots = root_v[cand]
        n_cut = np.bincount(roots, minlength=nv)
        over = np.flatnonzero(n_cut[roots] >= deg[roots])
        if over.size:
            spare = set()
            order = over[np.lexsort((-ext[over], roots[over]))]
            seen: set[int] = set()
            for j in order.tolist():
                if int(roots[j]) not in seen:
                    seen.add(int(roots[j]))
                    spare.add(j)
            cand = np.array([c for j, c in enumerate(cand.tolist()) if j not in spare], int)
            if cand.size == 0:
                break
        dead = np.isin(chain, cand)
        alive[ids[dead]] = False
    return alive


def _pathway_graph(axis: AxisLike, kept: np.ndarray, shift: float = 0.0) -> nx.MultiGraph:
    """The networkx graph of the kept chains (see module docstring); widths less ``shift``
    (m, the simplification's deviation: widths against the original water, lower bounds)."""
    ids = np.flatnonzero(kept)
    uv = axis.edge_uv[ids]
    nv = len(axis.vertex_xy)
    deg = np.bincount(uv.ravel(), minlength=nv)
    walks = _walks(uv, deg)
    # every walk's samples in walking order, the vertex two edges share once
    first = np.zeros(len(walks.edges), bool)
    first[np.cumsum(walks.edge_count) - walks.edge_count] = True
    samples = axis.sample(ids[walks.edges], reverse=walks.flips, skip_first=~first)
    xy, w = samples.xy, np.maximum(samples.r - shift, 0.0)
    bounds = samples.offset[np.r_[0, np.cumsum(walks.edge_count)]].tolist()
    g = nx.MultiGraph()
    for k, (v0, v1, loop) in enumerate(zip(walks.v0.tolist(), walks.v1.tolist(),
                                           walks.loop.tolist(), strict=True)):
        if loop:
            g.add_node(v0, kind="loop")
        lo, hi = bounds[k], bounds[k + 1]
        g.add_edge(v0, v1, pathway=Pathway(xy[lo:hi], w[lo:hi]), tail=v0)
    degl = deg.tolist()
    for n, data in g.nodes(data=True):
        d = degl[n]
        data["kind"] = "loop" if data.get("kind") == "loop" else (
            "junction" if d >= 3 else "dead_end")
        data["xy"] = tuple(axis.vertex_xy[n])
        data["dwc"] = max(float(axis.vertex_r[n]) - shift, 0.0)
    return g


class _Walks(NamedTuple):
    """Walks along chains: walk k runs from vertex ``v0[k]`` to ``v1[k]`` (``loop[k]``: a
    closed cycle) over the next ``edge_count[k]`` of ``edges``, each walked backwards where
    ``flips``."""

    v0: np.ndarray
    v1: np.ndarray
    loop: np.ndarray
    edges: np.ndarray
    flips: np.ndarray
    edge_count: np.ndarray


def _walks(uv: np.ndarray, deg: np.ndarray) -> _Walks:
    """Every chain of edges ``uv`` (joined through degree-2 vertices, degrees ``deg``) as one
    walk: from its first end (degree != 2) in (vertex, edge) order, then the closed cycles from
    their lowest edge, forwards along it. Vectorised: the walk order inside every chain is a
    breadth-first order from a virtual root joined to every walk's first edge."""
    m = len(uv)
    inc_v = uv.ravel()
    inc_e = np.repeat(np.arange(m), 2)
    order = np.argsort(inc_v, kind="stable")  # incidences by vertex, then edge
    inc_v, inc_e = inc_v[order], inc_e[order]
    two = deg[inc_v] == 2
    i = np.flatnonzero(two & np.r_[True, inc_v[1:] != inc_v[:-1]])
    la, lb, lv = inc_e[i], inc_e[i + 1], inc_v[i]  # edges la and lb meet at vertex lv
    links = coo_matrix((np.ones(len(i)), (la, lb)), shape=(m, m))
    n_chains, chain = connected_components(links, directed=False)
    # A chain with ends starts at its first end incidence; a cycle at its lowest edge.
    end = ~two
    first_end = np.full(n_chains, -1)
    c_end = chain[inc_e[end]]
    _, at = np.unique(c_end, return_index=True)
    first_end[c_end[at]] = np.flatnonzero(end)[at]
    cyc = first_end < 0
    start_e = np.empty(n_chains, np.int64)
    start_v = np.empty(n_chains, np.int64)
    start_e[~cyc] = inc_e[first_end[~cyc]]
    start_v[~cyc] = inc_v[first_end[~cyc]]
    low = np.full(n_chains, m)
    np.minimum.at(low, chain, np.arange(m))
    start_e[cyc] = low[cyc]
    start_v[cyc] = uv[low[cyc], 0]
    # walk order: chains with ends by their first end incidence, then cycles by lowest edge
    rank = np.empty(n_chains, np.int64)
    rank[np.lexsort((np.where(cyc, start_e, first_end), cyc))] = np.arange(n_chains)
    # cut every cycle behind its first edge, so that it is walked forwards
    cut = cyc[chain[la]] & (lv == start_v[chain[la]]) & (
        (la == start_e[chain[la]]) | (lb == start_e[chain[la]]))
    root = m
    rows = np.r_[la[~cut], np.full(n_chains, root)]
    cols = np.r_[lb[~cut], start_e]
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(m + 1, m + 1)).tocsr()
    bfs, pred = breadth_first_order(graph, root, directed=False, return_predecessors=True)
    bfs = bfs[1:]
    seq = bfs[np.argsort(rank[chain[bfs]], kind="stable")]  # edges in walking order
    # the vertex each edge is entered by: the walk's start, else the one it shares with the
    # edge before it (of two shared, the one that is not the walk's start)
    c = chain[seq]
    p = pred[seq]
    is_first = seq == start_e[c]
    a, b = uv[seq, 0], uv[seq, 1]
    pa, pb = uv[np.where(is_first, seq, p), 0], uv[np.where(is_first, seq, p), 1]
    a_shared = (a == pa) | (a == pb)
    b_shared = (b == pa) | (b == pb)
    entry = np.where(a_shared & ~(b_shared & (a == start_v[c])), a, b)
    entry = np.where(is_first, start_v[c], entry)
    flips = a != entry
    per_chain = np.bincount(c, minlength=n_chains)[np.argsort(rank)]
    last = seq[np.cumsum(per_chain) - 1]
    last_flip = flips[np.cumsum(per_chain) - 1]
    by_rank = np.argsort(rank)
    v1 = np.where(last_flip, uv[last, 0], uv[last, 1])
    return _Walks(start_v[by_rank], v1, cyc[by_rank], seq, flips, per_chain)
