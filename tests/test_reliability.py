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

from garsa_ompl import ParameterError, Waterway, build_network
from garsa_ompl import cli as cli_module
from garsa_ompl.cli import main
from garsa_ompl.geometric import plan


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
    (["assess", "--json", ""], "is a folder"),
])
def test_bad_requests_exit_2_with_one_line(capsys, tmp_path, argv, needle):
    argv = [a if not a.endswith((".xyz", ".bogus")) else str(tmp_path / a) for a in argv]
    assert main(argv) == 2
    assert needle in _one_line(capsys)
    assert list(tmp_path.iterdir()) == []


def test_plot_to_an_existing_folder_is_refused(capsys, tmp_path):
    assert main(["assess", "--plot", str(tmp_path)]) == 2
    assert "is a folder" in _one_line(capsys)
    assert not (tmp_path.parent / f"{tmp_path.name}.png").exists()


def test_a_failed_multi_output_run_leaves_earlier_outputs_untouched(capsys, tmp_path,
                                                                    monkeypatch):
    prev = tmp_path / "prev.json"
    prev.write_text('{"earlier": "run"}\n')
    before = prev.read_bytes()

    def full_disk(path, *args, **kwargs):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(cli_module, "write_gpx", full_disk)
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
    monkeypatch.setattr(cli_module, "assess", interrupted)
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
