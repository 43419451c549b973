"""Paths a navigator would accept (issue 33): in wide water the shortest safe path in the
route's topology, not a line round the medial axis; no spurs, no doubling back. Each map has
its shortest safe path in closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import box

from garsa_ompl import ShipProfile, Waterway, build_network
from garsa_ompl.polyline import arc_length
from tests.oracles import exact_clearance

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
from garsa_ompl.geometric import plan  # noqa: E402

#: Within this share of the closed-form shortest safe path.
WITHIN = 1.05


def _net(geometry):
    return build_network(Waterway.from_geometry(geometry, "EPSG:32632"))


def _max_turn(xy: np.ndarray, skip: float = 100.0) -> float:
    """Largest turn (deg) between consecutive legs more than ``skip`` m from both ends."""
    p = shapely.get_coordinates(shapely.simplify(shapely.LineString(xy), 0.5))
    if len(p) < 3:
        return 0.0
    s = arc_length(p)
    h = np.arctan2(*np.diff(p, axis=0)[:, ::-1].T)
    turn = np.degrees(np.abs((np.diff(h) + np.pi) % (2 * np.pi) - np.pi))
    inner = (s[1:-1] > skip) & (s[1:-1] < s[-1] - skip)
    return float(turn[inner].max()) if inner.any() else 0.0


def _around(p, q, corners, r: float) -> float:
    """Closed form: the shortest path from ``p`` to ``q`` over the top of a row of corners
    (x increasing, equal height), keeping ``r`` m from each: tangents to the first and last
    corner's circles, their arcs, and the straight run between the circles' tops."""
    a, b = np.asarray(corners[0], float), np.asarray(corners[-1], float)

    def side(end, c):
        d = np.asarray(end, float) - c
        dist = math.hypot(*d)
        tangent = math.sqrt(dist * dist - r * r)
        base = math.atan2(d[1], d[0])
        best = None
        for sign in (1.0, -1.0):  # the tangent point on the upper side
            ang = base + sign * math.acos(r / dist)
            if best is None or math.sin(ang) > math.sin(best):
                best = ang
        arc = abs(math.atan2(math.sin(math.pi / 2 - best), math.cos(math.pi / 2 - best)))
        return tangent + r * arc

    return side(p, a) + side(q, b) + float(b[0] - a[0])


def test_along_an_open_coast_the_path_keeps_to_the_coast_not_the_ridge():
    """A straight coast and, 20 km off, a chain of islands: the medial axis runs 10 km off
    the coast; start and goal lie 300 m off it, 28 km apart. The shortest safe path is the
    straight line between them (300 m from the coast, more than xi)."""
    sea = box(0, 0, 30_000, 20_000)
    islands = shapely.union_all([box(x, 19_000, x + 1500, 19_600)
                                 for x in range(1000, 29_000, 4000)])
    net = _net(sea.difference(islands))
    s, g = (1000.0, 300.0), (29_000.0, 300.0)
    res = plan(net, s, g, iterations=1500, seed=1)
    straight = math.dist(s, g)
    assert res.metrics.length_m <= WITHIN * straight
    assert float(np.max(res.xy[:, 1])) < 1000.0  # never out to the ridge
    assert _max_turn(res.xy) <= 150.0
    assert exact_clearance(net, res.xy, 2.0) >= res.required_clearance - 1e-6


def test_round_a_headland_the_path_is_the_shortest_safe_one():
    """A 1 km wide headland runs 3 km out from a straight coast between start and goal: the
    shortest path keeping the plan's clearance r from the shore is the tangents to the circles
    of radius r round the headland's corners, their arcs and the run over its top."""
    sea = box(0, 0, 20_000, 12_000).difference(box(9500, 0, 10_500, 3000))
    net = _net(sea)
    s, g = (2000.0, 500.0), (18_000.0, 500.0)
    res = plan(net, s, g, iterations=1500, seed=1)
    r = res.required_clearance
    best = _around(s, g, [(9500.0, 3000.0), (10_500.0, 3000.0)], r)
    assert best - 1.0 <= res.metrics.length_m <= WITHIN * best
    assert _max_turn(res.xy) <= 150.0
    assert exact_clearance(net, res.xy, 1.0) >= r - 1e-6


def test_behind_a_detached_breakwater_the_path_leaves_round_its_nearer_end():
    """A harbour closed off by a detached breakwater with openings at both ends: from a berth
    behind its western half, the shortest safe path leaves by the western opening, round the
    breakwater's end (a circle of the plan's clearance round it)."""
    coast = box(0, 0, 6000, 4000)
    breakwater = box(1000, 1500, 5000, 1530)
    net = _net(coast.difference(breakwater))
    s, g = (1800.0, 700.0), (1800.0, 2600.0)
    res = plan(net, s, g, iterations=1500, seed=1)
    r = res.required_clearance
    # over the western end (1000, 1500..1530) from below to above: two tangents and the arcs
    end = np.array([1000.0, 1515.0])
    rr = r + 15.0  # round the breakwater's 30 m wide end: a stadium, its cap of radius r + 15

    def tangent_and_arc(p):
        d = np.asarray(p) - end
        dist = math.hypot(*d)
        return math.sqrt(dist * dist - rr * rr), math.atan2(d[1], d[0]), math.acos(rr / dist)

    t1, a1, b1 = tangent_and_arc(s)
    t2, a2, b2 = tangent_and_arc(g)
    # the arc runs on the west side from the lower tangent point to the upper one
    lower, upper = a1 - b1, a2 + b2
    arc = (upper - lower) % (2 * math.pi)
    arc = 2 * math.pi - arc if arc > math.pi * 1.5 else arc
    best = t1 + t2 + rr * abs(math.remainder(upper - lower, 2 * math.pi))
    assert res.metrics.length_m <= WITHIN * best
    assert res.metrics.length_m >= math.dist(s, g)
    assert float(np.min(res.xy[:, 0])) > 1000.0 - rr - 60.0  # round the end, not a loop
    assert _max_turn(res.xy) <= 150.0


def test_small_craft_take_the_entrance_they_fit_directly():
    """A basin behind a mole with a 60 m entrance: a 4 m beam boat sails straight through it
    (the closed form is the straight line), no loop outside."""
    sea = box(0, 0, 3000, 3000)
    mole = shapely.union_all([box(0, 1500, 1470, 1520), box(1530, 1500, 3000, 1520)])
    net = _net(sea.difference(mole))
    boat = ShipProfile(beam=4.0, margin=2.0, length=12.0)
    s, g = (1500.0, 800.0), (1500.0, 2300.0)
    res = plan(net, s, g, ship=boat, iterations=1500, seed=1)
    assert res.metrics.length_m <= WITHIN * math.dist(s, g)
    assert _max_turn(res.xy) <= 150.0
    assert exact_clearance(net, res.xy, 0.5) >= res.required_clearance - 1e-6


def test_a_start_by_a_spur_joins_the_route_without_running_out_and_back():
    """A start in the mouth of a dead-end arm off a channel, the goal down the channel: the
    path leaves the arm heading for the goal, no out-and-back along the arm."""
    channel = box(0, 0, 8000, 300)
    arm = box(3800, 300, 4200, 2300)
    net = _net(shapely.union_all([channel, arm]))
    s, g = (4000.0, 500.0), (7500.0, 150.0)
    res = plan(net, s, g, iterations=1500, seed=1)
    assert float(np.max(res.xy[:, 1])) <= 500.0 + 1.0  # not further up the arm
    # the shortest safe path: down out of the arm round its eastern corner, then along
    assert res.metrics.length_m <= WITHIN * (math.dist(s, (4200.0, 300.0))
                                             + math.dist((4200.0, 300.0), g))
    assert _max_turn(res.xy) <= 150.0


def test_open_sea_kilometres_from_any_shore_plans_straight():
    # a 12 NM passage in a 20 NM square of sea: start and goal 7.4 km from the shore. The
    # grid's size is the shores' length there, not the precision the passage needs: this was
    # refused as "start or goal keeps little clearance beyond the ship's need"
    r = 10 * 1852.0
    net = build_network(Waterway.from_geometry(box(-r, -r, r, r), "EPSG:32632"), ds=50.0)
    res = plan(net, (-6 * 1852.0, 0.0), (6 * 1852.0, 0.0), iterations=1500, seed=1)
    assert arc_length(res.xy)[-1] == pytest.approx(12 * 1852.0, rel=1e-3)
    assert res.metrics.min_clearance_m >= 7000.0
