"""The fleet page at study scale: a synthetic study of 400 places and 2 classes (159,600 rows)
rendered and hovered in headless Chromium (Debian's /usr/bin/chromium, Playwright).

    python benchmarks/bench_fleet_page.py    # page size, load time, hover median and max (ms)
"""

from __future__ import annotations

import random
import tempfile
import time
from pathlib import Path

from garsa_ompl.app.fleet_page import fleet_page

N_PLACES = 400
HOVER = """() => {
  const L = garsaFleet.layout, out = [];
  const ctx = document.getElementById('matrix').getContext('2d');
  for (let k = 0; k < 30; k++) {
    const t = performance.now();
    garsaFleet.hover(L.x0 + (k * 37 % 400 + 0.5) * L.cell, L.y0 + (k * 91 % 400 + 0.5) * L.cell);
    ctx.getImageData(0, 0, 1, 1);
    out.push(performance.now() - t);
  }
  out.sort((a, b) => a - b);
  return [out[15], out[29]];
}"""


def study(n: int = N_PLACES) -> dict:
    """A study document of ``n`` random places near Tacoma and two classes."""
    rng = random.Random(1)
    places = [{"name": f"place {k}", "x": -122.5 + rng.random() * 0.2,
               "y": 47.2 + rng.random() * 0.1, "source": ""} for k in range(n)]
    rows = []
    for c in ("a", "b"):
        for i in range(n):
            for j in range(i + 1, n):
                ok = rng.random() < 0.6
                a, b = places[i], places[j]
                rows.append({
                    "ship": c, "origin": a["name"], "destination": b["name"], "reachable": ok,
                    "spi": round(rng.random() * 50, 3) if ok else None,
                    "min_dwc_m": 30.0 if ok else None, "mean_dwc_m": 50.0 if ok else None,
                    "length_m": 5000.0 if ok else None, "min_depth_m": 9.0,
                    "lowest_overhead_m": None, "limit": "width 30 m: the shore",
                    "limit_lon": a["x"], "limit_lat": a["y"], "route_rank": 1 if ok else None,
                    "geometry": [[a["x"], a["y"]], [b["x"], b["y"]]] if ok else []})
    box = [[-122.5, 47.2], [-122.3, 47.2], [-122.3, 47.3], [-122.5, 47.3], [-122.5, 47.2]]
    return {"title": "synthetic", "crs": "EPSG:4326", "geographic": True, "xi": 70.0,
            "classes": [{"name": c, "draft": 3, "beam": 10, "air_draft": None, "length": 80,
                         "ukc": 1, "margin": 5, "outline": [box], "task_s": 1}
                        for c in ("a", "b")],
            "places": places, "rows": rows}


def main() -> None:
    from playwright.sync_api import sync_playwright

    doc = study()
    page_file = Path(tempfile.mkdtemp()) / "index.html"
    page_file.write_text(fleet_page(doc))
    print(f"{len(doc['rows'])} rows, page {page_file.stat().st_size / 1e6:.1f} MB")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        t0 = time.perf_counter()
        page.goto(page_file.as_uri())
        page.wait_for_function("window.garsaFleet !== undefined")
        print(f"load {time.perf_counter() - t0:.2f} s")
        median, worst = page.evaluate(HOVER)
        print(f"hover {median:.1f} ms median, {worst:.1f} ms max; errors: {errors or 'none'}")
        browser.close()


if __name__ == "__main__":
    main()
