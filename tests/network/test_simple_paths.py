"""Yen's enumeration on integer multigraphs against brute force (networkx's all_simple_paths)."""

from __future__ import annotations

import itertools

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from garsa_ompl.network.simple_paths import BACKWARD, BOTH, FORWARD, NEITHER, shortest_simple_paths


@st.composite
def multigraphs(draw):
    n = draw(st.integers(2, 9))
    m = draw(st.integers(0, 18))
    ends = st.tuples(st.integers(0, n - 1), st.integers(0, n - 1),
                     st.sampled_from([0.5, 1.0, 2.0]) | st.floats(0.0, 5.0))
    return n, draw(st.lists(ends, min_size=m, max_size=m))


def brute_force(n, edges, s, t):
    """Lengths of every simple path, parallel edges counted as distinct paths."""
    g = nx.Graph()
    g.add_nodes_from(range(n))
    for e, (a, b, w) in enumerate(edges):
        if a != b:
            g.add_edge(a, ("mid", e), w=w / 2)
            g.add_edge(("mid", e), b, w=w / 2)
    return sorted(nx.path_weight(g, p, "w") for p in nx.all_simple_paths(g, s, t))


@settings(max_examples=300, deadline=None)
@given(multigraphs())
def test_every_simple_path_once_shortest_first(graph):
    n, edges = graph
    u, v, w = ([e[i] for e in edges] for i in range(3))
    got = list(shortest_simple_paths(n, u, v, w, 0, n - 1))
    ref = brute_force(n, edges, 0, n - 1)
    lengths = [d for d, _, _ in got]
    assert len(got) == len(ref)
    assert all(abs(a - b) < 1e-9 for a, b in zip(lengths, ref, strict=True))
    assert all(a <= b + 1e-9 for a, b in itertools.pairwise(lengths))
    assert len({tuple(e) for _, _, e in got}) == len(got)
    for d, nodes, path_edges in got:
        assert nodes[0] == 0 and nodes[-1] == n - 1 and len(set(nodes)) == len(nodes)
        for i, e in enumerate(path_edges):
            assert {u[e], v[e]} == {nodes[i], nodes[i + 1]}
        assert abs(sum(w[e] for e in path_edges) - d) < 1e-9


def test_parallel_pathways_are_distinct_routes_and_unreachable_yields_nothing():
    got = list(shortest_simple_paths(3, [0, 0, 1], [1, 1, 0], [2.0, 1.0, 3.0], 0, 1))
    assert [round(d, 9) for d, _, _ in got] == [1.0, 2.0, 3.0]
    assert list(shortest_simple_paths(3, [0], [1], [1.0], 0, 2)) == []


def brute_force_directed(n, edges, dirs, s, t):
    """Lengths of every simple path that takes each edge only its allowed way."""
    g = nx.DiGraph()
    g.add_nodes_from(range(n))
    for e, ((a, b, w), d) in enumerate(zip(edges, dirs, strict=True)):
        if a == b or d == NEITHER:
            continue
        mid = ("mid", e)
        if d in (BOTH, FORWARD):
            g.add_edge(a, mid, w=w / 2)
            g.add_edge(mid, b, w=w / 2)
        if d in (BOTH, BACKWARD):
            g.add_edge(b, mid, w=w / 2)
            g.add_edge(mid, a, w=w / 2)
    # a path may not pass an edge's midpoint twice or turn back at it
    out = []
    for p in nx.all_simple_paths(g, s, t):
        if all(not (isinstance(x, tuple) and p[i - 1] == p[i + 1]) for i, x in enumerate(p)
               if 0 < i < len(p) - 1):
            out.append(nx.path_weight(g, p, "w"))
    return sorted(out)


@settings(max_examples=300, deadline=None)
@given(multigraphs(), st.data())
def test_one_way_edges_are_taken_their_way_only(graph, data):
    n, edges = graph
    dirs = data.draw(st.lists(st.sampled_from([BOTH, FORWARD, BACKWARD, NEITHER]),
                              min_size=len(edges), max_size=len(edges)))
    u, v, w = ([e[i] for e in edges] for i in range(3))
    got = list(shortest_simple_paths(n, u, v, w, 0, n - 1, direction=dirs))
    ref = brute_force_directed(n, edges, dirs, 0, n - 1)
    assert len(got) == len(ref)
    assert all(abs(a - b) < 1e-9 for (a, _, _), b in zip(got, ref, strict=True))
    for _, nodes, path_edges in got:
        for i, e in enumerate(path_edges):
            d = dirs[e]
            assert d != NEITHER
            assert (nodes[i], nodes[i + 1]) == ((u[e], v[e]) if d == FORWARD else
                                                (v[e], u[e]) if d == BACKWARD
                                                else (nodes[i], nodes[i + 1]))
