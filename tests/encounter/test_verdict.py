"""The least distance past a run's ends: what own ship did, not where its start put it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from garsa_ompl.encounter.verdict import PAST_ENDS_TOL_M, past_ends


def test_a_ship_moored_beside_the_berth_is_not_counted():
    # own ship leaves 33 m from her and opens the distance all the way
    assert past_ends(np.array([33.0, 34.0, 40.0, 80.0, 300.0])) == math.inf
    # and one beside the goal's berth, met on the way in
    assert past_ends(np.array([900.0, 400.0, 120.0, 60.0, 45.0])) == math.inf


def test_coming_nearer_than_the_ends_is_counted():
    # the stern swinging towards her while own ship turns off the berth
    assert past_ends(np.array([36.0, 35.0, 33.0, 40.0, 300.0])) == pytest.approx(33.0)
    # a ship met on the way, away from both ends
    assert past_ends(np.array([2000.0, 600.0, 90.0, 700.0, 1800.0])) == pytest.approx(90.0)
    # within the tolerance of an end is the end's own distance
    assert past_ends(np.array([36.0, 36.0 - 0.5 * PAST_ENDS_TOL_M, 50.0])) == math.inf


def test_a_ship_not_on_the_scene_at_an_end_imposes_nothing():
    # seen only in between (inf at both ends): her least counts
    assert past_ends(np.array([math.inf, 500.0, 70.0, 300.0, math.inf])) == pytest.approx(70.0)
    assert past_ends(np.array([10.0, 20.0])) == math.inf  # no samples in between
