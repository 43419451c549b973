"""Bad input is refused with one line and exit 2, a failed run changes no output, and the
API's parameters are checked (issue 13)."""

from __future__ import annotations

import json
import math
import os
import stat

import numpy as np
import pytest
from shapely.geometry import box, mapping

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")

from garsa_ompl import ParameterError, Waterway, build_network, bundled_map
from garsa_ompl.app import commands as commands_module
from garsa_ompl.app.cli import main
from garsa_ompl.geometric import plan
from garsa_ompl.io import read_geojson


@pytest.fixture(scope="module")
def harbour_points(harbour):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    return tuple(s), tuple(g)


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


@pytest.mark.parametrize("argv,needle", [
    (["plan", "--seed", "-1"], "--seed"),
    (["assess", "--plot", "p.xyz"], "--plot must end in"),
    (["network", "--plot", "n.bogus"], "--plot must end in"),
    (["assess", "--start", "562200,5930700", "--goal", "562200.2,5930700"], "same point"),
    (["assess", "--json", ""], "no file name given"),
])
def test_bad_requests_exit_2_with_one_line(capsys, tmp_path, argv, needle):
    argv = [a if not a.endswith((".xyz", ".bogus")) else str(tmp_path / a) for a in argv]
    assert main(argv) == 2
    assert needle in _one_line(capsys)
    assert list(tmp_path.iterdir()) == []


def test_plot_to_an_existing_folder_is_refused(capsys, tmp_path):
    before = sorted(tmp_path.parent.iterdir())
    assert main(["assess", "--plot", str(tmp_path)]) == 2
    assert "is a folder" in _one_line(capsys)
    assert sorted(tmp_path.parent.iterdir()) == before and list(tmp_path.iterdir()) == []


def test_a_failed_multi_output_run_leaves_earlier_outputs_untouched(capsys, tmp_path,
                                                                    monkeypatch):
    prev = tmp_path / "prev.json"
    prev.write_text('{"earlier": "run"}\n')
    before = prev.read_bytes()

    def full_disk(path, *args, **kwargs):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(commands_module, "write_gpx", full_disk)
    gpx = tmp_path / "r.gpx"
    assert main(["assess", "--json", str(prev), "--gpx", str(gpx)]) == 2
    err = _one_line(capsys)
    assert "r.gpx" in err and ".prev.json." not in err
    assert prev.read_bytes() == before and not gpx.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["prev.json"]  # no temporaries


def test_ctrl_c_prints_one_line_exits_130_and_writes_nothing(capsys, tmp_path, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    out = tmp_path / "a.json"
    monkeypatch.setattr(commands_module, "assess", interrupted)
    assert main(["assess", "--json", str(out)]) == 130
    assert _one_line(capsys) == "garsa-ompl: interrupted"
    assert list(tmp_path.iterdir()) == []


def test_outputs_get_the_users_umask_and_errors_name_the_users_path(capsys, tmp_path):
    out = tmp_path / "a.json"
    old = os.umask(0o022)
    try:
        assert main(["assess", "--json", str(out)]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(out.stat().st_mode) == 0o644
    capsys.readouterr()
    assert main(["assess", "--json", "/proc/self/x.json"]) == 2
    err = _one_line(capsys)
    assert "/proc/self/x.json" in err and ".x.json." not in err


def test_failed_report_leaves_no_folder(capsys, tmp_path):
    out = tmp_path / "rep"
    assert main(["report", "--out", str(out), "--start", "1,1", "--goal", "2,2"]) == 2
    _one_line(capsys)
    assert not out.exists()


def test_geojson_properties_that_are_not_an_object_are_ignored(tmp_path, capsys):
    doc = {"type": "FeatureCollection", "crs": {"type": "name", "properties": {
        "name": "urn:ogc:def:crs:EPSG::32632"}}, "features": [
        {"type": "Feature", "properties": [1], "geometry": mapping(box(0, 0, 2000, 300))},
        {"type": "Feature", "properties": "text", "geometry": mapping(box(2000, 0, 2300, 300))}]}
    path = tmp_path / "odd.geojson"
    path.write_text(json.dumps(doc))
    assert main(["assess", str(path), "--start", "100,150", "--goal", "2200,150"]) == 0


def test_network_parameters_are_named_with_the_value_given():
    ww = Waterway.from_geometry(box(0, 0, 500, 100))
    with pytest.raises(ParameterError, match="tolerance must be a number >= 0, got -5"):
        build_network(ww, tolerance=-5)
    with pytest.raises(ParameterError, match="prune_min_m"):
        build_network(ww, prune_min_m=-0.5)
    with pytest.raises(ParameterError, match="ds"):
        build_network(ww, ds=True)


def test_plan_parameters_are_checked(harbour_net, harbour_points):
    s, g = harbour_points
    for kw, needle in ((dict(seed=-1), "seed"), (dict(seed=True), "seed"),
                       (dict(iterations=True), "iterations"), (dict(keep=1.5), "keep"),
                       (dict(time_limit=-1.0), "time limit"), (dict(field_res=0.0), "field_res"),
                       (dict(length_weight=-1.0), "length_weight")):
        with pytest.raises(ParameterError, match=needle):
            plan(harbour_net, s, g, **{"iterations": 10, **kw})
    assert plan(harbour_net, s, g, iterations=np.int64(50)).xy.shape[1] == 2


def test_iterations_and_time_both_bound_the_solve(harbour_net, harbour_points):
    s, g = harbour_points
    res = plan(harbour_net, s, g, iterations=10**8, time_limit=0.3)
    assert res.solve_time_s < 1.5  # the time limit ended it, not the 1e8 iterations


def test_compass_headings_are_wrapped(harbour_net, harbour_points):
    s, g = harbour_points
    # a heading 4 pi past north-up and one below -pi: wrapped, not refused as invalid states
    res = plan(harbour_net, s, g, planner="RRT", iterations=6000, simplify=False, keep=0.0,
               start_heading=math.pi / 2 + 4 * math.pi, goal_heading=-math.pi / 2 - 2 * math.pi)
    first = res.xy[1] - res.xy[0]
    assert abs(math.atan2(first[1], first[0]) - math.pi / 2) < 0.2


def test_api_entry_points_raise_the_projects_errors_naming_the_parameter(harbour_net):
    from garsa_ompl import GarsaError, assess
    from garsa_ompl.errors import PointError

    with pytest.raises(GarsaError, match="path"):
        read_geojson(123)
    with pytest.raises(ParameterError, match="waterway"):
        build_network(None)
    with pytest.raises(PointError, match="start"):
        assess(harbour_net, "a", "b")
    with pytest.raises(ParameterError, match="max_routes"):
        assess(harbour_net, (562200.0, 5930700.0), (564200.0, 5930950.0), max_routes=True)
    two = assess(harbour_net, (562200.0, 5930700.0), (564200.0, 5930950.0),
                 max_routes=np.int64(2))
    assert len(two.routes) <= 2 and two.truncated
    with pytest.raises(ParameterError, match="network"):
        assess(None, (0.0, 0.0), (1.0, 1.0))


def test_requests_that_would_exhaust_memory_are_refused_up_front(capsys, tmp_path,
                                                                  monkeypatch):
    assert main(["assess", "--ds", "1e-4"]) == 2  # out of its range, before any work
    assert "--ds must be from 0.1" in _one_line(capsys)
    from garsa_ompl.errors import ResourceError

    with pytest.raises(ResourceError, match="would sample the ridge"):  # the library's guard
        build_network(read_geojson(bundled_map()), ds=1e-4)
    # a lon/lat polygon round the globe: no single local projection serves it
    doc = {"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {},
           "geometry": mapping(box(-170.0, -10.0, 170.0, 10.0))}]}
    world = tmp_path / "world.geojson"
    world.write_text(json.dumps(doc))
    assert main(["assess", str(world), "--start", "0,0", "--goal", "10,0"]) == 2
    assert "one local metric projection" in _one_line(capsys)
    # --repair on a self-intersecting ring past the vertex limit (limit lowered for the test)
    import garsa_ompl.water.waterway as waterway_module

    monkeypatch.setattr(waterway_module, "REPAIR_MAX_VERTICES", 3)
    bowtie = {"type": "Polygon", "coordinates": [[[0, 0], [1000, 1000], [1000, 0], [500, -10],
                                                  [0, 1000], [0, 500], [0, 0]]]}
    doc = {"type": "FeatureCollection", "crs": {"type": "name", "properties": {
        "name": "urn:ogc:def:crs:EPSG::32632"}}, "features": [
        {"type": "Feature", "properties": {}, "geometry": bowtie}]}
    bad = tmp_path / "bowtie.geojson"
    bad.write_text(json.dumps(doc))
    assert main(["network", str(bad), "--repair"]) == 2
    assert "--repair handles at most 3" in _one_line(capsys)


def test_nan_coordinates_give_one_line_and_no_warning(tmp_path):
    import subprocess
    import sys

    doc = {"type": "FeatureCollection", "crs": {"type": "name", "properties": {
        "name": "urn:ogc:def:crs:EPSG::32632"}}, "features": [{"type": "Feature",
        "properties": {}, "geometry": {"type": "Polygon", "coordinates": [
            [[0, 0], [1000, 0], [1000, float("nan")], [0, 1000], [0, 0]]]}}]}
    path = tmp_path / "nan.geojson"
    path.write_text(json.dumps(doc))
    for extra in ([], ["--repair"]):
        proc = subprocess.run([sys.executable, "-m", "garsa_ompl.app.cli", "assess", str(path),
                               "--start", "10,10", "--goal", "900,10", *extra],
                              capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2
        assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
        assert "Warning" not in proc.stderr


def test_wrong_types_raise_the_projects_errors(harbour, harbour_net, harbour_points):
    """A wrong-type call anywhere in the public API raises a GarsaError, never a raw
    TypeError/AttributeError/numpy error."""
    from garsa_ompl import GarsaError, assess, medial_axis, spi
    from garsa_ompl.evaluation.evaluate import evaluate_path
    from garsa_ompl.field.axis import ridge_dwc
    from garsa_ompl.field.width_field import WidthField
    from garsa_ompl.io import read_map
    from garsa_ompl.ship import ShipProfile
    from garsa_ompl.trajectory import follow_path, smooth_path

    s, g = harbour_points
    calls = [
        lambda: Waterway.from_geometry(123), lambda: build_network(harbour, ds="a"),
        lambda: assess(harbour_net, s, g, xi="a"), lambda: assess(harbour_net, (1,), g),
        lambda: spi("x"), lambda: spi([]), lambda: evaluate_path(harbour_net, None),
        lambda: evaluate_path(harbour_net, [[0.0, 0.0]]),
        lambda: evaluate_path(None, np.array([s, g])),
        lambda: WidthField.from_network(harbour_net, window=(1, 1, 0, 0)),
        lambda: WidthField.from_network(None), lambda: ridge_dwc(harbour_net, "a", "b"),
        lambda: ShipProfile(beam="a"), lambda: plan(harbour_net, "a", "b"),
        lambda: plan(harbour_net, s, g, planner=3), lambda: plan(harbour_net, s, g, ship="x"),
        lambda: smooth_path(harbour, None, 5.0),
        lambda: follow_path(harbour_net, [[0.0, 0.0]], ShipProfile()),
        lambda: read_map(123), lambda: medial_axis(None),
    ]
    for call in calls:
        with pytest.raises(GarsaError):
            call()
