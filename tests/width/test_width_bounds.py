"""Every width the network reports is a lower bound of the truth on the original water
(issue 13): random channels with islands and boundary spikes, at several tolerances."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon

from garsa_ompl import Waterway, assess, build_network


@st.composite
def spiky_waters(draw):
    length = draw(st.floats(600.0, 1500.0))
    width = draw(st.floats(60.0, 200.0))
    rng = np.random.default_rng(draw(st.integers(0, 2**31 - 1)))
    # the lower bank: a noisy line with spikes a few tenths of a metre to a metre high
    x = np.linspace(0.0, length, int(length / 7.0))
    y = rng.normal(0.0, 0.3, len(x))
    spikes = rng.choice(len(x), size=max(1, len(x) // 10), replace=False)
    y[spikes] += rng.uniform(0.3, 1.0, len(spikes))
    bank = np.column_stack([x, y])
    water = Polygon(np.vstack([bank, [[length, width], [0.0, width]]]))
    n_islands = draw(st.integers(0, 2))
    for _ in range(n_islands):
        cx = rng.uniform(0.25, 0.75) * length
        r = rng.uniform(5.0, 0.15 * width)
        water = water.difference(Point(cx, width / 2).buffer(r, quad_segs=6))
    water = shapely.make_valid(water)
    if water.geom_type != "Polygon":
        water = max(getattr(water, "geoms", [water]), key=lambda g: g.area)
    return water, length, width


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spiky_waters(), st.sampled_from([0.3, 1.0, 2.5]))
def test_reported_widths_never_exceed_the_original_clearance(case, tolerance):
    water, length, width = case
    ww = Waterway.from_geometry(water)
    net = build_network(ww, tolerance=tolerance)
    boundary = water.boundary
    for _, _, pw in net.graph.edges(data="pathway"):
        inside = shapely.contains_xy(water, pw.xy[:, 0], pw.xy[:, 1])
        true = np.where(inside, shapely.distance(boundary, shapely.points(pw.xy)), 0.0)
        assert np.all(pw.width <= true + 0.01)
        # and not much lower: at most the simplification tolerance (plus 1 cm)
        assert np.all(pw.width >= true - (net.tolerance + 0.01))
        assert net.deviation <= net.tolerance + 0.01
    start, goal = (20.0, width / 2), (length - 20.0, width / 2)
    if not (water.contains(Point(start)) and water.contains(Point(goal))):
        return
    for route in assess(net, start, goal, all_variants=True).routes:
        line = shapely.LineString(route.xy)
        assert water.buffer(1e-6).covers(line)  # routes never cross the original boundary
        true = shapely.distance(boundary, shapely.points(route.xy))
        # the two end samples carry the start's and goal's cross-section DWC (paper, II-C);
        # every other sample is at most its own clearance on the original water
        assert np.all(route.width[1:-1] <= true[1:-1] + 0.01)
        assert route.min_dwc <= true.max() + 0.01


def test_a_spike_no_longer_flatters_the_channel():
    """The issue's case: a 40 m channel with a 0.9 m spike reported min DWC 20.00 m. The
    narrowest cross-section is the gap between the spike's tip and the far bank, 39.1 m: its
    largest inscribed circle has radius 19.55 m (centred 0.45 m off the centre line)."""
    x = np.linspace(0.0, 1000.0, 201)
    y = np.zeros_like(x)
    y[100] = 0.9
    water = Polygon(np.vstack([np.column_stack([x, y]), [[1000.0, 40.0], [0.0, 40.0]]]))
    net = build_network(Waterway.from_geometry(water))
    (route,) = assess(net, (10.0, 20.0), (990.0, 20.0)).routes
    true = shapely.distance(water.boundary, shapely.points(route.xy))
    assert 19.55 - (net.tolerance + 0.01) <= route.min_dwc <= 19.55 + 0.01
    assert np.all(route.width[1:-1] <= true[1:-1] + 0.01)
    # for any tolerance: a coarse one removes the spike and the width is lowered instead
    for tolerance in (2.0, 5.0):
        coarse = build_network(Waterway.from_geometry(water), tolerance=tolerance)
        (r,) = assess(coarse, (10.0, 20.0), (990.0, 20.0)).routes
        assert 19.55 - (tolerance + 0.01) <= r.min_dwc <= 19.55 + 0.01
        assert np.all(r.width[1:-1] <= shapely.distance(
            water.boundary, shapely.points(r.xy[1:-1])) + 0.01)
