"""Reliability, third pass (issue 27): extreme values, headings, datums, seeds, options that
do not apply, and a fuzz of the command line that finds no traceback."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import box, mapping

from garsa_ompl import ParameterError, build_network, bundled_map, read_geojson
from garsa_ompl.app.cli import main
from garsa_ompl.field.lane import starboard_share

from .oracles import one_line

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")

CHANNEL = str(bundled_map("channel.geojson"))


@pytest.mark.parametrize("xi", ["1", "0.1"])
def test_a_tiny_xi_plans(capsys, xi):
    """Item 3: the corridor discs' cap fell below the half beam and left no corridor."""
    assert main(["plan", "--xi", xi, "--iterations", "300", "--seed", "1"]) == 0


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


def test_dwa_decides_at_its_own_period_whatever_the_sample_step(harbour_net, harbour):
    """Item 6: the DWA's time grew as 1/dt^2; it now decides every 0.5 s at least and a
    finer --dt only samples the same trajectory more densely."""
    from garsa_ompl.baselines import dwa_follow
    from garsa_ompl.field.width_field import WidthField
    from garsa_ompl.ship import ShipProfile

    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    route = np.array([s, (s + g) / 2 + (0.0, 40.0), g])
    field = WidthField.from_network(harbour_net, res=5.0)
    coarse = dwa_follow(route, field, ShipProfile(), dt=0.5, max_steps=400).trajectory
    fine = dwa_follow(route, field, ShipProfile(), dt=0.05, max_steps=400).trajectory
    assert np.allclose(np.diff(fine.t), 0.05) and len(fine.t) > 9 * len(coarse.t)
    at = coarse.t[coarse.t <= fine.t[-1]]
    assert np.allclose(np.interp(at, fine.t, fine.x), np.interp(at, coarse.t, coarse.x))
    assert np.allclose(np.interp(at, fine.t, fine.y), np.interp(at, coarse.t, coarse.y))


def test_report_takes_the_plans_budget(capsys, tmp_path):
    """Item 7: report had only --iterations (two solves of up to 600 s each)."""
    assert main(["report", "--iterations", "100000000000", "--out", str(tmp_path / "r")]) == 2
    assert "--iterations must be from 1 to" in one_line(capsys)
    assert not (tmp_path / "r").exists()
    t0 = time.perf_counter()
    assert main(["report", "--time", "0.2", "--planner", "GARSA", "--seed", "1", "--out",
                 str(tmp_path / "r")]) == 0
    assert (tmp_path / "r" / "index.html").stat().st_size > 1000
    assert time.perf_counter() - t0 < 120  # bounded (not a speed target)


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
    assert "orient" in err and len(err) < 300
    assert main(["assess", _lane_map(tmp_path, 90, {"type": "Polygon", "coordinates": []}),
                 *ends]) == 0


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


def test_another_geographic_datum_is_transformed_not_relabelled(capsys, tmp_path):
    """Item 10: EPSG:4267 (NAD27) was read as WGS84: outputs about 100 m off at Tacoma."""
    from pyproj import Transformer

    ring = box(-122.47, 47.27, -122.40, 47.31)
    doc = {"type": "FeatureCollection",
           "crs": {"type": "name", "properties": {"name": "EPSG:4267"}},
           "features": [{"type": "Feature", "properties": {}, "geometry": mapping(ring)}]}
    path = tmp_path / "nad27.geojson"
    path.write_text(json.dumps(doc))
    ww = read_geojson(path)
    assert ww.epsg == "EPSG:4267"
    corner = np.array([[-122.47, 47.27]])
    wgs = np.column_stack(Transformer.from_crs(4267, 4326, always_xy=True).transform(
        *corner.T))
    from garsa_ompl.water.waterway import to_lonlat

    ours = to_lonlat(ww, ww.to_local(corner))
    assert np.allclose(ours, wgs, atol=1e-7)
    shift = np.hypot((wgs[0, 0] - corner[0, 0]) * 75_000, (wgs[0, 1] - corner[0, 1]) * 111_000)
    assert shift > 50.0  # the datum shift is there (about 94 m)
    gpx = tmp_path / "r.gpx"
    assert main(["assess", str(path), "--start", "-122.46,47.28", "--goal", "-122.41,47.30",
                 "--gpx", str(gpx)]) == 0
    assert "(EPSG:4267)" in capsys.readouterr().out


@pytest.mark.parametrize("argv, needle", [
    (["assess", "--tide", "1e308"], "--tide must be"),
    (["assess", "--tolerance", "1e9"], "--tolerance must be"),
    (["assess", "--rtz", "/dev/null", "--speed", "1e308"], "--speed must be"),
    (["assess", "--beam", "1e308"], "--beam must be"),
    (["assess", "--ukc", "inf"], "--ukc must be"),
    (["assess", "--xi", "nan"], "--xi must be"),
    (["plan", "--seed", "-1"], "--seed must be"),
    (["plan", "--keep", "1"], "--keep must be"),
    (["network", "--ds", "0"], "--ds must be"),
])
def test_every_number_has_a_range(capsys, argv, needle):
    """Item 12: 309-digit depths, 1e308 speeds and 1e9 tolerances were accepted."""
    assert main(argv) == 2
    err = one_line(capsys)
    assert needle in err and len(err) < 200


def test_the_ranges_are_in_the_help(capsys):
    with pytest.raises(SystemExit):
        main(["assess", "--help"])
    assert "(range: from -20 to 20 m)" in " ".join(capsys.readouterr().out.split())


@pytest.mark.parametrize("argv, needle", [
    (["assess", "--air-draft", "10"], "--air-draft applies to S-57 charts only"),
    (["assess", "--draft", "5"], "--draft applies to S-57 charts only"),
    (["assess", "--tide", "1"], "--tide applies to S-57 charts only"),
    (["assess", "--bridge-openings"], "--bridge-openings applies"),
    (["assess", "--hazard-buffer", "5"], "--hazard-buffer applies"),
    (["plan", "--follower", "dwa"], "--follower applies with --trajectory"),
    (["plan", "--dt", "0.5"], "--dt applies with --trajectory"),
])
def test_options_that_do_not_apply_are_refused(capsys, argv, needle):
    """Item 13: chart options on a plain map were silently ignored."""
    assert main(argv) == 2
    assert needle in one_line(capsys)


def test_gis_options_on_a_chart_are_refused(capsys):
    from .conftest import SHARED_DATA

    tacoma = SHARED_DATA / "noaa_us5wa22m_tacoma"
    if not tacoma.is_dir():
        pytest.skip(f"chart data not present at {tacoma}")
    assert main(["network", str(tacoma), "--draft", "8", "--layer", "DEPARE"]) == 2
    assert "--layer applies to GIS files" in one_line(capsys)


def test_a_seeded_request_is_reproducible_in_one_process(harbour_net, harbour):
    """Item 14: OMPL's seed took effect once per process."""
    from garsa_ompl import PlanRequest, plan, plan_request

    s, g = (tuple(p) for p in harbour.to_local(np.array([harbour.default_start,
                                                        harbour.default_goal])))
    first = plan(harbour_net, s, g, iterations=2000, seed=11)
    other = plan(harbour_net, s, g, iterations=2000, seed=12)
    again = plan_request(harbour_net, PlanRequest(s, g, iterations=2000, seed=11))
    assert np.array_equal(first.xy, again.xy) and first.vertices == again.vertices
    assert not np.array_equal(first.xy, other.xy) or first.vertices != other.vertices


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


def test_the_library_refuses_nonsense_parameters_with_its_own_errors(harbour):
    with pytest.raises(ParameterError):
        build_network(harbour, ds=float("nan"))
