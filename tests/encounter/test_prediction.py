"""Prediction: straight in open water, along the water's own pathways in a channel, on
turning for a ship that turns, straight first for a ship crossing the water."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from garsa_ompl import Waterway, build_network
from garsa_ompl.encounter import Prediction, Predictor, TargetState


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


@pytest.fixture(scope="module")
def sea():
    return build_network(Waterway.from_geometry(shapely.box(-20000, -20000, 20000, 20000),
                                                name="sea"), ds=100.0)


def _seen_turning(p: Predictor, rate_deg_s: float, speed: float = 5.0, h0: float = 0.3,
                  until: float = 20.0):
    """Predictions of a ship seen every second from t=0 to ``until``, turning at
    ``rate_deg_s``; the last call's predictions."""
    out = []
    for t in np.arange(0.0, until + 1e-9, 1.0):
        h = h0 + math.radians(rate_deg_s) * t
        out = p.predict_fresh("ferry", float(t), TargetState(0.0, 0.0, h, speed), 600.0, 12.0)
    return out


def test_a_steady_ship_has_no_turning_prediction(sea):
    preds = _seen_turning(Predictor(sea), 0.2)  # under the rate that counts as a turn
    assert len(preds) == 1 and not preds[0].channel


@pytest.mark.parametrize("rate", [1.0, -2.0])
def test_a_turning_ship_is_also_predicted_to_go_on_turning(sea, rate):
    p = Predictor(sea)
    preds = _seen_turning(p, rate)
    assert len(preds) == 2
    straight, turning = preds
    h_now = 0.3 + math.radians(rate) * 20.0
    assert straight.heading[0] == pytest.approx(h_now)
    assert p.turn_rate("ferry", 21.0, h_now + math.radians(rate)) == pytest.approx(
        math.radians(rate), rel=1e-6)
    # on the circle of radius v / r while it turns 90 deg more, then straight on
    r = math.radians(rate)
    radius = 5.0 / abs(r)
    centre = np.array([-math.sin(h_now), math.cos(h_now)]) * (5.0 / r)
    tau = turning.t - turning.t[0]
    arc = tau <= 90.0 / abs(rate)
    assert np.allclose(np.hypot(*(turning.xy[arc] - centre).T), radius, atol=1e-6)
    assert turning.heading[-1] == pytest.approx(h_now + math.copysign(math.pi / 2, rate))
    run = np.hypot(*np.diff(turning.xy, axis=0).T)
    assert np.all(run <= 5.0 * 5.0 + 1e-9) and run[-1] == pytest.approx(25.0)


def test_a_ship_out_of_sight_has_no_rate_of_turn_until_seen_again(sea):
    p = Predictor(sea)
    _seen_turning(p, 2.0)
    # seen again a minute later: her turn then is not known
    assert p.turn_rate("ferry", 80.0, 2.0) == 0.0
    assert p.turn_rate("ferry", 85.0, 2.1) == 0.0  # under half the window seen
    assert p.turn_rate("ferry", 90.0, 2.2) == pytest.approx(0.02)


@given(rate=st.floats(0.5, 6.0), sign=st.sampled_from([-1.0, 1.0]), speed=st.floats(0.5, 12.0))
@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_the_turning_prediction_is_the_motion_integrated(sea, rate, sign, speed):
    """Against a fine integration (midpoint, 0.01 s) of a ship turning at the rate for 90
    deg, then holding her heading."""
    r = sign * math.radians(rate)
    p = Predictor(sea).predict_all(0.0, TargetState(0.0, 0.0, 1.0, speed), 300.0, 10.0, r)
    turning = p[-1]
    x, y, dt = 0.0, 0.0, 0.01
    turn_for = (math.pi / 2) / abs(r)
    steps = round(300.0 / dt)
    want = {round(tt / dt): k for k, tt in enumerate(turning.t)}
    got = np.zeros((len(turning.t), 2))
    for i in range(steps + 1):
        if i in want:
            got[want[i]] = (x, y)
        hm = 1.0 + r * min((i + 0.5) * dt, turn_for)  # the heading at the step's middle
        x += speed * math.cos(hm) * dt
        y += speed * math.sin(hm) * dt
    assert np.allclose(turning.xy, got, atol=1e-3 * speed)


def test_a_ship_crossing_a_fjord_is_predicted_straight_first():
    """A ferry heading straight across a 1.2 km wide reach (not along it) is predicted on
    her course first, held at the far shore, and along the reach after."""
    net = build_network(Waterway.from_geometry(shapely.box(0, -600, 10000, 600),
                                               name="fjord"), ds=25.0)
    preds = Predictor(net).predict_all(0.0, TargetState(5000.0, -400.0, math.pi / 2, 5.0),
                                       600.0, 12.0)
    first = preds[0]
    assert not first.channel and first.xy[1, 0] == pytest.approx(5000.0)
    assert first.xy[-1, 1] == pytest.approx(first.xy[-2, 1])  # held short of the shore
    assert 500.0 < first.xy[-1, 1] < 600.0 - 6.0 + 1e-6
    assert any(q.channel for q in preds[1:])
    # heading along the reach: the pathway first, no straight line crossing the water
    along = Predictor(net).predict_all(0.0, TargetState(8000.0, -100.0, 0.05, 5.0), 600.0,
                                       12.0)
    assert along[0].channel


def _seen_weaving(p: Predictor, key: str, headings_deg: list[float], speed: float = 5.0,
                  step: float = 10.0, at: tuple[float, float] = (0.0, 0.0)) -> TargetState:
    """A ship seen at ``at`` every ``step`` s on each of ``headings_deg`` in turn; her last
    state."""
    st = TargetState(*at, 0.0, speed)
    for i, h in enumerate(headings_deg):
        st = TargetState(*at, math.radians(h), speed)
        p.predict_fresh(key, i * step, st, 600.0, 12.0)
    return st


def test_a_ship_is_also_kept_clear_of_on_the_courses_she_steered_of_late(sea):
    """A harbour craft whose heading swung from 70 to 100 deg and back over the last two
    minutes may steer either again: straight tracks on her most port and most starboard
    course, at her speed, beside her predicted one; none for a ship on a steady course,
    none for courses older than the window, none for a ship stopped."""
    p = Predictor(sea)
    st = _seen_weaving(p, "ferry", [85, 70, 78, 100, 92, 85])
    base = p.predict_fresh("ferry", 60.0, st, 600.0, 12.0)[0]
    courses = p.spread("ferry", st, base, 12.0)
    got = sorted(round(math.degrees(float(c.heading[0]))) for c in courses)
    assert got == [70, 100]
    for c in courses:
        run = np.hypot(*(c.xy[-1] - c.xy[0]))
        assert run == pytest.approx(5.0 * (c.t[-1] - c.t[0])) and c.t[0] == base.t[0]
        assert not c.channel
    q = Predictor(sea)
    steady = _seen_weaving(q, "s", [85, 86, 84, 85])
    assert q.spread("s", steady, base, 12.0) == []
    old = Predictor(sea)  # a swing more than STEERED_WINDOW_S ago is forgotten
    for i, h in enumerate([60] + [85] * 14):
        old.predict_fresh("o", i * 10.0, TargetState(0.0, 0.0, math.radians(h), 5.0), 600.0,
                          12.0)
    assert old.spread("o", TargetState(0.0, 0.0, math.radians(85), 5.0), base, 12.0) == []
    assert p.spread("ferry", TargetState(0.0, 0.0, 1.5, 0.3), base, 12.0) == []


def test_the_courses_she_steered_are_held_at_the_shore(bend):
    p = Predictor(bend)
    st = _seen_weaving(p, "k", [0, 30, 0], speed=5.0, at=(500.0, 0.0))
    base = p.predict_fresh("k", 20.0, st, 600.0, 8.0)[0]
    (port,) = p.spread("k", st, base, 8.0)
    clear = bend.waterway.clearance(port.xy[:, 0], port.xy[:, 1])
    assert clear.min() >= 4.0 - 1e-6  # afloat by half her beam, held there
    assert np.allclose(port.xy[-1], port.xy[-2])


def test_a_prediction_ahead_of_its_start_is_where_it_is_at_those_times():
    """``ahead(tau)`` is ``at(t0 + tau)``; a read-only ``tau`` is remembered by identity, a
    writeable one (which may change) never is."""
    t = np.arange(100.0, 701.0, 10.0)
    xy = np.column_stack([np.linspace(0.0, 3000.0, len(t)), np.zeros(len(t))])
    heading = np.linspace(3.0, 3.5, len(t))  # across +-pi: unwrapped before interpolating
    p = Prediction(t, xy, np.remainder(heading + np.pi, 2 * np.pi) - np.pi, False)
    tau = np.arange(0.0, 900.0, 5.0)
    tau.setflags(write=False)
    for ask in (tau, tau, tau.copy()):
        got_xy, got_h = p.ahead(ask)
        want_xy, want_h = p.at(t[0] + ask)
        assert np.array_equal(got_xy, want_xy) and np.array_equal(got_h, want_h)
    live = np.arange(0.0, 50.0, 5.0)
    first = p.ahead(live)[0].copy()
    live += 100.0
    assert not np.array_equal(p.ahead(live)[0], first)
    _, h = p.at(np.array([200.0 + 5.0]))
    assert np.remainder(h[0] + np.pi, 2 * np.pi) - np.pi == pytest.approx(
        np.remainder(3.0 + 0.5 * 105.0 / 600.0 + np.pi, 2 * np.pi) - np.pi, abs=1e-9)


def test_a_prediction_since_now_is_interpolated_when_first_asked_for():
    """``since`` gives the track from ``now`` on: its positions and headings are those of
    the prediction it was made from at its times, computed on first use (and pickled like
    any other)."""
    import pickle

    t = np.arange(0.0, 601.0, 5.0)
    xy = np.column_stack([np.linspace(0.0, 3000.0, len(t)), np.linspace(0.0, 500.0, len(t))])
    p = Prediction(t, xy, np.linspace(3.0, 3.4, len(t)), True)
    later = p.since(102.5, 300.0)
    assert "xy" not in later.__dict__ and later.channel
    assert np.array_equal(later.t, 102.5 + np.arange(0.0, 300.0 + 1e-9, 5.0))
    want_xy, want_h = p._at(later.t)
    assert np.array_equal(later.xy, want_xy) and np.array_equal(later.heading, want_h)
    again = pickle.loads(pickle.dumps(p.since(102.5, 300.0)))
    assert np.array_equal(again.xy, later.xy) and np.array_equal(again.heading, later.heading)
    with pytest.raises(AttributeError):
        _ = later.nothing
