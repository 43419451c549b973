"""Traffic separation schemes (issue 15, part 3; COLREG Rule 10): one-way lanes, separation
zones crossed at right angles, on a two-lane scheme of our own and on the Tacoma chart."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import box, mapping

from garsa_ompl import build_network
from garsa_ompl.app.cli import main
from garsa_ompl.base import ClearanceMotionValidator
from garsa_ompl.errors import MapError, NoRouteError, PointError
from garsa_ompl.field.width_field import WidthField
from garsa_ompl.geometric import plan
from garsa_ompl.geometric.setup import PlanningSetup
from garsa_ompl.io import read_map
from garsa_ompl.network.routes import assess
from garsa_ompl.network.simple_paths import BACKWARD, BOTH, FORWARD, NEITHER
from garsa_ompl.water.traffic import LANE, ZONE, TrafficArea, TrafficRules
from tests.conftest import SHARED_DATA
from tests.oracles import one_line

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")
from ompl import base as ob

E0, N0 = 500_000.0, 5_000_000.0
START, GOAL = (300.0, 200.0), (3700.0, 200.0)


def _scheme(tmp_path, lanes=True):
    """A 4 km strait with a long island: the southern passage (the direct one between START
    and GOAL) is a westbound lane, the northern one an eastbound lane."""
    water = box(0, 0, 4000, 1400).difference(box(800, 300, 3200, 1000))
    feats = [{"type": "Feature", "properties": {},
              "geometry": mapping(shapely.transform(water, lambda xy: xy + (E0, N0)))}]
    if lanes:
        for b, orient, name in ((box(900, 0, 3100, 300), 270, "westbound"),
                                (box(900, 1000, 3100, 1400), 90, "eastbound")):
            feats.append({"type": "Feature",
                          "properties": {"rule": "traffic lane", "orient": orient,
                                         "name": name},
                          "geometry": mapping(shapely.transform(b, lambda xy: xy + (E0, N0)))})
    for role, p in (("start", START), ("goal", GOAL)):
        feats.append({"type": "Feature", "properties": {"role": role},
                      "geometry": {"type": "Point", "coordinates": [E0 + p[0], N0 + p[1]]}})
    path = tmp_path / ("scheme.geojson" if lanes else "plain.geojson")
    path.write_text(json.dumps({"type": "FeatureCollection", "features": feats, "crs": {
        "type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32633"}}}))
    return path


def _north(xy):
    return bool((np.asarray(xy)[:, 1] - N0 > 1000).any())


def test_lanes_make_the_passages_one_way(tmp_path):
    plain = read_map(_scheme(tmp_path, lanes=False))
    ww = read_map(_scheme(tmp_path))
    assert {a.name for a in ww.traffic} == {"westbound", "eastbound"}
    east = next(a for a in ww.traffic if a.name == "eastbound")
    assert east.direction == pytest.approx(0.0, abs=math.radians(1.0))  # grid ~ true north
    s, g = ww.default_start, ww.default_goal
    free = assess(build_network(plain), s, g)
    assert not _north(free.routes[0].xy)  # without the scheme: the direct southern passage
    net = build_network(ww)
    eastward = assess(net, s, g)
    assert eastward.routes and all(_north(r.xy) for r in eastward.routes)
    westward = assess(net, g, s)
    assert westward.routes and all(not _north(r.xy) for r in westward.routes)
    # the SPI of one route does not depend on the direction it is assessed in
    back = next(r for r in assess(build_network(plain), g, s).routes if _north(r.xy))
    assert back.spi == pytest.approx(eastward.routes[0].spi)


def test_a_plan_keeps_to_its_lane(tmp_path):
    ww = read_map(_scheme(tmp_path))
    net = build_network(ww)
    rules = ww.traffic_rules
    for a, b, lane in ((ww.default_start, ww.default_goal, "eastbound"),
                       (ww.default_goal, ww.default_start, "westbound")):
        res = plan(net, a, b, iterations=3000, seed=3)
        assert rules.violations(res.xy) == []
        passed = {area.name: dev for area, dev in rules.passages(res.xy)}
        assert set(passed) == {lane}
        assert passed[lane] <= math.radians(90.0) + 1e-6


def test_against_a_lane_is_refused_naming_it(tmp_path):
    water = box(0, 0, 3000, 400)
    lane = box(1000, 0, 2000, 400)
    doc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {},
         "geometry": mapping(shapely.transform(water, lambda xy: xy + (E0, N0)))},
        {"type": "Feature", "properties": {"rule": "traffic lane", "orient": 90,
                                           "name": "Eastbound Lane"},
         "geometry": mapping(shapely.transform(lane, lambda xy: xy + (E0, N0)))}],
        "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32633"}}}
    p = tmp_path / "one_lane.geojson"
    p.write_text(json.dumps(doc))
    ww = read_map(p)
    net = build_network(ww)
    east, west = (E0 + 200, N0 + 200), (E0 + 2800, N0 + 200)
    assert assess(net, east, west).routes
    with pytest.raises(NoRouteError, match="'Eastbound Lane' \\(traffic lane, 090 deg\\)"):
        assess(net, west, east)


def _areas():
    lane = TrafficArea(box(0, 0, 1000, 200), LANE, 0.0, "L", 90.0)  # eastbound
    zone = TrafficArea(box(0, 300, 1000, 350), ZONE, 0.0, "Z")
    return TrafficRules([lane, zone])


def test_motion_rules_in_lanes_and_zones():
    r = _areas()
    assert r.allows(100, 100, 300, 150)  # with the traffic
    assert r.allows(500, -50, 500, 250)  # crossing at right angles
    assert not r.allows(300, 100, 100, 100)  # against
    assert not r.allows(300, 100, 100, 180) and not r.allows(300, 20, 299, 180)  # > 90 deg off
    assert r.allows(300, 200.2, 100, 200.2)  # along the lane's edge, outside it
    assert r.allows(500, 250, 510, 400)  # the zone crossed within 15 deg of a right angle
    assert not r.allows(500, 250, 600, 400)  # obliquely
    assert not r.allows(100, 320, 900, 330)  # along it
    assert r.allows(-100, 100, -300, 100)  # far from every area
    frac = r.entry_fraction(1200, 100, 200, 100)  # westward, entering the lane at x = 999.5
    assert frac == pytest.approx(200.5 / 1000, abs=1e-3)
    assert r.entry_fraction(100, 100, 300, 100) == 1.0


def test_pathway_directions():
    r = _areas()
    along = np.column_stack([np.linspace(-100, 1100, 50), np.full(50, 100.0)])
    assert r.pathway_direction(along) == FORWARD
    assert r.pathway_direction(along[::-1]) == BACKWARD
    across = np.array([[500, -100], [505, 250]])
    assert r.pathway_direction(across) == BOTH
    assert r.pathway_direction(np.array([[-100, 325], [1100, 325]])) == NEITHER
    assert r.pathway_direction(np.array([[-100, 500], [1100, 500]])) == BOTH


def _validated(tmp_path, space):
    """Space information on the scheme's field (5 m) for ``space``: its checker (10 m) and a
    motion validator that keeps the traffic rules."""
    from garsa_ompl.base import bounded

    ww = read_map(_scheme(tmp_path))
    field = WidthField.from_network(build_network(ww), res=5.0)
    bounded(space, field)
    setup = PlanningSetup(space, field, 10.0, traffic=ww.traffic_rules, unit=1.0)
    si, checker, validator = setup.si, setup.checker, setup.validator
    return si, checker, validator


def test_the_motion_validator_refuses_motions_against_a_lane(tmp_path):
    space = ob.RealVectorStateSpace(2)
    si, checker, validator = _validated(tmp_path, space)
    a, b = space.allocState(), space.allocState()
    y = N0 + 150
    a[0], a[1], b[0], b[1] = E0 + 3500, y, E0 + 500, y  # westward in the westbound lane
    assert validator.checkMotion(a, b)
    assert not validator.checkMotion(b, a)  # eastward in it
    last = [space.allocState(), 0.0]
    assert not validator.checkMotion(b, a, last)
    assert last[1] == pytest.approx((900.5 - 500) / 3000, abs=1e-3)  # stops at the lane
    plain = ClearanceMotionValidator(si, checker)
    assert plain.checkMotion(b, a)


def test_geojson_traffic_features_are_checked(tmp_path):
    for props, needle in (({"rule": "traffic lane"}, "needs its direction"),
                          ({"rule": "speed limit"}, "unknown rule")):
        doc = {"type": "FeatureCollection", "features": [
            {"type": "Feature", "properties": {}, "geometry": mapping(box(0, 0, 0.01, 0.01))},
            {"type": "Feature", "properties": props,
             "geometry": mapping(box(0, 0, 0.005, 0.005))}]}
        p = tmp_path / "bad.geojson"
        p.write_text(json.dumps(doc))
        with pytest.raises(MapError, match=needle):
            read_map(p)


# -- the real chart ------------------------------------------------------------------------

TACOMA = SHARED_DATA / "noaa_us5wa22m_tacoma/ENC_ROOT/US5WA22M"
BELOW_LANE = (-122.4642, 47.30772)  # open water south-west of the lane
IN_LANE = (-122.44267, 47.31994)  # in the Northbound Puget Sound Traffic Lane


@pytest.fixture(scope="module")
def tacoma():
    pytest.importorskip("pyogrio")
    if not TACOMA.is_dir():
        pytest.skip(f"NOAA cell US5WA22M not present at {TACOMA}")
    ww = read_map(TACOMA, draft=8.0)
    return ww, build_network(ww)


def test_tacoma_lane_is_read_with_its_direction(tacoma):
    ww, _ = tacoma
    (lane,) = ww.traffic
    assert lane.kind == LANE and lane.orient_deg == 50.0
    assert lane.name == "Northbound Puget Sound Traffic Lane"
    # a true bearing of 050 is 40 deg counter-clockwise from east, less the UTM grid's
    # convergence (under 2 deg here)
    assert math.degrees(lane.direction) == pytest.approx(40.0, abs=2.0)


def test_tacoma_path_through_the_lane_follows_orient(tacoma):
    ww, net = tacoma
    start, goal = (ww.to_local(np.array([p]))[0] for p in (BELOW_LANE, IN_LANE))
    (lane,) = ww.traffic
    res = plan(net, tuple(start), tuple(goal), iterations=3000, seed=5)
    rules = ww.traffic_rules
    assert rules.violations(res.xy) == []
    ((area, dev),) = rules.passages(res.xy)
    assert area is lane and dev <= math.radians(45.0)  # well within the lane's 90 deg
    with pytest.raises(NoRouteError, match="Northbound Puget Sound Traffic Lane"):
        plan(net, tuple(goal), tuple(start), iterations=3000, seed=5)


@pytest.mark.slow
def test_dubins_plans_keep_to_their_lane_too(tmp_path):
    """With headings the validator checks the lanes along the space's own curves."""
    ww = read_map(_scheme(tmp_path))
    net = build_network(ww)
    res = plan(net, ww.default_start, ww.default_goal, iterations=2000, seed=2,
               start_heading=0.0, goal_heading=0.0)
    rules = ww.traffic_rules
    assert rules.violations(res.xy) == []
    assert {a.name for a, _ in rules.passages(res.xy)} == {"eastbound"}


def test_curved_motions_are_checked_along_the_curve(tmp_path):
    space = ob.DubinsStateSpace(50.0)
    si, checker, validator = _validated(tmp_path, space)
    a, b = space.allocState(), space.allocState()
    y = N0 + 150  # in the westbound lane
    a.setXY(E0 + 2500, y)
    a.setYaw(math.pi)
    b.setXY(E0 + 1500, y)
    b.setYaw(math.pi)
    assert validator.checkMotion(a, b)  # westward: with the traffic
    a.setYaw(0.0)
    b.setYaw(0.0)
    assert not validator.checkMotion(b, a)  # eastward along it
    plain = ClearanceMotionValidator(si, checker)
    assert plain.checkMotion(b, a)  # the water alone allows it
    validator.release()
    plain.release()


def _standard_scheme(tmp_path):
    """A 10 km open strait with the standard three-part scheme: eastbound lane (south), a
    separation zone, westbound lane (north), ships keeping to starboard."""
    feats = [{"type": "Feature", "properties": {},
              "geometry": mapping(shapely.transform(box(0, 0, 10_000, 3000),
                                                    lambda xy: xy + (E0, N0)))}]
    for b, rule, orient, name in ((box(1000, 400, 9000, 1300), LANE, 90, "eastbound"),
                                  (box(1000, 1300, 9000, 1700), ZONE, None, "SZ"),
                                  (box(1000, 1700, 9000, 2600), LANE, 270, "westbound")):
        props = {"rule": rule, "name": name, **({"orient": orient} if orient else {})}
        feats.append({"type": "Feature", "properties": props,
                      "geometry": mapping(shapely.transform(b, lambda xy: xy + (E0, N0)))})
    path = tmp_path / "standard.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": feats, "crs": {
        "type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32633"}}}))
    return read_map(path)


def test_a_standard_scheme_is_passed_by_its_lanes_both_ways(tmp_path):
    """Its ridge ran down the separation zone's centre line, so every route went along the
    zone and the passage was refused; the zone is a barrier for the network, and each lane
    carries its own one-way pathway."""
    ww = _standard_scheme(tmp_path)
    net = build_network(ww)
    rules = ww.traffic_rules
    east = assess(net, (E0 + 1500, N0 + 850), (E0 + 8500, N0 + 850))
    west = assess(net, (E0 + 8500, N0 + 2150), (E0 + 1500, N0 + 2150))
    for result, lane_y in ((east, (400, 1300)), (west, (1700, 2600))):
        assert result.routes
        best = result.routes[0]
        assert rules.violations(best.xy) == []
        middle = best.xy[(best.xy[:, 0] > E0 + 2000) & (best.xy[:, 0] < E0 + 8000)]
        assert len(middle) and ((middle[:, 1] > N0 + lane_y[0])
                                & (middle[:, 1] < N0 + lane_y[1])).all()
        # widths stay lower bounds of the water's own clearance
        assert (best.width[1:-1] <= ww.clearance(*best.xy[1:-1].T) + 0.01).all()
    # westward between two points of the eastbound lane: by the westbound lane, round the
    # zone's ends, never west along the eastbound one
    back = assess(net, (E0 + 8500, N0 + 850), (E0 + 1500, N0 + 850)).routes[0]
    assert rules.violations(back.xy) == []
    middle = back.xy[(back.xy[:, 0] > E0 + 2000) & (back.xy[:, 0] < E0 + 8000)]
    assert len(middle) and (middle[:, 1] > N0 + 1700).all()


def test_a_standard_scheme_may_be_crossed_at_right_angles(tmp_path):
    ww = _standard_scheme(tmp_path)
    rules = ww.traffic_rules
    a, b = (E0 + 5000, N0 + 200), (E0 + 5000, N0 + 2800)
    assert rules.allows(*a, *b)  # straight across lanes and zone at 90 deg
    assert not rules.allows(E0 + 2000, N0 + 1500, E0 + 8000, N0 + 1500)  # along the zone
    result = assess(build_network(ww), a, b)
    assert result.routes and rules.violations(result.routes[0].xy) == []
    res = plan(build_network(ww), a, b, iterations=3000, seed=1)
    assert rules.violations(res.xy) == [] and res.metrics.in_water
    with pytest.raises(PointError, match="separation zone"):
        assess(build_network(ww), (E0 + 5000, N0 + 1500), b)


def _lane_map(tmp_path, orient, lane_geometry):
    water = box(562000, 5930000, 566000, 5934000)
    doc = {"type": "FeatureCollection",
           "crs": {"type": "name", "properties": {"name": "EPSG:32632"}},
           "features": [{"type": "Feature", "properties": {}, "geometry": mapping(water)},
                        {"type": "Feature", "properties": {"rule": "traffic lane",
                                                           "orient": orient},
                         "geometry": lane_geometry}]}
    path = tmp_path / "lane.geojson"
    path.write_text(json.dumps(doc))
    return str(path)


def test_odd_traffic_features_are_one_line_or_nothing(capsys, tmp_path):
    """Item 8: a 401-digit orient raised OverflowError, a lane without coordinates a GEOS
    error."""
    lane = mapping(box(563000, 5931000, 565000, 5932000))
    ends = ["--start", "562500,5930500", "--goal", "565500,5933500"]
    assert main(["assess", _lane_map(tmp_path, int("9" * 401), lane), *ends]) == 2
    err = one_line(capsys)
    assert "a number of 401 digits" in err and "line 1" in err and len(err) < 300
    assert main(["assess", _lane_map(tmp_path, 90, {"type": "Polygon", "coordinates": []}),
                 *ends]) == 0
