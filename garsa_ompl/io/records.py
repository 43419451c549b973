"""Records of results: the assessment, routes and network as JSON-able dicts and GeoJSON
features (map CRS), and waypoints with their cross-track room for route exchange. The files
themselves are written by :mod:`garsa_ompl.io.writers`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..geometric.request import PlanResult
from ..network.graph import RouteNetwork
from ..network.ranking import explain_choice
from ..network.routes import Assessment, Route, route_limit
from ..network.spi import spi_json
from ..polyline import arc_length
from ..water.waterway import Waterway

#: Metres per nautical mile.
M_PER_NM = 1852.0

def _round(xy: np.ndarray, geographic: bool) -> list[list[float]]:
    return np.round(xy, 7 if geographic else 3).tolist()


def _limit_field(waterway: Waterway, route: Route) -> dict[str, Any]:
    """Where the route is narrowest and what bounds it there (``limit``, ``limit_xy`` in the
    map's CRS)."""
    limit = route_limit(waterway, route)
    xy = waterway.to_map(np.array([limit.xy]))[0]
    return {"limit": limit.text, "limit_xy": _round(xy, waterway.map_crs.is_geographic)}


def route_record(waterway: Waterway, route: Route, rank: int) -> dict[str, Any]:
    """One route as the ``routes`` entries of the assess JSON (geometry in the map's CRS)."""
    return {
        "rank": rank,
        "length_m": round(route.length, 3),
        "mean_dwc_m": round(route.mean_dwc, 3),
        "min_dwc_m": round(route.min_dwc, 3),
        "spi": spi_json(route.spi),
        **_overhead_field(waterway, route),
        **_depth_field(waterway, route),
        **({} if (share := fairway_share(waterway, route.xy)) is None
           else {"fairway_share": round(share, 4)}),
        **_limit_field(waterway, route),
        **({"locks": locks} if (locks := waterway.locks_on(route.xy)) else {}),
        **({} if (off := waterway.axis_offset(route.xy)) is None
           else {"axis_offset_m": {"mean": round(off[0], 2), "max": round(off[1], 2)}}),
        "geometry": _round(waterway.to_map(route.xy), waterway.map_crs.is_geographic),
    }


def assessment_json(network: RouteNetwork, assessment: Assessment) -> dict[str, Any]:
    """The ``assess --json`` document (xi in m is the assessment's own)."""
    ww = network.waterway
    return {
        "crs": ww.epsg,
        "xi_m": assessment.xi,
        "ds_m": network.ds,
        "network": network.summary(),
        "routes": [{**route_record(ww, r, i + 1),
                    "dominated": bool(assessment.dominated[i]) if assessment.dominated else False,
                    "variants": int(assessment.variants[i]) if assessment.variants else 1,
                    **_ranking_fields(assessment, i)}
                   for i, r in enumerate(assessment.routes)],
        **_choice_field(ww, assessment),
        **({"families_left_out": assessment.families_left_out}
           if assessment.families_left_out else {}),
    }


def _ranking_fields(assessment: Assessment, k: int) -> dict[str, Any]:
    """The navigator's rule for route ``k``: its taut length (m, null where not computed),
    whether the ship fits it and whether it is tight (narrower than half the ship's PIANC
    width), its detour against the shortest suitable route."""
    rk = assessment.ranking
    if rk is None or k >= len(rk.taut_m):
        return {}
    t = rk.taut_m[k]
    return {"taut_length_m": None if math.isnan(t) else round(t, 3), "fits": rk.fits[k],
            "tight": rk.tight[k], "detour": round(rk.detour[k], 4)}


def _choice_field(waterway: Waterway, assessment: Assessment) -> dict[str, Any]:
    """Why the first route beats a shorter one (``choice``), with the rule's parameters."""
    rk = assessment.ranking
    if rk is None:
        return {}
    out: dict[str, Any] = {"max_detour": None if math.isinf(rk.max_detour)
                           else rk.max_detour,
                           "pianc_xi_m": None if rk.pianc_xi is None else round(rk.pianc_xi, 3)}
    text = explain_choice(assessment.routes, rk, waterway.where)
    if text is not None:
        out["choice"] = text
    return out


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
    """A FeatureCollection; a map CRS other than WGS 84 lon/lat (RFC 7946's) is named in a
    legacy ``crs`` member."""
    doc: dict[str, Any] = {"type": "FeatureCollection", "features": features}
    if waterway.map_crs.to_epsg() != 4326:
        code = waterway.map_crs.to_epsg()
        if code:
            doc["crs"] = {"type": "name", "properties": {"name": f"urn:ogc:def:crs:EPSG::{code}"}}
    return doc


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


def path_record(waterway: Waterway, result: PlanResult) -> dict[str, Any]:
    """A planned path (a ``PlanResult``) as a JSON-able record: geometry in map coordinates,
    length and clearances (m), clearance SPI, offered and required clearance (m), whether the
    route's own polyline won, the DWC and SPI it passes, solve time (s)."""
    m = result.metrics
    geo = waterway.map_crs.is_geographic
    return {"planner": result.planner,
            "geometry": np.round(waterway.to_map(result.xy), 7 if geo else 3).tolist(),
            "length_m": round(m.length_m, 3), "min_clearance_m": round(m.min_clearance_m, 3),
            "p5_clearance_m": round(m.p5_clearance_m, 3),
            "clearance_spi": spi_json(m.clearance_spi),
            "offered_clearance_m": round(result.c_offer, 3),
            "required_clearance_m": round(result.required_clearance, 3),
            "from_route": result.from_route,
            "min_dwc_m": round(m.min_dwc_m, 3), "spi": spi_json(m.spi),
            "solve_time_s": round(result.solve_time_s, 4),
            **({} if not waterway.traffic else {"traffic": traffic_passages(waterway,
                                                                              result.xy)}),
            **({} if result.starboard_share is None else {
                "lane": "starboard", "starboard_share": (
                    None if math.isnan(result.starboard_share)
                    else round(result.starboard_share, 4))})}


def traffic_passages(waterway: Waterway, xy: np.ndarray) -> list[dict[str, Any]]:
    """The traffic areas a path (local m) runs inside: name, kind, charted ORIENT (deg) and
    the largest deviation (deg) of its legs from the area's rule direction."""
    return [{"name": a.name, "kind": a.kind, "orient_deg": a.orient_deg,
             "max_deviation_deg": round(math.degrees(dev), 2)}
            for a, dev in waterway.traffic_rules.passages(xy)]


def plan_features(waterway: Waterway, result: PlanResult,
                  path_rec: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """GeoJSON features of a plan: its route and its path, each with its record's fields."""
    path_rec = path_rec if path_rec is not None else path_record(waterway, result)
    feats = []
    for kind, rec in (("route", route_record(waterway, result.route, 1)), ("path", path_rec)):
        feats.append({"type": "Feature",
                      "properties": {"feature": kind,
                                     **{k: v for k, v in rec.items() if k != "geometry"}},
                      "geometry": {"type": "LineString", "coordinates": rec["geometry"]}})
    return feats


def leg_speeds_kn(xy: np.ndarray, trajectory: Any, v_max: float) -> np.ndarray:
    """Speed (kn) of each leg of polyline ``xy`` (m): the fastest trajectory sample on it
    (at least 0.1 m/s), or ``v_max`` (m/s) everywhere without a trajectory."""
    legs = len(xy) - 1
    speed = np.full(legs, float(v_max))
    if trajectory is not None:
        at = arc_length(xy)
        which = np.clip(np.searchsorted(at, trajectory.s, side="right") - 1, 0, legs - 1)
        for k in range(legs):
            on_leg = trajectory.speed[which == k]
            if on_leg.size:
                speed[k] = max(float(on_leg.max()), 0.1)
    return speed * 3600.0 / M_PER_NM


def overhead_clearance(waterway: Waterway, xy: np.ndarray) -> tuple[float, str | None] | None:
    """The lowest charted overhead structure a polyline ``xy`` (m) passes under: (vertical
    clearance in m, NaN where not charted; its name), or None when it passes under none."""
    if not waterway.overheads:
        return None
    import shapely

    line = shapely.LineString(xy)
    under = [o for o in waterway.overheads if not o.blocks and o.geometry.intersects(line)]
    if not under:
        return None
    low = min(under, key=lambda o: (math.isfinite(o.clearance), o.clearance))
    return low.clearance, low.name


def _overhead_field(waterway: Waterway, route: Route) -> dict[str, Any]:
    low = overhead_clearance(waterway, route.xy)
    if low is None:
        return {}
    clearance, name = low
    return {"overhead_clearance_m": round(clearance, 2) if math.isfinite(clearance) else None,
            "overhead": name}


def _depth_field(waterway: Waterway, route: Route) -> dict[str, Any]:
    """The charted minimum depth (m, plus tide) under a route, on charts."""
    if not waterway.has_depths:
        return {}
    d = waterway.depth_at(route.xy)
    return {"min_depth_m": round(float(np.nanmin(d)), 2) if np.isfinite(d).any() else None}


def fairway_share(waterway: Waterway, xy: np.ndarray) -> float | None:
    """Share (0-1) of a polyline's length (m) inside the chart's fairways and along its
    recommended tracks; None on maps without them."""
    if waterway.fairways is None:
        return None
    import shapely

    line = shapely.LineString(xy)
    return float(line.intersection(waterway.fairways).length / max(line.length, 1e-9))
