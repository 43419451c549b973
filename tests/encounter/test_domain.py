"""Hull distances in closed form and against shapely (hypothesis); a ship as an obstacle in
time."""

from __future__ import annotations

import math

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from garsa_ompl.encounter import MovingShip, Prediction, hull_distance, hull_gap
from garsa_ompl.encounter.cpa import hull
from garsa_ompl.encounter.domain import rectangle_distance
from garsa_ompl.field.obstacles import Obstacle, Obstacles


def test_rectangle_distance_closed_form():
    # a 100 x 20 hull at the origin heading east: 30 m off the bow, 10 m off the beam, and
    # a corner 3-4-5 away; inside, the distance to the nearer side, negative
    d = rectangle_distance(np.array([80.0, 0.0, 53.0, 0.0]), np.array([0.0, 20.0, 14.0, 5.0]),
                           0.0, 0.0, 0.0, 100.0, 20.0)
    assert np.allclose(d, [30.0, 10.0, 5.0, -5.0])


def test_side_by_side_and_bow_to_bow_hulls():
    assert math.isclose(float(hull_gap(0, 0, 0, 100, 16, 0, 50, 0, 100, 16)[0]), 34.0)
    assert math.isclose(float(hull_gap(0, 0, 0, 100, 16, 250, 0, math.pi, 100, 16)[0]), 150.0)
    # crossing like a plus, no corner inside the other: they touch
    assert float(hull_gap(0, 0, 0, 100, 10, 0, 0, math.pi / 2, 100, 10)[0]) <= 0.0


xy = st.floats(-300, 300)
ang = st.floats(-math.pi, math.pi)
size = st.floats(5, 300)


@settings(max_examples=300, deadline=None)
@given(xy, xy, ang, size, size, xy, xy, ang, size, size)
def test_hull_gap_equals_shapely(xa, ya, ha, la, ba, xb, yb, hb, lb, bb):
    got = float(hull_gap(xa, ya, ha, la, ba, xb, yb, hb, lb, bb)[0])
    want = hull_distance((xa, ya, ha, la, ba), (xb, yb, hb, lb, bb))
    if want > 1e-6:
        assert math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-7)
    else:  # touching or overlapping: never reported apart (hulls that only touch may be
        # 1e-16 m apart or overlap by as much, by their corners' rounding)
        assert got <= want + 1e-7
        if hull(xa, ya, ha, la, ba).intersects(hull(xb, yb, hb, lb, bb)):
            assert got <= 1e-7


def test_a_moving_ship_is_an_obstacle_in_time():
    # a 100 x 20 ship sailing east at 5 m/s from the origin, kept 50 m clear of
    t = np.arange(0.0, 101.0, 5.0)
    pred = Prediction(t, np.column_stack([5.0 * t, np.zeros_like(t)]), np.zeros_like(t), False)
    ship = MovingShip("Barge", pred, 100.0, 20.0, domain=50.0, speed=5.0)
    assert isinstance(ship, Obstacle)
    # a point 100 m north of where it is at t = 40 s (x = 200): 100 - 10 - 50 m
    assert math.isclose(float(ship.distance(np.array([200.0]), np.array([100.0]), 40.0)[0]),
                        40.0)
    # the same point at t = 0 is 150 m astern-abeam of the stern corner's reach
    d0 = float(ship.distance(np.array([200.0]), np.array([100.0]), 0.0)[0])
    assert math.isclose(d0, math.hypot(150.0, 90.0) - 50.0)
    # over all time: the least
    assert math.isclose(float(ship.distance(np.array([200.0]), np.array([100.0]))[0]), 40.0)
    assert ship.speed_bound == 5.0
    x0, y0, x1, y1 = ship.bounds()
    assert x0 < -50 and x1 > 550 and y0 < -60 and y1 > 60
    assert math.isclose(float(Obstacles.of([ship]).distance(200.0, 100.0, 40.0)), 40.0)


def test_shapely_hull_is_the_rectangle():
    h = hull(10.0, 20.0, math.pi / 2, 100.0, 16.0)
    assert math.isclose(h.area, 1600.0) and h.contains(shapely.Point(10.0, 69.0))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(xy, xy, ang, size, size, xy, xy, ang, size, size), min_size=1,
                max_size=12))
def test_hull_gap_of_many_pairs_each_with_its_sizes_is_each_pair_alone(pairs):
    """One call over pairs of hulls of different sizes gives each pair's own distance (the
    judge asks every ship's samples in one call)."""
    cols = [np.array(c, float) for c in zip(*pairs, strict=True)]
    got = hull_gap(*cols)
    alone = [float(hull_gap(*p)[0]) for p in pairs]
    assert np.array_equal(got, np.array(alone))
