"""Boundary simplification (``water/simplify.py``): the deviation it reports bounds the true
one from above, keeps Douglas-Peucker's promise on rings (which GEOS's ring simplification
does not, at a ring's start vertex), and every part and island stays."""

from __future__ import annotations

import math

import numpy as np
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Polygon, box

from garsa_ompl.water.polygons import ring_count
from garsa_ompl.water.simplify import nearest_deviation, simplify


def wobbly_ring(cx: float, cy: float, r: float, n: int, noise: float,
                rng: np.random.Generator, phase: float) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False) + phase
    rr = r + 0.25 * r * np.sin(3.0 * t) + rng.uniform(-noise, noise, n)
    return np.column_stack([cx + rr * np.cos(t), cy + rr * np.sin(t)])


@st.composite
def lakes(draw):
    """A square lake with 1-9 wobbly islands (noise about the tolerance), or two such lakes."""
    rng = np.random.default_rng(draw(st.integers(0, 2**31 - 1)))
    k = draw(st.integers(1, 3))
    noise = draw(st.floats(0.1, 2.0))
    holes = [wobbly_ring((i + 0.5) * 200.0, (j + 0.5) * 200.0, 50.0,
                         draw(st.integers(8, 60)), noise, rng, rng.uniform(0.0, 6.3))
             for i in range(k) for j in range(k)]
    size = 200.0 * k
    outer = shapely.get_coordinates(shapely.segmentize(box(0, 0, size, size), 7.0))[:-1]
    outer = outer + rng.uniform(-noise, noise, outer.shape)
    lake = Polygon(outer, holes)
    if draw(st.booleans()):
        other = shapely.affinity.translate(lake, size + 100.0, 0.0)
        return MultiPolygon([lake, other])
    return lake


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(lakes(), st.sampled_from([0.24, 0.48, 1.2]))
def test_deviation_bounds_the_true_one_and_keeps_the_tolerance(water, tolerance):
    assert water.is_valid
    out = simplify(water, tolerance)
    assert out.water.is_valid and ring_count(out.water) == ring_count(water)
    truth = nearest_deviation(water, out.water)
    # an upper bound of the distance from every original vertex to the new boundary ...
    assert out.deviation >= truth - 1e-9
    # ... which Douglas-Peucker on open lines keeps within its tolerance
    assert out.deviation <= tolerance + 1e-9
    # vertices only go (each kept one bit for bit)
    assert shapely.get_num_coordinates(out.water) <= shapely.get_num_coordinates(water)
    kept = {tuple(p) for p in shapely.get_coordinates(water)}
    assert all(tuple(p) in kept for p in shapely.get_coordinates(out.water))


def test_a_ring_start_in_a_smooth_stretch_keeps_the_promise():
    """The case GEOS's ring simplification (3.12 on) gets wrong: islands whose rings start in
    a gentle bend. As rings, GEOS drops a start vertex and the vertex beside it ends up more
    than the tolerance from the result (0.55 m at 0.5 m here, with GEOS 3.14); as open
    lines every vertex stays within it."""
    rng = np.random.default_rng(1)
    t = np.linspace(0.0, 2.0 * math.pi, 40, endpoint=False)
    holes = []
    for i in range(4):
        for j in range(4):
            r = 60.0 + 15.0 * np.sin(3.0 * t + rng.uniform(0.0, 6.0)) + rng.uniform(-2, 2, 40)
            holes.append(np.column_stack([(i + 0.5) * 200.0 + r * np.cos(t),
                                          (j + 0.5) * 200.0 + r * np.sin(t)]))
    water = Polygon(box(0, 0, 800, 800).exterior.coords, holes)
    tol = 0.5
    out = simplify(water, tol)
    assert nearest_deviation(water, out.water) <= out.deviation <= tol + 1e-9
    assert ring_count(out.water) == (1, 16)


def test_no_tolerance_is_the_water_itself():
    water = box(0, 0, 10, 10)
    out = simplify(water, 0.0)
    assert out.water is water and out.deviation == 0.0


def test_a_line_through_one_point_twice_is_not_matched_by_coordinates():
    # a vertex that occurs twice in a ring, once kept and once dropped: coordinates cannot
    # tell which, so the linear measure declines (and simplify measures by the R-tree)
    from garsa_ompl.water.simplify import _deviation

    coords = np.array([[0, 0], [5, 0.1], [10, 0], [10, 10], [5, 0.1], [0, 10], [0, 0]], float)
    ring_of = np.zeros(len(coords), np.int64)
    kept = shapely.linestrings(coords[[0, 2, 3, 4, 5, 6]])
    assert _deviation(coords, ring_of, np.array([kept])) is None
    # without the repeat the same drop is measured: 0.1 m from (0, 0)-(10, 0)
    fine = shapely.linestrings(coords[[0, 2, 3, 5, 6]])
    assert abs(_deviation(np.delete(coords, 4, axis=0), ring_of[:-1], np.array([fine]))
               - 0.1) < 1e-12
