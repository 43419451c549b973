"""A fleet study on every chart set in ../shared/data, as a user would run it: 3 classes, 4
places per set (the network samples farthest west, east, south and north in the largest
water of a 1.5 m draft), 2 workers; and ``--places chart`` where the cells name places.

    python benchmarks/fleet_charts.py     # each set's summary, wall time and peak RSS

Outputs go to /tmp/fleet_charts/<set>/ (access.csv, access.json, index.html).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import shapely

DATA = Path(__file__).resolve().parents[2] / "shared" / "data"
SETS = {
    "tacoma": "noaa_us5wa22m_tacoma", "kachemak": "noaa_alaska_kachemak_bay",
    "chesapeake": "noaa_us4md81m_chesapeake", "boston": "noaa_us5bosbe_boston_weymouth",
    "skidaway": "noaa_us5ga1ki_skidaway_icw", "erie": "noaa_us_erie_canal_mohawk",
    "lauwersmeer": "ienc_nl_lauwersmeer",
}
#: Sets whose cells name harbour facilities, berths or anchorages (--places chart).
NAMED = ("boston", "lauwersmeer")
FLEET = "name,draft,beam,air_draft\nlaunch,1.5,5,6\ncoaster,4,14,20\nfeeder,8,25,35\n"
RUN = "import sys; from garsa_ompl.app import cli; sys.exit(cli.main(sys.argv[1:]))"


def places(cells: list[str], extra: list[str]) -> dict[str, tuple[float, float]]:
    """Four far-apart places (map CRS) on the network of the largest water of a 1.5 m draft."""
    from garsa_ompl import build_network
    from garsa_ompl.io import read_map
    from garsa_ompl.ship import ShipProfile

    ww = read_map(cells, ship=ShipProfile(draft=1.5), assume_depth=3.0 if extra else None)
    net = build_network(ww)
    pts = np.vstack([pw.xy for _, _, pw in net.graph.edges(data="pathway")])
    parts = ww.parts()
    big = parts[max(range(len(parts)), key=lambda k: parts[k].area)]
    pts = pts[shapely.contains_xy(big, pts[:, 0], pts[:, 1])]
    pick = [pts[np.argmin(pts[:, 0])], pts[np.argmax(pts[:, 0])], pts[np.argmin(pts[:, 1])],
            pts[np.argmax(pts[:, 1])]]
    return {f"p{k}": (float(x), float(y)) for k, (x, y) in enumerate(ww.to_map(np.array(pick)))}


def study(name: str, argv: list[str]) -> None:
    cmd = ["/usr/bin/time", "-f", "%e s %M KB", sys.executable, "-c", RUN, "fleet", *argv,
           "--workers", "2", "--verbose"]
    r = subprocess.run(cmd, capture_output=True, text=True, check=False)
    lines = [line for line in (r.stdout + r.stderr).splitlines()
             if line.strip() and not line.startswith("garsa-ompl: fleet:")
             and "chart:" not in line]
    print(f"== {name}: exit {r.returncode}")
    for line in lines[-7:]:
        print("  ", line[:220])


def main() -> None:
    out = Path("/tmp/fleet_charts")
    out.mkdir(exist_ok=True)
    (out / "fleet.csv").write_text(FLEET)
    for name, folder in SETS.items():
        cells = sorted(str(p) for p in (DATA / folder).rglob("*.000"))
        if not cells:
            print(f"== {name}: no cells under {DATA / folder}")
            continue
        extra = ["--assume-depth", "3"] if name == "erie" else []  # canals without depths
        doc = {"type": "FeatureCollection", "features": [
            {"type": "Feature", "properties": {"name": k},
             "geometry": {"type": "Point", "coordinates": list(v)}}
            for k, v in places(cells, extra).items()]}
        (out / f"{name}.geojson").write_text(json.dumps(doc))
        common = [*cells, *extra, "--fleet", str(out / "fleet.csv")]
        study(f"{name} ({len(cells)} cells)", [*common, "--places", str(out / f"{name}.geojson"),
                                              "--out", str(out / name)])
        if name in NAMED:
            study(f"{name}, --places chart", [*common, "--places", "chart", "--out",
                                              str(out / f"{name}_chart")])


if __name__ == "__main__":
    main()
