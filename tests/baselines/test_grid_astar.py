"""The evaluator against closed-form paths; grid A* against a brute-force Dijkstra."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import box

from garsa_ompl import (
    NoRouteError,
    ParameterError,
    ResourceError,
    Waterway,
    assess,
    build_network,
)
from garsa_ompl.baselines.grid_astar import (
    Grid,
    Window,
    astar,
    bounded_astar,
    grid_resolution,
    rasterise,
)
from garsa_ompl.evaluation.evaluate import evaluate_path


def test_evaluator_on_a_straight_channel():
    ww = Waterway.from_geometry(box(0, 0, 2000, 60))
    net = build_network(ww)
    centre = evaluate_path(net, np.array([[100.0, 30.0], [1900.0, 30.0]]), xi=70.0)
    assert centre.length_m == pytest.approx(1800.0)
    assert centre.min_clearance_m == pytest.approx(30.0) and centre.mean_dwc_m == pytest.approx(30)
    assert centre.spi == pytest.approx(30.0 / (1800 * -math.log10(30 / 70)), rel=1e-6)
    assert centre.max_curvature_per_m == 0.0 and centre.heading_changes == 0
    hug = evaluate_path(net, np.array([[100.0, 2.0], [1000.0, 2.0], [1900.0, 3.0]]), xi=70.0)
    assert hug.min_clearance_m == pytest.approx(2.0) and hug.mean_clearance_m < 3.0
    assert hug.min_dwc_m == pytest.approx(30.0)  # the cross-sections are the same
    assert hug.heading_changes == 0 and hug.in_water
    zig = evaluate_path(net, np.array([[100.0, 20.0], [200.0, 40.0], [300.0, 20.0]]))
    assert zig.heading_changes == 1 and zig.max_curvature_per_m > 0


def _dijkstra_length(free: np.ndarray, s: tuple[int, int], g: tuple[int, int]) -> float:
    ny, nx = free.shape
    idx = np.arange(nx * ny).reshape(ny, nx)
    rows, cols, w = [], [], []
    for j in range(ny):
        for i in range(nx):
            if not free[j, i]:
                continue
            for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1), (-1, 0), (0, -1), (-1, -1), (-1, 1)):
                ni, nj = i + di, j + dj
                if 0 <= ni < nx and 0 <= nj < ny and free[nj, ni]:
                    if di and dj and not (free[j, ni] and free[nj, i]):
                        continue
                    rows.append(idx[j, i])
                    cols.append(idx[nj, ni])
                    w.append(math.hypot(di, dj))
    graph = coo_matrix((w, (rows, cols)), shape=(nx * ny, nx * ny)).tocsr()
    return float(dijkstra(graph, indices=idx[s[1], s[0]])[idx[g[1], g[0]]])


@pytest.mark.parametrize("seed", range(5))
def test_astar_is_a_shortest_grid_path(seed):
    rng = np.random.default_rng(seed)
    free = rng.random((30, 40)) > 0.25
    free[0, 0] = free[-1, -1] = True
    grid = Grid(free, 0.0, 0.0, 1.0)
    ref = _dijkstra_length(free, (0, 0), (39, 29))
    if not np.isfinite(ref):
        with pytest.raises(NoRouteError, match="not connected"):
            astar(grid, (0.0, 0.0), (39.0, 29.0))
        return
    path = astar(grid, (0.0, 0.0), (39.0, 29.0))
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).sum() == pytest.approx(ref)
    cells = np.rint(path).astype(int)
    assert free[cells[:, 1], cells[:, 0]].all()


def test_astar_on_the_harbour_takes_the_canal(harbour):
    grid = rasterise(harbour, 10.0, min_clearance=5.0)
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    path = astar(grid, tuple(s), tuple(g))
    net = build_network(harbour)
    m = evaluate_path(net, path)
    assert m.in_water and m.min_dwc_m < 20.0  # the shortest way is the 30 m canal


def test_astar_kept_to_wide_water_avoids_the_canal(harbour, harbour_net):
    """The shortest path that keeps twice the canal's DWC goes round: the length reference."""
    s, g = (tuple(p) for p in harbour.to_local(
        np.array([harbour.default_start, harbour.default_goal])))
    plain = evaluate_path(harbour_net, astar(rasterise(harbour, 10.0, min_clearance=5.0), s, g))
    need = 2.0 * plain.min_dwc_m
    grid = rasterise(harbour, 10.0, min_clearance=5.0, min_dwc=need, network=harbour_net)
    wide = evaluate_path(harbour_net, astar(grid, s, g))
    assert wide.in_water
    assert wide.min_dwc_m >= need - 10.0  # cell centres keep it; the segments between, nearly
    assert wide.length_m > plain.length_m
    with pytest.raises(ParameterError):
        rasterise(harbour, 10.0, min_dwc=need)  # the DWC needs the network


# -- bounded baselines (issue 26) ----------------------------------------------------------------

coord = st.floats(-5000, 5000, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.tuples(coord, coord), st.tuples(coord, coord),
       st.lists(st.tuples(coord, coord), min_size=1, max_size=12))
def test_a_window_holds_its_polylines_and_its_polygon_covers_the_ellipse(s, g, pts):
    xy = np.asarray(pts, float)
    w = Window.of_passage(s, g, [xy])
    poly = w.polygon()
    assert shapely.covers(poly, shapely.points(xy)).all()
    a, b = w.axes
    # the exact ellipse's boundary lies inside the polygon (its edges lie outside)
    t = np.linspace(0, 2 * math.pi, 400)
    th = math.atan2(g[1] - s[1], g[0] - s[0])
    cx, cy = (s[0] + g[0]) / 2, (s[1] + g[1]) / 2
    ex, ey = a * np.cos(t), b * np.sin(t)
    bx = cx + ex * math.cos(th) - ey * math.sin(th)
    by = cy + ex * math.sin(th) + ey * math.cos(th)
    assert shapely.covers(poly.buffer(1e-6), shapely.points(bx, by)).all()
    x0, y0, x1, y1 = w.box
    assert bx.min() >= x0 - 1e-6 and bx.max() <= x1 + 1e-6
    assert by.min() >= y0 - 1e-6 and by.max() <= y1 + 1e-6


def test_rasterised_cells_keep_their_clearance_and_miss_none(harbour):
    """The grid erodes the water instead of measuring every cell: each free cell's exact
    clearance is at least the one asked, and a cell with a few mm more is free."""
    grid = rasterise(harbour, 8.0, min_clearance=7.0)
    jj, ii = np.mgrid[0:grid.free.shape[0], 0:grid.free.shape[1]]
    x, y = grid.x0 + ii * grid.res, grid.y0 + jj * grid.res
    inside = shapely.contains_xy(harbour.water, x, y)
    d = np.where(inside, harbour.boundary_distance(x, y), -1.0)
    assert grid.free.sum() > 1000
    assert (d[grid.free] >= 7.0).all()
    assert grid.free[d >= 7.0 * 1.004 + 0.01].all()


def test_a_grid_stays_within_its_node_budget(harbour):
    box_m = (0.0, 0.0, 12_345.0, 6_789.0)
    for nodes in (1_000, 50_000, 4_000_000):
        res = grid_resolution(box_m, nodes)
        assert res >= 5.0
        assert (math.ceil(box_m[2] / res) + 1) * (math.ceil(box_m[3] / res) + 1) <= nodes
    with pytest.raises(ResourceError, match="cells"):
        rasterise(harbour, 1.0, max_nodes=10_000)


def test_bounded_astar_is_the_whole_maps_astar_in_its_window(harbour, harbour_net):
    s, g = (tuple(p) for p in harbour.to_local(
        np.array([harbour.default_start, harbour.default_goal])))
    route = assess(harbour_net, s, g).routes[0]
    w = Window.of_passage(s, g, [route.xy])
    bounded = bounded_astar(harbour, s, g, w, 5.0, route.min_dwc)
    whole = astar(rasterise(harbour, bounded.grid.res, min_clearance=5.0), s, g)
    length = lambda xy: float(np.linalg.norm(np.diff(xy, axis=0), axis=1).sum())  # noqa: E731
    # the window holds every path shorter than the route: the same shortest path, up to
    # the lattice's offset
    assert length(bounded.xy) == pytest.approx(length(whole), rel=0.01)
    assert shapely.covers(w.polygon(), shapely.points(bounded.xy)).all()
    assert "5 m cells" in bounded.text() and "ellipse" in bounded.text()
    # too small a budget for the passage's narrowest water: refused up front, in one line
    with pytest.raises(ResourceError, match="coarser than the .* free width"):
        bounded_astar(harbour, s, g, w, 5.0, route.min_dwc, nodes=50)
