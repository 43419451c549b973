"""Seen ways: a ship predicted along the tracks ships were seen to sail from where she is, on
their own timing scaled to her speed, never from a fix logged after now, never her own trip."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from garsa_ompl import Waterway, build_network
from garsa_ompl.encounter import Predictor, TargetState
from garsa_ompl.encounter.seen import BLEND_S, MIN_SEEN_S, SCALE_MAX, SeenWays
from garsa_ompl.encounter.targets import Track


def track(name: str, t: np.ndarray, xy: np.ndarray) -> Track:
    """A recorded track through ``xy`` (m) at times ``t`` (s), each fix's SOG and course
    those made good since the fix before (the first fix: those to the next)."""
    d = np.diff(xy, axis=0)
    dt = np.diff(t)
    v = np.hypot(d[:, 0], d[:, 1]) / dt
    c = np.arctan2(d[:, 1], d[:, 0])
    sog = np.r_[v[:1], v]
    cog = np.r_[c[:1], c]
    return Track(name, t.astype(float), xy.astype(float), sog, cog,
                 np.full(len(t), np.nan), np.zeros(len(t), np.int64))


def ferry(name: str = "ferry#1", t0: float = 0.0) -> Track:
    """East at 5 m/s for 200 s (1 km), then north at 5 m/s for 200 s: a turn for a pier."""
    t = np.arange(0.0, 401.0, 10.0)
    x = np.minimum(5.0 * t, 1000.0)
    y = np.maximum(5.0 * t - 1000.0, 0.0)
    return track(name, t + t0, np.column_stack([x, y]))


TIMES = np.arange(1000.0, 1000.0 + 300.0 + 1e-9, 5.0)


def test_a_ship_where_a_ferry_was_is_predicted_round_its_turn():
    seen = SeenWays([ferry()])
    ways = seen.ways("ferry#2", 1000.0, TargetState(0.0, 0.0, 0.0, 5.0), TIMES)
    assert len(ways) == 1
    way = ways[0]
    assert np.allclose(way[0], [0.0, 0.0])
    tau = TIMES - TIMES[0]
    expected = np.column_stack([np.minimum(5 * tau, 1000.0), np.maximum(5 * tau - 1000.0, 0.0)])
    assert np.allclose(way, expected, atol=1e-6)  # at the match itself: nothing to blend
    # a ship 60 m to port of it starts where she is and is on the seen track by BLEND_S
    way = seen.ways("ferry#2", 1000.0, TargetState(100.0, 60.0, 0.0, 5.0), TIMES)[0]
    assert np.allclose(way[0], [100.0, 60.0])
    k = int(BLEND_S / 5.0)
    assert np.allclose(way[k:], np.column_stack(
        [np.minimum(100 + 5 * tau, 1000.0), np.maximum(100 + 5 * tau - 1000.0, 0.0)])[k:])


def test_the_seen_timing_is_scaled_to_her_speed_within_bounds():
    seen = SeenWays([ferry()])
    slow = seen.ways("x", 1000.0, TargetState(0.0, 0.0, 0.0, 2.5), TIMES)[0]
    tau = TIMES - TIMES[0]
    assert np.allclose(slow[:, 0], np.minimum(2.5 * tau, 1000.0))
    crawl = seen.ways("x", 1000.0, TargetState(0.0, 0.0, 0.0, 1.0), TIMES)[0]
    assert np.allclose(crawl[:, 0], np.minimum(5.0 / SCALE_MAX * tau, 1000.0))


def test_her_own_trip_a_reciprocal_course_and_a_ship_not_under_way_are_not_matched():
    seen = SeenWays([ferry()])
    assert seen.ways("ferry#1", 1000.0, TargetState(0.0, 0.0, 0.0, 5.0), TIMES) == []
    assert seen.ways("x", 1000.0, TargetState(500.0, 0.0, math.pi, 5.0), TIMES) == []
    assert seen.ways("x", 1000.0, TargetState(0.0, 0.0, 0.0, 0.5), TIMES) == []
    assert seen.ways("x", 1000.0, TargetState(0.0, 400.0, 0.0, 5.0), TIMES) == []  # too far


def test_no_fix_logged_after_now_is_used():
    seen = SeenWays([ferry(t0=800.0)])  # the ferry turns at 1000 s
    # at 1000 s her turn is not logged yet: straight on at her last course, not the turn
    way = seen.ways("x", 1000.0, TargetState(0.0, 0.0, 0.0, 5.0), TIMES)[0]
    tau = TIMES - TIMES[0]
    assert np.allclose(way, np.column_stack([5 * tau, 0 * tau]))
    # at 900 s too little is logged past the match (MIN_SEEN_S) to go on
    assert MIN_SEEN_S > 100.0
    assert seen.ways("x", 900.0, TargetState(0.0, 0.0, 0.0, 5.0), TIMES - 100.0) == []


def test_a_track_that_berthed_holds_its_berth():
    t = np.arange(0.0, 301.0, 10.0)
    x = np.minimum(5.0 * t, 1000.0)
    berth = track("b", t, np.column_stack([x, 0 * t]))
    way = SeenWays([berth]).ways("x", 1000.0, TargetState(0.0, 0.0, 0.0, 5.0),
                                 np.arange(1000.0, 1600.0, 5.0))[0]
    assert np.allclose(way[-1], [1000.0, 0.0])


def test_two_tracks_of_one_way_give_one_way_and_a_way_already_predicted_none():
    seen = SeenWays([ferry("a"), ferry("b", t0=10.0)])
    state = TargetState(0.0, 0.0, 0.0, 5.0)
    ways = seen.ways("x", 1000.0, state, TIMES)
    assert len(ways) == 1
    assert seen.ways("x", 1000.0, state, TIMES, avoid=[ways[0]]) == []
    straight = track("s", np.arange(0.0, 401.0, 10.0),
                     np.column_stack([5.0 * np.arange(0.0, 401.0, 10.0), np.zeros(41)]))
    both = SeenWays([ferry("a"), straight]).ways("x", 1000.0, state, TIMES)
    assert len(both) == 2  # the turn and the straight way part by more than DISTINCT_M


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.floats(100.0, 2000.0), st.floats(-0.3, 0.3), st.floats(1.5, 8.0),
       st.floats(-100.0, 100.0), st.floats(-100.0, 100.0))
def test_the_ways_at_now_are_those_of_the_tracks_cut_at_now(now, turn, speed, dx, dy):
    # a ferry logged from 0 to 2400 s; what is predicted at ``now`` is what a log that
    # ended at ``now`` would predict, and every way starts where the ship is
    t = np.arange(0.0, 2401.0, 10.0)
    xy = np.column_stack([3.0 * t, 400.0 * np.sin(t / 400.0)])
    full = track("f", t, xy)
    cut = int(np.searchsorted(t, now, side="right"))
    part = track("f", t[:cut], xy[:cut])
    at = TargetState(float(np.interp(300.0, t, xy[:, 0])) + dx,
                     float(np.interp(300.0, t, xy[:, 1])) + dy,
                     float(np.interp(300.0, t, full.cog)) + turn, speed)
    times = now + np.arange(0.0, 600.0 + 1e-9, 5.0)
    a = SeenWays([full]).ways("x", now, at, times)
    b = SeenWays([part]).ways("x", now, at, times) if cut >= 2 else []
    assert len(a) == len(b)
    for wa, wb in zip(a, b, strict=True):
        assert np.allclose(wa, wb)
        assert np.allclose(wa[0], at.xy)


@pytest.fixture(scope="module")
def bend():
    """A 100 m channel running east 2 km, then north 2 km."""
    water = shapely.union_all([shapely.box(0, -50, 2050, 50), shapely.box(1950, -50, 2050, 2000)])
    return build_network(Waterway.from_geometry(water, name="bend"), ds=10.0)


def test_the_predictor_adds_the_seen_ways_after_its_own_and_keeps_them_afloat(bend):
    # a ship seen to turn about at the bend's corner (east, then back west): the channel's
    # own prediction takes her round the bend, the seen way back: two ways, the seen last
    t = np.arange(0.0, 801.0, 10.0)
    x = np.where(t <= 380.0, 100.0 + 5.0 * t, 2000.0 - 5.0 * (t - 380.0))
    y = np.where(t <= 380.0, 0.0, -30.0)
    back = track("back", t, np.column_stack([x, y]))
    state = TargetState(100.0, 0.0, 0.0, 5.0)
    plain = Predictor(bend).predict_fresh(0, 1000.0, state, 600.0, 16.0, "x")
    p = Predictor(bend, seen=SeenWays([back]))
    preds = p.predict_fresh(0, 1000.0, state, 600.0, 16.0, "x")
    assert len(preds) == len(plain) + 1
    for a, b in zip(preds[:-1], plain, strict=True):
        assert np.allclose(a.xy, b.xy)
    way = preds[-1]
    assert not way.channel and np.allclose(way.xy[0], [100.0, 0.0])
    clear = bend.waterway.clearance(way.xy[:, 0], way.xy[:, 1])
    assert clear.min() >= 8.0 - 1e-6  # half its beam from the shore everywhere
    assert way.xy[-1, 0] < 1500.0  # on her way back west
    # without her trip's name (a scripted target) nothing is added
    assert len(Predictor(bend, seen=SeenWays([back])).predict_fresh(
        0, 1000.0, state, 600.0, 16.0)) == len(plain)


def test_seen_ways_are_a_setting_that_needs_a_history(bend):
    from garsa_ompl.encounter import EncounterSettings, encounter
    from garsa_ompl.errors import ParameterError

    with pytest.raises(ParameterError, match="seen_ways must be True or False"):
        EncounterSettings(seen_ways="yes")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="seen_ways needs the tracks seen"):
        encounter(bend, (100.0, 0.0), (2000.0, 1500.0), [],
                  settings=EncounterSettings(seen_ways=True))
    with pytest.raises(ParameterError, match="history must be a list of Track"):
        encounter(bend, (100.0, 0.0), (2000.0, 1500.0), [], history=[1, 2])  # type: ignore[list-item]


def test_a_track_without_heading_or_course_at_its_end_runs_on_its_direction():
    # the log ends (at now) on a fix with neither heading nor COG (AIS "not available"):
    # straight on along the direction of the last fixes, never NaN
    t = np.arange(0.0, 201.0, 10.0)
    tr = track("n", t, np.column_stack([5.0 * t, 0.0 * t]))
    cog = np.asarray(tr.cog).copy()
    cog[-1] = np.nan
    blind = Track("n", tr.t, tr.xy, tr.sog, cog, tr.heading, tr.status)
    way = SeenWays([blind]).ways("x", 200.0, TargetState(0.0, 0.0, 0.0, 5.0),
                                 np.arange(200.0, 800.0, 5.0))[0]
    assert np.isfinite(way).all()
    assert np.allclose(way[-1], [5.0 * 595.0, 0.0])
