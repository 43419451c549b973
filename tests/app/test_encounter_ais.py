"""``garsa-ompl encounter --traffic AIS``: real ships replayed round own ship, own ship one of
them (``--own-mmsi``) held against what it really did, the same replay from every AIS
layout, a day's passages as a study (``--own-mmsi all``), and bad input refused in one
line."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from pyproj import Transformer

from garsa_ompl.app.cli import main
from garsa_ompl.encounter import KN
from tests.io import ais_files

from .channel import CHANNEL, lane

pytest.importorskip("pyais", reason="pyais (the 'ais' extra) decodes NMEA")

ROOT = Path(__file__).resolve().parents[2]
T0 = 1657040400.0  # 2022-07-05 17:00:00 UTC
OWN, OTHER = 211000010, 211000020
STATIC = {OWN: {"length": 60.0, "beam": 10.0, "draught": 3.0, "ship_type": 70,
                "name": "OWN"},
          OTHER: {"length": 80.0, "beam": 12.0, "draught": 4.0, "ship_type": 70,
                  "name": "OTHER"}}


def _ridge_tracks() -> list[dict]:
    """Two real ships on the channel: OWN from its start to its goal at 6 kn, 12 m to the
    ridge's starboard, OTHER the other way at 5 kn, setting out 5 min later; a fix every
    10 s, as MarineCadastre would have them."""
    w, lane_xy = lane(12.0)
    to_ll = Transformer.from_crs(w.crs, "EPSG:4326", always_xy=True)
    fixes = []
    back = lane(12.0, towards_goal=False)[1]
    for mmsi, path, kn, t0 in ((OWN, lane_xy, 6.0, T0), (OTHER, back, 5.0, T0 + 300)):
        s = np.r_[0.0, np.cumsum(np.hypot(*np.diff(path, axis=0).T))]
        times = np.arange(0.0, s[-1] / (kn * KN), 10.0)
        x = np.interp(times * kn * KN, s, path[:, 0])
        y = np.interp(times * kn * KN, s, path[:, 1])
        lon, lat = to_ll.transform(x, y)
        for k in range(len(times)):
            j = min(k + 1, len(times) - 1)
            cog = math.degrees(math.atan2(x[j] - x[max(j - 1, 0)], y[j] - y[max(j - 1, 0)]))
            fixes.append({"mmsi": mmsi, "t": t0 + times[k], "lon": lon[k],
                          "lat": lat[k], "sog": kn, "cog": round(cog % 360.0, 1),
                          "heading": 511, "status": 0})
    return sorted(fixes, key=lambda f: f["t"])


@pytest.fixture(scope="module")
def traffic(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ais")
    fixes = ais_files.as_received(_ridge_tracks())  # the same messages in three layouts
    return {"marinecadastre": ais_files.marinecadastre(tmp / "day.csv", fixes, STATIC),
            "nmea": ais_files.nmea(tmp / "log.nmea", fixes, STATIC),
            "folder": ais_files.folder(tmp / "tracks", fixes, STATIC)}


def _replay(traffic_path, out, *more):
    # --xi 30: the channel's 40 m DWC is not narrow for these ships, and own ship keeps
    # the real ship's 6 kn (GARSA slows a ship in proportion where the DWC is under xi)
    return main(["encounter", str(CHANNEL), "--traffic", str(traffic_path), "--own-mmsi",
                 str(OWN), "--dt", "2", "--iterations", "1500", "--seed", "1", "--xi", "30",
                 "--out", str(out), *more])


@pytest.fixture(scope="module")
def replays(traffic, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("replays")
    return {fmt: (_replay(path, tmp / fmt), tmp / fmt) for fmt, path in traffic.items()}


def _own(folder):
    with open(folder / "own.csv") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def test_own_ship_sails_the_real_ships_passage_held_against_it(replays, capsys):
    rc, out = replays["marinecadastre"]
    assert rc == 0
    doc = json.loads((out / "summary.json").read_text())
    real = doc["real"]
    assert real["mmsi"] == str(OWN) and real["departed"] == "2022-07-05T17:00:00Z"
    assert doc["arrived"] and not doc["collisions"]
    # the real ship took its length at 6 kn: own ship, at the real ship's speed, about as long
    assert real["passage_s"] > 0 and real["path_length_m"] > 1000.0
    assert real["passage_s"] == pytest.approx(real["path_length_m"] / (6 * KN), rel=0.05)
    assert doc["arrival_s"] <= 1.5 * real["passage_s"]
    assert real["own"]["passage_s"] == doc["arrival_s"]
    off = real["lateral_offset_m"]
    assert 0.0 <= off["median"] <= off["p95"] <= off["max"]
    # the real ship kept 12 m to starboard of the ridge, own ship (the paper's centre lane)
    # sails near the ridge (its plan within a few metres of it): about 12 m apart
    assert 4.0 <= off["median"] <= 16.0
    assert real["departed_along_track_m"] >= 0.0 and real["arrived_along_track_m"] >= 0.0
    assert real["min_shore_clearance_m"] > 0.0 and real["own"]["min_shore_clearance_m"] > 0.0
    # the real ship met the other one; so did own ship, and a hull distance was measured
    assert real["min_distance_m"] is not None and doc["min_distance_m"] is not None
    names = {row["name"] for row in csv.DictReader(open(out / "targets.csv"))}
    assert names == {str(OTHER)}  # AIS targets are named by MMSI; own ship is not one
    page = (out / "index.html").read_text()
    assert f"Real ship {OWN}" in page and '"real":{"t"' in page
    # own ship is the real ship: its length and beam from the static data
    assert doc["encounters"] and real["own"]["min_distance_m"] == doc["min_distance_m"]


def test_every_layout_gives_the_same_replay(replays):
    base = _own(replays["marinecadastre"][1])
    for fmt in ("nmea", "folder"):
        rc, out = replays[fmt]
        assert rc == replays["marinecadastre"][0]
        rows = _own(out)
        assert len(rows) == len(base), fmt
        a = np.array([[r["lon"], r["lat"]] for r in rows])
        b = np.array([[r["lon"], r["lat"]] for r in base])
        metres = np.hypot((a[:, 0] - b[:, 0]) * 111320.0 * math.cos(math.radians(b[0, 1])),
                          (a[:, 1] - b[:, 1]) * 110540.0)
        assert metres.max() <= 1.0, (fmt, metres.max())


def test_the_timed_follower_replays_the_same_passage(replays, traffic, tmp_path):
    # in a channel the way through in time is not looked for: the same run as GARSA's
    rc = _replay(traffic["marinecadastre"], tmp_path / "timed", "--follower", "timed")
    assert rc == 0
    doc = json.loads((tmp_path / "timed" / "summary.json").read_text())
    ref = json.loads((replays["marinecadastre"][1] / "summary.json").read_text())
    assert doc["follower"] == "timed" and doc["arrived"] and not doc["collisions"]
    assert doc["min_distance_m"] == ref["min_distance_m"]
    assert doc["arrival_s"] == ref["arrival_s"]


def test_a_days_passages_as_a_study(traffic, tmp_path):
    # in this process; on 2 workers, and with one killed, the rows are the same
    # (tests/fleet/test_replay.py)
    out = tmp_path / "day"
    rc = main(["encounter", str(CHANNEL), "--traffic", str(traffic["marinecadastre"]),
               "--own-mmsi", "all", "--dt", "5", "--iterations", "800", "--seed", "1",
               "--workers", "1", "--out", str(out)])
    assert rc == 0
    with open(out / "index.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["mmsi"] for r in rows] == [str(OWN), str(OTHER)]
    for r in rows:
        assert r["error"] == "" and r["collisions"] == "0" and r["arrived"] == "True"
        doc = json.loads((out / r["trip"] / "summary.json").read_text())
        assert doc["real"]["mmsi"] == r["mmsi"] and float(r["passage_s"]) == doc["arrival_s"]
        assert (out / r["trip"] / "index.html").is_file()


def test_a_failed_passage_is_a_row_with_its_reason(traffic, tmp_path):
    # a ship far too broad for the channel: both passages refused, each row says why
    out = tmp_path / "broad"
    rc = main(["encounter", str(CHANNEL), "--traffic", str(traffic["marinecadastre"]),
               "--own-mmsi", "all", "--beam", "90", "--workers", "1", "--out", str(out)])
    assert rc == 0
    with open(out / "index.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2
    for r in rows:
        assert r["arrived"] == "False" and "wide enough for this ship" in r["error"]


@pytest.mark.parametrize("more, needle", [
    (["--own-mmsi", "999"], "no AIS track of MMSI 999 on the map"),
    (["--own-mmsi", "12x"], "--own-mmsi must be an MMSI"),
    (["--depart", "teatime"], "--depart: 'teatime' is not a time"),
    (["--own-mmsi", str(OWN), "--depart", "2022-07-06T12:00:00Z"],
     f"MMSI {OWN} is not under way at or after --depart"),
    (["--own-mmsi", str(OWN), "--workers", "2"], "--workers applies with --own-mmsi all"),
])
def test_bad_replay_input_is_one_line_exit_2(traffic, tmp_path, capsys, more, needle):
    out = tmp_path / "out"
    rc = main(["encounter", str(CHANNEL), "--traffic", str(traffic["marinecadastre"]),
               "--out", str(out), *more])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.splitlines()) == 1 and needle in err, err
    assert not out.exists()


def test_ais_options_refused_with_json_traffic(tmp_path, capsys):
    p = tmp_path / "t.json"
    p.write_text(json.dumps({"targets": [{"name": "A", "position": [0, 0], "course_deg": 0,
                                          "speed_kn": 1, "length_m": 10, "beam_m": 3}]}))
    rc = main(["encounter", str(CHANNEL), "--traffic", str(p), "--own-mmsi", "1",
               "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert rc == 2 and "--own-mmsi applies to AIS traffic" in err



def test_seen_ways_replay_the_passage_and_are_refused_with_json_traffic(replays, traffic,
                                                                       tmp_path, capsys):
    # the only other ship is OTHER, whose own trip is never a seen way of hers, and own
    # ship's real trip is not in the log the loop sees: the same run as without
    rc = _replay(traffic["marinecadastre"], tmp_path / "seen", "--seen-ways")
    assert rc == 0
    doc = json.loads((tmp_path / "seen" / "summary.json").read_text())
    ref = json.loads((replays["marinecadastre"][1] / "summary.json").read_text())
    assert doc["arrived"] and not doc["collisions"]
    assert doc["min_distance_m"] == ref["min_distance_m"]
    assert doc["arrival_s"] == ref["arrival_s"]
    p = tmp_path / "t.json"
    p.write_text(json.dumps({"targets": [{"name": "A", "position": [0, 0], "course_deg": 0,
                                          "speed_kn": 1, "length_m": 10, "beam_m": 3}]}))
    capsys.readouterr()
    rc = main(["encounter", str(CHANNEL), "--traffic", str(p), "--seen-ways",
               "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.splitlines()) == 1 and "--seen-ways applies to AIS" in err
