"""The sailed path keeps the safety GARSA assessed: a dog-leg channel and a canal with bends,
where a length-optimal path would cut the inner corners, and the trajectory after them."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from garsa_ompl import Waterway, build_network
from garsa_ompl.app.cli import main
from garsa_ompl.geometric import plan
from garsa_ompl.ship import ShipProfile
from garsa_ompl.trajectory import smooth_path

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")


SHIP = ShipProfile(beam=12.0, margin=5.0)


def _channel(centre: list[tuple[float, float]], half_width: float) -> Waterway:
    line = shapely.LineString(centre)
    water = line.buffer(half_width, cap_style="flat", join_style="mitre")
    return Waterway.from_geometry(water)


@pytest.fixture(scope="module")
def dog_leg():
    # 300 m wide: 3 km east, a right angle, 3 km north
    centre = [(0.0, 0.0), (3000.0, 0.0), (3000.0, 3000.0)]
    ww = _channel(centre, 150.0)
    return ww, build_network(ww), centre


@pytest.fixture(scope="module")
def canal():
    # 60 m wide with two 45 degree bends
    centre = [(0.0, 0.0), (1500.0, 0.0), (2500.0, 1000.0), (4000.0, 1000.0)]
    ww = _channel(centre, 30.0)
    return ww, build_network(ww), shapely.LineString(centre)


@pytest.mark.parametrize("planner", ["RRTstar", "BITstar"])
def test_dog_leg_path_keeps_its_distance_at_the_inner_corner(dog_leg, planner):
    ww, net, _ = dog_leg
    res = plan(net, (100.0, 0.0), (3000.0, 2900.0), ship=SHIP, planner=planner,
               iterations=4000)
    clear = ww.clearance(res.xy[:, 0], res.xy[:, 1])
    dense = shapely.line_interpolate_point(shapely.LineString(res.xy),
                                           np.linspace(0, 1, 2000), normalized=True)
    dense_xy = shapely.get_coordinates(dense)
    assert ww.clearance(dense_xy[:, 0], dense_xy[:, 1]).min() >= 60.0
    assert clear.min() >= 0.8 * res.c_offer
    # the inner corner is at (2850, 150): a length-optimal path passes it at the ship's 11 m
    corner = np.hypot(dense_xy[:, 0] - 2850.0, dense_xy[:, 1] - 150.0).min()
    assert corner >= 55.0
    assert res.metrics.length_m <= res.route.length + 1e-6


def test_canal_path_follows_the_centre_line(canal):
    ww, net, centre = canal
    res = plan(net, (50.0, 0.0), (3950.0, 1000.0), ship=SHIP, iterations=4000)
    dense = shapely.line_interpolate_point(shapely.LineString(res.xy),
                                           np.linspace(0, 1, 3000), normalized=True)
    off = shapely.distance(centre, dense)
    assert np.percentile(off, 95) <= 4.0 and off.max() <= 8.0
    assert res.metrics.min_clearance_m >= 0.8 * res.c_offer


def test_trajectory_keeps_the_path_clearance(dog_leg):
    ww, net, _ = dog_leg
    res = plan(net, (100.0, 0.0), (3000.0, 2900.0), ship=SHIP, iterations=3000)
    need = max(SHIP.min_clearance, res.metrics.min_clearance_m - 1.0)
    smooth = smooth_path(ww, res.xy, need)
    c = ww.clearance(smooth.xy[:, 0], smooth.xy[:, 1])
    assert c.min() >= res.metrics.min_clearance_m - 1.0 - 1e-6


def test_a_goal_far_off_the_ridge_is_inside_the_corridor():
    """A goal 600 m off the ridge of a wide strait: the corridor covers its whole straight
    attachment (its discs once sat on the route's vertices only, leaving a gap there that no
    planner could cross)."""
    ww = Waterway.from_geometry(shapely.box(0, 0, 4000, 1400))
    net = build_network(ww)
    res = plan(net, (300.0, 700.0), (2000.0, 1300.0), iterations=2000, seed=4)
    assert res.corridor is not None
    gap = shapely.LineString([res.route.xy[-2], res.route.xy[-1]])
    assert res.route.xy[-2][1] < 800 and gap.length > 450  # the straight attachment
    assert res.corridor.polygon().buffer(1e-6).contains(gap)
    assert res.metrics.min_clearance_m >= res.required_clearance


@pytest.fixture(scope="module")
def harbour_points(harbour):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    return tuple(s), tuple(g)


def test_iterations_and_time_both_bound_the_solve(harbour_net, harbour_points):
    s, g = harbour_points
    res = plan(harbour_net, s, g, iterations=10**8, time_limit=0.3)
    assert res.solve_time_s < 1.5  # the time limit ended it, not the 1e8 iterations


@pytest.mark.parametrize("xi", ["1", "0.1"])
def test_a_tiny_xi_plans(capsys, xi):
    """Item 3: the corridor discs' cap fell below the half beam and left no corridor."""
    assert main(["plan", "--xi", xi, "--iterations", "300", "--seed", "1"]) == 0


def test_a_seeded_request_is_reproducible_in_one_process(harbour_net, harbour):
    """Item 14: OMPL's seed took effect once per process."""
    from garsa_ompl import PlanRequest, plan, plan_request

    s, g = (tuple(p) for p in harbour.to_local(np.array([harbour.default_start,
                                                        harbour.default_goal])))
    first = plan(harbour_net, s, g, iterations=2000, seed=11)
    other = plan(harbour_net, s, g, iterations=2000, seed=12)
    again = plan_request(harbour_net, PlanRequest(s, g, iterations=2000, seed=11))
    assert np.array_equal(first.xy, again.xy) and first.vertices == again.vertices
    assert not np.array_equal(first.xy, other.xy) or first.vertices != other.vertices
