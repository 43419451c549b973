"""Prediction: straight in open water, along the water's own pathways in a channel."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from garsa_ompl import Waterway, build_network
from garsa_ompl.encounter import Predictor, TargetState


@pytest.fixture(scope="module")
def bend():
    """A 100 m channel running east 2 km, then north 2 km."""
    water = shapely.union_all([shapely.box(0, -50, 2050, 50), shapely.box(1950, -50, 2050, 2000)])
    return build_network(Waterway.from_geometry(water, name="bend"), ds=10.0)


def test_open_water_prediction_is_the_straight_line():
    net = build_network(Waterway.from_geometry(shapely.box(-20000, -20000, 20000, 20000),
                                               name="sea"), ds=100.0)
    p = Predictor(net).predict(100.0, TargetState(0.0, 0.0, 0.5, 5.0), 600.0, 16.0)
    assert not p.channel and p.t[0] == 100.0 and math.isclose(p.t[-1], 700.0)
    assert np.allclose(p.xy[-1], [3000 * math.cos(0.5), 3000 * math.sin(0.5)])
    xy, h = p.at(400.0)
    assert np.allclose(xy, [1500 * math.cos(0.5), 1500 * math.sin(0.5)]) and h == 0.5


def test_a_ship_in_a_channel_is_predicted_round_the_bend(bend):
    # heading east at 5 m/s 1500 m from the bend: straight on it would be aground in 110 s
    p = Predictor(bend).predict(0.0, TargetState(500.0, 0.0, 0.0, 5.0), 600.0, 16.0)
    assert p.channel
    clear = bend.waterway.clearance(p.xy[:, 0], p.xy[:, 1])
    assert clear.min() > 8.0  # afloat, half its beam clear, all the way
    assert p.xy[-1, 1] > 1000.0  # up the northern reach by the end
    run = np.hypot(*np.diff(p.xy, axis=0).T).sum()
    assert run == pytest.approx(3000.0, rel=0.02)  # at its speed
    assert abs(math.remainder(p.heading[-1] - math.pi / 2, 2 * math.pi)) < 0.1


def test_a_still_ship_is_predicted_where_it_is(bend):
    p = Predictor(bend).predict(0.0, TargetState(500.0, 0.0, 0.0, 0.0), 300.0, 16.0)
    assert np.allclose(p.xy, [500.0, 0.0])
