"""The interactive report page (issue 16): its data, and the page itself in headless Chromium.

The browser tests drive Debian's Chromium (``/usr/bin/chromium``, or ``GARSA_CHROMIUM``) with
Playwright's Python package; they skip, saying why, when either is missing. Screenshots go to
``artifacts/`` at the repository's top (or ``GARSA_ARTIFACTS``).
"""

from __future__ import annotations

import json
import math
import re
import time

import numpy as np
import pytest

from garsa_ompl.app.cli import main
from tests.oracles import colour_share

from .browser import ARTIFACTS, open_page

pytestmark = pytest.mark.slow  # a browser



@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    assert main(["report", "--out", str(out / "rep"), "--iterations", "1500"]) == 0
    assert main(["assess", "--json", str(out / "assess.json")]) == 0
    page = (out / "rep" / "index.html").read_text(encoding="utf-8")
    data = json.loads(re.search(r'<script type="application/json" id="garsa-data">(.*?)'
                                r"</script>", page, flags=re.S).group(1).replace("<\\/", "</"))
    return out / "rep" / "index.html", data, json.loads((out / "assess.json").read_text())


def test_the_embedded_assessment_is_the_assess_json(report):
    _, data, assessed = report
    assert data["assessment"] == assessed
    assert [r["rank"] for r in data["routes"]] == [r["rank"] for r in assessed["routes"]]
    for r, a in zip(data["routes"], assessed["routes"], strict=True):
        assert r["min"] == pytest.approx(a["min_dwc_m"], abs=0.01)
        assert r["length"] == pytest.approx(a["length_m"], abs=0.1)
        # the profile keeps each bin's minimum: it never shows a route wider than it is
        assert min(r["pw"]) <= a["min_dwc_m"] + 0.01


def test_the_page_data_are_local_metres_of_the_same_map(report, harbour_net):
    _, data, _ = report
    ww = harbour_net.waterway
    assert data["bounds"] == pytest.approx(list(ww.water.bounds), abs=0.1)
    r = data["ridge"]
    assert len(r["x"]) == len(r["y"]) == len(r["w"]) > 1000
    xy = np.column_stack([r["x"], r["y"]])
    true = ww.clearance(xy[:, 0], xy[:, 1])
    assert np.all(np.asarray(r["w"]) <= true + 0.11)  # lower bounds (rounded to 0.1 m)


# -- in a real browser -------------------------------------------------------------------------

def _open(browser, index, width=1280, height=800):
    return open_page(browser, index, "window.garsa !== undefined", width, height)


def test_page_loads_offline_with_no_error_and_a_screenshot(report, browser):
    index, _, _ = report
    page, errors, requests = _open(browser, index)
    assert errors == []
    assert requests == [index.as_uri()]  # nothing fetched: no script, style, font or tile
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    shot = ARTIFACTS / "report-1280x800.png"
    page.screenshot(path=str(shot), full_page=True)
    # the map is drawn: the water, the selected route in its colour, start and goal marks
    assert colour_share(shot, "#dcebf7", rows=(0.08, 0.5)) > 0.05
    assert colour_share(shot, "#e0731e", tol=30, rows=(0.08, 0.5)) > 1e-4
    assert colour_share(shot, "#1a9850", tol=30) > 0 and colour_share(shot, "#d73027", tol=30) > 0
    page.close()


def test_clicking_the_second_route_highlights_it_and_changes_the_profile(report, browser):
    index, data, _ = report
    page, errors, _ = _open(browser, index)
    before = page.evaluate("garsa.profileSignature()")
    buttons = page.locator("#routes tbody button")
    assert buttons.count() == len(data["routes"]) >= 2
    buttons.nth(1).click()
    assert page.evaluate("garsa.state.selected") == 1
    assert buttons.nth(1).get_attribute("aria-pressed") == "true"
    assert buttons.nth(0).get_attribute("aria-pressed") == "false"
    assert "selected" in (page.locator("#routes tbody tr").nth(1).get_attribute("class") or "")
    assert page.evaluate("garsa.profileSignature()") != before
    assert "route 2" in page.locator("#profile-title").inner_text()
    assert errors == []
    page.close()


def test_keyboard_tabs_through_the_routes(report, browser):
    index, _, _ = report
    page, _, _ = _open(browser, index)
    page.locator("#routes tbody button").nth(0).focus()
    page.keyboard.press("Tab")
    page.keyboard.press("Enter")
    assert page.evaluate("garsa.state.selected") == 1
    page.close()


def test_hovering_the_ridge_shows_the_dwc_of_the_json(report, browser, harbour_net):
    index, data, assessed = report
    page, errors, _ = _open(browser, index)
    # the narrowest point of route 1, from the page's own data, against the JSON's min DWC
    r0 = data["routes"][0]
    k = int(np.argmin(r0["w"]))
    px, py = page.evaluate(f"garsa.toScreen({r0['x'][k]}, {r0['y'][k]})")
    box = page.locator("#map").bounding_box()
    page.mouse.move(box["x"] + px, box["y"] + py)
    tip = page.locator("#tip")
    assert tip.is_visible()
    shown = float(re.search(r"DWC ([0-9.]+) m", tip.inner_text()).group(1))
    assert abs(shown - assessed["routes"][0]["min_dwc_m"]) <= 1.0
    # and a bare network sample, away from the routes: its exact DWC
    r = data["ridge"]
    j = int(len(r["x"]) * 0.37)
    # zoomed in to 10 px per metre round it, so that the sample under the cursor is j's
    page.evaluate(f"garsa.state.layers.routes = false; garsa.view.cx = {r['x'][j]}; "
                  f"garsa.view.cy = {r['y'][j]}; garsa.view.scale = 10; garsa.redraw()")
    px, py = page.evaluate(f"garsa.toScreen({r['x'][j]}, {r['y'][j]})")
    page.mouse.move(box["x"] + px, box["y"] + py)
    shown = float(re.search(r"DWC ([0-9.]+) m", tip.inner_text()).group(1))
    true = float(harbour_net.waterway.clearance(r["x"][j], r["y"][j]))
    assert shown <= true + 0.11 and abs(shown - r["w"][j]) <= 0.05
    assert errors == []
    page.close()


def test_hovering_the_profile_moves_the_marker_and_zoom_changes_the_view(report, browser):
    index, _, _ = report
    page, errors, _ = _open(browser, index)
    page.locator("#profile").scroll_into_view_if_needed()
    box = page.locator("#profile").bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.3, box["y"] + box["height"] / 2)
    m1 = page.evaluate("garsa.state.marker")
    page.mouse.move(box["x"] + box["width"] * 0.7, box["y"] + box["height"] / 2)
    m2 = page.evaluate("garsa.state.marker")
    assert m1 and m2 and m1 != m2
    page.locator("#map").scroll_into_view_if_needed()
    scale = page.evaluate("garsa.view.scale")
    mbox = page.locator("#map").bounding_box()
    page.mouse.move(mbox["x"] + mbox["width"] / 2, mbox["y"] + mbox["height"] / 2)
    page.mouse.wheel(0, -400)
    page.wait_for_function(f"garsa.view.scale > {scale}")
    page.locator("#zoom-reset").click()
    assert page.evaluate("garsa.view.scale") == pytest.approx(scale)
    page.locator("#zoom-in").click()
    assert page.evaluate("garsa.view.scale") == pytest.approx(scale * 1.25)
    cx = page.evaluate("garsa.view.cx")
    page.mouse.move(mbox["x"] + 200, mbox["y"] + 200)
    page.mouse.down()
    page.mouse.move(mbox["x"] + 300, mbox["y"] + 200)
    page.mouse.up()
    assert page.evaluate("garsa.view.cx") < cx  # dragged right: the view moved west
    assert errors == []
    page.close()


def test_readable_on_a_phone(report, browser):
    index, _, _ = report
    page, errors, _ = _open(browser, index, 390, 844)
    assert page.evaluate("document.documentElement.scrollWidth") <= 390
    assert page.locator("#map").bounding_box()["width"] <= 390
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "report-390.png"), full_page=True)
    assert errors == []
    page.close()


def test_a_chart_page_has_its_refused_areas_with_reasons():
    """Tacoma (skips without ../shared/data): the not-navigable areas for draft 8 m, each
    with why, none overlapping the navigable water."""
    import shapely

    from garsa_ompl import assess, build_network
    from garsa_ompl.app.report import page_data, render_page
    from garsa_ompl.io import read_map
    from garsa_ompl.ship import ShipProfile
    from tests.conftest import SHARED_DATA

    cell = SHARED_DATA / "noaa_us5wa22m_tacoma" / "ENC_ROOT"
    if not cell.exists():
        pytest.skip(f"{cell} is not present (see ../shared/data/README.md)")
    pytest.importorskip("pyogrio")
    ship = ShipProfile(draft=8.0, air_draft=30.0)
    ww = read_map(cell, ship=ship)
    net = build_network(ww)
    s, g = ww.to_local(np.array([(-122.45066, 47.28790), (-122.37887, 47.25658)]))
    data = page_data(net, assess(net, tuple(s), tuple(g)), tuple(s), tuple(g), ship=ship)
    reasons = {a["why"] for a in data["refused"]}
    assert "charted land" in reasons
    assert any(w.startswith("charted ") and "need 9 m" in w for w in reasons)
    for area in data["refused"][:200]:
        ring = np.asarray(area["rings"][0]).reshape(-1, 2)
        poly = shapely.Polygon(ring).buffer(0)
        # simplified by 2 m for display: it may graze the water by that much, no more
        assert poly.intersection(ww.water).area <= 2.5 * poly.length + 1.0
    assert data["chart"] and data["lonlat"] is not None and data["fit_error_m"] < 5.0
    page = render_page(data)
    assert 'id="layer-refused"' in page and "draft 8.0 m" in page
    assert "air draft 30.0 m + 1.0 m" in page
    assert any(w.startswith("under ") for w in reasons)  # the structures too low for her


def test_the_page_works_when_served(report, browser):
    """Served over HTTP (localhost) as well as from file://: one request, no error."""
    import functools
    import http.server
    import threading

    index, _, _ = report
    handler = functools.partial(http.server.SimpleHTTPRequestHandler,
                                directory=str(index.parent))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        page = browser.new_page(viewport={"width": 1280, "height": 800})
        errors, requests = [], []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.on("request", lambda r: requests.append(r.url))
        url = f"http://127.0.0.1:{server.server_address[1]}/index.html"
        page.goto(url)
        page.wait_for_function("window.garsa !== undefined")
        assert errors == [] and requests == [url]
        assert page.evaluate("garsa.data.paths.length") >= 1
        page.close()
    finally:
        server.shutdown()


def test_the_clearance_along_the_paths_is_the_truth(report, harbour_net):
    _, data, _ = report
    garsa = data["paths"][0]
    assert garsa["name"].startswith("GARSA")
    # each bin keeps its minimum: the curve's minimum is the path's min clearance
    assert min(garsa["cc"]) == pytest.approx(garsa["min_clearance"], abs=0.6)
    assert min(garsa["cc"]) >= 0.8 * 70.0 - 1.0  # the path keeps what its route offers


def test_traffic_lanes_are_a_layer_that_names_their_rule(tmp_path, browser):
    """A two-lane scheme of our own: each lane drawn with its direction, and hovering one
    names it with its rule."""
    from garsa_ompl import assess, build_network
    from garsa_ompl.app.report import page_data, render_page
    from garsa_ompl.io import read_map, write_text
    from tests.water.test_traffic import _scheme

    ww = read_map(_scheme(tmp_path))
    net = build_network(ww)
    s, g = ww.default_start, ww.default_goal
    data = page_data(net, assess(net, s, g), s, g)
    assert sorted(a["why"].split("'")[1] for a in data["traffic"]) == ["eastbound",
                                                                       "westbound"]
    index = write_text(tmp_path / "index.html", render_page(data))
    page, errors, _ = _open(browser, index)
    assert page.locator("#layer-traffic").is_checked()
    east = next(a for a in data["traffic"] if "eastbound" in a["why"])
    ring = np.asarray(east["rings"][0]).reshape(-1, 2)
    x, y = ring[:, 0].mean(), ring[:, 1].min() + 60.0  # inside the lane, off the network
    px, py = page.evaluate(f"garsa.toScreen({x}, {y})")
    box = page.locator("#map").bounding_box()
    page.mouse.move(box["x"] + px, box["y"] + py)
    tip = page.locator("#tip")
    assert tip.is_visible()
    assert "'eastbound' (traffic lane, 090 deg): one way" in tip.inner_text()
    assert errors == []
    page.close()


# -- a chart page at chart scale (issue 26) -------------------------------------------------------

KACHEMAK_ENDS = ("--start=-151.413568,59.604770", "--goal=-151.72,59.44")


@pytest.fixture(scope="module")
def chart_page(tmp_path_factory):
    """The Kachemak Bay report (four cells, draft 4 m, Homer Spit -> Seldovia, 40 km)."""
    from tests.conftest import SHARED_DATA

    cells = sorted((SHARED_DATA / "noaa_alaska_kachemak_bay").glob("*/*/*.000"))
    if not cells:
        pytest.skip(f"the Kachemak Bay cells are not under {SHARED_DATA}")
    pytest.importorskip("pyogrio")
    from garsa_ompl.io import read_map
    from garsa_ompl.ship import ShipProfile

    out = tmp_path_factory.mktemp("chart") / "kachemak"
    assert main(["report", *map(str, cells), "--draft", "4", *KACHEMAK_ENDS, "--seed", "1",
                 "--out", str(out)]) == 0
    index = out / "index.html"
    page = index.read_text(encoding="utf-8")
    data = json.loads(re.search(r'<script type="application/json" id="garsa-data">(.*?)'
                                r"</script>", page, flags=re.S).group(1).replace("<\\/", "</"))
    return index, data, read_map(cells, ship=ShipProfile(draft=4.0))


def _metres_apart(lonlat_a, lonlat_b) -> float:
    lat = math.radians(lonlat_b[1])
    return math.hypot((lonlat_a[0] - lonlat_b[0]) * 111_320 * math.cos(lat),
                      (lonlat_a[1] - lonlat_b[1]) * 110_540)


def test_a_chart_page_has_all_three_paths_exact_coordinates_and_answers_fast(chart_page,
                                                                             browser):
    index, data, ww = chart_page
    assert [p["name"] for p in data["paths"]] == ["GARSA + RRT* + ruckig", "RRT* (length)",
                                                  "A* (grid)"]
    assert not data.get("missing")
    page, errors, requests = _open(browser, index)
    assert requests == [index.as_uri()]
    box = page.locator("#map").bounding_box()
    # the cursor's lon/lat against the chart CRS's own inverse, across the chart
    x0, y0, x1, y1 = data["bounds"]
    for fx, fy in ((0.02, 0.03), (0.5, 0.5), (0.9, 0.2), (0.3, 0.85), (0.77, 0.61), (1, 1)):
        px, py = page.evaluate(f"garsa.toScreen({x0 + fx * (x1 - x0)}, {y0 + fy * (y1 - y0)})")
        page.mouse.move(box["x"] + px, box["y"] + py)
        lat, lon = (float(v) for v in re.findall(r"-?[0-9.]+",
                                                 page.locator("#cursor").inner_text()))
        local = page.evaluate(f"garsa.fromScreen({px}, {py})")
        true = ww.to_map(np.array([local]))[0]
        assert _metres_apart((lon, lat), true) <= 1.0
    # hovering the network names a DWC the data holds, with its position
    r = data["ridge"]
    rx, ry, rw = (np.asarray(r[k]) for k in ("x", "y", "w"))
    j = len(rx) // 3
    page.evaluate(f"garsa.view.cx = {rx[j]}; garsa.view.cy = {ry[j]}; "
                  "garsa.view.scale = 2; garsa.state.layers.routes = false; garsa.redraw()")
    px, py = page.evaluate(f"garsa.toScreen({rx[j]}, {ry[j]})")
    page.mouse.move(box["x"] + px, box["y"] + py)
    shown = float(re.search(r"DWC ([0-9.]+) m", page.locator("#tip").inner_text()).group(1))
    near = np.hypot(rx - rx[j], ry - ry[j]) <= 4.0  # 8 px at 2 px a metre
    assert np.min(np.abs(rw[near] - shown)) <= 0.05
    # timings, as a benchmark: printed, not asserted (issue 26: hover <= 30 ms, zoom <= 150)
    page.locator("#zoom-reset").click()
    hover = page.evaluate("""() => { const r = [];
        for (let k = 0; k < 40; k++) { const t = performance.now();
          garsa.hover(40 + (k * 97) % 1100, 40 + (k * 53) % 600); r.push(performance.now() - t); }
        r.sort((a, b) => a - b); return [r[20], r[39]]; }""")
    zoom = page.evaluate("""() => { const r = [], ctx = document.getElementById('map')
          .getContext('2d');
        for (const f of [1.25, 1.25, 1.25, 2, 0.5, 0.8, 0.8, 0.8, 4, 0.25]) {
          const t = performance.now(); garsa.zoom(f, 640, 300); ctx.getImageData(0, 0, 1, 1);
          r.push(performance.now() - t); }
        r.sort((a, b) => a - b); return [r[5], r[9]]; }""")
    moves = []
    for k in range(20):
        t0 = time.perf_counter()
        page.mouse.move(box["x"] + 50 + 40 * k, box["y"] + 100 + 20 * (k % 7))
        moves.append(1000 * (time.perf_counter() - t0))
    size = index.stat().st_size / 1e6
    print(f"\nKachemak page ({size:.1f} MB): hover {hover[0]:.1f} ms median, {hover[1]:.1f} ms "
          f"max in the page; {sorted(moves)[10]:.1f} ms median a pointer move from Playwright; "
          f"zoom redraw {zoom[0]:.1f} ms median, {zoom[1]:.1f} ms max")
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "report-kachemak.png"))
    assert errors == []
    page.close()
