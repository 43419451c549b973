"""The reference engine (the paper's virtual-ship march) against the exact engine."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree
from shapely.geometry import Point, Polygon, box

from garsa_ompl import ParameterError, Waterway, assess, build_network
from garsa_ompl.app.cli import main
from garsa_ompl.errors import MarchStallError
from garsa_ompl.width.march import march_axis
from tests.conftest import SHORTCUT_GOAL, SHORTCUT_START, island_basin, shortcut_map, y_junction

CASES = {
    "straight": (box(0, 0, 1500, 80), (100.0, 20.0), (1400.0, 60.0)),
    "taper": (Polygon([(0, -20), (2000, -100), (2000, 100), (0, 20)]), (300.0, 0.0),
              (1800.0, 10.0)),
    "y": (y_junction(100.0, 1200.0), (0.0, -1000.0), (700.0, 700.0)),
    "island": (island_basin(), (250.0, 500.0), (1750.0, 520.0)),
    "shortcut map": (shortcut_map(), SHORTCUT_START, SHORTCUT_GOAL),
    "annulus": (Point(0, 0).buffer(300, quad_segs=32).difference(Point(0, 0).buffer(120,
                quad_segs=16)), (-210.0, 0.0), (210.0, 5.0)),
}


def _agree(water, start, goal, tolerance=1.0):
    ww = Waterway.from_geometry(water)
    exact = build_network(ww, tolerance=tolerance)
    march = build_network(ww, method="march", tolerance=tolerance)
    assert exact.summary()["junctions"] == march.summary()["junctions"]
    assert exact.summary()["dead_ends"] == march.summary()["dead_ends"]
    # W(s) of every marched pathway against the exact W at the nearest ridge point
    ex_xy = np.concatenate([p.xy for _, _, p in exact.graph.edges(data="pathway")])
    ex_w = np.concatenate([p.width for _, _, p in exact.graph.edges(data="pathway")])
    tree = cKDTree(ex_xy)
    for _, _, p in march.graph.edges(data="pathway"):
        _, j = tree.query(p.xy)
        assert (np.abs(p.width - ex_w[j]) <= np.maximum(1.0, 0.01 * ex_w[j])).all()
    a, b = assess(exact, start, goal), assess(march, start, goal)
    assert len(a.routes) == len(b.routes)
    for ra, rb in zip(a.routes, b.routes, strict=True):
        assert rb.length == pytest.approx(ra.length, rel=0.01)
        if math.isinf(ra.spi):
            assert math.isinf(rb.spi)
        else:
            assert rb.spi == pytest.approx(ra.spi, rel=0.05)
    return exact, march


@pytest.mark.parametrize("case", sorted(CASES))
def test_march_agrees_with_exact_on_closed_form_cases(case):
    water, start, goal = CASES[case]
    _agree(water, start, goal)


def test_march_straight_channel_records_half_width():
    ax = march_axis(box(0, 0, 1500, 80))
    centre = [w[(p[:, 0] > 60) & (p[:, 0] < 1440)] for p, w in zip(ax.polylines, ax.widths,
                                                                    strict=True)]
    w = np.concatenate(centre)
    assert len(w) > 1300 and np.abs(w - 40.0).max() < 1e-6


@pytest.mark.slow
def test_march_agrees_with_exact_on_the_default_harbour(harbour):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    # at the boundary kept for 2 m widths (Douglas-Peucker 0.96 m): at the default 1 m the
    # march also keeps a 1.1 km branch up a creek that narrows to 0.8 m, which the exact
    # engine's axis prunes (a known difference of the reference engine, not of the network)
    exact, march = _agree(harbour.water, tuple(s), tuple(g), tolerance=2.0)
    assert exact.summary()["junctions"] >= 5


def test_march_stalls_with_a_clear_error():
    with pytest.raises(MarchStallError, match=r"stalled near .* after 50 steps"):
        march_axis(box(0, 0, 1000, 100), max_steps=50)
    with pytest.raises(ParameterError):
        march_axis(box(0, 0, 10, 10), v=0)


@pytest.mark.slow
def test_cli_method_march(capsys):
    assert main(["assess", "--method", "march"]) == 0
    assert "candidate routes" in capsys.readouterr().out
