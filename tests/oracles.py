"""Test oracles: independent measurements the tests check the library against."""

from __future__ import annotations

import numpy as np
import shapely


def exact_clearance(network, xy: np.ndarray, step: float = 0.5) -> float:
    """Smallest exact clearance (m) along a polyline, sampled every ``step`` m, measured on the
    waterway's polygon itself."""
    line = shapely.LineString(np.asarray(xy, float))
    n = max(2, int(line.length / step) + 1)
    pts = shapely.line_interpolate_point(line, np.linspace(0, line.length, n))
    xy_s = shapely.get_coordinates(pts)
    return float(network.waterway.boundary_distance(xy_s[:, 0], xy_s[:, 1]).min())


def one_line(capsys) -> str:
    """What a refused run printed on stderr, asserting it is one line."""
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return err
