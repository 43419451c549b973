"""Navigable water as polygons in a local metric CRS, and its point/line boundary features.

A :class:`Waterway` holds the water as one shapely (Multi)Polygon (islands are holes) in metres,
plus the transform back to the coordinates of the map it was read from, so every output can be
written in the map's own CRS. The boundary decomposes into line features (the segments of the
simplified rings) and point features (their vertices), as in section II-A of the paper.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
import shapely
from pyproj import CRS, Transformer
from pyproj.aoi import AreaOfInterest
from pyproj.database import query_utm_crs_info
from shapely.geometry import MultiPolygon, Polygon

from ..errors import GeometryError, MapError, ParameterError, PointError
from ..polyline import arc_length, resample
from .polygons import collect_polygons, polygonal_part
from .simplify import Simplified, simplify
from .structures import Lock, Overhead
from .traffic import TrafficArea, TrafficRules

WGS84 = CRS.from_epsg(4326)

#: Share of the width tolerance given to Douglas-Peucker: just under half, because GEOS's
#: topology-preserving variant overshoots its tolerance by about 1 % (Tacoma: 0.505 m at 0.5 m).
SIMPLIFY_SHARE = 0.48
#: Default width tolerance (m): every reported width is at most this below the truth.
DEFAULT_TOLERANCE_M = 1.0


#: How far beyond the shore (m) a point is probed for what bounds the water there.
LIMIT_PROBE_M = 0.5
#: ``repair`` refuses invalid polygons with more vertices than this.
REPAIR_MAX_VERTICES = 100_000
#: A lon/lat map wider or taller than this (degrees) is refused: one UTM-style projection
#: distorts distances beyond a few zones.
MAX_SPAN_DEG = 12.0


@dataclass(frozen=True)
class BoundaryFeatures:
    """The waterway boundary as the paper's geometric elements, in local metres.

    ``segments`` is an (n, 2, 2) array of line features (start, end); ``points`` an (m, 2) array
    of point features (ring vertices); ``ring`` gives the ring index of every segment (0 is the
    first exterior ring; holes and further parts follow).
    """

    segments: np.ndarray
    points: np.ndarray
    ring: np.ndarray

    def __len__(self) -> int:
        return int(self.segments.shape[0])


class Explanation(Protocol):
    """Why a local point (m) is not navigable, in words ("too shallow ..."), or None."""

    def __call__(self, x: float, y: float) -> str | None: ...


@runtime_checkable
class ChartExplanation(Protocol):
    """A chart's explanation: why a point is refused, the charted depth (m) at points, the
    overhead structures too low for the ship, and the refused areas with their reasons
    (:class:`garsa_ompl.water.charts.ChartExplainer`)."""

    def __call__(self, x: float, y: float) -> str | None: ...

    def depth_at(self, xy: np.ndarray) -> np.ndarray: ...

    def blocking(self) -> list[Overhead]: ...

    def describe(self, o: Overhead) -> str: ...

    def refused_areas(self, water: Any, simplify_m: float = 2.0) -> list[tuple[Any, str]]: ...

    def summary(self) -> str: ...

    def separation(self, water: Any, start: tuple[float, float],
                   goal: tuple[float, float]) -> list[tuple[str, list[tuple[float, float]]]]:
        ...

    def causes(self, water: Any, start: tuple[float, float], goal: tuple[float, float]
               ) -> list[tuple[str, tuple[float, float]]]: ...


#: Causes a refusal names at most (the rest counted; ``--verbose`` lists them).
SEPARATION_SHOWN = 3


@dataclass(frozen=True)
class Waterway:
    """Navigable water in a local metric CRS (metres), with the way back to the map's CRS."""

    water: Polygon | MultiPolygon
    crs: CRS
    map_crs: CRS
    name: str = "waterway"
    default_start: tuple[float, float] | None = None
    default_goal: tuple[float, float] | None = None
    #: Optional: why a local point (m) is not navigable, e.g. "too shallow" on a chart.
    explain: Explanation | None = None
    #: Charted overhead structures over the water (bridges, cables, pipelines, conveyors):
    #: the ones too low for the ship are already cut out of ``water``.
    overheads: tuple[Overhead, ...] = ()
    #: Charted fairways and the bands along recommended tracks and navigation lines (local m),
    #: or None.
    fairways: Any = None
    #: Traffic separation scheme lanes and separation zones (``traffic.TrafficArea``, local m).
    traffic: tuple[TrafficArea, ...] = ()
    #: Locks a ship may pass (charts, ``through_locks``), local m.
    locks: tuple[Lock, ...] = ()
    #: Charted waterway axes (Inland ENC ``wtwaxs``), local m, or None.
    axes: Any = None

    def __post_init__(self) -> None:
        shapely.prepare(self.water)

    @functools.cached_property
    def traffic_rules(self) -> TrafficRules:
        """The traffic areas prepared for motion checks (see :mod:`garsa_ompl.water.traffic`)."""
        return TrafficRules(self.traffic)

    # -- construction ------------------------------------------------------------------------
    @classmethod
    def from_geometry(
        cls,
        geometry: Any,
        crs: CRS | str | None = None,
        *,
        repair: bool = False,
        name: str = "waterway",
        default_start: tuple[float, float] | None = None,
        default_goal: tuple[float, float] | None = None,
    ) -> Waterway:
        """Build a waterway from shapely polygon(s).

        Parameters
        ----------
        geometry : Polygon, MultiPolygon or a list of them
            The navigable water, islands as holes; overlapping polygons are unioned.
        crs : CRS or str, optional
            The geometry's CRS. None: already local metres. Geographic CRSs (lon/lat) are
            projected to the local UTM zone; projected CRSs in metres are kept.
        repair : bool
            Repair invalid polygons with ``shapely.make_valid`` instead of raising
            :class:`GeometryError`.
        name : str
            A name for messages and outputs.
        default_start, default_goal : (x, y), optional
            The map's default end points, in ``crs``.

        Returns
        -------
        Waterway
            Water in its local metric frame (m), with the transforms to and from ``crs``.
        """
        map_crs = _as_crs(crs)
        polygons = collect_polygons(geometry)
        if not polygons:
            raise MapError(f"{name}: no polygon in the map (water must be Polygon/MultiPolygon)")
        fixed: list[Polygon] = []
        for i, poly in enumerate(polygons):
            if poly.is_empty:
                continue
            if not poly.is_valid:
                reason = shapely.is_valid_reason(poly)
                if not repair:
                    raise GeometryError(
                        f"{name}: polygon {i} is invalid ({reason}); "
                        "fix the map, or repair it (--repair; repair=True in Python)"
                    )
                n = int(shapely.get_num_coordinates(poly))
                if n > REPAIR_MAX_VERTICES:
                    raise GeometryError(
                        f"{name}: polygon {i} is invalid ({reason}) and has {n} vertices; "
                        f"--repair handles at most {REPAIR_MAX_VERTICES} (GEOS make_valid can "
                        "take minutes on larger self-intersecting rings): fix it in a GIS")
                fixed.extend(collect_polygons(shapely.make_valid(poly)))
            else:
                fixed.append(poly)
        if not fixed:
            raise GeometryError(f"{name}: the water polygons are empty")
        merged = shapely.union_all(fixed)
        local_crs, to_local = local_frame(map_crs, merged)
        if to_local is not None:
            merged = shapely.transform(merged, lambda xy: np.column_stack(to_local.transform(
                xy[:, 0], xy[:, 1])))
            merged = shapely.make_valid(merged) if not merged.is_valid else merged
        water = polygonal_part(merged)
        if water.is_empty or water.area <= 0.0:
            raise GeometryError(f"{name}: the water has zero area")
        return cls(water, local_crs, map_crs, name, default_start, default_goal)

    @property
    def chart(self) -> ChartExplanation | None:
        """The chart's explanation where the map is a nautical chart, else None."""
        return self.explain if isinstance(self.explain, ChartExplanation) else None

    @property
    def has_depths(self) -> bool:
        """Whether the map charts depths (a nautical chart)."""
        return self.chart is not None

    def depth_at(self, xy: np.ndarray) -> np.ndarray:
        """Charted minimum depth (m, plus the tide) at local points ``xy`` (n, 2); NaN where
        the map charts none (every map that is not a nautical chart)."""
        xy = np.asarray(xy, float).reshape(-1, 2)
        chart = self.chart
        return chart.depth_at(xy) if chart is not None else np.full(len(xy), np.nan)

    # -- coordinates ---------------------------------------------------------------------------
    @property
    def epsg(self) -> str:
        """The map CRS as 'EPSG:nnnn' where it has a code, else its name."""
        code = self.map_crs.to_epsg()
        return f"EPSG:{code}" if code else self.map_crs.name

    def to_local(self, xy: np.ndarray) -> np.ndarray:
        """Map coordinates (n, 2) -> local metres (n, 2)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if self.crs == self.map_crs:
            return xy.copy()
        t = Transformer.from_crs(self.map_crs, self.crs, always_xy=True)
        return np.column_stack(t.transform(xy[:, 0], xy[:, 1]))

    def to_map(self, xy: np.ndarray) -> np.ndarray:
        """Local metres (n, 2) -> map coordinates (n, 2)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if self.crs == self.map_crs:
            return xy.copy()
        t = Transformer.from_crs(self.crs, self.map_crs, always_xy=True)
        return np.column_stack(t.transform(xy[:, 0], xy[:, 1]))

    # -- queries ---------------------------------------------------------------------------------
    def contains(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """True where local point (x, y) in metres lies in water (boundary excluded)."""
        return shapely.contains_xy(self.water, x, y)

    def clearance(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """Exact distance (m) from local points to the water boundary (0 on or off the water)."""
        d = self.boundary_distance(x, y)
        return np.where(self.contains(x, y), d, 0.0)

    def boundary_distance(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """Exact distance (m) from local points to the water boundary, on either side: the
        nearest boundary segment from an R-tree of them (O(log n) a point)."""
        xs, ys = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        tree = self._segment_tree()
        pts = shapely.points(xs.ravel(), ys.ravel())
        out = np.full(len(pts), np.nan)
        ok = np.isfinite(xs.ravel()) & np.isfinite(ys.ravel())
        if ok.any():
            idx, dist = tree.query_nearest(pts[ok], return_distance=True, all_matches=False)
            res = np.empty(int(ok.sum()))
            res[idx[0]] = dist
            out[ok] = res
        return out.reshape(xs.shape) if xs.ndim else out.reshape(())

    def keeps(self, xy: np.ndarray, distance: float) -> bool:
        """Whether every local point of ``xy`` (n, 2) lies in the water at least ``distance``
        m from its boundary: an R-tree query for boundary segments within ``distance`` of a
        point, which needs no nearest search from open water."""
        xy = np.asarray(xy, float).reshape(-1, 2)
        if not np.isfinite(xy).all() or not self.contains(xy[:, 0], xy[:, 1]).all():
            return False
        return bool(self._clear_of_boundary(xy, distance).all())

    def kept(self, xy: np.ndarray, distance: float) -> np.ndarray:
        """Per local point of ``xy`` (n, 2): whether it lies in the water at least
        ``distance`` m from its boundary (``clearance >= distance``, exactly, without a
        nearest search from open water)."""
        xy = np.asarray(xy, float).reshape(-1, 2)
        ok = np.isfinite(xy).all(axis=1)
        ok[ok] = self.contains(xy[ok, 0], xy[ok, 1])
        if ok.any():
            ok[ok] = self._clear_of_boundary(xy[ok], distance)
        return ok

    def _clear_of_boundary(self, xy: np.ndarray, distance: float) -> np.ndarray:
        """Per point of ``xy`` (n, 2, finite): whether no boundary segment is nearer than
        ``distance`` m."""
        out = np.ones(len(xy), bool)
        pts = shapely.points(xy)
        hits = self._segment_tree().query(pts, predicate="dwithin", distance=float(distance))
        if hits.shape[1]:
            # dwithin includes the distance itself: a point exactly at it keeps it
            segs = self._segment_tree().geometries[hits[1]]
            near = shapely.distance(segs, pts[hits[0]]) < distance
            out[hits[0][near]] = False
        return out

    def _segment_tree(self) -> shapely.STRtree:
        """R-tree of the boundary's segments (built on first use)."""
        tree = self.__dict__.get("_boundary_tree")
        if tree is None:
            segs = boundary_features(self.water).segments
            tree = shapely.STRtree(shapely.linestrings(segs))
            self.__dict__["_boundary_tree"] = tree
        return tree

    def parts(self) -> list[Polygon]:
        """The connected water bodies."""
        return list(getattr(self.water, "geoms", [self.water]))

    def part_index(self, xy: tuple[float, float]) -> int:
        """Index of the water body that holds local point ``xy``; raises PointError on land."""
        p = shapely.Point(xy)
        for i, part in enumerate(self.parts()):
            if part.contains(p):
                return i
        raise PointError(f"point {xy[0]:.2f},{xy[1]:.2f} (local m) is not in water")

    # -- why: what bounds the water, what parts two waters ------------------------------------
    def where(self, xy: tuple[float, float] | np.ndarray) -> str:
        """A local point (m) in the map's own coordinates, as a user would type it
        ("lon,lat" to 6 decimals on lon/lat maps, else "x,y" to the centimetre)."""
        m = self.to_map(np.asarray(xy, float).reshape(1, 2))[0]
        digits = 6 if self.map_crs.is_geographic else 2
        return f"{m[0]:.{digits}f},{m[1]:.{digits}f}"

    def limit_at(self, xy: tuple[float, float]) -> tuple[str, tuple[float, float]]:
        """What bounds the water nearest to local point ``xy`` (m): the reason a point just
        beyond the nearest shore is not water (on a chart: its depth, a named obstacle, a
        hazard's buffer, land), and that shore point (local m)."""
        p = shapely.Point(float(xy[0]), float(xy[1]))
        q = np.asarray(shapely.shortest_line(p, self.water.boundary).coords[1])
        away = q - np.asarray(p.coords[0])
        norm = float(np.hypot(*away))
        probe = q + (away / norm if norm > 0 else np.zeros(2)) * LIMIT_PROBE_M
        return self._beyond(probe), (float(q[0]), float(q[1]))

    def _beyond(self, probe: np.ndarray) -> str:
        """What a point just beyond the shore is, in words."""
        reason = self.explain(float(probe[0]), float(probe[1])) if self.explain else None
        if reason:
            return reason
        return "the edge of the charted area" if self.chart is not None else (
            "the shore of the map's water")

    def limits_at(self, xy: tuple[float, float], radius: float) -> list[tuple[str, tuple[
            float, float]]]:
        """Both sides of the cross-section of half-width ``radius`` (m) at local point
        ``xy``: the nearest shore and the nearest one beyond ``radius`` of it, each with what
        bounds the water there (see :meth:`limit_at`); one entry where they agree."""
        first = self.limit_at(xy)
        q = shapely.Point(first[1])
        other = self.water.boundary.difference(q.buffer(max(radius, LIMIT_PROBE_M)))
        out = [first]
        if not other.is_empty:
            p = shapely.Point(float(xy[0]), float(xy[1]))
            q2 = np.asarray(shapely.shortest_line(p, other).coords[1])
            if p.distance(shapely.Point(q2)) <= 1.5 * radius + 1.0:
                away = q2 - np.asarray(p.coords[0])
                norm = float(np.hypot(*away))
                probe = q2 + (away / norm if norm > 0 else np.zeros(2)) * LIMIT_PROBE_M
                second = (self._beyond(probe), (float(q2[0]), float(q2[1])))
                if second[0] != first[0]:
                    out.append(second)
        return out

    def separation(self, start: tuple[float, float], goal: tuple[float, float],
                   limit: int | None = SEPARATION_SHOWN) -> str:
        """What separates the water of ``start`` from the water of ``goal`` (local m), in
        words with map coordinates: on a chart, every barrier that together with the others
        cuts the passage (lock gates, a low bridge, depth areas too shallow, obstacles'
        buffers), each with its place, the kinds a user would change first first, at most
        ``limit`` of them and how many more (None: all); else the narrowest gap between the
        two waters."""
        found = self.barriers(start, goal)
        texts = [f"{why} at " + ", ".join(self.where(p) for p in places) + note
                 for why, places, note in found]
        chart = self.chart
        if chart is not None and len(texts) > 1 and chart.causes(self.water, start, goal):
            head = "cut by, together: "
            joined = "; ".join(texts if limit is None else texts[:limit])
            more = 0 if limit is None else len(texts) - limit
            return head + joined + (f"; and {more} more (--verbose lists them)" if more > 0
                                    else "")
        return "; or ".join(texts)

    def barriers(self, start: tuple[float, float], goal: tuple[float, float],
                 ) -> list[tuple[str, list[tuple[float, float]], str]]:
        """The barriers :meth:`separation` names: (what it is, where it is in local m, a
        note), nearest the straight line from ``start`` to ``goal`` first."""
        chart = self.chart
        if chart is not None:
            cut = chart.causes(self.water, start, goal)
            if cut:
                return [(why, [xy], "") for why, xy in cut]
            found = chart.separation(self.water, start, goal)
            if found:
                return [(why, list(places), "") for why, places in found]
        parts = self.parts()
        a, b = parts[self.part_index(start)], parts[self.part_index(goal)]
        gap = shapely.shortest_line(a, b)
        mid = gap.interpolate(0.5, normalized=True)
        why = self.explain(mid.x, mid.y) if self.explain else None
        return [(why or "land", [(mid.x, mid.y)],
                 f" (the narrowest gap between the two waters, {gap.length:.0f} m)")]

    def locks_on(self, xy: np.ndarray) -> list[str]:
        """The locks a polyline (local m) passes, by name (or kind and place), in order."""
        if not self.locks:
            return []
        line = shapely.LineString(np.asarray(xy, float))
        passed = [(line.project(lk.geometry.centroid), lk) for lk in self.locks
                  if lk.geometry.intersects(line)]
        return [lk.name or f"{lk.kind} at {self.where(lk.geometry.centroid.coords[0])}"
                for _, lk in sorted(passed, key=lambda p: p[0])]

    def axis_offset(self, xy: np.ndarray, step: float = 5.0) -> tuple[float, float] | None:
        """Mean and largest distance (m) of a polyline (local m, sampled every ``step`` m)
        from the chart's waterway axes (Inland ENC ``wtwaxs``), over its stretches within
        the water the axes run through; None where the map charts no axes."""
        if self.axes is None:
            return None
        xy = np.asarray(xy, float)
        pts = shapely.points(resample(xy, max(2, int(arc_length(xy)[-1] / step) + 1)))
        d = shapely.distance(self.axes, pts)
        # only where an axis is charted for this stretch: within the channel's half-width
        near = d <= np.maximum(self.clearance(*shapely.get_coordinates(pts).T) * 2.0, 1.0)
        if not near.any():
            return None
        return float(d[near].mean()), float(d[near].max())

    def simplified(self, tolerance: float = DEFAULT_TOLERANCE_M) -> Polygon | MultiPolygon:
        """The water with its boundary simplified for widths within ``tolerance`` (m) of the
        truth (see :meth:`simplification`)."""
        return self.simplification(tolerance).water

    def simplification(self, tolerance: float = DEFAULT_TOLERANCE_M) -> Simplified:
        """The water simplified for widths within ``tolerance`` (m) of the truth, with the
        boundary's measured deviation (m): Douglas-Peucker at ``SIMPLIFY_SHARE * tolerance``
        (:func:`garsa_ompl.water.simplify.simplify`), so that the boundary moves at most about
        half the tolerance either way, and a width measured in it and lowered by the deviation
        (see ``build_network``) errs by at most ``tolerance``, low."""
        if not (tolerance >= 0.0 and math.isfinite(tolerance)):
            raise ParameterError(f"tolerance must be >= 0 m, got {tolerance}")
        return simplify(self.water, SIMPLIFY_SHARE * tolerance)

    def features(self, tolerance: float = DEFAULT_TOLERANCE_M) -> BoundaryFeatures:
        """Decompose the (simplified) boundary into line and point features (local m)."""
        return boundary_features(self.simplified(tolerance))


def to_lonlat(waterway: Waterway, xy: np.ndarray) -> np.ndarray:
    """Local metres -> lon/lat (WGS84), whatever the map's own CRS."""
    t = Transformer.from_crs(waterway.crs, WGS84, always_xy=True)
    xy = np.asarray(xy, float).reshape(-1, 2)
    return np.column_stack(t.transform(xy[:, 0], xy[:, 1]))


def boundary_features(water: Polygon | MultiPolygon) -> BoundaryFeatures:
    """Segments, vertices and ring ids of every ring of ``water`` (closing duplicates removed;
    rings are numbered part by part, exterior first; rings of fewer than 3 vertices skipped)."""
    rings = shapely.get_rings(shapely.get_parts(water))
    xy, ring = shapely.get_coordinates(rings, return_index=True)
    if len(xy) == 0:
        raise GeometryError("the water has no boundary ring")
    # each ring's last coordinate closes it: segments run from every other one to the next
    closing = np.r_[ring[1:] != ring[:-1], True]
    n_open = np.bincount(ring[~closing], minlength=len(rings))
    i = np.flatnonzero(~closing & (n_open[ring] >= 3))
    a, b = xy[i], xy[i + 1]
    keep = np.any(a != b, axis=1)
    if not keep.any():
        raise GeometryError("the water has no boundary ring")
    a, b, ring_id = a[keep], b[keep], ring[i][keep]
    return BoundaryFeatures(np.stack([a, b], axis=1), a.copy(), ring_id)


# -- helpers --------------------------------------------------------------------------------------
def _as_crs(crs: CRS | str | None) -> CRS:
    if crs is None:
        return CRS.from_user_input(_LOCAL_ENGINEERING)
    try:
        return crs if isinstance(crs, CRS) else CRS.from_user_input(crs)
    except Exception:
        raise MapError(f"unknown CRS {crs!r}") from None


# A local engineering CRS in metres, for maps given in plain local coordinates.
_LOCAL_ENGINEERING = (
    'ENGCRS["local metres",EDATUM["local"],CS[Cartesian,2],'
    'AXIS["easting (X)",east,ORDER[1],LENGTHUNIT["metre",1]],'
    'AXIS["northing (Y)",north,ORDER[2],LENGTHUNIT["metre",1]]]'
)


def _is_metric(crs: CRS) -> bool:
    try:
        return all(ax.unit_name in ("metre", "meter") for ax in crs.axis_info[:2])
    except Exception:
        return False


def local_frame(map_crs: CRS, geom: Any) -> tuple[CRS, Transformer | None]:
    """The local metric CRS for a map and the transform into it (None when they coincide)."""
    if not map_crs.is_geographic and _is_metric(map_crs):
        return map_crs, None
    if map_crs.is_geographic:
        x0, y0, x1, y1 = geom.bounds
        if x1 - x0 > MAX_SPAN_DEG or y1 - y0 > MAX_SPAN_DEG:
            raise MapError(
                f"the map spans {x1 - x0:.1f} deg of longitude and {y1 - y0:.1f} deg of "
                f"latitude; one local metric projection serves at most {MAX_SPAN_DEG:g} deg "
                "(distances would be distorted): clip it to the waters of the passage")
    lonlat = geom.centroid
    if not map_crs.is_geographic:
        t = Transformer.from_crs(map_crs, WGS84, always_xy=True)
        lon, lat = t.transform(lonlat.x, lonlat.y)
    else:
        lon, lat = lonlat.x, lonlat.y
    infos = query_utm_crs_info(
        datum_name="WGS 84", area_of_interest=AreaOfInterest(lon, lat, lon, lat)
    )
    if not infos:
        raise MapError(f"no UTM zone for lon {lon:.4f}, lat {lat:.4f}")
    local = CRS.from_epsg(int(infos[0].code))
    return local, Transformer.from_crs(map_crs, local, always_xy=True)
