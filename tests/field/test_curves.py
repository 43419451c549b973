"""Closed-form Dubins and Reeds-Shepp curves in the kernels (issue 24): OMPL's own curves,
sphere tracing and the objective's integral along them, plans with headings, turning refusals
and GARSA's best cost in an OMPL Benchmark."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")

from ompl import base as ob

from garsa_ompl.base import (
    ClearanceMotionValidator,
    DynamicWidthObjective,
    WidthValidityChecker,
    bounded,
)
from garsa_ompl.base.spaces import Motions
from garsa_ompl.errors import PlanningError
from garsa_ompl.field import curves, kernels
from garsa_ompl.field.width_field import WidthField
from garsa_ompl.geometric import plan
from garsa_ompl.geometric.setup import PlanningSetup
from garsa_ompl.ship import ShipProfile
from tests.oracles import exact_clearance

RHO = 0.08  # km, as plan() has it (80 m in a km state space)
SPACES = {curves.DUBINS: ob.DubinsStateSpace, curves.REEDS_SHEPP: ob.ReedsSheppStateSpace}
#: Word counts: Dubins's six, Reeds-Shepp's 18 patterns
WORDS = {curves.DUBINS: range(0, 6), curves.REEDS_SHEPP: range(6, 24)}


def _pairs(n: int, seed: int):
    rng = random.Random(seed)
    for _ in range(n):
        scale = rng.choice([0.05, 0.3, 1.0])  # a few turning radii to many
        xy = [rng.uniform(-1.0, 1.0) * scale for _ in range(4)]
        yield xy[0], xy[1], rng.uniform(-math.pi, math.pi), xy[2], xy[3], \
            rng.uniform(-math.pi, math.pi)


def _ties(kind: int, p) -> bool:
    """Whether two different shortest words tie in length (to rounding): then OMPL's pick
    depends on the last bits of its arithmetic, and either is a shortest curve."""
    if kind != curves.REEDS_SHEPP:
        return False
    x1, y1, h1, x2, y2, h2 = p
    dx, dy, c, s = x2 - x1, y2 - y1, math.cos(h1), math.sin(h1)
    x, y, phi = (dx * c + dy * s) / RHO, (-dx * s + dy * c) / RHO, h2 - h1
    xb, yb = x * math.cos(phi) + y * math.sin(phi), x * math.sin(phi) - y * math.cos(phi)
    lengths = []
    cand = curves.RS_CANDIDATES
    for i in range(0, len(cand), 4):
        k, sym, _, back = cand[i:i + 4]
        px, py, pp = (xb, yb, phi) if back else (x, y, phi)
        if sym == 1:
            px, pp = -px, -pp
        elif sym == 2:
            py, pp = -py, -pp
        elif sym == 3:
            px, py = -px, -py
        ok, t, u, v = curves.rs_formula(k, px, py, pp)
        if ok:
            lengths.append(sum(abs(a) for a in curves.rs_lengths(k, t, u, v)[:5]))
    lengths.sort()
    # a curve and its mirror reading (backwards + time-flip) are the same curve: count
    # distinct lengths only when at least three candidates share the minimum
    return len(lengths) >= 3 and lengths[2] - lengths[0] < 1e-12


@pytest.mark.parametrize("kind", [curves.DUBINS, curves.REEDS_SHEPP])
def test_curves_are_ompls_on_random_pairs(kind):
    """10,000 random pose pairs: length within 1e-9 of OMPL's distance always, the poses
    along the curve within 1e-9 of OMPL's interpolate except where two shortest words tie
    (then the curve still ends at the goal with OMPL's length), and every word is met."""
    space = SPACES[kind](RHO)
    b = ob.RealVectorBounds(2)
    b.setLow(-2.0)
    b.setHigh(2.0)
    space.setBounds(b)
    a, c, m = space.allocState(), space.allocState(), space.allocState()
    fast = kernels.fast
    seen, ties = set(), 0
    for p in _pairs(10_000, seed=kind + 1):
        a.setXY(p[0], p[1])
        a.setYaw(p[2])
        c.setXY(p[3], p[4])
        c.setYaw(p[5])
        word = curves.curve_word(kind, *p, RHO)
        seen.add(int(word[0]))
        assert fast.curve_length(kind, *p, RHO) == pytest.approx(
            curves.curve_length(kind, *p, RHO), abs=1e-12)  # compiled == plain
        assert abs(curves.curve_length(kind, *p, RHO) - space.distance(a, c)) < 1e-9
        end = curves.curve_pose(kind, *p, RHO, 1.0)
        assert math.hypot(end[0] - p[3], end[1] - p[4]) < 1e-9
        assert abs(math.remainder(end[2] - p[5], 2 * math.pi)) < 1e-9
        worst = 0.0
        for t in (0.1, 0.37, 0.5, 0.81):
            space.interpolate(a, c, t, m)
            x, y, _ = fast.curve_pose(kind, *p, RHO, t)
            worst = max(worst, math.hypot(x - m.getX(), y - m.getY()))
        if worst > 1e-9:
            assert _ties(kind, p), f"not OMPL's curve and no tie: {p}"
            ties += 1
    assert seen == set(WORDS[kind])
    assert ties < 200  # ties are rare (under 1 % here), each one checked a tie above


def test_motions_read_the_turning_radius_off_the_space():
    for make in (ob.DubinsStateSpace, ob.ReedsSheppStateSpace):
        assert Motions.of(make(0.0764)).rho == pytest.approx(0.0764, rel=1e-12)
    assert not Motions.of(ob.SE2StateSpace()).curved
    assert not Motions.of(ob.RealVectorStateSpace(2)).curved


@pytest.fixture(scope="module")
def harbour_field(harbour_net):
    return WidthField.from_network(harbour_net)


@pytest.mark.parametrize("kind", [curves.DUBINS, curves.REEDS_SHEPP])
def test_trace_curve_is_conservative_and_integral_matches_dense_sampling(harbour_field, kind):
    """Along 150 random curves over the harbour: a curve the kernel passes has no sample
    (every 0.5 m) with a negative margin, one with such a sample is refused before it, and the
    integral equals a dense midpoint sum along the same curve."""
    field = harbour_field
    space = bounded(SPACES[kind](80.0), field)
    setup = PlanningSetup(space, field, 11.0, unit=1.0)
    si, checker, validator = setup.si, setup.checker, setup.validator
    obj = DynamicWidthObjective(si, field)
    table, itable = validator.table, obj._table
    rng = np.random.default_rng(kind)
    x0, y0, x1, y1 = field.bounds
    passed = refused = 0
    for _ in range(150):
        p = (*rng.uniform([x0, y0], [x1, y1]), rng.uniform(-math.pi, math.pi))
        while checker.margin_at(p[0], p[1]) < 0:  # start in water, where RRT* asks
            p = (*rng.uniform([x0, y0], [x1, y1]), p[2])
        q = (p[0] + rng.normal(0, 300), p[1] + rng.normal(0, 300), rng.uniform(-math.pi, math.pi))
        length = curves.curve_length(kind, *p, *q, 80.0)
        n = max(2, int(length / 0.5))
        pose = kernels.fast.curve_pose
        pts = np.array([pose(kind, *p, *q, 80.0, i / n)[:2] for i in range(n + 1)])
        margins = np.array([kernels.fast.margin_at(table, x, y) for x, y in pts])
        frac = kernels.fast.trace_curve(table, kind, 80.0, *p, *q)
        if frac >= 1.0:
            passed += 1
            assert margins.min() >= 0.0
        elif margins[0] >= 0.0:
            refused += 1
            first_bad = int(np.argmax(margins < 0.0)) / n if (margins < 0).any() else 1.0
            assert frac <= first_bad + 1e-9
        # against a midpoint sum every 0.5 m along the same arc: the kernel's rule at twice
        # the field's resolution differs by its discretisation only
        total = kernels.fast.integrate_curve(itable, kind, 80.0, *p, *q)
        mids = np.array([pose(kind, *p, *q, 80.0, (i + 0.5) / n)[:2] for i in range(n)])
        dense = float(obj.integrand_many(mids).sum() * length / n)
        assert total == pytest.approx(dense, rel=0.05)
        assert total == pytest.approx(kernels.PYTHON["integrate_curve"](
            itable, kind, 80.0, *p, *q), rel=1e-12)
        # a curve that is a straight run costs what the straight kernel says
        h = math.atan2(q[1] - p[1], q[0] - p[0])
        assert kernels.fast.integrate_curve(itable, kind, 80.0, p[0], p[1], h, q[0], q[1], h) \
            == pytest.approx(kernels.fast.integrate_straight(itable, p[0], p[1], q[0], q[1]),
                             rel=1e-9)
    assert passed > 10 and refused > 10
    del obj, validator, checker, si, space


def test_last_valid_lies_on_the_checked_curve(harbour_field):
    field = harbour_field
    space = bounded(ob.DubinsStateSpace(80.0), field)
    setup = PlanningSetup(space, field, 11.0, unit=1.0)
    si, checker, validator = setup.si, setup.checker, setup.validator
    rng = np.random.default_rng(5)
    x0, y0, x1, y1 = field.bounds
    a, b = space.allocState(), space.allocState()
    checked = 0
    for _ in range(200):
        p = (*rng.uniform([x0, y0], [x1, y1]), rng.uniform(-math.pi, math.pi))
        q = (p[0] + rng.normal(0, 500), p[1] + rng.normal(0, 500), rng.uniform(-math.pi, math.pi))
        if checker.margin_at(p[0], p[1]) < 0:
            continue
        a.setXY(p[0], p[1])
        a.setYaw(p[2])
        b.setXY(q[0], q[1])
        b.setYaw(q[2])
        out = [space.allocState(), 0.0]
        if validator.checkMotion(a, b, out):
            continue
        on = curves.curve_pose(curves.DUBINS, *p, *q, 80.0, out[1])
        assert math.hypot(out[0].getX() - on[0], out[0].getY() - on[1]) < 1e-6
        assert checker.margin_at(out[0].getX(), out[0].getY()) >= 0.0
        checked += 1
    assert checked > 10
    del validator, checker, si, space


def test_heading_plans_leave_and_arrive_as_asked(harbour_net, harbour_points):
    """Start north out of the basin, arrive heading south: 5 seeds, iteration-bounded,
    every one plans, keeps the clearance floor and leaves/arrives on its headings."""
    s, g = harbour_points
    for seed in range(1, 6):
        res = plan(harbour_net, s, g, iterations=400, seed=seed, start_heading=math.pi / 2,
                   goal_heading=-math.pi / 2)
        assert exact_clearance(harbour_net, res.xy, 0.5) >= res.required_clearance - 1e-6
        first, last = res.xy[5] - res.xy[0], res.xy[-1] - res.xy[-6]
        assert abs(math.atan2(first[1], first[0]) - math.pi / 2) < 0.1
        assert abs(math.atan2(last[1], last[0]) + math.pi / 2) < 0.1
        # every turn of the sampled curve is no tighter than the turning radius (3 points
        # 2 m apart on an 76 m circle: circumradius 76 m); the joins of legs share a pose
        radius = ShipProfile().v_max / ShipProfile().r_max
        a, b, c = res.xy[:-2], res.xy[1:-1], res.xy[2:]
        ab, bc, ca = (np.hypot(*(u - v).T) for u, v in ((a, b), (b, c), (c, a)))
        cross = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
        ok = (ab > 0.5) & (bc > 0.5)
        circum = ab[ok] * bc[ok] * ca[ok] / np.maximum(2 * cross[ok], 1e-12)
        assert circum.min() >= 0.98 * radius


def test_the_routes_own_curves_answer_when_the_planner_has_no_time(harbour_net,
                                                                   harbour_points):
    s, g = harbour_points
    res = plan(harbour_net, s, g, iterations=5, seed=1, start_heading=math.pi / 2,
               goal_heading=-math.pi / 2)
    assert res.from_route
    assert exact_clearance(harbour_net, res.xy, 0.5) >= res.required_clearance - 1e-6


def test_reverse_plans_with_reeds_shepp_curves(harbour_net, harbour_points):
    s, g = harbour_points
    res = plan(harbour_net, s, g, iterations=400, seed=2, start_heading=math.pi / 2,
               goal_heading=math.pi / 2, reverse=True)  # arrives heading north: astern in
    assert exact_clearance(harbour_net, res.xy, 0.5) >= res.required_clearance - 1e-6
    with pytest.raises(Exception, match="reverse"):
        plan(harbour_net, s, g, iterations=10, reverse=True)


def test_a_heading_into_the_quay_is_refused_saying_which_end(harbour_net, harbour_points):
    s, g = harbour_points
    # the goal's basin is narrow east-west: arriving heading west leaves no room to turn
    with pytest.raises(PlanningError) as exc:
        plan(harbour_net, s, g, iterations=200, seed=1, start_heading=math.pi / 2,
             goal_heading=math.pi)
    text = str(exc.value)
    assert "from the route to the goal at the goal's heading" in text
    assert "from the start" not in text and "more time would not change that" in text
    assert "give it more time" not in text


def test_garsa_runs_get_a_best_cost_in_an_ompl_benchmark(harbour_net, harbour_points,
                                                         harbour_field, tmp_path):
    from ompl import geometric as og
    from ompl import tools as ot
    from ompl import util as ou

    from garsa_ompl.geometric import BestCosts, GarsaPlanner

    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    s, g = harbour_points
    space = bounded(ob.RealVectorStateSpace(2), harbour_field)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    checker = WidthValidityChecker(si, harbour_field, ShipProfile().min_clearance)
    ss.setStateValidityChecker(checker)
    validator = ClearanceMotionValidator(si, checker)
    si.setMotionValidator(validator)
    st, gl = space.allocState(), space.allocState()
    st[0], st[1], gl[0], gl[1] = *s, *g
    ss.setStartAndGoalStates(st, gl, 1e-6)
    objective = DynamicWidthObjective(si, harbour_field)
    ss.setOptimizationObjective(objective)
    ss.setup()
    bench = ot.Benchmark(ss, "garsa")
    garsa = GarsaPlanner(si, harbour_net)
    bench.addPlanner(garsa)
    costs = BestCosts()
    bench.setPostRunEvent(costs)
    req = ot.Request()
    req.maxTime, req.runCount = 0.5, 2
    req.displayProgress = req.saveConsoleOutput = False
    bench.benchmark(req)
    assert costs.apply(bench) == 2
    log = tmp_path / "b.log"
    bench.saveResultsToFile(str(log))
    text = log.read_text()
    assert "best cost REAL" in text
    # the recorded cost is the path's cost under the problem's objective
    assert garsa.best_cost is not None and garsa.best_cost > 0
    assert repr(float(garsa.best_cost)) in text
    del bench, garsa, ss, si, checker, validator, objective, st, gl, space


@pytest.fixture(scope="module")
def harbour_points(harbour):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    return tuple(s), tuple(g)


@pytest.mark.parametrize("kind", [curves.DUBINS, curves.REEDS_SHEPP])
def test_a_curve_in_the_free_zone_costs_its_length_without_a_walk(harbour_field, kind):
    """Where the free distances at a curve's two ends add up to its length, every point of
    it is free (within arc length s of the start or length - s of the goal): the integral is
    the length weight times the length, which a dense sum along the curve confirms."""
    field = harbour_field
    space = bounded(SPACES[kind](20.0), field)
    setup = PlanningSetup(space, field, 11.0, unit=1.0)
    obj = DynamicWidthObjective(setup.si, field, xi=15.0)
    itable = obj._table
    free_at = kernels.fast.free_at
    rng = np.random.default_rng(10 + kind)
    x0, y0, x1, y1 = field.bounds
    skipped = 0
    for _ in range(3000):
        p = (*rng.uniform([x0, y0], [x1, y1]), rng.uniform(-math.pi, math.pi))
        q = (p[0] + rng.normal(0, 40), p[1] + rng.normal(0, 40), rng.uniform(-math.pi, math.pi))
        length = curves.curve_length(kind, *p, *q, 20.0)
        if not (free_at(itable, p[0], p[1]) + free_at(itable, q[0], q[1]) >= length > 0):
            continue
        skipped += 1
        total = kernels.fast.integrate_curve(itable, kind, 20.0, *p, *q)
        assert total == pytest.approx(obj.length_weight * length, rel=1e-12)
        n = max(2, int(length / 0.5))
        pose = kernels.fast.curve_pose
        mids = np.array([pose(kind, *p, *q, 20.0, (i + 0.5) / n)[:2] for i in range(n)])
        assert np.all(obj.integrand_many(mids) == pytest.approx(obj.length_weight, abs=1e-12))
    assert skipped > 30
    del obj, setup, space
