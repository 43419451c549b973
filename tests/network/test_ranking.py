"""The navigator's ranking rule (issue 33): SPI, the ship's own PIANC channel width and the
detour, on the closed-form 'safe versus short' map: a 30 m shortcut (DWC 15 m) against an
80 m wide U-shaped detour about 1.6 times as long."""

from __future__ import annotations

import math

import pytest

from garsa_ompl import ShipProfile, Waterway, assess, build_network
from garsa_ompl.errors import ParameterError
from garsa_ompl.network.ranking import explain_choice
from tests.conftest import SHORTCUT_GOAL, SHORTCUT_START, shortcut_map


@pytest.fixture(scope="module")
def net():
    return build_network(Waterway.from_geometry(shortcut_map(), "EPSG:32632"))


def _routes(net, **kw):
    res = assess(net, SHORTCUT_START, SHORTCUT_GOAL, **kw)
    short = min(range(len(res.routes)), key=lambda k: res.routes[k].min_dwc)
    return res, short


def test_a_shortcut_narrower_than_the_ships_pianc_width_ranks_after_the_detour(net):
    big = ShipProfile(beam=12.0, margin=2.0)  # PIANC half-width 17.4 m > the shortcut's 15
    res, short = _routes(net, ship=big)
    rk = res.ranking
    assert rk.pianc_xi == pytest.approx(big.pianc_xi())
    assert rk.tight[short] and not rk.tight[0] and short == len(res.routes) - 1
    # its taut length is the shortest, so the choice explains the detour against it
    assert rk.taut_m[short] < rk.taut_m[0]
    why = explain_choice(res.routes, rk, lambda xy: f"{xy[0]:.0f},{xy[1]:.0f}")
    assert why is not None and "PIANC" in why and f"route {short + 1}" in why


def test_a_ship_the_shortcut_suits_takes_it_within_the_detour_factor(net):
    small = ShipProfile(beam=6.0, margin=2.0)  # PIANC half-width 8.7 m < 15 m
    res, short = _routes(net, ship=small)
    assert short == 0 and res.ranking.reference == 0
    assert all(res.ranking.beyond(k) for k in range(1, len(res.routes)))
    assert explain_choice(res.routes, res.ranking, str) is None
    # with any detour allowed (the paper's ranking) the wide detour comes first again,
    # and the choice says how much longer it is and what it avoids
    paper, short = _routes(net, ship=small, max_detour=100.0)
    assert short != 0 and math.isinf(paper.routes[0].spi)
    why = explain_choice(paper.routes, paper.ranking, lambda xy: "there")
    assert why is not None and "longer than route" in why and "15.0 m DWC at there" in why


def test_without_a_ship_spi_ranks_and_the_detour_is_not_judged(net):
    res, short = _routes(net)
    assert math.isinf(res.routes[0].spi) and short == len(res.routes) - 1
    assert not any(res.ranking.tight) and math.isinf(res.ranking.max_detour)


def test_the_detour_factor_is_checked(net):
    for bad in (0.5, math.nan, "wide", 1e9):
        with pytest.raises(ParameterError, match="max_detour"):
            assess(net, SHORTCUT_START, SHORTCUT_GOAL, ship=ShipProfile(), max_detour=bad)
