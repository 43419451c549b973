"""Fleet studies (issue 25): files, rows equal to ``assess``, and real Dask: a LocalCluster,
a scheduler and a worker started as a user would, and a worker killed mid-study."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import shapely

from garsa_ompl import bundled_map
from garsa_ompl.app.cli import main
from garsa_ompl.errors import MapError, ParameterError
from garsa_ompl.fleet import StudyMap, make_tasks, run_study
from garsa_ompl.io.fleet import ACCESS_COLUMNS, read_fleet, read_places

from .killed import run_killing_a_worker

HARBOUR = str(bundled_map())
#: Places of the bundled harbour (EPSG:32632): docks, river ends, and one on land.
PLACES = {"dock 1": (562200.0, 5930700.0), "dock 4": (564200.0, 5930950.0),
          "dock 2": (562200.0, 5931000.0), "river west": (560300.0, 5931505.0),
          "river east": (564800.0, 5931625.0)}
LAND = {"quay": (563000.0, 5930650.0)}
FLEET = """name,draft,beam,margin,length
launch,2,6,2,20
coaster,5,20,5,80
bulker,12,100,45,220
"""


def _places(path: Path, places: dict[str, tuple[float, float]]) -> Path:
    path.write_text(json.dumps({
        "type": "FeatureCollection",
        "crs": {"type": "name", "properties": {"name": "EPSG:32632"}},
        "features": [{"type": "Feature", "properties": {"name": k},
                      "geometry": {"type": "Point", "coordinates": list(v)}}
                     for k, v in places.items()]}))
    return path


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("fleet")
    (d / "fleet.csv").write_text(FLEET)
    return d / "fleet.csv", _places(d / "places.geojson", {**PLACES, **LAND})


@pytest.fixture(scope="module")
def tasks(files):
    fleet, places = files
    return make_tasks(StudyMap((HARBOUR,)), read_fleet(fleet), read_places(places))


@pytest.fixture(scope="module")
def serial(tasks):
    return run_study(tasks)


def _rows(results):
    return [{k: v for k, v in row.items()} for res in results for row in res.rows]


def test_every_class_and_pair_is_a_row_and_the_unreachable_say_why(serial):
    rows = _rows(serial)
    n = len(PLACES) + len(LAND)
    assert len(rows) == 3 * n * (n - 1) // 2
    assert [r.ship for r in serial] == ["launch", "coaster", "bulker"]
    land = [r for r in rows if "quay" in (r["origin"], r["destination"])]
    assert land and all(not r["reachable"] and "'quay' is on land" in r["limit"]
                        for r in land)
    assert all(r["limit_lon"] is not None for r in rows)  # every limit has a position
    by = {s: sum(r["reachable"] for r in rows if r["ship"] == s)
          for s in ("launch", "coaster", "bulker")}
    assert by["launch"] >= by["coaster"] >= by["bulker"]  # a wider ship makes fewer pairs
    wide = [r for r in rows if r["ship"] == "bulker" and not r["reachable"]
            and "quay" not in (r["origin"], r["destination"])]
    assert wide and all(r["limit"].startswith("width ") and "the class needs 95 m" in r["limit"]
                        for r in wide)
    for r in rows:
        if r["reachable"]:
            assert r["min_dwc_m"] >= {"launch": 5, "coaster": 15, "bulker": 95}[r["ship"]]


def test_a_row_is_what_assess_reports_for_that_ship_and_pair(serial, tmp_path, capsys):
    rows = [r for r in _rows(serial) if r["reachable"] and r["ship"] == "coaster"]
    row = rows[len(rows) // 2]
    a, b = PLACES[row["origin"]], PLACES[row["destination"]]
    out = tmp_path / "a.json"
    assert main(["assess", HARBOUR, "--beam", "20", "--margin", "5", "--length", "80",
                 "--start", f"{a[0]},{a[1]}", "--goal", f"{b[0]},{b[1]}", "--max-routes", "20",
                 "--json", str(out)]) == 0
    route = json.loads(out.read_text())["routes"][row["route_rank"] - 1]
    for key in ("spi", "min_dwc_m", "mean_dwc_m", "length_m"):
        assert row[key] == route[key], key
    # the row's line is the route simplified by 2 m
    line, full = shapely.LineString(row["geometry"]), shapely.LineString(route["geometry"])
    assert line.hausdorff_distance(full) <= 2.0 + 0.01
    assert row["geometry"][0] == pytest.approx(route["geometry"][0], abs=0.01)


def test_the_cli_writes_the_table_the_json_and_the_page(files, serial, tmp_path, capsys):
    fleet, places = files
    from garsa_ompl.app.fleet_cli import default_workers

    out = tmp_path / "study"
    # by default: a LocalCluster of one worker a core (in this process without Dask)
    assert main(["fleet", HARBOUR, "--fleet", str(fleet), "--places", str(places), "--out",
                 str(out), "--verbose"]) == 0
    n = default_workers()
    assert f"on {n} worker{'s' if n > 1 else ''}" in capsys.readouterr().out
    assert sorted(p.name for p in out.iterdir()) == ["access.csv", "access.json", "index.html"]
    lines = (out / "access.csv").read_text().splitlines()
    assert lines[0].split(",") == list(ACCESS_COLUMNS)
    doc = json.loads((out / "access.json").read_text())
    assert doc["rows"] == _rows(serial)  # the CLI's study is the library's
    assert len(lines) == 1 + len(doc["rows"])
    assert "garsa-fleet" in (out / "index.html").read_text()


@pytest.mark.parametrize("text,why", [
    ("name,draft\nx,3\n", "row 2, column beam: missing"),
    ("name,draft,beam\nx,three,10\n", "row 2, column draft: not a number"),
    ("name,draft,beam\nx,3,10\nx,4,12\n", "row 3, column name: 'x' is also the name of row 2"),
    ("name,draft,beam,colour\nx,3,10,red\n", "unknown column 'colour'"),
    ("name,draft,beam\nx,-3,10\n", "row 2, column draft"),
    ("name,draft,beam\nx,3,10,99\n", "row 2 has more values"),
    ("name,draft,beam\n", "lists no ship class"),
])
def test_a_bad_fleet_file_is_refused_naming_row_and_column(tmp_path, files, capsys, text, why):
    bad = tmp_path / "fleet.csv"
    bad.write_text(text)
    out = tmp_path / "out"
    assert main(["fleet", HARBOUR, "--fleet", str(bad), "--places", str(files[1]), "--out",
                 str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert why in err and len(err.splitlines()) == 1
    assert not out.exists()  # a failed study writes none of its outputs


def test_bad_places_are_refused(tmp_path, files, capsys):
    fleet = files[0]
    doc = {"type": "FeatureCollection", "crs": {"type": "name",
                                                "properties": {"name": "EPSG:32632"}},
           "features": [{"type": "Feature", "properties": {"name": "a"},
                         "geometry": {"type": "Point", "coordinates": [562200, 5930700]}},
                        {"type": "Feature", "properties": {"name": "a"},
                         "geometry": {"type": "Point", "coordinates": [564200, 5930950]}}]}
    cases = [(doc, "used twice"),
             ({**doc, "features": [doc["features"][0], {
                 "type": "Feature", "properties": {"name": "b"},
                 "geometry": {"type": "Point", "coordinates": [600000, 5930950]}}]},
              "lies off the map"),
             ({**doc, "features": [doc["features"][0], {
                 "type": "Feature", "properties": {"name": "c"},
                 "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}]},
              "not a Point"),
             ({**doc, "features": doc["features"][:1]}, "at least two places")]
    for k, (bad, why) in enumerate(cases):
        p = tmp_path / f"p{k}.geojson"
        p.write_text(json.dumps(bad))
        assert main(["fleet", HARBOUR, "--fleet", str(fleet), "--places", str(p), "--out",
                     str(tmp_path / f"o{k}")]) == 2
        err = capsys.readouterr().err
        assert why in err, (why, err)
        assert not (tmp_path / f"o{k}").exists()
    for argv, why in ((["--places", "chart"], "not one"),
                      (["--places", str(files[1]), "--draft", "3"], "--draft"),
                      (["--places", str(files[1]), "--workers", "0"], "--workers"),
                      (["--places", str(files[1]), "--workers", "2", "--scheduler",
                        "tcp://127.0.0.1:1"], "not both")):
        assert main(["fleet", HARBOUR, "--fleet", str(fleet), *argv, "--out",
                     str(tmp_path / "x")]) == 2
        assert why in capsys.readouterr().err
    with pytest.raises(MapError, match="no such fleet file"):
        read_fleet(tmp_path / "missing.csv")


# -- on Dask ------------------------------------------------------------------------------------

distributed = pytest.importorskip("distributed", reason="needs the 'fleet' extra (dask)")


@pytest.mark.slow
def test_a_local_cluster_of_two_workers_gives_the_serial_table(tasks, serial):
    results = run_study(tasks, workers=2)
    assert _rows(results) == _rows(serial)
    assert len({r.worker for r in results}) >= 1 and all(r.worker for r in results)


@pytest.mark.slow
def test_a_worker_killed_mid_study_costs_nothing(tasks, serial):
    # four tasks on two workers: the first one in, the other worker is killed with the
    # second, which is run again beside the last two
    many = [t.__class__(k, t.map, t.ship_class, t.places, t.xi, t.max_routes)
            for k, t in enumerate([*tasks, tasks[0]])]
    results = run_killing_a_worker(many)
    assert _rows(results) == _rows(serial) + _rows(serial[:1])


def _start(args: list[str]) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)


@pytest.mark.slow
def test_the_cli_runs_on_a_scheduler_and_worker_started_as_a_user_would(files, serial,
                                                                         tmp_path, capsys):
    info = tmp_path / "scheduler.json"
    procs = [_start(["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
                     "--no-dashboard", "--scheduler-file", str(info)])]
    try:
        for _ in range(300):
            if info.exists() and info.stat().st_size:
                break
            time.sleep(0.1)
        address = json.loads(info.read_text())["address"]
        procs.append(_start(["distributed.cli.dask_worker", address, "--nworkers", "1",
                             "--nthreads", "1", "--no-dashboard"]))
        fleet, places = files
        out = tmp_path / "remote"
        assert main(["fleet", HARBOUR, "--fleet", str(fleet), "--places", str(places),
                     "--out", str(out), "--scheduler", address]) == 0
        doc = json.loads((out / "access.json").read_text())
        assert doc["rows"] == _rows(serial)
    finally:
        for p in procs:
            os.killpg(p.pid, signal.SIGTERM)
            p.wait(timeout=30)
    assert main(["fleet", HARBOUR, "--fleet", str(files[0]), "--places", str(files[1]),
                 "--out", str(tmp_path / "none"), "--scheduler", "tcp://127.0.0.1:9"]) == 2
    assert "nothing listens at 127.0.0.1:9" in capsys.readouterr().err


# -- on real charts (skip without ../shared/data) --------------------------------------------

TACOMA_PLACES = {"Commencement Bay": (-122.45066, 47.2879),
                 "Blair Waterway": (-122.37887, 47.25658),
                 "Hylebos Waterway": (-122.38006, 47.27304),
                 "Dalco Passage": (-122.51197, 47.31034)}


def test_a_chart_study_names_depths_bridges_and_equals_assess(shared_data, tmp_path, capsys):
    pytest.importorskip("pyogrio")
    cell = shared_data / "noaa_us5wa22m_tacoma" / "ENC_ROOT" / "US5WA22M" / "US5WA22M.000"
    if not cell.exists():
        pytest.skip(f"{cell} is not present")
    (tmp_path / "fleet.csv").write_text("name,draft,beam,air_draft\ntug,3,10,15\n"
                                        "tanker,11,32,40\n")
    places = tmp_path / "places.geojson"
    places.write_text(json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": k},
         "geometry": {"type": "Point", "coordinates": list(v)}}
        for k, v in TACOMA_PLACES.items()]}))
    out = tmp_path / "study"
    assert main(["fleet", str(cell), "--fleet", str(tmp_path / "fleet.csv"), "--places",
                 str(places), "--out", str(out), "--workers", "2"]) == 0
    rows = json.loads((out / "access.json").read_text())["rows"]
    by = {(r["ship"], r["origin"], r["destination"]): r for r in rows}
    # the Hylebos Waterway lies beyond a bridge too low for the tug's 15 m air draft
    closed = by[("tug", "Commencement Bay", "Hylebos Waterway")]
    assert not closed["reachable"] and "Hylebos Bridge" in closed["limit"]
    assert "6.4 m clear" in closed["limit"] and closed["limit_lat"] > 47.2
    # the tanker's 11 m draft + 1 m UKC is deeper than the bay at the first place
    shallow = by[("tanker", "Commencement Bay", "Blair Waterway")]
    assert not shallow["reachable"] and "too shallow for draft 11 m" in shallow["limit"]
    row = by[("tug", "Commencement Bay", "Blair Waterway")]
    assert row["reachable"] and row["min_depth_m"] is not None
    a, b = TACOMA_PLACES[row["origin"]], TACOMA_PLACES[row["destination"]]
    assert main(["assess", str(cell), "--draft", "3", "--beam", "10", "--air-draft", "15",
                 f"--start={a[0]},{a[1]}", f"--goal={b[0]},{b[1]}", "--max-routes", "20",
                 "--json", str(tmp_path / "a.json")]) == 0
    route = json.loads((tmp_path / "a.json").read_text())["routes"][row["route_rank"] - 1]
    for key in ("spi", "min_dwc_m", "mean_dwc_m", "length_m", "min_depth_m"):
        assert row[key] == route[key], key
    # a place off every chart of the study is bad input: one line, no outputs
    doc = json.loads(places.read_text())
    doc["features"][0]["geometry"]["coordinates"] = [-122.9, 47.6]
    places.write_text(json.dumps(doc))
    assert main(["fleet", str(cell), "--fleet", str(tmp_path / "fleet.csv"), "--places",
                 str(places), "--out", str(tmp_path / "off")]) == 2
    assert "lies off every chart of the study" in capsys.readouterr().err
    assert not (tmp_path / "off").exists()


def test_places_from_a_charts_named_facilities_and_anchorages(shared_data):
    pytest.importorskip("pyogrio")
    from garsa_ompl.io.fleet import chart_places

    cell = shared_data / "noaa_us5bosbe_boston_weymouth"
    if not cell.exists():
        pytest.skip(f"{cell} is not present")
    places = chart_places([cell])
    assert len(places) >= 10
    assert len({p.name for p in places}) == len(places)
    assert {p.source for p in places} <= {f"{c} of the chart" for c in
                                          ("HRBFAC", "BERTHS", "ACHARE", "ACHBRT")}
    assert all(-71.2 < p.xy[0] < -70.7 and 42.1 < p.xy[1] < 42.5 for p in places)


@pytest.mark.slow
def test_the_study_page_works_offline_in_a_browser(files, tmp_path, capsys):
    from tests.app.browser import CHROMIUM, FLAGS
    from tests.app.browser import playwright as _browser

    sync_playwright = _browser()
    fleet, places = files
    out = tmp_path / "page"
    assert main(["fleet", HARBOUR, "--fleet", str(fleet), "--places", str(places), "--out",
                 str(out), "--workers", "1"]) == 0
    doc = json.loads((out / "access.json").read_text())
    index = out / "index.html"
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        errors, requests = [], []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.on("request", lambda r: requests.append(r.url))
        page.goto(index.as_uri())
        page.wait_for_function("window.garsaFleet !== undefined")
        box = page.locator("#matrix").bounding_box()
        lay = page.evaluate("garsaFleet.layout")
        names = [q["name"] for q in doc["places"]]
        for cls in (0, 2):
            page.locator(f'#classes button[data-class="{cls}"]').click()
            i, j = 0, len(names) - 1  # dock 1 against the quay: not reachable, on land
            page.mouse.move(box["x"] + lay["x0"] + (j + 0.5) * lay["cell"],
                            box["y"] + lay["y0"] + (i + 0.5) * lay["cell"])
            text = page.locator("#tip").inner_text()
            ship = doc["classes"][cls]["name"]
            row = next(r for r in doc["rows"] if r["ship"] == ship and
                       {r["origin"], r["destination"]} == {names[i], names[j]})
            assert row["limit"] in text and names[i] in text
        assert errors == [] and requests == [index.as_uri()]
        page.screenshot(path=str(tmp_path / "fleet.png"), full_page=True)
        browser.close()


def test_a_class_the_chart_leaves_no_water_and_two_names_for_one_place_are_rows(shared_data,
                                                                                tmp_path,
                                                                                capsys):
    """Found running the study on every cell set: the Inland ENC's berths (whose depth areas
    hold a bow-tie) crashed --places chart, a class with no water failed the whole study,
    and two places at one point failed it too."""
    pytest.importorskip("pyogrio")
    cells = sorted((shared_data / "ienc_nl_lauwersmeer").rglob("*.000"))
    if not cells:
        pytest.skip("the Lauwersmeer Inland ENC cell is not present")
    from garsa_ompl.io.fleet import chart_places

    places = chart_places(cells)
    assert len(places) >= 10 and all(5.9 < p.xy[0] < 6.5 and 53.2 < p.xy[1] < 53.6
                                      for p in places)
    doc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": n},
         "geometry": {"type": "Point", "coordinates": list(places[k].xy)}}
        for n, k in (("a", 0), ("a again", 0), ("b", 1))]}
    (tmp_path / "p.geojson").write_text(json.dumps(doc))
    (tmp_path / "f.csv").write_text("name,draft,beam,ukc,margin\nyacht,0.3,3,0.1,1\n"
                                    "liner,20,30,1,5\n")
    out = tmp_path / "o"
    assert main(["fleet", *map(str, cells), "--fleet", str(tmp_path / "f.csv"), "--places",
                 str(tmp_path / "p.geojson"), "--out", str(out), "--workers", "1"]) == 0
    rows = json.loads((out / "access.json").read_text())["rows"]
    liner = [r for r in rows if r["ship"] == "liner"]
    assert len(liner) == 3 and all(not r["reachable"] and "no charted water for this class: "
                                   "no water is deep enough for draft 20 m" in r["limit"]
                                   for r in liner)
    same = next(r for r in rows if r["ship"] == "yacht" and r["destination"] == "a again")
    assert same["reachable"] and same["length_m"] == 0.0 and "less than 1 m apart" in same["limit"]


def test_a_json_fleet_and_a_task_too_big_for_a_worker(tmp_path, files, monkeypatch):
    (tmp_path / "fleet.json").write_text(json.dumps({"classes": [
        {"name": "launch", "draft": 2, "beam": 6, "margin": 2},
        {"name": "coaster", "draft": 5, "beam": 20, "air_draft": 30}]}))
    classes = read_fleet(tmp_path / "fleet.json")
    assert [c.name for c in classes] == ["launch", "coaster"]
    assert classes[1].ship.air_draft == 30 and classes[0].ship.min_clearance == 5
    (tmp_path / "bad.json").write_text(json.dumps([{"name": "x", "draft": 2, "beam": "wide"}]))
    with pytest.raises(ParameterError, match="entry 1, column beam: not a number"):
        read_fleet(tmp_path / "bad.json")
    # memory is bounded before any worker starts: a task larger than a worker is refused
    from garsa_ompl.errors import ResourceError
    from garsa_ompl.fleet import study

    monkeypatch.setattr(study, "TASK_BASE_BYTES", 2**50)
    tasks = make_tasks(StudyMap((HARBOUR,)), classes, read_places(files[1]))
    with pytest.raises(ResourceError, match="a task would need about"):
        run_study(tasks, workers=2)


def test_the_page_leaves_the_routes_to_the_json_past_its_limit(files, serial, monkeypatch):
    import re

    from garsa_ompl.app import fleet_page as page
    from garsa_ompl.app.fleet_cli import study_document
    from garsa_ompl.io.fleet import read_fleet, read_places

    fleet, places = files
    doc = study_document(serial, read_fleet(fleet), read_places(places), "EPSG:32632", 70.0,
                         "harbour")
    def embedded(html: str) -> dict:
        return json.loads(re.search(r'id="garsa-fleet">(.*?)</script>', html, re.S).group(1)
                          .replace("<\\/", "</"))
    assert any(r["geometry"] for r in embedded(page.fleet_page(doc))["rows"])
    monkeypatch.setattr(page, "PAGE_ROUTES_MAX", 10)
    html = page.fleet_page(doc)
    assert all("geometry" not in r for r in embedded(html)["rows"])
    assert "they are in access.json" in html
    assert len(embedded(html)["rows"]) == len(doc["rows"])


class _Timed:
    """A task that takes ``seconds`` and says when it started."""

    def __init__(self, index: int, seconds: float) -> None:
        self.index, self.seconds = index, seconds


class _Started:
    def __init__(self, index: int, at: float) -> None:
        self.index, self.at = index, at


def _sleep_task(task: _Timed) -> _Started:
    at = time.time()
    time.sleep(task.seconds)
    return _Started(task.index, at)


def test_a_study_starts_its_costliest_tasks_first():
    """One worker, four tasks given cheapest first: they start costliest first, and the
    results still come back in task order."""
    pytest.importorskip("distributed", reason="needs the 'fleet' extra (dask.distributed)")
    tasks = [_Timed(k, s) for k, s in enumerate((0.1, 0.2, 0.3, 0.4))]
    done = run_study(tasks, workers=1, scheduler=None, fn=_sleep_task, need_bytes=0)
    assert [d.index for d in done] == [0, 1, 2, 3]  # in process: in order
    from dask.distributed import Client, LocalCluster

    from garsa_ompl.fleet.study import run_on_client

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        done = run_on_client(client, tasks, fn=_sleep_task, need_bytes=0,
                             priority=lambda t: t.seconds)
    assert [d.index for d in done] == [0, 1, 2, 3]
    started = sorted(done, key=lambda d: d.at)
    assert [d.index for d in started] == [3, 2, 1, 0]
