"""Charts as they come (issue 23): obstacles a hull can strike, invalid polygons, locks,
Inland ENC, charts without depth, and refusals that say where and why. Real cells from
../shared/data where they have the case; synthetic cells only for what they lack."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pyproj import Transformer
from shapely.geometry import LineString, Point, Polygon, box

from garsa_ompl import GeometryError, NoRouteError, assess, build_network
from garsa_ompl.app.cli import main
from garsa_ompl.water.charts import CellLayers, ChartRules, chart_water
from tests.conftest import SHARED_DATA

pyogrio = pytest.importorskip("pyogrio")

TACOMA = SHARED_DATA / "noaa_us5wa22m_tacoma"
ERIE = SHARED_DATA / "noaa_us_erie_canal_mohawk"
LAUWERSMEER = SHARED_DATA / "ienc_nl_lauwersmeer"
LAUWERS_A, LAUWERS_B = (6.17383, 53.38989), (6.21040, 53.35908)  # its README's passage
# either side of the lock at Rexford (US5NY3DJ): two gates, charted GATCON CATGAT 4
ERIE_WEST, ERIE_EAST = (-74.045064, 42.880541), (-74.037374, 42.876430)


def _need(path):
    if not path.is_dir():
        pytest.skip(f"chart data not present at {path}")
    return path


def _cells(path):
    return sorted(p for p in path.rglob("*.000"))


def _raw(cell, layer):
    """An independent read (pyogrio directly): geometries and columns of one layer."""
    names = [str(r[0]) for r in pyogrio.list_layers(cell)]
    if layer not in names:
        return [], {}
    meta, _, wkb, fields = pyogrio.raw.read(cell, layer=names.index(layer))
    return list(shapely.from_wkb(wkb)), dict(zip(meta["fields"], fields, strict=True))


def _local(ww, geoms):
    t = Transformer.from_crs(4326, ww.crs, always_xy=True)
    return [shapely.transform(g, lambda xy: np.column_stack(t.transform(xy[:, 0], xy[:, 1])))
            for g in geoms]


def _to_local(ww, lonlat):
    return tuple(ww.to_local(np.array([lonlat]))[0])


# -- obstacles --------------------------------------------------------------------------------
@pytest.mark.slow
def test_every_object_a_hull_can_strike_is_outside_the_water_by_its_buffer():
    """Tacoma at draft 8: dolphins, piles, fixed beacons and buoys (read here with pyogrio
    alone) all keep their buffer from the navigable water; explain names them."""
    from garsa_ompl.io.s57 import read_enc

    _need(TACOMA)
    fixed_buf, buoy_buf = 3.0, 5.0
    ww = read_enc(TACOMA, draft=8.0, structure_buffer=fixed_buf, buoy_buffer=buoy_buf)
    (cell,) = _cells(TACOMA)
    checked = {}
    for layer, radius in (("MORFAC", None), ("PILPNT", fixed_buf), ("BCNLAT", fixed_buf),
                          ("BCNSPP", fixed_buf), ("BOYLAT", buoy_buf), ("BOYSPP", buoy_buf)):
        geoms, cols = _raw(cell, layer)
        cat = cols.get("CATMOR", [None] * len(geoms))
        for g, c in zip(_local(ww, geoms), cat, strict=True):
            r = radius if radius is not None else (buoy_buf if c == 7 else fixed_buf)
            assert ww.water.distance(g) >= r - 1e-6, (layer, ww.water.distance(g))
            checked[layer] = checked.get(layer, 0) + 1
    assert checked.get("MORFAC", 0) >= 4 and checked.get("PILPNT", 0) >= 7
    assert checked.get("BOYSPP", 0) + checked.get("BOYLAT", 0) >= 9
    summary = ww.explain.summary()
    for word in ("mooring dolphins", "piles", "buoy"):
        assert word in summary
    # explain names the object a point is too close to
    geoms, cols = _raw(cell, "MORFAC")
    dolphins = [g for g, c in zip(_local(ww, geoms), cols["CATMOR"], strict=True) if c == 1]
    near = min(dolphins, key=lambda g: ww.water.distance(g))
    probe = np.asarray(near.coords[0]) + np.array([1.0, 0.0])
    assert "mooring dolphin" in ww.explain(*probe)
    reasons = [why for _, why in ww.explain.refused_areas(ww.water)]
    assert any("mooring dolphin" in why for why in reasons)


@pytest.mark.slow
def test_verbose_counts_what_the_chart_rules_cut(capsys):
    _need(TACOMA)
    assert main(["network", str(TACOMA), "--draft", "8", "--verbose"]) == 0
    err = capsys.readouterr().err
    assert "chart:" in err and "mooring dolphins" in err and "cut" in err


# -- invalid polygons -------------------------------------------------------------------------
@st.composite
def bad_cells(draw):
    """A cell of one deep square depth area, made invalid in one of the ways charts are:
    a bow-tie, a self-intersecting spike, a zero-area sliver, a repeated ring."""
    kind = draw(st.sampled_from(["bowtie", "spike", "sliver", "ring", "valid"]))
    s = draw(st.floats(200.0, 2000.0)) / 111_000.0  # degrees
    x0, y0 = -122.4, 47.25
    square = box(x0, y0, x0 + s, y0 + s)
    bad = {"bowtie": Polygon([(x0, y0), (x0 + s, y0 + s), (x0 + s, y0), (x0, y0 + s)]),
           "spike": Polygon([(x0, y0), (x0 + s, y0), (x0 + s, y0 + s), (x0 + 2 * s, y0),
                             (x0 + s / 2, y0 + s), (x0, y0 + s)]),
           "sliver": Polygon([(x0, y0), (x0 + s, y0), (x0 + 2 * s, y0)]),
           "ring": Polygon([(x0, y0), (x0 + s, y0), (x0 + s, y0 + s), (x0, y0 + s),
                            (x0, y0), (x0 + s, y0), (x0 + s, y0 + s), (x0, y0 + s)]),
           "valid": square}[kind]
    depth = draw(st.sampled_from([2.0, 12.0]))
    land = [box(x0 + s * 0.4, y0 + s * 0.4, x0 + s * 0.6, y0 + s * 0.6)] if draw(
        st.booleans()) else []
    return CellLayers("X.000", 5, np.array([square, bad], dtype=object),
                      np.array([12.0, depth]), land=land, coverage=[square.buffer(s)])


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(bad_cells())
def test_invalid_chart_polygons_never_raise_a_geos_error(cell):
    try:
        ww = chart_water([cell], ChartRules(draft=5.0))
    except GeometryError:
        return  # a clear refusal is fine; a GEOS traceback is not
    assert ww.water.is_valid and ww.water.area > 0


@pytest.mark.slow
def test_the_lauwersmeer_cell_with_self_intersecting_depth_areas_assesses_and_plans(capsys):
    """Its README's passage; the cell's two bow-tie DEPARE ended in a GEOS traceback."""
    pytest.importorskip("ompl")
    _need(LAUWERSMEER)
    base = [str(LAUWERSMEER), "--draft", "4", "--start", ",".join(map(str, LAUWERS_A)),
            "--goal", ",".join(map(str, LAUWERS_B))]
    assert main(["assess", *base, "--verbose"]) == 0
    out = capsys.readouterr()
    assert "invalid chart polygons repaired" in out.err
    assert "route 1 is narrowest" in out.out and "charted" in out.out
    assert "waterway axis" in out.out  # Inland ENC wtwaxs
    assert main(["plan", *base, "--iterations", "300", "--seed", "1"]) == 0


# -- refusals that say where and why ---------------------------------------------------------
@pytest.mark.slow
def test_a_passage_closed_by_lock_gates_says_so_and_passes_with_through_locks(capsys, tmp_path):
    _need(ERIE)
    base = [str(ERIE), "--draft", "2", f"--start={ERIE_WEST[0]},{ERIE_WEST[1]}",
            f"--goal={ERIE_EAST[0]},{ERIE_EAST[1]}"]
    assert main(["assess", *base]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "not connected" in err
    assert "lock gates" in err and "--through-locks" in err
    assert "-74.04" in err and "42.87" in err  # where, in the map's lon/lat
    out = tmp_path / "a.json"
    assert main(["assess", *base, "--through-locks", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "passes 1 lock" in text
    (route, *_) = json.loads(out.read_text())["routes"]
    assert route["locks"] and "lock gates" in route["locks"][0]
    assert isinstance(route["limit"], str) and len(route["limit_xy"]) == 2


@pytest.mark.slow
def test_plan_through_a_lock_names_it_and_a_ship_too_wide_is_told_where(capsys):
    pytest.importorskip("ompl")
    _need(ERIE)
    base = ["plan", str(ERIE), "--draft", "2", f"--start={ERIE_WEST[0]},{ERIE_WEST[1]}",
            f"--goal={ERIE_EAST[0]},{ERIE_EAST[1]}", "--through-locks",
            "--structure-buffer", "0.5", "--iterations", "1500", "--seed", "1"]
    assert main([*base, "--beam", "6", "--margin", "1"]) == 0
    assert "locks: the path passes 1" in capsys.readouterr().out
    assert main([*base, "--beam", "30"]) == 2
    err = capsys.readouterr().err
    assert "no route is wide enough" in err and " at -74.04" in err and "bounded by" in err
    assert "--structure-buffer" in err


@pytest.mark.slow
def test_a_lock_basin_is_checked_against_the_ship():
    """Inland ENC lokbsn 'sluiskolk Robbengatsluis': 74.6 m long, 9.1 m wide (horcll,
    horclw); closed without through_locks, too short for an 80 m ship, water for a 60 m one."""
    from garsa_ompl.io.s57 import find_cells, read_cell

    _need(LAUWERSMEER)
    (cell,) = find_cells([LAUWERSMEER])
    layers = read_cell(cell)  # read once, the rules applied four ways
    (lock,) = layers.locks
    assert lock.name == "sluiskolk Robbengatsluis"
    assert lock.length == pytest.approx(74.6) and lock.width == pytest.approx(9.1)

    def water(**rules):
        return chart_water([layers], ChartRules(draft=1.0, structure_buffer=0.5, **rules))

    closed = water()
    basin = _local(closed, [lock.geometry])[0]
    c = basin.representative_point()
    assert closed.water.intersection(basin).area < 1.0
    assert "closed without --through-locks" in closed.explain(c.x, c.y)
    long_ship = water(through_locks=True, beam=8.0, length=80.0)
    assert "74.6 m long, ship 80 m" in long_ship.explain(c.x, c.y)
    fits = water(through_locks=True, beam=8.0, length=60.0)
    assert fits.water.intersection(basin).area > 0.5 * basin.area
    assert [lk.name for lk in fits.locks] == ["sluiskolk Robbengatsluis"]
    wide = water(through_locks=True, beam=10.0, length=60.0)
    assert "9.1 m wide, beam 10 m" in wide.explain(c.x, c.y)


@pytest.mark.slow
def test_inland_enc_bridges_are_read_from_their_lower_case_class():
    """IENC `bridge` (with `catbrg`) is S-57's BRIDGE: its clearances count for the air
    draft, and an opening bridge is recognised by its lower-case category."""
    from garsa_ompl.io.s57 import find_cells, read_cell

    _need(LAUWERSMEER)
    (cell,) = find_cells([LAUWERSMEER])
    names = {str(r[0]) for r in pyogrio.list_layers(cell.path)}
    assert "bridge" in names and "BRIDGE" not in names  # charted only as the IENC class
    overheads = read_cell(cell).overheads
    assert len(overheads) == 5 and {o.layer for o in overheads} == {"BRIDGE"}
    assert any(o.opening for o in overheads)
    assert any(o.verccl == pytest.approx(4.7) for o in overheads)


def test_a_canal_without_charted_depth_is_refused_or_taken_as_assumed():
    """A cell whose canal (CANALS) has no depth area: refused saying so, or navigable with
    assume_depth (a synthetic cell: the shared charts chart every canal's depth)."""
    x0, y0 = -73.9, 42.8
    sea = box(x0, y0, x0 + 0.01, y0 + 0.01)
    canal = box(x0 + 0.01, y0 + 0.004, x0 + 0.03, y0 + 0.006)
    cell = CellLayers("C.000", 5, np.array([sea], dtype=object), np.array([1.0]),
                      coverage=[box(x0, y0, x0 + 0.03, y0 + 0.01)], undepthed=[canal])
    with pytest.raises(GeometryError, match="--assume-depth"):
        chart_water([cell], ChartRules(draft=3.0))
    ww = chart_water([cell], ChartRules(draft=3.0, assume_depth=5.0))
    assert ww.water.area > 0.9 * _local(ww, [canal])[0].area
    c = _local(ww, [canal])[0].centroid
    assert ww.depth_at(np.array([[c.x, c.y]]))[0] == pytest.approx(5.0)
    sea_ww = chart_water([cell], ChartRules(draft=0.5, ukc=0.0))  # the sea is 1 m deep
    assert "depth is not charted" in sea_ww.explain(c.x, c.y)


def test_a_route_says_where_it_is_narrowest_and_what_bounds_it():
    """A channel narrowed by a pile: the route's limit is the pile's buffer, at the pile."""
    x0, y0 = -122.4, 47.25
    channel = box(x0, y0, x0 + 0.02, y0 + 0.0009)  # about 1500 m by 100 m
    pile = Point(x0 + 0.01, y0 + 0.0002)
    from garsa_ompl.network.routes import route_limit
    from garsa_ompl.water.charts import ChartedObstacle

    cell = CellLayers("P.000", 5, np.array([channel], dtype=object), np.array([20.0]),
                      coverage=[channel.buffer(0.001)],
                      obstacles=[ChartedObstacle(pile, "PILPNT", "pile", False, "P 7")])
    ww = chart_water([cell], ChartRules(draft=5.0, structure_buffer=3.0))
    net = build_network(ww)
    a = _to_local(ww, (x0 + 0.001, y0 + 0.00045))
    b = _to_local(ww, (x0 + 0.019, y0 + 0.00045))
    (route,) = assess(net, a, b).routes
    limit = route_limit(ww, route)
    assert "3 m --structure-buffer of a pile 'P 7'" in limit.text
    p = _local(ww, [pile])[0]
    assert math.hypot(limit.xy[0] - p.x, limit.xy[1] - p.y) < 60.0
    with pytest.raises(NoRouteError):
        island = box(x0 + 0.005, y0 - 0.001, x0 + 0.006, y0 + 0.002)
        cut = CellLayers("Q.000", 5, np.array([channel], dtype=object), np.array([20.0]),
                         land=[island], coverage=[channel.buffer(0.001)])
        split = chart_water([cut], ChartRules(draft=5.0))
        assess(build_network(split), _to_local(split, (x0 + 0.001, y0 + 0.00045)),
               _to_local(split, (x0 + 0.019, y0 + 0.00045)))


def test_a_separation_names_the_gate_nearest_the_line():
    """Two basins joined by a channel with a lock gate: the refusal names the gate and where
    it is; taken away, a barrier gives back only the water it took."""
    from garsa_ompl.water.charts import ChartedObstacle

    x0, y0 = -73.9, 42.8
    water = shapely.union_all([box(x0, y0, x0 + 0.01, y0 + 0.01),
                               box(x0 + 0.02, y0, x0 + 0.03, y0 + 0.01),
                               box(x0 + 0.009, y0 + 0.0045, x0 + 0.021, y0 + 0.0055)])
    gate = LineString([(x0 + 0.015, y0 + 0.004), (x0 + 0.015, y0 + 0.006)])
    cell = CellLayers("G.000", 5, np.array([water], dtype=object), np.array([10.0]),
                      coverage=[water.buffer(0.001)],
                      gates=[ChartedObstacle(gate, "GATCON", "lock gate", False, "Lock 9")])
    ww = chart_water([cell], ChartRules(draft=3.0))
    a = _to_local(ww, (x0 + 0.005, y0 + 0.005))
    b = _to_local(ww, (x0 + 0.025, y0 + 0.005))
    text = ww.separation(a, b)
    assert "lock gate 'Lock 9': closed without --through-locks" in text
    assert f"{x0 + 0.015:.4f}" in text
    opened = chart_water([cell], ChartRules(draft=3.0, through_locks=True))
    assert opened.part_index(a) == opened.part_index(b)
    assert opened.locks and opened.locks[0].name == "Lock 9"


# -- refusals that name every cause, and only those (issue 34) -------------------------------
HYLEBOS_UP = (-122.373962, 47.269426)  # up the Hylebos Waterway, past its bascule bridge
TACOMA_BAY = (-122.45066, 47.28790)


@pytest.mark.slow
def test_a_passage_cut_by_a_bridge_names_it_and_where_and_nothing_else(capsys):
    _need(TACOMA)
    base = ["assess", str(TACOMA), "--draft", "4", "--air-draft", "10",
            f"--start={TACOMA_BAY[0]},{TACOMA_BAY[1]}", f"--goal={HYLEBOS_UP[0]},{HYLEBOS_UP[1]}"]
    assert main(base) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    # the one bridge that cuts it, with its place (between the two waters), and no other of
    # the chart's 24 low bridges, cables and pipelines
    assert err.count("under ") == 1 and "Hylebos Bridge East 11th Street" in err
    assert " at -122.394" in err and "47.277" in err and "--bridge-openings" in err
    assert main([*base, "--bridge-openings"]) == 0  # a bascule bridge opens clear


@pytest.mark.slow
def test_closed_lock_gates_are_each_named_together(capsys):
    _need(ERIE)
    assert main(["assess", str(ERIE), "--draft", "2", f"--start={ERIE_WEST[0]},{ERIE_WEST[1]}",
                 f"--goal={ERIE_EAST[0]},{ERIE_EAST[1]}", "--verbose"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    first = [ln for ln in lines if "error:" in ln][0]
    assert "cut by, together:" in first and first.count("lock gates") == 2
    assert first.count(" at -74.04") == 2  # both gates, each where it is
    assert "structure-buffer" not in first  # a buffer inside the gates' area is not a cause


@pytest.mark.slow
def test_an_inland_enc_swing_bridge_clears_with_bridge_openings():
    """Lauwersmeer's opening bridges chart a closed clearance (4.7 m) and no open one:
    swing and bascule spans leave the channel clear when open."""
    _need(LAUWERSMEER)
    from garsa_ompl.io import read_map
    from garsa_ompl.ship import ShipProfile

    ship = ShipProfile(draft=1.0, air_draft=8.0)
    shut = read_map([LAUWERSMEER], ship=ship, assume_depth=3.0)
    open_ = read_map([LAUWERSMEER], ship=ship, assume_depth=3.0, bridge_openings=True)
    (closed,) = [o for o in shut.overheads if o.opening and o.clearance == 4.7]
    (opened,) = [o for o in open_.overheads if o.opening and o.geometry.equals(closed.geometry)]
    assert closed.blocks and not opened.blocks and math.isinf(opened.clearance)
    assert "opens clear of the channel: --bridge-openings" in closed.describe(8.0, 1.0)


@pytest.mark.slow
def test_a_canal_charted_over_land_is_water_with_assume_depth(capsys):
    """The Erie cells chart their canal only as CANALS over LNDARE: with --assume-depth it is
    water (it was refused 'too close to a charted hazard or structure')."""
    _need(ERIE)
    pytest.importorskip("ompl")
    assert main(["plan", str(ERIE), "--draft", "2", "--beam", "6", "--margin", "2",
                 "--assume-depth", "4", "--through-locks", "--start=-74.038731,42.865115",
                 "--goal=-74.041875,42.867883", "--iterations", "800", "--seed", "1"]) == 0
    assert "path:" in capsys.readouterr().out


def test_a_truncated_update_file_and_a_foreign_cell_are_named(tmp_path, capsys):
    _need(TACOMA)
    import shutil

    cell = tmp_path / "US5WA22M"
    shutil.copytree(TACOMA / "ENC_ROOT" / "US5WA22M", cell)
    for f in cell.iterdir():
        f.chmod(0o644)
    data = (cell / "US5WA22M.003").read_bytes()
    (cell / "US5WA22M.003").write_bytes(data[: len(data) // 2])
    assert main(["assess", str(cell), "--draft", "5"]) == 2
    err = capsys.readouterr().err
    assert "US5WA22M.003: update file truncated" in err and "bytes short" in err
    for name, body, needle in (("x.000", b"", "is empty"), ("y.000", b"junk", "ISO 8211"),
                               ("z.000", None, "no such map file")):
        path = tmp_path / name
        if body is not None:
            path.write_bytes(body)
        assert main(["assess", str(path), "--draft", "5"]) == 2
        assert needle in capsys.readouterr().err  # not "--draft applies to S-57 charts"
