"""``garsa-ompl encounter`` as a user runs it: a head-on meeting in the bundled channel, the
four outputs with the documented columns and members, the page animated in Chromium, exit 1
for a run that does not arrive (outputs still written), exit 2 with one line for bad input
and nothing written."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from garsa_ompl.app.cli import main
from tests.oracles import colour_share

from .browser import ARTIFACTS, open_page
from .channel import lane

ROOT = Path(__file__).resolve().parents[2]
CHANNEL = ROOT / "maps" / "channel.geojson"
COLUMNS = ["t_s", "lon", "lat", "heading_deg", "speed_kn"]


def _oncoming(tmp_path: Path) -> Path:
    """A ferry sailing the channel's ridge the other way, 12 m to its own starboard."""
    w, lane_xy = lane(12.0, towards_goal=False)
    route = lane_xy[::20]
    pts = w.to_map(route)
    head = math.degrees(math.atan2(*(route[1] - route[0])))  # true: atan2(dx, dy)
    doc = {"targets": [{"name": "Ferry", "position": pts[0].tolist(),
                        "course_deg": head % 360.0, "speed_kn": 5, "length_m": 100,
                        "beam_m": 16, "route": pts[1:].tolist()}]}
    p = tmp_path / "traffic.json"
    p.write_text(json.dumps(doc))
    return p


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("encounter")
    traffic, out = _oncoming(tmp), tmp / "out"
    rc = main(["encounter", str(CHANNEL), "--traffic", str(traffic), "--out", str(out),
               "--lane", "starboard", "--safe-distance", "100", "--dt", "2", "--seed", "1",
               "--iterations", "1500"])
    return rc, out, traffic


def test_outputs_have_the_documented_shape(run):
    rc, out, _ = run
    assert rc == 0
    assert sorted(p.name for p in out.iterdir()) == ["index.html", "own.csv", "summary.json",
                                                     "targets.csv"]
    own = list(csv.DictReader((out / "own.csv").open()))
    tg = list(csv.DictReader((out / "targets.csv").open()))
    assert list(own[0]) == COLUMNS and list(tg[0]) == ["t_s", "name", *COLUMNS[1:]]
    t = [float(r["t_s"]) for r in own]
    assert np.allclose(np.diff(t), 2.0)  # every --dt
    assert [float(r["t_s"]) for r in tg] == t  # one target: the same times
    assert all(0.0 <= float(r["heading_deg"]) < 360.0 for r in own + tg)
    lon = [float(r["lon"]) for r in own]
    assert 9.0 < min(lon) and max(lon) < 11.0  # the channel is at 10 deg E (UTM 32N)
    doc = json.loads((out / "summary.json").read_text())
    for key in ("follower", "collisions", "min_distance_m", "safe_distance_m", "arrived",
                "arrival_s", "path_length_m", "cycle_ms", "encounters"):
        assert key in doc
    assert doc["follower"] == "ruckig" and doc["collisions"] == [] and doc["arrived"]
    assert set(doc["cycle_ms"]) == {"median", "p95", "max"}
    (e,) = doc["encounters"]
    assert set(e) == {"target", "situation", "rule", "cpa_m", "t_cpa_s", "passing_side",
                      "crossed", "own_max_starboard_deg", "own_max_port_deg", "meeting_dwc_m",
                      "verdict"}
    # met in the channel: head-on (Rule 9 and 14), port to port, where the DWC holds both
    assert (e["target"], e["situation"], e["passing_side"], e["verdict"]) == (
        "Ferry", "head-on", "port", "ok")
    assert e["meeting_dwc_m"] >= 16.0 + 16.0
    assert doc["min_distance_m"] == pytest.approx(e["cpa_m"], abs=0.2)


def test_a_run_cut_short_says_why_exits_1_and_still_writes(run, tmp_path, capsys):
    _, _, traffic = run
    out = tmp_path / "short"
    rc = main(["encounter", str(CHANNEL), "--traffic", str(traffic), "--out", str(out),
               "--max-time", "120", "--seed", "1", "--iterations", "1500"])
    assert rc == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "time cap" in err[0] and "Ferry" in err[0]
    doc = json.loads((out / "summary.json").read_text())
    assert doc["arrived"] is False and (out / "index.html").exists()


@pytest.mark.parametrize("extra, needle", [
    (["--traffic", "missing.json"], "no such traffic file"),
    (["--dt", "0"], "--dt"),
    (["--safe-distance", "-5"], "--safe-distance"),
    (["--horizon", "nan"], "--horizon"),
    (["--speed", "500"], "--speed"),
    (["--follower", "apf"], "invalid choice"),
])
def test_bad_input_is_one_line_exit_2_and_nothing_written(run, tmp_path, capsys, extra,
                                                         needle):
    _, _, traffic = run
    out = tmp_path / "never"
    argv = ["encounter", str(CHANNEL), "--traffic", str(traffic), "--out", str(out), *extra]
    with pytest.raises(SystemExit) as exc:
        raise SystemExit(main(argv))
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err
    assert not out.exists()


def test_a_target_on_land_is_named(run, tmp_path, capsys):
    bad = tmp_path / "land.json"
    doc = json.loads(run[2].read_text())
    doc["targets"][0]["position"] = [561200.0, 5931000.0]
    bad.write_text(json.dumps(doc))
    rc = main(["encounter", str(CHANNEL), "--traffic", str(bad), "--out", str(tmp_path / "o")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "target 'Ferry'" in err and "not on the map's water" in err


# -- the page in a real browser ------------------------------------------------------------

def test_the_page_plays_offline_and_shows_the_rule_on_hover(run, browser):
    _, out, _ = run
    index = out / "index.html"
    doc = json.loads((out / "summary.json").read_text())
    page, errors, requests = open_page(browser, index, "window.__garsa !== undefined")
    assert errors == [] and requests == [index.as_uri()]
    own = list(csv.DictReader((out / "own.csv").open()))
    assert page.evaluate("window.__garsa.frames") == len(own)
    # the table row jumps to the target's CPA; the clock says its time
    page.click("#encounters tbody tr")
    k = page.evaluate("window.__garsa.state.k")
    t_cpa = doc["encounters"][0]["t_cpa_s"]
    assert float(own[k]["t_s"]) == pytest.approx(t_cpa, abs=2.0)
    assert f"t = {round(float(own[k]['t_s']))} s" in page.text_content("#clock")
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    shot = ARTIFACTS / "encounter-cpa.png"
    page.screenshot(path=str(shot))
    # the water, own ship (blue) and the target (orange) are drawn
    assert colour_share(shot, "#dcebf7", rows=(0.05, 0.6)) > 0.02
    assert colour_share(shot, "#1f5fbf", tol=30) > 0 and colour_share(shot, "#e0731e", tol=30) > 0
    # hovering the target shows its situation and rule
    at = page.evaluate("""() => { const d = JSON.parse(document.getElementById('garsa-data')
        .textContent), k = window.__garsa.state.k, tg = d.targets[0];
        return window.__garsa.toScreen(tg.x[k], tg.y[k]); }""")
    box = page.locator("#map").bounding_box()
    page.mouse.move(box["x"] + at[0], box["y"] + at[1])
    tip = page.text_content("#tip")
    assert "Ferry: head-on (Rule 14)" in tip and "port" in tip
    # play moves the clock on
    page.click("#play")
    page.wait_for_timeout(800)
    page.click("#play")
    assert page.evaluate("window.__garsa.state.k") > k
    page.close()
