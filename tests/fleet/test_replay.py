"""Own ship as a real ship: where its passage starts and ends on the real track (closed form
on a rectangle of water), its size and speed from the real ship, the replay's safe distance,
and a day's study that loses no row when a worker is killed."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from garsa_ompl import PointError, ShipProfile
from garsa_ompl.encounter import KN
from garsa_ompl.encounter.real import end_need, passage_ends
from garsa_ompl.encounter.targets import Track
from garsa_ompl.fleet.replay import own_ship, replay_safe_distance
from garsa_ompl.io.ais import Trip
from garsa_ompl.io.ais_read import AisStatic
from garsa_ompl.water.waterway import Waterway

from .killed import run_killing_a_worker

#: 1000 x 200 m of water: a point's clearance is its distance to the nearest side.
BASIN = Waterway.from_geometry(shapely.box(0.0, 0.0, 1000.0, 200.0), "EPSG:32632")


def _track(x: np.ndarray, sog: float = 3.0) -> Track:
    n = len(x)
    return Track("211000001", np.arange(n) * 10.0, np.column_stack([x, np.full(n, 100.0)]),
                 np.full(n, sog), np.zeros(n), np.full(n, np.nan), np.zeros(n, np.int64))


def test_the_passage_leaves_and_arrives_along_the_real_track():
    ship = ShipProfile(beam=12.0, margin=5.0)
    need = end_need(ship)
    assert need >= ship.min_clearance + 10.0  # the field's tolerance at both ends
    x = np.arange(10.0, 1000.0, 10.0)  # from 10 m off the quay to 10 m off the far end
    ends = passage_ends(_track(x), BASIN, ship, depart=0.0)
    first = np.ceil(need / 10.0) * 10.0  # the first fix need m from the end of the basin
    assert ends.start == (first, 100.0) and ends.goal == (1000.0 - first, 100.0)
    assert ends.lead_in_m == pytest.approx(first - 10.0)
    assert ends.lead_out_m == pytest.approx(first - 10.0)
    assert ends.t_start == pytest.approx((first - 10.0) / 10.0 * 10.0)
    # departing later: from the ship's position then (interpolated), not from the quay
    later = passage_ends(_track(x), BASIN, ship, depart=205.0)
    assert later.start[0] == pytest.approx(220.0) and later.lead_in_m == pytest.approx(5.0)


def test_a_track_that_never_has_the_clearance_is_refused_by_name():
    broad = ShipProfile(beam=150.0, margin=5.0)  # needs 80 m + 10 m; the most is 100 m
    x = np.arange(10.0, 1000.0, 10.0)
    with pytest.raises(PointError, match="211000001's track never keeps .* from the shore"):
        passage_ends(_track(x), BASIN, ShipProfile(beam=190.0), 0.0)
    assert passage_ends(_track(x), BASIN, broad, 0.0).lead_in_m > 0.0


def test_own_ship_takes_the_real_ships_size_and_speed_unless_given():
    n = 30
    sog = np.r_[np.zeros(5), np.full(20, 5.0 * KN), np.zeros(5)].astype(np.float32)
    fixes = Track("211000001", np.arange(n) * 10.0, np.column_stack([np.arange(n) * 25.0,
                                                                     np.zeros(n)]),
                  sog, np.zeros(n, np.float32), np.full(n, np.nan, np.float32),
                  np.zeros(n, np.int8))
    moored = np.r_[np.ones(5, bool), np.zeros(20, bool), np.ones(5, bool)]
    trip = Trip(211000001, fixes, moored, AisStatic(length=150.0, beam=22.0, draught=7.0))
    assert trip.underway == (5, 24)
    ship = own_ship(trip, ShipProfile())
    assert (ship.length, ship.beam) == (150.0, 22.0)
    assert ship.v_max == pytest.approx(5.0 * KN, rel=1e-6)  # the median under way, not 0
    mine = own_ship(trip, ShipProfile(), length=90.0, beam=14.0, speed_kn=8.0)
    assert (mine.length, mine.beam, mine.v_max) == (90.0, 14.0, pytest.approx(8.0 * KN))
    assert replay_safe_distance(243.0) == 150.0 and replay_safe_distance(60.0) == 90.0
    assert replay_safe_distance(10.0) == 30.0


@pytest.mark.slow
def test_a_worker_killed_mid_study_loses_no_row(tmp_path):
    pytest.importorskip("distributed", reason="the fleet extra runs on Dask")
    pytest.importorskip("pyais", reason="the tests' AIS files are written with pyais")
    from garsa_ompl.fleet.replay import ReplayTask, run_replay_task
    from garsa_ompl.fleet.study import StudyMap
    from tests.app.channel import CHANNEL
    from tests.app.test_encounter_ais import STATIC, _ridge_tracks
    from tests.io import ais_files

    day = ais_files.marinecadastre(tmp_path / "day.csv",
                                   ais_files.as_received(_ridge_tracks()), STATIC)
    settings = (("dt", 5.0), ("horizon", 600.0), ("max_time", None), ("safe_distance", None))
    tasks = [ReplayTask(k, StudyMap((str(CHANNEL),)), str(day), trip, ShipProfile(),
                        "ruckig", settings, (("iterations", 800), ("seed", 1), ("xi", 30.0)))
             for k, trip in enumerate(["211000010", "211000020", "211000010"])]
    serial = [run_replay_task(t).row for t in tasks[:2]]
    results = run_killing_a_worker(tasks, run_replay_task, 1 << 30)

    def rows(rs):
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in rs]

    assert rows([r.row for r in results]) == rows(serial) + rows(serial[:1])
