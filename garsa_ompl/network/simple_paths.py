"""Shortest-first enumeration of the simple paths of a multigraph (Yen's algorithm), whose
edges are two-way unless marked one-way.

Yen (1971) with Lawler's rule (a candidate only spurs from its own deviation index on), on
integer node and edge ids so that parallel pathways between two junctions are distinct routes.
Each spur search is an A* search whose heuristic is the exact distance to the target in the
whole graph (one Dijkstra from the target): it is admissible and consistent for every spur
graph, because removing nodes and edges never shortens a path. When the whole graph's shortest
path from the spur node avoids the removed nodes and edges it is the spur path itself and no
search runs at all; on route networks that is the common case.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterator, Sequence

import numpy as np

from ..water.traffic import BACKWARD, BOTH, FORWARD, NEITHER

__all__ = ["BACKWARD", "BOTH", "FORWARD", "NEITHER", "shortest_simple_paths"]

Adjacency = list[list[tuple[int, int, float]]]


def _adjacency(n_nodes: int, u: np.ndarray, v: np.ndarray, length: np.ndarray,
               direction: np.ndarray) -> tuple[Adjacency, Adjacency]:
    """Per node: (neighbour, edge id, edge length) of every arc out of it and of every arc
    into it (self-loops left out)."""
    out: Adjacency = [[] for _ in range(n_nodes)]
    into: Adjacency = [[] for _ in range(n_nodes)]
    for e, (a, b, w, d) in enumerate(zip(u.tolist(), v.tolist(), length.tolist(),
                                         direction.tolist(), strict=True)):
        if a == b or d == NEITHER:
            continue
        if d in (BOTH, FORWARD):
            out[a].append((b, e, w))
            into[b].append((a, e, w))
        if d in (BOTH, BACKWARD):
            out[b].append((a, e, w))
            into[a].append((b, e, w))
    return out, into


def _to_target(adj: Adjacency, target: int) -> tuple[list[float], list[int], list[int]]:
    """Dijkstra from ``target`` over the arcs into each node (``adj``): distance (m), next
    node and next edge towards the target per node."""
    n = len(adj)
    dist = [math.inf] * n
    nxt, via = [-1] * n, [-1] * n
    dist[target] = 0.0
    heap = [(0.0, target)]
    while heap:
        d, a = heapq.heappop(heap)
        if d > dist[a]:
            continue
        for b, e, w in adj[a]:
            nd = d + w
            if nd < dist[b]:
                dist[b], nxt[b], via[b] = nd, a, e
                heapq.heappush(heap, (nd, b))
    return dist, nxt, via


def shortest_simple_paths(
    n_nodes: int,
    u: Sequence[int] | np.ndarray,
    v: Sequence[int] | np.ndarray,
    length: Sequence[float] | np.ndarray,
    source: int,
    target: int,
    direction: Sequence[int] | np.ndarray | None = None,
    limit: int | None = None,
) -> Iterator[tuple[float, list[int], list[int]]]:
    """The simple paths from ``source`` to ``target``, shortest first, lazily.

    Parameters
    ----------
    n_nodes : number of nodes (ids 0 .. n_nodes - 1).
    u, v : end nodes of each edge (parallel edges and self-loops allowed).
    length : each edge's length (m, >= 0).
    source, target : the end nodes (distinct).
    direction : per edge, BOTH (the default), FORWARD (u to v only), BACKWARD (v to u only)
        or NEITHER (closed): one-way pathways, e.g. through a traffic lane.
    limit : the most paths the caller will take (None: all). The candidates waiting are then
        pruned to the ``limit`` minus those yielded shortest ones, which are all that can
        still be yielded: memory stays that of ``limit`` paths, however many candidates the
        spur searches find (on a coastal cell, Yen's candidates outgrow the accepted paths
        by the paths' lengths squared).

    Yields
    ------
    (length in m, node ids from source to target, edge ids along them); ties in length come
    in an arbitrary but deterministic order. Nothing is yielded when the target is unreachable.
    """
    uu, vv = np.asarray(u, np.int64), np.asarray(v, np.int64)
    ww = np.asarray(length, float)
    dd = (np.zeros(len(uu), np.int64) if direction is None
          else np.asarray(direction, np.int64))
    adj, into = _adjacency(int(n_nodes), uu, vv, ww, dd)
    h, nxt, via = _to_target(into, target)
    if math.isinf(h[source]):
        return

    def tree_path(a: int) -> tuple[list[int], list[int]]:
        nodes, edges = [a], []
        while a != target:
            edges.append(via[a])
            a = nxt[a]
            nodes.append(a)
        return nodes, edges

    def spur_search(spur: int, banned_nodes: set[int], banned_edges: set[int]
                    ) -> tuple[float, list[int], list[int]] | None:
        """Shortest spur -> target path avoiding the banned nodes and edges (A*)."""
        nodes, edges = tree_path(spur)
        if edges[0] not in banned_edges and banned_nodes.isdisjoint(nodes):
            return h[spur], nodes, edges
        g = {spur: 0.0}
        back: dict[int, tuple[int, int]] = {}
        closed: set[int] = set()
        heap = [(h[spur], 0.0, spur)]
        while heap:
            _, d, a = heapq.heappop(heap)
            if a in closed:
                continue
            if a == target:
                nodes, edges = [a], []
                while a != spur:
                    p, e = back[a]
                    nodes.append(p)
                    edges.append(e)
                    a = p
                return d, nodes[::-1], edges[::-1]
            closed.add(a)
            for b, e, w in adj[a]:
                if b in banned_nodes or b in closed or (a == spur and e in banned_edges):
                    continue
                nd = d + w
                if nd < g.get(b, math.inf):
                    g[b] = nd
                    back[b] = (a, e)
                    heapq.heappush(heap, (nd + h[b], nd, b))
        return None

    nodes0, edges0 = tree_path(source)
    # prefix trie of the accepted paths' edges: the edges a spur at depth i must not take
    # are the children of the node its root reaches
    trie: dict[int, dict] = {}
    seen: set[tuple[int, ...]] = {tuple(edges0)}
    heap: list[tuple[float, int, list[int], list[int], int]] = [(h[source], 0, nodes0, edges0, 0)]
    counter = 1
    left = math.inf if limit is None else int(limit)
    while heap and left > 0:
        total, _, nodes, edges, deviation = heapq.heappop(heap)
        left -= 1
        yield total, nodes, edges
        at = trie
        for e in edges:
            at = at.setdefault(e, {})
        at = trie
        root_len = 0.0
        for i in range(len(edges)):
            if i >= deviation:
                spur = nodes[i]
                found = spur_search(spur, set(nodes[:i]), set(at))
                if found is not None:
                    d, s_nodes, s_edges = found
                    cand_edges = edges[:i] + s_edges
                    key = tuple(cand_edges)
                    if key not in seen:
                        seen.add(key)
                        heapq.heappush(heap, (root_len + d, counter, nodes[:i] + s_nodes,
                                              cand_edges, i))
                        counter += 1
            at = at[edges[i]]
            root_len += float(ww[edges[i]])
        if len(heap) > 4 * left + 4096:  # prune to what can still be yielded
            heap.sort()
            for cand in heap[int(left):]:
                seen.discard(tuple(cand[3]))  # a pruned path may come back: it is no worse
            del heap[int(left):]
