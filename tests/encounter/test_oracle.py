"""The bounds on what a passage could keep from traffic known in advance: closed-form cases
(open water, a channel a moored ship narrows) and, on random crossing traffic, the sure
search's passage sailed with the exact hulls, and the relaxed bound never below the sure."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from garsa_ompl.encounter.oracle import (
    _dilate,
    _moves,
    best_distance,
    hull_distance_grid,
    sailed_distance,
)
from garsa_ompl.encounter.targets import Target
from garsa_ompl.errors import ParameterError
from garsa_ompl.water.waterway import Waterway

OPEN = Waterway.from_geometry(shapely.box(0, -1500, 4000, 1500), name="open")
#: a channel 200 m wide
CHANNEL = Waterway.from_geometry(shapely.box(0, 0, 3000, 200), name="channel")


def test_a_grid_smaller_than_a_step_still_dilates():
    tiny = np.zeros((1, 2, 3), bool)
    tiny[0, 0, 0] = True
    grown = _dilate(tiny, _moves(4.0))
    assert grown.all()


def test_the_grid_distance_to_a_hull_is_the_rectangle_distance():
    x, y = np.meshgrid(np.linspace(-200, 200, 41), np.linspace(-150, 150, 31))
    h = 0.7
    d = hull_distance_grid(x, y, 10.0, -5.0, h, 100.0, 16.0)
    hull = shapely.affinity.rotate(shapely.box(-40, -13, 60, 3), h, origin=(10, -5),
                                   use_radians=True)
    exact = shapely.distance(hull, shapely.points(x.ravel(), y.ravel())).reshape(x.shape)
    assert np.allclose(d, exact, atol=1e-9)


def test_in_open_water_the_sure_ship_is_no_faster_and_the_relaxed_no_slower():
    start, goal, v = (200.0, 0.0), (3800.0, 0.0), 4.0
    straight = 3600.0 / v
    sure = best_distance(OPEN, start, goal, [], 100.0, 16.0, v, 2.0 * straight,
                         distances=[0.0], cell=20.0, step=10.0, sure=True, clearance=10.0)
    relaxed = best_distance(OPEN, start, goal, [], 100.0, 16.0, v, 2.0 * straight,
                            distances=[0.0], cell=20.0, step=10.0)
    assert sure.arrival_s[0] is not None and relaxed.arrival_s[0] is not None
    assert sure.arrival_s[0] >= straight - 1e-9
    assert sure.arrival_s[0] <= straight + 2 * 10.0  # a straight line on the grid
    assert relaxed.arrival_s[0] <= straight + 10.0


def test_a_moored_ship_in_a_channel_bounds_what_any_passage_keeps():
    # a 20 m beam ship moored in the middle of a 200 m channel: an own ship of 10 m beam
    # passes her hull at most 100 - 10 - 5 = 85 m off
    moored = Target("moored", (1500.0, 100.0), 0.0, 0.0, length=120.0, beam=20.0)
    res = best_distance(CHANNEL, (100.0, 100.0), (2900.0, 100.0), [moored], 60.0, 10.0,
                        3.0, 3000.0, distances=[0.0, 40.0, 85.0 + 7.1 + 1.0], cell=10.0,
                        step=10.0)
    assert res.arrival_s[0] is not None and res.arrival_s[1] is not None
    assert res.arrival_s[2] is None  # beyond the closed form (and the cells' rounding)
    assert res.best_m == 40.0


def test_a_goal_too_far_for_the_time_is_not_reached():
    res = best_distance(OPEN, (100.0, 0.0), (3900.0, 0.0), [], 100.0, 16.0, 4.0, 300.0,
                        distances=[0.0], cell=20.0, step=10.0, sure=True)
    assert res.arrival_s == (None,)


def test_a_start_within_reach_of_the_goal_arrives_at_once():
    res = best_distance(OPEN, (1000.0, 0.0), (1100.0, 0.0), [], 100.0, 16.0, 4.0, 600.0,
                        distances=[150.0], cell=20.0, step=10.0, end_radius=200.0,
                        sure=True, path=True)
    assert res.arrival_s == (0.0,)
    assert res.path is not None and res.path.shape == (1, 3)
    assert np.hypot(*(res.path[0, 1:] - (1000.0, 0.0))) <= 20.0
    near = Target("near", (1000.0, 300.0), 0.0, 0.0, length=100.0, beam=16.0)
    assert sailed_distance(res.path, [near], 100.0, 16.0) == pytest.approx(300.0 - 8.0 - 8.0,
                                                                           abs=20.0)


def test_waiting_for_a_crossing_ship_keeps_the_distance():
    # a ship crosses own ship's line at x = 1500 when own ship, sailing straight, would be
    # there: the passage waits (or goes round) and keeps 200 m, checked on the exact hulls
    crossing = Target("crossing", (1500.0, -1400.0), math.pi / 2, 4.0, length=150.0,
                      beam=24.0)
    start, goal = (300.0, 0.0), (3700.0, 0.0)
    res = best_distance(OPEN, start, goal, [crossing], 120.0, 20.0, 4.0, 2400.0,
                        distances=[200.0], cell=20.0, step=5.0, sure=True, clearance=15.0,
                        path=True)
    assert res.arrival_s[0] is not None and res.path is not None
    assert res.path[0, 0] == 0.0 and res.path[-1, 0] == res.arrival_s[0]
    assert np.hypot(*(res.path[-1, 1:] - goal)) <= 15.0
    assert sailed_distance(res.path, [crossing], 120.0, 20.0) >= 200.0
    # the straight passage at full speed would not keep it
    straight = np.column_stack([[0.0, 850.0], [300.0, 3700.0], [0.0, 0.0]])
    assert sailed_distance(straight, [crossing], 120.0, 20.0) < 200.0


@settings(max_examples=12, deadline=None)
@given(st.lists(st.tuples(st.floats(800, 3200), st.floats(300, 1400), st.booleans(),
                          st.floats(-0.5, 0.5), st.floats(1, 6)),
                min_size=1, max_size=4),
       st.sampled_from([50.0, 150.0]))
def test_the_sure_passage_keeps_its_distance_and_the_relaxed_bound_is_above(ships, keep):
    # ships crossing own ship's line from either side
    targets = [Target(f"t{k}", (x, y if north else -y),
                      (-math.pi / 2 if north else math.pi / 2) + c, v, length=100.0,
                      beam=16.0)
               for k, (x, y, north, c, v) in enumerate(ships)]
    start, goal = (150.0, 0.0), (3850.0, 0.0)
    kw = {"distances": [keep], "cell": 10.0, "step": 5.0, "end_radius": 100.0}
    sure = best_distance(OPEN, start, goal, targets, 100.0, 16.0, 4.0, 2500.0, sure=True,
                         clearance=10.0, path=True, **kw)
    relaxed = best_distance(OPEN, start, goal, targets, 100.0, 16.0, 4.0, 2500.0, **kw)
    if sure.arrival_s[0] is not None:
        assert sure.path is not None
        assert sailed_distance(sure.path, targets, 100.0, 16.0, exempt=(start, goal),
                               end_radius=100.0) >= keep
        assert OPEN.keeps(sure.path[:, 1:], 10.0)
        assert relaxed.arrival_s[0] is not None
        assert relaxed.arrival_s[0] <= sure.arrival_s[0]


def test_nonsense_is_refused():
    with pytest.raises(ParameterError, match="speed"):
        best_distance(OPEN, (100, 0), (200, 0), [], 100, 16, 0.0, 100)
    with pytest.raises(ParameterError, match="distances"):
        best_distance(OPEN, (100, 0), (200, 0), [], 100, 16, 3.0, 100, distances=[-1])
    with pytest.raises(ParameterError, match="goal .* not in the water"):
        best_distance(OPEN, (100, 0), (5000, 0), [], 100, 16, 3.0, 100)
    with pytest.raises(ParameterError, match="span a cell"):
        best_distance(OPEN, (100, 0), (200, 0), [], 100, 16, 3.0, 100, cell=20, step=5,
                      sure=True)
    with pytest.raises(ParameterError, match="cells"):
        best_distance(OPEN, (100, 0), (3900, 0), [], 100, 16, 3.0, 3000, cell=0.5)
