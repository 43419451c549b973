"""The follower's candidate paths: what it knows of their water without asking it."""

from __future__ import annotations

import types

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from garsa_ompl import ShipProfile, Waterway
from garsa_ompl.encounter.follower import RuckigFollower
from garsa_ompl.encounter.manoeuvre import in_water, offset_path
from garsa_ompl.polyline import arc_length

# a bay with a headland: the shore is near on one side of the base path, far on the other
WATER = Waterway.from_geometry(
    shapely.Polygon([(0, -400), (6000, -400), (6000, 400), (3500, 400), (3000, 60),
                     (2500, 400), (0, 400)]), name="bay")
SHIP = ShipProfile()


def _base() -> types.SimpleNamespace:
    xy = np.column_stack([np.arange(50.0, 5951.0, 2.0), np.zeros(2951)])
    return types.SimpleNamespace(xy=xy, s=arc_length(xy),
                                 clear=WATER.clearance(xy[:, 0], xy[:, 1]))


@settings(max_examples=40, deadline=None)
@given(st.floats(0.0, 4000.0), st.floats(-300.0, 300.0), st.floats(-390.0, 390.0),
       st.floats(200.0, 1500.0))
def test_the_clearance_a_candidate_is_vouched_for_is_at_most_the_true_one(s0, d0, d1, ramp):
    """The lower bound the follower gives a candidate's points (a base sample's clearance
    less the distance to it) never exceeds the shore's clearance there, and a candidate it
    clears is one the water clears."""
    base = _base()
    path = offset_path(base.xy, base.s, s0, d0, d1, ramp)
    lower = RuckigFollower._clear_below(types.SimpleNamespace(base=base), path, s0)  # type: ignore[arg-type]
    truth = WATER.clearance(path[:, 0], path[:, 1])
    assert np.all(lower <= truth + 1e-6)
    for reach in (500.0, 3000.0):
        assert in_water(path, WATER, SHIP, reach, lower) == in_water(path, WATER, SHIP, reach)


def test_points_vouched_for_are_not_asked_of_the_water():
    """A bound above the need spares the query: a path across land passes only if the
    caller vouches for it (the bound is the caller's promise), and the query alone
    refuses it."""
    path = np.column_stack([np.linspace(2500.0, 3500.0, 50), np.full(50, 200.0)])
    assert not in_water(path, WATER, SHIP, 5000.0)
    assert in_water(path, WATER, SHIP, 5000.0, np.full(50, 1e3))
    assert not in_water(path, WATER, SHIP, 5000.0, np.full(50, SHIP.min_clearance))
