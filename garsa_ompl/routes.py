"""Candidate routes between a start and a goal, with their W(s) profile, statistics and SPI.

Routes are the simple paths of the route network between the attached start and goal,
enumerated shortest first (Yen's algorithm) up to ``max_routes``, then ranked by SPI: routes
with no cross-section narrower than xi (SPI infinite) first, then by decreasing SPI, ties broken
by the shorter length (a detour into open water buys nothing once no section is narrow). The
W(s) profile is resampled at the midpoints of ``ceil(L / ds)`` equal arc-length steps, so a
route and its reverse give the same samples and the same SPI.

A route is *dominated* when another one has at least its SPI and its min DWC and is shorter.
Routes that differ only by which side of islands smaller than ``FAMILY_ISLAND_M2`` they pass
(buffered rocks and wrecks on a chart) are *variants* of one *family*: two routes are in the
same family when they wind the same number of times round every larger island (the winding
of route A followed by route B reversed, round a point of the island, is zero). By default
one route per family is reported, its best-ranked variant, with the family's size.
"""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass
from typing import Any

import networkx as nx
import numpy as np

from .errors import NoRouteError, ParameterError, is_int, point
from .network import Anchor, Pathway, RouteNetwork
from .spi import DEFAULT_XI_M, _check_xi, spi

DEFAULT_MAX_ROUTES = 1000
#: Islands smaller than this (m2, 1 ha: a rock or wreck cluster under the default 20 m hazard
#: buffer) do not make route families of their own.
FAMILY_ISLAND_M2 = 10_000.0

START, GOAL = "start", "goal"


@dataclass(frozen=True)
class Route:
    """One candidate route: polyline ``xy`` (local m) with exact DWC samples ``width`` (m)."""

    xy: np.ndarray
    width: np.ndarray
    nodes: tuple[Any, ...]
    ds: float
    xi: float

    @functools.cached_property
    def length(self) -> float:
        """Route length (m)."""
        return float(np.linalg.norm(np.diff(self.xy, axis=0), axis=1).sum())

    @property
    def s(self) -> np.ndarray:
        """Cumulative arc length (m) of the polyline vertices."""
        return np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(self.xy, axis=0), axis=1))]

    def profile(self) -> tuple[np.ndarray, np.ndarray]:
        """W(s) at the midpoints of ceil(L / ds) equal steps: (s in m, W in m)."""
        s = self.s
        n = max(1, math.ceil(s[-1] / self.ds - 1e-9))
        si = (np.arange(n) + 0.5) * (s[-1] / n)
        return si, np.interp(si, s, self.width)

    @functools.cached_property
    def mean_dwc(self) -> float:
        """Mean DWC over the profile (m)."""
        return float(self.profile()[1].mean())

    @functools.cached_property
    def min_dwc(self) -> float:
        """Smallest DWC met on the route (m)."""
        return float(self.width.min())

    @functools.cached_property
    def spi(self) -> float:
        """Safety Performance Index (eq. 9) of the profile."""
        return spi(self.profile()[1], self.xi)


@dataclass(frozen=True)
class Assessment:
    """The ranked routes between two points, best first."""

    routes: list[Route]
    truncated: bool
    start: Anchor
    goal: Anchor
    max_routes: int
    #: per reported route: Pareto-dominated by another reported route
    dominated: tuple[bool, ...] = ()
    #: per reported route: variants in its family (1 with ``all_variants``)
    variants: tuple[int, ...] = ()


def rank_key(route: Route) -> tuple[int, float, float]:
    """Sort key: infinite SPI first, then larger SPI, then shorter length."""
    value = route.spi
    return (0 if math.isinf(value) else 1, -value if math.isfinite(value) else 0.0,
            route.length)


def dominated(routes: list[Route]) -> np.ndarray:
    """Per route: another route has at least its SPI and min DWC and is shorter."""
    spi_v = np.array([r.spi for r in routes])
    mind = np.array([r.min_dwc for r in routes])
    length = np.array([r.length for r in routes])
    better = ((spi_v[None, :] >= spi_v[:, None]) & (mind[None, :] >= mind[:, None])
              & (length[None, :] < length[:, None] - 1e-9))
    return np.asarray(better.any(axis=1), dtype=bool)


def island_points(network: RouteNetwork, min_area: float = FAMILY_ISLAND_M2) -> np.ndarray:
    """The most inland point (pole of inaccessibility) of every island (hole of the water) of
    at least ``min_area`` m2."""
    import shapely
    from shapely.ops import polylabel

    pts = []
    for part in network.waterway.parts():
        for ring in part.interiors:
            hole = shapely.Polygon(ring)
            if hole.area >= min_area:
                pts.append(shapely.get_coordinates(polylabel(hole, tolerance=1.0))[0])
    return np.asarray(pts, float).reshape(-1, 2)


def winding_angles(xy: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Signed angle (rad) a polyline sweeps round each of ``points``."""
    if len(points) == 0:
        return np.zeros(0)
    a = xy[:-1, None, :] - points[None, :, :]
    b = xy[1:, None, :] - points[None, :, :]
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = (a * b).sum(axis=-1)
    return np.arctan2(cross, dot).sum(axis=0)


def _route_winding(route: Route, points: np.ndarray) -> np.ndarray:
    """Winding angles (rad) of a route round island points, on the route simplified to 1 m
    (no simplified path reaches an island's most inland point: islands of a hectare or more
    are tens of metres across)."""
    import shapely

    if len(points) == 0:
        return np.zeros(0)
    line = shapely.simplify(shapely.LineString(route.xy), 1.0, preserve_topology=False)
    return winding_angles(np.asarray(line.coords), points)


def assess(
    network: RouteNetwork,
    start: tuple[float, float],
    goal: tuple[float, float],
    xi: float = DEFAULT_XI_M,
    max_routes: int = DEFAULT_MAX_ROUTES,
    all_variants: bool = False,
) -> Assessment:
    """Every candidate route from ``start`` to ``goal`` (local m), ranked by SPI; one per
    family (see the module doc) unless ``all_variants``. ``max_routes`` caps the enumerated
    routes, shortest first."""
    _check_xi(xi)
    if not isinstance(network, RouteNetwork):
        raise ParameterError(f"network must be a RouteNetwork, got {type(network).__name__}")
    if not (is_int(max_routes) and max_routes >= 1):
        raise ParameterError(f"max_routes must be a positive integer, got {max_routes!r}")
    max_routes = int(max_routes)
    start, goal = point(start, "start"), point(goal, "goal")
    ww = network.waterway
    if math.hypot(float(start[0]) - float(goal[0]), float(start[1]) - float(goal[1])) < 1.0:
        raise ParameterError("start and goal are the same point (less than 1 m apart): "
                             "there is no passage to assess")
    a_start, a_goal = network.anchor(start), network.anchor(goal)
    if ww.part_index(a_start.point) != ww.part_index(a_goal.point):
        raise NoRouteError("start and goal lie in waters that are not connected")
    g = attach(network, [(START, a_start), (GOAL, a_goal)])
    simple, edge_of = _subdivided(g)
    _drop_dead_ends(simple, (START, GOAL))
    try:
        paths = nx.shortest_simple_paths(simple, START, GOAL, weight="length")
        found = list(itertools.islice(paths, max_routes + 1))
    except nx.NetworkXNoPath:
        raise NoRouteError("start and goal lie in waters that are not connected") from None
    truncated = len(found) > max_routes
    # Streamed: each route is built, scored and assigned to its family, and only each
    # family's best-ranked variant keeps its geometry (all of them with all_variants).
    points = island_points(network) if not all_variants else np.zeros((0, 2))
    ref: np.ndarray | None = None
    best: dict[Any, Route] = {}
    count: dict[Any, int] = {}
    for n_found, path in enumerate(found[:max_routes]):
        pieces: list[Pathway] = []
        nodes: list[Any] = [path[0]]
        for a, mid, b in zip(path[0:-2:2], path[1:-1:2], path[2::2], strict=True):
            u, v, k = edge_of[mid]
            data = g.edges[u, v, k]
            pw: Pathway = data["pathway"]
            pieces.append(pw if data["tail"] == a else pw.reversed())
            nodes.append(b)
        xy = np.concatenate([pieces[0].xy] + [p.xy[1:] for p in pieces[1:]])
        w = np.concatenate([pieces[0].width] + [p.width[1:] for p in pieces[1:]])
        route = Route(xy, w, tuple(nodes), network.ds, float(xi))
        if all_variants:
            fam: Any = n_found
        else:
            angles = _route_winding(route, points)
            ref = angles if ref is None else ref
            fam = tuple(int(v) for v in np.rint((angles - ref) / (2 * math.pi)))
        count[fam] = count.get(fam, 0) + 1
        if fam not in best or rank_key(route) < rank_key(best[fam]):
            best[fam] = route
    order = sorted(best, key=lambda f: rank_key(best[f]))
    routes = [best[f] for f in order]
    variants = [count[f] for f in order]
    return Assessment(routes, truncated, a_start, a_goal, max_routes,
                      tuple(bool(d) for d in dominated(routes)), tuple(variants))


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


def _drop_dead_ends(g: nx.Graph, keep: tuple[Any, ...]) -> None:
    """Remove, in place, the branches no simple path between the ``keep`` nodes can use:
    nodes of degree <= 1 other than those, repeatedly (Yen's spur searches would explore
    them for every route)."""
    leaves = [n for n, d in g.degree() if d <= 1 and n not in keep]
    while leaves:
        nbrs = {m for n in leaves for m in g.neighbors(n)}
        g.remove_nodes_from(leaves)
        leaves = [n for n in nbrs if n in g and g.degree(n) <= 1 and n not in keep]


def _subdivided(g: nx.MultiGraph) -> tuple[nx.Graph, dict[Any, tuple[Any, Any, int]]]:
    """A simple graph with a middle node on every multigraph edge (for Yen's algorithm)."""
    simple = nx.Graph()
    edge_of: dict[Any, tuple[Any, Any, int]] = {}
    for u, v, k, pw in g.edges(keys=True, data="pathway"):
        mid = ("edge", u, v, k)
        half = pw.length / 2.0
        simple.add_edge(u, mid, length=half)
        simple.add_edge(mid, v, length=half)
        edge_of[mid] = (u, v, k)
    return simple, edge_of
