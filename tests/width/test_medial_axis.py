"""Exact DWC against closed-form cases and property tests."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon, box

from garsa_ompl import GeometryError, ParameterError, Waterway, build_network, medial_axis


def _ridge(water, ds=1.0):
    ax = medial_axis(water, ds=ds)
    samples = ax.sample()
    return ax, samples.xy, samples.r


def test_straight_channel_dwc_is_half_width():
    w = 60.0
    ax, xy, r = _ridge(box(0, 0, 2000, w))
    centre = (xy[:, 0] > w) & (xy[:, 0] < 2000 - w)
    assert centre.sum() > 1800  # sampled every <= 1 m along the 1880 m centre line
    assert np.allclose(xy[centre, 1], w / 2, atol=1e-6)
    assert np.allclose(r[centre], w / 2, atol=1e-6)


def test_sample_spacing_never_exceeds_ds():
    for ds in (0.5, 1.0, 7.0):
        ax = medial_axis(Point(0, 0).buffer(100).difference(box(-20, -20, 20, 20)), ds=ds)
        for e in range(ax.n_edges):
            xy, _ = ax.edge_samples(e)
            assert np.linalg.norm(np.diff(xy, axis=0), axis=1).max() <= ds + 1e-9


def test_tapering_channel_matches_closed_form():
    a, k, length = 20.0, 0.04, 2000.0
    water = Polygon([(0, -a), (length, -(a + k * length)), (length, a + k * length), (0, a)])
    _, xy, r = _ridge(water)
    mid = (xy[:, 0] > 200) & (xy[:, 0] < length - 300) & (np.abs(xy[:, 1]) < 1e-6)
    assert mid.sum() > 1400
    expected = (a + k * xy[mid, 0]) / math.sqrt(1 + k * k)
    assert np.abs(r[mid] - expected).max() < 1e-6


def test_parabolic_arc_round_a_pier_tip_is_exact():
    # Focus: the pier tip corner (480, 100); directrix: the far wall y = 200.
    water = box(0, 0, 1000, 200).difference(box(480, 0, 520, 100))
    ax, xy, r = _ridge(water, ds=0.5)
    arc = (xy[:, 0] > 385) & (xy[:, 0] < 475) & (xy[:, 1] > 101)
    assert arc.sum() > 150
    assert ax.edge_curved.any()
    x = xy[arc, 0]
    assert np.abs(xy[arc, 1] - (150 - (x - 480) ** 2 / 200)).max() < 1e-6
    assert np.abs(r[arc] - (50 + (x - 480) ** 2 / 200)).max() < 1e-6


def test_circular_channel():
    outer, inner = 100.0, 40.0
    water = Point(0, 0).buffer(outer, quad_segs=256).difference(Point(0, 0).buffer(inner,
                                                                                  quad_segs=256))
    net = build_network(Waterway.from_geometry(water), tolerance=0.0)
    (pw,) = [p for _, _, p in net.graph.edges(data="pathway")]  # one closed ridge, no branches
    xy, r = pw.xy, pw.width
    ring = np.abs(np.hypot(xy[:, 0], xy[:, 1]) - (outer + inner) / 2) < 0.01
    assert ring.all() and len(ring) > 400
    # Polygonised circles: exact up to the sagitta of the 1024-gon, about 5 mm here.
    assert np.abs(r[ring] - (outer - inner) / 2).max() < 0.01


def test_disc_centre_has_the_radius():
    _, xy, r = _ridge(Point(0, 0).buffer(250, quad_segs=64))
    centre = int(np.argmax(r))
    assert np.hypot(*xy[centre]) < 1e-6
    assert r[centre] == pytest.approx(250, abs=0.1)


def test_bad_parameters_and_geometry():
    with pytest.raises(ParameterError):
        medial_axis(box(0, 0, 10, 10), ds=0)
    with pytest.raises(ParameterError):
        medial_axis(box(0, 0, 10, 10), ds=float("nan"))
    with pytest.raises(GeometryError):
        medial_axis(Polygon())


@st.composite
def star_waters(draw):
    n = draw(st.integers(5, 30))
    angles = np.sort(np.array(draw(st.lists(st.floats(0, 2 * math.pi, exclude_max=True),
                                            min_size=n, max_size=n, unique=True))))
    if np.min(np.diff(np.r_[angles, angles[0] + 2 * math.pi])) < 1e-3:
        angles = np.linspace(0, 2 * math.pi, n, endpoint=False)
    radii = np.array(draw(st.lists(st.floats(60, 400), min_size=n, max_size=n)))
    poly = Polygon(np.c_[radii * np.cos(angles), radii * np.sin(angles)])
    poly = poly if poly.is_valid else shapely.make_valid(poly)
    if draw(st.booleans()):
        poly = poly.difference(Point(0, 0).buffer(draw(st.floats(5, 25)), quad_segs=4))
    return poly


@settings(max_examples=40, deadline=None)
@given(star_waters())
def test_property_ridge_in_water_and_dwc_is_boundary_distance(water):
    ax = medial_axis(water, ds=2.0)
    samples = ax.sample()
    pts = shapely.points(samples.xy)
    d = shapely.distance(water.boundary, pts)
    assert np.abs(d - samples.r).max() < 1e-3
    assert np.allclose(ax.vertex_r, shapely.distance(water.boundary,
                                                      shapely.points(ax.vertex_xy)), atol=1e-3)
    # every edge lies inside its bounding box
    b = ax.bounds()
    edge_of = np.repeat(samples.edges, np.diff(samples.offset))
    assert (samples.xy >= b[edge_of, :2] - 1e-6).all()
    assert (samples.xy <= b[edge_of, 2:] + 1e-6).all()
    # Corner branches end on the boundary itself: in water up to the 0.1 mm Voronoi grid.
    assert shapely.distance(water, pts).max() < 1e-3


def _pinched():
    """Valid water whose rings touch: an island touching the shore inside one of the shore's
    segments, and two islands touching corner to corner."""
    outer = [(0, 0), (1000, 0), (1000, 600), (0, 600)]
    islands = [[(0, 300), (200, 200), (200, 400)],
               [(400, 100), (600, 100), (500, 300)],
               [(500, 300), (600, 500), (400, 500)]]
    return outer, islands


def test_touching_rings_give_the_axis_of_the_noded_polygon():
    outer, islands = _pinched()
    water = Polygon(outer, islands)
    assert water.is_valid
    # the same water with the shore's segment split where the island touches it
    noded = Polygon([(0, 0), (1000, 0), (1000, 600), (0, 600), (0, 300)], islands)
    a, b = medial_axis(water), medial_axis(noded)
    assert a.n_edges == b.n_edges
    assert a.edge_length.sum() == pytest.approx(b.edge_length.sum(), rel=1e-9)
    samples = a.sample()
    d = shapely.distance(water.boundary, shapely.points(samples.xy))
    assert np.abs(d - samples.r).max() < 1e-3
    assert shapely.distance(water, shapely.points(samples.xy)).max() < 1e-3


def test_ring_orientation_does_not_matter():
    outer, islands = _pinched()
    ccw = Polygon(outer, islands[1:])
    cw = Polygon(outer[::-1], [h[::-1] for h in islands[1:]])
    a, b = medial_axis(ccw), medial_axis(cw)
    assert a.n_edges == b.n_edges
    assert a.edge_length.sum() == pytest.approx(b.edge_length.sum(), rel=1e-12)
