"""Test oracles: independent measurements the tests check the library against."""

from __future__ import annotations

from typing import Any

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


def colour_share(png: Any, colour: str, tol: int = 12,
                 rows: tuple[float, float] = (0.0, 1.0)) -> float:
    """The share (0-1) of a PNG's pixels within ``tol`` (0-255, per channel) of ``colour``
    ("#rrggbb"), in the band of ``rows`` (fractions of the height, top first)."""
    import matplotlib.image as mpimg

    img = mpimg.imread(str(png))[..., :3]
    if img.dtype != np.uint8:
        img = np.rint(img * 255).astype(np.int32)
    h = img.shape[0]
    band = img[int(rows[0] * h):max(int(rows[1] * h), int(rows[0] * h) + 1)]
    want = np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)])
    return float((np.abs(band.astype(np.int32) - want).max(axis=-1) <= tol).mean())
