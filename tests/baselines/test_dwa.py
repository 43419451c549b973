"""The paper's DWA baseline: it decides at its own control period whatever the sample step."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")


def test_dwa_decides_at_its_own_period_whatever_the_sample_step(harbour_net, harbour):
    """Item 6: the DWA's time grew as 1/dt^2; it now decides every 0.5 s at least and a
    finer --dt only samples the same trajectory more densely."""
    from garsa_ompl.baselines import dwa_follow
    from garsa_ompl.field.width_field import WidthField
    from garsa_ompl.ship import ShipProfile

    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    route = np.array([s, (s + g) / 2 + (0.0, 40.0), g])
    field = WidthField.from_network(harbour_net, res=5.0)
    coarse = dwa_follow(route, field, ShipProfile(), dt=0.5, max_steps=400).trajectory
    fine = dwa_follow(route, field, ShipProfile(), dt=0.05, max_steps=400).trajectory
    assert np.allclose(np.diff(fine.t), 0.05) and len(fine.t) > 9 * len(coarse.t)
    at = coarse.t[coarse.t <= fine.t[-1]]
    assert np.allclose(np.interp(at, fine.t, fine.x), np.interp(at, coarse.t, coarse.x))
    assert np.allclose(np.interp(at, fine.t, fine.y), np.interp(at, coarse.t, coarse.y))
