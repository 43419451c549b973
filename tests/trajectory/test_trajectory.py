"""Trajectories: smoothing, ruckig profile under limits, verify(), the DWA baseline."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import box

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")

from garsa_ompl import Waterway, build_network
from garsa_ompl.baselines import dwa_follow
from garsa_ompl.field.axis import ridge_dwc
from garsa_ompl.field.width_field import WidthField
from garsa_ompl.geometric import plan
from garsa_ompl.ship import ShipProfile
from garsa_ompl.trajectory import smooth_path, speed_limit, time_parameterise, verify

SHIP = ShipProfile()


@pytest.fixture(scope="module")
def harbour_plan(harbour, harbour_net):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    return plan(harbour_net, tuple(s), tuple(g), iterations=1500)


def _profile(waterway, net, xy, ship=SHIP):
    smooth = smooth_path(waterway, xy, ship.min_clearance)
    own = shapely.distance(waterway.water.boundary, shapely.points(smooth.xy))
    return smooth, time_parameterise(smooth, ridge_dwc(net, smooth.xy, own), ship, dt=0.5)


def test_ruckig_on_the_harbour_respects_every_limit(harbour, harbour_net, harbour_plan):
    smooth, traj = _profile(harbour, harbour_net, harbour_plan.xy)
    assert verify(traj, SHIP, harbour) == []
    assert np.allclose(smooth.xy[0], harbour_plan.xy[0], atol=0.05)
    assert np.allclose(smooth.xy[-1], harbour_plan.xy[-1], atol=0.05)
    assert traj.speed[0] == 0.0 and abs(traj.speed[-1]) < 1e-6
    # continuity: no jumps in position, speed or acceleration between samples
    dt = np.diff(traj.t)
    assert (np.hypot(np.diff(traj.x), np.diff(traj.y)) <= SHIP.v_max * dt * 1.01 + 1e-6).all()
    assert (np.abs(np.diff(traj.speed)) <= SHIP.a_max * dt * 1.01 + 1e-9).all()
    assert (np.abs(np.diff(traj.acceleration)) <= SHIP.j_max * dt * 1.01 + 1e-9).all()
    # the reported curvature is the path's own: the circumradius of each three samples
    a, b, c = smooth.xy[:-2], smooth.xy[1:-1], smooth.xy[2:]
    cross = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
    sides = (np.linalg.norm(b - a, axis=1) * np.linalg.norm(c - b, axis=1)
             * np.linalg.norm(c - a, axis=1))
    kappa = 2.0 * cross / np.maximum(sides, 1e-12)
    assert smooth.max_curvature == pytest.approx(kappa.max(), rel=0.1)
    # and no sample turns faster than the ship's turn rate allows
    k_at = np.interp(traj.s, smooth.s, np.abs(smooth.curvature))
    assert (np.abs(traj.speed) * k_at <= SHIP.r_max * 1.05 + 1e-6).all()


def test_straight_channel_duration_matches_the_closed_form():
    ww = Waterway.from_geometry(box(0, 0, 3000, 200))
    net = build_network(ww)
    smooth, traj = _profile(ww, net, np.array([[100.0, 100.0], [2900.0, 100.0]]))
    distance = 2800.0
    closed = distance / SHIP.v_max + SHIP.v_max / SHIP.a_max + SHIP.a_max / SHIP.j_max
    assert traj.duration == pytest.approx(closed, rel=0.01)
    assert verify(traj, SHIP, ww) == []


def test_it_slows_down_through_a_narrow_section():
    # 400 m wide, then 60 m wide for 600 m, then wide again
    water = shapely.union_all([box(0, 0, 1500, 400), box(1500, 170, 2100, 230),
                               box(2100, 0, 3600, 400)])
    ww = Waterway.from_geometry(water)
    net = build_network(ww)
    smooth, traj = _profile(ww, net, np.array([[200.0, 200.0], [3400.0, 200.0]]))
    assert verify(traj, SHIP, ww) == []
    narrow = (traj.x > 1600) & (traj.x < 2000)
    wide = (traj.x > 600) & (traj.x < 1000)
    assert traj.speed[narrow].max() <= SHIP.v_max * 30.0 / 70.0 * 1.0001
    assert traj.speed[wide].max() == pytest.approx(SHIP.v_max)
    # and it brakes before the narrow part, not in it
    entry = int(np.argmax(traj.x > 1520))  # a few metres in: the basin's disc reaches in
    assert traj.speed[entry] <= SHIP.v_max * 30.0 / 70.0 * 1.0001
    lim = speed_limit(smooth, np.full(len(smooth.s), 30.0), SHIP)
    assert (lim <= SHIP.v_max * 30 / 70 + 1e-9).all()


def test_verify_reports_violations(harbour, harbour_net, harbour_plan):
    _, traj = _profile(harbour, harbour_net, harbour_plan.xy)
    slow = ShipProfile(v_max=1.0, a_max=0.01, j_max=0.001, r_max=0.001)
    found = " ".join(verify(traj, slow, harbour))
    for word in ("speed", "acceleration", "jerk", "turn rate"):
        assert word in found


def test_dwa_reaches_the_goal_in_water(harbour, harbour_net, harbour_plan):
    xy = harbour_plan.route.xy
    lo, hi = xy.min(axis=0) - 300, xy.max(axis=0) + 300
    field = WidthField.from_network(harbour_net, window=(*lo, *hi))
    res = dwa_follow(xy, field, SHIP)
    assert res.reached, res.status
    traj = res.trajectory
    assert harbour.contains(traj.x, traj.y).all()
    clear = shapely.distance(harbour.water.boundary, shapely.points(traj.xy))
    assert clear.min() >= SHIP.min_clearance
    assert np.hypot(*(traj.xy[-1] - xy[-1])) < 40.0
    problems = verify(traj, SHIP, harbour)
    assert all("jerk" in p for p in problems)  # DWA is not jerk-limited; nothing else breaks


def test_barrass_squat_in_closed_form():
    from garsa_ompl.trajectory.squat import KNOT_MS, max_squat, squat_speed_limit

    v = 10.0 * KNOT_MS
    assert float(max_squat(np.array([v]), 0.8, np.array([0.05]))[0]) == pytest.approx(0.8)
    assert float(max_squat(np.array([v]), 0.8, np.array([0.2]))[0]) == pytest.approx(1.6)
    # the limit is the speed whose squat uses up the spare depth exactly
    depth, width = np.array([12.0, 12.0, np.nan]), np.array([500.0, 40.0, 40.0])
    lim = squat_speed_limit(depth, width, beam=20.0, draft=10.0, ukc=0.5, block_coefficient=0.8)
    sq = max_squat(lim[:2], 0.8, 20.0 * 10.0 / (width[:2] * depth[:2]))
    assert sq == pytest.approx([1.5, 1.5])
    assert lim[0] > lim[1] and np.isinf(lim[2])  # open water allows more; no depth, no limit


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-500, 500), st.floats(-500, 500)), min_size=2,
                max_size=30), st.integers(2, 400))
def test_resampling_is_shapelys_interpolation_in_linear_time(points, n):
    """polyline.resample gives shapely's line_interpolate_point points (which walk the line
    from its start for every point: quadratic on a long path, 74 of a 40 km trajectory's
    81 s)."""
    from garsa_ompl.polyline import resample

    xy = np.asarray(points, float)
    line = shapely.LineString(xy)
    if line.length == 0:
        return
    ref = shapely.get_coordinates(shapely.line_interpolate_point(
        line, np.linspace(0.0, line.length, n)))
    assert np.allclose(resample(xy, n), ref, atol=1e-6)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.floats(10, 2990), st.floats(10, 190)), min_size=1, max_size=50),
       st.floats(0.0, 120.0))
def test_keeps_agrees_with_the_exact_clearance(points, need):
    ww = Waterway.from_geometry(box(0, 0, 3000, 200).difference(box(1000, 80, 1200, 120)))
    xy = np.asarray(points, float)
    exact = ww.contains(xy[:, 0], xy[:, 1]).all() and ww.clearance(*xy.T).min() >= need
    assert ww.keeps(xy, need) == bool(exact)
