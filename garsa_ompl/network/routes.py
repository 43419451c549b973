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

from ..errors import NoRouteError, ParameterError
from ..polyline import arc_length
from ..ship import DEFAULT_XI_M, ShipProfile, check_xi
from ..validate import is_int, point
from ..water.traffic import TrafficRules
from ..water.waterway import Waterway
from .attach import Anchor, anchor, attach
from .graph import Pathway, RouteNetwork
from .ranking import MAX_DETOUR, Ranking, rank
from .simple_paths import BACKWARD, FORWARD, shortest_simple_paths
from .spi import spi

DEFAULT_MAX_ROUTES = 1000
#: Families reported at most (the best by SPI and length; the others are counted): a coastal
#: cell's islets make thousands, and each kept route holds its whole geometry.
MAX_FAMILIES = 20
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
        return float(self.s[-1])

    @functools.cached_property
    def s(self) -> np.ndarray:
        """Cumulative arc length (m) of the polyline vertices."""
        return arc_length(self.xy)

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
    #: the SPI's DWC threshold (m) the routes were ranked with
    xi: float = DEFAULT_XI_M
    #: the navigator's rule per route (taut lengths, fit, tight, detour), in this order
    ranking: Ranking | None = None
    #: families found beyond the ``MAX_FAMILIES`` best, not reported (their variants not
    #: counted in ``variants``)
    families_left_out: int = 0


def rank_key(route: Route) -> tuple[int, float, float]:
    """Sort key: infinite SPI first, then larger SPI, then shorter length."""
    value = route.spi
    return (0 if math.isinf(value) else 1, -value if math.isfinite(value) else 0.0,
            route.length)


def dominated(routes: list[Route], lengths: list[float] | None = None) -> np.ndarray:
    """Per route: another route has at least its SPI and min DWC and is shorter (by
    ``lengths``, m: the taut lengths where known; default the ridge lengths)."""
    spi_v = np.array([r.spi for r in routes])
    mind = np.array([r.min_dwc for r in routes])
    length = np.array(lengths if lengths is not None else [r.length for r in routes])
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


def winding_angles(xy: np.ndarray, points: np.ndarray, chunk: int | None = None) -> np.ndarray:
    """Signed angle (rad) a polyline ``xy`` (m) sweeps round each of ``points`` (m); additive
    along the polyline, so a route's winding is the sum of its pathways'. Worked in chunks of
    segments sized so that a chunk's arrays stay near 2 M values whatever the number of
    islands (a coastal cell has thousands)."""
    total = np.zeros(len(points))
    if len(points) == 0 or len(xy) < 2:
        return total
    if chunk is None:
        chunk = max(16, 2_000_000 // len(points))
    for i in range(0, len(xy) - 1, chunk):
        part = xy[i:i + chunk + 1]
        a = part[:-1, None, :] - points[None, :, :]
        b = part[1:, None, :] - points[None, :, :]
        cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
        dot = (a * b).sum(axis=-1)
        total += np.arctan2(cross, dot).sum(axis=0)
    return total


def assess(
    network: RouteNetwork,
    start: tuple[float, float],
    goal: tuple[float, float],
    xi: float = DEFAULT_XI_M,
    max_routes: int = DEFAULT_MAX_ROUTES,
    all_variants: bool = False,
    anchors: tuple[Anchor, Anchor] | None = None,
    ship: ShipProfile | None = None,
    max_detour: float = MAX_DETOUR,
) -> Assessment:
    """Every candidate route from ``start`` to ``goal``, ranked by SPI (see the module doc).

    Parameters
    ----------
    network : the route network.
    start, goal : (x, y) in local metres, in the same water body.
    xi : float
        The SPI's DWC threshold (m).
    max_routes : int
        Cap on the enumerated routes, shortest first.
    all_variants : bool
        Report every route, not one per family.
    anchors : (Anchor, Anchor), optional
        ``attach.anchor(network, start)`` and ``(network, goal)`` where the caller has them
        (a fleet study attaches each of its places once, not once per pair).
    ship : ShipProfile, optional
        The ship: with it the routes rank by the navigator's rule of
        :mod:`garsa_ompl.network.ranking` (fit, the ship's PIANC width, the detour, then
        SPI); without it by SPI, ties by the taut length.
    max_detour : float
        With a ship: the largest ratio of a route's taut length to the shortest suitable
        route's before SPI stops buying it (default 1.25).

    Returns
    -------
    Assessment
        The routes (length, W(s), min/mean DWC in m, SPI) best first, with their dominated
        marks and family sizes; ``truncated`` when more routes exist than ``max_routes``.
    """
    check_xi(xi)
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
    a_start, a_goal = anchors if anchors is not None else (anchor(network, start),
                                                             anchor(network, goal))
    if ww.part_index(a_start.point) != ww.part_index(a_goal.point):
        raise _not_connected(ww, a_start.point, a_goal.point)
    g = attach(network, [(START, a_start), (GOAL, a_goal)])
    rules = ww.traffic_rules if ww.traffic else None
    found: list[tuple[list[int], list[int]]] = []
    if ship is not None:
        # only the pathways the ship fits: on a coastal cell the shortest routes are
        # thousands of squeezes between islets no ship passes
        names, edge_keys, found = _enumerate(_fitting(g, ship.min_clearance), START, GOAL,
                                             max_routes + 1, rules)
    if not found:  # no ship, or it fits no route: every route, each marked
        names, edge_keys, found = _enumerate(g, START, GOAL, max_routes + 1, rules)
    if not found and rules:
        plain_names, plain_keys, plain = _enumerate(g, START, GOAL, 1)
        if plain:
            xy = _route_xy(g, plain_names, plain_keys, *plain[0])
            raise NoRouteError(
                "every route from start to goal runs against a traffic lane or along a "
                "separation zone (COLREG Rule 10); the shortest passes "
                + "; ".join(rules.describe(xy)))
    if not found:
        raise NoRouteError("start and goal lie in waters that are not connected")
    routes, variants, left_out = _families(network, g, names, edge_keys, found[:max_routes],
                                           xi, all_variants)
    order, ranking = rank(network, routes, ship,
                          max_detour if ship is not None else math.inf)
    routes = [routes[k] for k in order]
    variants = [variants[k] for k in order]
    lengths = [ranking.length(k, r.length) for k, r in enumerate(routes)]
    return Assessment(routes, len(found) > max_routes, a_start, a_goal, max_routes,
                      tuple(bool(d) for d in dominated(routes, lengths)), tuple(variants),
                      float(xi), ranking, left_out)


def _families(network: RouteNetwork, g: nx.MultiGraph, names: list[Any],
              edge_keys: list[tuple[Any, Any, int]], found: list[tuple[list[int], list[int]]],
              xi: float, all_variants: bool,
              max_families: int = MAX_FAMILIES) -> tuple[list[Route], list[int], int]:
    """The routes of ``found`` (node and edge ids, shortest first), one per family (the same
    winding round every island of a hectare or more) unless ``all_variants``, best first,
    with each family's number of variants, and how many families beyond the
    ``max_families`` best were left out. Streamed: each route is built, scored and assigned
    to its family; only the best ``max_families`` families' best variants keep their
    geometry (the rest keep a rank key and a count), so memory stays bounded however many
    families the islets of a coastal cell make."""
    points = island_points(network) if not all_variants else np.zeros((0, 2))
    ref: np.ndarray | None = None
    winding: dict[int, np.ndarray] = {}  # per edge id: its pathway's winding, tail to head
    best: dict[Any, Route] = {}
    key_of: dict[Any, tuple[int, float, float]] = {}
    count: dict[Any, int] = {}
    for n_found, (path_nodes, path_edges) in enumerate(found):
        pieces: list[Pathway] = []
        nodes: list[Any] = [names[path_nodes[0]]]
        angles = np.zeros(len(points))
        for a, e, b in zip(path_nodes[:-1], path_edges, path_nodes[1:], strict=True):
            data = g.edges[edge_keys[e]]
            pw: Pathway = data["pathway"]
            forward = data["tail"] == names[a]
            pieces.append(pw if forward else pw.reversed())
            nodes.append(names[b])
            if len(points):
                if e not in winding:
                    winding[e] = winding_angles(_coarse(pw), points)
                angles += winding[e] if forward else -winding[e]
        xy = np.concatenate([pieces[0].xy] + [p.xy[1:] for p in pieces[1:]])
        w = np.concatenate([pieces[0].width] + [p.width[1:] for p in pieces[1:]])
        route = Route(xy, w, tuple(nodes), network.ds, float(xi))
        if all_variants:
            fam: Any = n_found
        else:
            ref = angles if ref is None else ref
            fam = tuple(int(v) for v in np.rint((angles - ref) / (2 * math.pi)))
        count[fam] = count.get(fam, 0) + 1
        key = rank_key(route)
        if fam in key_of and key >= key_of[fam]:
            continue
        key_of[fam] = key
        best[fam] = route
        if len(best) > max_families:  # drop the geometry of the worst kept family
            worst = max(best, key=lambda f: key_of[f])
            del best[worst]
    order = sorted(best, key=lambda f: key_of[f])
    return [best[f] for f in order], [count[f] for f in order], len(count) - len(best)


def _coarse(pw: Pathway) -> np.ndarray:
    """A pathway's polyline simplified within half its least width: every island point lies
    further from the pathway than its width (the ridge keeps its DWC from every shore), so
    the simplified line winds round each exactly as the ridge does, with far fewer segments
    (the winding is what families compare)."""
    import shapely

    tol = 0.5 * float(np.min(pw.width))
    if len(pw.xy) < 3 or not tol > 0:
        return pw.xy
    return shapely.get_coordinates(shapely.simplify(shapely.LineString(pw.xy), tol,
                                                    preserve_topology=False))


def _fitting(g: nx.MultiGraph, need: float) -> nx.MultiGraph:
    """``g`` without the pathways narrower than ``need`` m somewhere (no ship that needs it
    passes them)."""
    out = g.copy()
    narrow = [(a, b, k) for a, b, k, pw in g.edges(keys=True, data="pathway")
              if float(np.min(pw.width)) < need]
    out.remove_edges_from(narrow)
    return out


def _route_xy(g: nx.MultiGraph, names: list[Any], keys: list[tuple[Any, Any, int]],
              path_nodes: list[int], path_edges: list[int]) -> np.ndarray:
    """The polyline (m) of an enumerated path, from its first node to its last."""
    parts = []
    for a, e in zip(path_nodes[:-1], path_edges, strict=True):
        data = g.edges[keys[e]]
        xy = data["pathway"].xy
        parts.append(xy if data["tail"] == names[a] else xy[::-1])
    return np.concatenate([parts[0]] + [p[1:] for p in parts[1:]])


def _directions(g: nx.MultiGraph, keys: list[tuple[Any, Any, int]],
                rules: TrafficRules | None) -> list[int] | None:
    """Per edge key ``(a, b, k)``: the way it may be taken under the traffic rules, as seen
    from ``a`` to ``b`` (see :meth:`~garsa_ompl.water.traffic.TrafficRules.pathway_direction`);
    None without rules."""
    if not rules:
        return None
    out = []
    for a, b, k in keys:
        data = g.edges[(a, b, k)]
        d = rules.pathway_direction(data["pathway"].xy)
        out.append(-d if d in (FORWARD, BACKWARD) and data["tail"] != a else d)
    return out


def _enumerate(g: nx.MultiGraph, source: Any, target: Any, limit: int,
               rules: TrafficRules | None = None
               ) -> tuple[list[Any], list[tuple[Any, Any, int]],
                          list[tuple[list[int], list[int]]]]:
    """The ``limit`` shortest simple paths from ``source`` to ``target`` as (node ids, edge
    ids), with the node names and multigraph edge keys the ids stand for; pathways through
    traffic lanes one-way under ``rules``. Branches no simple path between the two can use
    (nodes with fewer than two distinct neighbours) are dropped first, so that the spur
    searches never explore them."""
    nbrs = {n: {m for m in g.neighbors(n) if m != n} for n in g.nodes}
    leaves = [n for n, m in nbrs.items() if len(m) <= 1 and n not in (source, target)]
    while leaves:
        touched = set()
        for n in leaves:
            for m in nbrs.pop(n):
                nbrs[m].discard(n)
                touched.add(m)
        leaves = [n for n in touched if n in nbrs and len(nbrs[n]) <= 1
                  and n not in (source, target)]
    names = list(nbrs)
    index = {n: i for i, n in enumerate(names)}
    keys = [(a, b, k) for a, b, k in g.edges(keys=True) if a in index and b in index]
    if source not in index or target not in index:
        return names, keys, []
    lengths = [g.edges[key]["pathway"].length for key in keys]
    paths = shortest_simple_paths(len(names), [index[a] for a, _, _ in keys],
                                  [index[b] for _, b, _ in keys], lengths,
                                  index[source], index[target],
                                  direction=_directions(g, keys, rules), limit=limit)
    return names, keys, [(nodes, edges) for _, nodes, edges in itertools.islice(paths, limit)]


def _not_connected(ww: Waterway, start: tuple[float, float],
                   goal: tuple[float, float]) -> NoRouteError:
    """The refusal of a passage between two waters: what cuts them apart, and where (every
    cause, at most a few in the line, all of them in its ``details``)."""
    text = "start and goal lie in waters that are not connected"
    exc = NoRouteError(f"{text}: {ww.separation(start, goal)}")
    exc.details = [ww.separation(start, goal, limit=None)]  # type: ignore[attr-defined]
    return exc


@dataclass(frozen=True)
class RouteLimit:
    """Where a route is narrowest and what bounds the water there: ``xy`` (local m) the
    narrowest sample, ``width`` its DWC (m), ``reasons`` what lies beyond each side."""

    xy: tuple[float, float]
    width: float
    reasons: tuple[str, ...]

    @property
    def text(self) -> str:
        """The reasons in one phrase."""
        return "; ".join(self.reasons)


def route_limit(waterway: Waterway, route: Route) -> RouteLimit:
    """Where ``route`` is narrowest (its min-DWC sample) and what bounds the water on each
    side there, in a chart's words where the map is one (its depth, a named obstacle, a
    hazard's buffer, a lock) — what to dredge, wait for, or have opened."""
    k = int(np.argmin(route.width))
    xy = (float(route.xy[k, 0]), float(route.xy[k, 1]))
    width = float(route.width[k])
    sides = waterway.limits_at(xy, width)
    return RouteLimit(xy, width, tuple(dict.fromkeys(why for why, _ in sides)))
