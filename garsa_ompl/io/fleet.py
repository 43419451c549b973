"""The files of a fleet study: ship classes (CSV or JSON), places (GeoJSON points, or a chart's
named harbour facilities, berths and anchorages), and the access table it writes (CSV).

A fleet file has one row per ship class: ``name``, ``draft`` and ``beam`` (m), and optionally
``air_draft``, ``length``, ``ukc``, ``margin`` (m), ``block_coefficient`` and ``v_max``
(m/s): the :class:`~garsa_ompl.ship.ShipProfile` fields, their defaults those of ``assess``.
A bad row is refused naming its row and column; so is a column nobody knows (a typo would
otherwise be a default taken silently).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import shapely
from pyproj import CRS

from ..errors import MapError, ParameterError, shown
from ..ship import SHIP_RANGES, ShipClass, ShipProfile
from ..water.places import Place, charted_places
from .atomic import write_text
from .inputs import name as name_text
from .inputs import number, parse_json, read_text
from .readers import _geojson_crs, _geojson_features
from .s57 import find_cells, path_list, read_class, read_layer

#: The fleet file's columns: required, then optional (ShipProfile fields of the same name).
FLEET_REQUIRED = ("name", "draft", "beam")
FLEET_OPTIONAL = ("air_draft", "length", "ukc", "margin", "block_coefficient", "v_max")
#: Most ship classes and places a study takes (its table grows with classes x places^2).
MAX_CLASSES = 1_000
MAX_PLACES = 5_000
#: Chart object classes whose named features are places (--places chart).
PLACE_CLASSES = ("HRBFAC", "BERTHS", "ACHARE", "ACHBRT")
#: The access table's columns, in order.
ACCESS_COLUMNS = ("ship", "origin", "destination", "reachable", "spi", "min_dwc_m",
                  "mean_dwc_m", "length_m", "min_depth_m", "lowest_overhead_m", "limit",
                  "limit_lon", "limit_lat", "route_rank")


def read_fleet(path: str | Path, defaults: dict[str, Any] | None = None) -> list[ShipClass]:
    """The ship classes of a fleet file (``.csv`` with a header row, or ``.json``: a list of
    objects, or ``{"classes": [...]}``); a ParameterError names the row and column at fault.
    ``defaults`` (ShipProfile fields, e.g. ``ukc``, ``air_margin``) hold for every class
    whose row leaves them out."""
    p = Path(path)
    text = read_text(p, "fleet")
    rows: list[tuple[int, dict[str, Any]]]
    if p.suffix.lower() == ".json":
        doc = parse_json(text, p)
        items = doc.get("classes") if isinstance(doc, dict) else doc
        if not isinstance(items, list) or not all(isinstance(r, dict) for r in items):
            raise ParameterError(f"{p}: a fleet JSON is a list of objects (or "
                                 "{\"classes\": [...]}), one per ship class")
        rows = [(k + 1, r) for k, r in enumerate(items)]
        where = "entry"
    elif p.suffix.lower() == ".csv":
        rows = _csv_rows(p, text)
        where = "row"
    else:
        raise ParameterError(f"{p}: a fleet file ends in .csv or .json")
    if not rows:
        raise ParameterError(f"{p}: the fleet file lists no ship class")
    if len(rows) > MAX_CLASSES:
        raise ParameterError(f"{p}: {len(rows)} ship classes, more than the {MAX_CLASSES} a "
                             "study takes")
    out: list[ShipClass] = []
    seen: dict[str, int] = {}
    for line, row in rows:
        if None in row:  # a CSV row with more cells than the header
            raise ParameterError(f"{p}: {where} {line} has more values than the header has "
                                 "columns")
        unknown = [k for k in row if k not in FLEET_REQUIRED + FLEET_OPTIONAL]
        if unknown:
            raise ParameterError(f"{p}: {where} {line}: unknown column {shown(unknown[0])!r} "
                                 f"(columns: {', '.join(FLEET_REQUIRED + FLEET_OPTIONAL)})")
        values: dict[str, Any] = {}
        for col in FLEET_REQUIRED + FLEET_OPTIONAL:
            raw = row.get(col)
            if isinstance(raw, str):
                raw = raw.strip()
            if raw is None or raw == "":
                if col in FLEET_REQUIRED:
                    raise ParameterError(f"{p}: {where} {line}, column {col}: missing (every "
                                         f"class needs {', '.join(FLEET_REQUIRED)})")
                continue
            at = f"{p}: {where} {line}, column {col}"
            if col == "name":
                values[col] = name_text(raw, at)
                continue
            value = number(raw, at)
            rng = SHIP_RANGES[col]
            if not rng.holds(value):
                raise ParameterError(f"{at}: {value:g} is out of range: it must be "
                                     f"{rng.text()} (as on the command line)")
            values[col] = value
        name = values.pop("name")
        for key, value in (defaults or {}).items():
            if value is not None:
                values.setdefault(key, value)
        if name in seen:
            raise ParameterError(f"{p}: {where} {line}, column name: {shown(name)!r} is also "
                                 f"the name of {where} {seen[name]}")
        seen[name] = line
        try:
            ship = ShipProfile(**values)
        except ParameterError as exc:
            bad = next((c for c in values if f" {c} " in f" {exc} ".replace("ship ", " ")),
                       None)
            raise ParameterError(f"{p}: {where} {line}" + (f", column {bad}" if bad else "")
                                 + f": {exc}") from None
        out.append(ShipClass(name, ship))
    return out


def _csv_rows(p: Path, text: str) -> list[tuple[int, dict[str, Any]]]:
    """A fleet CSV's rows by line number (the header is line 1), read strictly: a column
    named twice, an unterminated quote, a row longer than the header are refused."""
    reader = csv.reader(io.StringIO(text), strict=True)
    table: list[list[str]] = []
    try:
        for cells in reader:
            table.append(cells)
    except csv.Error as exc:
        raise ParameterError(f"{p}: not valid CSV at line {reader.line_num} ({exc}: an "
                             "unterminated quote?)") from None
    if not table or not any(c.strip() for c in table[0]):
        raise ParameterError(f"{p}: empty fleet file (a header row "
                             f"{', '.join(FLEET_REQUIRED)} and one row per ship class)")
    header = [h.strip() for h in table[0]]
    twice = sorted({h for h in header if header.count(h) > 1})
    if twice:
        raise ParameterError(f"{p}: column {twice[0]!r} is named twice in the header (which "
                             "one holds the value?)")
    rows = []
    for k, cells in enumerate(table[1:]):
        if not any(c.strip() for c in cells):
            continue  # a blank line
        if len(cells) > len(header):
            raise ParameterError(f"{p}: row {k + 2} has more values than the header has "
                                 "columns")
        rows.append((k + 2, dict(zip(header, cells, strict=False))))
    return rows


def read_places(path: str | Path) -> list[Place]:
    """Named places from GeoJSON Point features (a unique ``name`` property each), in the
    file's CRS (RFC 7946 lon/lat, or a legacy ``crs`` member)."""
    p = Path(path)
    doc = parse_json(read_text(p, "places"), p)
    if not isinstance(doc, dict) or "type" not in doc:
        raise MapError(f"{p}: not a GeoJSON object")
    crs: CRS = _geojson_crs(doc, p)
    places: list[Place] = []
    seen: set[str] = set()
    for k, feat in enumerate(_geojson_features(doc)):
        geom = feat.get("geometry") or {}
        props = feat.get("properties") or {}
        name = props.get("name") if isinstance(props, dict) else None
        if geom.get("type") != "Point":
            raise ParameterError(f"{p}: feature {k + 1} is a {shown(geom.get('type'))}, not a "
                                 "Point (places are points)")
        if name is None:
            raise ParameterError(f"{p}: feature {k + 1} has no 'name' property")
        name = name_text(name, f"{p}: feature {k + 1}, property name")
        if name in seen:
            raise ParameterError(f"{p}: feature {k + 1}: the name {shown(name)!r} is used twice "
                                 "(place names are unique)")
        seen.add(name)
        c: Any = geom.get("coordinates")
        if not (isinstance(c, list) and len(c) >= 2):
            raise ParameterError(f"{p}: feature {k + 1} ({shown(name)}) has no x, y "
                                 "coordinates")
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in c[:2]):
            raise ParameterError(f"{p}: feature {k + 1} ({shown(name)}): coordinates must be "
                                 f"numbers, got {shown(c[:2])}")
        x, y = float(c[0]), float(c[1])
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ParameterError(f"{p}: feature {k + 1} ({shown(name)}): coordinates not finite")
        if crs.is_geographic and not (-180 <= x <= 180 and -90 <= y <= 90):
            raise ParameterError(f"{p}: feature {k + 1} ({shown(name)}): {x:g},{y:g} is not "
                                 "lon/lat (RFC 7946); add a 'crs' member naming the CRS")
        places.append(Place(name, (x, y), crs.to_string(), p.name))
    if len(places) < 2:
        raise ParameterError(f"{p}: a study needs at least two places, the file has "
                             f"{len(places)}")
    if len(places) > MAX_PLACES:
        raise ParameterError(f"{p}: {len(places)} places, more than the {MAX_PLACES} a study "
                             "takes")
    return places


def chart_places(paths: str | Path | Sequence[str | Path]) -> list[Place]:
    """The named (OBJNAM) harbour facilities, berths, anchorage areas and anchor berths of
    S-57 cells as places (lon/lat): an area's deepest charted part, a point's own position
    where it lies in water that does not dry, else the nearest such water (a berth on its
    quay, a yacht club on its shore); a name used twice gets its object class, then a
    number."""
    cells = find_cells(path_list(paths))
    found: list[tuple[str, str, Any]] = []
    depth: list[Any] = []
    depth_min: list[float] = []
    for cell in cells:
        for name in ("DEPARE", "DRGARE"):
            layer = read_class(cell.path, name)
            for g, d in zip(layer.geometries, layer.numbers("DRVAL1"), strict=True):
                if g is None or g.geom_type not in ("Polygon", "MultiPolygon"):
                    continue
                if not g.is_valid:  # charts hold bow-ties: keep the polygonal parts
                    g = shapely.union_all([q for q in shapely.get_parts(shapely.make_valid(g))
                                           if q.geom_type == "Polygon"])
                if not g.is_empty:
                    depth.append(g)
                    depth_min.append(float(d) if math.isfinite(d) else 0.0)
        for cls in PLACE_CLASSES:
            layer = read_class(cell.path, cls)
            for geom, objnam in zip(layer.geometries, layer.column("OBJNAM"), strict=True):
                if geom is None or geom.is_empty or not isinstance(objnam, str):
                    continue
                if objnam.strip():
                    found.append((objnam.strip(), cls, geom))
    places = charted_places(found, depth, depth_min)
    if len(places) < 2:
        raise ParameterError("--places chart: the cells name "
                             f"{len(places)} harbour facilities, berths or anchorages "
                             f"({', '.join(PLACE_CLASSES)}); a study needs two or more: give a "
                             "places file")
    return places


def chart_coverage(paths: str | Path | Sequence[str | Path]) -> Any:
    """The area (lon/lat polygon) the cells' data cover (M_COVR with CATCOV 1)."""
    parts = []
    for cell in find_cells(path_list(paths)):
        cov = read_layer(cell.path, "M_COVR")
        for g, c in zip(cov.geometries, cov.numbers("CATCOV"), strict=True):
            if g is not None and c == 1:
                parts.append(g)
    return shapely.union_all(parts) if parts else None


def access_csv(rows: Sequence[dict[str, Any]]) -> str:
    """The access table as CSV text: :data:`ACCESS_COLUMNS`, one row per class and pair."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(ACCESS_COLUMNS), extrasaction="ignore",
                            lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: csv_cell(row.get(k)) for k in ACCESS_COLUMNS})
    return buf.getvalue()


#: What a spreadsheet takes a cell for a formula by (OWASP, CSV injection).
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def csv_cell(value: Any) -> Any:
    """A CSV cell: numbers as they are; text that a spreadsheet would run as a formula
    (``=cmd|...``, ``+SUM(1)``, ``@SUM(...)``) gets a leading apostrophe, which shows the
    text as text (OWASP's rule for CSV injection)."""
    if value is None:
        return ""
    if isinstance(value, str) and value.startswith(FORMULA_STARTS):
        return "'" + value
    return value


def write_access_csv(path: str | Path, rows: Sequence[dict[str, Any]]) -> Path:
    """Write the access table (see :func:`access_csv`) atomically."""
    return write_text(path, access_csv(rows))


__all__ = ["ACCESS_COLUMNS", "Place", "ShipClass", "access_csv", "chart_coverage",
           "chart_places", "read_fleet", "read_places", "write_access_csv"]
