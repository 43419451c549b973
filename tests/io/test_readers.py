"""Map readers: what a GeoJSON file may hold that is not a water polygon is ignored or refused
in one line."""

from __future__ import annotations

import json

from shapely.geometry import box, mapping

from garsa_ompl.app.cli import main


def test_geojson_properties_that_are_not_an_object_are_ignored(tmp_path, capsys):
    doc = {"type": "FeatureCollection", "crs": {"type": "name", "properties": {
        "name": "urn:ogc:def:crs:EPSG::32632"}}, "features": [
        {"type": "Feature", "properties": [1], "geometry": mapping(box(0, 0, 2000, 300))},
        {"type": "Feature", "properties": "text", "geometry": mapping(box(2000, 0, 2300, 300))}]}
    path = tmp_path / "odd.geojson"
    path.write_text(json.dumps(doc))
    assert main(["assess", str(path), "--start", "100,150", "--goal", "2200,150"]) == 0
