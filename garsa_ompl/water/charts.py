"""Chart rules: which charted water is navigable for one ship (S-57 object classes).

An ENC gives draft-aware navigable water: the depth areas (DEPARE) and dredged areas (DRGARE)
whose minimum depth DRVAL1 is at least ``draft + ukc``, minus land (LNDARE), shoreline
constructions, pontoons and hulks (SLCONS, PONTON, HULKES; lines and points buffered by
``structure_buffer``) and minus the hazards (OBSTRN, WRECKS, UWTROC) whose sounding VALSOU is
shallower than ``draft + ukc`` or unknown, buffered by ``hazard_buffer``. Several cells merge
into one waterway; where cells overlap, the cell of the larger intended usage (harbour over
approach) is used within its coverage (M_COVR). Traffic separation scheme lane parts (TSSLPT,
with ORIENT) and separation zones (TSEZNE) become the waterway's traffic rules
(:mod:`garsa_ompl.water.traffic`). The cells' layers come from :mod:`garsa_ompl.io.s57` as
:class:`CellLayers` (lon/lat); this module knows no file format.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely

from ..errors import GeometryError, ParameterError
from ..ship import DEFAULT_AIR_MARGIN_M, DEFAULT_UKC_M
from .overheads import Overhead
from .traffic import ZONE, TrafficArea, bearing_direction, zone_direction
from .waterway import WGS84, Waterway, local_frame, polygonal_part

DEFAULT_HAZARD_BUFFER_M = 20.0
DEFAULT_STRUCTURE_BUFFER_M = 3.0

#: S-57 object classes the rules read (see :class:`CellLayers`).
DEPTH_LAYERS = ("DEPARE", "DRGARE")
LAND_LAYERS = ("LNDARE",)
STRUCTURE_LAYERS = ("SLCONS", "PONTON", "HULKES")
HAZARD_LAYERS = ("OBSTRN", "WRECKS", "UWTROC")
#: Overhead structures a ship passes under (S-57 object classes), and what each is called.
OVERHEAD_LAYERS = ("BRIDGE", "CBLOHD", "PIPOHD", "CONVYR")
OVERHEAD_KINDS = {"BRIDGE": "bridge", "CBLOHD": "overhead cable", "PIPOHD": "overhead pipeline",
                  "CONVYR": "conveyor"}
#: CATBRG values of opening bridges: opening, swing, lifting, bascule, draw, transporter.
OPENING_BRIDGES = {2, 3, 4, 5, 7, 8}
#: Fairways (areas) and recommended tracks and navigation lines (lines), S-57 classes.
FAIRWAY_LAYERS = ("FAIRWY",)
TRACK_LAYERS = ("RECTRC", "NAVLNE")
#: Half-width (m) of the band along a recommended track or navigation line that counts as
#: "along" it.
TRACK_BAND_M = 50.0
#: Width (m) of the cut an overhead line (a cable, a bridge drawn as a line) makes in the water.
OVERHEAD_LINE_CUT_M = 2.0


@dataclass(frozen=True)
class ChartedOverhead:
    """An overhead structure as charted (lon/lat): its object class, name and vertical
    clearances (m; NaN where not charted), and whether it is an opening bridge."""

    geometry: Any
    layer: str
    name: str | None
    verclr: float
    verccl: float
    vercop: float
    vercsa: float
    opening: bool

    def clearance(self, bridge_openings: bool) -> float:
        """The vertical clearance (m) that applies to a passage (see :class:`Overhead`)."""
        if self.opening:
            if bridge_openings and math.isfinite(self.vercop):
                return float(self.vercop)
            return float(self.verccl if math.isfinite(self.verccl) else self.verclr)
        if math.isfinite(self.vercsa):
            return float(self.vercsa)
        return float(self.verclr)


@dataclass(frozen=True)
class ChartedTraffic:
    """A traffic separation scheme part as charted (lon/lat): a lane with its ORIENT (deg
    true) or a separation zone, and its name."""

    geometry: Any
    kind: str
    orient: float | None
    name: str | None


@dataclass(frozen=True)
class CellLayers:
    """What the rules read of one chart cell (lon/lat): depth areas with DRVAL1, land areas,
    structures and land lines/points, hazards with VALSOU, the coverage (M_COVR CATCOV 1),
    fairways and tracks, overhead structures and traffic areas. ``band`` is the intended
    usage (DSID_INTU): where cells overlap, the higher band wins."""

    name: str
    band: int
    depth_areas: np.ndarray
    depth_min: np.ndarray
    land: list[Any] = field(default_factory=list)
    structures: list[Any] = field(default_factory=list)
    hazards: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=object))
    hazard_depth: np.ndarray = field(default_factory=lambda: np.empty(0))
    coverage: list[Any] = field(default_factory=list)
    fairways: list[Any] = field(default_factory=list)
    overheads: list[ChartedOverhead] = field(default_factory=list)
    traffic: list[ChartedTraffic] = field(default_factory=list)


@dataclass(frozen=True)
class ChartRules:
    """What makes charted water navigable for one ship, validated on construction: its
    ``draft`` and under-keel clearance ``ukc`` (m), the safety radii round hazards and round
    structures and land lines (m), its ``air_draft`` (m above the waterline; None: overhead
    structures are not checked) with ``air_margin`` (m), whether opening bridges open
    (``bridge_openings``), and the height of tide at passage (``tide``, m, added to every
    charted depth)."""

    draft: float
    ukc: float = DEFAULT_UKC_M
    hazard_buffer: float = DEFAULT_HAZARD_BUFFER_M
    structure_buffer: float = DEFAULT_STRUCTURE_BUFFER_M
    air_draft: float | None = None
    air_margin: float = DEFAULT_AIR_MARGIN_M
    bridge_openings: bool = False
    tide: float = 0.0

    def __post_init__(self) -> None:
        for name, val, positive in (("draft", self.draft, True), ("ukc", self.ukc, False),
                                    ("hazard_buffer", self.hazard_buffer, False),
                                    ("structure_buffer", self.structure_buffer, False)):
            if not math.isfinite(val) or val < 0 or (positive and val == 0):
                raise ParameterError(f"{name} must be {'> 0' if positive else '>= 0'} m, "
                                     f"got {val}")
        air = self.air_draft
        if air is not None and not (math.isfinite(air) and air > 0):
            raise ParameterError(f"air draft must be > 0 m, got {air}")
        if not (math.isfinite(self.air_margin) and self.air_margin >= 0):
            raise ParameterError(f"air margin must be >= 0 m, got {self.air_margin}")
        if not math.isfinite(self.tide):
            raise ParameterError(f"tide must be a finite height in m, got {self.tide}")

    @property
    def need(self) -> float:
        """The charted depth (m) the ship needs: draft + UKC less the tide."""
        return self.draft + self.ukc - self.tide


class _Frame:
    """The local UTM frame of a set of cells: lon/lat geometries to local metres."""

    def __init__(self, cells: Sequence[CellLayers]) -> None:
        everything = shapely.union_all([g for c in cells for g in c.depth_areas])
        self.crs, to_local = local_frame(WGS84, everything)
        assert to_local is not None
        self._to_local = to_local

    def __call__(self, geoms: Sequence[Any] | np.ndarray) -> list[Any]:
        if len(geoms) == 0:
            return []
        arr = np.asarray(list(geoms), dtype=object)
        return list(shapely.transform(arr, lambda xy: np.column_stack(
            self._to_local.transform(xy[:, 0], xy[:, 1]))))


def _buffered(geoms: list[Any], radius: float) -> list[Any]:
    """Geometries buffered by ``radius`` m (as they are where it is 0)."""
    if radius <= 0 or not geoms:
        return list(geoms)
    return list(shapely.buffer(np.asarray(geoms, dtype=object), radius, quad_segs=4))


def chart_water(cells: Sequence[CellLayers], rules: ChartRules) -> Waterway:
    """Navigable water of chart cells for a ship under ``rules``: depth areas at least
    ``draft + ukc`` deep (after the tide), less land, buffered structures and hazards.

    With an air draft, water under a bridge, overhead cable, pipeline or conveyor whose
    vertical clearance is below ``air_draft + air_margin`` (or is not charted) is not
    navigable; an opening bridge counts with its closed clearance, or with its open one
    (VERCOP) with ``bridge_openings``. Vertical clearances are heights above the chart's
    vertical datum for heights (on US charts, mean high water), not above the water at the
    time of passage.
    """
    draft, ukc, tide = rules.draft, rules.ukc, rules.tide
    hazard_buffer, structure_buffer = rules.hazard_buffer, rules.structure_buffer
    air_draft, air_margin = rules.air_draft, rules.air_margin
    bridge_openings = rules.bridge_openings
    need = rules.need
    loc = _Frame(cells)
    waters: list[Any] = []
    higher: list[Any] = []  # coverages of the cells of larger scale, as they are done
    higher_union: Any = None
    deep_before_buffers = False
    overheads: list[Overhead] = []
    fairway_parts: list[Any] = []
    traffic: list[TrafficArea] = []

    def charted_above(g: Any) -> bool:
        return higher_union is not None and bool(higher_union.contains(g))

    for cell in sorted(cells, key=lambda c: -c.band):
        for a, g in zip(cell.traffic, loc([a.geometry for a in cell.traffic]), strict=True):
            if charted_above(g):
                continue  # a larger-scale cell charts this place
            c = g.centroid
            direction = (zone_direction(g) if a.kind == ZONE else
                         bearing_direction(loc.crs, c.x, c.y, float(a.orient or 0.0)))
            traffic.append(TrafficArea(g, a.kind, direction, a.name, a.orient))
        for g in loc(cell.fairways):
            fairway_parts.append(g if g.geom_type in ("Polygon", "MultiPolygon")
                                 else g.buffer(TRACK_BAND_M, quad_segs=4))
        depth_local = loc(cell.depth_areas)
        ok = [g for g, d in zip(depth_local, cell.depth_min >= need, strict=True) if d]
        cov = shapely.union_all(loc(cell.coverage) if cell.coverage else depth_local)
        if ok:
            water = shapely.union_all(ok)
            deep_before_buffers = deep_before_buffers or not water.intersection(cov).is_empty
            stop = loc(cell.land)
            if structure_buffer > 0:
                stop += _buffered(loc(cell.structures), structure_buffer)
            shallow = ~(cell.hazard_depth >= need)  # unknown (NaN) counts as a hazard
            stop += _buffered(loc(cell.hazards[shallow]), hazard_buffer)
            for o, g in zip(cell.overheads, loc([o.geometry for o in cell.overheads]),
                            strict=True):
                if charted_above(g):
                    continue  # a larger-scale cell charts this place
                clearance = o.clearance(bridge_openings)
                blocks = air_draft is not None and not clearance >= air_draft + air_margin
                if g.geom_type not in ("Polygon", "MultiPolygon"):
                    g = g.buffer(OVERHEAD_LINE_CUT_M / 2.0, quad_segs=2)
                overheads.append(Overhead(g, OVERHEAD_KINDS[o.layer], o.name, clearance,
                                          blocks, o.opening, o.vercop))
                if blocks:
                    stop.append(g)
            if stop:
                water = water.difference(shapely.union_all(stop))
            water = water.intersection(cov)
            if higher_union is not None:
                water = water.difference(higher_union)
            waters.append(water)
        higher.append(cov)
        higher_union = cov if higher_union is None else shapely.union(higher_union, cov)
    merged = polygonal_part(shapely.union_all(waters)) if waters else None
    if merged is not None and len(waters) > 1:
        merged = _close_seams(merged, higher[:-1])
    if merged is None or merged.is_empty:
        if deep_before_buffers:
            raise GeometryError(
                f"no water is left: the water deep enough for draft {draft:g} m + UKC {ukc:g} m "
                f"is all within --hazard-buffer {hazard_buffer:g} m of a hazard or "
                f"--structure-buffer {structure_buffer:g} m of land or a structure")
        raise GeometryError(f"no water is deep enough for draft {draft:g} m + UKC {ukc:g} m")
    merged = merged if merged.is_valid else polygonal_part(shapely.make_valid(merged))
    name = "+".join(c.name for c in cells)
    depth_polys = loc([g for c in cells for g in c.depth_areas])
    depth_vals = np.concatenate([c.depth_min for c in cells])
    depth_bands = np.concatenate([np.full(len(c.depth_min), float(c.band)) for c in cells])
    air = None if air_draft is None else (air_draft, air_margin)
    return Waterway(merged, loc.crs, WGS84, name,
                    explain=ChartExplainer(depth_polys, depth_vals, depth_bands, higher, draft,
                                           ukc, overheads, air, tide),
                    overheads=tuple(o for o in overheads if o.geometry.intersects(merged)
                                    or o.blocks),
                    fairways=(polygonal_part(shapely.union_all(fairway_parts))
                              if fairway_parts else None),
                    traffic=tuple(a for a in traffic if a.geometry.intersects(merged)))


#: Gaps narrower than twice this (m) along a coverage seam between cells are closed.
SEAM_GAP_M = 0.5


def _close_seams(water: Any, coverages: list[Any]) -> Any:
    """Close the slits the cells' coverage seams leave in merged water: a morphological
    closing by ``SEAM_GAP_M``, kept only within ``2 SEAM_GAP_M`` of a seam (the edge of a
    larger-scale cell's coverage), so no land away from a seam is touched."""
    if not coverages:
        return water
    seams = shapely.union_all([shapely.buffer(shapely.boundary(c), 2 * SEAM_GAP_M)
                               for c in coverages])
    closed = shapely.buffer(shapely.buffer(water, SEAM_GAP_M, quad_segs=2, join_style="mitre"),
                            -SEAM_GAP_M, quad_segs=2, join_style="mitre")
    patch = shapely.intersection(closed, seams)
    out = polygonal_part(shapely.union(water, patch))
    # what is left of a slit: degenerate holes (under 1 m2) on a seam
    parts = []
    for part in getattr(out, "geoms", [out]):
        keep = [r for r in part.interiors
                if shapely.Polygon(r).area >= 1.0 or not seams.intersects(r)]
        parts.append(shapely.Polygon(part.exterior, keep))
    return polygonal_part(shapely.union_all(parts))


class ChartExplainer:
    """Why a local point is not navigable on the chart (depth, hazard/structure, land), the
    charted depth at points, and the areas refused and why: a
    :class:`~garsa_ompl.water.waterway.ChartExplanation`."""

    def __init__(self, polys: list[Any], depth: np.ndarray, band: np.ndarray,
                 coverage: list[Any], draft: float, ukc: float,
                 overheads: list[Overhead] | None = None,
                 air: tuple[float, float] | None = None, tide: float = 0.0) -> None:
        self._tree = shapely.STRtree(polys)
        self._depth, self._band = depth, band
        self._coverage = shapely.union_all(coverage) if coverage else None
        self._draft, self._ukc = draft, ukc
        self._blocking = [o for o in overheads or [] if o.blocks]
        self._air = air
        self._tide = tide

    def depth_at(self, xy: np.ndarray) -> np.ndarray:
        """Charted minimum depth (m, DRVAL1 plus the tide; the larger-scale cell winning)
        at local points ``xy`` (n, 2); NaN where no depth area is charted."""
        xy = np.asarray(xy, float).reshape(-1, 2)
        out = np.full(len(xy), np.nan)
        # bounding boxes from the R-tree, then each candidate polygon (prepared) tests its
        # points at once: far faster than a predicate query of complex polygons point by point
        pts, polys = self._tree.query(shapely.points(xy))
        if len(pts) == 0:
            return out
        hit = np.zeros(len(pts), bool)
        geoms = self._tree.geometries
        order = np.argsort(polys, kind="stable")
        pts, polys = pts[order], polys[order]
        starts = np.flatnonzero(np.r_[True, polys[1:] != polys[:-1]])
        for a, b in zip(starts, np.r_[starts[1:], len(polys)], strict=True):
            poly = geoms[polys[a]]
            shapely.prepare(poly)
            sel = pts[a:b]
            hit[a:b] = shapely.intersects_xy(poly, xy[sel, 0], xy[sel, 1])
        pts, polys = pts[hit], polys[hit]
        if len(pts) == 0:
            return out
        band = self._band[polys]
        top = np.full(len(xy), -np.inf)
        np.maximum.at(top, pts, band)
        keep = band == top[pts]
        depth = np.where(np.isfinite(self._depth[polys]), self._depth[polys], np.inf)
        low = np.full(len(xy), np.inf)
        np.minimum.at(low, pts[keep], depth[keep])
        return np.where(np.isfinite(low), low + self._tide, np.nan)

    def blocking(self) -> list[Overhead]:
        """The overhead structures too low for the ship (cut out of the water)."""
        return list(self._blocking)

    def describe(self, o: Overhead) -> str:
        """Why an overhead structure stops the ship, in one phrase."""
        assert self._air is not None
        return o.describe(*self._air)

    def refused_areas(self, water: Any, simplify_m: float = 2.0) -> list[tuple[Any, str]]:
        """The charted areas that are not navigable water for this ship, each with its reason
        (local m, simplified by ``simplify_m`` for display): water too shallow (per charted
        depth), charted land, and hazard or structure safety buffers."""
        polys = np.asarray(self._tree.geometries, dtype=object)
        need = self._draft + self._ukc
        out: list[tuple[Any, str]] = []
        shallow = ~(self._depth + self._tide >= need)
        for d in np.unique(self._depth[shallow & np.isfinite(self._depth)]):
            area = shapely.union_all(polys[shallow & (self._depth == d)]).difference(water)
            if not area.is_empty:
                out.append((area, f"charted {d:g} m deep: draft {self._draft:g} m + UKC "
                                  f"{self._ukc:g} m need {need:g} m"))
        unknown = shallow & ~np.isfinite(self._depth)
        if unknown.any():
            area = shapely.union_all(polys[unknown]).difference(water)
            if not area.is_empty:
                out.append((area, "depth not charted"))
        overhead = None
        for o in self._blocking:
            out.append((o.geometry, "under " + self.describe(o)))
        if self._blocking:
            overhead = shapely.union_all([o.geometry for o in self._blocking])
        deep = shapely.union_all(polys[~shallow]) if (~shallow).any() else None
        if deep is not None:
            area = deep.difference(water)
            if overhead is not None:
                area = area.difference(overhead)
            if not area.is_empty:
                out.append((area, "inside a hazard's or structure's safety buffer"))
        if self._coverage is not None and len(polys):
            area = self._coverage.difference(shapely.union_all(polys))
            if not area.is_empty:
                out.append((area, "charted land"))
        return [(shapely.simplify(a, simplify_m), why) for a, why in out]

    def __call__(self, x: float, y: float) -> str | None:
        p = shapely.Point(x, y)
        for o in self._blocking:
            if o.geometry.intersects(p):
                return "under " + self.describe(o)
        hits = self._tree.query(p, predicate="intersects")
        if hits.size == 0:
            if self._coverage is not None and self._coverage.intersects(p):
                return "on charted land"
            return None  # off the chart: the caller says so
        # the larger-scale cell's depth, as in the merged water
        hits = hits[self._band[hits] == self._band[hits].max()]
        vals = self._depth[hits]
        d = float(np.nanmin(vals)) + self._tide if np.isfinite(vals).any() else math.nan
        need = self._draft + self._ukc
        if not d >= need:
            where = f"charted {d - self._tide:g} m deep" + (
                f" ({d:g} m with the tide)" if self._tide else "")
            return (f"in water {where}, too shallow for draft {self._draft:g} m + "
                    f"UKC {self._ukc:g} m")
        return "too close to a charted hazard or structure (inside its safety buffer)"
