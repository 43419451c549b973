"""Cells and rules -> one :class:`~garsa_ompl.water.waterway.Waterway`: the deep-enough depth
and dredged areas of each cell, less land, structures, obstacles and hazards with their safety
buffers (each cut a :class:`~garsa_ompl.water.structures.Barrier` with its reason, so refusals
name it), gates and locks closed or passed, overheads against the air draft, invalid polygons
repaired, several cells merged by scale and coverage, the seams between them closed."""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from shapely.errors import GEOSException

from ...errors import GeometryError, NoWaterError, article
from ..polygons import polygonal_part
from ..structures import Barrier, Lock, Overhead
from ..traffic import ZONE, TrafficArea, bearing_direction, zone_direction
from ..waterway import WGS84, Waterway, local_frame
from .catalogue import (
    HAZARD_KINDS,
    OVERHEAD_KINDS,
)
from .explain import ChartExplainer
from .rules import (
    CellLayers,
    ChartedLock,
    ChartedObstacle,
    ChartRules,
)

#: Half-width (m) of the band along a recommended track or navigation line that counts as
#: "along" it.
TRACK_BAND_M = 50.0
#: Width (m) of the cut an overhead line (a cable, a bridge drawn as a line) makes in the water.
OVERHEAD_LINE_CUT_M = 2.0
#: Half-width (m) of the cut a closed gate makes at least (a gate is charted as a line).
GATE_CUT_M = 2.0
#: Gates of one lock lie within this (m) of each other.
LOCK_GATES_APART_M = 400.0


















class _Frame:
    """The local UTM frame of a set of cells: lon/lat geometries to local metres."""

    def __init__(self, cells: Sequence[CellLayers]) -> None:
        # the UTM zone of the depth areas' extent (their bounds: no union of every polygon)
        extent = shapely.box(*shapely.total_bounds(np.asarray(
            [g for c in cells for g in c.depth_areas], dtype=object)))
        self.crs, to_local = local_frame(WGS84, extent)
        assert to_local is not None
        self._to_local = to_local

    def __call__(self, geoms: Sequence[Any] | np.ndarray) -> list[Any]:
        if len(geoms) == 0:
            return []
        arr = np.asarray(list(geoms), dtype=object)
        return list(shapely.transform(arr, lambda xy: np.column_stack(
            self._to_local.transform(xy[:, 0], xy[:, 1]))))


#: Segments per quarter circle of a safety buffer.
BUFFER_QUAD_SEGS = 4
#: A buffer polygon's vertices lie on its circle and its edges inside it by this factor:
#: radii are divided by it, so the polygon holds the whole circle (a cut keeps its radius).
_INSCRIBED = math.cos(math.pi / (4 * BUFFER_QUAD_SEGS))


def _buffered(geoms: list[Any], radius: float | np.ndarray) -> list[Any]:
    """Geometries grown by at least ``radius`` m everywhere (as they are where it is 0)."""
    r = np.asarray(radius, float)
    if not geoms or not (r > 0).any():
        return list(geoms)
    return list(shapely.buffer(np.asarray(geoms, dtype=object), r / _INSCRIBED,
                               quad_segs=BUFFER_QUAD_SEGS))


class _Repairs:
    """Invalid chart polygons made valid (their polygonal parts kept), counted."""

    def __init__(self) -> None:
        self.count = 0

    def polygons(self, geoms: Sequence[Any] | np.ndarray) -> list[Any]:
        """``geoms`` (areas) with every invalid one replaced by its valid polygonal part (an
        empty polygon where nothing polygonal is left)."""
        return self._mend(geoms, polygonal_part)

    def any(self, geoms: Sequence[Any] | np.ndarray) -> list[Any]:
        """``geoms`` (points, lines or areas) with every invalid one made valid, whatever
        parts that leaves (a bow-tie area, say, becomes two triangles)."""
        return self._mend(geoms, lambda g: g)

    def _mend(self, geoms: Sequence[Any] | np.ndarray, keep: Any) -> list[Any]:
        arr = np.asarray(list(geoms), dtype=object)
        if len(arr) == 0:
            return []
        bad = ~shapely.is_valid(arr)
        if bad.any():
            self.count += int(bad.sum())
            arr = arr.copy()
            arr[bad] = [keep(shapely.make_valid(g)) for g in arr[bad]]
        return list(arr)


def _obstacle_reason(label: str, name: str | None, option: str, radius: float) -> str:
    what = f"{article(label)} {label}" + (f" '{name}'" if name else "")
    return f"within the {radius:g} m {option} of {what}" if radius > 0 else f"on {what}"


def _gate_groups(gates: list[tuple[Any, ChartedObstacle]]) -> list[tuple[Any, list[Any]]]:
    """Gates (local) grouped into locks: those within LOCK_GATES_APART_M of each other."""
    if not gates:
        return []
    geoms = [g for g, _ in gates]
    hulls = shapely.get_parts(shapely.union_all(shapely.buffer(
        np.asarray(geoms, dtype=object), LOCK_GATES_APART_M / 2)))
    out: list[tuple[Any, list[Any]]] = []
    for hull in hulls:
        members = [(g, o) for g, o in gates if hull.intersects(g)]
        out.append((shapely.union_all([g for g, _ in members]), [o for _, o in members]))
    return out


def _lock_depth(lock: ChartedLock, basin: Any, depth_local: list[Any],
                depth_min: np.ndarray, need: float) -> float:
    """A lock basin's depth (m): its own where charted, else the shallower of the navigable
    waters it joins (the deepest adjacent water where none is navigable)."""
    if math.isfinite(lock.depth):
        return lock.depth
    near = basin.buffer(1.0)
    adjacent = np.array([d for g, d in zip(depth_local, depth_min, strict=True)
                         if math.isfinite(d) and g.intersects(near)
                         and not basin.buffer(-1.0).contains(g)])
    if len(adjacent) == 0:
        return math.nan
    deep = adjacent[adjacent >= need]
    return float(deep.min()) if len(deep) else float(adjacent.max())


@dataclass
class _Assembly:
    """The water of the cells as it is built, largest scale first."""

    rules: ChartRules
    loc: _Frame
    repairs: _Repairs
    waters: list[Any] = field(default_factory=list)
    higher: list[Any] = field(default_factory=list)
    higher_union: Any = None
    deep_before_cuts: bool = False
    overheads: list[Overhead] = field(default_factory=list)
    fairway_parts: list[Any] = field(default_factory=list)
    traffic: list[TrafficArea] = field(default_factory=list)
    barriers: list[Barrier] = field(default_factory=list)
    locks: list[Lock] = field(default_factory=list)
    axes: list[Any] = field(default_factory=list)
    cut: Counter[str] = field(default_factory=Counter)
    undepthed: list[Any] = field(default_factory=list)
    #: per cell: the deep water before the cuts (within its coverage), and lock basins
    deep: list[Any] = field(default_factory=list)

    def charted_above(self, g: Any) -> bool:
        return self.higher_union is not None and bool(self.higher_union.contains(g))

    def add_cell(self, cell: CellLayers) -> None:
        rules, loc = self.rules, self.loc
        need = rules.need
        for a, g in zip(cell.traffic, loc([a.geometry for a in cell.traffic]), strict=True):
            if self.charted_above(g):
                continue  # a larger-scale cell charts this place
            c = g.centroid
            direction = (zone_direction(g) if a.kind == ZONE else
                         bearing_direction(loc.crs, c.x, c.y, float(a.orient or 0.0)))
            self.traffic.append(TrafficArea(g, a.kind, direction, a.name, a.orient))
        for g in loc(cell.fairways):
            self.fairway_parts.append(g if g.geom_type in ("Polygon", "MultiPolygon")
                                      else g.buffer(TRACK_BAND_M, quad_segs=4))
        self.axes.extend(loc(cell.axes))
        depth_local = self.repairs.polygons(loc(cell.depth_areas))
        cov = shapely.union_all(self.repairs.polygons(
            loc(cell.coverage) if cell.coverage else depth_local))
        ok = [g for g, d in zip(depth_local, cell.depth_min >= need, strict=True) if d]
        undepthed = self._undepthed(cell, depth_local)
        assumed = None
        if undepthed is not None and rules.assume_depth is not None \
                and rules.assume_depth + rules.tide >= rules.draft + rules.ukc:
            ok.append(undepthed)
            assumed = undepthed
        lock_water = self._locks(cell, depth_local, need) if rules.through_locks else []
        if ok or lock_water:
            water = shapely.union_all(ok + lock_water)
            self.deep_before_cuts = (self.deep_before_cuts
                                     or not water.intersection(cov).is_empty)
            stop = self._stops(cell, water, need, assumed)
            deep = water.intersection(cov)
            if self.higher_union is not None:
                deep = deep.difference(self.higher_union)
            self.deep.append(shapely.union_all([deep, *self.repairs.polygons(
                self.loc([lk.geometry for lk in cell.locks]))]))
            if stop:
                water = water.difference(shapely.union_all(stop))
            water = water.intersection(cov)
            if self.higher_union is not None:
                water = water.difference(self.higher_union)
            self.waters.append(water)
        self.higher.append(cov)
        self.higher_union = cov if self.higher_union is None else shapely.union(
            self.higher_union, cov)

    def _undepthed(self, cell: CellLayers, depth_local: list[Any]) -> Any:
        """The cell's canal and river areas that no depth area covers (local m), or None."""
        if not cell.undepthed:
            return None
        areas = shapely.union_all(self.repairs.polygons(self.loc(cell.undepthed)))
        rest = polygonal_part(areas.difference(shapely.union_all(depth_local)))
        if rest.is_empty or rest.area < 1.0:
            return None
        self.undepthed.append(rest)
        return rest

    def _stops(self, cell: CellLayers, water: Any, need: float,
               assumed: Any = None) -> list[Any]:
        """Everything this cell cuts out of ``water``, each recorded as a barrier.
        ``assumed``: the canals and rivers taken as water (``--assume-depth``); a chart draws
        them over its land areas (S-57: CANALS and RIVERS are features on the skin of the
        earth, LNDARE beneath them), so the land does not cut them."""
        rules, loc = self.rules, self.loc
        stop: list[Any] = self.repairs.polygons(loc(cell.land))
        if assumed is not None and not assumed.is_empty:
            stop = [polygonal_part(g.difference(assumed)) for g in stop]
        if rules.structure_buffer > 0:
            stop += _buffered(self.repairs.any(loc(cell.structures)), rules.structure_buffer)
            self._record(stop[len(stop) - len(cell.structures):], water,
                         [f"within the {rules.structure_buffer:g} m --structure-buffer of a "
                          "shoreline construction, pontoon or hulk"] * len(cell.structures),
                         ["structure"] * len(cell.structures))
        shallow = ~(cell.hazard_depth >= need)  # unknown (NaN) counts as a hazard
        hazards = _buffered(self.repairs.any(loc(cell.hazards[shallow])), rules.hazard_buffer)
        stop += hazards
        layers = (cell.hazard_layer[shallow] if len(cell.hazard_layer) == len(shallow)
                  else np.full(int(shallow.sum()), "OBSTRN", dtype=object))
        depths = cell.hazard_depth[shallow]
        self._record(hazards, water, [
            f"within the {rules.hazard_buffer:g} m --hazard-buffer of a "
            f"{HAZARD_KINDS.get(str(lay), 'hazard')} "
            + (f"charted {d:g} m deep" if math.isfinite(d) else "of unknown depth")
            for lay, d in zip(layers, depths, strict=True)], ["hazard"] * len(hazards))
        stop += self._obstacles(cell, water)
        if not rules.through_locks:
            stop += self._closed_locks(cell, water)
        stop += self._overheads(cell)
        return stop

    def _record(self, geoms: list[Any], water: Any, reasons: list[str],
                groups: list[str]) -> None:
        """Keep the cuts that meet ``water`` as barriers, counting them by group."""
        if not geoms:
            return
        arr = np.asarray(geoms, dtype=object)
        shapely.prepare(water)
        meets = shapely.intersects(water, arr)
        for k in np.flatnonzero(meets):
            self.barriers.append(Barrier(arr[k], reasons[k], groups[k]))
            self.cut[groups[k]] += 1

    def _obstacles(self, cell: CellLayers, water: Any) -> list[Any]:
        rules = self.rules
        if not cell.obstacles:
            return []
        geoms = self.repairs.any(self.loc([o.geometry for o in cell.obstacles]))
        radius = np.array([rules.buoy_buffer if o.floating else rules.structure_buffer
                           for o in cell.obstacles])
        cut = _buffered(geoms, radius)
        reasons = [_obstacle_reason(o.label, o.name, "--buoy-buffer" if o.floating else
                                    "--structure-buffer", r)
                   for o, r in zip(cell.obstacles, radius, strict=True)]
        self._record(cut, water, reasons, [o.label for o in cell.obstacles])
        return cut

    def _closed_locks(self, cell: CellLayers, water: Any) -> list[Any]:
        """Gates and lock basins, closed for a ship that does not pass locks."""
        rules = self.rules
        cut: list[Any] = []
        half = max(rules.structure_buffer, GATE_CUT_M)
        gates = self.repairs.any(self.loc([o.geometry for o in cell.gates]))
        for g, o in zip(gates, cell.gates, strict=True):
            cut.append(_buffered([g], half)[0])
            what = f"{o.label} '{o.name}'" if o.name else f"{o.label}s"
            self._record([cut[-1]], water, [f"{what}: closed without --through-locks"],
                         [o.label])
        basins = self.repairs.polygons(self.loc([lk.geometry for lk in cell.locks]))
        for g, lk in zip(basins, cell.locks, strict=True):
            cut.append(g)
            what = f"lock basin '{lk.name}'" if lk.name else "a lock basin"
            self._record([g], water, [f"{what}: closed without --through-locks"],
                         ["lock basin"])
        return cut

    def _locks(self, cell: CellLayers, depth_local: list[Any], need: float) -> list[Any]:
        """With ``through_locks``: the lock basins the ship fits as water (their depth as
        :func:`_lock_depth` says), and the locks it may pass recorded; a basin too small or
        too shallow becomes a barrier."""
        rules = self.rules
        water: list[Any] = []
        basins = self.repairs.polygons(self.loc([lk.geometry for lk in cell.locks]))
        for g, lk in zip(basins, cell.locks, strict=True):
            name = f"lock '{lk.name}'" if lk.name else "a lock"
            depth = _lock_depth(lk, g, depth_local, cell.depth_min, need)
            why = None
            if rules.beam is not None and lk.width < rules.beam:
                why = f"{name}: {lk.width:g} m wide, beam {rules.beam:g} m"
            elif rules.length is not None and lk.length < rules.length:
                why = f"{name}: {lk.length:g} m long, ship {rules.length:g} m"
            elif not depth >= need:
                shown = f"{depth:g} m deep" if math.isfinite(depth) else "depth not charted"
                why = (f"{name}: {shown}, draft {rules.draft:g} m + UKC {rules.ukc:g} m need "
                       f"{rules.draft + rules.ukc:g} m")
            if why is None:
                water.append(g)
                self.locks.append(Lock(g, lk.name, "lock basin"))
            else:
                self.barriers.append(Barrier(g, why, "lock basin"))
        gates = self.repairs.any(self.loc([o.geometry for o in cell.gates]))
        for geom, members in _gate_groups(list(zip(gates, cell.gates, strict=True))):
            names = sorted({o.name for o in members if o.name})
            self.locks.append(Lock(geom, "; ".join(names) or None, "lock gates"))
        return water

    def _overheads(self, cell: CellLayers) -> list[Any]:
        rules = self.rules
        cut: list[Any] = []
        geoms = self.repairs.any(self.loc([o.geometry for o in cell.overheads]))
        for o, g in zip(cell.overheads, geoms, strict=True):
            if self.charted_above(g):
                continue  # a larger-scale cell charts this place
            clearance = o.clearance(rules.bridge_openings)
            blocks = (rules.air_draft is not None
                      and not clearance >= rules.air_draft + rules.air_margin)
            if g.geom_type not in ("Polygon", "MultiPolygon"):
                g = g.buffer(OVERHEAD_LINE_CUT_M / 2.0, quad_segs=2)
            unopened = (rules.bridge_openings and o.opening and not math.isfinite(o.vercop)
                        and not o.clears_when_open)
            self.overheads.append(Overhead(g, OVERHEAD_KINDS[o.layer.upper()], o.name,
                                           clearance, blocks, o.opening, o.vercop,
                                           unopened, o.clears_when_open))
            if blocks:
                cut.append(g)
        return cut


def chart_water(cells: Sequence[CellLayers], rules: ChartRules) -> Waterway:
    """Navigable water of chart cells for a ship under ``rules`` (see the module doc).

    With an air draft, water under a bridge, overhead cable, pipeline or conveyor whose
    vertical clearance is below ``air_draft + air_margin`` (or is not charted) is not
    navigable; an opening bridge counts with its closed clearance, or with its open one
    (VERCOP) with ``bridge_openings``. Vertical clearances are heights above the chart's
    vertical datum for heights (on US charts, mean high water), not above the water at the
    time of passage. Invalid polygons are repaired; a GEOS failure on a chart's geometry is a
    GeometryError naming the cells.
    """
    names = "+".join(c.name for c in cells)
    try:
        return _chart_water(cells, rules)
    except GEOSException as exc:  # a geometry the repairs did not mend
        raise GeometryError(f"{names}: the chart's geometry cannot be combined ({exc})") \
            from None


def _chart_water(cells: Sequence[CellLayers], rules: ChartRules) -> Waterway:
    repairs = _Repairs()
    loc = _Frame(cells)
    build = _Assembly(rules, loc, repairs)
    for cell in sorted(cells, key=lambda c: -c.band):
        build.add_cell(cell)
    waters = build.waters
    merged = polygonal_part(shapely.union_all(waters)) if waters else None
    if merged is not None and len(waters) > 1:
        merged = _close_seams(merged, build.higher[:-1])
    if merged is None or merged.is_empty:
        raise NoWaterError(_no_water(rules, build))
    merged = merged if merged.is_valid else polygonal_part(shapely.make_valid(merged))
    name = "+".join(c.name for c in cells)
    depth_polys = repairs.polygons(loc([g for c in cells for g in c.depth_areas]))
    depth_vals = np.concatenate([c.depth_min for c in cells])
    depth_bands = np.concatenate([np.full(len(c.depth_min), float(c.band)) for c in cells])
    if rules.assume_depth is not None and build.undepthed:
        depth_polys += build.undepthed
        depth_vals = np.r_[depth_vals, np.full(len(build.undepthed), rules.assume_depth)]
        depth_bands = np.r_[depth_bands, np.full(len(build.undepthed), -1.0)]
    explainer = ChartExplainer(depth_polys, depth_vals, depth_bands, build.higher, rules,
                               build.overheads, build.barriers, build.undepthed,
                               build.cut, repairs.count, build.deep)
    axes = shapely.union_all(build.axes) if build.axes else None
    return Waterway(merged, loc.crs, WGS84, name, explain=explainer,
                    overheads=tuple(o for o in build.overheads
                                    if o.geometry.intersects(merged) or o.blocks),
                    fairways=(polygonal_part(shapely.union_all(build.fairway_parts))
                              if build.fairway_parts else None),
                    traffic=tuple(a for a in build.traffic if a.geometry.intersects(merged)),
                    locks=tuple(lk for lk in build.locks if lk.geometry.intersects(merged)),
                    axes=axes)


def _no_water(rules: ChartRules, build: _Assembly) -> str:
    """Why no water is left for the ship, in one line."""
    need = f"draft {rules.draft:g} m + UKC {rules.ukc:g} m"
    tide = f" with a {rules.tide:g} m tide" if rules.tide else ""
    if build.deep_before_cuts:
        return (f"no water is left: the water deep enough for {need}{tide} is all within "
                f"--hazard-buffer {rules.hazard_buffer:g} m of a hazard, --structure-buffer "
                f"{rules.structure_buffer:g} m of land or a structure, or --buoy-buffer "
                f"{rules.buoy_buffer:g} m of a buoy")
    if build.undepthed and rules.assume_depth is None:
        return (f"no water is deep enough for {need}{tide}: the chart's canals and rivers "
                "have no charted depth (--assume-depth M takes them as M deep)")
    return f"no water is deep enough for {need}{tide}"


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






