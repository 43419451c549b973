"""COLREG situations: the sector limits at their closed-form boundaries, and the symmetries of
the Rules (property tests): the frame does not matter, a mirror swaps give-way and stand-on,
and the two ships agree on head-on and on who is overtaking."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from garsa_ompl.encounter import RULE_OF, SITUATIONS, imazu_case, situation
from garsa_ompl.encounter.colreg import ABAFT_DEG, HEAD_ON_DOUBT_DEG, channel_situation
from garsa_ompl.encounter.cpa import relative_bearing
from garsa_ompl.encounter.imazu import OWN_START


def _scene(bearing_deg: float, other_rel_course_deg: float, r: float = 2000.0):
    """Own ship at the origin heading east; the other at relative bearing ``bearing_deg``
    (clockwise from own bow) heading ``other_rel_course_deg`` clockwise from own course."""
    b = math.radians(-bearing_deg)
    return (np.zeros(2), 0.0, np.array([r * math.cos(b), r * math.sin(b)]),
            -math.radians(other_rel_course_deg))


@pytest.mark.parametrize("bearing, course, expected", [
    (0.0, 180.0, "head-on"),
    (6.0 - 0.5, 180.0, "head-on"),   # nearly ahead: deemed head-on (Rule 14(b))
    # fine on the bow, nearly reciprocal: in doubt, head-on (Rule 14(c)), on either bow
    (10.0, 180.0, "head-on"),
    (350.0, 175.0, "head-on"),
    (HEAD_ON_DOUBT_DEG + 1.0, 180.0, "crossing-give-way"),   # on the starboard bow
    (360.0 - HEAD_ON_DOUBT_DEG - 1.0, 180.0, "crossing-stand-on"),  # on the port bow
    (10.0, 230.0, "crossing-give-way"),  # fine on the bow but crossing at 50 deg
    (90.0, 270.0, "crossing-give-way"),    # from starboard, heading across own bow
    (270.0, 90.0, "crossing-stand-on"),    # from port
    (ABAFT_DEG - 1.0, 300.0, "crossing-give-way"),
    (ABAFT_DEG + 1.0, 0.0, "overtaken"),   # coming up from abaft the beam
    (180.0, 0.0, "overtaken"),
    (0.0, 0.0, "overtaking"),              # own comes up on a ship dead ahead
])
def test_sector_limits(bearing, course, expected):
    assert situation(*_scene(bearing, course)) == expected
    assert expected in SITUATIONS and expected in RULE_OF


def test_the_four_single_target_imazu_cases_are_the_four_situations():
    own = np.array(OWN_START)
    found = [situation(own, 0.0, np.array(tg.position), tg.course)
             for case in (1, 2, 3, 4) for tg in imazu_case(case)]
    assert found == ["head-on", "crossing-give-way", "overtaking", "crossing-stand-on"]


pos = st.floats(-3000, 3000)
#: the bearings where a situation's sector ends (deg)
EDGES = (0.0, HEAD_ON_DOUBT_DEG, 360 - HEAD_ON_DOUBT_DEG, ABAFT_DEG, 360 - ABAFT_DEG, 360.0)
ang = st.floats(-math.pi, math.pi)


def _seen(own, oh, other):
    return float(relative_bearing(own, oh, other[None, :])[0])


@settings(max_examples=300, deadline=None)
@given(pos, pos, ang, pos, pos, ang, ang, pos, pos)
def test_the_frame_does_not_matter(x1, y1, h1, x2, y2, h2, rot, dx, dy):
    own, other = np.array([x1, y1]), np.array([x2, y2])
    assume(np.hypot(*(other - own)) > 10.0)
    c, s = math.cos(rot), math.sin(rot)
    R = np.array([[c, -s], [s, c]])
    base = situation(own, h1, other, h2)
    # away from the sector edges, where rounding could tip it
    for b in (_seen(own, h1, other), _seen(other, h2, own)):
        for edge in EDGES:
            assume(abs(b - edge) > 1e-6)
    moved = situation(R @ own + [dx, dy], h1 + rot, R @ other + [dx, dy], h2 + rot)
    assert moved == base


@settings(max_examples=300, deadline=None)
@given(pos, pos, ang, pos, pos, ang)
def test_a_mirror_swaps_give_way_and_stand_on(x1, y1, h1, x2, y2, h2):
    own, other = np.array([x1, y1]), np.array([x2, y2])
    assume(np.hypot(*(other - own)) > 10.0)
    for b in (_seen(own, h1, other), _seen(other, h2, own)):
        for edge in EDGES:
            assume(abs(b - edge) > 1e-6)
    flip = np.array([1.0, -1.0])
    base = situation(own, h1, other, h2)
    mirrored = situation(own * flip, -h1, other * flip, -h2)
    swap = {"crossing-give-way": "crossing-stand-on", "crossing-stand-on": "crossing-give-way"}
    assert mirrored == swap.get(base, base)


@settings(max_examples=300, deadline=None)
@given(pos, pos, ang, pos, pos, ang)
def test_both_ships_agree_on_head_on_and_on_who_overtakes(x1, y1, h1, x2, y2, h2):
    own, other = np.array([x1, y1]), np.array([x2, y2])
    assume(np.hypot(*(other - own)) > 10.0)
    mine, theirs = situation(own, h1, other, h2), situation(other, h2, own, h1)
    seen, seen_by = _seen(own, h1, other), _seen(other, h2, own)
    both_abaft = all(ABAFT_DEG < b < 360 - ABAFT_DEG for b in (seen, seen_by))
    assume(not both_abaft)  # sterns to each other: drawing apart, no encounter
    if mine == "head-on":
        assert theirs == "head-on"
    if mine == "overtaking":
        assert theirs == "overtaken"
    if mine == "overtaken":
        assert theirs == "overtaking"
    if mine == "crossing-give-way" and theirs.startswith("crossing"):
        # the other sees own ship on its port side, or both on their starboard bows
        assert theirs == "crossing-stand-on" or seen_by < ABAFT_DEG


def test_in_a_channel_bends_do_not_make_a_crossing():
    # courses 160 deg apart in a bend: a meeting (head-on), not a crossing
    assert channel_situation("crossing-give-way", 0.0, math.radians(160)) == "head-on"
    # one coming up along the channel on the other: the one astern overtakes
    ahead = channel_situation("crossing-stand-on", 0.0, math.radians(20), np.zeros(2),
                              np.array([500.0, 50.0]))
    astern = channel_situation("crossing-stand-on", 0.0, math.radians(20), np.zeros(2),
                               np.array([-500.0, 50.0]))
    assert (ahead, astern) == ("overtaking", "overtaken")
    assert channel_situation("crossing-give-way", 0.0, math.radians(90)) == "crossing-give-way"
