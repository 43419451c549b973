"""File writers: JSON and GeoJSON, GPX 1.1, RTZ 1.0 (IEC 61174) and trajectory samples (CSV,
JSON, GeoJSON), each through :func:`garsa_ompl.io.atomic.write_text`."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from ..water.waterway import Waterway, to_lonlat
from .atomic import write_text
from .records import M_PER_NM, leg_xtd

RTZ_NS = "http://www.cirm.org/RTZ/1/0"
GPX_NS = "http://www.topografix.com/GPX/1/1"


def write_json(path: str | Path, doc: dict[str, Any]) -> Path:
    """Write ``doc`` as JSON atomically (see :func:`write_text`)."""
    return write_text(path, json.dumps(doc, separators=(",", ":")) + "\n")


# -- waypoints, GPX and RTZ ------------------------------------------------------------------


def write_gpx(path: str | Path, waterway: Waterway, wps: np.ndarray, name: str = "route",
              track: tuple[np.ndarray, np.ndarray] | None = None) -> Path:
    """A GPX 1.1 route (named waypoints WP001...) and optionally a timed track
    ``(xy (n, 2) local m, t (n,) s from 2000-01-01T00:00:00Z)``; positions in WGS84."""
    from xml.sax.saxutils import escape

    ll = to_lonlat(waterway, wps)
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<gpx version="1.1" creator="garsa-ompl" xmlns="{GPX_NS}">',
             f"  <rte><name>{escape(name)}</name>"]
    for i, (lon, lat) in enumerate(ll):
        lines.append(f'    <rtept lat="{lat:.8f}" lon="{lon:.8f}"><name>WP{i + 1:03d}</name>'
                     "</rtept>")
    lines.append("  </rte>")
    if track is not None:
        import datetime as dt

        txy, tt = track
        t0 = dt.datetime(2000, 1, 1, tzinfo=dt.timezone.utc)
        lines.append(f"  <trk><name>{escape(name)}</name><trkseg>")
        for (lon, lat), t in zip(to_lonlat(waterway, txy), tt, strict=True):
            stamp = (t0 + dt.timedelta(seconds=float(t))).strftime("%Y-%m-%dT%H:%M:%S.%fZ")
            lines.append(f'    <trkpt lat="{lat:.8f}" lon="{lon:.8f}"><time>{stamp}</time>'
                         "</trkpt>")
        lines.append("  </trkseg></trk>")
    lines.append("</gpx>")
    return write_text(path, "\n".join(lines) + "\n")


def write_rtz(path: str | Path, waterway: Waterway, wps: np.ndarray,
              leg_speed_kn: np.ndarray | float, name: str = "garsa route",
              half_beam: float = 0.0) -> Path:
    """An RTZ 1.0 route (IEC 61174): ``routeInfo``, ``waypoints`` with positions (WGS84) and,
    on every waypoint after the first, the ``leg`` that arrives there: ``speedMax`` (kn) and
    port/starboard cross-track limits (NM): the real room to the shore on each side of the
    leg less ``half_beam`` (m) (:func:`leg_xtd`), so the corridor an ECDIS draws from them
    stays in navigable water."""
    from xml.sax.saxutils import quoteattr

    port, starboard = leg_xtd(waterway, wps, half_beam)
    ll = to_lonlat(waterway, wps)
    speeds = np.broadcast_to(np.asarray(leg_speed_kn, float), (max(len(wps) - 1, 0),))
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<route xmlns="{RTZ_NS}" version="1.0">',
             f"  <routeInfo routeName={quoteattr(name)} routeAuthor=\"garsa-ompl\" "
             'routeStatus="Not for navigation"/>',
             "  <waypoints>",
             '    <defaultWaypoint radius="0.05"><leg geometryType="Loxodrome"/>'
             "</defaultWaypoint>"]
    for i, (lon, lat) in enumerate(ll):
        body = f'<position lat="{lat:.8f}" lon="{lon:.8f}"/>'
        if i > 0:
            xp, xs = port[i - 1] / M_PER_NM, starboard[i - 1] / M_PER_NM
            body += (f'<leg portsideXTD="{_floor4(xp):.4f}" starboardXTD="{_floor4(xs):.4f}" '
                     f'geometryType="Loxodrome" speedMax="{speeds[i - 1]:.2f}"/>')
        lines.append(f'    <waypoint id="{i + 1}" name="WP{i + 1:03d}">{body}</waypoint>')
    lines += ["  </waypoints>", "</route>"]
    return write_text(path, "\n".join(lines) + "\n")


def _floor4(v: float) -> float:
    """Round down to 4 decimals (a limit written rounded up would reach past the shore)."""
    return math.floor(v * 1e4) / 1e4


def write_trajectory(path: str | Path, waterway: Waterway, traj: Any, follower: str = "ruckig",
                     status: str = "", min_clearance_m: float = math.nan,
                     violations: Any = ()) -> Path:
    """Trajectory samples (``traj.as_rows()``: t s, s m, x/y local m, speed m/s, ...) plus
    their map coordinates: ``.csv`` (one row per sample), ``.json`` (samples with the
    follower, its status, min clearance m and limit violations) or ``.geojson`` (points)."""
    import csv
    import io

    path = Path(path)
    rows = traj.as_rows()
    for row, (mx, my) in zip(rows, waterway.to_map(traj.xy), strict=True):
        row["map_x"], row["map_y"] = float(mx), float(my)
    suffix = path.suffix.lower()
    if suffix == ".csv":
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
        return write_text(path, buf.getvalue())
    if suffix == ".json":
        return write_json(path, {"follower": follower, "status": status,
                                 "min_clearance_m": min_clearance_m,
                                 "violations": violations, "samples": rows})
    from .records import feature_collection

    feats = [{"type": "Feature", "properties": {k: v for k, v in r.items()
                                                if k not in ("map_x", "map_y")},
              "geometry": {"type": "Point", "coordinates": [r["map_x"], r["map_y"]]}}
             for r in rows]
    return write_json(path, feature_collection(waterway, feats))
