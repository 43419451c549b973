"""GarsaPlanner is a real ompl.base.Planner: repeated solves, SimpleSetup, Benchmark, exit."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest
import shapely

SCRIPT = textwrap.dedent("""
    import json, sys
    import numpy as np
    from ompl import base as ob, geometric as og, tools as ot, util as ou
    from garsa_ompl import assess, build_network, bundled_map, read_geojson
    from garsa_ompl.base import ClearanceMotionValidator, WidthValidityChecker, bounded
    from garsa_ompl.field.width_field import WidthField
    from garsa_ompl.geometric import GarsaPlanner
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ww = read_geojson(bundled_map())
    net = build_network(ww)
    s, g = ww.to_local(np.array([ww.default_start, ww.default_goal]))
    field = WidthField.from_network(net, res=4.0)
    space = bounded(ob.RealVectorStateSpace(2), field)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    checker = WidthValidityChecker(si, field, 11.0)
    ss.setStateValidityChecker(checker)
    validator = ClearanceMotionValidator(si, checker)
    si.setMotionValidator(validator)
    a, b = space.allocState(), space.allocState()
    a[0], a[1] = s
    b[0], b[1] = g
    ss.setStartAndGoalStates(a, b, 1e-6)
    planner = GarsaPlanner(si, net)
    ss.setPlanner(planner)
    paths = []
    for _ in range(20):  # SimpleSetup solve + clear cycles
        assert ss.solve(1.0) and ss.haveExactSolutionPath()
        p = ss.getSolutionPath()
        paths.append([[p.getState(i)[0], p.getState(i)[1]] for i in range(p.getStateCount())])
        ss.getProblemDefinition().clearSolutionPaths()
    for _ in range(20):  # a fresh problem definition every time
        pdef = ob.ProblemDefinition(si)
        pdef.setStartAndGoalStates(a, b, 1e-6)
        planner.clear()
        planner.setProblemDefinition(pdef)
        assert planner.solve(ob.timedPlannerTerminationCondition(1.0))
        assert pdef.hasExactSolution()
    route = [r for r in assess(net, tuple(s), tuple(g)).routes if r.min_dwc >= 11.0][0]
    refine = GarsaPlanner(si, net, refine="RRTstar", refine_time=0.5)
    ss.setPlanner(refine)
    ss.getProblemDefinition().clearSolutionPaths()
    assert ss.solve(2.0) and ss.haveExactSolutionPath()
    p = ss.getSolutionPath()
    refined = [[p.getState(i)[0], p.getState(i)[1]] for i in range(p.getStateCount())]
    bench = ot.Benchmark(ss, "garsa_planner_test")
    bench.addPlanner(GarsaPlanner(si, net))
    bench.addPlanner(GarsaPlanner(si, net, refine="RRTstar", refine_time=0.2))
    bench.addPlanner(og.RRTstar(si))
    req = ot.Request()
    req.maxTime, req.runCount, req.displayProgress, req.saveConsoleOutput = 0.3, 3, False, False
    bench.benchmark(req)
    bench.saveResultsToFile(sys.argv[1])
    json.dump({"paths": paths, "route": route.xy.tolist(), "width": route.width.tolist(),
               "refined": refined}, open(sys.argv[2], "w"))
    del bench, req, planner, refine, ss, si, checker, validator, a, b
""")


@pytest.mark.slow
def test_garsa_planner_in_simple_setup_and_benchmark(tmp_path):
    script = tmp_path / "run.py"
    script.write_text(SCRIPT)
    log, out = tmp_path / "bench.log", tmp_path / "out.json"
    proc = subprocess.run([sys.executable, str(script), str(log), str(out)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "leaked" not in proc.stderr
    import json

    doc = json.loads(out.read_text())
    first = np.asarray(doc["paths"][0])
    assert all(np.array_equal(first, np.asarray(p)) for p in doc["paths"])
    # the path is the SPI-best route the ship fits, simplified: its vertices lie on the
    # route's polyline and it runs from start to goal
    route = shapely.LineString(doc["route"])
    assert shapely.distance(route, shapely.points(first)).max() < 1e-6
    assert np.allclose(first[0], doc["route"][0]) and np.allclose(first[-1], doc["route"][-1])
    text = log.read_text()
    assert "GARSA" in text and "GARSA+RRTstar" in text and "RRTstar" in text
    # refine mode: a path of its own (not the route's polyline) inside the route's corridor
    refined = np.asarray(doc["refined"])
    assert not np.array_equal(refined, first)
    from garsa_ompl.field.corridor import CorridorDiscs

    discs = CorridorDiscs.of_route(np.asarray(doc["route"]), np.asarray(doc["width"]), 6.0,
                                   280.0, 4.0)
    corridor = discs.polygon().buffer(5.0)  # the field's resolution and the band
    dense = shapely.line_interpolate_point(shapely.LineString(refined),
                                           np.linspace(0, 1, 500), normalized=True)
    assert shapely.contains(corridor, dense).all()
