"""AIS readers (``--traffic``): every layout told apart by content and read into the same
typed tracks, every field asserted; cleaning counted; a bad line named by file, line and
field."""

from __future__ import annotations

import gzip
import math

import numpy as np
import pytest
from pyproj import Transformer

from garsa_ompl import GarsaError, ParameterError
from garsa_ompl.encounter import KN
from garsa_ompl.io.ais import GAP_S, MOORED_S, clean, map_box, read_ais
from garsa_ompl.io.ais_read import detect, is_json, parse_time, read_log

from . import ais_files

pytest.importorskip("pyais", reason="pyais (the 'ais' extra) decodes NMEA")

T0 = 1657040400.0  # 2022-07-05 17:00:00 UTC
#: points on the bundled harbour's water (EPSG:32632)
WET = [(562200.0, 5930700.0), (564200.0, 5930950.0)]


@pytest.fixture(scope="module")
def lonlat():
    return Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True)


def _ship_fixes(lonlat, mmsi, n=5, step=10.0, t0=T0, status=0, heading=90, sog=6.0):
    """A ship sailing from WET[0] towards WET[1] at about ``sog`` kn, one fix per ``step``."""
    (x0, y0), (x1, y1) = WET
    d = math.hypot(x1 - x0, y1 - y0)
    out = []
    for k in range(n):
        f = min(1.0, k * step * sog * KN / d)
        lon, lat = lonlat.transform(x0 + f * (x1 - x0), y0 + f * (y1 - y0))
        out.append({"mmsi": mmsi, "t": t0 + k * step, "lon": lon, "lat": lat, "sog": sog,
                    "cog": 80.0, "heading": heading, "status": status})
    return out


STATIC = {211000001: {"length": 120.0, "beam": 20.0, "draught": 6.2, "ship_type": 70,
                      "name": "BALTIC TRADER"},
          211000002: {"length": 12.0, "beam": 4.0, "draught": 1.5, "ship_type": 36,
                      "name": "SEGLER"}}


@pytest.fixture
def fixes(lonlat):
    return (_ship_fixes(lonlat, 211000001)
            + _ship_fixes(lonlat, 211000002, n=4, heading=511, sog=4.0, status=8))


WRITERS = {"marinecadastre": ais_files.marinecadastre, "dma": ais_files.dma,
           "nmea": ais_files.nmea, "folder": ais_files.folder}
NAMES = {"marinecadastre": "day.csv", "dma": "aisdk.csv", "nmea": "log.nmea",
         "folder": "tracks"}


@pytest.mark.parametrize("fmt", list(WRITERS))
def test_every_layout_gives_the_same_typed_tracks(tmp_path, fixes, fmt):
    path = WRITERS[fmt](tmp_path / NAMES[fmt], fixes, STATIC)
    assert detect(path) == fmt and not is_json(path)
    log = read_log(path)
    assert log.format == fmt and sorted(log.tracks) == [211000001, 211000002]
    for mmsi, tr in log.tracks.items():
        want = [x for x in fixes if x["mmsi"] == mmsi]
        assert len(tr) == len(want)
        np.testing.assert_allclose(tr.t, [x["t"] for x in want], atol=0.5)
        # NMEA quantises to 1/10000 minute (0.19 m), the CSVs write 6-7 decimals
        np.testing.assert_allclose(tr.lon, [x["lon"] for x in want], atol=3e-6)
        np.testing.assert_allclose(tr.lat, [x["lat"] for x in want], atol=3e-6)
        np.testing.assert_allclose(tr.sog, [x["sog"] for x in want], atol=0.051)
        np.testing.assert_allclose(tr.cog, [x["cog"] for x in want], atol=0.051)
        hd = [math.nan if x["heading"] == 511 else x["heading"] for x in want]
        np.testing.assert_allclose(tr.heading, hd, atol=0.5)  # 511: NaN, none reported
        assert list(tr.status) == [x["status"] for x in want]
        st, s = log.static[mmsi], STATIC[mmsi]
        assert st.length == pytest.approx(s["length"]) and st.beam == pytest.approx(s["beam"])
        assert st.draught == pytest.approx(s["draught"], abs=0.051)
        if fmt != "dma":  # the DMA's file has the type as text; the rest its code
            assert st.ship_type == s["ship_type"]
        if fmt in ("marinecadastre", "dma", "nmea"):
            assert st.name == s["name"]


def test_layout_is_told_by_content_not_name(tmp_path, fixes):
    odd = ais_files.marinecadastre(tmp_path / "traffic.txt", fixes, STATIC)
    assert detect(odd) == "marinecadastre"
    gz = tmp_path / "log.gz"
    raw = ais_files.nmea(tmp_path / "plain", fixes, STATIC).read_bytes()
    gz.write_bytes(gzip.compress(raw))
    assert detect(gz) == "nmea" and len(read_log(gz).tracks) == 2
    other = tmp_path / "notes.csv"
    other.write_text("a,b,c\n1,2,3\n")
    with pytest.raises(GarsaError, match="not an AIS file this reader knows"):
        detect(other)
    js = tmp_path / "t.json"
    js.write_text(' {"targets": []}')
    assert is_json(js)


def test_leading_time_column_and_unix_time_are_read(tmp_path, fixes):
    p = ais_files.nmea(tmp_path / "log.txt", fixes, STATIC, tag_blocks=False)
    log = read_log(p)
    np.testing.assert_allclose(log.tracks[211000001].t,
                               [x["t"] for x in fixes if x["mmsi"] == 211000001])
    lines = p.read_text().splitlines()
    unix = tmp_path / "unix.txt"
    unix.write_text("\n".join(f"{int(T0) + k},{ln.split(' ', 1)[1]}"
                              for k, ln in enumerate(lines)) + "\n")
    assert read_log(unix).tracks[211000001].t[0] >= T0


def test_nmea_multipart_type_24_class_b_and_faults_counted(tmp_path):
    from pyais import encode_dict

    def tag(t, s):
        body = f"c:{t}"
        chk = 0
        for ch in body:
            chk ^= ord(ch)
        return f"\\{body}*{chk:02X}\\{s}"

    t = int(T0)
    a = encode_dict({"type": 24, "mmsi": 244000003, "partno": 0, "shipname": "KAJAK"})[0]
    b = encode_dict({"type": 24, "mmsi": 244000003, "partno": 1, "to_bow": 3,
                     "to_stern": 2, "to_port": 1, "to_starboard": 1, "ship_type": 37})[0]
    pos = [encode_dict({"type": 18, "mmsi": 244000003, "lat": 53.52 + k * 1e-4,
                        "lon": 9.93, "speed": 3.0, "course": 0.0, "heading": 511})[0]
           for k in range(3)]
    five = encode_dict({"type": 5, "mmsi": 244000003, "shipname": "KAJAK", "to_bow": 3,
                        "to_stern": 2, "draught": 0.4}, seq_id=4)
    bad = pos[0][:-2] + ("00" if pos[0][-2:] != "00" else "11")  # a wrong checksum
    lines = [tag(t, a), tag(t, b), tag(t + 1, pos[0]), tag(t + 2, bad),
             tag(t + 3, five[0]),  # its second part never comes
             tag(t + 11, pos[1]), tag(t + 21, pos[2]), "garbage line",
             tag(t + 30, _sentence("AIVDM,1,1,,A,8h30ot1?0@55D@4h,0"))]  # type 8
    p = tmp_path / "classb.nmea"
    p.write_text("\n".join(lines) + "\n")
    log = read_log(p)
    tr = log.tracks[244000003]
    assert list(tr.t) == [t + 1, t + 11, t + 21] and list(tr.status) == [-1, -1, -1]
    assert np.isnan(tr.heading).all() and tr.sog == pytest.approx([3.0] * 3)
    st = log.static[244000003]
    assert (st.length, st.beam, st.ship_type, st.name) == (5.0, 2.0, 37, "KAJAK")
    assert st.draught is None  # the type 5 that had it never completed
    c = log.counts
    assert c["bad checksum"] == 1 and c["incomplete multi-part"] == 1
    assert c["not AIS"] == 1 and c["other messages"] == 1


def _sentence(body):
    chk = 0
    for ch in body:
        chk ^= ord(ch)
    return f"!{body}*{chk:02X}"


@pytest.mark.parametrize("fmt, edit, needle", [
    ("marinecadastre", lambda s: s.replace(s.splitlines()[2].split(",")[2], "abc", 1),
     r"line 3: LAT"),
    ("marinecadastre", lambda s: s.replace(s.splitlines()[3].split(",")[1], "yesterday", 1),
     r"line 4: BaseDateTime: 'yesterday' is not a time"),
    ("marinecadastre", lambda s: s + "211000001,2022-07-05T17:00:00\n", r"line 11: 2 fields"),
    ("dma", lambda s: s.replace(s.splitlines()[1].split(",")[2], "12x", 1),
     r"line 2: MMSI must be a number"),
    ("nmea", lambda s: s.replace("\\c:", "\\q:", 1).replace("\\", "", 2),
     r"line 1: .*time column"),
])
def test_a_bad_line_is_named_by_file_line_and_field(tmp_path, fixes, fmt, edit, needle):
    path = WRITERS[fmt](tmp_path / NAMES[fmt], fixes, STATIC)
    path.write_text(edit(path.read_text()))
    with pytest.raises(ParameterError, match=f"{path.name}: {needle}"):
        read_log(path)


def test_missing_static_data_and_unknown_dimensions(tmp_path, fixes, harbour):
    # the folder's -1 means unknown; a ship without a static file gets a class default
    static = {211000001: {"length": -1, "beam": -1, "draught": -1, "ship_type": 36}}
    path = ais_files.folder(tmp_path / "tracks", fixes, static)
    log = read_log(path)
    st = log.static[211000001]
    assert (st.length, st.beam, st.draught, st.ship_type) == (None, None, None, 36)
    assert 211000002 not in log.static and log.counts["no static data"] == 1
    traffic = clean(log, harbour)
    small = next(tr for tr in traffic.trips if tr.mmsi == 211000001)
    other = next(tr for tr in traffic.trips if tr.mmsi == 211000002)
    assert (small.length, small.beam) == (20.0, 5.0)  # small craft (AIS type 36)
    assert (other.length, other.beam) == (100.0, 16.0)  # nothing known: a large ship


def _t(row: str) -> float:
    return parse_time(row.split(",")[0], "t")


def test_folder_rows_that_repeat_a_message_are_one_fix(tmp_path, fixes):
    # the Kiel layout: rows on a 6 s clock, each with the epoch of the message it holds;
    # a row whose epoch is the last row's repeats that message (its SOG, COG, heading)
    path = ais_files.folder(tmp_path / "tracks", fixes, STATIC)
    own = path / "2022-07-05_211000001_own.csv"
    lines = own.read_text().splitlines()
    head, rows = lines[0], lines[1:]
    cols = head.split(",")
    ep = cols.index("epoch")
    repeated = []
    for r in rows[1:4]:  # three rows that repeat the first message, 6 s apart
        f = r.split(",")
        f[ep] = rows[0].split(",")[ep]
        repeated.append(",".join(f))
    own.write_text("\n".join([head, rows[0], *repeated, *rows[4:]]) + "\n")
    log = read_log(path)
    tr = log.tracks[211000001]
    assert log.counts["repeated rows"] == 3
    assert len(tr) == len(rows) - 3 and tr.t[0] == _t(rows[0]) and tr.t[1] == _t(rows[4])
    assert len(log.tracks[211000002]) == 4  # a file without repeats keeps every row


def test_cleaning_counts_duplicates_jumps_gaps_moored_and_off_map(tmp_path, lonlat, harbour):
    fx = _ship_fixes(lonlat, 211000001, n=8)
    fx.insert(3, dict(fx[3]))  # a duplicate: the same second twice
    jump = dict(fx[5])
    jump.update(t=fx[5]["t"] + 1, lon=fx[5]["lon"] + 0.005)  # 330 m in a second
    fx.insert(6, jump)
    # a silence longer than GAP_S: a second trip
    later = _ship_fixes(lonlat, 211000001, n=4, t0=T0 + 80 + GAP_S + 60)
    # a ship that lies still at its berth, jittering by its GPS noise
    moored = _ship_fixes(lonlat, 211000002, n=int(MOORED_S / 60) + 3, step=60.0, sog=0.1)
    for k, x in enumerate(moored):
        x.update(lon=moored[0]["lon"] + 2e-5 * (-1) ** k, lat=moored[0]["lat"])
    far = _ship_fixes(lonlat, 211000003, n=3)
    for x in far:
        x["lon"] += 1.0  # 60 km east: off the map
    single = _ship_fixes(lonlat, 211000004, n=1)
    path = ais_files.marinecadastre(tmp_path / "day.csv", fx + later + moored + far + single,
                                    STATIC)
    traffic = read_ais(path, harbour)
    c = traffic.counts
    assert c["duplicates"] == 1 and c["jumps"] == 1 and c["off the map"] == 3
    assert c["single fixes"] == 1 and c["moored ships"] == 1
    names = sorted(tr.name for tr in traffic.trips)
    assert names == ["211000001", "211000001#2", "211000002"]
    berth = next(tr for tr in traffic.trips if tr.mmsi == 211000002)
    assert berth.moored.all() and np.ptp(berth.xy, axis=0).max() == 0.0
    assert (berth.sog == 0.0).all()
    assert [tr.name for tr in traffic.passages(min_m=50.0)] == ["211000001",
                                                                 "211000001#2"]
    assert "duplicates 1" in traffic.line() and "jumps 1" in traffic.line()
    # a trip becomes a target on the encounter's clock, its track intact
    tg = next(tr for tr in traffic.trips if tr.name == "211000001").target(T0)
    assert tg.track is not None and tg.track.t[0] == 0.0 and tg.length == 120.0
    assert tg.state(5.0) is not None and tg.state(-5.0) is None


def test_a_ship_silent_at_her_berth_between_two_trips_lies_there_in_between(
        tmp_path, lonlat, harbour):
    """Trip 1 ends at 0.2 kn, trip 2 begins 20 minutes later where it ended: as a target
    the ship lies there, still, until trip 2 begins; one that comes back under way, or
    elsewhere, or whose next trip is own ship's, is not on the scene in between."""
    arrive = _ship_fixes(lonlat, 211000001, n=6, sog=6.0)
    for x in arrive[-3:]:  # slows down at her berth: the last fix at 0.2 kn
        x.update(lon=arrive[-4]["lon"], lat=arrive[-4]["lat"], sog=0.2)
    leave = [dict(x, t=x["t"] + 1200.0) for x in arrive[-3:]]  # silent 20 min, then again
    ferry = _ship_fixes(lonlat, 211000002, n=5, sog=8.0)  # under way into a silence
    back = [dict(x, t=x["t"] + 1200.0) for x in ferry[-2:]]
    path = ais_files.marinecadastre(tmp_path / "day.csv", arrive + leave + ferry + back,
                                    STATIC)
    traffic = read_ais(path, harbour)
    assert sorted(tr.name for tr in traffic.trips) == ["211000001", "211000001#2",
                                                      "211000002", "211000002#2"]
    first = next(tr for tr in traffic.trips if tr.name == "211000001")
    second = next(tr for tr in traffic.trips if tr.name == "211000001#2")
    targets = {tg.name: tg for tg in traffic.targets(T0)}
    lying = targets["211000001"]
    mid = float(first.t[-1] + second.t[0]) / 2.0 - T0
    st = lying.state(mid)
    assert st is not None and st.speed == 0.0 and np.allclose(st.xy, first.xy[-1])
    assert lying.state(float(second.t[0]) - T0 + 1.0) is None  # trip 2 from then on
    assert targets["211000002"].state(mid) is None  # under way when last seen
    # her second trip is own ship's: her first is not kept lying where own ship starts
    without = {tg.name: tg for tg in traffic.targets(T0, without="211000001#2")}
    assert without["211000001"].state(mid) is None and "211000001#2" not in without


def test_fixes_outside_the_map_are_dropped_as_the_file_streams(tmp_path, lonlat, harbour):
    box = map_box(harbour)
    far = _ship_fixes(lonlat, 211000003, n=3)
    for x in far:
        x["lat"] += 2.0
    path = ais_files.marinecadastre(tmp_path / "elsewhere.csv", far, STATIC)
    with pytest.raises(GarsaError, match="no AIS position on the map .*3 fixes"):
        read_log(path, box)
