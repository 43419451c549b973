"""Generate the bundled default map ``harbour.geojson`` (run from the repository root).

A fictional river harbour, 5 km x 2.6 km, in UTM zone 32N (EPSG:32632): a curving river,
a northern side arm round two islands split by a cross-cut, three dock basins off the south
bank, a marina with a small island, and a 30 m wide canal linking the two eastern docks
(the narrow shortcut).
Also ``shortcut.geojson`` (two basins, a detour and a narrow shortcut) and
``channel.geojson`` (two basins joined by an 80 m two-way channel with an S bend).
Coordinates are metres; ``--check`` prints the network summary of the written map.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import shapely
from shapely.geometry import LineString, Point, box, mapping

E0, N0 = 560_000.0, 5_930_000.0  # local origin in EPSG:32632

START = (2200.0, 700.0)  # in dock 2, near its head
GOAL = (4200.0, 950.0)  # in dock 3, near its head


def harbour() -> shapely.Geometry:
    river = LineString([(0, 1500), (900, 1580), (1800, 1560), (2700, 1450), (3600, 1480),
                        (4400, 1600), (5000, 1650)]).buffer(150, quad_segs=16, cap_style="flat")
    north_arm = LineString([(1500, 1600), (1650, 2150), (2600, 2350), (3500, 2250),
                            (3800, 1560)]).buffer(60, quad_segs=16)
    crosscut = LineString([(2650, 2300), (2700, 1900), (2650, 1500)]).buffer(40, quad_segs=16)
    dock1 = box(650, 800, 850, 1500)
    dock2 = box(2075, 600, 2325, 1500)
    dock3 = box(4110, 850, 4290, 1480)
    canal = LineString([(2300, 700), (3000, 600), (3700, 750), (4130, 930)]).buffer(
        15, quad_segs=8, cap_style="flat", join_style="mitre")
    marina = Point(3050, 1150).buffer(230, quad_segs=24)
    marina_mouth = box(2990, 1250, 3110, 1450)
    marina_island = Point(3050, 1120).buffer(70, quad_segs=16)
    water = shapely.union_all([river, north_arm, crosscut, dock1, dock2, dock3, canal, marina,
                               marina_mouth])
    water = water.difference(marina_island)
    water = water.intersection(box(0, 0, 5000, 2600))
    return shapely.set_precision(shapely.transform(water, lambda xy: xy + (E0, N0)), 0.01)


def shortcut() -> shapely.Geometry:
    """Two basins joined by a wide U-shaped detour (80 m) and a 30 m, 500 m long shortcut."""
    water = shapely.union_all([box(0, 0, 600, 400), box(1100, 0, 1700, 400),
                               box(600, 185, 1100, 215), box(220, 400, 380, 900),
                               box(220, 740, 1480, 900), box(1320, 400, 1480, 900)])
    return shapely.transform(water, lambda xy: xy + (E0, N0))


def channel() -> shapely.Geometry:
    """Two 400 m basins joined by a two-way channel 80 m wide and 3 km long with an S bend:
    narrower than 2 xi (default xi 70 m), where ``--lane starboard`` applies."""
    axis = LineString([(400, 300), (1400, 300), (1900, 700), (2400, 700), (3400, 700)])
    water = shapely.union_all([box(0, 100, 400, 500), box(3400, 500, 3800, 900),
                               axis.buffer(40, quad_segs=16, cap_style="flat")])
    return shapely.set_precision(shapely.transform(water, lambda xy: xy + (E0, N0)), 0.01)


def _write(out: Path, water: shapely.Geometry, start: tuple[float, float],
           goal: tuple[float, float], name: str) -> None:
    doc = {
        "type": "FeatureCollection",
        "name": name,
        "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32632"}},
        "features": [
            {"type": "Feature", "properties": {"kind": "water"}, "geometry": mapping(water)},
            {"type": "Feature", "properties": {"role": "start"},
             "geometry": {"type": "Point", "coordinates": [E0 + start[0], N0 + start[1]]}},
            {"type": "Feature", "properties": {"role": "goal"},
             "geometry": {"type": "Point", "coordinates": [E0 + goal[0], N0 + goal[1]]}},
        ],
    }
    out.write_text(json.dumps(doc, separators=(",", ":")) + "\n")


def main() -> None:
    here = Path(__file__).parent
    _write(here / "shortcut.geojson", shortcut(), (300.0, 200.0), (1400.0, 200.0),
           "garsa shortcut basins")
    _write(here / "channel.geojson", channel(), (200.0, 300.0), (3600.0, 700.0),
           "garsa two-way channel")
    out = here / "harbour.geojson"
    _write(out, harbour(), START, GOAL, "garsa default harbour")
    if "--check" in sys.argv:
        from garsa_ompl.io import read_geojson
        from garsa_ompl.network.graph import build_network

        net = build_network(read_geojson(out))
        print(out, net.summary())


if __name__ == "__main__":
    main()
