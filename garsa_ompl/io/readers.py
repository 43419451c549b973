"""Map and route readers: GeoJSON, any OGR vector file, S-57 ENC cells (by content, through
:mod:`garsa_ompl.io.s57`) and RTZ routes; every failure is a
:class:`~garsa_ompl.errors.MapError` or :class:`~garsa_ompl.errors.ParameterError` naming the
file."""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import shapely
from pyproj import CRS
from shapely.geometry import shape

from ..errors import MapError, ParameterError, shown
from ..ship import DEFAULT_AIR_MARGIN_M, DEFAULT_UKC_M
from ..validate import is_number
from ..water.charts import (
    DEFAULT_BUOY_BUFFER_M,
    DEFAULT_HAZARD_BUFFER_M,
    DEFAULT_STRUCTURE_BUFFER_M,
)
from ..water.polygons import collect_polygons
from ..water.traffic import LANE, ZONE, TrafficArea, bearing_direction, zone_direction
from ..water.waterway import WGS84, Waterway
from .inputs import input_path, parse_json, read_text
from .s57 import is_s57, path_list, pyogrio_module, read_enc


def read_map(
    paths: str | Path | Sequence[str | Path],
    *,
    draft: float | None = None,
    repair: bool = False,
    layer: str | None = None,
    where: str | None = None,
    ukc: float = DEFAULT_UKC_M,
    hazard_buffer: float = DEFAULT_HAZARD_BUFFER_M,
    structure_buffer: float = DEFAULT_STRUCTURE_BUFFER_M,
    ship: Any = None,
    bridge_openings: bool = False,
    tide: float = 0.0,
    buoy_buffer: float = DEFAULT_BUOY_BUFFER_M,
    through_locks: bool = False,
    assume_depth: float | None = None,
) -> Waterway:
    """Read any supported map, told apart by content.

    Parameters
    ----------
    paths : path or list of paths
        S-57 cells or ENC folders (need ``draft``), a GeoJSON file, or another OGR vector
        file (``layer`` and ``where``, an OGR SQL filter, select the water polygons).
    draft, ukc : float
        Charts: the ship's draft and under-keel clearance (m); water shallower than their sum
        (after ``tide``) is not navigable.
    repair : bool
        Repair invalid polygons instead of refusing them.
    hazard_buffer, structure_buffer, buoy_buffer : float
        Charts: safety radius (m) round shallow hazards, round fixed structures and
        obstacles (piers, pontoons, dolphins, piles, beacons, ...), and round floating aids.
    through_locks : bool
        Charts: lock gates and basins are passable (a basin the ship fits by its charted
        width, length and depth); otherwise they close the water.
    assume_depth : float, optional
        Charts: the depth (m) taken for canals and rivers charted without depth areas.

    Returns
    -------
    Waterway
        The navigable water in its local metric frame (m).

    ``ship`` (a :class:`~garsa_ompl.ship.ShipProfile`) supplies ``draft`` and ``ukc`` (m)
    instead of the keywords, and its ``air_draft`` and ``air_margin`` (m) for the charts'
    overhead structures; ``bridge_openings`` lets opening bridges count as open; ``tide`` (m,
    the height of tide at passage) is added to every charted depth."""
    air_draft, air_margin = None, DEFAULT_AIR_MARGIN_M
    beam = length = None
    from_ship = ship is not None
    if ship is not None:
        if draft is not None or ukc != DEFAULT_UKC_M:
            raise ParameterError("give the ship or draft/ukc, not both")
        draft, ukc = ship.draft, ship.ukc
        air_draft, air_margin = ship.air_draft, ship.air_margin
        beam, length = ship.beam, ship.length
    plist = path_list(paths)
    for p in plist:
        map_file(p)
    enc = [p.is_dir() or is_s57(p) for p in plist]
    if any(enc):
        if not all(enc):
            raise MapError("S-57 cells and other map files cannot be mixed")
        if draft is None:
            what = "is a folder; an ENC folder" if plist[0].is_dir() else "is an ENC cell; it"
            raise ParameterError(f"{plist[0]}: {what} needs the ship's draft (--draft M)")
        return read_enc(plist, draft, ukc=ukc, hazard_buffer=hazard_buffer,
                        structure_buffer=structure_buffer, air_draft=air_draft,
                        air_margin=air_margin, bridge_openings=bridge_openings, tide=tide,
                        buoy_buffer=buoy_buffer, through_locks=through_locks, beam=beam,
                        length=length, assume_depth=assume_depth)
    if draft is not None and not from_ship:  # a ship's own draft is simply not needed
        raise ParameterError(f"{plist[0]}: --draft applies to S-57 charts only")
    if len(plist) != 1:
        raise MapError("give one map file (several files only for S-57 cells)")
    p = plist[0]
    if p.suffix.lower() in (".geojson", ".json") and layer is None and where is None:
        return read_geojson(p, repair=repair)
    return read_gis(p, layer=layer, where=where, repair=repair)


def read_geojson(path: str | Path, *, repair: bool = False) -> Waterway:
    """Read a GeoJSON file: RFC 7946 lon/lat, or a legacy ``crs`` member naming a CRS.

    Point features with ``"role": "start"`` or ``"goal"`` give the map's default start and
    goal (map coordinates); polygon features with ``"rule": "traffic lane"`` (and
    ``"orient"``, degrees true) or ``"separation zone"`` give traffic rules
    (:mod:`garsa_ompl.water.traffic`).
    """
    if not isinstance(path, (str, Path)):
        raise MapError(f"path must be a file name (str or Path), got {type(path).__name__}")
    path = Path(path)
    doc = parse_json(read_text(path, "map"), path)
    if not isinstance(doc, dict) or "type" not in doc:
        raise MapError(f"{path}: not a GeoJSON object")
    crs = _geojson_crs(doc, path)
    geoms: list[Any] = []
    rules: list[dict[str, Any]] = []
    start = goal = None
    for feat in _geojson_features(doc):
        geom_doc = feat.get("geometry")
        if not geom_doc:
            continue
        try:
            geom = shape(geom_doc)
        except Exception as exc:  # shapely raises several types for malformed input
            why = ("its positions mix 2D and 3D coordinates" if "inhomogeneous" in str(exc)
                   else shown(exc, 120))
            raise MapError(f"{path}: malformed geometry: {why}") from None
        if geom.is_empty:
            continue  # a feature without coordinates charts nothing
        props = feat.get("properties")
        props = props if isinstance(props, dict) else {}
        role = props.get("role")
        if geom.geom_type == "Point" and role in ("start", "goal"):
            xy = (float(geom.x), float(geom.y))
            start, goal = (xy, goal) if role == "start" else (start, xy)
            continue
        if props.get("rule") is not None:
            rules.append(_traffic_feature(geom, props, path))
            continue
        geoms.append(geom)
    if crs.is_geographic:
        _check_lonlat(geoms, path)
    ww = Waterway.from_geometry(geoms, crs, repair=repair, name=path.name,
                                default_start=start, default_goal=goal)
    return _with_traffic(ww, rules) if rules else ww


def _traffic_feature(geom: Any, props: dict[str, Any], path: Path) -> dict[str, Any]:
    """A GeoJSON traffic feature: ``"rule": "traffic lane"`` (with ``"orient"``, degrees true)
    or ``"separation zone"``, a polygon, optionally ``"name"``."""
    rule = props.get("rule")
    if rule not in (LANE, ZONE):
        raise MapError(f"{path}: unknown rule {shown(rule)!r} (use {LANE!r} or {ZONE!r})")
    if (geom.geom_type not in ("Polygon", "MultiPolygon") or geom.is_empty
            or not geom.is_valid or geom.area <= 0):
        raise MapError(f"{path}: a {rule} must be a valid polygon of some area")
    orient: Any = props.get("orient")
    if rule == LANE:
        try:
            bearing = float(orient) if is_number(orient) else math.nan
        except OverflowError:  # an integer too large for a float
            bearing = math.nan
        if not (math.isfinite(bearing) and -360.0 <= bearing <= 720.0):
            raise MapError(f"{path}: a {rule} needs its direction: \"orient\" in degrees "
                           f"true (0-360), got {shown(orient)}")
        orient = bearing % 360.0
    name = props.get("name")
    return {"geometry": geom, "kind": rule, "orient": orient if rule == LANE else None,
            "name": shown(name, 120) if name is not None else None}


def _with_traffic(ww: Waterway, rules: list[dict[str, Any]]) -> Waterway:
    """The waterway with its traffic areas, moved into its local frame."""
    areas = []
    for a in rules:
        g = shapely.transform(a["geometry"], lambda xy: ww.to_local(xy))
        c = g.centroid
        direction = (zone_direction(g) if a["kind"] == ZONE else
                     bearing_direction(ww.crs, c.x, c.y, a["orient"]))
        areas.append(TrafficArea(g, a["kind"], direction, a["name"], a["orient"]))
    return dataclasses.replace(ww, traffic=tuple(areas))


def read_gis(path: str | Path, layer: str | int | None = None, where: str | None = None,
             *, repair: bool = False) -> Waterway:
    """Water polygons from any OGR vector file (GeoPackage, Shapefile, FlatGeobuf, GeoJSON).

    ``layer`` picks a layer, ``where`` is an OGR SQL filter on its fields (e.g.
    ``"natural = 'water'"``).
    """
    pyogrio = pyogrio_module()
    p = Path(path)
    if not p.exists():
        raise MapError(f"{p}: no such file")
    try:
        meta, _, wkb, _ = pyogrio.raw.read(p, layer=layer, where=where)
    except Exception as exc:
        raise MapError(f"{p}: cannot read it: {_gdal_text(exc)}") from None
    if wkb is None:
        raise MapError(f"{p}: the file has no geometries (water polygons are needed)")
    geoms = [g for g in shapely.from_wkb(wkb) if g is not None]
    crs_text = meta.get("crs")
    crs = CRS.from_user_input(crs_text) if crs_text else WGS84
    return Waterway.from_geometry(collect_polygons(geoms), crs, repair=repair, name=p.name)


def _gdal_text(exc: BaseException) -> str:
    """GDAL's message in a user's words: its first line, without driver hints for
    programmers or Python byte-string reprs."""
    text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    text = re.sub(r"b'([^']*)'", r"\1", text)
    text = re.sub(r";?\s*It might help to specify the correct driver.*$", "", text)
    if "not recognized as being in a supported file format" in text:
        return "not a map format GDAL reads (GeoJSON, GeoPackage, Shapefile, FlatGeobuf, S-57)"
    if text.startswith("Invalid SQL query"):
        return "--where is not a valid OGR SQL filter on the layer's fields"
    return shown(text, 160)


def read_rtz(path: str | Path) -> dict[str, Any]:
    """Read an RTZ 1.x route: ``{"name", "waypoints": [{"id", "name", "lat", "lon",
    "leg": {...attributes} or None}]}``; raises MapError on a file that is not RTZ."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise MapError(f"{path}: not a readable RTZ file ({exc})") from None
    ns_uri = root.tag[1:].split("}")[0] if root.tag.startswith("{") else ""
    if not root.tag.endswith("route") or not ns_uri.startswith("http://www.cirm.org/RTZ/"):
        raise MapError(f"{path}: not an RTZ route (root {root.tag!r})")
    ns = {"r": ns_uri}
    info = root.find("r:routeInfo", ns)
    wps = []
    for wp in root.findall("r:waypoints/r:waypoint", ns):
        pos = wp.find("r:position", ns)
        if pos is None:
            raise MapError(f"{path}: waypoint {wp.get('id')} has no position")
        leg = wp.find("r:leg", ns)
        wps.append({"id": int(wp.get("id", "0")), "name": wp.get("name"),
                    "lat": float(pos.get("lat", "nan")), "lon": float(pos.get("lon", "nan")),
                    "leg": dict(leg.attrib) if leg is not None else None})
    return {"name": info.get("routeName") if info is not None else None, "waypoints": wps}


def map_file(path: Path) -> None:
    """A map path fit to read, or a MapError naming it and its fault: it must exist and be
    a regular file or an ENC folder; a file named like an S-57 cell (``.000``, ``.001``,
    ...) must be one (an empty or foreign file is named as such, before any option is
    judged by the map's kind)."""
    input_path(path, "map", folder_ok=True)
    if path.is_dir():
        return
    if re.fullmatch(r"\.\d{3}", path.suffix) and not is_s57(path):
        size = path.stat().st_size
        head = path.read_bytes()[:24] if size else b""
        what = ("is empty (0 bytes)" if size == 0 else
                f"does not begin with an ISO 8211 leader (its first bytes: {head[:12]!r})")
        raise MapError(f"{path}: named like an S-57 cell but not one: it {what}")


def _geojson_crs(doc: dict[str, Any], path: Path) -> CRS:
    member = doc.get("crs")
    if not member:
        return WGS84
    try:
        name = member["properties"]["name"]
    except (KeyError, TypeError):
        raise MapError(f"{path}: unreadable 'crs' member") from None
    try:
        crs = CRS.from_user_input(name)
    except Exception:
        raise MapError(f"{path}: unknown CRS {shown(name)!r}") from None
    if crs.is_geographic:
        if crs.equals(WGS84, ignore_axis_order=True) or crs.to_epsg() == 4326:
            return WGS84
        _check_datum(crs, path)
    return crs


def _check_datum(crs: CRS, path: Path) -> None:
    """A MapError where PROJ has no real transformation from the geographic ``crs`` to WGS84
    here (only a 'ballpark' one, without the datum shift): its coordinates would be read as
    if they were WGS84, metres to a hundred metres off."""
    import warnings

    from pyproj.transformer import TransformerGroup

    with warnings.catch_warnings():  # PROJ's notes on grids it would prefer
        warnings.simplefilter("ignore")
        group = TransformerGroup(crs, WGS84, always_xy=True)
    real = [t for t in group.transformers if "ballpark" not in t.description.lower()]
    if not real:
        raise MapError(f"{path}: no datum transformation from {crs.name} to WGS 84 is "
                       "available here (only a ballpark one, without the datum shift); "
                       "give the map in WGS 84 or a projected CRS")


def _geojson_features(doc: dict[str, Any]) -> list[dict[str, Any]]:
    kind = doc.get("type")
    if kind == "FeatureCollection":
        return [f for f in doc.get("features") or [] if isinstance(f, dict)]
    if kind == "Feature":
        return [doc]
    return [{"geometry": doc, "properties": {}}]


def _check_lonlat(geoms: list[Any], path: Path) -> None:
    if not geoms:
        return
    xmin, ymin, xmax, ymax = shapely.total_bounds(geoms)
    if xmin < -180 or xmax > 180 or ymin < -90 or ymax > 90:
        raise MapError(
            f"{path}: coordinates are not lon/lat (RFC 7946); add a 'crs' member naming the "
            "projected CRS"
        )
