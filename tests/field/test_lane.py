"""Starboard keeping in narrow channels (issue 15, part 4; COLREG Rule 9) on the bundled
two-way channel: an 80 m channel with an S bend between two basins."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")

from garsa_ompl.app.cli import main
from garsa_ompl.errors import ParameterError
from garsa_ompl.field.lane import starboard_distance, starboard_line
from garsa_ompl.geometric import plan
from garsa_ompl.io import read_map
from garsa_ompl.io.bundled import bundled_map
from garsa_ompl.network.graph import build_network

E0, N0 = 560_000.0, 5_930_000.0
#: The channel's own axis (west to east) and half width, as maps/make_harbour.py draws it.
AXIS = shapely.LineString(np.array([(400, 300), (1400, 300), (1900, 700), (2400, 700),
                                    (3400, 700)], float) + (E0, N0))
HALF_WIDTH = 40.0


@pytest.fixture(scope="module")
def channel():
    ww = read_map(bundled_map("channel.geojson"))
    return ww, build_network(ww)


def _sides(xy: np.ndarray, step: float = 2.0) -> np.ndarray:
    """Signed offset (m) of path samples in the channel from its axis, positive to the right
    of the axis's west-to-east direction; samples within 100 m of the channel's mouths are
    left out (the path turns in and out of the basins there)."""
    line = shapely.LineString(xy)
    pts = shapely.line_interpolate_point(line, np.arange(0.0, line.length, step))
    t = shapely.line_locate_point(AXIS, pts)
    keep = (t > 100.0) & (t < AXIS.length - 100.0)
    pts, t = pts[keep], t[keep]
    q = shapely.get_coordinates(shapely.line_interpolate_point(AXIS, t))
    ahead = shapely.get_coordinates(shapely.line_interpolate_point(AXIS, t + 1.0))
    behind = shapely.get_coordinates(shapely.line_interpolate_point(AXIS, t - 1.0))
    tangent = ahead - behind
    tangent /= np.hypot(tangent[:, 0], tangent[:, 1])[:, None]
    p = shapely.get_coordinates(pts) - q
    return -(tangent[:, 0] * p[:, 1] - tangent[:, 1] * p[:, 0])


@pytest.mark.parametrize("reverse", [False, True])
def test_starboard_keeping_both_ways(channel, reverse):
    ww, net = channel
    a, b = ww.default_start, ww.default_goal
    if reverse:
        a, b = b, a
    res = plan(net, a, b, iterations=4000, seed=7, lane="starboard")
    side = _sides(res.xy) * (-1.0 if reverse else 1.0)  # > 0: starboard of the ship
    assert len(side) > 1000
    assert np.mean(side > 0) >= 0.9
    # the target is the starboard half's centre line, W / 2 = 20 m off the axis
    assert abs(float(np.median(side)) - HALF_WIDTH / 2) < 8.0
    # what the route offers is its starboard half, and the path keeps its share of it
    assert res.c_offer == pytest.approx(HALF_WIDTH / 2, abs=1.0)
    assert res.metrics.min_clearance_m >= res.required_clearance
    assert res.starboard_share is not None and res.starboard_share >= 0.9


def test_centre_lane_keeps_the_middle(channel):
    ww, net = channel
    res = plan(net, ww.default_start, ww.default_goal, iterations=4000, seed=7)
    side = _sides(res.xy)
    assert float(np.median(np.abs(side))) < 8.0
    assert res.starboard_share is None


def test_starboard_distance_sign_and_reach():
    line = np.column_stack([np.linspace(0, 1000, 201), np.zeros(201)])  # heading east
    width = np.r_[np.full(100, 30.0), np.full(101, 100.0)]  # narrow, then wide
    d = starboard_distance(line, width, 70.0, np.array([[200, -10], [200, 12], [800, -10]]))
    assert d[0] == pytest.approx(10.0) and d[1] == pytest.approx(-12.0)
    assert np.isinf(d[2])  # the lane applies only where the cross-section is narrow
    moved = starboard_line(line, width, 70.0, keep_clear=0.0)
    assert moved[50, 1] == pytest.approx(-15.0) and moved[150, 1] == 0.0
    assert moved[0, 1] == 0.0  # the ends stay put
    tight = starboard_line(line, width, 70.0, keep_clear=20.0)
    assert tight[50, 1] == pytest.approx(-10.0)  # no nearer the shore than keep_clear


def test_lane_parameters_are_checked(channel):
    ww, net = channel
    with pytest.raises(ParameterError, match="lane must be one of"):
        plan(net, ww.default_start, ww.default_goal, lane="port")
    with pytest.raises(ParameterError, match="needs the dwc objective"):
        plan(net, ww.default_start, ww.default_goal, lane="starboard", objective="length")


def test_cli_lane_starboard(tmp_path, capsys):
    out = tmp_path / "plan.json"
    chart = str(bundled_map("channel.geojson"))
    assert main(["plan", chart, "--lane", "starboard", "--iterations", "3000", "--seed", "2",
                 "--json", str(out)]) == 0
    assert "lies on its starboard half" in capsys.readouterr().out
    rec = json.loads(out.read_text())
    assert rec["path"]["lane"] == "starboard"
    assert rec["path"]["starboard_share"] >= 0.9
    with pytest.raises(SystemExit) as exc:
        main(["plan", chart, "--lane", "port"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "invalid choice" in err


def test_objective_prefers_the_starboard_half(channel):
    """Under the lane's clearance the DWC objective ranks the starboard half's centre line
    below the route's own line and below the port half's centre line (the planner's pull,
    independent of the lane's own candidate path)."""
    from ompl import base as ob

    from garsa_ompl.base import bounded, make_objective
    from garsa_ompl.field.corridor import CorridorDiscs
    from garsa_ompl.field.lane import starboard_clearance
    from garsa_ompl.field.width_field import WidthField
    from garsa_ompl.network.routes import assess

    ww, net = channel
    route = assess(net, ww.default_start, ww.default_goal).routes[0]
    discs = CorridorDiscs.of_route(route.xy, route.width, 6.0, 280.0, 2.0)
    field = WidthField.from_network(net, res=2.0, corridor=discs)
    space = ob.RealVectorStateSpace(2)
    bounded(space, field, 1.0)
    si = ob.SpaceInformation(space)
    lane = starboard_clearance(field, route.xy, route.width, 70.0)
    objective = make_objective("dwc", si, field, xi=70.0, clearance=lane)
    starboard = starboard_line(route.xy, route.width, 70.0)
    port = 2 * route.xy - starboard  # mirrored across the route's line
    cost = {name: objective.path_cost(xy) for name, xy in
            (("starboard", starboard), ("centre", route.xy), ("port", port))}
    assert cost["starboard"] < cost["centre"] < cost["port"]
    plain = make_objective("dwc", si, field, xi=70.0)
    assert plain.path_cost(route.xy) < plain.path_cost(starboard)  # the paper's ranking
