"""SPI against hand-computed values; route enumeration, ranking and direction independence."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, box

from garsa_ompl import (
    NoRouteError,
    ParameterError,
    PointError,
    Waterway,
    assess,
    build_network,
    spi,
)
from garsa_ompl.network.routes import Route, dominated, rank_key
from tests.conftest import island_basin


def test_spi_by_hand():
    assert spi(np.array([100.0, 80.0, 70.0])) == math.inf  # nothing narrower than xi
    w = np.array([35.0, 70.0, 140.0])  # one sample at half of xi
    assert spi(w, xi=70) == pytest.approx((245 / 3) / math.log10(2), rel=1e-12)
    w = np.array([7.0, 7.0, 700.0])  # two samples at a tenth of xi: penalty 1 each
    assert spi(w, xi=70) == pytest.approx(238.0 / 2.0, rel=1e-12)
    assert spi(np.array([0.0, 50.0])) == 0.0  # touching the shore


def test_spi_rejects_nonsense():
    with pytest.raises(ParameterError):
        spi(np.array([1.0]), xi=0)
    with pytest.raises(ParameterError):
        spi(np.array([1.0]), xi=-5)
    with pytest.raises(ParameterError):
        spi(np.array([]))


def test_straight_channel_route_spi_closed_form():
    width = 60.0  # DWC 30 m everywhere on the centre line
    net = build_network(Waterway.from_geometry(box(0, 0, 3000, width)))
    (r,) = assess(net, (100.0, 30.0), (2100.0, 30.0), xi=70.0).routes
    assert r.length == pytest.approx(2000.0, abs=1e-6)
    assert r.mean_dwc == pytest.approx(30.0) and r.min_dwc == pytest.approx(30.0)
    assert r.spi == pytest.approx(30.0 / (2000 * -math.log10(30 / 70)), rel=1e-9)


def test_basin_with_island_has_exactly_two_routes():
    net = build_network(Waterway.from_geometry(island_basin()))
    res = assess(net, (250.0, 500.0), (1750.0, 520.0))
    assert len(res.routes) == 2 and not res.truncated
    lengths = sorted(r.length for r in res.routes)
    assert lengths[0] == pytest.approx(lengths[1], rel=0.05)  # round either side


def _same(a, b):
    assert len(a.routes) == len(b.routes)
    for ra, rb in zip(a.routes, b.routes, strict=True):
        assert ra.length == pytest.approx(rb.length, rel=1e-9)
        assert ra.mean_dwc == pytest.approx(rb.mean_dwc, rel=1e-9)
        assert ra.min_dwc == pytest.approx(rb.min_dwc, rel=1e-9)
        assert ra.spi == pytest.approx(rb.spi, rel=1e-9)


def test_direction_independence_on_the_harbour(harbour, harbour_net):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    fwd = assess(harbour_net, tuple(s), tuple(g))
    back = assess(harbour_net, tuple(g), tuple(s))
    _same(fwd, back)
    for ra, rb in zip(fwd.routes, back.routes, strict=True):
        assert np.allclose(ra.xy, rb.xy[::-1])


def test_harbour_ranking_avoids_the_narrow_shortcut(harbour, harbour_net):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    res = assess(harbour_net, tuple(s), tuple(g))
    assert len(res.routes) >= 4
    shortest = min(res.routes, key=lambda r: r.length)
    assert shortest.min_dwc < 20  # the 30 m canal
    assert res.routes[0] is not shortest
    assert res.routes[0].min_dwc >= 2 * shortest.min_dwc
    keys = [rank_key(r) for r in res.routes]
    assert keys == sorted(keys)
    # every route point is in water
    for r in res.routes:
        assert shapely.contains_xy(harbour.water, r.xy[:, 0], r.xy[:, 1]).all()


def test_route_cap_is_reported(harbour, harbour_net):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    res = assess(harbour_net, tuple(s), tuple(g), max_routes=2)
    assert len(res.routes) == 2 and res.truncated
    full = assess(harbour_net, tuple(s), tuple(g))
    # the cap keeps the shortest routes
    assert max(r.length for r in res.routes) <= sorted(r.length for r in full.routes)[1] + 1e-6


def test_spi_ties_rank_by_length_and_dominated_routes_are_marked():
    def route(widths, length):
        xy = np.c_[np.linspace(0.0, length, len(widths)), np.zeros(len(widths))]
        return Route(xy, np.asarray(widths, float), ("start", "goal"), 1.0, 70.0)

    short, long_ = route([80] * 50, 500.0), route([90] * 50, 800.0)
    narrow = route([80] * 49 + [10], 300.0)
    ordered = sorted([narrow, long_, short], key=rank_key)
    assert ordered == [short, long_, narrow]  # both SPIs infinite: the shorter first
    # long_ is not dominated (wider), narrow is not (shortest); a longer copy of short is
    copy = route([80] * 50, 600.0)
    assert dominated([short, long_, narrow, copy]).tolist() == [False, False, False, True]


def test_small_rocks_make_one_family_of_eight_variants():
    """Three rocks in a row in a basin: 2**3 simple routes, one family; a large island
    splits routes into families that stay apart."""
    basin = box(0, 0, 3000, 400)
    rocks = [Point(x, 200).buffer(30) for x in (800, 1500, 2200)]  # ~0.28 ha each
    water = basin.difference(shapely.union_all(rocks))
    net = build_network(Waterway.from_geometry(water))
    full = assess(net, (100.0, 200.0), (2900.0, 200.0), all_variants=True)
    assert len(full.routes) == 8 and full.variants == (1,) * 8
    one = assess(net, (100.0, 200.0), (2900.0, 200.0))
    assert len(one.routes) == 1 and one.variants == (8,)
    assert one.routes[0] is not None and rank_key(one.routes[0]) == pytest.approx(
        rank_key(full.routes[0]), rel=1e-12)
    big = basin.difference(shapely.union_all([Point(1500, 200).buffer(120)] + rocks[:1]))
    net2 = build_network(Waterway.from_geometry(big))
    fam = assess(net2, (100.0, 200.0), (2900.0, 200.0))
    assert len(fam.routes) == 2 and sorted(fam.variants) == [2, 2]


def test_disconnected_waters_raise():
    water = shapely.union_all([box(0, 0, 500, 100), box(600, 0, 1100, 100)])
    net = build_network(Waterway.from_geometry(water))
    with pytest.raises(NoRouteError, match="not connected"):
        assess(net, (100.0, 50.0), (900.0, 50.0))


def test_assess_rejects_bad_points_and_parameters():
    net = build_network(Waterway.from_geometry(island_basin()))
    with pytest.raises(PointError):
        assess(net, (1000.0, 500.0), (100.0, 100.0))  # on the island
    with pytest.raises(ParameterError):
        assess(net, (100.0, 100.0), (1900.0, 900.0), xi=0.0)
    with pytest.raises(ParameterError):
        assess(net, (100.0, 100.0), (1900.0, 900.0), max_routes=0)


def test_start_and_goal_on_the_same_pathway():
    net = build_network(Waterway.from_geometry(box(0, 0, 3000, 100)))
    (r,) = assess(net, (2000.0, 20.0), (500.0, 70.0)).routes
    assert r.length == pytest.approx(30 + 1500 + 20, abs=1e-6)
