"""Pictures and the HTML report are produced without a display and reference no URL."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time

import matplotlib
import numpy as np
import pytest

from garsa_ompl import assess, build_network
from garsa_ompl.app.cli import main
from garsa_ompl.app.plot import plot_assessment, plot_comparison
from tests.oracles import colour_share, one_line

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")


def test_plots_render_headless(tmp_path, harbour, harbour_net):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    res = assess(harbour_net, tuple(s), tuple(g))
    a = plot_assessment(harbour_net, res, tmp_path / "a.png")
    b = plot_comparison(harbour_net, {"route": res.routes[0].xy}, tmp_path / "b.png")
    assert matplotlib.get_backend().lower() == "agg"
    for p in (a, b):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the assessment: the water drawn, the network's narrow (red) and wide (blue) ends of the
    # DWC scale both on it (the 30 m canal, the basin), and route 1's W(s) in the profiles
    # panel below the map
    assert colour_share(a, "#dcebf7", rows=(0.0, 0.6)) > 0.05
    assert colour_share(a, "#b2182b", tol=40, rows=(0.0, 0.6)) > 1e-4
    assert colour_share(a, "#2166ac", tol=40, rows=(0.0, 0.6)) > 1e-4
    assert colour_share(a, "#1b9e77", tol=30, rows=(0.65, 1.0)) > 1e-4
    # the comparison: the path drawn on the map and its clearance along it below
    assert colour_share(b, "#d95f02", tol=30, rows=(0.0, 0.65)) > 1e-4
    assert colour_share(b, "#d95f02", tol=30, rows=(0.7, 1.0)) > 1e-4


def test_report_is_self_contained(tmp_path, capsys):
    assert main(["report", "--out", str(tmp_path / "rep"), "--iterations", "2000"]) == 0
    page = (tmp_path / "rep" / "index.html").read_text()
    body = page.split('<script type="application/json" id="garsa-data">')
    assert len(body) == 2
    # no URL anywhere outside the embedded data (whose strings are names and numbers)
    code = body[0] + body[1].split("</script>", 1)[1]
    assert not re.search(r"https?:|//[a-z0-9.-]+/|url\(|<link|src=", code, flags=re.I)
    assert "Candidate routes" in page and "Paths (one evaluator)" in page
    assert sorted(p.name for p in (tmp_path / "rep").iterdir()) == ["index.html"]


def test_plotting_leaves_the_process_matplotlib_state_alone(tmp_path):
    """No pyplot, no backend switched: a user's interactive session is left as it was."""

    code = ("import sys, matplotlib; matplotlib.use('svg'); "
            "from garsa_ompl import build_network, read_geojson; "
            "from garsa_ompl.io.bundled import bundled_map; "
            "from garsa_ompl.app.plot import plot_assessment; "
            "net = build_network(read_geojson(bundled_map())); "
            f"plot_assessment(net, None, {str(tmp_path / 'n.png')!r}); "
            "print(matplotlib.get_backend(), 'matplotlib.pyplot' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["svg", "False"]
    # the network alone: the water and the ridge coloured by DWC, no routes
    assert colour_share(tmp_path / "n.png", "#dcebf7") > 0.05
    assert colour_share(tmp_path / "n.png", "#b2182b", tol=40) > 1e-4
    assert colour_share(tmp_path / "n.png", "#1b9e77", tol=10) == 0.0


def _page_data(index):

    page = index.read_text(encoding="utf-8")
    return json.loads(re.search(r'<script type="application/json" id="garsa-data">(.*?)'
                                r"</script>", page, flags=re.S).group(1).replace("<\\/", "</"))


def test_report_plans_what_plan_plans_and_times_its_stages(tmp_path, capsys):
    """Issue 26 item 2: the plan's options (here the DWA follower, a seed, keep) reach the
    page, and --verbose times every stage, the two baselines among them."""
    assert main(["report", "--out", str(tmp_path / "rep"), "--iterations", "400", "--seed", "2",
                 "--keep", "0.7", "--follower", "dwa", "--verbose"]) == 0
    out = capsys.readouterr().out
    line = next(t for t in out.splitlines() if t.startswith("timings (s):"))
    for stage in ("read", "network", "assess", "plan", "trajectory", "RRT* baseline",
                  "A* baseline", "score", "page"):
        assert re.search(rf"\b{re.escape(stage)} [0-9.]+", line), stage
    data = _page_data(tmp_path / "rep" / "index.html")
    names = [p["name"] for p in data["paths"]]
    assert names == ["GARSA + RRT* + dwa", "RRT* (length)", "A* (grid)"]
    how = {p["name"]: p["how"] for p in data["paths"]}
    assert "400 iterations" in how["GARSA + RRT* + dwa"]
    assert re.search(r"m cells, .* nodes in the .* ellipse", how["A* (grid)"])
    assert re.search(r"extended until its first solution: [0-9,]+ iterations ran",
                     how["RRT* (length)"])
    assert main(["report", "--out", str(tmp_path / "r2"), "--dt", "0"]) == 2  # range checked


def test_the_page_lonlat_is_the_crs_inverse_within_a_metre(shared_data):
    """Issue 26 item 3: the page's cursor lon/lat, interpolated on its grid as the script
    does, against the chart CRS's own inverse at random points of the chart."""
    import pytest

    pytest.importorskip("pyogrio")
    from garsa_ompl.app.report import _frame, interpolate_lonlat
    from garsa_ompl.io import read_map
    from garsa_ompl.ship import ShipProfile

    cells = sorted((shared_data / "noaa_alaska_kachemak_bay").glob("*/*/*.000"))
    if not cells:
        pytest.skip("the Kachemak Bay cells are not present")
    ww = read_map(cells, ship=ShipProfile(draft=4.0))
    frame = _frame(build_network(ww))
    grid = frame["lonlat"]
    assert grid is not None and frame["fit_error_m"] <= 1.0
    rng = np.random.default_rng(7)
    x0, y0, x1, y1 = ww.water.bounds
    xy = np.column_stack([x0 + rng.random(5000) * (x1 - x0), y0 + rng.random(5000) * (y1 - y0)])
    shown = interpolate_lonlat(grid, xy)
    true = ww.to_map(xy)
    lat = np.radians(true[:, 1])
    err = np.hypot((shown[:, 0] - true[:, 0]) * 111_320 * np.cos(lat),
                   (shown[:, 1] - true[:, 1]) * 110_540)
    assert err.max() <= 1.0


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def test_failed_report_leaves_no_folder(capsys, tmp_path):
    out = tmp_path / "rep"
    assert main(["report", "--out", str(out), "--start", "1,1", "--goal", "2,2"]) == 2
    _one_line(capsys)
    assert not out.exists()


def test_report_takes_the_plans_budget(capsys, tmp_path):
    """Item 7: report had only --iterations (two solves of up to 600 s each)."""
    assert main(["report", "--iterations", "100000000000", "--out", str(tmp_path / "r")]) == 2
    assert "--iterations must be from 1 to" in one_line(capsys)
    assert not (tmp_path / "r").exists()
    t0 = time.perf_counter()
    assert main(["report", "--time", "0.2", "--planner", "GARSA", "--seed", "1", "--out",
                 str(tmp_path / "r")]) == 0
    page = (tmp_path / "r" / "index.html").read_text()
    data = json.loads(page.split('<script type="application/json" id="garsa-data">')[1]
                      .split("</script>", 1)[0])
    assert data["assessment"]["routes"] and "Candidate routes" in page
    assert time.perf_counter() - t0 < 120  # bounded (not a speed target)
