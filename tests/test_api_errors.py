"""The public API raises the project's own errors (GarsaError subclasses), naming the parameter,
for wrong types and nonsense values: never a raw TypeError, IndexError or GEOS error."""

from __future__ import annotations

import numpy as np
import pytest

from garsa_ompl import ParameterError, Waterway, build_network, read_geojson
from garsa_ompl.geometric import plan

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")


@pytest.fixture(scope="module")
def harbour_points(harbour):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    return tuple(s), tuple(g)


def test_api_entry_points_raise_the_projects_errors_naming_the_parameter(harbour_net):
    from garsa_ompl import GarsaError, assess
    from garsa_ompl.errors import PointError

    with pytest.raises(GarsaError, match="path"):
        read_geojson(123)
    with pytest.raises(ParameterError, match="waterway"):
        build_network(None)
    with pytest.raises(PointError, match="start"):
        assess(harbour_net, "a", "b")
    with pytest.raises(ParameterError, match="max_routes"):
        assess(harbour_net, (562200.0, 5930700.0), (564200.0, 5930950.0), max_routes=True)
    two = assess(harbour_net, (562200.0, 5930700.0), (564200.0, 5930950.0),
                 max_routes=np.int64(2))
    assert len(two.routes) <= 2 and two.truncated
    with pytest.raises(ParameterError, match="network"):
        assess(None, (0.0, 0.0), (1.0, 1.0))


def test_wrong_types_raise_the_projects_errors(harbour, harbour_net, harbour_points):
    """A wrong-type call anywhere in the public API raises a GarsaError, never a raw
    TypeError/AttributeError/numpy error."""
    from garsa_ompl import GarsaError, assess, medial_axis, spi
    from garsa_ompl.evaluation.evaluate import evaluate_path
    from garsa_ompl.field.axis import ridge_dwc
    from garsa_ompl.field.width_field import WidthField
    from garsa_ompl.io import read_map
    from garsa_ompl.ship import ShipProfile
    from garsa_ompl.trajectory import follow_path, smooth_path

    s, g = harbour_points
    calls = [
        lambda: Waterway.from_geometry(123), lambda: build_network(harbour, ds="a"),
        lambda: assess(harbour_net, s, g, xi="a"), lambda: assess(harbour_net, (1,), g),
        lambda: spi("x"), lambda: spi([]), lambda: evaluate_path(harbour_net, None),
        lambda: evaluate_path(harbour_net, [[0.0, 0.0]]),
        lambda: evaluate_path(None, np.array([s, g])),
        lambda: WidthField.from_network(harbour_net, window=(1, 1, 0, 0)),
        lambda: WidthField.from_network(None), lambda: ridge_dwc(harbour_net, "a", "b"),
        lambda: ShipProfile(beam="a"), lambda: plan(harbour_net, "a", "b"),
        lambda: plan(harbour_net, s, g, planner=3), lambda: plan(harbour_net, s, g, ship="x"),
        lambda: smooth_path(harbour, None, 5.0),
        lambda: follow_path(harbour_net, [[0.0, 0.0]], ShipProfile()),
        lambda: read_map(123), lambda: medial_axis(None),
    ]
    for call in calls:
        with pytest.raises(GarsaError):
            call()


def test_the_library_refuses_nonsense_parameters_with_its_own_errors(harbour):
    with pytest.raises(ParameterError):
        build_network(harbour, ds=float("nan"))
