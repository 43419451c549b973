"""``garsa-ompl report``: one self-contained, offline, interactive HTML page.

The page (``report_page.js`` and ``report_page.css``, written for this project, inlined; no
library, nothing fetched at view time, works from ``file://``) shows the water and the route
network coloured by DWC with pan, zoom and a scale bar; every candidate route with its SPI,
min/mean DWC, length and Pareto mark, the selected one's W(s) profile linked to the map; the
planned path (GARSA + RRT* + ruckig) beside grid A* and plain RRT*, all scored by the one
evaluator, and the trajectory's speed profile; for charts, the ship's draft and UKC and the
refused areas with their reasons as a layer; traffic lanes (with their direction) and
separation zones as another, each hover naming its rule. The data behind it is embedded as JSON
(``<script id="garsa-data">``); its ``assessment`` member is the ``assess --json`` document.
"""

from __future__ import annotations

import contextlib
import html
import math
from collections.abc import Callable
from contextlib import AbstractContextManager
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from ..baselines import dwa_follow, plain_baseline, plain_resolution
from ..baselines.grid_astar import Window, bounded_astar
from ..errors import GarsaError, ParameterError
from ..evaluation.evaluate import evaluate_path
from ..geometric import PlanRequest, plan_request
from ..io import write_text
from ..io.records import assessment_json
from ..network.graph import RouteNetwork
from ..network.routes import Assessment, assess
from ..network.spi import spi_text
from ..polyline import arc_length, resample
from ..ship import DEFAULT_XI_M, ShipProfile
from ..trajectory import follow_path, verify
from ..water.traffic import LANE
from .embed import asset, embedded_json, page_script

#: Most ridge samples put on the page (spacing grows beyond it; the hover reads the nearest).
PAGE_RIDGE_SAMPLES = 60_000
#: Most points of a route's polyline, and bins of its W(s) profile (each bin keeps its minimum).
ROUTE_POINTS = 4_000
PROFILE_BINS = 1_500
PATH_COLOURS = {"GARSA + RRT* + ruckig": "#7b2cbf", "RRT* (length)": "#c2185b",
                "A* (grid)": "#5d4037"}


def _r(a: Any, digits: int = 1) -> list[float]:
    return [float(v) for v in np.round(np.asarray(a, float), digits)]


def _thin(n: int, most: int, keep: list[int]) -> np.ndarray:
    """Indices 0 .. n-1 thinned to about ``most``, always with the ends and ``keep``."""
    step = max(1, math.ceil(n / most))
    idx = set(range(0, n, step)) | {0, n - 1} | {k for k in keep if 0 <= k < n}
    return np.array(sorted(idx), dtype=np.int64)


def _ridge(network: RouteNetwork) -> dict[str, Any]:
    total = network.length_m
    spacing = max(network.ds, total / PAGE_RIDGE_SAMPLES)
    xs, ys, ws, brk = [], [], [], []
    n = 0
    for _, _, pw in network.graph.edges(data="pathway"):
        s = pw.s
        keep = [0, len(s) - 1, int(np.argmin(pw.width))]
        idx = _thin(len(s), max(2, int(s[-1] / spacing) + 1), keep)
        brk.append(n)
        xs += _r(pw.xy[idx, 0])
        ys += _r(pw.xy[idx, 1])
        ws += _r(pw.width[idx], 2)
        n += len(idx)
    return {"x": xs, "y": ys, "w": ws, "brk": brk, "spacing_m": round(spacing, 3)}


def _route(route: Any, rank: int, dominated: bool, variants: int) -> dict[str, Any]:
    s = route.s
    idx = _thin(len(s), ROUTE_POINTS, [int(np.argmin(route.width))])
    ps, pw = route.profile()
    bins = np.array_split(np.arange(len(ps)), min(PROFILE_BINS, len(ps)))
    return {"rank": rank, "spi": spi_text(route.spi), "min": round(route.min_dwc, 2),
            "mean": round(route.mean_dwc, 2), "length": round(route.length, 1),
            "dominated": dominated, "variants": variants,
            "x": _r(route.xy[idx, 0]), "y": _r(route.xy[idx, 1]), "s": _r(s[idx]),
            "w": _r(route.width[idx], 2),
            "ps": _r([float(ps[b].mean()) for b in bins]),
            "pw": _r([float(pw[b].min()) for b in bins], 2)}


#: The page's lon/lat grid: refined until bilinear interpolation between its nodes is
#: within this many metres of the map CRS's own inverse (checked at every cell's centre and
#: edge midpoints, and at random points), at most FRAME_MAX_CELLS cells a side.
FRAME_TOLERANCE_M = 0.5
FRAME_MAX_CELLS = 512


def lonlat_grid(waterway: Any, cells: int) -> dict[str, Any]:
    """Lon/lat (degrees) of the map CRS at the nodes of a ``cells`` x ``cells`` grid over the
    water's bounds (local m): what the page interpolates bilinearly."""
    xmin, ymin, xmax, ymax = waterway.water.bounds
    xs, ys = np.linspace(xmin, xmax, cells + 1), np.linspace(ymin, ymax, cells + 1)
    gx, gy = np.meshgrid(xs, ys)
    mapped = waterway.to_map(np.column_stack([gx.ravel(), gy.ravel()]))
    return {"x0": float(xmin), "y0": float(ymin), "dx": float(xs[1] - xs[0]) or 1.0,
            "dy": float(ys[1] - ys[0]) or 1.0, "n": cells,
            "lon": [round(float(v), 9) for v in mapped[:, 0]],
            "lat": [round(float(v), 9) for v in mapped[:, 1]]}


def interpolate_lonlat(grid: dict[str, Any], xy: np.ndarray) -> np.ndarray:
    """Lon/lat (degrees) the page shows at local points ``xy`` (m): the bilinear
    interpolation of :func:`lonlat_grid`, the same arithmetic as the page's script."""
    n = grid["n"]
    lon = np.asarray(grid["lon"]).reshape(n + 1, n + 1)
    lat = np.asarray(grid["lat"]).reshape(n + 1, n + 1)
    fx = (xy[:, 0] - grid["x0"]) / grid["dx"]  # off the chart: extrapolated
    fy = (xy[:, 1] - grid["y0"]) / grid["dy"]
    i = np.clip(np.floor(fx), 0, n - 1).astype(int)
    j = np.clip(np.floor(fy), 0, n - 1).astype(int)
    tx, ty = fx - i, fy - j
    out = []
    for v in (lon, lat):
        a, b, c, d = v[j, i], v[j, i + 1], v[j + 1, i], v[j + 1, i + 1]
        out.append((a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty)
    return np.column_stack(out)


def lonlat_error_m(waterway: Any, grid: dict[str, Any], xy: np.ndarray) -> float:
    """The largest distance (m) between local points ``xy`` and where the page's lon/lat for
    them lies (mapped back by the CRS's own transform)."""
    back = waterway.to_local(interpolate_lonlat(grid, xy))
    return float(np.hypot(*(back - xy).T).max())


def _check_points(grid: dict[str, Any], rng: np.random.Generator) -> np.ndarray:
    n, x0, y0, dx, dy = grid["n"], grid["x0"], grid["y0"], grid["dx"], grid["dy"]
    k = np.arange(n)
    cx, cy = np.meshgrid(x0 + (k + 0.5) * dx, y0 + (k + 0.5) * dy)  # cell centres
    ex, ey = np.meshgrid(x0 + (k + 0.5) * dx, y0 + k * dy)  # bottom edge midpoints
    fx, fy = np.meshgrid(x0 + k * dx, y0 + (k + 0.5) * dy)  # left edge midpoints
    pts = [np.column_stack([a.ravel(), b.ravel()]) for a, b in ((cx, cy), (ex, ey), (fx, fy))]
    pts.append(np.column_stack([x0 + rng.random(2000) * n * dx, y0 + rng.random(2000) * n * dy]))
    return np.vstack(pts)


def _frame(network: RouteNetwork) -> dict[str, Any]:
    """How the page turns local metres into the map's coordinates: for geographic maps a
    lon/lat grid fine enough that its bilinear interpolation is within FRAME_TOLERANCE_M of
    the CRS's inverse (its measured largest error in m), else km of the map's own metres."""
    ww = network.waterway
    xmin, ymin, xmax, ymax = ww.water.bounds
    if ww.map_crs.is_geographic:
        rng = np.random.default_rng(0)
        cells, err = 8, math.inf
        while True:
            grid = lonlat_grid(ww, cells)
            err = lonlat_error_m(ww, grid, _check_points(grid, rng))
            if err <= FRAME_TOLERANCE_M or cells >= FRAME_MAX_CELLS:
                break
            cells *= 2
        return {"lonlat": grid, "offset": [0.0, 0.0], "fit_error_m": round(err, 3)}
    gx, gy = np.meshgrid(np.linspace(xmin, xmax, 7), np.linspace(ymin, ymax, 7))
    local = np.column_stack([gx.ravel(), gy.ravel()])
    offset = (ww.to_map(local) - local).mean(axis=0)
    return {"lonlat": None, "offset": [float(offset[0]), float(offset[1])],
            "fit_error_m": round(float(np.abs(ww.to_map(local) - local - offset).max()), 2)}


def page_data(network: RouteNetwork, assessment: Assessment, start: tuple[float, float],
              goal: tuple[float, float], paths: dict[str, tuple[np.ndarray, Any]] | None = None,
              trajectory: Any = None, ship: ShipProfile | None = None) -> dict[str, Any]:
    """Everything the page draws (local metres), with the ``assess --json`` document.

    ``paths`` maps a name to (xy in m, its :class:`~garsa_ompl.evaluation.evaluate.PathMetrics`)."""
    ww = network.waterway
    water = []
    for part in ww.parts():
        rings = [part.exterior, *part.interiors]
        water.append([[v for xy in np.round(np.asarray(r.coords), 1) for v in map(float, xy)]
                      for r in rings])
    routes = [_route(r, i + 1, bool(assessment.dominated[i]) if assessment.dominated else False,
                     int(assessment.variants[i]) if assessment.variants else 1)
              for i, r in enumerate(assessment.routes)]
    page_paths = []
    for name, (xy, m) in (paths or {}).items():
        # the clearance along the path every ~2 m, each of at most PROFILE_BINS bins its min
        length = float(arc_length(np.asarray(xy, float))[-1])
        at = np.linspace(0.0, length, max(2, int(length / 2.0) + 1))
        pts = resample(np.asarray(xy, float), len(at))
        c = ww.clearance(pts[:, 0], pts[:, 1])
        bins = np.array_split(np.arange(len(at)), min(PROFILE_BINS, len(at)))
        colour = PATH_COLOURS.get(name, PATH_COLOURS["GARSA + RRT* + ruckig"]
                                  if name.startswith("GARSA") else "#333")
        page_paths.append({"name": name, "colour": colour,
                           "x": _r(xy[:, 0]), "y": _r(xy[:, 1]),
                           "cs": _r([float(at[b].mean()) for b in bins]),
                           "cc": _r([float(c[b].min()) for b in bins], 2),
                           "length": round(m.length_m, 1),
                           "min_clearance": round(m.min_clearance_m, 2),
                           "min_dwc": round(m.min_dwc_m, 2), "spi": spi_text(m.spi),
                           "clearance_spi": spi_text(m.clearance_spi)})
    traj = None
    if trajectory is not None:
        t = np.asarray(trajectory.t)
        idx = _thin(len(t), 3000, [])
        traj = {"t": _r(t[idx]), "v": _r(np.asarray(trajectory.speed)[idx], 3),
                "duration": round(float(trajectory.duration), 1)}
    refused = []
    chart = ww.chart
    if chart is not None:
        for area, why in chart.refused_areas(ww.water):
            for poly in shapely.get_parts(area):
                if poly.geom_type != "Polygon" or poly.area < 1.0:
                    continue
                refused.append({"why": why, "rings": [
                    [v for xy in np.round(np.asarray(r.coords), 1) for v in map(float, xy)]
                    for r in [poly.exterior, *poly.interiors]]})
    traffic = []
    for area in ww.traffic_rules.areas:
        c = area.geometry.representative_point()  # where its direction arrow goes
        for poly in shapely.get_parts(area.geometry):
            traffic.append({"why": f"{area.label()}: {ww.traffic_rules.rule_of(area)}",
                            "lane": area.kind == LANE, "d": round(area.direction, 4),
                            "c": [round(c.x, 1), round(c.y, 1)], "rings": [
                                [v for xy in np.round(np.asarray(r.coords), 1)
                                 for v in map(float, xy)]
                                for r in [poly.exterior, *poly.interiors]]})
    doc = assessment_json(network, assessment)
    return {"title": ww.name, "crs": ww.epsg, "xi": assessment.xi,
            "bounds": [float(v) for v in ww.water.bounds],
            **_frame(network), "water": water, "ridge": _ridge(network), "routes": routes,
            "paths": page_paths, "trajectory": traj, "refused": refused, "traffic": traffic,
            "start": [float(start[0]), float(start[1])], "goal": [float(goal[0]), float(goal[1])],
            "ship": None if ship is None else {"beam": ship.beam, "margin": ship.margin,
                                               "draft": ship.draft, "ukc": ship.ukc,
                                               "air_draft": ship.air_draft,
                                               "air_margin": ship.air_margin},
            "chart": ww.explain is not None, "assessment": doc}


def render_page(data: dict[str, Any]) -> str:
    """The page's HTML: template, inlined style and script, and the embedded data."""
    payload = embedded_json(data)
    rows = "".join(
        f'<tr><td><button type="button" aria-pressed="false">Route {r["rank"]}'
        f'{" *" if r["dominated"] else ""}</button></td><td>{r["spi"]}</td>'
        f'<td>{r["min"]:.1f}</td><td>{r["mean"]:.0f}</td><td>{r["length"] / 1000:.2f}</td></tr>'
        for r in data["routes"])
    paths = "".join(
        f'<tr><td><span style="color:{p["colour"]}">&#9632;</span> {html.escape(p["name"])}'
        f'</td><td>{p["length"] / 1000:.2f}</td><td>{p["min_clearance"]:.1f}</td>'
        f'<td>{p["min_dwc"]:.1f}</td><td>{p["clearance_spi"]}</td></tr>' for p in data["paths"])
    paths += "".join(
        f'<tr><td>{html.escape(name)}</td><td colspan="4">no path: {html.escape(why)}</td></tr>'
        for name, why in data.get("missing", {}).items())
    how = "".join(f"<li>{html.escape(p['name'])}: {html.escape(p['how'])}</li>"
                  for p in data["paths"] if p.get("how"))
    ship = data["ship"] or {}
    chart = ""
    if data["chart"]:
        air = ship.get("air_draft")
        air_text = (f", air draft {air} m + {ship.get('air_margin')} m" if air is not None
                    else ", no air draft given (overhead structures not checked)")
        chart = (f" Chart: draft {ship.get('draft')} m, UKC {ship.get('ukc')} m{air_text}; "
                 f"{len(data['refused'])} refused areas (layer).")
    refused_box = ('<label><input type="checkbox" id="layer-refused"> refused areas</label>'
                   if data["refused"] else "")
    if data.get("traffic"):
        refused_box += ('<label><input type="checkbox" id="layer-traffic" checked> traffic '
                        'lanes</label>')
    fit = (f"lon/lat within {data['fit_error_m']:g} m of the map's own inverse projection"
           if data["lonlat"] else "map coordinates in km")
    speed = ('<h2>Speed along the trajectory (m/s against time)</h2><canvas id="speed"></canvas>'
             if data["trajectory"] else "")
    if data["paths"]:
        speed = ('<h2>Clearance along the paths (m against distance)</h2>'
                 '<canvas id="clearance" aria-label="clearance along the paths"></canvas>' + speed)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>GARSA routes: {html.escape(data['title'])}</title>
<style>{asset('report_page.css')}</style></head><body>
<header><h1>GARSA route assessment: {html.escape(data['title'])}</h1>
<p>{html.escape(data['crs'])}; xi = {data['xi']:g} m; ship beam {ship.get('beam', '-')} m,
margin {ship.get('margin', '-')} m.{html.escape(chart)} Not for navigation.</p></header>
<main>
<section id="mapbox" aria-label="map">
<div class="tools"><button type="button" id="zoom-in" aria-label="zoom in">+</button>
<button type="button" id="zoom-out" aria-label="zoom out">&minus;</button>
<button type="button" id="zoom-reset">reset</button>
<label><input type="checkbox" id="layer-water" checked> water</label>
<label><input type="checkbox" id="layer-ridge" checked> network</label>
<label><input type="checkbox" id="layer-routes" checked> routes</label>
<label><input type="checkbox" id="layer-paths" checked> paths</label>{refused_box}
<span id="legend">DWC 0 <canvas id="legend-bar"></canvas> &ge; {data['xi']:g} m</span></div>
<canvas id="map" tabindex="0" aria-label="map: drag or arrow keys to pan, wheel or +/- to zoom">
</canvas><div id="tip" role="status"></div>
<p class="note">Cursor: <span id="cursor">-</span> ({fit}). Widths are lower bounds
(within the network's tolerance of the truth).</p>
<h2 id="profile-title">W(s)</h2><canvas id="profile" aria-label="W(s) profile"></canvas>
<p class="note" id="profile-read">Hover the profile to find the place on the map.</p>
{speed}
</section>
<section aria-label="routes">
<h2>Candidate routes (best first; * dominated)</h2>
<table id="routes"><thead><tr><th>route</th><th>SPI</th><th>min DWC (m)</th>
<th>mean DWC (m)</th><th>km</th></tr></thead><tbody>{rows}</tbody></table>
<h2 style="margin-top:1em">Paths (one evaluator)</h2>
<table id="paths"><thead><tr><th>method</th><th>km</th><th>min clear. (m)</th>
<th>min DWC (m)</th><th>clear. SPI</th></tr></thead><tbody>{paths}</tbody></table>
<ul class="note" id="path-how">{how}</ul>
</section></main>
<script type="application/json" id="garsa-data">{payload}</script>
{page_script('report_page.js')}
</body></html>
"""


#: The plain RRT* baseline's budget goes on until its first solution, up to this many
#: iterations (a 40 km chart passage needs some 20,000: about a second of solving).
PLAIN_MAX_ITERATIONS = 200_000
#: A stage timer: ``with stages("name"): ...`` (the CLI's, printing progress and timings).
StageTimer = Callable[[str], AbstractContextManager[Any]]


def _no_stages(name: str) -> AbstractContextManager[Any]:
    return contextlib.nullcontext()


def write_report(network: RouteNetwork, start: tuple[float, float], goal: tuple[float, float],
                 out_dir: str | Path, ship: ShipProfile | None = None, xi: float = DEFAULT_XI_M,
                 iterations: int = 1500, request: PlanRequest | None = None,
                 follower: str = "ruckig", dt: float = 1.0,
                 stages: StageTimer | None = None) -> Path:
    """Assess, plan (GARSA + the request's planner + ``follower``: "ruckig", or the paper's
    "dwa" baseline, sampled every ``dt`` s), plan the plain RRT* baseline on the same budget
    and grid A*, both in the window round the passage at a resolution within their node
    budgets, and write ``index.html`` to ``out_dir`` (start and goal in local m, xi in m);
    ``request`` is the plan as ``plan`` would make it (default: RRT* for ``iterations``);
    ``stages`` times each stage; returns the page's path."""
    if request is None:
        request = PlanRequest(start, goal, ship or ShipProfile(), iterations=iterations, xi=xi)
    if follower not in ("ruckig", "dwa"):
        raise ParameterError(f"follower must be ruckig or dwa, got {follower!r}")
    stage = stages or _no_stages
    ship, xi = request.ship, request.xi
    out = Path(out_dir)
    ww = network.waterway
    with stage("assess"):
        result = assess(network, start, goal, xi=xi, ship=ship,
                        max_detour=request.max_detour)
    with stage("plan"):
        planned = plan_request(network, request)
    with stage("trajectory"):
        if follower == "ruckig":
            _, traj = follow_path(network, planned.xy, ship, xi=xi, dt=dt)
        else:
            assert planned.field is not None  # every plan keeps the field it planned on
            traj = dwa_follow(planned.route.xy, planned.field, ship, dt=dt).trajectory
        verify(traj, ship, ww)
    label = {"RRTstar": "RRT*", "GARSA": "route"}.get(request.planner, request.planner)
    name = f"GARSA + {label} + {follower}"
    paths: dict[str, np.ndarray] = {name: traj.xy}
    how: dict[str, str] = {name: f"{request.planner}, {_budget(request)}"}
    missing: dict[str, str] = {}
    # the baselines plan where the passage is: the ellipse round start and goal that holds
    # the GARSA route and path; one that finds nothing is reported, not fatal
    window = Window.of_passage(start, goal, [planned.route.xy, planned.xy])
    with stage("RRT* baseline"):
        try:
            ellipse = window.polygon()
            area = float(shapely.intersection(ww.water, ellipse).area)
            assert planned.field is not None
            spare = min(float(ww.clearance(*p)) for p in (start, goal)) - ship.min_clearance
            res = plain_resolution(area, planned.field.res, 0.9 * spare)
            plain = plan_request(network, plain_baseline(request, ellipse, res,
                                                         PLAIN_MAX_ITERATIONS))
            paths["RRT* (length)"] = plain.xy
            checks = int((plain.timings or {}).get("checks", 0))
            how["RRT* (length)"] = (f"OMPL RRT*, path length, {_budget(request)} (extended "
                                    f"until its first solution: {checks:,} iterations ran), "
                                    f"{res:.3g} m field in the {window.text()}")
        except GarsaError as exc:
            missing["RRT* (length)"] = str(exc)
    with stage("A* baseline"):
        try:
            grid = bounded_astar(ww, start, goal, window, ship.min_clearance,
                                 planned.route.min_dwc)
            paths["A* (grid)"] = grid.xy
            how["A* (grid)"] = grid.text()
        except GarsaError as exc:
            missing["A* (grid)"] = str(exc)
    with stage("score"):
        scored = {k: (np.asarray(xy, float), evaluate_path(network, xy, xi=xi, ds=network.ds))
                  for k, xy in paths.items()}
    with stage("page"):
        data = page_data(network, result, start, goal, scored, traj, ship)
        data["missing"] = missing
        for p in data["paths"]:
            p["how"] = how.get(p["name"], "")
        out.mkdir(exist_ok=True)  # its parent must exist (the CLI says so up front)
        index = out / "index.html"
        write_text(index, render_page(data))
    return index


def _budget(request: PlanRequest) -> str:
    its = request.iterations
    if its is None:
        return f"{request.solve_limit:g} s"
    return f"{its} iterations" + ("" if request.solve_limit >= 600 else
                                  f" or {request.solve_limit:g} s")


__all__ = ["page_data", "render_page", "write_report"]
