"""An AIS log far larger than a replay needs, read in bounded memory (issue 36): the Kiel Fjord
afternoon as an NMEA log (tag-block times), repeated day after day (each copy a day later)
until the file is ``--mb`` MB, every fix on the map (the worst case: nothing is dropped as
the file streams); ``--off-map`` moves that share of the copies 1 deg east, off the map, as
a national feed would hold them. Reports wall time, sentences a second and peak RSS.

    python benchmarks/bench_ais_stream.py --mb 1024
"""

from __future__ import annotations

import argparse
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from garsa_ompl.io import read_map  # noqa: E402
from garsa_ompl.io.ais import read_ais  # noqa: E402
from garsa_ompl.io.ais_read import read_log  # noqa: E402
from tests.io import ais_files  # noqa: E402
from tests.io.test_ais_kiel import _fixes  # noqa: E402

KIEL = ROOT.parent / "shared" / "data" / "ais_kiel_fjord"


def _tag(t: int) -> str:
    body = f"c:{t}"
    chk = 0
    for ch in body:
        chk ^= ord(ch)
    return f"\\{body}*{chk:02X}\\"


def build(path: Path, mb: float, off_map: float) -> int:
    """Write the log; the number of sentences."""
    log = read_log(KIEL / "tracks")
    fixes = _fixes(log)
    base = ais_files.nmea(path.with_suffix(".base"), fixes, {})
    lines = [ln.split("\\", 2)[1:] for ln in base.read_text().splitlines()]
    rows = [(int(tag.split(":")[1].split("*")[0]), sentence) for tag, sentence in lines]
    shifted = []
    if off_map > 0:
        east = ais_files.nmea(path.with_suffix(".east"),
                              [{**f, "lon": f["lon"] + 1.0} for f in fixes], {})
        shifted = [(int(ln.split("\\")[1].split(":")[1].split("*")[0]), ln.split("\\", 2)[2])
                   for ln in east.read_text().splitlines()]
    target = int(mb * 2**20)
    n, copy, size = 0, 0, 0
    with open(path, "w") as f:
        while size < target:
            use = shifted if shifted and (copy % 100) < off_map * 100 else rows
            dt = copy * 24 * 3600
            chunk = "".join(f"{_tag(t + dt)}{s}\n" for t, s in use)
            f.write(chunk)
            size += len(chunk)
            n += len(use)
            copy += 1
    return n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mb", type=float, default=256.0)
    ap.add_argument("--off-map", type=float, default=0.0)
    ap.add_argument("--keep", type=Path, default=None, help="write the log here and keep it")
    args = ap.parse_args()
    if not (KIEL / "tracks").is_dir():
        sys.exit(f"the Kiel Fjord AIS data is not at {KIEL}")
    water = read_map([str(KIEL / "kiel_fjord_water.geojson")])
    with tempfile.TemporaryDirectory() as tmp:
        path = args.keep or Path(tmp) / "big.nmea"
        t0 = time.perf_counter()
        n = build(path, args.mb, args.off_map)
        built = time.perf_counter() - t0
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        t0 = time.perf_counter()
        traffic = read_ais(path, water)
        wall = time.perf_counter() - t0
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        size = path.stat().st_size
    print(f"log {size / 2**20:.0f} MB, {n:,} sentences (built in {built:.0f} s); read in "
          f"{wall:.0f} s ({n / wall:,.0f} sentences/s); peak RSS {peak / 1024:.0f} MB "
          f"(before reading {before / 1024:.0f} MB); {traffic.line()}")


if __name__ == "__main__":
    main()
