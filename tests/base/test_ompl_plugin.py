"""OMPL plugin: width field, validity, objective, corridor, GARSA planner and plan()."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")

from ompl import base as ob
from ompl import geometric as og

from garsa_ompl import (
    NoRouteError,
    ParameterError,
    PointError,
    Waterway,
    assess,
    build_network,
)
from garsa_ompl.base import (
    DynamicWidthObjective,
    bounded,
)
from garsa_ompl.errors import PlanningError
from garsa_ompl.field.width_field import WidthField
from garsa_ompl.geometric import plan
from garsa_ompl.geometric.setup import PlanningSetup
from garsa_ompl.network.spi import narrowness_penalty
from garsa_ompl.ship import ShipProfile
from tests.conftest import SHORTCUT_GOAL, SHORTCUT_START, shortcut_map
from tests.oracles import exact_clearance

SMALL = ShipProfile(beam=6.0, margin=2.0)


@pytest.fixture(scope="module")
def shortcut_net():
    return build_network(Waterway.from_geometry(shortcut_map()))


@pytest.fixture(scope="module")
def harbour_points(harbour):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    return tuple(s), tuple(g)


def _space(field):
    return bounded(ob.RealVectorStateSpace(2), field)


def test_field_clearance_is_within_its_error_bound(shortcut_net):
    water = shortcut_net.waterway.water
    field = WidthField.from_network(shortcut_net, res=2.0)
    rng = np.random.default_rng(0)
    x0, y0, x1, y1 = water.bounds
    pts = rng.uniform([x0, y0], [x1, y1], (4000, 2))
    exact = shapely.distance(water.boundary, shapely.points(pts))
    exact = np.where(shapely.contains_xy(water, pts[:, 0], pts[:, 1]), exact, -exact)
    approx = field.clearance_many(pts)
    band = exact > -field.res  # in water or next to it: within the bound; far on land: < 0
    assert np.abs(approx - exact)[band].max() <= field.error_m
    assert (approx[~band] < 0).all()
    scalar = np.array([field.clearance(x, y) for x, y in pts[:200]])
    assert np.allclose(scalar, approx[:200])
    # DWC: 15 m all across the 30 m shortcut; in the 400 m deep basin at least its ridge's
    # 200 m, also near the shore (inside the basin's discs), more where the detour opens it
    for y in (190.0, 200.0, 212.0):
        assert field.dwc(850.0, y) == pytest.approx(15.0, abs=0.5)
    assert field.dwc(300.0, 200.0) >= 199.5
    assert field.dwc(300.0, 30.0) >= 199.5
    assert field.dwc(-50.0, 200.0) == 0.0  # on land


def test_validity_and_motion_checks_are_conservative(shortcut_net):
    field = WidthField.from_network(shortcut_net, res=2.0)
    space = _space(field)
    setup = PlanningSetup(space, field, 10.0, unit=1.0)
    si, checker = setup.si, setup.checker
    water = shortcut_net.waterway.water
    a, b = space.allocState(), space.allocState()
    rng = np.random.default_rng(1)
    valid_states = valid_motions = 0
    for _ in range(300):
        (ax, ay), (bx, by) = rng.uniform([0, 0], [1700, 900], (2, 2))
        a[0], a[1], b[0], b[1] = ax, ay, bx, by
        if checker.isValid(a):
            valid_states += 1
            assert shapely.distance(water.boundary, shapely.Point(ax, ay)) >= 10.0
            assert water.contains(shapely.Point(ax, ay))
        if si.checkMotion(a, b):
            valid_motions += 1
            seg = shapely.LineString([(ax, ay), (bx, by)])
            assert water.contains(seg)
            assert exact_clearance(shortcut_net, np.array([(ax, ay), (bx, by)]), 0.5) >= 10.0
    assert isinstance(checker.isValid(a), bool) and isinstance(checker.clearance(a), float)
    # not vacuous: a checker refusing everything would pass the loop above
    assert valid_states > 30 and valid_motions > 5


@pytest.mark.slow
def test_plain_rrtstar_takes_the_shortcut_garsa_does_not(shortcut_net):
    """The 30 m shortcut (DWC 15 m) is narrower than half the PIANC one-way width of a 12 m
    beam (17.4 m): GARSA goes round by the detour, plain RRT* through it."""
    ship = ShipProfile(beam=12.0, margin=2.0)
    kw = dict(ship=ship, iterations=4000, field_res=2.0)
    plain = plan(shortcut_net, SHORTCUT_START, SHORTCUT_GOAL, objective="length",
                 corridor=False, **kw)
    width = plan(shortcut_net, SHORTCUT_START, SHORTCUT_GOAL, objective="dwc", corridor=False,
                 **kw)
    corr = plan(shortcut_net, SHORTCUT_START, SHORTCUT_GOAL, **kw)
    assert plain.metrics.min_dwc_m < 20.0 and plain.metrics.length_m < 1300
    for res in (width, corr):
        assert res.metrics.min_dwc_m >= 2 * plain.metrics.min_dwc_m
        assert res.metrics.length_m > 1800  # round by the detour
    for res in (plain, width, corr):
        assert res.metrics.in_water
        assert exact_clearance(shortcut_net, res.xy, 0.25) >= ship.min_clearance


def test_a_ship_the_shortcut_suits_takes_it_unless_the_detour_is_allowed(shortcut_net):
    """For a 6 m beam the shortcut is wide enough (PIANC half-width 8.7 m < its 15 m DWC) and
    the detour is more than 1.25 times as long: GARSA takes the shortcut; with the paper's
    ranking (any detour allowed) it goes round."""
    kw = dict(ship=SMALL, iterations=2000, field_res=2.0, seed=1)
    direct = plan(shortcut_net, SHORTCUT_START, SHORTCUT_GOAL, **kw)
    paper = plan(shortcut_net, SHORTCUT_START, SHORTCUT_GOAL, max_detour=100.0, **kw)
    assert direct.route.min_dwc < 20.0 and direct.metrics.length_m < 1300
    assert paper.route.min_dwc > 60.0 and paper.metrics.length_m > 1800
    for res in (direct, paper):
        assert exact_clearance(shortcut_net, res.xy, 0.25) >= SMALL.min_clearance


@pytest.mark.parametrize("planner,iterations", [
    ("RRTstar", 1500), ("InformedRRTstar", 1500), ("SORRTstar", 1500), ("BITstar", 5000),
    ("AORRTC", 3000), ("FMT", 1000), ("GARSA", 1)])
def test_every_planner_solves_the_default_harbour(harbour_net, harbour_points, planner,
                                                  iterations):
    s, g = harbour_points
    res = plan(harbour_net, s, g, planner=planner, iterations=iterations)
    assert res.planner == planner
    assert np.allclose(res.xy[0], s) and np.allclose(res.xy[-1], g)
    assert res.metrics.in_water
    assert exact_clearance(harbour_net, res.xy, 0.5) >= ShipProfile().min_clearance
    assert res.metrics.min_dwc_m >= 45.0  # never through the 30 m canal


@pytest.mark.slow
def test_aorrtc_solves_in_process_at_harbour_scale(harbour_net, harbour_points):
    """OMPL 2.0.1's AORRTC loses its nearest neighbours to float rounding at coordinates of
    thousands of units and then dereferences a null motion; plan() works in km, where it
    solves (in this process: a crash would end the test run)."""
    s, g = harbour_points
    solved = 0
    for _ in range(10):
        try:
            res = plan(harbour_net, s, g, planner="AORRTC", iterations=3000)
        except PlanningError:
            continue
        assert res.metrics.in_water and res.metrics.min_clearance_m >= res.required_clearance
        solved += 1
    assert solved >= 9


def test_objective_cost_equals_an_independent_integral(harbour_net, harbour_points):
    s, g = harbour_points
    routes = assess(harbour_net, s, g).routes  # through the river, the north arm, the canal
    planned = plan(harbour_net, s, g, iterations=1500).xy
    field = WidthField.from_network(harbour_net, res=3.0)
    space = _space(field)
    si = ob.SpaceInformation(space)
    si.setup()
    obj = DynamicWidthObjective(si, field, xi=70.0)
    a, b = space.allocState(), space.allocState()
    penalised = 0
    for xy in [planned] + [shapely.get_coordinates(shapely.simplify(
            shapely.LineString(r.xy), 5.0)) for r in routes]:
        total = 0.0
        for (x1, y1), (x2, y2) in zip(xy[:-1], xy[1:], strict=True):
            a[0], a[1], b[0], b[1] = x1, y1, x2, y2
            total += obj.motionCost(a, b).value()
            assert obj.motionCostHeuristic(a, b).value() <= obj.motionCost(a, b).value() + 1e-9
        # independent: 0.2 m trapezoids of length_weight + p(min(c, xi)), c from the field
        line = shapely.LineString(xy)
        t = np.linspace(0, line.length, int(line.length / 0.2) + 1)
        pts = shapely.get_coordinates(shapely.line_interpolate_point(line, t))
        c = np.clip(field.clearance_many(pts), 70e-3, 70.0)
        f = obj.length_weight + narrowness_penalty(c, 70.0)
        reference = float(np.trapezoid(f, t))
        penalised += reference > 1.05 * obj.length_weight * line.length
        assert total == pytest.approx(reference, rel=0.01)
    assert penalised >= 3  # the narrow routes really carry a penalty


@pytest.mark.slow
def test_objective_on_the_ridge_is_the_spi_summand_and_land_costs_more(harbour_net,
                                                                       harbour_points):
    """On the ridge c = W: the integrand is length_weight plus the SPI's penalty of W; off the
    ridge it is larger; land and off-grid cost more than any water."""
    route = assess(harbour_net, *harbour_points).routes[-1]  # through the 30 m canal
    field = WidthField.from_network(harbour_net, res=1.0)
    space = _space(field)
    si = ob.SpaceInformation(space)
    si.setup()
    obj = DynamicWidthObjective(si, field, xi=70.0)
    inner = route.width > 3.0 * field.res
    on = obj.integrand_many(route.xy[inner])
    expected = obj.length_weight + narrowness_penalty(route.width[inner], 70.0)
    # W is a lower bound (the truth less up to twice the simplification's deviation) and the
    # field's clearance is within its resolution of the truth
    slack = field.res + 2 * harbour_net.deviation
    upper = obj.length_weight + narrowness_penalty(route.width[inner] + slack, 70.0)
    assert np.all(on >= upper - 1e-9)
    narrow = route.width[inner] < 60.0
    assert narrow.sum() > 100
    # within the field's error of W: the penalty's slope 1/(W ln 10) times res, plus slack
    tol = slack / (route.width[inner][narrow] * math.log(10)) + 0.02
    assert np.all(np.abs(on[narrow] - expected[narrow]) <= tol)
    # off the ridge, 10 m towards the bank of the canal, the cost per metre grows
    s_mid = np.argmin(route.width)
    d = route.xy[s_mid + 5] - route.xy[s_mid - 5]
    normal = np.array([-d[1], d[0]]) / np.hypot(*d)
    off = obj.integrand_many(route.xy[s_mid] + 10.0 * normal)[0]
    assert off > obj.integrand_many(route.xy[s_mid])[0] + 0.1
    land = obj.integrand_many(np.array([[-500.0, -500.0], [route.xy[s_mid][0] + 200.0 *
                                                           normal[0], route.xy[s_mid][1] +
                                                           200.0 * normal[1]]]))
    water_max = obj.integrand_many(route.xy).max()
    assert np.all(land > water_max)


def test_objective_combines_with_ompl_objectives(shortcut_net):
    field = WidthField.from_network(shortcut_net, res=2.0)
    space = _space(field)
    setup = PlanningSetup(space, field, SMALL.min_clearance, unit=1.0)
    si = setup.si
    multi = ob.MultiOptimizationObjective(si)
    width = DynamicWidthObjective(si, field)
    multi.addObjective(width, 1.0)
    multi.addObjective(ob.PathLengthOptimizationObjective(si), 0.01)
    pdef = ob.ProblemDefinition(si)
    st, gl = space.allocState(), space.allocState()
    st[0], st[1], gl[0], gl[1] = *SHORTCUT_START, *SHORTCUT_GOAL
    pdef.setStartAndGoalStates(st, gl, 1e-6)
    pdef.setOptimizationObjective(multi)
    planner = og.RRTstar(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    count = [0]

    def stop():
        count[0] += 1
        return count[0] > 800

    planner.solve(ob.PlannerTerminationCondition(stop))
    assert pdef.hasExactSolution()
    path = pdef.getSolutionPath()
    own = path.cost(width).value()
    # the weighted sum of both parts, ours being at least its length term
    assert path.cost(multi).value() == pytest.approx(own + 0.01 * path.length(), rel=1e-9)
    assert own >= width.length_weight * path.length() * (1 - 1e-9)


def test_bad_planner_requests_fail_clearly(harbour_net, harbour_points):
    s, g = harbour_points
    for name in ("PRM", "PRMstar"):
        with pytest.raises(ParameterError, match="deadlock"):
            plan(harbour_net, s, g, planner=name, iterations=10)
    with pytest.raises(ParameterError, match="unknown planner"):
        plan(harbour_net, s, g, planner="Frobnicate", iterations=10)
    with pytest.raises(PlanningError, match="no valid path within 3 iterations"):
        plan(harbour_net, s, g, planner="RRTstar", iterations=3, corridor=False)
    # in the corridor the route itself answers when the planner's budget finds nothing
    short = plan(harbour_net, s, g, planner="RRTstar", iterations=3)
    # nothing from the planner: the route's own line or its taut string answers
    assert (short.from_route or short.from_taut) and (short.metrics.min_clearance_m
                                                      >= short.required_clearance)
    with pytest.raises(NoRouteError, match="wide enough"):
        plan(harbour_net, s, g, ship=ShipProfile(beam=300.0), iterations=10)
    near_quay = (s[0], 605.0 + 5_930_000.0)  # 5 m from the dock head
    with pytest.raises(PointError, match="too close to the shore"):
        plan(harbour_net, near_quay, g, iterations=10)
    with pytest.raises(ParameterError):
        plan(harbour_net, s, g, iterations=0)
    with pytest.raises(ParameterError):
        ShipProfile(beam=-1.0)


def test_pianc_xi():
    ship = ShipProfile(beam=20.0, manoeuvrability="poor")
    assert ship.pianc_xi() == pytest.approx(0.5 * (1.8 + 0.4 + 1.0) * 20.0)
    assert ShipProfile(beam=20.0, manoeuvrability="good").pianc_xi() < ship.pianc_xi()
    assert ShipProfile().min_clearance == pytest.approx(6.0 + 5.0)


def test_dubins_plan_with_headings(harbour_net, harbour_points):
    s, g = harbour_points
    res = plan(harbour_net, s, g, planner="RRT", iterations=3000, start_heading=math.pi / 2,
               goal_heading=-math.pi / 2, simplify=False)
    assert res.metrics.in_water
    assert exact_clearance(harbour_net, res.xy, 0.5) >= ShipProfile().min_clearance
    first = res.xy[1] - res.xy[0]
    assert abs(math.atan2(first[1], first[0]) - math.pi / 2) < 0.2


@pytest.mark.parametrize("make", [lambda: ob.SE2StateSpace(), lambda: ob.DubinsStateSpace(80.0),
                                  lambda: ob.ReedsSheppStateSpace(80.0)])
def test_checker_and_validator_on_se2_dubins_reeds_shepp(shortcut_net, make):
    field = WidthField.from_network(shortcut_net, res=2.0)
    space = bounded(make(), field)
    setup = PlanningSetup(space, field, 10.0, unit=1.0)
    si, checker = setup.si, setup.checker
    a, c, land = space.allocState(), space.allocState(), space.allocState()
    a.setXY(300.0, 200.0)
    a.setYaw(0.0)
    c.setXY(500.0, 200.0)
    c.setYaw(0.0)
    land.setXY(850.0, 300.0)  # between the shortcut and the detour: land
    land.setYaw(0.0)
    assert checker.isValid(a) and checker.isValid(c) and not checker.isValid(land)
    assert si.checkMotion(a, c) and not si.checkMotion(a, land)
    c.setXY(1400.0, 200.0)  # across the 30 m shortcut: clearance 15 m >= 10 m + field error
    assert si.checkMotion(a, c) == (15.0 >= 10.0 + field.error_m)


def test_motion_validator_reports_the_last_valid_point(shortcut_net):
    """The (s1, s2, lastValid) form: on a motion that runs onto land it fills the last
    valid state and its fraction (OMPL 2.0.1's trampoline never forwards this form from C++,
    so it serves Python callers)."""
    field = WidthField.from_network(shortcut_net, res=2.0)
    space = _space(field)
    setup = PlanningSetup(space, field, 10.0, unit=1.0)
    checker, validator = setup.checker, setup.validator
    a, b = space.allocState(), space.allocState()
    a[0], a[1], b[0], b[1] = 300.0, 200.0, 850.0, 320.0  # from the basin onto land
    last = [space.allocState(), -1.0]
    assert validator.checkMotion(a, b, last) is False
    frac, (x, y) = last[1], (last[0][0], last[0][1])
    assert 0.0 < frac < 1.0
    assert np.allclose([x, y], [300.0 + frac * 550.0, 200.0 + frac * 120.0])
    assert checker.margin_at(x, y) >= 0.0  # the reported point is valid ...
    beyond = frac + 0.05  # ... and not far short of where the motion becomes invalid
    assert checker.margin_at(300.0 + beyond * 550.0, 200.0 + beyond * 120.0) < 0.0
    b[0], b[1] = 500.0, 200.0  # a valid motion leaves the pair alone
    last = [space.allocState(), -1.0]
    assert validator.checkMotion(a, b, last) is True and last[1] == -1.0


def test_the_fairway_discount_lowers_the_cost_there_and_stops_the_jumps(harbour_net):
    """--prefer-fairways: inside the fairway the integrand is FAIRWAY_DISCOUNT of the plain
    one, the integral never jumps there, and the heuristic stays a lower bound."""
    from shapely.geometry import box

    from garsa_ompl.base.objectives import FAIRWAY_DISCOUNT, fairway_discount
    from garsa_ompl.field.width_field import WidthField

    field = WidthField.from_network(harbour_net, res=4.0)
    xmin, ymin, xmax, ymax = harbour_net.waterway.water.bounds
    lane = box(xmin, ymin, 0.5 * (xmin + xmax), ymax)
    disc = fairway_discount(field, lane)
    assert set(np.unique(disc)) == {FAIRWAY_DISCOUNT, 1.0}
    space = bounded(ob.RealVectorStateSpace(2), field)
    si = ob.SpaceInformation(space)
    si.setup()
    plain = DynamicWidthObjective(si, field, xi=70.0)
    cheap = DynamicWidthObjective(si, field, xi=70.0, discount=disc)
    gx, gy = field.node_xy()
    wet = (field.clearance_tiles > 5.0) & (disc < 1.0)
    pts = np.column_stack([gx[wet], gy[wet]])[:500]
    assert np.allclose(cheap.integrand_many(pts), FAIRWAY_DISCOUNT * plain.integrand_many(pts))
    assert np.all(cheap.zone_tiles[disc < 1.0] < -1e8)  # no jump ahead in the fairway
    # a motion in the fairway costs the discounted integral, and at least the heuristic
    s1, s2 = space.allocState(), space.allocState()
    a, b = pts[0], pts[min(40, len(pts) - 1)]
    s1[0], s1[1], s2[0], s2[1] = float(a[0]), float(a[1]), float(b[0]), float(b[1])
    assert cheap.motionCost(s1, s2).value() <= plain.motionCost(s1, s2).value() + 1e-9
    assert cheap.motionCostHeuristic(s1, s2).value() <= cheap.motionCost(s1, s2).value() + 1e-9


# -- the plain baseline at chart scale (issue 26) ------------------------------------------------

def test_a_budget_extended_until_solved_runs_on_to_the_first_solution(shortcut_net):
    """RRT* adds its solution to the problem only when its solve ends: the extension reads
    its best cost, and stops at the first solution, not at the cap."""
    s, g = SHORTCUT_START, SHORTCUT_GOAL
    kw = {"objective": "length", "corridor": False, "seed": 3, "ship": SMALL}
    with pytest.raises(PlanningError, match="within 3 iterations"):
        plan(shortcut_net, s, g, iterations=3, **kw)
    res = plan(shortcut_net, s, g, iterations=3, until_solved=100_000, **kw)
    checks = res.timings["checks"]
    assert res.metrics.in_water and 3 < checks < 100_000
    with pytest.raises(PlanningError, match="extended to 4"):
        plan(shortcut_net, s, g, iterations=3, until_solved=4, **kw)


def test_a_windowed_plain_plan_keeps_to_its_window(shortcut_net):
    s, g = SHORTCUT_START, SHORTCUT_GOAL
    window = shapely.box(200.0, 100.0, 1500.0, 300.0)  # the basins and the shortcut only
    res = plan(shortcut_net, s, g, ship=SMALL, objective="length", corridor=False,
               iterations=3000, seed=1, window=window)
    whole = plan(shortcut_net, s, g, ship=SMALL, objective="length", corridor=False,
                 iterations=3000, seed=1)
    assert res.field.nodes < whole.field.nodes / 2
    assert shapely.covers(window.buffer(4 * res.field.res), shapely.points(res.xy)).all()
    for bad, why in ((dict(window=window), "without the corridor"),
                     (dict(window=(0, 0, 1, 1), corridor=False), "shapely polygon"),
                     (dict(until_solved=0), "positive integer")):
        with pytest.raises(ParameterError, match=why):
            plan(shortcut_net, s, g, ship=SMALL, **bad)
