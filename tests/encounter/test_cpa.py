"""CPA and TCPA against closed forms and against brute force (hypothesis)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from garsa_ompl.encounter import cpa, relative_bearing, velocity

coord = st.floats(-5000, 5000)
# a speed is nil or at least a micrometre a second (AIS resolves 5 cm/s): squared, a speed
# of 1e-162 m/s is nothing, and frames would differ on whether such a ship moves
speed = st.one_of(st.just(0.0), st.floats(1e-6, 15))
angle = st.floats(-math.pi, math.pi)


def test_reciprocal_courses_meet_at_their_lateral_offset_after_the_closing_time():
    # own at the origin heading east at 5 m/s; the other 4000 m ahead, 300 m to the north,
    # heading west at 3 m/s: closest at 300 m after 4000 / 8 s
    d, t = cpa(np.zeros(2), velocity(0.0, 5.0), np.array([[4000.0, 300.0]]),
               velocity(np.array([math.pi]), np.array([3.0])))
    assert math.isclose(d[0], 300.0, abs_tol=1e-6)
    assert math.isclose(t[0], 500.0, rel_tol=1e-9)


def test_crossing_at_right_angles_closed_form():
    # both 1000 m from the crossing point at 5 m/s: they meet there, CPA 0 at 200 s
    d, t = cpa(np.array([-1000.0, 0.0]), velocity(0.0, 5.0), np.array([[0.0, -1000.0]]),
               velocity(np.array([math.pi / 2]), np.array([5.0])))
    assert math.isclose(d[0], 0.0, abs_tol=1e-6) and math.isclose(t[0], 200.0)


def test_ships_at_the_same_velocity_keep_their_distance():
    d, t = cpa(np.zeros(2), velocity(0.3, 4.0), np.array([[30.0, 40.0]]),
               velocity(np.array([0.3]), np.array([4.0])))
    assert math.isclose(d[0], 50.0) and t[0] == 0.0


def test_closing_at_a_micrometre_a_second_still_meets():
    # a relative speed far below any threshold a navigator would set, far above the
    # velocities' rounding: the ships still meet, 1000 m apart, in 1e9 s
    d, t = cpa(np.zeros(2), np.array([5.0, 0.0]), np.array([[1000.0, 0.0]]),
               np.array([[5.0 - 1e-6, 0.0]]))
    assert math.isclose(t[0], 1e9, rel_tol=1e-6) and d[0] < 1e-3


def test_a_past_closest_point_has_negative_tcpa():
    d, t = cpa(np.zeros(2), velocity(0.0, 5.0), np.array([[-500.0, 100.0]]),
               velocity(np.array([math.pi]), np.array([5.0])))
    assert t[0] < 0 and math.isclose(d[0], 100.0, abs_tol=1e-9)


@settings(max_examples=200, deadline=None)
@given(coord, coord, angle, speed, coord, coord, angle, speed)
def test_cpa_is_the_least_distance_over_time(x1, y1, h1, v1, x2, y2, h2, v2):
    p1, p2 = np.array([x1, y1]), np.array([[x2, y2]])
    u1, u2 = velocity(h1, v1), velocity(np.array([h2]), np.array([v2]))
    d, t = cpa(p1, u1, p2, u2)
    times = np.linspace(-4000.0, 4000.0, 16001)
    gap = np.hypot(*((p2[0] + np.outer(times, u2[0])) - (p1 + np.outer(times, u1))).T)
    # never closer than the CPA, and at the TCPA exactly the CPA
    assert gap.min() >= d[0] - 1e-6 * max(1.0, d[0])
    a, b = p1 + t[0] * u1, p2[0] + t[0] * u2[0]
    at = np.hypot(*(b - a))
    # the positions at a TCPA far ahead (ships on all but parallel courses) are large
    # numbers: their difference carries their rounding, not the CPA's
    size = float(max(np.abs(a).max(), np.abs(b).max()))
    assert math.isclose(at, d[0], rel_tol=1e-9, abs_tol=1e-6 + 1e-14 * size)


@settings(max_examples=100, deadline=None)
@given(coord, coord, angle, speed, coord, coord, angle, speed, angle, coord, coord)
# headings 2e-39 rad apart: a relative speed of 2e-39 m/s in one frame, none in the turned
# one (1 + 2e-39 rounds to 1); it is rounding, not motion, in both
@example(0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 2.340132258412102e-39, 1.0, 1.0, 0.0, 0.0)
@example(0.0, 0.0, 0.0, 1.0, 2187.0, 1.0, 2.340132258412102e-39, 1.0, 1.0, 0.0, 0.0)
# headings 8.7e-10 rad apart: a relative speed of 8.7e-10 m/s, which the turned frame's
# rounding of each velocity (~1e-16 m/s) turns by ~1e-7 rad: 223 m abeam the CPA moves by
# 1e-5 m, 1 m abeam the TCPA by 52 s (the bound below)
@example(0.0, 223.0, 0.0, 1.0, 0.0, 0.0, 8.698018042723957e-10, 1.0, 1.0, 0.0, 0.0)
@example(0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 8.698018042723957e-10, 1.0, 1.0, 0.0, 0.0)
def test_cpa_does_not_depend_on_the_frame(x1, y1, h1, v1, x2, y2, h2, v2, rot, dx, dy):
    def turned(p):
        c, s = math.cos(rot), math.sin(rot)
        p = np.asarray(p, float)
        return np.stack([c * p[..., 0] - s * p[..., 1], s * p[..., 0] + c * p[..., 1]], -1)
    a = cpa(np.array([x1, y1]), velocity(h1, v1), np.array([[x2, y2]]),
            velocity(np.array([h2]), np.array([v2])))
    b = cpa(turned([x1, y1]) + [dx, dy], velocity(h1 + rot, v1),
            turned(np.array([[x2, y2]])) + [dx, dy],
            velocity(np.array([h2 + rot]), np.array([v2])))
    # both are computed from rounded numbers, and a nearly nil relative velocity dv magnifies
    # the rounding: turning the frame rounds each velocity by e (a few units in the last place
    # of the speed, more for larger angles), which moves the TCPA = -(dp . dv) / |dv|^2 by up
    # to 3 |dp| e / |dv|^2 and the CPA by up to 4 |dp| e / |dv|; and it rounds the positions
    # (by ~1e-16 of their size), which moves the TCPA by up to that over |dv|
    dv = float(np.hypot(*(velocity(h2, v2) - velocity(h1, v1))))
    dp = math.hypot(x2 - x1, y2 - y1)
    e = 1e-15 * max(v1, v2) * (1.0 + abs(rot) + max(abs(h1), abs(h2)))
    size = max(abs(x1), abs(y1), abs(x2), abs(y2), abs(dx), abs(dy), 1.0)
    near = 4.0 * dp * e / dv if dv > 0.0 else 0.0
    if math.isfinite(near):  # (else the closest point is beyond what doubles resolve)
        assert np.allclose(a[0], b[0], rtol=1e-7, atol=1e-5 + near)
    slack = 1e-4 + (8e-16 * size / dv + 3.0 * (dp * e / dv) / dv if dv > 0.0 else 0.0)
    assert abs(a[1][0] - b[1][0]) <= slack + 1e-6 * abs(b[1][0])


def test_relative_bearing_is_clockwise_from_the_bow():
    # own heading north (pi/2): east is 90 deg to starboard, west 270, dead astern 180
    b = relative_bearing(np.zeros(2), math.pi / 2,
                         np.array([[0.0, 10.0], [10.0, 0.0], [0.0, -10.0], [-10.0, 0.0]]))
    assert np.allclose(b, [0.0, 90.0, 180.0, 270.0])
