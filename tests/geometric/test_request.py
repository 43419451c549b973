"""One ship, one plan request, one objective registry (issue 14)."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from garsa_ompl import ParameterError, PlanRequest, ShipProfile, plan
from garsa_ompl.app.cli import main
from garsa_ompl.base import objective_names, register_objective, unregister_objective

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
from ompl import base as ob


def _ends(ww):
    s, g = ww.to_local(np.array([ww.default_start, ww.default_goal]))
    return tuple(s), tuple(g)


def test_plan_request_is_validated_once_and_frozen():
    req = PlanRequest((0.0, 0.0), (10.0, 0.0), start_heading=3 * math.pi / 2,
                      goal_heading=-4.0, iterations=np.int64(5))
    assert req.headings == pytest.approx((-math.pi / 2, -4.0 + 2 * math.pi))
    assert req.time_limit == 600.0  # the cap beside iterations
    assert PlanRequest((0.0, 0.0), (1.0, 1.0)).time_limit == 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        req.xi = 3.0  # type: ignore[misc]
    for bad in ({"xi": 0}, {"seed": -1}, {"keep": 1.0}, {"objective": "speed"},
                {"planner": "PRM"}, {"iterations": True}, {"start_heading": 1.0},
                {"length_weight": -1}, {"field_res": math.nan}):
        with pytest.raises(ParameterError):
            PlanRequest((0.0, 0.0), (1.0, 1.0), **bad)


def test_plan_refuses_an_unknown_option(harbour_net):
    s, g = _ends(harbour_net.waterway)
    with pytest.raises(ParameterError, match="unknown plan option"):
        plan(harbour_net, s, g, time=1.0)


def test_an_objective_is_one_factory_and_one_registry_entry(harbour_net):
    made = []

    def straight(si, field, xi, length_weight, unit):
        made.append((xi, unit))
        return ob.PathLengthOptimizationObjective(si)

    register_objective("straight", straight)
    assert "straight" in objective_names()
    with pytest.raises(ParameterError, match="registered already"):
        register_objective("straight", straight)
    try:
        s, g = _ends(harbour_net.waterway)
        res = plan(harbour_net, s, g, objective="straight", corridor=False, iterations=1500,
                   seed=3, planner="RRTConnect")
    finally:
        unregister_objective("straight")
    assert "straight" not in objective_names()
    assert made and made[0] == (70.0, 1000.0)
    assert res.request is not None and res.request.objective == "straight"
    assert res.metrics.in_water


def test_cli_objective_and_pianc_xi(capsys, tmp_path):
    out = tmp_path / "p.json"
    assert main(["plan", "--objective", "length", "--no-corridor", "--iterations", "1500",
                 "--seed", "2", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["path"]["planner"] == "RRTstar" and len(doc["path"]["geometry"]) >= 2
    capsys.readouterr()
    assert main(["assess", "--xi", "pianc", "--beam", "20"]) == 0
    expected = ShipProfile(beam=20.0).pianc_xi()
    assert f"xi = {expected:g} m" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exc:
        main(["assess", "--xi", "wide"])
    assert exc.value.code == 2
    assert "expected metres or 'pianc'" in capsys.readouterr().err


def test_the_ship_supplies_draft_and_ukc_to_chart_loading(tmp_path):
    from garsa_ompl.io import read_map as load_map
    from garsa_ompl.io.bundled import bundled_map

    ship = ShipProfile(draft=7.5, ukc=0.5)
    assert load_map(bundled_map(), ship=ship).water.equals(load_map(bundled_map()).water)
    with pytest.raises(ParameterError, match="not both"):
        load_map(bundled_map(), ship=ship, draft=3.0)
    with pytest.raises(ParameterError):
        ShipProfile(draft=-1.0)


def test_one_arc_length_and_one_spi_text():
    from garsa_ompl.network.spi import spi_json, spi_text
    from garsa_ompl.polyline import arc_length, point_at

    xy = np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 10.0]])
    s = arc_length(xy)
    assert s.tolist() == [0.0, 5.0, 11.0]
    assert point_at(xy, s, 8.0).tolist() == [3.0, 7.0]
    assert spi_text(math.inf) == "inf" and spi_text(1.23456) == "1.23"
    assert spi_json(math.inf) == "inf" and spi_json(1.23456789) == 1.234568


@pytest.fixture(scope="module")
def harbour_points(harbour):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    return tuple(s), tuple(g)


def test_plan_parameters_are_checked(harbour_net, harbour_points):
    s, g = harbour_points
    for kw, needle in ((dict(seed=-1), "seed"), (dict(seed=True), "seed"),
                       (dict(iterations=True), "iterations"), (dict(keep=1.5), "keep"),
                       (dict(time_limit=-1.0), "time limit"), (dict(field_res=0.0), "field_res"),
                       (dict(length_weight=-1.0), "length_weight")):
        with pytest.raises(ParameterError, match=needle):
            plan(harbour_net, s, g, **{"iterations": 10, **kw})
    assert plan(harbour_net, s, g, iterations=np.int64(50)).xy.shape[1] == 2


def test_compass_headings_are_wrapped(harbour_net, harbour_points):
    s, g = harbour_points
    # a heading 4 pi past north-up and one below -pi: wrapped, not refused as invalid states
    res = plan(harbour_net, s, g, planner="RRT", iterations=6000, simplify=False, keep=0.0,
               start_heading=math.pi / 2 + 4 * math.pi, goal_heading=-math.pi / 2 - 2 * math.pi)
    first = res.xy[1] - res.xy[0]
    assert abs(math.atan2(first[1], first[0]) - math.pi / 2) < 0.2
