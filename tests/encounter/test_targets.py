"""Targets: straight, along waypoints, from a later start, and recorded tracks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from garsa_ompl import ParameterError, Target
from garsa_ompl.encounter import Track
from garsa_ompl.encounter.targets import MOVED_MS, SILENCE_S


def test_a_straight_target_runs_at_its_course_and_speed():
    tg = Target("A", (100.0, 0.0), math.pi / 2, 4.0)
    st = tg.state(25.0)
    assert math.isclose(st.x, 100.0, abs_tol=1e-9) and math.isclose(st.y, 100.0)
    assert math.isclose(st.heading, math.pi / 2) and st.speed == 4.0


def test_a_target_on_waypoints_turns_at_them_and_runs_on():
    tg = Target("B", (0.0, 0.0), 0.0, 2.0, route=np.array([[100.0, 0.0], [100.0, 100.0]]))
    assert np.allclose(tg.state(25.0).xy, [50.0, 0.0])
    st = tg.state(75.0)  # 150 m: 50 m up the second leg
    assert np.allclose(st.xy, [100.0, 50.0]) and math.isclose(st.heading, math.pi / 2)
    assert np.allclose(tg.state(150.0).xy, [100.0, 200.0])  # on along the last leg


def test_a_later_start_is_off_the_scene_before():
    tg = Target("C", (0.0, 0.0), 0.0, 2.0, start_s=60.0)
    assert tg.state(59.0) is None and np.allclose(tg.state(70.0).xy, [20.0, 0.0])


def test_a_track_interpolates_between_fixes_and_ends_with_its_last():
    tr = Track("123456789", np.array([0.0, 10.0, 20.0]),
               np.array([[0.0, 0.0], [50.0, 0.0], [50.0, 50.0]]), np.array([5.0, 5.0, 5.0]),
               np.array([0.0, math.pi / 2, math.pi / 2]), np.array([np.nan, np.nan, 1.5]))
    tg = Target("123456789", (0.0, 0.0), 0.0, 5.0, track=tr)
    assert np.allclose(tg.state(5.0).xy, [25.0, 0.0]) and tg.state(5.0).heading == 0.0
    assert math.isclose(tg.state(20.0).heading, 1.5)  # the reported heading
    assert tg.state(21.0) is None and tg.ends == 20.0


def test_across_a_silence_a_ship_moves_as_she_made_good_not_as_her_last_fix_said():
    # a ferry reports 4 m/s heading east, falls silent for 300 s at her pier (60 m made
    # good, to the north), then reports again: her speed in between is 0.2 m/s, not 4
    tr = Track("211848130", np.array([0.0, 10.0, 310.0, 320.0]),
               np.array([[0.0, 0.0], [40.0, 0.0], [40.0, 60.0], [40.0, 100.0]]),
               np.array([4.0, 4.0, 4.0, 4.0]), np.zeros(4), np.zeros(4))
    quiet = tr.state(100.0)
    assert math.isclose(quiet.speed, 60.0 / 300.0) and quiet.heading == 0.0  # under MOVED_MS
    assert np.allclose(quiet.xy, [40.0, 18.0])
    assert tr.state(5.0).speed == 4.0  # between fixes 10 s apart: the reported SOG
    fast = Track("1", np.array([0.0, 120.0]), np.array([[0.0, 0.0], [0.0, 240.0]]),
                 np.array([8.0, 8.0]), np.zeros(2), np.zeros(2))
    st = fast.state(60.0)  # 2 m/s made good to the north: her course too
    assert math.isclose(st.speed, 2.0) and math.isclose(st.heading, math.pi / 2)
    assert SILENCE_S < 120.0 and MOVED_MS <= 2.0


@pytest.mark.parametrize("change", [dict(speed=-1.0), dict(length=0.0), dict(beam=math.nan),
                                    dict(course="north"), dict(start_s=-5.0)])
def test_nonsense_is_refused_by_name(change):
    with pytest.raises(ParameterError, match="target 'D'"):
        Target(**{"name": "D", "position": (0.0, 0.0), "course": 0.0, "speed": 1.0, **change})
