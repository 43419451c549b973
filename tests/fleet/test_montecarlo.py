"""The Monte Carlo of encounters: seeded draws (the same batch wherever it runs), every
follower judged alike, the fleet's engine running it in process and on Dask workers."""

from __future__ import annotations

import numpy as np
import pytest

from garsa_ompl import ParameterError
from garsa_ompl.encounter import cpa, velocity
from garsa_ompl.encounter.imazu import NM, OWN_START
from garsa_ompl.fleet.montecarlo import (
    draw_targets,
    encounter_tasks,
    own_ship,
    run_encounter_task,
    run_monte_carlo,
)


def test_draws_are_seeded_and_meet_own_ship_near_its_track():
    a, b = draw_targets(7), draw_targets(7)
    assert [t.position for t in a] == [t.position for t in b]
    assert 1 <= len(a) <= 3
    v = own_ship().v_max
    for seed in range(40):
        for t in draw_targets(seed):
            # if no one acts it comes within a kilometre of own ship (off the track by up to
            # 300 m, early or late by up to two minutes), 4-8 NM along its track, give or take
            d, tc = cpa(np.array(OWN_START), velocity(0.0, v), np.array([t.position]),
                        velocity(np.array([t.course]), np.array([t.speed])))
            assert d[0] < 1000.0
            assert 4 * NM - 1000.0 <= v * tc[0] <= 8 * NM + 1000.0
            assert 50.0 <= t.length <= 250.0 and t.speed > 0


def test_one_encounter_is_run_for_each_follower_and_judged():
    (task,) = encounter_tasks(1, seed=3, followers=("ruckig", "vo"), dt=10.0)
    out = run_encounter_task(task)
    assert set(out.results) == {"ruckig", "vo"} and len(out.targets) >= 1
    for r in out.results.values():
        assert r["arrived"] and r["min_distance_m"] > 0.0
        assert len(r["situations"]) == len(out.targets)


@pytest.mark.parametrize("bad", [dict(n=0), dict(n=2.5), dict(followers=("apf",)),
                                 dict(dt=0.0), dict(safe_distance=-1.0)])
def test_nonsense_batches_are_refused(bad):
    kw = dict(n=2) | bad
    with pytest.raises(ParameterError):
        encounter_tasks(**kw)


@pytest.mark.slow
def test_the_batch_on_two_dask_workers_equals_the_serial_one():
    pytest.importorskip("distributed", reason="needs the 'fleet' extra (dask.distributed)")
    tasks = encounter_tasks(2, seed=11, followers=("ruckig",), dt=20.0)
    serial = run_monte_carlo(tasks)
    dask = run_monte_carlo(tasks, workers=2)
    assert [o.index for o in dask] == [0, 1]
    def judged(outcomes):  # all but the timings
        return [{f: {k: v for k, v in r.items() if k != "cycle_p95_ms"}
                 for f, r in o.results.items()} for o in outcomes]

    assert judged(dask) == judged(serial)
