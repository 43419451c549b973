"""``garsa-ompl fleet``'s page: one self-contained, offline HTML file (``fleet_page.js``,
``report_page.css`` and ``fleet_page.css`` inlined; nothing fetched, works from ``file://``).

For each ship class a reachability matrix of its places (colour: the best route's SPI, grey
where the class cannot make the pair; hover: the row, its limit in words and where), and a
map of the class's water with the places, the limits of the class and, on hover, the pair's
route. The data behind it is embedded as JSON (``<script id="garsa-fleet">``): the rows of
``access.json``.
"""

from __future__ import annotations

import html
from typing import Any

from ..network.spi import spi_text
from .embed import asset, embedded_json, page_script

#: Rows whose routes the page embeds at most (each about 0.9 kB): past it the map shows the
#: limits and places only, and the routes are in access.json.
PAGE_ROUTES_MAX = 20_000


def fleet_page(doc: dict[str, Any]) -> str:
    """The page's HTML for an ``access.json`` document (see :mod:`garsa_ompl.app.cli`)."""
    routes = len(doc["rows"]) <= PAGE_ROUTES_MAX
    page_doc = doc if routes else {**doc, "rows": [{k: v for k, v in r.items()
                                                     if k != "geometry"} for r in doc["rows"]]}
    payload = embedded_json(page_doc)
    classes = doc["classes"]
    buttons = "".join(f'<button type="button" aria-pressed="{"true" if k == 0 else "false"}" '
                      f'data-class="{k}">{html.escape(c["name"])}</button>'
                      for k, c in enumerate(classes))
    rows = []
    for c in classes:
        made = [r for r in doc["rows"] if r["ship"] == c["name"] and r["reachable"]]
        total = sum(1 for r in doc["rows"] if r["ship"] == c["name"])
        spis = [r["spi"] for r in made if r["spi"] is not None]
        best = spi_text(float("inf") if "inf" in spis else max(spis, default=float("nan"))
                        ) if spis else "-"
        rows.append(f"<tr><td>{html.escape(c['name'])}</td><td>{c['draft']:g}</td>"
                    f"<td>{c['beam']:g}</td><td>{len(made)} / {total}</td><td>{best}</td></tr>")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>GARSA fleet study: {html.escape(doc['title'])}</title>
<style>{asset('report_page.css')}{asset('fleet_page.css')}</style></head><body>
<header><h1>GARSA fleet study: {html.escape(doc['title'])}</h1>
<p>{len(classes)} ship classes, {len(doc['places'])} places, xi {html.escape(str(doc['xi']))};
{html.escape(doc['crs'])}. Not for navigation.</p></header>
<main>
<section aria-label="reachability">
<div class="tools" id="classes" role="group" aria-label="ship class">{buttons}</div>
<h2 id="matrix-title">Reachability</h2>
<canvas id="matrix" tabindex="0" aria-label="reachability matrix: origin rows, destination
columns"></canvas><div id="tip" role="status"></div>
<p class="note" id="matrix-read">Hover a cell: the pair, its best route and what limits it.
Colour: SPI (dark: narrow, bright: every section at least xi); grey: not reachable.</p>
<h2>Map of the class's water, places and limits{'' if routes else
 ' (routes: too many to embed; they are in access.json)'}</h2>
<canvas id="fleetmap" aria-label="map of the places and limits"></canvas>
</section>
<section aria-label="classes">
<h2>Classes</h2>
<table id="class-table"><thead><tr><th>class</th><th>draft (m)</th><th>beam (m)</th>
<th>pairs made</th><th>best SPI</th></tr></thead><tbody>{''.join(rows)}</tbody></table>
<p class="note">Each row of access.csv is what <code>garsa-ompl assess</code> reports for
that ship and pair: the best-ranked route the class fits.</p>
</section></main>
<script type="application/json" id="garsa-fleet">{payload}</script>
{page_script('fleet_page.js')}
</body></html>
"""


__all__ = ["fleet_page"]
