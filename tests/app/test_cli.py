"""End-to-end CLI: the default run, JSON/GeoJSON outputs, and one-line errors with exit 2."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
import shapely
from shapely.geometry import box, mapping

from garsa_ompl import ShipProfile, bundled_map
from garsa_ompl.app import commands as commands_module
from garsa_ompl.app.cli import main

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")


def test_default_run_prints_a_ranking(capsys):
    assert main(["assess"]) == 0
    out = capsys.readouterr().out
    assert "candidate routes" in out and "SPI" in out
    lines = [ln.split() for ln in out.splitlines()]
    lines = [t for t in lines if len(t) == 7 and t[0].isdigit() and t[1].isdigit()]
    assert len(lines) >= 4 and lines[0][0] == "1"
    # the taut length column: never longer than the ridge's; the canal's route is marked
    # narrower than half the ship's PIANC width and ranked last
    for t in lines:
        assert float(t[4].rstrip("+!x")) <= float(t[3])
    assert lines[-1][4].endswith("!") and "route 1 is 43% longer than route 5" in out


def test_assess_json_has_the_documented_shape(tmp_path, harbour):
    out = tmp_path / "a.json"
    assert main(["assess", str(bundled_map()), "--json", str(out), "--xi", "70"]) == 0
    doc = json.loads(out.read_text())
    assert set(doc) == {"crs", "xi_m", "ds_m", "network", "routes", "max_detour", "pianc_xi_m",
                        "choice"}
    # the canal's route is the shortest the ship fits, and narrower than half its PIANC
    # width: the choice says so
    assert doc["pianc_xi_m"] == pytest.approx(ShipProfile().pianc_xi(), abs=1e-3)
    assert "narrower than half the ship's PIANC one-way channel width" in doc["choice"]
    assert doc["crs"] == "EPSG:32632" and doc["xi_m"] == 70 and doc["ds_m"] == 1
    assert set(doc["network"]) == {"junctions", "dead_ends", "edges", "length_m"}
    assert isinstance(doc["network"]["junctions"], int)
    ranks = [r["rank"] for r in doc["routes"]]
    assert ranks == list(range(1, len(ranks) + 1))
    for r in doc["routes"]:
        assert set(r) == {"rank", "length_m", "mean_dwc_m", "min_dwc_m", "spi", "geometry",
                          "dominated", "variants", "limit", "limit_xy", "taut_length_m",
                          "fits", "tight", "detour"}
        assert r["taut_length_m"] <= r["length_m"] and r["fits"]
        assert r["spi"] == "inf" or isinstance(r["spi"], float)
        # where the route is narrowest (map CRS) and what bounds the water there
        assert isinstance(r["limit"], str) and r["limit"]
        lx, ly = r["limit_xy"]
        assert shapely.contains_xy(harbour.water.buffer(1.0), lx, ly)
        xy = np.array(r["geometry"])
        assert shapely.contains_xy(harbour.water, xy[:, 0], xy[:, 1]).all()  # map CRS
    first = doc["routes"][0]["geometry"][0]
    assert np.allclose(first, harbour.default_start)


def test_assess_geojson_and_network_command(tmp_path):
    gj = tmp_path / "a.geojson"
    assert main(["assess", "--geojson", str(gj)]) == 0
    doc = json.loads(gj.read_text())
    kinds = {f["properties"]["feature"] for f in doc["features"]}
    assert {"pathway", "junction", "dead_end", "route"} <= kinds
    assert doc["crs"]["properties"]["name"].endswith("32632")
    net_gj = tmp_path / "n.geojson"
    assert main(["network", "--geojson", str(net_gj)]) == 0
    feats = json.loads(net_gj.read_text())["features"]
    assert not any(f["properties"]["feature"] == "route" for f in feats)
    pw = [f for f in feats if f["properties"]["feature"] == "pathway"]
    assert all(len(f["properties"]["dwc_m"]) == len(f["geometry"]["coordinates"]) for f in pw)


def test_lonlat_map_takes_lonlat_points(tmp_path, capsys):
    lon0, lat0 = 9.95, 53.54
    p = tmp_path / "lonlat.geojson"
    p.write_text(json.dumps({"type": "Feature", "properties": {},
                             "geometry": mapping(box(lon0, lat0, lon0 + 0.03, lat0 + 0.002))}))
    out = tmp_path / "r.json"
    rc = main(["assess", str(p), "--start", f"{lon0 + 0.002},{lat0 + 0.001}",
               "--goal", f"{lon0 + 0.028},{lat0 + 0.001}", "--json", str(out)])
    assert rc == 0
    doc = json.loads(out.read_text())
    assert doc["crs"] == "EPSG:4326"
    xy = np.array(doc["routes"][0]["geometry"])
    assert np.allclose(xy[0], [lon0 + 0.002, lat0 + 0.001], atol=1e-7)
    assert (xy[:, 1] > lat0).all() and (xy[:, 1] < lat0 + 0.002).all()


def _two_lakes(tmp_path):
    ww = shapely.union_all([box(0, 0, 500, 100), box(600, 0, 1100, 100)])
    p = tmp_path / "lakes.geojson"
    p.write_text(json.dumps({"type": "FeatureCollection",
                             "crs": {"type": "name", "properties": {"name": "EPSG:32632"}},
                             "features": [{"type": "Feature", "properties": {},
                                           "geometry": mapping(ww)}]}))
    return p


@pytest.mark.parametrize("argv,needle", [
    (["assess", "missing.geojson"], "no such map file"),
    (["assess", "--xi", "0"], "--xi must be"),
    (["assess", "--xi", "nan"], "--xi must be"),
    (["assess", "--ds", "-1"], "--ds must be"),
    (["assess", "--max-routes", "0"], "--max-routes"),
    (["assess", "--start", "abc"], "expected X,Y"),
    (["assess", "--start", "561200,5931000"], "on land"),
    (["assess", "--goal", "0,0"], "outside the map"),
    (["assess", "--json", "/nonexistent/dir/a.json"], "output folder does not exist"),
    (["frobnicate"], "invalid choice"),
])
def test_bad_input_gives_one_line_and_exit_2(capsys, argv, needle):
    with pytest.raises(SystemExit) as exc:
        sys.exit(main(argv))
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("garsa-ompl: error:")
    assert needle in err


def test_disconnected_waters_and_bad_map(tmp_path, capsys):
    p = _two_lakes(tmp_path)
    assert main(["assess", str(p), "--start", "100,50", "--goal", "900,50"]) == 2
    assert "not connected" in capsys.readouterr().err
    assert main(["assess", str(p)]) == 2
    assert "--start and --goal" in capsys.readouterr().err
    bad = tmp_path / "bad.geojson"
    bad.write_text("{")
    assert main(["network", str(bad)]) == 2
    assert main(["network", str(tmp_path)]) == 2
    assert "folder" in capsys.readouterr().err  # an ENC folder needs --draft


def test_console_script_runs_without_traceback(tmp_path):
    out = tmp_path / "x.json"
    ok = subprocess.run([sys.executable, "-m", "garsa_ompl.app.cli", "assess", "--json", str(out)],
                        capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0 and out.exists() and ok.stderr == ""
    bad = subprocess.run([sys.executable, "-m", "garsa_ompl.app.cli", "assess", "--start", "1,1"],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1


def test_nothing_half_written_on_failure(tmp_path):
    out = tmp_path / "a.json"
    assert main(["assess", "--start", "1,1", "--json", str(out)]) == 2
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_negative_coordinates_need_no_equals_sign():
    from garsa_ompl.app.cli import join_negative_points

    assert join_negative_points(["assess", "--start", "-122.4,47.2", "--goal", "-1,-2"]) == [
        "assess", "--start=-122.4,47.2", "--goal=-1,-2"]


def _plan_json(tmp_path, name):
    out = tmp_path / name
    proc = subprocess.run([sys.executable, "-m", "garsa_ompl.app.cli", "plan", "--iterations",
                           "300", "--seed", "7", "--json", str(out)], capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "leaked" not in proc.stderr  # OMPL objects are released before exit
    return json.loads(out.read_text())


@pytest.mark.slow
def test_plan_json_and_seeded_runs_are_reproducible(tmp_path, harbour):
    a = _plan_json(tmp_path, "a.json")
    b = _plan_json(tmp_path, "b.json")
    assert set(a) == {"route", "path"}
    assert set(a["path"]) == {"planner", "geometry", "length_m", "min_clearance_m", "min_dwc_m",
                              "spi", "solve_time_s", "p5_clearance_m", "clearance_spi",
                              "offered_clearance_m", "required_clearance_m", "from_route"}
    # the path keeps the clearance its route offers (the floor is 0.8 of it)
    assert a["path"]["min_clearance_m"] >= 0.8 * a["path"]["offered_clearance_m"]
    assert a["path"]["min_clearance_m"] >= a["path"]["required_clearance_m"]
    assert a["path"]["geometry"] == b["path"]["geometry"]
    xy = np.array(a["path"]["geometry"])
    assert shapely.contains_xy(harbour.water, xy[:, 0], xy[:, 1]).all()
    assert np.allclose(xy[0], harbour.default_start)


@pytest.mark.parametrize("argv,needle", [
    (["plan", "--planner", "PRM"], "deadlocks"),
    (["plan", "--planner", "Nope"], "unknown planner"),
    (["plan", "--beam", "100", "--margin", "200"], "wide enough"),
    (["plan", "--start", "562200,5930604"], "too close to the shore"),
    (["plan", "--iterations", "2", "--no-corridor"], "no valid path"),
    (["plan", "--start", "562200,5930700,90"], "heading for both"),
    (["plan", "--reverse"], "--reverse applies with headings"),
    (["plan", "--turning-radius", "50"], "--turning-radius applies with headings"),
    (["plan", "--turning-radius", "0.5", "--start", "562200,5930700,0", "--goal",
      "564200,5930950,180"], "--turning-radius must be from 1 to 10000 m"),
    (["plan", "--start", "562200,5930700,0", "--goal", "564200,5930950,270", "--iterations",
      "200", "--seed", "1"], "from the route to the goal at the goal's heading"),
])
def test_plan_bad_input_exit_2(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1


@pytest.mark.parametrize("suffix,follower", [(".csv", "ruckig"), (".json", "dwa"),
                                             (".geojson", "ruckig")])
def test_plan_trajectory_outputs(tmp_path, capsys, suffix, follower):
    out = tmp_path / f"traj{suffix}"
    assert main(["plan", "--iterations", "3000", "--trajectory", str(out), "--follower",
                 follower]) == 0
    text = capsys.readouterr().out
    assert f"trajectory ({follower}" in text and out.exists()
    if suffix == ".csv":
        header = out.read_text().splitlines()[0].split(",")
        assert header[:9] == ["t", "s", "x", "y", "heading", "speed", "acceleration", "jerk",
                              "turn_rate"]
        assert "0 limit violations" in text
    elif suffix == ".json":
        doc = json.loads(out.read_text())
        assert doc["follower"] == "dwa" and doc["samples"]
    else:
        doc = json.loads(out.read_text())
        assert all("t" in f["properties"] for f in doc["features"])


def test_plan_exports_gpx_track_and_rtz_leg_speeds(tmp_path):
    from garsa_ompl.io import read_rtz

    gpx, rtz = tmp_path / "p.gpx", tmp_path / "p.rtz"
    assert main(["plan", "--iterations", "3000", "--trajectory", str(tmp_path / "t.csv"),
                 "--gpx", str(gpx), "--rtz", str(rtz)]) == 0
    text = gpx.read_text()
    assert "<trkpt" in text and "<time>" in text and "<rtept" in text
    legs = [w["leg"] for w in read_rtz(rtz)["waypoints"][1:]]
    assert legs and all(0 < float(leg["speedMax"]) <= 4.0 * 3600 / 1852 + 0.005 for leg in legs)


def test_plan_with_bitstar_leaves_the_output_clean():
    proc = subprocess.run([sys.executable, "-m", "garsa_ompl.app.cli", "plan", "--planner",
                           "BITstar", "--iterations", "5000"], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == "" and "path:" in proc.stdout


@pytest.mark.slow
def test_first_plan_on_a_fresh_numba_cache_succeeds_within_the_default_budget(tmp_path):
    """Numba compiles (or loads) the kernels before the planner's clock starts: on an empty
    cache the default 1 s plan still solves, and its solve time is the budget, not the
    compilation on top. Outside the corridor, where no route polyline stands in for a
    planner that found nothing, so a compilation eating the budget fails the run."""

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    out = tmp_path / "p.json"
    proc = subprocess.run([sys.executable, "-m", "garsa_ompl.app.cli", "plan", "--no-corridor",
                           "--json", str(out)], capture_output=True, text=True, timeout=300,
                          env=env)
    assert proc.returncode == 0, proc.stderr
    path = json.loads(out.read_text())["path"]
    assert not path["from_route"] and path["solve_time_s"] <= 1.5
    # it really compiled into the empty cache: the ahead-of-time module, or numba's JIT
    # cache where no C compiler could build that
    cache = tmp_path / "numba"
    assert any(cache.rglob("_garsa_kernels_*")) or any(cache.rglob("*.nbi"))


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def test_ctrl_c_prints_one_line_exits_130_and_writes_nothing(capsys, tmp_path, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    out = tmp_path / "a.json"
    monkeypatch.setattr(commands_module, "assess", interrupted)
    assert main(["assess", "--json", str(out)]) == 130
    assert _one_line(capsys) == "garsa-ompl: interrupted"
    assert list(tmp_path.iterdir()) == []
