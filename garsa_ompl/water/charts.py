"""Nautical charts (S-57 ENC) and other GIS files as waterways (extra: ``pyogrio``).

An ENC gives draft-aware navigable water: the depth areas (DEPARE) and dredged areas (DRGARE)
whose minimum depth DRVAL1 is at least ``draft + ukc``, minus land (LNDARE), shoreline
constructions, pontoons and hulks (SLCONS, PONTON, HULKES; lines and points buffered by
``structure_buffer``) and minus the hazards (OBSTRN, WRECKS, UWTROC) whose sounding VALSOU is
shallower than ``draft + ukc`` or unknown, buffered by ``hazard_buffer``. GDAL's S-57 driver
applies the update files (.001, .002, ...) beside each base cell; their sequence is checked
first. Several cells merge into one waterway; where cells overlap, the cell of the larger
intended usage (harbour over approach) is used within its coverage (M_COVR). Traffic
separation scheme lane parts (TSSLPT, with ORIENT) and separation zones (TSEZNE) become the
waterway's traffic rules (:mod:`garsa_ompl.water.traffic`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from ..errors import GeometryError, MapError, ParameterError
from .traffic import LANE, ZONE, TrafficArea, bearing_direction, zone_direction
from .waterway import WGS84, Waterway, local_frame, polygonal_part

DEFAULT_UKC_M = 1.0
DEFAULT_HAZARD_BUFFER_M = 20.0
DEFAULT_STRUCTURE_BUFFER_M = 3.0

_DEPTH_LAYERS = ("DEPARE", "DRGARE")
_LAND_LAYERS = ("LNDARE",)
_STRUCTURE_LAYERS = ("SLCONS", "PONTON", "HULKES")
_HAZARD_LAYERS = ("OBSTRN", "WRECKS", "UWTROC")
#: Overhead structures a ship passes under (S-57 object classes).
_OVERHEAD_LAYERS = ("BRIDGE", "CBLOHD", "PIPOHD", "CONVYR")
#: CATBRG values of opening bridges: opening, swing, lifting, bascule, draw, transporter.
_OPENING_BRIDGES = {2, 3, 4, 5, 7, 8}
DEFAULT_AIR_MARGIN_M = 1.0
#: Fairways (areas) and recommended tracks and navigation lines (lines), S-57 classes.
_FAIRWAY_LAYERS = ("FAIRWY",)
_TRACK_LAYERS = ("RECTRC", "NAVLNE")
#: Half-width (m) of the band along a recommended track or navigation line that counts as
#: "along" it.
TRACK_BAND_M = 50.0
#: Width (m) of the cut an overhead line (a cable, a bridge drawn as a line) makes in the water.
OVERHEAD_LINE_CUT_M = 2.0


@dataclass(frozen=True)
class Overhead:
    """A charted overhead structure (local m): its vertical clearance (m above the chart's
    vertical datum for heights; NaN where not charted) as it applies to this passage (an
    opening bridge's closed clearance VERCCL, its open one VERCOP with bridge openings, a
    cable's safe clearance VERCSA where charted, else VERCLR), and whether it stops the ship."""

    geometry: Any
    kind: str
    name: str | None
    clearance: float
    blocks: bool
    opening: bool
    #: an opening bridge's clearance when open (VERCOP, m; NaN where not charted)
    open_clearance: float = math.nan

    def describe(self, air_draft: float, margin: float) -> str:
        """"'Hylebos Bridge East 11th Street' (bridge): 6.4 m clear, air draft 10 m + 1 m"."""
        label = f"'{self.name}' ({self.kind})" if self.name else f"a {self.kind}"
        clear = (f"{self.clearance:g} m clear" if math.isfinite(self.clearance)
                 else "vertical clearance not charted")
        text = f"{label}: {clear}, air draft {air_draft:g} m + {margin:g} m"
        if self.opening and self.open_clearance > self.clearance:
            text += (f" (it opens to {self.open_clearance:g} m: --bridge-openings)"
                     if self.open_clearance >= air_draft + margin else "")
        return text


def _layer_columns(path: Path, layer: str) -> tuple[np.ndarray, Any] | None:
    """A layer's geometries (shapely, lon/lat) and ``col(name)``, a column as a list (None
    where the layer has no such attribute); None when the cell has no such layer."""
    try:
        meta, _, wkb, fields = _pyogrio().raw.read(path, layer=layer)
    except Exception:  # layer absent from this cell
        return None
    names = list(meta["fields"])

    def col(c: str) -> list[Any]:
        return list(fields[names.index(c)]) if c in names else [None] * len(wkb)

    return shapely.from_wkb(wkb), col


def _read_overheads(path: Path) -> list[dict[str, Any]]:
    """Every overhead structure of a cell (lon/lat) with its name, clearances and category."""
    out = []
    for layer in _OVERHEAD_LAYERS:
        found = _layer_columns(path, layer)
        if found is None:
            continue
        geoms, col = found

        def num(v: Any) -> float:
            try:
                return float(v) if v is not None else math.nan
            except (TypeError, ValueError):
                return math.nan

        cats = col("CATBRG")
        for k, g in enumerate(geoms):
            if g is None or g.is_empty:
                continue
            cat = cats[k]
            cat_set = {int(c) for c in (cat if isinstance(cat, (list, tuple, np.ndarray))
                                        else [cat]) if c is not None and str(c).isdigit()}
            out.append({"geometry": g, "layer": layer, "name": col("OBJNAM")[k],
                        "VERCLR": num(col("VERCLR")[k]), "VERCCL": num(col("VERCCL")[k]),
                        "VERCOP": num(col("VERCOP")[k]), "VERCSA": num(col("VERCSA")[k]),
                        "opening": bool(cat_set & _OPENING_BRIDGES)})
    return out


def _read_traffic(path: Path) -> list[dict[str, Any]]:
    """A cell's traffic separation scheme lane parts (TSSLPT, with ORIENT) and separation
    zones (TSEZNE), lon/lat, with their names (OBJNAM, else INFORM)."""
    out = []
    for layer, kind in (("TSSLPT", LANE), ("TSEZNE", ZONE)):
        found = _layer_columns(path, layer)
        if found is None:
            continue
        geoms, col = found
        orient, objnam, inform = col("ORIENT"), col("OBJNAM"), col("INFORM")
        for k, g in enumerate(geoms):
            if g is None or g.is_empty or g.geom_type not in ("Polygon", "MultiPolygon"):
                continue
            o = orient[k]
            if kind == LANE and (o is None or not math.isfinite(float(o))):
                continue  # a lane part without a charted direction sets no rule
            out.append({"geometry": g, "kind": kind, "orient": None if kind == ZONE else
                        float(o), "name": objnam[k] or inform[k] or None})
    return out


def _overhead_clearance(o: dict[str, Any], bridge_openings: bool) -> float:
    if o["opening"]:
        if bridge_openings and math.isfinite(o["VERCOP"]):
            return float(o["VERCOP"])
        return float(o["VERCCL"] if math.isfinite(o["VERCCL"]) else o["VERCLR"])
    if math.isfinite(o["VERCSA"]):
        return float(o["VERCSA"])
    return float(o["VERCLR"])


def _pyogrio() -> Any:
    try:
        import pyogrio
    except ImportError:  # pragma: no cover - depends on the installed extras
        raise MapError("reading charts and GIS files needs the 'charts' extra (pyogrio)") from None
    return pyogrio


def is_s57(path: str | Path) -> bool:
    """True when the file's content is an ISO 8211 S-57 exchange file (by content, not name)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(4096)
    except OSError:
        return False
    return len(head) >= 24 and head[5:7] == b"3L" and b"DSID" in head


@dataclass(frozen=True)
class EncCell:
    """One base cell with the update files that GDAL will apply to it."""

    path: Path
    updates: tuple[Path, ...]


def find_cells(paths: Sequence[str | Path]) -> list[EncCell]:
    """Base cells named by ``paths`` (cell files, update files or folders), updates checked."""
    bases: set[Path] = set()
    for raw in paths:
        p = Path(raw)
        if not p.exists():
            raise MapError(f"{p}: no such file or folder")
        if p.is_dir():
            bases.update(f for f in p.rglob("*.000") if f.is_file() and is_s57(f))
            continue
        if not is_s57(p):
            raise MapError(f"{p}: not an S-57 file")
        base = p
        if re.fullmatch(r"\.\d{3}", p.suffix) and p.suffix != ".000":
            base = p.with_suffix(".000")
            if not base.is_file():
                raise MapError(f"{p}: update file without its base cell {base.name}")
        bases.add(base)
    if not bases:
        raise MapError("no S-57 cell found in " + ", ".join(str(p) for p in paths))
    cells = []
    for base in sorted(bases):
        ups = sorted(q for q in base.parent.glob(base.stem + ".*")
                     if re.fullmatch(r"\.\d{3}", q.suffix) and q.suffix != ".000")
        numbers = [int(q.suffix[1:]) for q in ups]
        if numbers != list(range(1, len(numbers) + 1)):
            missing = sorted(set(range(1, max(numbers) + 1)) - set(numbers))
            raise MapError(f"{base.name}: update files out of sequence (missing "
                           + ", ".join(f".{n:03d}" for n in missing) + ")")
        for q in ups:
            if not is_s57(q):
                raise MapError(f"{q}: update file is not an S-57 file")
        cells.append(EncCell(base, tuple(ups)))
    return cells


def _read_layer(path: Path, layer: str, columns: list[str]) -> tuple[np.ndarray, dict[str,
                                                                                      Any]]:
    """Geometries (shapely, lon/lat) and requested columns of one layer; empty if absent."""
    pyogrio = _pyogrio()
    try:
        meta, _, wkb, fields = pyogrio.raw.read(path, layer=layer)
    except Exception:  # layer absent from this cell
        return np.empty(0, dtype=object), {c: np.empty(0) for c in columns}
    names = list(meta["fields"])
    geoms = shapely.from_wkb(wkb)
    out = {}
    for c in columns:
        if c in names:
            col = fields[names.index(c)]
            out[c] = np.asarray([np.nan if v is None else v for v in col], dtype=float) if (
                col.dtype == object) else np.asarray(col, dtype=float)
        else:
            out[c] = np.full(len(geoms), np.nan)
    return geoms, out


def _dsid(path: Path) -> dict[str, Any]:
    pyogrio = _pyogrio()
    try:
        meta, _, _, fields = pyogrio.raw.read(path, layer="DSID")
    except Exception as exc:
        raise MapError(f"{path}: cannot read the S-57 cell ({exc})") from None
    return {k: (v[0] if len(v) else None) for k, v in zip(meta["fields"], fields, strict=True)}


def _is_polygonal(geoms: np.ndarray) -> np.ndarray:
    return np.array([g is not None and g.geom_type in ("Polygon", "MultiPolygon")
                     for g in geoms], dtype=bool)


def read_enc(
    paths: str | Path | Sequence[str | Path],
    draft: float,
    ukc: float = DEFAULT_UKC_M,
    hazard_buffer: float = DEFAULT_HAZARD_BUFFER_M,
    structure_buffer: float = DEFAULT_STRUCTURE_BUFFER_M,
    air_draft: float | None = None,
    air_margin: float = DEFAULT_AIR_MARGIN_M,
    bridge_openings: bool = False,
    tide: float = 0.0,
) -> Waterway:
    """Navigable water for a ship of ``draft`` (m) with under-keel clearance ``ukc`` (m).

    With ``air_draft`` (m, above the waterline), water under a bridge, overhead cable,
    pipeline or conveyor whose vertical clearance is below ``air_draft + air_margin`` (or is
    not charted) is not navigable; an opening bridge counts with its closed clearance, or with
    its open one (VERCOP) when ``bridge_openings``. Vertical clearances are heights above the
    chart's vertical datum for heights (on US charts, mean high water), not above the water
    at the time of passage. ``tide`` (m, the height of tide at passage) is added to every
    charted depth.
    """
    for name, val, positive in (("draft", draft, True), ("ukc", ukc, False),
                                ("hazard_buffer", hazard_buffer, False),
                                ("structure_buffer", structure_buffer, False)):
        if not math.isfinite(val) or val < 0 or (positive and val == 0):
            raise ParameterError(f"{name} must be {'> 0' if positive else '>= 0'} m, got {val}")
    if air_draft is not None and not (math.isfinite(air_draft) and air_draft > 0):
        raise ParameterError(f"air draft must be > 0 m, got {air_draft}")
    if not (math.isfinite(air_margin) and air_margin >= 0):
        raise ParameterError(f"air margin must be >= 0 m, got {air_margin}")
    if not math.isfinite(tide):
        raise ParameterError(f"tide must be a finite height in m, got {tide}")
    cells = find_cells(path_list(paths))
    need = draft + ukc - tide
    raw = []
    for cell in cells:
        dsid = _dsid(cell.path)
        updn = int(dsid.get("DSID_UPDN") or 0)
        if updn != len(cell.updates) and cell.updates:
            raise MapError(f"{cell.path.name}: updates applied up to {updn} of "
                           f"{len(cell.updates)}: update files out of sequence")
        band = int(dsid.get("DSID_INTU") or 0)
        depth_geoms, depth_ok, depth_val = [], [], []
        for layer in _DEPTH_LAYERS:
            g, f = _read_layer(cell.path, layer, ["DRVAL1"])
            polys = _is_polygonal(g)
            depth_geoms.extend(g[polys])
            depth_ok.extend((f["DRVAL1"][polys] >= need).tolist())
            depth_val.extend(f["DRVAL1"][polys].tolist())
        if not depth_geoms:
            raise MapError(f"{cell.path.name}: the cell has no depth areas (DEPARE/DRGARE)")
        areas: list[Any] = []  # land as charted
        lines: list[Any] = []  # structures, land lines/points: buffered by structure_buffer
        for layer in _LAND_LAYERS + _STRUCTURE_LAYERS:
            g, _ = _read_layer(cell.path, layer, [])
            g = g[np.array([x is not None and not x.is_empty for x in g], dtype=bool)]
            area = _is_polygonal(g) & (layer in _LAND_LAYERS)
            areas.extend(g[area])
            lines.extend(g[~area])
        hazards: list[Any] = []
        for layer in _HAZARD_LAYERS:
            g, f = _read_layer(cell.path, layer, ["VALSOU"])
            shallow = ~(f["VALSOU"] >= need)  # unknown (NaN) counts as a hazard
            hazards.extend(x for x in g[shallow] if x is not None and not x.is_empty)
        cov_g, cov_f = _read_layer(cell.path, "M_COVR", ["CATCOV"])
        coverage = [g for g, c in zip(cov_g, cov_f["CATCOV"], strict=True)
                    if g is not None and c == 1]
        lanes = [g for layer in _FAIRWAY_LAYERS
                 for g in _read_layer(cell.path, layer, [])[0] if g is not None]
        lanes += [g for layer in _TRACK_LAYERS
                  for g in _read_layer(cell.path, layer, [])[0] if g is not None]
        raw.append((cell, band, depth_geoms, depth_ok, (areas, lines), hazards, coverage,
                    depth_val, _read_overheads(cell.path), lanes, _read_traffic(cell.path)))

    # One local UTM frame for all cells.
    all_depth = shapely.union_all([g for r in raw for g in r[2]])
    local_crs, to_local = local_frame(WGS84, all_depth)
    assert to_local is not None

    def loc(geoms: list[Any]) -> list[Any]:
        if not geoms:
            return []
        arr = np.asarray(geoms, dtype=object)
        return list(shapely.transform(arr, lambda xy: np.column_stack(
            to_local.transform(xy[:, 0], xy[:, 1]))))

    waters = []
    higher: list[Any] = []
    deep_before_buffers = False
    overheads: list[Overhead] = []
    fairway_parts: list[Any] = []
    traffic: list[TrafficArea] = []
    for (_cell, _band, depth_geoms, depth_ok, blocked, hazards, coverage, _, over, lanes,
         tss) in sorted(raw, key=lambda r: -r[1]):
        for a, g in zip(tss, loc([a["geometry"] for a in tss]), strict=True):
            if higher and shapely.union_all(higher).contains(g):
                continue  # a larger-scale cell charts this place
            c = g.centroid
            direction = (zone_direction(g) if a["kind"] == ZONE else
                         bearing_direction(local_crs, c.x, c.y, a["orient"]))
            traffic.append(TrafficArea(g, a["kind"], direction, a["name"], a["orient"]))
        for g in loc(lanes):
            fairway_parts.append(g if g.geom_type in ("Polygon", "MultiPolygon")
                                 else g.buffer(TRACK_BAND_M, quad_segs=4))
        ok = [g for g, k in zip(loc(depth_geoms), depth_ok, strict=True) if k]
        cov = shapely.union_all(loc(coverage)) if coverage else shapely.union_all(
            loc(depth_geoms))
        if not ok:
            higher.append(cov)
            continue
        water = shapely.union_all(ok)
        deep_before_buffers = deep_before_buffers or not water.intersection(cov).is_empty
        land, lines = blocked
        stop = loc(land)
        if structure_buffer > 0:
            stop.extend(shapely.buffer(np.asarray(loc(lines), dtype=object), structure_buffer,
                                       quad_segs=4))
        stop.extend(shapely.buffer(np.asarray(loc(hazards), dtype=object), hazard_buffer,
                                   quad_segs=4) if hazard_buffer > 0 else loc(hazards))
        for o, g in zip(over, loc([o["geometry"] for o in over]), strict=True):
            if higher and shapely.union_all(higher).contains(g):
                continue  # a larger-scale cell charts this place
            clearance = _overhead_clearance(o, bridge_openings)
            blocks = air_draft is not None and not clearance >= air_draft + air_margin
            if g.geom_type not in ("Polygon", "MultiPolygon"):
                g = g.buffer(OVERHEAD_LINE_CUT_M / 2.0, quad_segs=2)
            kind = {"BRIDGE": "bridge", "CBLOHD": "overhead cable", "PIPOHD": "overhead pipeline",
                    "CONVYR": "conveyor"}[o["layer"]]
            overheads.append(Overhead(g, kind, o["name"], clearance, blocks, o["opening"],
                                      o["VERCOP"]))
            if blocks:
                stop.append(g)
        if stop:
            water = water.difference(shapely.union_all(stop))
        water = water.intersection(cov)
        if higher:
            water = water.difference(shapely.union_all(higher))
        waters.append(water)
        higher.append(cov)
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
    name = "+".join(c.path.name for c in cells)
    depth_polys = loc([g for r in raw for g in r[2]])
    depth_vals = np.array([d for r in raw for d in r[7]], dtype=float)
    depth_bands = np.array([r[1] for r in raw for _ in r[2]], dtype=float)
    air = None if air_draft is None else (air_draft, air_margin)
    return Waterway(merged, local_crs, WGS84, name,
                    explain=_Explainer(depth_polys, depth_vals, depth_bands, higher, draft,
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


class _Explainer:
    """Why a local point is not navigable on the chart: depth, hazard/structure, or land."""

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


def path_list(paths: str | Path | Sequence[str | Path]) -> list[Path]:
    """One map path or a list of them, as a list of Paths (MapError for anything else)."""
    if isinstance(paths, (str, Path)):
        return [Path(paths)]
    if not isinstance(paths, (list, tuple)) or not all(isinstance(p, (str, Path))
                                                       for p in paths):
        raise MapError(f"maps must be a file name or a list of them, got {paths!r}")
    return [Path(p) for p in paths]
