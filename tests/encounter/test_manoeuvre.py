"""Choosing a manoeuvre: the cheapest safe and lawful one, with hysteresis against dithering."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from garsa_ompl import ShipProfile
from garsa_ompl.encounter import Prediction
from garsa_ompl.encounter.manoeuvre import (
    STAND_ON_SLOW_COST,
    Judgement,
    Manoeuvre,
    Other,
    _sliding_min,
    choose,
    judge,
    judge_times,
    offset_path,
    own_positions,
    ramp_probe,
)
from garsa_ompl.polyline import arc_length


def _j(offset: float, speed: float, margin: float, lawful: bool = True) -> Judgement:
    m = Manoeuvre(offset, speed)
    cost = abs(offset) / 1000.0 + 1.5 * (1.0 - speed)
    return Judgement(m, np.zeros((2, 2)), margin, lawful, cost)


def test_the_cheapest_safe_and_lawful_candidate_wins():
    got = choose([_j(0, 1.0, -5.0), _j(100, 1.0, 40.0), _j(50, 0.6, 60.0),
                  _j(25, 1.0, 80.0, lawful=False)])
    assert got.manoeuvre == Manoeuvre(100, 1.0)


def test_a_change_must_clear_by_the_switch_margin():
    held = Manoeuvre(200, 0.6)
    cands = [_j(200, 0.6, 5.0), _j(100, 0.6, 20.0)]
    assert choose(cands, held, switch=25.0).manoeuvre == held  # 20 m is under the switch
    assert choose(cands, held, switch=10.0).manoeuvre == Manoeuvre(100, 0.6)


def test_speeding_up_again_needs_room_to_spare():
    """A ship slowed for another resumes her speed only when that clears by the switch and
    the resume margin (Rule 8(e)); slowing further needs only the switch."""
    slowed = Manoeuvre(50, 0.2)
    cands = [_j(50, 0.2, 12.0), _j(50, 1.0, 30.0), _j(50, 0.0, 15.0)]
    assert choose(cands, slowed, switch=9.5).manoeuvre == Manoeuvre(50, 1.0)
    assert choose(cands, slowed, switch=9.5, resume=37.5).manoeuvre == slowed
    cands.append(_j(50, 0.6, 50.0))
    assert choose(cands, slowed, switch=9.5, resume=37.5).manoeuvre == Manoeuvre(50, 0.6)
    # the held one no longer safe: the safest lawful, whatever its speed
    worse = [_j(50, 0.2, -3.0), _j(50, 1.0, 10.0), _j(50, 0.0, 8.0)]
    assert choose(worse, slowed, switch=9.5, resume=37.5).manoeuvre == Manoeuvre(50, 1.0)


def test_where_none_clears_the_held_one_is_kept_unless_another_is_clearly_safer():
    """No candidate clears: the safest is taken, but the manoeuvre held stays unless another
    keeps ``hold`` m more (a new offset restarts its ramp: one changed every decision is
    never sailed); without ``hold`` (in a channel, where a metre counts) the safest."""
    held = Manoeuvre(1500, 1.0)
    cands = [_j(1500, 1.0, -100.0), _j(25, 1.0, -96.0), _j(200, 0.4, -120.0)]
    assert choose(cands, held, switch=9.5, hold=7.5).manoeuvre == held
    assert choose(cands, held, switch=9.5).manoeuvre == Manoeuvre(25, 1.0)
    cands.append(_j(350, 1.0, -80.0))  # 20 m safer: taken
    assert choose(cands, held, switch=9.5, hold=7.5).manoeuvre == Manoeuvre(350, 1.0)
    # a held manoeuvre that breaks a rule is not kept for its margin
    unlawful = [_j(1500, 1.0, -90.0, lawful=False), _j(25, 1.0, -96.0)]
    assert choose(unlawful, held, switch=9.5, hold=7.5).manoeuvre == Manoeuvre(25, 1.0)


@pytest.mark.parametrize("speed", [1.0, 0.6, 0.0])
def test_a_stand_on_ship_pays_more_for_slowing_than_one_giving_way(speed):
    """Free to act, a stand-on ship alters course rather than slows: the ship giving way
    passes astern of where she would be at her speed. Each speed factor lost costs her
    STAND_ON_SLOW_COST more than it costs a ship giving way."""
    ship = ShipProfile()
    path = np.column_stack([np.arange(0.0, 8001.0, 50.0), np.zeros(161)])
    t = np.arange(0.0, 901.0, 5.0)
    far = Prediction(t, np.column_stack([np.full(len(t), 4000.0), 5000.0 + 3.0 * t]),
                     np.full(len(t), math.pi / 2), False)  # 5 km off, moving away

    def cost(situation: str) -> float:
        other = Other("B", far, 60.0, 12.0, situation, 150.0)
        j = judge(Manoeuvre(0.0, speed), path, ship, 4.0, 4.0, [other], 600.0,
                  lambda xy: np.full(len(xy), 500.0), Manoeuvre(), True)
        assert j.margin > 0.0
        return j.cost

    extra = cost("crossing-stand-on") - cost("crossing-give-way")
    assert extra == pytest.approx(STAND_ON_SLOW_COST * (1.0 - speed))


def test_where_one_ship_is_too_close_whatever_own_ship_does_the_next_decides():
    """No candidate clears and all fare alike with the closest ship (already within the
    distance kept: the least falls now, the same for every candidate): the next ship's
    margin decides, not the cost (stopping where a second ship is heading is no choice),
    and a held one is kept only while the next ship does not favour another by ``hold``."""
    m = Manoeuvre(0.0, 0.0)
    stop = Judgement(m, np.zeros((2, 2)), -170.0, True, 1.5, margins=(-170.0, -160.0, 90.0))
    aside = Judgement(Manoeuvre(200.0, 0.6), np.zeros((2, 2)), -170.0, True, 0.8,
                      margins=(-170.0, 40.0, 90.0))
    assert choose([stop, aside]).manoeuvre == Manoeuvre(200.0, 0.6)
    assert choose([stop, aside], m, switch=9.5, hold=7.5).manoeuvre == Manoeuvre(200.0, 0.6)
    near = Judgement(Manoeuvre(200.0, 0.6), np.zeros((2, 2)), -170.0, True, 0.8,
                     margins=(-170.0, -155.0, 90.0))
    assert choose([stop, near], m, switch=9.5, hold=7.5).manoeuvre == m  # 5 m: held
    assert choose([stop, near], m, switch=9.5).manoeuvre == Manoeuvre(200.0, 0.6)


def test_the_judge_reports_each_ships_margin_closest_first():
    ship = ShipProfile()
    path = np.column_stack([np.arange(0.0, 8001.0, 50.0), np.zeros(161)])
    t = np.arange(0.0, 901.0, 5.0)

    def still(x: float, y: float) -> Prediction:
        return Prediction(t, np.column_stack([np.full(len(t), x), np.full(len(t), y)]),
                          np.zeros(len(t)), False)

    others = [Other("far", still(3000.0, 900.0), 60.0, 12.0, "none", 150.0),
              Other("near", still(2000.0, 400.0), 60.0, 12.0, "none", 150.0)]
    j = judge(Manoeuvre(0.0, 1.0), path, ship, 4.0, 4.0, others, 600.0,
              lambda xy: np.full(len(xy), 500.0), Manoeuvre(), True)
    assert len(j.margins) == 2 and j.margins[0] == j.margin <= j.margins[1]
    # abeam, own ship passes the near one's beam 400 m off, its hull half a beam nearer
    want = 400.0 - 6.0 - 0.5 * ship.beam - 150.0 * 1.05
    assert j.margin == pytest.approx(want, abs=1e-6)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=200), st.integers(1, 200))
def test_sliding_min_is_the_least_of_every_window(values, k):
    a = np.array(values)
    k = min(k, len(a))
    want = np.lib.stride_tricks.sliding_window_view(a, k).min(axis=1)
    assert np.array_equal(_sliding_min(a, k), want)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.floats(-3e3, 3e3), st.floats(-3e3, 3e3)), min_size=3,
                max_size=30), st.floats(0.0, 0.9), st.floats(-300.0, 300.0),
       st.sampled_from([0.0, 25.0, -50.0, 200.0, 1500.0]), st.floats(10.0, 4000.0),
       st.floats(-1.0, 1.0), st.booleans())
def test_a_path_cut_short_is_the_whole_paths_first_points(pts, at, d0, d1, ramp, slope,
                                                         roomy):
    """The follower asks a ramp's bends of an offset path cut short (``upto``): its first
    points are the whole path's, bit for bit, as far as the ramp reaches."""
    base = np.array(pts)
    s = arc_length(base)
    if s[-1] < 1.0:
        return
    room = np.linspace(-50.0, 400.0, len(base)) if roomy else None
    s0 = at * float(s[-1])
    head = int(ramp / 5.0) + 3
    whole = offset_path(base, s, s0, d0, d1, ramp, slope, room=room)
    part = offset_path(base, s, s0, d0, d1, ramp, slope, room=room,
                       upto=head * 5.0 + ramp_probe(ramp))
    k = min(head, len(whole))
    assert np.array_equal(part[:k], whole[:k])


def test_own_ship_on_one_path_is_not_judged_by_another_paths_bends():
    """The arc lengths and bend speeds of the path last judged are kept for the next
    candidate on it: a different path (same shape, a sharp bend added) is judged on its own."""
    times = judge_times(600.0)
    assert not times.flags.writeable and judge_times(600.0) is times
    straight = np.column_stack([np.linspace(0.0, 6000.0, 61), np.zeros(61)])
    bent = straight.copy()
    bent[30:, 1] = np.linspace(0.0, 3000.0, 31)  # a 45 degree bend at 3 km
    for path in (straight, bent, straight, bent.copy()):
        got = own_positions(path, 5.0, 5.0, 0.05, times, r_max=0.002)
        fresh = own_positions(path.copy(), 5.0, 5.0, 0.05, times.copy(), r_max=0.002)
        assert np.array_equal(got, fresh)
    slow = own_positions(bent, 5.0, 5.0, 0.05, times, r_max=0.002)
    fast = own_positions(straight, 5.0, 5.0, 0.05, times, r_max=0.002)
    assert np.hypot(*slow[-1]) < np.hypot(*fast[-1]) - 100.0  # the bend slows her
