"""Places a ship sails between, and where on the water a charted place is.

A :class:`Place` is a name and a point in a CRS (lon/lat for GeoJSON and charts). A chart's
named harbour facilities, berths and anchorages lie on quays, shores and across shallows;
:func:`charted_places` puts each where a ship goes: an anchorage (an area) at a point of its
deepest charted part, a facility or berth (a point or line) where it lies in water that does
not dry, else the nearest such water, 2 m in. No file format here (:mod:`garsa_ompl.io.fleet`
reads the cells).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from pyproj import CRS, Transformer


@dataclass(frozen=True)
class Place:
    """A named place: ``xy`` in ``crs`` (lon/lat for RFC 7946 GeoJSON and for charts);
    ``source`` says where it came from (a file, or a chart's object class)."""

    name: str
    xy: tuple[float, float]
    crs: str = "EPSG:4326"
    source: str = ""

    def in_crs(self, crs: Any) -> tuple[float, float]:
        """The place's x, y in ``crs`` (a pyproj CRS or anything it reads)."""
        src, dst = CRS.from_user_input(self.crs), CRS.from_user_input(crs)
        if src.equals(dst, ignore_axis_order=True):
            return self.xy
        x, y = Transformer.from_crs(src, dst, always_xy=True).transform(*self.xy)
        return float(x), float(y)


def charted_places(found: Sequence[tuple[str, str, Any]], depth: Sequence[Any],
                   depth_min: Sequence[float]) -> list[Place]:
    """Places (lon/lat) of a chart's named objects ``found`` (name, S-57 class, geometry),
    each where a ship goes (see the module doc), over the chart's depth areas ``depth`` with
    their least depths ``depth_min`` (m; <= 0 dries); a name used twice gets its object
    class, then a number."""
    areas = np.asarray(depth, dtype=object)
    mins = np.asarray(depth_min, dtype=float)
    wet = shapely.union_all(areas[mins > 0]) if (mins > 0).any() else None  # not drying
    tree = shapely.STRtree(areas) if len(areas) else None
    places: list[Place] = []
    taken: set[str] = set()
    for name, cls, geom in found:
        point = place_point(geom, areas, mins, wet, tree)
        label, k = name, 1
        while label in taken:  # the same name twice: its class, then a number
            k += 1
            label = f"{name} ({cls})" if k == 2 else f"{name} ({cls} {k - 1})"
        taken.add(label)
        places.append(Place(label, (float(point.x), float(point.y)), "EPSG:4326",
                            f"{cls} of the chart"))
    return places


def place_point(geom: Any, areas: np.ndarray, mins: np.ndarray, wet: Any,
                tree: Any) -> Any:
    """Where a charted place is sailed to (lon/lat): in an area (an anchorage), a point of
    its deepest charted part; a point or line (a facility, a berth) where it lies in water
    that does not dry, else the nearest such water, 2 m in."""
    if geom.geom_type in ("Polygon", "MultiPolygon") and tree is not None:
        best = None
        for k in tree.query(geom, predicate="intersects"):
            part = shapely.intersection(geom, areas[k])
            if part.area > 0 and (best is None or mins[k] > best[0]):
                best = (mins[k], part)
        if best is not None:
            return best[1].representative_point()
    point = geom.representative_point() if geom.geom_type != "Point" else geom
    if wet is None or wet.covers(point):
        return point
    near = shapely.shortest_line(point, wet)
    a, b = np.asarray(near.coords[0]), np.asarray(near.coords[1])
    step = b - a
    n = float(np.hypot(*step)) or 1.0
    return shapely.Point(b + step / n * 2e-5)  # ~2 m into the water
