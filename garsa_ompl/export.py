"""Writers: the assessment as JSON and the network and routes as GeoJSON, in the map's CRS.

Files are written to a temporary sibling and renamed, so a failed run leaves nothing
half-written.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from .network import RouteNetwork
from .routes import Assessment, Route
from .spi import spi_json
from .waterway import Waterway


def _round(xy: np.ndarray, geographic: bool) -> list[list[float]]:
    return np.round(xy, 7 if geographic else 3).tolist()


def route_record(waterway: Waterway, route: Route, rank: int) -> dict[str, Any]:
    """One route as the ``routes`` entries of the assess JSON (geometry in the map's CRS)."""
    return {
        "rank": rank,
        "length_m": round(route.length, 3),
        "mean_dwc_m": round(route.mean_dwc, 3),
        "min_dwc_m": round(route.min_dwc, 3),
        "spi": spi_json(route.spi),
        "geometry": _round(waterway.to_map(route.xy), waterway.map_crs.is_geographic),
    }


def assessment_json(network: RouteNetwork, assessment: Assessment, xi: float) -> dict[str, Any]:
    """The ``assess --json`` document."""
    ww = network.waterway
    return {
        "crs": ww.epsg,
        "xi_m": xi,
        "ds_m": network.ds,
        "network": network.summary(),
        "routes": [{**route_record(ww, r, i + 1),
                    "dominated": bool(assessment.dominated[i]) if assessment.dominated else False,
                    "variants": int(assessment.variants[i]) if assessment.variants else 1}
                   for i, r in enumerate(assessment.routes)],
    }


def network_features(network: RouteNetwork) -> list[dict[str, Any]]:
    """GeoJSON features of the network: pathways (with DWC statistics) and nodes."""
    ww = network.waterway
    geo = ww.map_crs.is_geographic
    feats = []
    for i, (u, v, pw) in enumerate(network.graph.edges(data="pathway")):
        feats.append({
            "type": "Feature",
            "properties": {
                "feature": "pathway", "id": i, "from": int(u), "to": int(v),
                "length_m": round(pw.length, 3),
                "min_dwc_m": round(float(pw.width.min()), 3),
                "mean_dwc_m": round(float(np.mean(pw.width)), 3),
                "max_dwc_m": round(float(pw.width.max()), 3),
                "dwc_m": np.round(pw.width, 3).tolist(),
            },
            "geometry": {"type": "LineString", "coordinates": _round(ww.to_map(pw.xy), geo)},
        })
    for n, d in network.graph.nodes(data=True):
        feats.append({
            "type": "Feature",
            "properties": {"feature": d["kind"], "id": int(n), "dwc_m": round(d["dwc"], 3)},
            "geometry": {"type": "Point",
                         "coordinates": _round(ww.to_map(np.array([d["xy"]])), geo)[0]},
        })
    return feats


def route_features(network: RouteNetwork, assessment: Assessment) -> list[dict[str, Any]]:
    """GeoJSON features of the ranked routes."""
    ww = network.waterway
    feats = []
    for i, r in enumerate(assessment.routes):
        rec = route_record(ww, r, i + 1)
        geom = rec.pop("geometry")
        feats.append({"type": "Feature", "properties": {"feature": "route", **rec},
                      "geometry": {"type": "LineString", "coordinates": geom}})
    return feats


def feature_collection(waterway: Waterway, features: list[dict[str, Any]]) -> dict[str, Any]:
    """A FeatureCollection; a projected map CRS is named in a legacy ``crs`` member."""
    doc: dict[str, Any] = {"type": "FeatureCollection", "features": features}
    if not waterway.map_crs.is_geographic:
        code = waterway.map_crs.to_epsg()
        if code:
            doc["crs"] = {"type": "name", "properties": {"name": f"urn:ogc:def:crs:EPSG::{code}"}}
    return doc


def write_json(path: str | Path, doc: dict[str, Any]) -> Path:
    """Write ``doc`` as JSON atomically (see :func:`write_text`)."""
    return write_text(path, json.dumps(doc, separators=(",", ":")) + "\n")


# -- waypoints, GPX and RTZ ------------------------------------------------------------------
RTZ_NS = "http://www.cirm.org/RTZ/1/0"
GPX_NS = "http://www.topografix.com/GPX/1/1"
_M_PER_NM = 1852.0


def waypoints(waterway: Waterway, xy: np.ndarray, width: np.ndarray,
              tolerance: float = 10.0) -> tuple[np.ndarray, np.ndarray]:
    """Turning points of a dense path (local m) and the smallest DWC of each leg (m).

    Douglas-Peucker at ``tolerance`` m, halved until every straight leg stays in water with
    at least half the smallest DWC of the stretch of path it replaces.
    """
    import shapely

    line = shapely.LineString(xy)
    tol = float(tolerance)
    while True:
        simple = np.asarray(shapely.simplify(line, tol, preserve_topology=False).coords)
        idx = _vertex_index(xy, simple)
        leg_w = np.array([width[a:b + 1].min() for a, b in zip(idx[:-1], idx[1:],
                                                                  strict=True)])
        ok = True
        for k in range(len(simple) - 1):
            n = max(2, int(np.linalg.norm(simple[k + 1] - simple[k]) / 2.0) + 1)
            pts = simple[k] + np.linspace(0, 1, n)[:, None] * (simple[k + 1] - simple[k])
            inside = waterway.contains(pts[:, 0], pts[:, 1]).all()
            clear = waterway.boundary_distance(pts[:, 0], pts[:, 1]).min()
            if not inside or clear < 0.5 * leg_w[k] - 1e-6:
                ok = False
                break
        if ok or tol < 0.05:
            return simple, leg_w
        tol /= 2.0


def leg_xtd(waterway: Waterway, wps: np.ndarray, half_beam: float = 0.0,
            reach: float = 1852.0) -> tuple[np.ndarray, np.ndarray]:
    """Port and starboard cross-track limits (m) of each leg between waypoints (local m):
    the widest one-sided band along the leg that stays in water, less ``half_beam``, at most
    ``reach`` m. Exact: the band's nearest land is found as the lowest vertex of the band's
    part outside the water."""
    import shapely

    wps = np.asarray(wps, float)
    water = waterway.water
    shapely.prepare(water)
    port, starboard = [], []
    for a, b in zip(wps[:-1], wps[1:], strict=True):
        d = b - a
        length = float(np.hypot(*d))
        if length == 0.0:
            port.append(0.0)
            starboard.append(0.0)
            continue
        left = np.array([-d[1], d[0]]) / length
        for side, out in ((left, port), (-left, starboard)):
            band = shapely.Polygon([a, b, b + reach * side, a + reach * side])
            land = band.difference(water)
            if land.is_empty:
                room = reach
            else:
                pts = shapely.get_coordinates(land)
                room = float(max(((pts - a) @ side).min(), 0.0))
            out.append(max(room - half_beam, 0.0))
    return np.asarray(port), np.asarray(starboard)


def _vertex_index(xy: np.ndarray, subset: np.ndarray) -> np.ndarray:
    """Indices in ``xy`` of the vertices ``subset`` (kept in order by a simplification)."""
    out, j = [], 0
    for p in subset:
        while j < len(xy) - 1 and not (xy[j] == p).all():
            j += 1
        out.append(j)
    out[-1] = len(xy) - 1
    return np.asarray(out)


def _lonlat(waterway: Waterway, xy: np.ndarray) -> np.ndarray:
    from .charts import to_lonlat

    return to_lonlat(waterway, xy)


class Outputs:
    """All-or-nothing writing of a run's outputs: inside ``with Outputs():`` every write goes
    to a temporary file beside its target, and the targets are replaced only when the block
    ends without an error (otherwise the temporaries go and every target is as it was)."""

    _active: Outputs | None = None

    def __init__(self) -> None:
        self.pending: list[tuple[Path, Path]] = []

    def __enter__(self) -> Outputs:
        Outputs._active = self
        return self

    def __exit__(self, kind: Any, exc: Any, tb: Any) -> None:
        Outputs._active = None
        if kind is None:
            for tmp, final in self.pending:
                try:
                    os.replace(tmp, final)
                except OSError as err:
                    raise OSError(err.errno, err.strerror, str(final)) from None
        else:
            for tmp, _ in self.pending:
                tmp.unlink(missing_ok=True)

    @staticmethod
    def temporary(final: str | Path) -> Path:
        """A fresh temporary path (same folder and suffix) that becomes ``final``: at once
        outside an :class:`Outputs` block (call :meth:`commit`), at its end inside one."""
        final = Path(final)
        try:
            fd, name = tempfile.mkstemp(prefix=f".{final.name}.", suffix=final.suffix,
                                        dir=final.parent if str(final.parent) else Path("."))
        except OSError as err:
            raise OSError(err.errno, err.strerror, str(final)) from None
        os.close(fd)
        tmp = Path(name)
        os.chmod(tmp, 0o666 & ~_umask())  # what a plain open() would have made
        if Outputs._active is not None:
            Outputs._active.pending.append((tmp, final))
        return tmp

    @staticmethod
    def commit(tmp: Path, final: str | Path) -> None:
        """Move ``tmp`` to ``final`` now, unless an :class:`Outputs` block will."""
        if Outputs._active is None or (tmp, Path(final)) not in Outputs._active.pending:
            try:
                os.replace(tmp, final)
            except OSError as err:
                tmp.unlink(missing_ok=True)
                raise OSError(err.errno, err.strerror, str(final)) from None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file (all-or-nothing inside an
    :class:`Outputs` block); errors name ``path``, the file gets the user's umask."""
    path = Path(path)
    tmp = Outputs.temporary(path)
    try:
        tmp.write_text(text, encoding="utf-8")
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    Outputs.commit(tmp, path)
    return path


def write_gpx(path: str | Path, waterway: Waterway, wps: np.ndarray, name: str = "route",
              track: tuple[np.ndarray, np.ndarray] | None = None) -> Path:
    """A GPX 1.1 route (named waypoints WP001...) and optionally a timed track
    ``(xy (n, 2) local m, t (n,) s from 2000-01-01T00:00:00Z)``; positions in WGS84."""
    from xml.sax.saxutils import escape

    ll = _lonlat(waterway, wps)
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
        for (lon, lat), t in zip(_lonlat(waterway, txy), tt, strict=True):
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
    ll = _lonlat(waterway, wps)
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
            xp, xs = port[i - 1] / _M_PER_NM, starboard[i - 1] / _M_PER_NM
            body += (f'<leg portsideXTD="{_floor4(xp):.4f}" starboardXTD="{_floor4(xs):.4f}" '
                     f'geometryType="Loxodrome" speedMax="{speeds[i - 1]:.2f}"/>')
        lines.append(f'    <waypoint id="{i + 1}" name="WP{i + 1:03d}">{body}</waypoint>')
    lines += ["  </waypoints>", "</route>"]
    return write_text(path, "\n".join(lines) + "\n")


def _floor4(v: float) -> float:
    """Round down to 4 decimals (a limit written rounded up would reach past the shore)."""
    return math.floor(v * 1e4) / 1e4


def read_rtz(path: str | Path) -> dict[str, Any]:
    """Read an RTZ 1.x route: ``{"name", "waypoints": [{"id", "name", "lat", "lon",
    "leg": {...attributes} or None}]}``; raises MapError on a file that is not RTZ."""
    import xml.etree.ElementTree as ET

    from .errors import MapError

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
