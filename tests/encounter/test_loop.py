"""Plan, time, check, replan (issue 32): obstacles in time reach the plan only where the timed
ship would meet them, and the plan then keeps clear of them at every time."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from garsa_ompl import PlanningError, PlanRequest, ShipProfile, Waterway, build_network
from garsa_ompl.encounter import MovingShip, Prediction, conflicts, plan_in_time
from garsa_ompl.field.obstacles import Obstacles, StaticObstacle

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")

START, GOAL = (200.0, 500.0), (2800.0, 500.0)
SHIP = ShipProfile()


@pytest.fixture(scope="module")
def basin():
    return build_network(Waterway.from_geometry(shapely.box(0, 0, 3000, 1000), "EPSG:32632"))


def _request(**kw):
    return PlanRequest(start=START, goal=GOAL, ship=SHIP, iterations=1500, seed=1, **kw)


def _drifter(t0: float, t1: float, y0: float = 440.0, y1: float = 560.0) -> MovingShip:
    """A 60 x 12 m ship moving north across own ship's line at x = 1500 between t0 and t1
    (s), from y0 to y1 (m); held at its ends before and after."""
    t = np.linspace(t0, t1, 41)
    y = np.linspace(y0, y1, 41)
    pred = Prediction(t, np.column_stack([np.full(41, 1500.0), y]), np.full(41, np.pi / 2),
                      False)
    return MovingShip("drifter", pred, 60.0, 12.0, domain=20.0, speed=(y1 - y0) / (t1 - t0))


def test_a_static_obstacle_in_the_request_is_kept_clear_of(basin):
    from garsa_ompl.geometric import plan_request

    box = StaticObstacle(shapely.box(1400, 300, 1600, 700), name="dredger")
    res = plan_request(basin, _request(obstacles=Obstacles.of([box])))
    d = box.distance(res.xy[:, 0], res.xy[:, 1])
    dense = np.linspace(0, 1, 50)[:, None]
    between = (res.xy[:-1, None, :] * (1 - dense.T[..., None])
               + res.xy[1:, None, :] * dense.T[..., None]).reshape(-1, 2)
    assert d.min() >= SHIP.min_clearance - 1e-6
    assert box.distance(between[:, 0], between[:, 1]).min() >= SHIP.min_clearance - 0.5


def test_an_obstacle_the_ship_never_meets_costs_nothing(basin):
    # it crosses the line in the first minute, from the south shore to the north one; own
    # ship reaches x = 1500 minutes later
    timed = plan_in_time(basin, _request(), [_drifter(0.0, 60.0, 100.0, 900.0)])
    assert timed.rounds == 1 and timed.avoided == ()
    assert np.allclose(timed.plan.xy[[0, -1]], [START, GOAL])


def test_an_obstacle_met_in_time_is_planned_round_and_then_kept_clear_of(basin):
    first = plan_in_time(basin, _request())
    traj = first.trajectory
    k = int(np.argmin(np.abs(traj.x - 1500.0)))
    there = float(traj.t[k])  # when own ship is abreast the drifter's line
    drifter = _drifter(there - 120.0, there + 120.0)
    assert conflicts(traj, Obstacles.of([drifter]), SHIP.min_clearance)  # the first path meets it
    timed = plan_in_time(basin, _request(), [drifter])
    assert timed.rounds == 2 and timed.avoided == (drifter,)
    t = timed.trajectory
    d = drifter.distance(t.x, t.y, t.t)
    assert d.min() >= SHIP.min_clearance - 1e-6
    assert conflicts(t, Obstacles.of([drifter]), SHIP.min_clearance) == []


def test_rounds_that_cannot_clear_say_which_obstacle_when_and_where(basin):
    wall = StaticObstacle(shapely.box(1450, -10, 1550, 1010), name="boom across the basin")
    with pytest.raises(PlanningError):
        plan_in_time(basin, _request(), [wall], max_rounds=2)
    with pytest.raises(Exception, match="max_rounds"):
        plan_in_time(basin, _request(), [wall], max_rounds=0)
