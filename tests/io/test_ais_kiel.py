"""The real Kiel Fjord afternoon (../shared/data/ais_kiel_fjord): read from its per-ship
folder, and the same messages as a MarineCadastre CSV and an NMEA log, into the same trips
(within 1 m at every second); cleaned as documented. Skips, saying why, where the data is
absent."""

from __future__ import annotations

import numpy as np
import pytest

from garsa_ompl.io import read_map
from garsa_ompl.io.ais import read_ais
from garsa_ompl.io.ais_read import read_log
from tests.conftest import SHARED_DATA

from . import ais_files

KIEL = SHARED_DATA / "ais_kiel_fjord"
pytest.importorskip("pyais", reason="pyais (the 'ais' extra) decodes NMEA")


@pytest.fixture(scope="module")
def kiel():
    if not (KIEL / "tracks").is_dir():
        pytest.skip(f"the Kiel Fjord AIS data is not at {KIEL}")
    return read_map([str(KIEL / "kiel_fjord_water.geojson")])


def _fixes(log):
    out = []
    for mmsi, tr in log.tracks.items():
        for k in range(len(tr)):
            h = tr.heading[k]
            out.append({"mmsi": mmsi, "t": float(tr.t[k]), "lon": float(tr.lon[k]),
                        "lat": float(tr.lat[k]), "sog": float(tr.sog[k]),
                        "cog": float(np.nan_to_num(tr.cog[k], nan=360.0)),
                        "heading": 511 if not np.isfinite(h) else float(h),
                        "status": int(tr.status[k])})
    return sorted(out, key=lambda f: f["t"])


def test_the_afternoon_in_three_layouts_gives_the_same_trips(kiel, tmp_path):
    log = read_log(KIEL / "tracks")
    # 23,085 rows on the 6 s clock, 9,317 of them a message's first (one fix each)
    assert len(log.tracks) == 45 and log.counts["fixes"] == 9317
    assert log.counts["repeated rows"] == 23085 - 9317
    fixes = ais_files.as_received(_fixes(log))
    static = {m: {"length": s.length or 0, "beam": s.beam or 0, "draught": s.draught or 0,
                  "ship_type": s.ship_type or 0, "name": f"SHIP{m % 1000}"}
              for m, s in log.static.items() if s.length and s.beam}
    paths = [ais_files.folder(tmp_path / "tracks", fixes, static),
             ais_files.marinecadastre(tmp_path / "day.csv", fixes, static),
             ais_files.nmea(tmp_path / "log.nmea", fixes, static)]
    read = [read_ais(p, kiel) for p in paths]
    base = {tr.name: tr for tr in read[0].trips}
    assert len(base) == read[0].counts["trips"] > 45  # silences split some ships' days
    for other in read[1:]:
        assert sorted(tr.name for tr in other.trips) == sorted(base)
        for tr in other.trips:
            ref = base[tr.name]
            t = np.arange(ref.t[0], ref.t[-1], 1.0)
            gap = np.hypot(*(np.array([tr.at(x) for x in t]) - np.array([ref.at(x) for x in t])
                             ).T)
            assert gap.max() <= 1.0, (other.format, tr.name, gap.max())
            assert tr.length == ref.length and tr.beam == ref.beam


def test_the_afternoon_is_cleaned_as_documented(kiel):
    traffic = read_ais(KIEL / "tracks", kiel)
    c = traffic.counts
    assert c["fixes"] == 9317 and c["off the map"] == 0 and c["duplicates"] == 0
    assert c["moored ships"] >= 1 and c["moored spans"] >= c["moored ships"]
    ferry = traffic.trips_of(266343000)[0]  # the Kiel-Gothenburg ferry, 243 m
    assert (ferry.length, ferry.beam, ferry.static.draught) == (243.0, 30.0, 5.9)
    assert 15_000.0 < ferry.distance < 17_500.0  # 16.3 km out of the fjord
    big = {tr.name for tr in traffic.passages() if tr.length > 100.0}
    assert {"266343000", "277291000", "245546000", "277504000"} <= big
    for tr in traffic.trips:  # a moored span is held still at speed 0
        assert (tr.sog[tr.moored] == 0.0).all()
