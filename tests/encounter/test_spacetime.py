"""The way through in time: straight on where nothing is in the way, round a ship that lies
on the route or meets own ship on it, keeping at every step the margin it reports (checked
with the exact hulls), within the water, never faster than the cruising speed; and the
timed follower through the loop."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from garsa_ompl import ShipProfile, Waterway
from garsa_ompl.encounter.domain import hull_gap
from garsa_ompl.encounter.manoeuvre import Other
from garsa_ompl.encounter.prediction import Prediction
from garsa_ompl.encounter.spacetime import ALLOWANCE, ALONG, LEVELS_M, STEP_S, way_through

SHIP = ShipProfile(length=100.0, beam=16.0)
CRUISE = 5.0
HORIZON = 200.0
BASE = np.array([[0.0, 0.0], [6000.0, 0.0]])
BASE_S = np.array([0.0, 6000.0])
OPEN = Waterway.from_geometry(shapely.box(-1000, -2000, 7000, 2000), name="open")


def _other(x: float, y: float, heading: float, speed: float, name: str = "T",
           required: float = 150.0) -> Other:
    t = np.arange(0.0, 1000.0 + 1e-9, 5.0)
    xy = np.column_stack([x + speed * t * math.cos(heading), y + speed * t * math.sin(heading)])
    return Other(name, Prediction(t, xy, np.full(len(t), heading), False), 120.0, 20.0,
                 "head-on", required)


def _gaps(way, others: list[Other]) -> np.ndarray:
    """The exact hull distance (m) less the distance asked at each step of ``way``
    (own hull along the route, heading 0), per ship: (ships, steps)."""
    out = []
    for o in others:
        oxy, oh = o.prediction.ahead(way.t)
        g = hull_gap(way.xy[:, 0], way.xy[:, 1], np.zeros(len(way.t)), SHIP.length, SHIP.beam,
                     oxy[:, 0], oxy[:, 1], oh, o.length, o.beam)
        out.append(g - o.required * (1.0 + ALLOWANCE))
    return np.array(out)


def test_with_nothing_in_the_way_it_goes_straight_on_at_the_lattices_top_speed():
    way = way_through(BASE, BASE_S, OPEN, SHIP, CRUISE, 1000.0, 0.0, [], HORIZON)
    assert way is not None and way.level == LEVELS_M[0]
    c = CRUISE * STEP_S / ALONG
    steps = int(HORIZON // STEP_S)
    assert np.allclose(way.t, STEP_S * np.arange(steps + 1))
    assert np.allclose(way.s, 1000.0 + 3 * c * np.arange(steps + 1))
    assert np.allclose(way.d, 0.0) and np.allclose(way.xy[:, 1], 0.0)


def test_a_ship_lying_on_the_route_is_passed_to_starboard_keeping_the_margin_reported():
    # (far enough ahead for a sheer of 1 in 2 to open 150 m before she is abeam)
    moored = _other(2000.0, 0.0, 0.0, 0.0)
    way = way_through(BASE, BASE_S, OPEN, SHIP, CRUISE, 1000.0, 0.0, [moored], 300.0)
    assert way is not None and way.level >= 0.0
    assert way.s[-1] > 2000.0 + 200.0  # past her, not waiting
    assert way.d.min() >= 0.0 and way.d.max() > 150.0  # to starboard (right: -y)
    assert way.xy[:, 1].max() <= 1e-9
    assert _gaps(way, [moored])[:, 1:].min() >= way.level


def test_a_ship_meeting_own_ship_on_the_route_is_kept_clear_of_at_every_step():
    oncoming = _other(3000.0, 0.0, math.pi, 5.0)
    way = way_through(BASE, BASE_S, OPEN, SHIP, CRUISE, 1000.0, 0.0, [oncoming], 300.0)
    assert way is not None and way.level >= 0.0
    assert _gaps(way, [oncoming])[:, 1:].min() >= way.level
    # never faster than the cruising speed, never astern
    run = np.hypot(*np.diff(way.xy, axis=0).T)
    assert run.max() <= CRUISE * STEP_S + 1e-9
    assert (np.diff(way.s) >= 0.0).all()


def test_the_way_keeps_the_ships_clearance_need_from_the_shore():
    # a 400 m reach: room to starboard of the route for 190 m less the need
    reach = Waterway.from_geometry(shapely.box(-1000, -200, 7000, 200), name="reach")
    moored = _other(1500.0, 60.0, 0.0, 0.0, required=50.0)
    way = way_through(BASE, BASE_S, reach, SHIP, CRUISE, 1000.0, 0.0, [moored], 300.0)
    assert way is not None
    assert reach.keeps(way.xy, SHIP.min_clearance)
    assert _gaps(way, [moored])[:, 1:].min() >= way.level


def test_the_way_never_goes_further_to_port_than_the_route_or_where_the_ship_is():
    # the shore 60 m to starboard of the route, open water to port: a ship lying on the
    # route ahead is waited for, not passed to port
    strip = Waterway.from_geometry(shapely.box(-1000, -60, 7000, 2000), name="strip")
    moored = _other(2000.0, 0.0, 0.0, 0.0)
    way = way_through(BASE, BASE_S, strip, SHIP, CRUISE, 1000.0, 0.0, [moored], 300.0)
    assert way is not None and way.level >= 0.0
    assert way.d.min() >= 0.0 and way.s[-1] < 2000.0
    # already 100 m to starboard, she may come back to the route, not beyond it
    way = way_through(BASE, BASE_S, OPEN, SHIP, CRUISE, 1000.0, 100.0, [moored], 300.0)
    assert way is not None and way.d.min() >= 0.0


def test_no_room_on_the_lattice_is_none():
    assert way_through(BASE, BASE_S, OPEN, SHIP, CRUISE, 5999.0, 0.0, [], HORIZON) is None
    assert way_through(BASE, BASE_S, OPEN, SHIP, 0.0, 1000.0, 0.0, [], HORIZON) is None


@settings(max_examples=25, deadline=None)
@given(st.floats(1300.0, 2500.0), st.floats(-400.0, 400.0), st.floats(0.0, 2.0 * math.pi),
       st.floats(0.0, 6.0), st.floats(1300.0, 2500.0), st.floats(-400.0, 400.0))
def test_the_margin_reported_is_kept_from_every_ship_at_every_step(x1, y1, h1, v1, x2, y2):
    others = [_other(x1, y1, h1, v1, "A"), _other(x2, y2, 0.0, 0.0, "B", required=50.0)]
    way = way_through(BASE, BASE_S, OPEN, SHIP, CRUISE, 1000.0, 0.0, others, HORIZON)
    if way is None:  # no level reached: nothing to check
        return
    assert _gaps(way, others)[:, 1:].min() >= way.level - 1e-6
    assert np.hypot(*np.diff(way.xy, axis=0).T).max() <= CRUISE * STEP_S + 1e-9


@pytest.mark.parametrize("case", [1, 9])
def test_the_timed_follower_passes_imazu_cases_as_the_ruckig_one(case):
    from garsa_ompl import build_network
    from garsa_ompl.encounter import KN, EncounterSettings, encounter, imazu_case, open_sea
    from garsa_ompl.encounter.imazu import OWN_GOAL, OWN_START

    sea = build_network(Waterway.from_geometry(open_sea(), name="open sea"), ds=50.0)
    ship = ShipProfile(beam=16, length=100, v_max=10 * KN, r_max=math.radians(1.0),
                       a_max=0.05, j_max=0.01)
    cfg = EncounterSettings(start_speed=10 * KN, dt=10.0)
    e = encounter(sea, OWN_START, OWN_GOAL, imazu_case(case), ship, "timed", settings=cfg,
                  path=np.array([OWN_START, OWN_GOAL]))
    assert e.follower == "timed" and e.arrived and not e.collisions
    assert e.min_distance_m >= cfg.safe_distance
