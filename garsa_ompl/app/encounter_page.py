"""``garsa-ompl encounter``'s page: the run animated, one self-contained offline file.

The page (``encounter_page.js`` and ``encounter_page.css``, written for this project, inlined;
nothing fetched, works from ``file://``) draws the water and the route network coloured by
DWC underneath, own ship and every target as hulls at the time the slider (or the play
button) shows, with their wakes, each target's predicted track at that time and its domain
(the distance own ship keeps), the CPA lines, and on hover the situation, the rule and the
verdict; a chart of own ship's DWC and its least distance to the targets against time is
linked to the slider. The data is embedded as JSON; its ``summary`` member is
``summary.json``.
"""

from __future__ import annotations

import html
import math
from typing import Any

import numpy as np
import shapely

from ..encounter.targets import Track
from ..encounter.verdict import Encounter
from ..field.axis import ridge_dwc
from ..network.graph import RouteNetwork
from ..ship import ShipProfile
from .embed import asset, embedded_json, page_script
from .report import _frame, _r, _ridge

#: Most frames on the page (the record is thinned evenly beyond it).
PAGE_FRAMES = 3000


def _none(a: np.ndarray, digits: int = 1) -> list[float | None]:
    """Numbers rounded, NaN as null (JSON has no NaN)."""
    return [None if not math.isfinite(v) else round(float(v), digits) for v in a]


def encounter_data(network: RouteNetwork, result: Encounter, ship: ShipProfile,
                   title: str, xi: float, real: Track | None = None,
                   held: dict[str, Any] | None = None) -> dict[str, Any]:
    """Everything the page draws (local metres, seconds, headings rad counter-clockwise
    from +x); the network's colours saturate at ``xi`` (m). ``real``: the real ship's
    track own ship sails (its times on the run's clock), drawn beside own ship's, with
    ``held``, the summary's ``real`` block."""
    ww = network.waterway
    rec = result.record
    t = np.asarray(rec.t, float)
    step = max(1, math.ceil(len(t) / PAGE_FRAMES))
    idx = np.unique(np.r_[np.arange(0, len(t), step), len(t) - 1])
    own = np.asarray(rec.own, float)[idx]
    dwc = ridge_dwc(network, own[:, :2], ww.clearance(own[:, 0], own[:, 1]))
    pts = [own[:, :2]]
    targets = []
    verdicts = {e.target: e for e in result.encounters}
    for k, tg in enumerate(result.targets):
        st = np.asarray(rec.targets[k], float).reshape(-1, 4)[idx]
        pts.append(st[np.isfinite(st[:, 0]), :2])
        e = verdicts.get(tg.name)
        channel = bool(e.channel) if e is not None else False
        entry: dict[str, Any] = {
            "name": tg.name, "length": tg.length, "beam": tg.beam,
            "x": _none(st[:, 0]), "y": _none(st[:, 1]), "h": _none(st[:, 2], 4),
            "v": _none(st[:, 3], 2),
            "domain": ship.margin if channel else result.safe_distance_m,
            "predictions": [[round(pt, 1), _r(xy[:, 0]), _r(xy[:, 1])]
                            for pt, xy in rec.predictions.get(tg.name, [])[::3]]}
        if e is not None:
            j = int(np.argmin(np.abs(np.asarray(rec.t) - e.t_cpa_s)))
            o, s = np.asarray(rec.own[j], float), np.asarray(rec.targets[k][j], float)
            entry.update({"situation": e.situation, "rule": e.rule, "verdict": e.verdict,
                          "cpa": round(e.cpa_m, 1), "t_cpa": round(e.t_cpa_s, 1),
                          "passing": e.passing_side, "crossed": e.crossed,
                          "cpa_line": [round(float(o[0]), 1), round(float(o[1]), 1),
                                       round(float(s[0]), 1), round(float(s[1]), 1)]})
        targets.append(entry)
    if real is not None:
        pts.append(real.xy)
    allp = np.vstack([p for p in pts if len(p)])
    pad = max(4.0 * ship.length, 0.05 * float(np.ptp(allp, axis=0).max()))
    bounds = [float(allp[:, 0].min() - pad), float(allp[:, 1].min() - pad),
              float(allp[:, 0].max() + pad), float(allp[:, 1].max() + pad)]
    box = (bounds[0] - pad, bounds[1] - pad, bounds[2] + pad, bounds[3] + pad)
    window = shapely.box(*box)
    water = []
    for part in ww.parts():
        if not part.intersects(window):
            continue
        clip = part.intersection(window)
        for poly in shapely.get_parts(clip):
            if poly.geom_type != "Polygon":
                continue
            water.append([[v for xy in np.round(np.asarray(r.coords), 1) for v in map(float, xy)]
                          for r in [poly.exterior, *poly.interiors]])
    return {"title": title, "crs": ww.epsg, "bounds": bounds, **_frame(network),
            "water": water, "ridge": _ridge(network), "xi": float(xi),
            "t": _r(t[idx]), "own": {"x": _r(own[:, 0]), "y": _r(own[:, 1]),
                                     "h": _r(own[:, 2], 4), "v": _r(own[:, 3], 2),
                                     "length": ship.length, "beam": ship.beam,
                                     "dwc": _r(dwc, 1)},
            "planned": {"x": _r(result.planned[:, 0]), "y": _r(result.planned[:, 1])},
            "targets": targets, "summary": {**result.to_json(),
                                            **({"real": held} if held else {})},
            **({"real": {"t": _r(real.t), "x": _r(real.xy[:, 0]), "y": _r(real.xy[:, 1])}}
               if real is not None else {})}


def encounter_page(data: dict[str, Any]) -> str:
    """The page's HTML: template, inlined style and script, and the embedded data."""
    s = data["summary"]
    rows = "".join(
        f"<tr><td>{html.escape(e['target'])}</td><td>{html.escape(e['situation'])}</td>"
        f"<td>{e['cpa_m']:.0f}</td><td>{html.escape(e['passing_side'])}</td>"
        f"<td>{html.escape(e['verdict'])}</td></tr>" for e in s["encounters"])
    arrival = (f"arrived after {s['arrival_s'] / 60:.1f} min" if s["arrived"]
               else f"did not arrive: {s.get('reason', s['status'])}")
    least = s["min_distance_m"]
    least_text = "no target on the scene" if least is None else f"{least:.0f} m"
    past = s.get("min_distance_past_ends_m")
    if least is not None and past != least:
        least_text += (" (no ship nearer than at the passage's ends)" if past is None
                       else f" ({past:.0f} m past the passage's ends)")
    real = s.get("real")
    real_text = "" if not real else (
        f"<p>Real ship {html.escape(str(real['mmsi']))} (green, dashed; its hull where it "
        f"was at the slider's time): passage {real['passage_s'] / 60:.1f} min, "
        f"{real['path_length_m'] / 1000:.2f} km, least hull distance "
        + ("-" if real["min_distance_m"] is None else f"{real['min_distance_m']:.0f} m")
        + f"; own ship's track lies {real['lateral_offset_m']['median']:.0f} m (median), "
        f"{real['lateral_offset_m']['max']:.0f} m (most) off it; own ship left along the real "
        f"track over {real['departed_along_track_m']:.0f} m and arrived along it over "
        f"{real['arrived_along_track_m']:.0f} m.</p>")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>GARSA encounter: {html.escape(data['title'])}</title>
<style>{asset('report_page.css')}{asset('encounter_page.css')}</style></head><body>
<header><h1>GARSA encounter: {html.escape(data['title'])}</h1>
<p>{html.escape(data['crs'])}; follower {html.escape(s['follower'])}; least hull distance
{least_text} (safe distance {s['safe_distance_m']:g} m); {html.escape(arrival)}.
Not for navigation.</p>{real_text}</header>
<main>
<section id="mapbox" aria-label="map">
<div class="tools"><button type="button" id="play" aria-pressed="false">play</button>
<input type="range" id="time" min="0" max="{len(data['t']) - 1}" value="0" step="1"
 aria-label="time">
<span id="clock">t = 0 s</span>
<button type="button" id="zoom-in" aria-label="zoom in">+</button>
<button type="button" id="zoom-out" aria-label="zoom out">&minus;</button>
<button type="button" id="zoom-reset">reset</button>
<label><input type="checkbox" id="layer-ridge" checked> network (DWC)</label>
<label><input type="checkbox" id="layer-pred" checked> predictions</label>
<label><input type="checkbox" id="layer-domain" checked> domains</label></div>
<canvas id="map" tabindex="0" aria-label="map: drag to pan, wheel to zoom, hover a ship">
</canvas><div id="tip" role="status"></div>
<p class="note">Cursor: <span id="cursor">-</span>. Own ship blue, targets orange (red
where a rule was broken); dashed: the CPA lines of the ships own ship met; rings: the
distance own ship keeps.</p>
<h2>Own ship's DWC and least distance to a target (m) against time</h2>
<canvas id="timeline" aria-label="DWC and distance against time"></canvas>
</section>
<section aria-label="encounters">
<h2>Encounters</h2>
<table id="encounters"><thead><tr><th>target</th><th>situation</th><th>CPA (m)</th>
<th>side</th><th>verdict</th></tr></thead><tbody>{rows}</tbody></table>
<p class="note" id="readout">-</p>
</section></main>
<script type="application/json" id="garsa-data">{embedded_json(data)}</script>
{page_script('encounter_page.js')}
</body></html>
"""
