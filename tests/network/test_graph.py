"""Route network: junction/dead-end topology, pruning rule, attachment of start and goal."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Point, Polygon, box

from garsa_ompl import ParameterError, PointError, Waterway, build_network
from garsa_ompl.network.attach import anchor
from garsa_ompl.network.graph import prune
from tests.conftest import island_basin, y_junction


def _net(geom, **kw):
    return build_network(Waterway.from_geometry(geom), **kw)


def test_straight_channel_is_one_pathway_between_two_dead_ends():
    net = _net(box(0, 0, 1000, 100))
    assert net.summary() == {"junctions": 0, "dead_ends": 2, "edges": 1, "length_m": 900.0}
    (pw,) = [p for _, _, p in net.graph.edges(data="pathway")]
    assert np.allclose(pw.width, 50.0)
    (u, v, k), = net.graph.edges(keys=True)
    assert np.allclose(net.pathway(u, v, k).xy[0], net.graph.nodes[u]["xy"])
    assert np.allclose(net.pathway(v, u, k).xy[0], net.graph.nodes[v]["xy"])


@pytest.mark.parametrize("width", [40.0, 100.0, 250.0])
def test_y_junction_has_one_junction_and_three_dead_ends(width):
    net = _net(y_junction(width, arm=12 * width))
    s = net.summary()
    assert (s["junctions"], s["dead_ends"], s["edges"]) == (1, 3, 3)
    (j,) = [d for _, d in net.graph.nodes(data=True) if d["kind"] == "junction"]
    assert np.hypot(*j["xy"]) < width / 2  # at the meeting point of the three arms


def test_basin_with_island_is_one_loop():
    net = _net(island_basin())
    assert net.count("junction") == 0 and net.count("dead_end") == 0
    assert net.count("loop") == 1 and net.graph.number_of_edges() == 1


def _jitter(geom, amp: float, step: float, seed: int):
    """Move every vertex (after segmentising at ``step`` m) by up to ``amp`` m along its normal."""
    rng = np.random.default_rng(seed)

    def ring(r):
        xy = np.asarray(shapely.segmentize(r, step).coords)[:-1]
        t = np.roll(xy, -1, 0) - np.roll(xy, 1, 0)
        nrm = np.c_[-t[:, 1], t[:, 0]] / np.linalg.norm(t, axis=1)[:, None]
        xy = xy + nrm * rng.uniform(-amp, amp, (len(xy), 1))
        return np.vstack([xy, xy[:1]])

    polys = [Polygon(ring(p.exterior), [ring(h) for h in p.interiors])
             for p in getattr(geom, "geoms", [geom])]
    return MultiPolygon(polys) if len(polys) > 1 else polys[0]


@pytest.mark.parametrize("amp,step,seed", [(1.0, 3.0, 0), (2.0, 3.0, 1), (2.0, 5.0, 2),
                                           (1.5, 10.0, 3)])
def test_boundary_jitter_adds_no_junctions(harbour, harbour_net, amp, step, seed):
    noisy = _jitter(harbour.water, amp, step, seed)
    assert noisy.is_valid
    net = build_network(Waterway.from_geometry(noisy, harbour.crs))
    clean = harbour_net.summary()
    got = net.summary()
    assert (got["junctions"], got["dead_ends"], got["edges"]) == (
        clean["junctions"], clean["dead_ends"], clean["edges"])
    # and the junctions stay where they were
    a = np.array([d["xy"] for _, d in harbour_net.graph.nodes(data=True)
                  if d["kind"] == "junction"])
    b = np.array([d["xy"] for _, d in net.graph.nodes(data=True) if d["kind"] == "junction"])
    nearest = np.min(np.linalg.norm(a[:, None] - b[None], axis=2), axis=1)
    assert nearest.max() < 15.0


def test_default_harbour_meets_its_design(harbour_net):
    s = harbour_net.summary()
    assert s["junctions"] >= 5
    assert nx.cycle_basis(nx.Graph(harbour_net.graph))  # at least one island loop
    narrow = min(float(p.width.min()) for _, _, p in harbour_net.graph.edges(data="pathway")
                 if p.length > 500)
    assert narrow < 20.0  # a pathway through a channel under 40 m wide


def test_pruning_keeps_a_real_side_basin():
    # A 60 m wide, 300 m deep basin off a 200 m wide channel: a real dead end.
    water = shapely.union_all([box(0, 0, 3000, 200), box(1470, -300, 1530, 0)])
    net = _net(water)
    assert net.count("junction") == 1 and net.count("dead_end") == 3
    # A 60 m wide notch only 20 m deep is not a pathway.
    water = shapely.union_all([box(0, 0, 3000, 200), box(1470, -20, 1530, 0)])
    assert _net(water).count("junction") == 0


def test_network_points_in_water_with_exact_dwc(harbour):
    net = build_network(harbour, tolerance=0.0)
    xy = np.concatenate([p.xy for _, _, p in net.graph.edges(data="pathway")])
    w = np.concatenate([p.width for _, _, p in net.graph.edges(data="pathway")])
    pts = shapely.points(xy)
    assert shapely.contains(harbour.water, pts).all()
    assert np.abs(shapely.distance(harbour.water.boundary, pts) - w).max() < 1e-3


@st.composite
def rectangles_with_islands(draw):
    w = draw(st.floats(300, 3000))
    h = draw(st.floats(200, 1500))
    water = box(0, 0, w, h)
    for _ in range(draw(st.integers(0, 3))):
        cx, cy = draw(st.floats(0.2 * w, 0.8 * w)), draw(st.floats(0.2 * h, 0.8 * h))
        r = draw(st.floats(5, 0.15 * min(w, h)))
        water = water.difference(Point(cx, cy).buffer(r, quad_segs=6))
    return water


@settings(max_examples=25, deadline=None)
@given(rectangles_with_islands())
def test_property_network_in_water_and_dwc_is_distance(water):
    net = _net(water, tolerance=0.0)
    xy = np.concatenate([p.xy for _, _, p in net.graph.edges(data="pathway")])
    w = np.concatenate([p.width for _, _, p in net.graph.edges(data="pathway")])
    pts = shapely.points(xy)
    assert shapely.distance(water, pts).max() < 1e-3
    assert np.abs(shapely.distance(water.boundary, pts) - w).max() < 1e-3


def test_prune_mask_only_removes_leaf_branches(harbour_net):
    kept = prune(harbour_net.axis)
    assert kept.sum() < len(kept)
    # the kept edges form as many connected pieces as the water has parts
    g = nx.Graph()
    g.add_edges_from(harbour_net.axis.edge_uv[kept].tolist())
    assert nx.number_connected_components(g) == len(harbour_net.waterway.parts())


def test_anchor_moves_away_from_the_nearest_boundary_then_along_the_ridge():
    net = _net(box(0, 0, 2000, 100))
    a = anchor(net, (500.0, 10.0))
    # straight up (away from y = 0) to the centre line, where the DWC is 50 m
    assert np.allclose(a.connector.xy[0], (500, 10))
    assert np.allclose(a.connector.xy[1], (500, 50), atol=1e-6)
    assert np.allclose(a.connector.width, 50.0)
    assert a.s == pytest.approx(450.0, abs=1e-6)
    # in a corner the ship meets the corner bisector first, then climbs it to the ridge
    c = anchor(net, (5.0, 20.0))
    assert np.allclose(c.connector.xy[1], (20, 20), atol=1e-6)
    assert c.connector.width[1] == pytest.approx(20.0, abs=1e-6)
    assert np.allclose(c.connector.xy[-1], (50, 50), atol=1e-6)
    assert c.connector.width[-1] == pytest.approx(50.0, abs=1e-6)


def test_anchor_rejects_land_and_off_map_points():
    net = _net(island_basin())
    with pytest.raises(PointError, match="on land"):
        anchor(net, (1000.0, 500.0))
    with pytest.raises(PointError, match="outside the map"):
        anchor(net, (-50.0, 500.0))
    with pytest.raises(PointError):
        anchor(net, (float("nan"), 1.0))


def test_bad_network_parameters():
    ww = Waterway.from_geometry(box(0, 0, 100, 10))
    for kw in ({"ds": 0}, {"ds": -1}, {"tolerance": -1}, {"prune_ratio": 0},
               {"ds": float("inf")}):
        with pytest.raises(ParameterError):
            build_network(ww, **kw)


def test_walks_cover_every_chain_once_end_to_end():
    """Random multigraphs (self-loops, parallel edges, cycles): each edge is walked once,
    consecutive edges meet, a walk starts and stops where chains end or closes its cycle."""
    from garsa_ompl.network.graph import _walks

    rng = np.random.default_rng(7)
    for _ in range(2000):
        nv = int(rng.integers(2, 9))
        uv = rng.integers(0, nv, (int(rng.integers(1, 12)), 2))
        if rng.random() < 0.3:  # a separate cycle
            k = int(rng.integers(1, 4))
            uv = np.r_[uv, [[nv + i, nv + (i + 1) % k] for i in range(k)]]
            nv += k
        deg = np.bincount(uv.ravel(), minlength=nv)
        w = _walks(uv, deg)
        assert sorted(w.edges.tolist()) == list(range(len(uv)))
        at = 0
        for v0, v1, loop, n in zip(w.v0, w.v1, w.loop, w.edge_count, strict=True):
            v = v0
            for e, flip in zip(w.edges[at:at + n], w.flips[at:at + n], strict=True):
                a, b = uv[e][::-1] if flip else uv[e]
                assert a == v
                v = b
            assert v == v1
            if loop:
                assert v1 == v0 and (deg[uv[w.edges[at:at + n]]] == 2).all()
            else:
                assert deg[v0] != 2 and deg[v1] != 2
            at += n
