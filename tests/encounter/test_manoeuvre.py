"""Choosing a manoeuvre: the cheapest safe and lawful one, with hysteresis against dithering."""

from __future__ import annotations

import numpy as np

from garsa_ompl.encounter.manoeuvre import Judgement, Manoeuvre, choose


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
