"""Shared fixtures: closed-form waterways and the bundled harbour."""

from __future__ import annotations

from pathlib import Path

import pytest
import shapely
from shapely.geometry import LineString, Point, box

from garsa_ompl import Waterway, build_network, bundled_map
from garsa_ompl.io import read_geojson

SHARED_DATA = Path(__file__).resolve().parents[2] / "shared" / "data"


def y_junction(width: float = 100.0, arm: float = 1000.0) -> shapely.Geometry:
    """Three straight arms of equal width meeting at the origin, flat ends."""
    half = width / 2
    arms = [LineString([(0, 0), (0, -arm)]), LineString([(0, 0), (arm * 0.7, arm * 0.7)]),
            LineString([(0, 0), (-arm * 0.7, arm * 0.7)])]
    return shapely.union_all([a.buffer(half, cap_style="flat") for a in arms]
                             + [Point(0, 0).buffer(half, quad_segs=32)])


def island_basin() -> shapely.Geometry:
    return box(0, 0, 2000, 1000).difference(box(500, 300, 1500, 700))


@pytest.fixture(scope="session")
def harbour() -> Waterway:
    return read_geojson(bundled_map())


@pytest.fixture(scope="session")
def harbour_net(harbour):
    return build_network(harbour)


@pytest.fixture
def shared_data() -> Path:
    if not SHARED_DATA.is_dir():
        pytest.skip(f"real chart data not present at {SHARED_DATA}")
    return SHARED_DATA


def shortcut_map() -> shapely.Geometry:
    """Two basins joined by a wide U-shaped detour (W = 80 m) and a 30 m, 500 m long
    shortcut straight between them: the closed-form case for 'safe versus short'."""
    basin_a = box(0, 0, 600, 400)
    basin_b = box(1100, 0, 1700, 400)
    shortcut = box(600, 185, 1100, 215)
    detour = shapely.union_all([box(220, 400, 380, 900), box(220, 740, 1480, 900),
                                box(1320, 400, 1480, 900)])
    return shapely.union_all([basin_a, basin_b, shortcut, detour])


SHORTCUT_START = (300.0, 200.0)
SHORTCUT_GOAL = (1400.0, 200.0)


# OMPL's seed takes effect only before its first random number: seed once, for the session.
try:
    from ompl import util as _ou

    _ou.RNG.setSeed(20261213)
except ImportError:  # pragma: no cover
    pass
