"""The corridor of one route and a validity checker that keeps states inside it.

The corridor is the union of the maximal inscribed discs along the route (radius the route
sample's clearance), each shrunk by the ship's half beam: the room the ship's centre has
without leaving the route's own sub-waterways. A planner restricted to it refines the SPI-best
route and cannot jump to another topology (another side of an island, a narrow shortcut).
Membership is a lookup in a signed-distance grid of the corridor (on the field's grid, from a
Euclidean distance transform of its raster, accurate to a grid cell), so the check is O(1) and
motion checks can step by the distance to the corridor's edge as they do for the shore.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from scipy.ndimage import distance_transform_edt

from ..field import WidthField
from .validity import WidthValidityChecker


@dataclass
class Corridor:
    """A route's corridor: polygon (local m) and its rasterised mask on ``field``'s grid."""

    polygon: Any
    field: WidthField
    mask: np.ndarray

    def __post_init__(self) -> None:
        res = self.field.res
        sd = (distance_transform_edt(self.mask) - distance_transform_edt(~self.mask)) * res
        self.signed_distance = sd

    @classmethod
    def of_route(cls, route_xy: np.ndarray, field: WidthField, half_beam: float,
                 spacing: float | None = None) -> Corridor:
        """Corridor of a route polyline (local m) for a ship of half beam ``half_beam`` (m)."""
        xy = np.asarray(route_xy, float)
        step = spacing or max(field.res, 1.0)
        line = shapely.LineString(xy)
        n = max(2, int(line.length / step) + 1)
        pts = shapely.line_interpolate_point(line, np.linspace(0.0, line.length, n))
        centres = shapely.get_coordinates(pts)
        radius = field.clearance_many(centres) + field.error_m - half_beam
        keep = radius > 0
        discs = shapely.buffer(pts[keep], radius[keep], quad_segs=8)
        polygon = shapely.union_all(discs)
        gx, gy = np.meshgrid(field.x0 + field.res * np.arange(field.nx),
                             field.y0 + field.res * np.arange(field.ny))
        mask = shapely.contains_xy(polygon, gx, gy)
        return cls(polygon, field, mask)


class CorridorValidityChecker(WidthValidityChecker):
    """:class:`WidthValidityChecker` that also requires the state to be in the corridor."""

    def __init__(self, si: Any, field: WidthField, min_clearance: float,
                 corridor: Corridor) -> None:
        super().__init__(si, field, min_clearance)
        self.corridor = corridor
        # valid where both the shore margin and the depth into the corridor are >= 0
        self._set_margin(np.minimum(field.clearance_grid - self.threshold,
                                    corridor.signed_distance))
