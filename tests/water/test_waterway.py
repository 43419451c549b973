"""Waterway loading: CRSs, validation and repair, boundary decomposition."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon, box, mapping

from garsa_ompl import GeometryError, MapError, ParameterError, Waterway, bundled_map, read_geojson
from garsa_ompl.app.cli import main


def _write(tmp_path, doc, name="map.geojson"):
    p = tmp_path / name
    p.write_text(json.dumps(doc))
    return p


def _fc(*geoms, crs=None):
    doc = {"type": "FeatureCollection",
           "features": [{"type": "Feature", "properties": {}, "geometry": mapping(g)}
                        for g in geoms]}
    if crs:
        doc["crs"] = {"type": "name", "properties": {"name": crs}}
    return doc


def test_rfc7946_lonlat_goes_to_local_utm_and_back(tmp_path):
    # A 0.01 deg x 0.005 deg basin in the port of Hamburg (UTM 32N).
    lon0, lat0 = 9.95, 53.54
    water = box(lon0, lat0, lon0 + 0.01, lat0 + 0.005)
    ww = read_geojson(_write(tmp_path, _fc(water)))
    assert ww.crs.to_epsg() == 32632 and ww.map_crs.to_epsg() == 4326
    assert ww.epsg == "EPSG:4326"
    assert 600 < ww.water.bounds[2] - ww.water.bounds[0] < 700  # ~660 m of longitude
    back = ww.to_map(ww.to_local(np.array([[lon0 + 0.005, lat0 + 0.002]])))
    assert np.allclose(back, [[lon0 + 0.005, lat0 + 0.002]], atol=1e-9)


def test_southern_hemisphere_utm(tmp_path):
    ww = read_geojson(_write(tmp_path, _fc(box(151.2, -33.86, 151.21, -33.85))))
    assert ww.crs.to_epsg() == 32756  # Sydney


def test_projected_crs_is_kept(harbour):
    assert harbour.crs.to_epsg() == 32632 and harbour.map_crs == harbour.crs
    assert harbour.default_start is not None and harbour.default_goal is not None
    xy = np.array([harbour.default_start])
    assert np.array_equal(harbour.to_local(xy), xy)


def test_projected_crs_in_feet_is_reprojected_to_metres(tmp_path):
    # EPSG:2249: Massachusetts Mainland, US survey feet.
    water = box(780000, 2950000, 783000, 2951000)
    ww = read_geojson(_write(tmp_path, _fc(water, crs="EPSG:2249")))
    assert ww.crs.to_epsg() == 32619
    # 3000 ft x 1000 ft; the two projections' scale factors differ by well under 0.5 %
    assert ww.water.area == pytest.approx(3000 * 1000 * 0.3048006**2, rel=5e-3)


def test_overlapping_polygons_are_unioned(tmp_path):
    ww = read_geojson(_write(tmp_path, _fc(box(0, 0, 100, 10), box(50, 0, 150, 10),
                                                    crs="EPSG:32632")))
    assert ww.water.geom_type == "Polygon" and ww.water.area == pytest.approx(1500)


def test_self_intersecting_polygon_is_rejected_or_repaired(tmp_path):
    bowtie = Polygon([(0, 0), (100, 100), (100, 0), (0, 100)])
    path = _write(tmp_path, _fc(bowtie, crs="EPSG:32632"))
    with pytest.raises(GeometryError, match="Self-intersection.*--repair"):
        read_geojson(path)
    ww = read_geojson(path, repair=True)
    assert ww.water.is_valid and ww.water.area == pytest.approx(5000)


@pytest.mark.parametrize("content,match", [
    ("not json at all", "not valid JSON"),
    ('{"foo": 1}', "not a GeoJSON object"),
    (json.dumps(_fc(LineString([(0, 0), (1, 1)]))), "no polygon"),
    (json.dumps({"type": "FeatureCollection", "features": []}), "no polygon"),
    (json.dumps(_fc(box(0, 0, 5e5, 5e5))), "not lon/lat"),
    (json.dumps(_fc(box(0, 0, 1, 1), crs="EPSG:99999999")), "unknown CRS"),
    (json.dumps(_fc(Polygon([(0, 0), (1, 1), (2, 2), (0, 0)]), crs="EPSG:32632")),
     "invalid|zero area"),
])
def test_bad_files_raise_map_errors(tmp_path, content, match):
    p = tmp_path / "bad.geojson"
    p.write_text(content)
    with pytest.raises((MapError, GeometryError), match=match):
        read_geojson(p)


def test_missing_and_unreadable_files(tmp_path):
    with pytest.raises(MapError, match="no such map file"):
        read_geojson(tmp_path / "absent.geojson")
    p = tmp_path / "binary.geojson"
    p.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(MapError):
        read_geojson(p)


def test_boundary_features_are_points_and_lines():
    water = box(0, 0, 1000, 500).difference(box(400, 200, 600, 300))
    f = Waterway.from_geometry(water).features()
    assert len(f) == 8 and f.points.shape == (8, 2) and set(f.ring.tolist()) == {0, 1}
    assert np.allclose(f.segments[:, 0], f.points)
    # every segment lies on the boundary
    mids = shapely.points(f.segments.mean(axis=1))
    assert np.allclose(shapely.distance(water.boundary, mids), 0.0)


def test_simplification_keeps_five_metre_features():
    # a straight bank with 0.3 m noise and one 5 m bump
    x = np.linspace(0, 1000, 501)
    y = 0.3 * np.sin(x)
    y[(x > 500) & (x < 510)] = -5.0
    water = Polygon(np.r_[np.c_[x, y], [[1000, 100], [0, 100]]])
    ww = Waterway.from_geometry(water)
    # for widths within 2 m of the truth the boundary may move 0.96 m: the noise goes; at
    # the default 1 m (0.48 m either way) the 0.6 m peak-to-peak noise has to stay
    simple = ww.simplified(2.0)
    assert len(simple.exterior.coords) < 20
    assert len(ww.simplified().exterior.coords) > 20
    assert simple.buffer(-0.01).intersects(LineString([(505, -1), (505, -4)]))
    with pytest.raises(ParameterError):
        ww.simplified(-1)


def test_bundled_map_is_found():
    assert bundled_map().name == "harbour.geojson"
    with pytest.raises(MapError):
        bundled_map("no-such-map.geojson")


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


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-50.0, 1050.0), st.floats(-50.0, 250.0)), min_size=1,
                max_size=40),
       st.floats(0.1, 120.0))
def test_kept_is_exactly_clearance_at_least_the_distance(points, distance):
    """Per point, ``kept`` (an R-tree query) says what the exact clearance says, on a basin
    with an island, at and off the water, for any distance; ``keeps`` is its all()."""
    basin = Waterway.from_geometry(
        shapely.box(0.0, 0.0, 1000.0, 200.0).difference(
            shapely.Point(500.0, 100.0).buffer(40.0)),
        "EPSG:32632")
    xy = np.array(points, float)
    want = basin.clearance(xy[:, 0], xy[:, 1]) >= distance
    assert (basin.kept(xy, distance) == want).all()
    assert basin.keeps(xy, distance) == bool(want.all())
