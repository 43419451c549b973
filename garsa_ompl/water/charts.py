"""Chart rules: which charted water is navigable for one ship (S-57 object classes).

An ENC gives draft-aware navigable water: the depth areas (DEPARE) and dredged areas (DRGARE)
whose minimum depth DRVAL1 is at least ``draft + ukc`` (after the tide), minus land (LNDARE),
minus shoreline constructions, pontoons and hulks (SLCONS, PONTON, HULKES) and every other
fixed object in the water a hull can strike (:data:`FIXED_OBSTACLES`: mooring facilities,
piles, beacons, platforms, pylons, dams, ...) buffered by ``structure_buffer``, minus floating
aids (:data:`FLOATING_OBSTACLES`: buoys, light floats and vessels, mooring buoys) buffered by
``buoy_buffer``, and minus the hazards (OBSTRN, WRECKS, UWTROC) whose sounding VALSOU is
shallower than the need or unknown, buffered by ``hazard_buffer``. Gates (GATCON) and lock
basins (LOKBSN) are closed, unless the ship goes ``through_locks``. Several cells merge into one
waterway; where cells overlap, the cell of the larger intended usage (harbour over approach)
is used within its coverage (M_COVR). Traffic separation scheme lane parts (TSSLPT, with
ORIENT) and separation zones (TSEZNE) become the waterway's traffic rules
(:mod:`garsa_ompl.water.traffic`). Invalid polygons (self-intersecting, bow-ties) are repaired,
their polygonal parts kept. The cells' layers come from :mod:`garsa_ompl.io.s57` as
:class:`CellLayers` (lon/lat); this module knows no file format.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from shapely.errors import GEOSException

from ..errors import GeometryError, NoWaterError, ParameterError, article
from ..ship import DEFAULT_AIR_MARGIN_M, DEFAULT_UKC_M
from .structures import Barrier, Lock, Overhead
from .traffic import ZONE, TrafficArea, bearing_direction, zone_direction
from .waterway import WGS84, Waterway, local_frame, polygonal_part

DEFAULT_HAZARD_BUFFER_M = 20.0
DEFAULT_STRUCTURE_BUFFER_M = 3.0
#: Safety radius (m) round a floating aid: a buoy swings round its sinker with the tide.
DEFAULT_BUOY_BUFFER_M = 5.0

#: S-57 object classes the rules read (see :class:`CellLayers`). Inland ENC classes of the
#: same meaning and a lower-case name (``bridge``, ``lokbsn``) are read with them.
DEPTH_LAYERS = ("DEPARE", "DRGARE")
LAND_LAYERS = ("LNDARE",)
STRUCTURE_LAYERS = ("SLCONS", "PONTON", "HULKES")
HAZARD_LAYERS = ("OBSTRN", "WRECKS", "UWTROC")
HAZARD_KINDS = {"OBSTRN": "obstruction", "WRECKS": "wreck", "UWTROC": "underwater rock"}
#: Fixed objects a hull can strike (S-57 object catalogue: structures standing in or over the
#: water), cut out with ``structure_buffer``, and what each is called.
FIXED_OBSTACLES = {
    "MORFAC": "mooring facility", "PILPNT": "pile", "BCNLAT": "lateral beacon",
    "BCNCAR": "cardinal beacon", "BCNISD": "isolated danger beacon",
    "BCNSAW": "safe water beacon", "BCNSPP": "special purpose beacon",
    "DAYMAR": "daymark", "OFSPLF": "offshore platform", "PYLONS": "pylon or bridge pier",
    "FSHFAC": "fishing facility", "MARCUL": "marine farm", "DAMCON": "dam",
    "FLODOC": "floating dock", "CRANES": "crane", "LNDMRK": "landmark",
    "BUISGL": "building", "SILTNK": "silo or tank", "FORSTC": "fortified structure",
    "notmrk": "notice mark", "dismar": "distance mark",
}
#: Floating aids, cut out with ``buoy_buffer``.
FLOATING_OBSTACLES = {
    "BOYLAT": "lateral buoy", "BOYCAR": "cardinal buoy", "BOYISD": "isolated danger buoy",
    "BOYSAW": "safe water buoy", "BOYSPP": "special purpose buoy",
    "BOYINB": "installation buoy", "LITFLT": "light float", "LITVES": "light vessel",
}
#: Category attributes that name an obstacle more exactly.
CATEGORY_OF: dict[str, tuple[str, ...]] = {"MORFAC": ("CATMOR",), "DAMCON": ("CATDAM",),
                                           "PYLONS": ("CATPYL",)}
#: CATMOR: 1 dolphin, 2 deviation dolphin, 3 bollard, 4 tie-up wall, 5 post or pile,
#: 6 chain/wire/cable, 7 mooring buoy (floating).
MOORING_KINDS = {1: "mooring dolphin", 2: "deviation dolphin", 3: "bollard",
                 4: "tie-up wall", 5: "mooring post or pile", 6: "mooring chain or cable",
                 7: "mooring buoy"}
#: CATDAM: 1 weir, 2 dam, 3 flood barrage.
DAM_KINDS = {1: "weir", 2: "dam", 3: "flood barrage"}
#: CATGAT: 1 gate, 2 flood barrage gate, 3 caisson, 4 lock gate, 5 dyke gate, 6 sluice.
GATE_KINDS = {1: "gate", 2: "flood barrage gate", 3: "caisson", 4: "lock gate",
              5: "dyke gate", 6: "sluice"}
#: Canals and rivers charted as areas, which may have no depth areas of their own.
UNDEPTHED_LAYERS = ("CANALS", "RIVERS")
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
#: Half-width (m) of the cut a closed gate makes at least (a gate is charted as a line).
GATE_CUT_M = 2.0
#: A refusal names the barriers within this (m, or half the start-goal distance) of the
#: straight line between start and goal.
SEPARATION_REACH_M = 500.0
#: Gaps (m) between a freed barrier and the water that only rounding made.
JOIN_TOLERANCE_M = 0.01
#: Gates of one lock lie within this (m) of each other.
LOCK_GATES_APART_M = 400.0


def obstacle_kind(layer: str, categories: dict[str, set[int]]) -> tuple[str, bool]:
    """What a charted obstacle of class ``layer`` is called, by its category attributes, and
    whether it floats (a mooring buoy does, a dolphin does not)."""
    if layer == "MORFAC":
        cat = categories.get("CATMOR", set())
        kinds = [MOORING_KINDS[c] for c in sorted(cat) if c in MOORING_KINDS]
        return (kinds[0] if kinds else "mooring facility"), 7 in cat
    if layer == "DAMCON":
        cat = categories.get("CATDAM", set())
        kinds = [DAM_KINDS[c] for c in sorted(cat) if c in DAM_KINDS]
        return (kinds[0] if kinds else "dam"), False
    if layer in FLOATING_OBSTACLES:
        return FLOATING_OBSTACLES[layer], True
    return FIXED_OBSTACLES.get(layer, layer), False


def gate_kind(categories: set[int]) -> str:
    """What a gate (GATCON) of categories CATGAT is called."""
    kinds = [GATE_KINDS[c] for c in sorted(categories) if c in GATE_KINDS]
    return kinds[0] if kinds else "gate"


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
class ChartedObstacle:
    """An object a hull can strike, or a gate, as charted (lon/lat; a point, line or area):
    its object class, what it is called, whether it floats, and its name."""

    geometry: Any
    layer: str
    label: str
    floating: bool
    name: str | None


@dataclass(frozen=True)
class ChartedLock:
    """A lock basin as charted (lon/lat) with its name, length and width (HORLEN/HORWID or
    Inland ENC's horcll/horclw, m) and depth (DRVAL1, m), NaN where not charted."""

    geometry: Any
    name: str | None
    length: float
    width: float
    depth: float


@dataclass(frozen=True)
class CellLayers:
    """What the rules read of one chart cell (lon/lat): depth areas with DRVAL1, land areas,
    structures and land lines/points, hazards with VALSOU, the coverage (M_COVR CATCOV 1),
    fairways and tracks, overhead structures, traffic areas, obstacles, gates, lock basins,
    waterway axes (Inland ENC ``wtwaxs``) and canal and river areas. ``band`` is the intended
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
    obstacles: list[ChartedObstacle] = field(default_factory=list)
    gates: list[ChartedObstacle] = field(default_factory=list)
    locks: list[ChartedLock] = field(default_factory=list)
    axes: list[Any] = field(default_factory=list)
    undepthed: list[Any] = field(default_factory=list)
    #: the hazards' object classes (OBSTRN, WRECKS, UWTROC), one per hazard
    hazard_layer: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=object))


@dataclass(frozen=True)
class ChartRules:
    """What makes charted water navigable for one ship, validated on construction: its
    ``draft`` and under-keel clearance ``ukc`` (m), the safety radii round hazards, round fixed
    structures and land lines, and round floating aids (m), its ``air_draft`` (m above the
    waterline; None: overhead structures are not checked) with ``air_margin`` (m), whether
    opening bridges open (``bridge_openings``), the height of tide at passage (``tide``, m,
    added to every charted depth), whether the ship passes locks (``through_locks``; its
    ``beam`` and ``length``, m, are checked against a lock's charted width and length), and
    the depth (m) taken for canals and rivers charted without depth areas (``assume_depth``;
    None: they are not navigable)."""

    draft: float
    ukc: float = DEFAULT_UKC_M
    hazard_buffer: float = DEFAULT_HAZARD_BUFFER_M
    structure_buffer: float = DEFAULT_STRUCTURE_BUFFER_M
    air_draft: float | None = None
    air_margin: float = DEFAULT_AIR_MARGIN_M
    bridge_openings: bool = False
    tide: float = 0.0
    buoy_buffer: float = DEFAULT_BUOY_BUFFER_M
    through_locks: bool = False
    beam: float | None = None
    length: float | None = None
    assume_depth: float | None = None

    def __post_init__(self) -> None:
        for name, val, positive in (("draft", self.draft, True), ("ukc", self.ukc, False),
                                    ("hazard_buffer", self.hazard_buffer, False),
                                    ("structure_buffer", self.structure_buffer, False),
                                    ("buoy_buffer", self.buoy_buffer, False)):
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
        for name, given in (("beam", self.beam), ("length", self.length),
                            ("assume_depth", self.assume_depth)):
            if given is not None and not (math.isfinite(given) and given > 0):
                raise ParameterError(f"{name} must be > 0 m, got {given}")

    @property
    def need(self) -> float:
        """The charted depth (m) the ship needs: draft + UKC less the tide."""
        return self.draft + self.ukc - self.tide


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
        if undepthed is not None and rules.assume_depth is not None \
                and rules.assume_depth + rules.tide >= rules.draft + rules.ukc:
            ok.append(undepthed)
        lock_water = self._locks(cell, depth_local, need) if rules.through_locks else []
        if ok or lock_water:
            water = shapely.union_all(ok + lock_water)
            self.deep_before_cuts = (self.deep_before_cuts
                                     or not water.intersection(cov).is_empty)
            stop = self._stops(cell, water, need)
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

    def _stops(self, cell: CellLayers, water: Any, need: float) -> list[Any]:
        """Everything this cell cuts out of ``water``, each recorded as a barrier."""
        rules, loc = self.rules, self.loc
        stop: list[Any] = self.repairs.polygons(loc(cell.land))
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
            self.overheads.append(Overhead(g, OVERHEAD_KINDS[o.layer.upper()], o.name,
                                           clearance, blocks, o.opening, o.vercop))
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


class ChartExplainer:
    """Why a local point is not navigable on the chart (depth, a named obstacle, gate,
    hazard or structure, land), the charted depth at points, the areas refused and why, and
    what the rules cut: a :class:`~garsa_ompl.water.waterway.ChartExplanation`."""

    def __init__(self, polys: list[Any], depth: np.ndarray, band: np.ndarray,
                 coverage: list[Any], rules: ChartRules,
                 overheads: list[Overhead] | None = None,
                 barriers: list[Barrier] | None = None, undepthed: list[Any] | None = None,
                 cut: Counter[str] | None = None, repaired: int = 0,
                 deep: list[Any] | None = None) -> None:
        self._tree = shapely.STRtree(polys)
        self._depth, self._band = depth, band
        self._coverage = shapely.union_all(coverage) if coverage else None
        self.rules = rules
        self._draft, self._ukc, self._tide = rules.draft, rules.ukc, rules.tide
        self._blocking = [o for o in overheads or [] if o.blocks]
        self._air = None if rules.air_draft is None else (rules.air_draft, rules.air_margin)
        self.barriers = list(barriers or [])
        self._barrier_tree = shapely.STRtree([b.geometry for b in self.barriers])
        self._undepthed = shapely.union_all(undepthed) if undepthed else None
        self.cut = Counter(cut or {})
        self.repaired = repaired
        #: the water deep enough before the rules' cuts, with the lock basins (local m)
        self._deep = shapely.union_all(deep) if deep else None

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

    def summary(self) -> str:
        """What the rules cut and mended, in one line ("4 mooring dolphins, 9 lateral buoys
        cut; 2 polygons repaired"), or "" where nothing was."""
        parts = [f"{n} {_plural(k, n)}" for k, n in sorted(self.cut.items())]
        text = (", ".join(parts) + " cut") if parts else ""
        if self.repaired:
            text += ("; " if text else "") + (f"{self.repaired} invalid chart polygon"
                                             f"{'s' if self.repaired > 1 else ''} repaired")
        return text

    def refused_areas(self, water: Any, simplify_m: float = 2.0) -> list[tuple[Any, str]]:
        """The charted areas that are not navigable water for this ship, each with its reason
        (local m, simplified by ``simplify_m`` for display): water too shallow (per charted
        depth), charted land, obstacles, gates and hazards with their safety buffers."""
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
        if self._undepthed is not None and self.rules.assume_depth is None:
            area = self._undepthed.difference(water)
            if not area.is_empty:
                out.append((area, "canal or river without charted depth (--assume-depth M)"))
        for o in self._blocking:
            out.append((o.geometry, "under " + self.describe(o)))
        groups: dict[str, list[Barrier]] = {}
        for b in self.barriers:
            groups.setdefault(b.group, []).append(b)
        for group, members in sorted(groups.items()):
            area = shapely.union_all([b.geometry for b in members]).difference(water)
            if not area.is_empty:
                reason = members[0].reason if len(members) == 1 else (
                    f"{len(members)} {_plural(group, len(members))} and their safety buffers")
                out.append((area, reason))
        if self._coverage is not None and len(polys):
            area = self._coverage.difference(shapely.union_all(polys))
            if not area.is_empty:
                out.append((area, "charted land"))
        return [(shapely.simplify(a, simplify_m), why) for a, why in out if not a.is_empty]

    def separation(self, water: Any, start: tuple[float, float],
                   goal: tuple[float, float]) -> list[tuple[str, list[tuple[float, float]]]]:
        """What would join the water of ``start`` to the water of ``goal`` (local m): each
        kind of barrier (lock gates, low overhead structures, depth areas too shallow, a kind
        of obstacle, hazards' buffers) that joins them when taken away alone, or else the
        kinds that do it together, with their members nearest the straight line between them
        (up to three each: reason and where). Taken away, a barrier gives back only the
        water it took (not the land or shoal under its buffer)."""
        parts = list(getattr(water, "geoms", [water]))
        s_pt, g_pt = shapely.Point(start), shapely.Point(goal)
        home = next((p for p in parts if p.intersects(s_pt)), None)
        away = next((p for p in parts if p.intersects(g_pt)), None)
        if home is None or away is None:
            return []
        line = shapely.LineString([start, goal])
        near_home, near_away = home.buffer(1.0), away.buffer(1.0)
        reach = max(SEPARATION_REACH_M, 0.5 * line.length)

        def joins(freed: list[Any]) -> bool:
            joined = shapely.union_all([water, *freed])
            part = next((p for p in getattr(joined, "geoms", [joined]) if p.intersects(s_pt)),
                        None)
            return part is not None and bool(part.intersects(g_pt))

        def places(summary: str | None, members: list[tuple[Any, str]]
                   ) -> tuple[str, list[tuple[float, float]]]:
            # between the two waters where members touch both, else at either of them
            touching = ([m for m in members if near_home.intersects(m[0])
                         and near_away.intersects(m[0])]
                        or [m for m in members if (near_home.intersects(m[0])
                                                   or near_away.intersects(m[0]))
                            and m[0].distance(line) <= reach] or members)
            nearest = sorted(touching, key=lambda m: m[0].distance(line))[:3]
            whys = list(dict.fromkeys(why for _, why in nearest))
            return (summary or "; ".join(whys), [_place(g, line) for g, _ in nearest])

        kinds = []
        for summary, members, opens in self._barrier_kinds():
            freed = shapely.union_all([g for g, _ in members])
            if opens is not None:
                freed = freed.intersection(opens)
            # grown by a hair: its edges meet the water's only to rounding
            kinds.append((summary, members, freed.buffer(JOIN_TOLERANCE_M, quad_segs=1)))
        alone = [places(s, m) for s, m, freed in kinds
                 if freed.intersects(near_home) and joins([freed])]
        if alone or not kinds or not joins([f for _, _, f in kinds]):
            return alone
        # together: the kinds at either water, each named where it meets them
        together = [places(s, m) for s, m, freed in kinds
                    if freed.intersects(near_home) or freed.intersects(near_away)]
        return [(("together: " if k == 0 else "with ") + why, at)
                for k, (why, at) in enumerate(together)]

    def _barrier_kinds(self) -> list[tuple[str | None, list[tuple[Any, str]], Any]]:
        """The barriers by kind, in the order a user would change them (locks, overhead
        structures, depth, obstacles, hazards, structures): each kind's summary (None: its
        members' own reasons say it), its members as (geometry, reason), and the water it
        would give back where taken away (None: all of its area)."""
        kinds: dict[str, list[tuple[Any, str]]] = {}
        for b in self.barriers:
            kinds.setdefault(b.group, []).append((b.geometry, b.reason))
        deep = self._deep
        out: list[tuple[str | None, list[tuple[Any, str]], Any]] = []
        for group in ("lock gate", "lock basin", "gate", "flood barrage gate", "caisson",
                      "dyke gate", "sluice"):
            if group in kinds:
                out.append((None, kinds.pop(group), deep))
        if self._blocking:
            out.append((None, [(o.geometry, "under " + self.describe(o))
                               for o in self._blocking], deep))
        need = self._draft + self._ukc
        shallow = np.flatnonzero(~(self._depth + self._tide >= need))
        if len(shallow):
            depths = self._depth[shallow]
            known = depths[np.isfinite(depths)]
            span = (f"{known.min():g}-{known.max():g} m" if len(known) and known.min() < known.max()
                    else f"{known.min():g} m" if len(known) else "of no charted depth")
            polys = self._tree.geometries
            out.append((f"depth areas charted {span} deep (draft {self._draft:g} m + UKC "
                        f"{self._ukc:g} m need {need:g} m{self._tide_note()})",
                        [(polys[k], "shallow") for k in shallow], None))
        rest = sorted(kinds.items(), key=lambda kv: kv[0] in ("hazard", "structure"))
        out.extend((None, members, deep) for _, members in rest)
        return out

    def _tide_note(self) -> str:
        return f", with a {self._tide:g} m tide" if self._tide else ""

    def __call__(self, x: float, y: float) -> str | None:
        p = shapely.Point(x, y)
        for o in self._blocking:
            if o.geometry.intersects(p):
                return "under " + self.describe(o)
        hits = self._barrier_tree.query(p, predicate="intersects")
        if hits.size:
            # the smallest barrier there is the most specific (a pile inside a pier's buffer)
            best = min(hits, key=lambda k: self.barriers[k].geometry.area)
            return self.barriers[int(best)].reason
        hits = self._tree.query(p, predicate="intersects")
        if hits.size == 0:
            if self._undepthed is not None and self._undepthed.intersects(p):
                return ("in a canal or river whose depth is not charted (--assume-depth M "
                        "takes it as M deep)")
            if self._coverage is not None and self._coverage.intersects(p):
                return "on charted land"
            return None  # off the chart: the caller says so
        # the larger-scale cell's depth, as in the merged water
        hits = hits[self._band[hits] == self._band[hits].max()]
        vals = self._depth[hits]
        d = float(np.nanmin(vals)) + self._tide if np.isfinite(vals).any() else math.nan
        need = self._draft + self._ukc
        if not d >= need:
            where = (f"charted {d - self._tide:g} m deep" + (
                f" ({d:g} m with the tide)" if self._tide else "")
                if math.isfinite(d) else "of no charted depth")
            return (f"in water {where}, too shallow for draft {self._draft:g} m + "
                    f"UKC {self._ukc:g} m")
        return "too close to a charted hazard or structure (inside its safety buffer)"


def _place(geometry: Any, line: Any) -> tuple[float, float]:
    """Where a barrier meets the line between start and goal: the middle of its crossing,
    else its point nearest the line."""
    crossing = geometry.intersection(line)
    if not crossing.is_empty:
        c = crossing.centroid
        return (c.x, c.y)
    x, y = shapely.shortest_line(geometry, line).coords[0]
    return (x, y)


def _plural(word: str, n: int) -> str:
    if n == 1:
        return word
    if word.endswith(("s", "sh", "ch", "x")):
        return word + "es"
    if word.endswith("y") and not word.endswith(("ay", "ey", "oy")):
        return word[:-1] + "ies"
    return word + "s"
