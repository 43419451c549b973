"""S-57 ENC files (extra: ``pyogrio``): which files are cells, their update files, and the
layers the chart rules read, handed to :func:`garsa_ompl.water.charts.chart_water`.

GDAL's S-57 driver applies the update files (.001, .002, ...) beside each base cell; their
sequence is checked first. A file is recognised by content (ISO 8211 leader with a DSID
record), not by its name.
"""

from __future__ import annotations

import functools
import math
import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from ..errors import MapError, ParameterError
from ..water import charts
from ..water.charts import (
    CellLayers,
    ChartedLock,
    ChartedObstacle,
    ChartedOverhead,
    ChartedTraffic,
    ChartRules,
    chart_water,
)
from ..water.traffic import LANE, ZONE
from ..water.waterway import Waterway


def pyogrio_module() -> Any:
    """The ``pyogrio`` module, or a MapError naming the extra that brings it."""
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


def iso8211_fault(path: str | Path) -> str | None:
    """What is wrong with an ISO 8211 file's record structure, or None: each record begins
    with a 24-byte leader whose first five digits are the record's length, and the records
    must fill the file exactly (a file cut short in a download ends inside its last record)."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        return f"cannot be read ({exc.strerror})"
    pos, n = 0, 0
    while pos < len(data):
        head = data[pos:pos + 5]
        if len(head) < 5 or not head.isdigit():
            return (f"record {n + 1} at byte {pos} has no valid leader: the file is damaged "
                    "or cut short")
        length = int(head)
        if length < 24:
            return f"record {n + 1} at byte {pos} declares {length} bytes: the file is damaged"
        if pos + length > len(data):
            return (f"truncated: record {n + 1} needs {length} bytes from byte {pos}, the file "
                    f"ends {pos + length - len(data)} bytes short")
        pos += length
        n += 1
    return None


@dataclass(frozen=True)
class EncCell:
    """One base cell with the update files that GDAL will apply to it."""

    path: Path
    updates: tuple[Path, ...]


def path_list(paths: str | Path | Sequence[str | Path]) -> list[Path]:
    """One map path or a list of them, as a list of Paths (MapError for anything else)."""
    if isinstance(paths, (str, Path)):
        return [Path(paths)]
    if not isinstance(paths, (list, tuple)) or not all(isinstance(p, (str, Path))
                                                       for p in paths):
        raise MapError(f"maps must be a file name or a list of them, got {paths!r}")
    return [Path(p) for p in paths]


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
            fault = iso8211_fault(q)
            if fault is not None:
                raise MapError(f"{q}: update file {fault}")
        cells.append(EncCell(base, tuple(ups)))
    return cells


@dataclass(frozen=True)
class Layer:
    """One layer of a cell: geometries (shapely, lon/lat; None where a feature has none) and
    its attribute columns by name (looked up in either case: Inland ENC spells some of
    S-57's attributes in lower case)."""

    geometries: np.ndarray
    columns: dict[str, np.ndarray]

    def __len__(self) -> int:
        return len(self.geometries)

    def column(self, name: str) -> np.ndarray:
        """An attribute as an object array (None where the layer has no such attribute)."""
        col = self.columns.get(name)
        if col is None:
            col = self.columns.get(name.lower(), self.columns.get(name.upper()))
        return col if col is not None else np.full(len(self), None, dtype=object)

    def numbers(self, name: str) -> np.ndarray:
        """An attribute as floats (NaN where absent or not a number)."""
        return np.array([_number(v) for v in self.column(name)], dtype=float)

    def present(self) -> np.ndarray:
        """Mask of the features that have a non-empty geometry."""
        return np.array([g is not None and not g.is_empty for g in self.geometries], bool)


def _number(value: Any) -> float:
    try:
        out = float(value) if value is not None else math.nan
    except (TypeError, ValueError, OverflowError):
        return math.nan
    return out


def _layer_index(path: Path) -> dict[str, int]:
    """The cell's layers by their exact name (GDAL looks names up regardless of case, and
    Inland ENC has ``bridge`` beside S-57's ``BRIDGE``: layers are read by index)."""
    try:
        stat = path.stat()
    except OSError as exc:
        raise MapError(f"{path}: cannot read the S-57 cell ({exc.strerror})") from None
    return _listed(path, stat.st_mtime_ns, stat.st_size)


@functools.lru_cache(maxsize=64)
def _listed(path: Path, mtime_ns: int, size: int) -> dict[str, int]:
    try:
        listed = pyogrio_module().list_layers(path)
    except MapError:
        raise
    except Exception as exc:
        raise MapError(f"{path}: cannot read the S-57 cell ({exc})") from None
    return {str(row[0]): k for k, row in enumerate(listed)}


def read_layer(path: Path, name: str) -> Layer:
    """One layer of a cell, by its exact name (empty when the cell has no such layer)."""
    index = _layer_index(Path(path)).get(name)
    if index is None:
        return Layer(np.empty(0, dtype=object), {})
    with warnings.catch_warnings():  # GDAL's notes on attributes outside its schema
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            meta, _, wkb, fields = pyogrio_module().raw.read(path, layer=index)
        except MapError:
            raise
        except Exception as exc:
            raise MapError(f"{Path(path).name}: cannot read layer {name} ({exc})") from None
    columns = {str(c): np.asarray(f, dtype=object) for c, f in zip(meta["fields"], fields,
                                                                   strict=True)}
    return Layer(shapely.from_wkb(wkb), columns)


def read_class(path: Path, name: str) -> Layer:
    """An S-57 object class of a cell, with the Inland ENC class of the same meaning and a
    lower-case name (``bridge`` beside ``BRIDGE``, ``lokbsn`` beside ``LOKBSN``) appended."""
    layer = read_layer(path, name)
    inland = read_layer(path, name.lower()) if name.lower() != name else None
    if inland is None or len(inland) == 0:
        return layer
    if len(layer) == 0:
        return inland
    names = {k.upper() for k in layer.columns} | {k.upper() for k in inland.columns}
    columns = {k: np.concatenate([layer.column(k), inland.column(k)]) for k in names}
    return Layer(np.concatenate([layer.geometries, inland.geometries]), columns)


def _dsid(path: Path) -> dict[str, Any]:
    try:
        meta, _, _, fields = pyogrio_module().raw.read(path, layer="DSID")
    except MapError:
        raise
    except Exception as exc:
        raise MapError(f"{path}: cannot read the S-57 cell ({exc})") from None
    return {k: (v[0] if len(v) else None) for k, v in zip(meta["fields"], fields, strict=True)}


def _polygonal(geoms: np.ndarray) -> np.ndarray:
    return np.array([g is not None and g.geom_type in ("Polygon", "MultiPolygon")
                     for g in geoms], dtype=bool)


def _category_set(value: Any) -> set[int]:
    """A category attribute (an integer, a list of them, or their text: "1", "1,7", 1.0)
    as a set of integers."""
    if isinstance(value, str):
        values: list[Any] = value.replace(";", ",").split(",")
    elif isinstance(value, (list, tuple, np.ndarray)):
        values = list(value)
    else:
        values = [value]
    out = set()
    for c in values:
        number = _number(c)
        if math.isfinite(number) and number == int(number):
            out.add(int(number))
    return out


def _overheads(path: Path) -> list[ChartedOverhead]:
    out = []
    for name in charts.OVERHEAD_LAYERS:
        layer = read_class(path, name)
        objnam, cats = layer.column("OBJNAM"), layer.column("CATBRG")
        clear = {c: layer.numbers(c) for c in ("VERCLR", "VERCCL", "VERCOP", "VERCSA")}
        for k in np.flatnonzero(layer.present()):
            out.append(ChartedOverhead(
                layer.geometries[k], name, objnam[k], clear["VERCLR"][k], clear["VERCCL"][k],
                clear["VERCOP"][k], clear["VERCSA"][k],
                bool(_category_set(cats[k]) & charts.OPENING_BRIDGES),
                bool(_category_set(cats[k]) & charts.CLEAR_WHEN_OPEN)))
    return out


def _read_together(path: Path, names: list[str],
                   columns: Mapping[str, tuple[str, ...]]) -> dict[str, Layer] | None:
    """Several layers of a cell in one query (one opening of the cell and its updates, where
    each layer read apart opens it again: ~30 ms a layer): each with OBJNAM and its
    ``columns``; None where the query fails (a layer without such an attribute)."""
    if not names:
        return {}
    extra = sorted({c for cs in columns.values() for c in cs})
    selects = []
    for name in names:
        own = columns.get(name, ())
        cols = ", ".join([f"'{name}' AS layer_name", "OBJNAM"]
                         + [(c if c in own else "NULL") + f" AS {c}" for c in extra])
        selects.append(f'SELECT {cols}, GEOMETRY FROM "{name}"')
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            meta, _, wkb, fields = pyogrio_module().raw.read(
                path, sql=" UNION ALL ".join(selects), sql_dialect="SQLITE")
    except Exception:
        return None
    table = {str(c): np.asarray(f, dtype=object) for c, f in zip(meta["fields"], fields,
                                                                 strict=True)}
    geoms = shapely.from_wkb(wkb)
    which = table.pop("layer_name")
    return {name: Layer(geoms[which == name], {c: v[which == name] for c, v in table.items()})
            for name in names}


def _obstacles(path: Path) -> list[ChartedObstacle]:
    """Every charted object a hull can strike (see ``charts.FIXED_OBSTACLES`` and
    ``charts.FLOATING_OBSTACLES``), points, lines and areas alike."""
    out = []
    present = _layer_index(Path(path))
    names = [n for n in (*charts.FIXED_OBSTACLES, *charts.FLOATING_OBSTACLES)
             if n in present or n.lower() in present]
    together = _read_together(path, [n for n in names if n in present and n.isupper()
                                     and n.lower() not in present], charts.CATEGORY_OF)
    for name in names:
        layer = (together or {}).get(name) or read_class(path, name)
        if len(layer) == 0:
            continue
        objnam = layer.column("OBJNAM")
        category = {attr: layer.column(attr) for attr in charts.CATEGORY_OF.get(name, ())}
        for k in np.flatnonzero(layer.present()):
            cats = {attr: _category_set(col[k]) for attr, col in category.items()}
            label, floating = charts.obstacle_kind(name, cats)
            out.append(ChartedObstacle(layer.geometries[k], name, label, floating,
                                       objnam[k] or None))
    return out


def _gates(path: Path) -> list[ChartedObstacle]:
    """Gates (GATCON): lock gates, flood barrage gates, caissons, sluices."""
    layer = read_class(path, "GATCON")
    objnam, catgat = layer.column("OBJNAM"), layer.column("CATGAT")
    return [ChartedObstacle(layer.geometries[k], "GATCON",
                            charts.gate_kind(_category_set(catgat[k])), False,
                            objnam[k] or None)
            for k in np.flatnonzero(layer.present())]


def _locks(path: Path) -> list[ChartedLock]:
    """Lock basins (LOKBSN, Inland ENC ``lokbsn``) with their charted length, width and
    depth (m; NaN where not charted)."""
    layer = read_class(path, "LOKBSN")
    objnam = layer.column("OBJNAM")
    length = np.fmin(layer.numbers("HORLEN"), layer.numbers("horcll"))
    width = np.fmin(np.fmin(layer.numbers("HORWID"), layer.numbers("horclw")),
                    layer.numbers("HORCLR"))
    depth = layer.numbers("DRVAL1")
    return [ChartedLock(layer.geometries[k], objnam[k] or None, float(length[k]),
                        float(width[k]), float(depth[k]))
            for k in np.flatnonzero(_polygonal(layer.geometries))]


def _traffic(path: Path) -> list[ChartedTraffic]:
    out = []
    for name, kind in (("TSSLPT", LANE), ("TSEZNE", ZONE)):
        layer = read_class(path, name)
        orient, objnam, inform = (layer.numbers("ORIENT"), layer.column("OBJNAM"),
                                  layer.column("INFORM"))
        for k in np.flatnonzero(_polygonal(layer.geometries)):
            if kind == LANE and not math.isfinite(orient[k]):
                continue  # a lane part without a charted direction sets no rule
            out.append(ChartedTraffic(layer.geometries[k], kind,
                                      None if kind == ZONE else float(orient[k]),
                                      objnam[k] or inform[k] or None))
    return out


def read_cell(cell: EncCell) -> CellLayers:
    """The layers of one cell (lon/lat) that the chart rules read, updates applied."""
    dsid = _dsid(cell.path)
    updn = int(dsid.get("DSID_UPDN") or 0)
    if updn != len(cell.updates) and cell.updates:
        raise MapError(f"{cell.path.name}: updates applied up to {updn} of "
                       f"{len(cell.updates)}: update files out of sequence")
    depth_geoms, depth_min = [], []
    for name in charts.DEPTH_LAYERS:
        layer = read_class(cell.path, name)
        polys = _polygonal(layer.geometries)
        depth_geoms.extend(layer.geometries[polys])
        depth_min.extend(layer.numbers("DRVAL1")[polys])
    if not depth_geoms:
        raise MapError(f"{cell.path.name}: the cell has no depth areas (DEPARE/DRGARE)")
    land: list[Any] = []  # land as charted
    structures: list[Any] = []  # structures, land lines and points
    for name in charts.LAND_LAYERS + charts.STRUCTURE_LAYERS:
        layer = read_class(cell.path, name)
        g = layer.geometries[layer.present()]
        area = _polygonal(g) & (name in charts.LAND_LAYERS)
        land.extend(g[area])
        structures.extend(g[~area])
    hazards: list[Any] = []
    hazard_depth: list[float] = []
    hazard_layer: list[str] = []
    for name in charts.HAZARD_LAYERS:
        layer = read_class(cell.path, name)
        keep = layer.present()
        hazards.extend(layer.geometries[keep])
        hazard_depth.extend(layer.numbers("VALSOU")[keep])
        hazard_layer.extend([name] * int(keep.sum()))
    cov = read_layer(cell.path, "M_COVR")
    catcov = cov.numbers("CATCOV")
    coverage = [g for g, c in zip(cov.geometries, catcov, strict=True)
                if g is not None and c == 1]
    fairways = [g for name in charts.FAIRWAY_LAYERS + charts.TRACK_LAYERS
                for g in read_class(cell.path, name).geometries if g is not None]
    return CellLayers(
        name=cell.path.name, band=int(dsid.get("DSID_INTU") or 0),
        depth_areas=np.asarray(depth_geoms, dtype=object),
        depth_min=np.asarray(depth_min, dtype=float),
        land=land, structures=structures,
        hazards=np.asarray(hazards, dtype=object),
        hazard_depth=np.asarray(hazard_depth, dtype=float),
        hazard_layer=np.asarray(hazard_layer, dtype=object),
        coverage=coverage, fairways=fairways,
        overheads=_overheads(cell.path), traffic=_traffic(cell.path),
        obstacles=_obstacles(cell.path), gates=_gates(cell.path), locks=_locks(cell.path),
        axes=[g for g in read_class(cell.path, "wtwaxs").geometries
              if g is not None and not g.is_empty],
        undepthed=[g for name in charts.UNDEPTHED_LAYERS
                   for g in read_class(cell.path, name).geometries
                   if g is not None and g.geom_type in ("Polygon", "MultiPolygon")])


def read_enc(paths: str | Path | Sequence[str | Path], draft: float,
             **rules: Any) -> Waterway:
    """Navigable water for a ship of ``draft`` (m) from S-57 cells, update files or folders;
    ``rules`` are the other fields of :class:`~garsa_ompl.water.charts.ChartRules` (``ukc``,
    ``hazard_buffer``, ``structure_buffer``, ``air_draft``, ``air_margin``,
    ``bridge_openings``, ``tide``), checked before any file is read."""
    try:
        chart = ChartRules(draft, **rules)
    except TypeError as exc:
        raise ParameterError(f"read_enc: {exc}") from None
    cells = find_cells(path_list(paths))
    return chart_water([read_cell(c) for c in cells], chart)
