"""One scorer for any path in water, whatever produced it: length, clearance, DWC, SPI, turns.

Clearances are exact (shapely, against the water polygon); the DWC of the cross-sections the
path passes is the largest ridge disc containing each point
(:func:`~garsa_ompl.field.width_field.ridge_dwc`); the SPI uses the same resampling as routes:
the midpoints of ``ceil(L / ds)`` equal steps. The *clearance SPI* is eq. 9 with ``min(c(s),
W(s))`` in place of ``W(s)``: what the ship's own clearance makes of the cross-sections it sails
through (on the ridge ``c = W`` and it is the route's SPI; off the ridge it is lower).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import shapely

from ..field.axis import ridge_dwc
from ..network.graph import RouteNetwork
from ..network.spi import spi, spi_json
from ..polyline import arc_length
from ..ship import DEFAULT_XI_M
from ..validate import of_type, polyline


@dataclass(frozen=True)
class PathMetrics:
    """Scores of one path (m, rad/m)."""

    length_m: float
    min_clearance_m: float
    mean_clearance_m: float
    min_dwc_m: float
    mean_dwc_m: float
    spi: float
    max_curvature_per_m: float
    heading_changes: int
    in_water: bool
    p5_clearance_m: float = math.nan
    clearance_spi: float = math.nan

    def as_dict(self) -> dict[str, float | int | bool | str]:
        d: dict[str, float | int | bool | str] = asdict(self)
        d["spi"] = spi_json(self.spi)
        d["clearance_spi"] = spi_json(self.clearance_spi)
        return d


def resample(xy: np.ndarray, ds: float) -> tuple[np.ndarray, np.ndarray]:
    """Points at the midpoints of ceil(L / ds) equal steps along a polyline: (s, xy)."""
    xy = np.asarray(xy, float)
    s = arc_length(xy)
    n = max(1, math.ceil(s[-1] / ds - 1e-9))
    si = (np.arange(n) + 0.5) * (s[-1] / n)
    return si, np.column_stack([np.interp(si, s, xy[:, 0]), np.interp(si, s, xy[:, 1])])


def evaluate_path(network: RouteNetwork, xy: np.ndarray, xi: float = DEFAULT_XI_M,
                  ds: float = 1.0, turn_threshold: float = math.radians(1.0)) -> PathMetrics:
    """Score any path, by any method, the same way.

    Parameters
    ----------
    network : the route network whose water and medial axis the path is measured against.
    xy : array (n, 2)
        The path's vertices, local metres.
    xi : float
        The SPI's DWC threshold (m).
    ds : float
        Spacing (m) of the samples the clearance, DWC and SPI are taken at.
    turn_threshold : float
        Turns (rad) above this count as heading changes.

    Returns
    -------
    PathMetrics
        Length (m), min / mean / 5th-percentile clearance to the original shore (m, negative
        on land), min / mean DWC passed (m), SPI and clearance SPI, max curvature (1/m),
        heading changes, and whether the path lies in water.
    """
    of_type(network, RouteNetwork, "network")
    xy = polyline(xy, "path")
    water = network.waterway.water
    _, pts = resample(xy, ds)
    dense = np.vstack([xy, pts])
    wet = shapely.contains_xy(water, dense[:, 0], dense[:, 1])
    inside = bool(wet.all())
    clear = network.waterway.boundary_distance(dense[:, 0], dense[:, 1])
    clear = np.where(wet, clear, -clear)
    c_pts = clear[len(xy):]
    w = ridge_dwc(network, pts, np.maximum(c_pts, 0.0))
    seg = np.diff(xy, axis=0)
    seg_len = np.linalg.norm(seg, axis=1)
    keep = seg_len > 1e-9
    seg, seg_len = seg[keep], seg_len[keep]
    heading = np.arctan2(seg[:, 1], seg[:, 0])
    turn = np.abs((np.diff(heading) + math.pi) % (2 * math.pi) - math.pi)
    curv = turn / np.maximum(0.5 * (seg_len[:-1] + seg_len[1:]), 1e-9) if len(turn) else (
        np.zeros(1))
    c_eff = np.minimum(np.maximum(c_pts, 0.0), w)
    return PathMetrics(
        length_m=float(seg_len.sum()),
        min_clearance_m=float(clear.min()),
        mean_clearance_m=float(c_pts.mean()),
        min_dwc_m=float(w.min()),
        mean_dwc_m=float(w.mean()),
        spi=spi(w, xi),
        max_curvature_per_m=float(curv.max()) if len(curv) else 0.0,
        heading_changes=int((turn > turn_threshold).sum()),
        in_water=inside,
        p5_clearance_m=float(np.percentile(c_pts, 5)),
        clearance_spi=spi(c_eff, xi),
    )
