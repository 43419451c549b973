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
from .waterway import Waterway


def _round(xy: np.ndarray, geographic: bool) -> list[list[float]]:
    return np.round(xy, 7 if geographic else 3).tolist()


def spi_value(v: float) -> float | str:
    """JSON form of an SPI: a number, or the string 'inf'."""
    return "inf" if math.isinf(v) else round(v, 6)


def route_record(waterway: Waterway, route: Route, rank: int) -> dict[str, Any]:
    """One route as the ``routes`` entries of the assess JSON (geometry in the map's CRS)."""
    return {
        "rank": rank,
        "length_m": round(route.length, 3),
        "mean_dwc_m": round(route.mean_dwc, 3),
        "min_dwc_m": round(route.min_dwc, 3),
        "spi": spi_value(route.spi),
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
        "routes": [route_record(ww, r, i + 1) for i, r in enumerate(assessment.routes)],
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
    """Write ``doc`` as JSON atomically (temporary file + rename)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent or Path("."))
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(doc, fh, separators=(",", ":"))
            fh.write("\n")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
