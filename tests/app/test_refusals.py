"""The command line refuses bad input with one line and exit 2, before any work where it can:
malformed or out-of-range numbers, NaN points, folders as outputs, requests that would
exhaust memory; and a fuzz of the options finds no traceback."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import box, mapping

from garsa_ompl import ParameterError, Waterway, build_network, bundled_map, read_geojson
from garsa_ompl.app.cli import main
from garsa_ompl.field.lane import starboard_share
from tests.oracles import one_line

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")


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


def test_network_parameters_are_named_with_the_value_given():
    ww = Waterway.from_geometry(box(0, 0, 500, 100))
    with pytest.raises(ParameterError, match="tolerance must be a number >= 0, got -5"):
        build_network(ww, tolerance=-5)
    with pytest.raises(ParameterError, match="prune_min_m"):
        build_network(ww, prune_min_m=-0.5)
    with pytest.raises(ParameterError, match="ds"):
        build_network(ww, ds=True)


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


CHANNEL = str(bundled_map("channel.geojson"))


def test_an_enormous_xi_is_refused_and_the_share_survives_a_long_skip(capsys):
    """Item 4: xi 1e308 asked starboard_share for an infinite stretch."""
    assert main(["plan", CHANNEL, "--lane", "starboard", "--xi", "1e308"]) == 2
    assert "--xi must be" in one_line(capsys)
    xy = np.array([[0.0, 0.0], [100.0, 0.0]])
    assert math.isnan(starboard_share(xy, np.array([10.0, 10.0]), 70.0, xy, skip_m=1e308))


def test_a_tiny_trajectory_step_is_one_line_before_any_allocation(capsys, tmp_path):
    """Item 5: --dt 1e-9 tried to allocate 6 TiB."""
    from garsa_ompl.errors import ResourceError
    from garsa_ompl.trajectory.ruckig_profile import MAX_SAMPLES, check_samples

    out = tmp_path / "t.csv"
    assert main(["plan", "--iterations", "300", "--trajectory", str(out), "--dt",
                 "1e-9"]) == 2
    assert "--dt must be" in one_line(capsys) and not out.exists()
    with pytest.raises(ResourceError, match="samples"):
        check_samples(1000.0, 1000.0 / (10 * MAX_SAMPLES))
    check_samples(1000.0, 1000.0 / MAX_SAMPLES)  # at the limit: allowed


def test_headings_are_normalised_before_any_check(capsys):
    """Item 9: -90 deg gave "no valid initial states" (a yaw of exactly pi is outside OMPL's
    SO2 bounds) where 270 planned; OMPL's own log lines never reach stderr."""
    from garsa_ompl.geometric import PlanRequest

    a = PlanRequest((0.0, 0.0), (1.0, 0.0), start_heading=math.pi, goal_heading=-math.pi)
    b = PlanRequest((0.0, 0.0), (1.0, 0.0), start_heading=3 * math.pi,
                    goal_heading=-3 * math.pi)
    assert a.start_heading == a.goal_heading == b.start_heading == -math.pi
    code = ("from garsa_ompl.app.cli import main; import sys; sys.exit(main(['plan', "
            "'--start', '562200,5930700,-90', '--goal', '564200,5930950,180', '--iterations', "
            "'200', '--seed', '1']))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode in (0, 2)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) <= 1 and "initial states" not in proc.stderr and "Error:" not in \
        proc.stderr


# -- a fuzz of the command line --------------------------------------------------------------
NUMBERS = st.one_of(st.sampled_from(["0", "-1", "1e308", "-1e308", "inf", "nan", "1e-300",
                                     "3", "0.5", "9" * 40, "", "x", "1,2", "-0"]),
                    st.floats(allow_nan=True, allow_infinity=True).map(repr))


OPTIONS = {
    "assess": ["--xi", "--ds", "--tolerance", "--prune-ratio", "--prune-min", "--beam",
               "--margin", "--length", "--max-routes", "--speed", "--start", "--goal"],
    "network": ["--ds", "--tolerance", "--prune-ratio", "--prune-min"],
    "plan": ["--xi", "--beam", "--margin", "--keep", "--seed", "--start", "--goal", "--dt",
             "--lane", "--planner", "--objective"],
}


FLAGS = ["--all-variants", "--no-corridor", "--repair", "--verbose", "--through-locks"]


@st.composite
def command_lines(draw):
    command = draw(st.sampled_from(sorted(OPTIONS)))
    argv = [command]
    for opt in draw(st.lists(st.sampled_from(OPTIONS[command]), max_size=3, unique=True)):
        argv += [opt, draw(NUMBERS)]
    if draw(st.booleans()):
        argv.append(draw(st.sampled_from(FLAGS)))
    if command == "plan":
        argv += ["--iterations", "50", "--time", "0.2"]
    return argv


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(command_lines())
def test_a_fuzz_of_the_options_finds_no_traceback(capsys, argv):
    """Every run ends in a result (0) or one line on stderr (2); argparse's own usage errors
    are exit 2 too. Anything else escaping main() fails the test with its traceback."""
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse: bad choice or a malformed option
        code = exc.code
    assert code in (0, 2), argv
    err = capsys.readouterr().err.strip()
    if code == 2 and "usage:" not in err:
        assert len(err.splitlines()) == 1 and err.startswith("garsa-ompl: error: "), err
    assert "Traceback" not in err


# -- a fuzz of the fleet command and its files ------------------------------------------------
CELLS = st.one_of(st.sampled_from(["3", "0", "-2", "1_0", "1e9", "nan", "inf", "", "x",
                                   "=cmd|' /C calc'!A0", "9" * 400, "\x1b[2J", "\u202e3"]),
                  st.text(max_size=8), st.floats(allow_nan=True).map(repr))
JSON_VALUES = st.one_of(st.none(), st.booleans(), st.integers(-10**30, 10**30),
                        st.floats(allow_nan=False), st.text(max_size=6),
                        st.lists(st.integers(), max_size=2),
                        st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))
SCHEDULERS = ["", "garbage", "http://127.0.0.1:1", "tcp://127.0.0.1", "ucx://x",
              "tls://127.0.0.1:1", "inproc://x", "tcp://127.0.0.1:99999"]


@st.composite
def fleet_runs(draw):
    """A fleet file (CSV or JSON, odd cells), a places file (odd names and coordinates) and
    odd options."""
    if draw(st.booleans()):
        header = draw(st.lists(st.sampled_from(["name", "draft", "beam", "length", "ukc",
                                                "margin", "air_draft", "v_max", "extra"]),
                               min_size=1, max_size=5))
        rows = [",".join(draw(CELLS).replace(",", ";").replace("\n", " ") for _ in header)
                for _ in range(draw(st.integers(0, 2)))]
        fleet = ("fleet.csv", "\n".join([",".join(header), *rows]) + "\n")
    else:
        entries = [{k: draw(JSON_VALUES) for k in draw(st.lists(st.sampled_from(
            ["name", "draft", "beam", "length", "margin"]), max_size=4, unique=True))}
            for _ in range(draw(st.integers(0, 2)))]
        fleet = ("fleet.json", json.dumps(entries))
    names = draw(st.lists(st.one_of(st.text(max_size=5), st.integers(0, 3)), min_size=0,
                          max_size=3))
    coords = [draw(st.one_of(st.just([562200.0, 5930700.0]), st.just([564200.0, 5930950.0]),
                             st.lists(JSON_VALUES, max_size=3))) for _ in names]
    places = {"type": "FeatureCollection",
              "crs": {"type": "name", "properties": {"name": "EPSG:32632"}},
              "features": [{"type": "Feature", "properties": {"name": n},
                            "geometry": {"type": "Point", "coordinates": c}}
                           for n, c in zip(names, coords, strict=True)]}
    options: list[str] = ["--workers", "1"]
    if draw(st.booleans()):
        options += ["--max-routes", draw(NUMBERS)]
    if draw(st.booleans()):
        options += ["--xi", draw(st.sampled_from(["pianc", "70", "-1", "nan", "1e9"]))]
    if draw(st.integers(0, 4)) == 0:
        options = ["--scheduler", draw(st.sampled_from(SCHEDULERS))]
    return fleet, places, options


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(fleet_runs())
def test_a_fuzz_of_the_fleet_command_finds_no_traceback(tmp_path_factory, capsys, run):
    """Any fleet file, places file and options: a study (0) or one line naming the cause
    (2), never a traceback, a hang or a partial output."""
    (name, text), places, options = run
    d = tmp_path_factory.mktemp("fz")
    (d / name).write_text(text)
    (d / "places.geojson").write_text(json.dumps(places))
    out = d / "out"
    try:
        code = main(["fleet", str(bundled_map()), "--fleet", str(d / name), "--places",
                     str(d / "places.geojson"), "--out", str(out), *options])
    except SystemExit as exc:
        code = exc.code
    assert code in (0, 2)
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err
    if code == 2 and "usage:" not in err:
        assert len(err.splitlines()) == 1 and err.startswith("garsa-ompl: error: "), err
        assert not out.exists() or not any(out.iterdir())
    if code == 0:
        assert sorted(p.name for p in out.iterdir()) == ["access.csv", "access.json",
                                                         "index.html"]
