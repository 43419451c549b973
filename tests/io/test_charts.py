"""Real charts (NOAA ENC in ../shared/data): draft-aware water, hazards, updates, RTZ/GPX."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
import shapely
from pyproj import Transformer

from garsa_ompl import MapError, ParameterError, PointError, assess, build_network
from garsa_ompl.app.cli import main
from garsa_ompl.errors import GarsaError
from garsa_ompl.io import read_gis, read_map, read_rtz, s57
from garsa_ompl.io.s57 import find_cells, is_s57, read_enc

pytestmark = pytest.mark.slow  # real charts

pytest.importorskip("pyogrio")

TACOMA = "noaa_us5wa22m_tacoma/ENC_ROOT/US5WA22M"
CHESAPEAKE = "noaa_us4md81m_chesapeake"
TACOMA_BAY = (-122.45066, 47.28790)  # Commencement Bay, charted 9.1 m and deeper
TACOMA_CHANNEL = (-122.37887, 47.25658)  # dredged channel (DRGARE), 15 m
CHES_DEEP_A = (-76.42998, 38.69888)  # main channel, 18.2 m
CHES_DEEP_B = (-76.33821, 38.82381)  # Eastern Bay, 9.1 m
CHES_CREEK = (-76.36057, 38.67105)  # charted 1.8 m


@pytest.fixture(scope="module")
def tacoma_dir(request):
    from tests.conftest import SHARED_DATA

    d = SHARED_DATA / TACOMA
    if not d.is_dir():
        pytest.skip(f"NOAA cell US5WA22M not present at {d}")
    return d


@pytest.fixture(scope="module")
def chesapeake_cell():
    from tests.conftest import SHARED_DATA

    p = SHARED_DATA / CHESAPEAKE / "US4MD81M.000"
    if not p.is_file():
        pytest.skip(f"NOAA cell US4MD81M not present at {p}")
    return p


def _local(ww, lonlat):
    t = Transformer.from_crs(4326, ww.crs, always_xy=True)
    return t.transform(*lonlat)


def _raw_layer(cell, layer, column):
    """A layer's geometries and one numeric column, read with pyogrio directly (an
    independent read: not through the project's chart reader)."""
    import pyogrio

    try:
        meta, _, wkb, fields = pyogrio.raw.read(cell, layer=layer)
    except Exception:  # the cell has no such layer
        return np.empty(0, dtype=object), np.empty(0)
    names = list(meta["fields"])
    vals = (fields[names.index(column)] if column in names else [None] * len(wkb))
    return shapely.from_wkb(wkb), np.array([np.nan if v is None else float(v) for v in vals])


def _depth_layers(cell, crs):
    t = Transformer.from_crs(4326, crs, always_xy=True)
    geoms, depth = [], []
    for layer in ("DEPARE", "DRGARE"):
        g, d = _raw_layer(cell, layer, "DRVAL1")
        keep = np.array([x is not None and x.geom_type in ("Polygon", "MultiPolygon")
                         for x in g], dtype=bool)
        geoms.extend(shapely.transform(g[keep], lambda xy: np.column_stack(
            t.transform(xy[:, 0], xy[:, 1]))))
        depth.extend(d[keep])
    return np.asarray(geoms, dtype=object), np.asarray(depth)


def _hazards(cell, crs, need):
    t = Transformer.from_crs(4326, crs, always_xy=True)
    out = []
    for layer in ("OBSTRN", "WRECKS", "UWTROC"):
        g, valsou = _raw_layer(cell, layer, "VALSOU")
        bad = ~(valsou >= need)
        out.extend(shapely.transform(g[bad], lambda xy: np.column_stack(
            t.transform(xy[:, 0], xy[:, 1]))))
    return out


def test_cells_are_found_by_content(tacoma_dir, tmp_path):
    (cell,) = find_cells([tacoma_dir.parent])
    assert cell.path.name == "US5WA22M.000" and len(cell.updates) == 4
    renamed = tmp_path / "chart.bin"
    shutil.copy(tacoma_dir / "US5WA22M.000", renamed)
    assert is_s57(renamed) and not is_s57(tacoma_dir / "US5WA22A.TXT")


def test_tacoma_area_shrinks_with_draft(tacoma_dir):
    areas = [read_enc(tacoma_dir, draft=d, ukc=1.0).water.area for d in (2.0, 5.0, 8.0, 11.0)]
    assert all(a > b for a, b in zip(areas[:-1], areas[1:], strict=True))


def test_tacoma_route_is_deep_enough_and_clear_of_hazards(tacoma_dir):
    draft, ukc, buf = 8.0, 1.0, 20.0
    ww = read_enc(tacoma_dir, draft=draft, ukc=ukc, hazard_buffer=buf)
    assert ww.map_crs.to_epsg() == 4326 and ww.crs.to_epsg() == 32610
    net = build_network(ww, tolerance=0.0)
    res = assess(net, _local(ww, TACOMA_BAY), _local(ww, TACOMA_CHANNEL))
    assert res.routes
    cell = tacoma_dir / "US5WA22M.000"
    geoms, depth = _depth_layers(cell, ww.crs)
    tree = shapely.STRtree(geoms)
    hazards = shapely.union_all(_hazards(cell, ww.crs, draft + ukc))
    for r in res.routes[:5]:
        pts = shapely.points(r.xy)
        pi, gi = tree.query(pts, predicate="within")
        best = np.full(len(r.xy), -np.inf)
        np.maximum.at(best, pi, depth[gi])
        assert (best >= draft + ukc).all()
        assert shapely.distance(hazards, pts).min() >= buf - 1e-6


def test_chesapeake_route_between_deep_points_and_none_into_a_creek(chesapeake_cell):
    ww = read_enc(chesapeake_cell, draft=3.0)
    net = build_network(ww)
    res = assess(net, _local(ww, CHES_DEEP_A), _local(ww, CHES_DEEP_B))
    assert res.routes and res.routes[0].length > 10_000
    with pytest.raises(PointError, match=r"charted 1\.8 m deep, too shallow for draft 3 m"):
        assess(net, _local(ww, CHES_DEEP_A), _local(ww, CHES_CREEK))


def test_updates_out_of_sequence_and_bad_cells(tacoma_dir, tmp_path):
    cell_dir = tmp_path / "US5WA22M"
    shutil.copytree(tacoma_dir, cell_dir)
    (cell_dir / "US5WA22M.002").unlink()
    with pytest.raises(MapError, match=r"out of sequence \(missing \.002\)"):
        read_enc(cell_dir, draft=5.0)
    not_enc = tmp_path / "fake.000"
    not_enc.write_text("hello")
    with pytest.raises(MapError, match="not an S-57 file"):
        read_enc(not_enc, draft=5.0)
    with pytest.raises(ParameterError, match="draft"):
        read_enc(tacoma_dir, draft=0.0)
    with pytest.raises(ParameterError, match="draft"):
        read_enc(tacoma_dir, draft=-2.0)
    with pytest.raises(ParameterError, match="needs the ship's draft"):
        read_map(tacoma_dir)


def test_cell_without_depth_areas_is_refused(tacoma_dir, monkeypatch):
    real = s57.read_layer

    def no_depth(path, layer):
        if layer in ("DEPARE", "DRGARE"):
            return s57.Layer(np.empty(0, dtype=object), {})
        return real(path, layer)

    monkeypatch.setattr(s57, "read_layer", no_depth)
    with pytest.raises(MapError, match="no depth areas"):
        read_enc(tacoma_dir, draft=5.0)


def test_cli_on_a_cell_exits_2_and_writes_nothing_on_bad_input(tacoma_dir, tmp_path, capsys):
    out = tmp_path / "r.json"
    cell = str(tacoma_dir / "US5WA22M.000")
    assert main(["assess", cell, "--draft", "0", "--start", "1,1", "--goal", "2,2",
                 "--json", str(out)]) == 2
    assert "draft" in capsys.readouterr().err and not out.exists()
    start = f"{TACOMA_BAY[0]},{TACOMA_BAY[1]}"
    goal = f"{TACOMA_CHANNEL[0]},{TACOMA_CHANNEL[1]}"
    rtz = tmp_path / "r.rtz"
    assert main(["assess", cell, "--draft", "8", "--start", start, "--goal", goal,
                 "--json", str(out), "--rtz", str(rtz), "--max-routes", "20"]) == 0
    assert out.exists() and rtz.exists()
    assert read_rtz(rtz)["waypoints"][0]["lon"] == pytest.approx(TACOMA_BAY[0], abs=1e-6)


def test_gis_files_through_pyogrio(harbour, tmp_path):
    pyogrio = pytest.importorskip("pyogrio")
    path = tmp_path / "water.gpkg"
    polys = list(getattr(harbour.water, "geoms", [harbour.water]))
    extra = shapely.box(0, 0, 10, 10)  # a far-away 'land' feature filtered out by --where
    geoms = np.array(shapely.to_wkb(polys + [extra]), dtype=object)
    kinds = np.array(["water"] * len(polys) + ["land"], dtype=object)
    pyogrio.raw.write(path, geoms, [kinds], ["kind"], layer="areas", driver="GPKG",
                      geometry_type="Polygon", crs="EPSG:32632")
    ww = read_gis(path, layer="areas", where="kind = 'water'")
    assert ww.water.area == pytest.approx(harbour.water.area, rel=1e-9)
    assert read_map(path, layer="areas", where="kind = 'water'").crs.to_epsg() == 32632
    with pytest.raises(MapError):
        read_gis(path, layer="nope")


def test_several_cells_merge_with_the_larger_scale_cell_winning():
    from tests.conftest import SHARED_DATA

    root = SHARED_DATA / "noaa_alaska_kachemak_bay"
    if not root.is_dir():
        pytest.skip(f"NOAA Kachemak Bay cells not present at {root}")
    merged = read_enc(root, draft=3.0)
    cells = find_cells([root])
    assert len(cells) == 4 and merged.name.count("+") == 3
    singles = {c.path.name: read_enc(c.path, draft=3.0) for c in cells}
    approach = singles["US4AK4PH.000"]  # band 4; the three others are band 5 harbour cells
    union = shapely.union_all([w.water for w in singles.values()])
    assert merged.water.area >= approach.water.area * 0.95
    assert merged.water.difference(union.buffer(1.0)).area < 1.0
    # inside a harbour cell's own water, the merged chart says what that cell says
    harbour = singles["US5AK5QG.000"].water
    core = harbour.buffer(-50.0)
    assert core.area > 0 and core.difference(merged.water).area / core.area < 1e-3


def test_plan_on_a_cell_in_lonlat(tacoma_dir, tmp_path):
    import json

    out = tmp_path / "p.json"
    cell = str(tacoma_dir / "US5WA22M.000")
    assert main(["plan", cell, "--draft", "8", "--start", f"{TACOMA_BAY[0]},{TACOMA_BAY[1]}",
                 "--goal", f"{TACOMA_CHANNEL[0]},{TACOMA_CHANNEL[1]}", "--iterations", "10000",
                 "--json", str(out)]) == 0
    path = np.array(json.loads(out.read_text())["path"]["geometry"])
    assert np.allclose(path[0], TACOMA_BAY, atol=1e-6) and np.allclose(path[-1], TACOMA_CHANNEL,
                                                                       atol=1e-6)
    assert (path[:, 0] < -122.3).all() and (path[:, 1] > 47.2).all()  # lon/lat, not metres


def test_merged_cells_leave_no_slit_along_their_coverage_seams():
    """Four Kachemak Bay cells: where a harbour cell's coverage meets the approach cell's
    water the merge left a zero-area hole 1 km long; no hole may be under 5 m2 or thinner
    than 1 m, and no charted land away from the seams is lost."""
    from tests.conftest import SHARED_DATA

    root = SHARED_DATA / "noaa_alaska_kachemak_bay"
    if not root.is_dir():
        pytest.skip(f"NOAA Kachemak Bay cells not present at {root}")
    merged = read_enc(root, draft=4.0)
    holes = [shapely.Polygon(r) for p in merged.parts() for r in p.interiors]
    assert len(holes) > 50  # the islets and charted rocks are still there
    for h in holes:
        assert h.area >= 5.0 and not h.buffer(-0.5).is_empty, (h.area, h.length)


def test_refusals_on_merged_cells_say_what_the_chart_says(capsys):
    """On the four Kachemak cells: a point on charted land is 'on charted land' (not 'outside
    the map'); where the harbour cell charts a drying bank (-5.3 m) over the approach cell's
    5.4 m, the reason quotes the harbour cell; a hazard buffer that eats all the water says
    so rather than blaming the depth."""
    from tests.conftest import SHARED_DATA

    root = SHARED_DATA / "noaa_alaska_kachemak_bay"
    if not root.is_dir():
        pytest.skip(f"NOAA Kachemak Bay cells not present at {root}")
    base = ["assess", str(root), "--draft", "4", "--goal", "-151.72,59.44"]
    assert main([*base, "--start", "-151.444868,59.612185"]) == 2
    assert "on charted land" in capsys.readouterr().err
    assert main([*base, "--start", "-151.716850,59.446463"]) == 2
    err = capsys.readouterr().err
    assert "charted -5.3 m deep" in err and "5.4" not in err
    assert main([*base, "--start", "-151.414,59.605", "--hazard-buffer", "1e6"]) == 2
    assert "--hazard-buffer must be from 0 to" in capsys.readouterr().err  # its range
    with pytest.raises(GarsaError, match="no water is left.*hazard-buffer"):
        read_enc(root, draft=4.0, hazard_buffer=1e6)


# -- air draft (issue 15): bridges, overhead cables, pipelines and conveyors ------------------

THEA_FOSS = (-122.4325, 47.2480)  # Thea Foss Waterway, south of the 11th Street Bridge
HYLEBOS_BRIDGE = (-122.39451, 47.2776)  # under the bascule span, 6.4 m closed (VERCCL)


def test_a_route_under_a_bridge_follows_the_air_draft(tacoma_dir):
    from garsa_ompl.io.records import overhead_clearance
    from garsa_ompl.ship import ShipProfile

    def routes(air_draft, openings=False):
        ww = read_map(tacoma_dir, ship=ShipProfile(draft=4.0, air_draft=air_draft),
                      bridge_openings=openings)
        net = build_network(ww)
        return ww, assess(net, _local(ww, TACOMA_BAY), _local(ww, THEA_FOSS), max_routes=20)

    # a small ship passes under the closed lifting span (19.5 m, VERCCL)
    ww, low = routes(5.0)
    assert overhead_clearance(ww, low.routes[0].xy)[0] == pytest.approx(19.5)
    # a tall one is refused, naming the bridge, its clearance and the way through
    with pytest.raises(GarsaError) as exc:
        routes(25.0)
    text = str(exc.value)
    assert "'11th Street Bridge' (bridge): 19.5 m clear, air draft 25 m + 1 m" in text
    assert "--bridge-openings" in text
    # with the bridge opened it passes, under its open clearance (42.3 m, VERCOP)
    ww, opened = routes(25.0, openings=True)
    assert overhead_clearance(ww, opened.routes[0].xy)[0] == pytest.approx(42.3)
    # and the routes never run under a structure lower than air draft + margin
    for r in opened.routes:
        assert overhead_clearance(ww, r.xy)[0] >= 26.0


def test_a_point_under_a_low_bridge_is_refused_with_its_name(tacoma_dir, capsys):
    start = f"{TACOMA_BAY[0]},{TACOMA_BAY[1]}"
    goal = f"{HYLEBOS_BRIDGE[0]},{HYLEBOS_BRIDGE[1]}"
    code = main(["assess", str(tacoma_dir), "--draft", "4", "--air-draft", "10",
                 "--start", start, "--goal", goal])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert ("under 'Hylebos Bridge East 11th Street' (bridge): 6.4 m clear, air draft 10 m "
            "+ 1 m") in err
    assert main(["assess", str(tacoma_dir), "--draft", "4", "--air-draft", "-3"]) == 2
    assert "--air-draft must be more than 0" in capsys.readouterr().err


# -- depth along the route and squat (issue 15) ----------------------------------------------

HYLEBOS = (-122.38154, 47.27396)  # Hylebos Waterway, dredged to 8.5 m (DRGARE)


def test_squat_limits_the_speed_in_the_shallow_dredged_channel_not_in_the_bay(tacoma_dir):
    from garsa_ompl import plan
    from garsa_ompl.field.axis import ridge_dwc
    from garsa_ompl.ship import ShipProfile
    from garsa_ompl.trajectory import follow_path

    ship = ShipProfile(draft=7.0, ukc=1.0, v_max=5.0)  # 9.1 m in the bay, 8.5 m dredged
    ww = read_map(tacoma_dir, ship=ship)
    net = build_network(ww)
    s, g = _local(ww, TACOMA_BAY), _local(ww, HYLEBOS)
    res = plan(net, s, g, ship=ship, iterations=3000, seed=1)
    _, tr = follow_path(net, res.xy, ship, xi=ship.pianc_xi())
    assert tr.depth is not None and np.isfinite(tr.depth).all()
    # the samples' depth is the charted one, or where a sample lies by the edge of a depth
    # area between two path vertices, the shallower side's: never deeper than the chart
    charted = ww.depth_at(tr.xy)
    assert np.all(tr.depth <= charted + 1e-9) and np.isclose(tr.depth, charted).mean() > 0.99
    # independent recomputation of Barrass's squat at every sample
    w = ridge_dwc(net, tr.xy, ww.boundary_distance(tr.x, tr.y))
    block = ship.beam * ship.draft / (2.0 * w * tr.depth)
    k = np.where(block >= 0.1, 50.0, 100.0)
    squat = ship.block_coefficient * (tr.speed * 3600.0 / 1852.0) ** 2 / k
    assert np.all(ship.draft + squat + ship.ukc <= tr.depth + 1e-6)
    names = np.array([r["limit"] for r in tr.as_rows()])
    channel = tr.depth <= 8.5 + 1e-9
    assert channel.sum() > 100 and (names[channel] == "squat").mean() > 0.5
    assert not (names[tr.depth >= 9.1] == "squat").any()
    # and the CLI reports the binding limits by distance, with the tide lifting the depths
    assert min(r["depth"] for r in tr.as_rows()) == pytest.approx(8.5)
    high = read_map(tacoma_dir, ship=ship, tide=2.0)
    assert high.depth_at(np.array([s]))[0] == pytest.approx(ww.depth_at(np.array([s]))[0] + 2)


def test_charted_depth_at_points_is_the_larger_scale_cells_least_depth(tacoma_dir):
    """depth_at against a point-by-point brute force over the depth areas."""
    from garsa_ompl.ship import ShipProfile

    ww = read_map(tacoma_dir, ship=ShipProfile(draft=4.0))
    ex = ww.explain
    xmin, ymin, xmax, ymax = ww.water.bounds
    rng = np.random.default_rng(5)
    xy = np.column_stack([rng.uniform(xmin, xmax, 300), rng.uniform(ymin, ymax, 300)])
    got = ww.depth_at(xy)
    polys = ex._tree.geometries
    for (x, y), d in zip(xy, got, strict=True):
        inside = [k for k, p in enumerate(polys) if p.intersects(shapely.Point(x, y))]
        if not inside:
            assert np.isnan(d)
            continue
        top = max(ex._band[k] for k in inside)
        vals = [ex._depth[k] for k in inside if ex._band[k] == top]
        assert d == pytest.approx(min(vals))
    assert np.isfinite(got).sum() > 30


def test_routes_report_their_share_in_fairways(tacoma_dir):
    from garsa_ompl.io.records import fairway_share, route_record
    from garsa_ompl.ship import ShipProfile

    ww = read_map(tacoma_dir, ship=ShipProfile(draft=8.0))
    assert ww.fairways is not None and ww.fairways.area > 1e5  # Blair, Hylebos, tracks
    net = build_network(ww)
    route = assess(net, _local(ww, TACOMA_BAY), _local(ww, TACOMA_CHANNEL)).routes[0]
    share = fairway_share(ww, route.xy)
    inside = shapely.LineString(route.xy).intersection(ww.fairways).length
    assert share == pytest.approx(inside / route.length) and 0.3 < share < 1.0
    assert route_record(ww, route, 1)["fairway_share"] == pytest.approx(share, abs=1e-4)
