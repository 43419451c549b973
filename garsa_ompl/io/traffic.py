"""Traffic files: the other ships of an encounter, and the courses they sail, in and out of a
waterway's local frame.

A traffic file is JSON: ``{"targets": [{"name", "position": [x, y], "course_deg",
"speed_kn", "length_m", "beam_m", "route": [[x, y], ...] (optional), "start_s": 0
(optional)}], "crs": optional}``. Coordinates are the map's, as ``--start`` takes them
(lon/lat on RFC 7946 maps), unless ``crs`` names another CRS. Courses are true (degrees
clockwise from north): in the local frame (a transverse Mercator grid) they are turned by the
grid convergence at the ship's position. Every field is checked and a fault is one line
naming the target and the field.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from pyproj import CRS, Transformer

from ..encounter.targets import KN, Target
from ..errors import ParameterError, shown
from ..water.waterway import WGS84, Waterway
from .inputs import input_path, name, parse_json, read_text

#: The fields a target may have, and the ones it must.
FIELDS = ("name", "position", "course_deg", "speed_kn", "length_m", "beam_m", "route",
          "start_s")
REQUIRED = ("name", "position", "course_deg", "speed_kn", "length_m", "beam_m")
#: Each number's range (lowest, highest; both allowed).
RANGES = {"course_deg": (0.0, 360.0), "speed_kn": (0.0, 60.0), "length_m": (1.0, 500.0),
          "beam_m": (0.5, 80.0), "start_s": (0.0, 7 * 86400.0)}
#: A traffic file's targets at most, and each route's waypoints.
MAX_TARGETS = 1000
MAX_WAYPOINTS = 10_000


def north(waterway: Waterway, xy: np.ndarray) -> np.ndarray:
    """The direction of true north (rad, counter-clockwise from local +x) at local points
    (n, 2): the grid convergence of the waterway's frame."""
    xy = np.asarray(xy, float).reshape(-1, 2)
    to_ll = Transformer.from_crs(waterway.crs, WGS84, always_xy=True)
    from_ll = Transformer.from_crs(WGS84, waterway.crs, always_xy=True)
    lon, lat = to_ll.transform(xy[:, 0], xy[:, 1])
    nx, ny = from_ll.transform(lon, np.minimum(np.asarray(lat) + 1e-4, 89.9999))
    return np.arctan2(np.asarray(ny) - xy[:, 1], np.asarray(nx) - xy[:, 0])


def local_heading(waterway: Waterway, xy: np.ndarray, true_deg: np.ndarray | float
                  ) -> np.ndarray:
    """True courses (deg clockwise from north) at local points -> local headings (rad,
    counter-clockwise from +x)."""
    return north(waterway, xy) - np.radians(np.asarray(true_deg, float))


def true_course(waterway: Waterway, xy: np.ndarray, heading: np.ndarray | float
                ) -> np.ndarray:
    """Local headings (rad, counter-clockwise from +x) at local points -> true courses (deg
    clockwise from north, 0-360)."""
    return np.degrees(north(waterway, xy) - np.asarray(heading, float)) % 360.0


def read_traffic(path: str | Path, waterway: Waterway) -> list[Target]:
    """The targets of a traffic file (see the module doc) in ``waterway``'s local frame
    (m, rad, m/s); a ParameterError naming the file, the target and the field on any
    fault, and a target that is not on the water is refused by name."""
    p = input_path(path, "traffic")
    doc = parse_json(read_text(p, "traffic"), p)
    where = f"{p.name}"
    if not isinstance(doc, dict):
        raise ParameterError(f"{where}: a traffic file is a JSON object with \"targets\"")
    unknown = sorted(set(doc) - {"targets", "crs"})
    if unknown:
        raise ParameterError(f"{where}: unknown member(s) {', '.join(map(repr, unknown))} "
                             "(a traffic file has \"targets\" and an optional \"crs\")")
    to_map = _crs_transform(doc.get("crs"), waterway, where)
    rows = doc.get("targets")
    if not isinstance(rows, list) or not rows:
        raise ParameterError(f"{where}: \"targets\" must be a non-empty list of targets")
    if len(rows) > MAX_TARGETS:
        raise ParameterError(f"{where}: {len(rows)} targets; at most {MAX_TARGETS}")
    out: list[Target] = []
    seen: set[str] = set()
    for i, row in enumerate(rows):
        tg = _target(row, i, where, waterway, to_map)
        if tg.name in seen:
            raise ParameterError(f"{where}: target {tg.name!r} is named twice (every target "
                                 "needs a name of its own)")
        seen.add(tg.name)
        out.append(tg)
    return out


def _crs_transform(crs: Any, waterway: Waterway, where: str) -> Transformer | None:
    """The transform from the file's CRS to the map's (None: the file is in the map's)."""
    if crs is None:
        return None
    if not isinstance(crs, str) or not crs.strip():
        raise ParameterError(f"{where}: \"crs\" must name a CRS (e.g. \"EPSG:4326\"), got "
                             f"{shown(crs)!r}")
    try:
        src = CRS.from_user_input(crs)
    except Exception:  # noqa: BLE001 - pyproj raises its own CRSError for any bad name
        raise ParameterError(f"{where}: unknown CRS {shown(crs)!r}") from None
    return Transformer.from_crs(src, waterway.map_crs, always_xy=True)


def _num(raw: Any, field: str, who: str) -> float:
    lo, hi = RANGES[field]
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise ParameterError(f"{who}: {field} must be a number, got {shown(raw)!r}")
    v = float(raw)
    if not (math.isfinite(v) and lo <= v <= hi):
        raise ParameterError(f"{who}: {field} must be {lo:g}-{hi:g}, got {shown(raw)!r}")
    return v


def _xy(raw: Any, field: str, who: str) -> tuple[float, float]:
    if not (isinstance(raw, list) and len(raw) == 2 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            for v in raw)):
        raise ParameterError(f"{who}: {field} must be [x, y], two numbers, got "
                             f"{shown(raw)!r}")
    return float(raw[0]), float(raw[1])


def _target(row: Any, i: int, where: str, waterway: Waterway,
            to_map: Transformer | None) -> Target:
    who = f"{where}: target {i + 1}"
    if not isinstance(row, dict):
        raise ParameterError(f"{who}: a target is a JSON object, got {shown(row)!r}")
    if "name" in row:
        who = f"{where}: target {name(row['name'], who)!r}"
    unknown = sorted(set(row) - set(FIELDS))
    if unknown:
        raise ParameterError(f"{who}: unknown field(s) {', '.join(map(repr, unknown))} "
                             f"(a target has {', '.join(FIELDS)})")
    missing = [f for f in REQUIRED if f not in row]
    if missing:
        raise ParameterError(f"{who}: missing {', '.join(missing)}")
    label = name(row["name"], who)
    pos = np.array([_xy(row["position"], "position", who)])
    route = None
    if row.get("route") is not None:
        pts = row["route"]
        if not isinstance(pts, list) or not pts:
            raise ParameterError(f"{who}: route must be a non-empty list of [x, y]")
        if len(pts) > MAX_WAYPOINTS:
            raise ParameterError(f"{who}: route has {len(pts)} waypoints; at most "
                                 f"{MAX_WAYPOINTS}")
        route = np.array([_xy(p, f"route[{j}]", who) for j, p in enumerate(pts)])
    if to_map is not None:
        pos = np.column_stack(to_map.transform(pos[:, 0], pos[:, 1]))
        if route is not None:
            route = np.column_stack(to_map.transform(route[:, 0], route[:, 1]))
    with np.errstate(all="ignore"):
        local = waterway.to_local(pos)
        route_local = waterway.to_local(route) if route is not None else None
    if not np.all(np.isfinite(local)) or (route_local is not None
                                          and not np.all(np.isfinite(route_local))):
        raise ParameterError(f"{who}: position or route outside the map's CRS's domain")
    if float(waterway.clearance(local[0, 0], local[0, 1])) <= 0.0:
        raise ParameterError(f"{who}: position {waterway.where(local[0])} is not on the "
                             "map's water")
    if route_local is not None:
        dry = np.flatnonzero(waterway.clearance(route_local[:, 0], route_local[:, 1]) <= 0.0)
        if len(dry):
            raise ParameterError(f"{who}: route[{int(dry[0])}] at "
                                 f"{waterway.where(route_local[dry[0]])} is not on the "
                                 "map's water")
    course = float(local_heading(waterway, local, _num(row["course_deg"], "course_deg",
                                                       who))[0])
    return Target(label, (float(local[0, 0]), float(local[0, 1])), course,
                  _num(row["speed_kn"], "speed_kn", who) * KN,
                  _num(row["length_m"], "length_m", who), _num(row["beam_m"], "beam_m", who),
                  route=route_local, start_s=_num(row.get("start_s", 0.0), "start_s", who))
