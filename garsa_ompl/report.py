"""A self-contained offline HTML report: pictures embedded, no external URL, no script.

It holds the network heat map with the ranked routes and their W(s), the Table-I-like ranking,
a comparison of GARSA's planned path with grid A* and plain RRT* (path length), all scored by
the one evaluator, and the speed and turn-rate profile of the ruckig trajectory.
"""

from __future__ import annotations

import base64
import html
import tempfile
from pathlib import Path

from .baselines import astar, rasterise
from .evaluate import PathMetrics, evaluate_path
from .geometric import plan
from .io import write_text
from .network import RouteNetwork
from .routes import assess
from .ship import ShipProfile
from .spi import DEFAULT_XI_M, spi_text
from .trajectory import follow_path, verify


def _img(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(path.stem)}" src="data:image/png;base64,{data}">'


def write_report(network: RouteNetwork, start: tuple[float, float], goal: tuple[float, float],
                 out_dir: str | Path, ship: ShipProfile | None = None, xi: float = DEFAULT_XI_M,
                 iterations: int = 1500) -> Path:
    """Write ``index.html`` (and the PNGs it embeds) to ``out_dir``; returns the HTML path."""
    from .plot import plot_assessment, plot_comparison, plot_trajectory

    ship = ship or ShipProfile()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ww = network.waterway
    result = assess(network, start, goal, xi=xi)
    planned = plan(network, start, goal, ship=ship, iterations=iterations, xi=xi)
    plain = plan(network, start, goal, ship=ship, iterations=iterations, xi=xi,
                 objective="length", corridor=False)
    grid = rasterise(ww, 5.0, min_clearance=ship.min_clearance)
    a_star = astar(grid, start, goal)
    _, traj = follow_path(network, planned.xy, ship, xi=xi)
    problems = verify(traj, ship, ww)
    paths = {"A* (grid)": a_star, "RRT* (length)": plain.xy, "GARSA + RRT* + ruckig": traj.xy}
    with tempfile.TemporaryDirectory(dir=out) as tmp:
        pics = [plot_assessment(network, result, Path(tmp) / "network.png"),
                plot_comparison(network, paths, Path(tmp) / "compare.png"),
                plot_trajectory(traj, Path(tmp) / "trajectory.png")]
        imgs = [_img(p) for p in pics]
    ranking = "".join(
        f"<tr><td>{i + 1}</td><td>{r.mean_dwc:.0f}</td><td>{r.min_dwc:.0f}</td>"
        f"<td>{r.length:.0f}</td><td>{spi_text(r.spi)}</td></tr>"
        for i, r in enumerate(result.routes))
    scored: dict[str, PathMetrics] = {name: evaluate_path(network, xy, xi=xi, ds=network.ds)
                                      for name, xy in paths.items()}
    compare = "".join(
        f"<tr><td>{html.escape(n)}</td><td>{m.length_m:.0f}</td><td>{m.min_clearance_m:.1f}</td>"
        f"<td>{m.min_dwc_m:.1f}</td><td>{m.mean_dwc_m:.0f}</td><td>{spi_text(m.spi)}</td>"
        f"<td>{m.heading_changes}</td></tr>" for n, m in scored.items())
    doc = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>GARSA report: {html.escape(ww.name)}</title>
<style>
body {{ font-family: sans-serif; margin: 2em auto; max-width: 1200px; color: #222; }}
table {{ border-collapse: collapse; margin: 1em 0; }}
td, th {{ border: 1px solid #bbb; padding: 4px 10px; text-align: right; }}
th {{ background: #eef3f8; }} img {{ max-width: 100%; }}
</style></head><body>
<h1>GARSA route assessment: {html.escape(ww.name)}</h1>
<p>Map CRS {html.escape(ww.epsg)}; xi = {xi:g} m; ship beam {ship.beam:g} m, minimum clearance
{ship.min_clearance:g} m. Network: {network.count('junction')} junctions,
{network.count('dead_end')} dead ends, {network.graph.number_of_edges()} pathways.
Not for navigation.</p>
<h2>Route network and candidate routes</h2>{imgs[0]}
<h2>Ranking (Table I)</h2>
<table><tr><th>route</th><th>mean DWC (m)</th><th>min DWC (m)</th><th>length (m)</th>
<th>SPI</th></tr>{ranking}</table>
<h2>Paths compared (one evaluator)</h2>{imgs[1]}
<table><tr><th>method</th><th>length (m)</th><th>min clearance (m)</th><th>min DWC (m)</th>
<th>mean DWC (m)</th><th>SPI</th><th>heading changes</th></tr>{compare}</table>
<h2>Trajectory (ruckig)</h2>
<p>Travel time {traj.duration:.0f} s; {len(problems)} limit violations.</p>{imgs[2]}
</body></html>
"""
    index = out / "index.html"
    write_text(index, doc)
    return index
