"""AIS files as they come, told apart by their content, streamed into one typed log.

Four layouts are read (:func:`read_log`; :func:`detect` says which a file is):

- ``nmea``: NMEA 0183 ``!AIVDM``/``!AIVDO`` sentences (any talker), one per line, each with
  its time in a tag block (``\\c:1657037686*hh\\!AIVDM,...``, unix seconds or
  milliseconds) or in a leading column (unix seconds, or an ISO 8601 time, before the
  sentence). Decoded with ``pyais``: position reports 1-3, 18 and 19, static data 5 and 24
  (parts A and B), multi-part sentences joined by their sequence id and channel. Sentences
  with a bad checksum, fragments that never complete, and other message types are counted
  and skipped, as a receiver's log has them.
- ``marinecadastre``: NOAA MarineCadastre CSV (``MMSI,BaseDateTime,LAT,LON,SOG,COG,Heading,
  ...,Length,Width,Draft,...``).
- ``dma``: the Danish Maritime Authority's CSV (``# Timestamp,Type of mobile,MMSI,Latitude,
  Longitude,Navigational status,ROT,SOG,COG,Heading,...``).
- ``folder``: a folder of per-ship CSVs, ``<day>_<MMSI>_own.csv`` (``t``, ``status``,
  ``heading``, ``course``, ``speed``, ``inter_lat``, ``inter_lon``) beside
  ``<day>_<MMSI>_static.csv`` (``length``, ``width``, ``draught``, ``ship_type``), as the
  Kiel Fjord data has them. Its rows lie on a fixed 6 s clock, each with the ``epoch`` of
  the last message at or before it: rows that repeat a message (the same ``epoch``: the
  SOG, COG and heading of a message minutes old across a silence) are counted as
  ``repeated rows`` and skipped, so that one message is one fix, as in the other layouts.

Every layout gives the same :class:`AisLog`: per MMSI the fixes in time order (unix s,
lon/lat deg WGS84, SOG kn, COG and heading deg true, NaN where not available: heading 511,
COG 360, SOG 102.3) with the navigational status (AIS code, -1 where the layout has none)
and the ship's static data. A file is read line by line: only the fixes inside ``bbox``
(the map's lon/lat box) are kept, in compact columns, so a log far larger than the map's
traffic streams in the memory of what it holds for the map. A line that is not what its
layout says (a field that is not a number, a time that is not a time) is one ParameterError
naming the file, the line and the field.
"""

from __future__ import annotations

import csv
import gzip
import io
import math
import re
from array import array
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import IO, Any

import numpy as np

from ..errors import MapError, ParameterError, shown
from .inputs import input_path

#: The layouts :func:`read_log` reads.
FORMATS = ("nmea", "marinecadastre", "dma", "folder")
#: Bytes of a file looked at to tell its layout.
SNIFF_BYTES = 64 * 1024
#: An AIS sentence: any talker's VDM (other ships) or VDO (the receiver's own ship).
SENTENCE = re.compile(r"[!$][A-Z]{2}VD[MO],")
#: The status code of each of the DMA's navigational status texts.
DMA_STATUS = {"under way using engine": 0, "at anchor": 1, "not under command": 2,
              "restricted manoeuverability": 3, "restricted maneuverability": 3,
              "constrained by her draught": 4, "moored": 5, "aground": 6,
              "engaged in fishing": 7, "under way sailing": 8, "reserved for future amendment"
              " [hsc]": 9, "reserved for future amendment [wig]": 10,
              "power-driven vessel towing astern": 11,
              "power-driven vessel pushing ahead or towing alongside": 12,
              "reserved for future use": 13, "ais-sart is active": 14,
              "unknown value": 15, "undefined": 15}
#: Fragments of a multi-part sentence wait this long (s of the log's time) for the rest.
FRAGMENT_WAIT_S = 60.0


@dataclass(frozen=True)
class AisStatic:
    """A ship's static data (m; None where not known) and its AIS ship type and name."""

    length: float | None = None
    beam: float | None = None
    draught: float | None = None
    ship_type: int | None = None
    name: str = ""


@dataclass(frozen=True)
class AisTrack:
    """One ship's fixes in time order: ``t`` unix seconds, ``lon``/``lat`` deg (WGS84),
    ``sog`` kn, ``cog`` and ``heading`` deg true (NaN where not available; float32, AIS
    gives them to 0.1), ``status`` the AIS navigational status (int8, -1 where the file
    has none)."""

    mmsi: int
    t: np.ndarray
    lon: np.ndarray
    lat: np.ndarray
    sog: np.ndarray
    cog: np.ndarray
    heading: np.ndarray
    status: np.ndarray

    def __len__(self) -> int:
        return len(self.t)


@dataclass
class AisLog:
    """What an AIS file holds for a map: its layout, the tracks and static data by MMSI,
    and what the reading counted (sentences skipped, fixes off the map, ...)."""

    source: str
    format: str
    tracks: dict[int, AisTrack] = field(default_factory=dict)
    static: dict[int, AisStatic] = field(default_factory=dict)
    counts: Counter[str] = field(default_factory=Counter)


class _Columns:
    """One ship's fixes as they stream in: compact typed arrays (37 bytes a fix)."""

    __slots__ = ("t", "lon", "lat", "sog", "cog", "heading", "status")

    def __init__(self) -> None:
        self.t, self.lon, self.lat = array("d"), array("d"), array("d")
        self.sog, self.cog, self.heading = array("f"), array("f"), array("f")
        self.status = array("b")

    def add(self, t: float, lon: float, lat: float, sog: float, cog: float, heading: float,
            status: int) -> None:
        self.t.append(t)
        self.lon.append(lon)
        self.lat.append(lat)
        self.sog.append(sog)
        self.cog.append(cog)
        self.heading.append(heading)
        self.status.append(status)

    def track(self, mmsi: int) -> AisTrack:
        """The fixes in time order, in numpy arrays of the same compact types."""
        t = np.frombuffer(self.t, float)
        order = np.argsort(t, kind="stable")

        def col(a: array, dtype: Any) -> np.ndarray:
            return np.frombuffer(a, dtype)[order]

        return AisTrack(mmsi, t[order], col(self.lon, np.float64),
                        col(self.lat, np.float64), col(self.sog, np.float32),
                        col(self.cog, np.float32), col(self.heading, np.float32),
                        col(self.status, np.int8))


class _Collector:
    """Fixes and static data as a reader finds them, kept when inside the map's box."""

    def __init__(self, log: AisLog, bbox: tuple[float, float, float, float] | None) -> None:
        self.log, self.bbox = log, bbox
        self.cols: dict[int, _Columns] = {}
        self.static: dict[int, dict[str, Any]] = {}

    def fix(self, mmsi: int, t: float, lon: float, lat: float, sog: float, cog: float,
            heading: float, status: int) -> None:
        counts = self.log.counts
        if not (math.isfinite(lon) and math.isfinite(lat) and -180.0 <= lon <= 180.0
                and -90.0 <= lat <= 90.0):
            counts["no position"] += 1
            return
        b = self.bbox
        if b is not None and not (b[0] <= lon <= b[2] and b[1] <= lat <= b[3]):
            counts["off the map"] += 1
            return
        counts["fixes"] += 1
        cols = self.cols.get(mmsi)
        if cols is None:
            cols = self.cols[mmsi] = _Columns()
        cols.add(t, lon, lat, _na(sog, 102.2), _na(cog, 359.95, 0.0), _na(heading, 359.5),
                 int(status) if -1 <= status <= 15 else -1)

    def static_data(self, mmsi: int, **values: Any) -> None:
        """Known static values of a ship (None or 0 dimensions: not known)."""
        known = self.static.setdefault(mmsi, {})
        for key, v in values.items():
            if v is None or v == "" or (isinstance(v, float) and not math.isfinite(v)):
                continue
            if key in ("length", "beam", "draught") and not (0.0 < float(v) < 1000.0):
                continue
            known[key] = v

    def finish(self) -> AisLog:
        log = self.log
        for m in sorted(self.cols):  # one ship at a time: its columns go as its track comes
            log.tracks[m] = self.cols.pop(m).track(m)
        log.static = {m: AisStatic(**v) for m, v in sorted(self.static.items())}
        return log


def _na(v: float, highest: float, lowest: float = 0.0) -> float:
    """A value, or NaN where it is AIS's "not available" (above ``highest`` or below
    ``lowest``)."""
    return v if math.isfinite(v) and lowest <= v <= highest else math.nan


# -- telling the layouts apart ------------------------------------------------------------------
def _open(path: Path) -> IO[str]:
    """A text stream of a file, gzip or not (told by its first bytes)."""
    with open(path, "rb") as f:
        magic = f.read(2)
    if magic == b"\x1f\x8b":
        return io.TextIOWrapper(gzip.open(path, "rb"), encoding="utf-8", errors="replace",
                                newline="")
    return open(path, encoding="utf-8", errors="replace", newline="")


def detect(path: str | Path) -> str:
    """Which of :data:`FORMATS` ``path`` holds (by content, not by name); a MapError naming
    the file when it is none of them."""
    p = Path(path)
    if p.is_dir():
        if any(p.glob("*_own.csv")):
            return "folder"
        raise MapError(f"{p}: a folder of AIS tracks holds <day>_<MMSI>_own.csv files; this "
                       "one has none")
    try:
        with _open(p) as f:
            head = f.read(SNIFF_BYTES)
    except (OSError, EOFError) as exc:
        raise MapError(f"{p.name}: cannot be read ({exc})") from None
    lines = [ln.strip() for ln in head.splitlines() if ln.strip()]
    first = lines[0].lstrip("\ufeff") if lines else ""
    cells = [c.strip().strip('"').lower() for c in first.lstrip("#").split(",")]
    if first.startswith("#") and "timestamp" in cells and "mmsi" in cells:
        return "dma"
    if {"mmsi", "basedatetime", "lat", "lon"} <= set(cells):
        return "marinecadastre"
    if any(SENTENCE.search(ln) for ln in lines[:200]):
        return "nmea"
    raise MapError(f"{p.name}: not an AIS file this reader knows (NMEA !AIVDM sentences, a "
                   "MarineCadastre or DMA CSV, or a folder of per-ship CSVs)")


def is_json(path: str | Path) -> bool:
    """Whether a traffic file is the JSON of scripted targets (its first character is
    ``{``) rather than AIS."""
    p = Path(path)
    if p.is_dir() or not p.is_file():
        return False
    with open(p, "rb") as f:
        head = f.read(4096).lstrip(b"\xef\xbb\xbf \t\r\n")
    return head[:1] == b"{"


def read_log(path: str | Path, bbox: tuple[float, float, float, float] | None = None,
             fmt: str | None = None) -> AisLog:
    """The AIS log of a file or folder (see the module doc), keeping the fixes inside
    ``bbox`` (lon_min, lat_min, lon_max, lat_max; deg) only."""
    p = input_path(path, "AIS", folder_ok=True)
    kind = fmt or detect(p)
    if kind not in FORMATS:
        raise ParameterError(f"AIS format must be one of {', '.join(FORMATS)}, got "
                             f"{shown(kind)!r}")
    col = _Collector(AisLog(p.name, kind), bbox)
    {"nmea": _read_nmea, "marinecadastre": _read_marinecadastre, "dma": _read_dma,
     "folder": _read_folder}[kind](p, col)
    log = col.finish()
    if not log.tracks:
        seen = log.counts["off the map"]
        raise MapError(f"{p.name}: no AIS position on the map" + (
            f" ({seen} fixes, all outside the map's box {_box(bbox)})" if seen and bbox
            else ""))
    return log


def _box(b: tuple[float, float, float, float] | None) -> str:
    return "" if b is None else f"lon {b[0]:.4f}..{b[2]:.4f}, lat {b[1]:.4f}..{b[3]:.4f}"


# -- times and numbers -----------------------------------------------------------------------------
def parse_time(text: str, where: str, dayfirst: bool = False) -> float:
    """An ISO 8601 time (``Z``, an offset, or none: UTC), a DMA ``dd/mm/yyyy HH:MM:SS``
    time (``dayfirst``) or unix seconds, as unix seconds."""
    s = text.strip()
    try:
        if dayfirst:
            d = datetime.strptime(s, "%d/%m/%Y %H:%M:%S")
        else:
            d = datetime.fromisoformat(s.replace("Z", "+00:00").replace("z", "+00:00"))
    except ValueError:
        raise ParameterError(f"{where}: {shown(text)!r} is not a time (ISO 8601, e.g. "
                             "2022-07-05T17:00:00Z" + (", or dd/mm/yyyy HH:MM:SS"
                                                        if dayfirst else "") + ")") from None
    if d.tzinfo is None:
        d = d.replace(tzinfo=timezone.utc)
    return d.timestamp()


def _float(text: str, where: str, blank: float = math.nan) -> float:
    s = text.strip()
    if not s:
        return blank
    try:
        v = float(s)
    except ValueError:
        raise ParameterError(f"{where}: {shown(text)!r} is not a number") from None
    if not math.isfinite(v):
        raise ParameterError(f"{where}: {shown(text)!r} is not a finite number")
    return v


def _mmsi(text: str, where: str) -> int:
    s = text.strip()
    if not s.isdigit() or len(s) > 9:
        raise ParameterError(f"{where} must be a number of up to 9 digits, got "
                             f"{shown(text)!r}")
    return int(s)


# -- CSV layouts ------------------------------------------------------------------------------
def _rows(f: IO[str], name: str, required: tuple[str, ...], comment_header: bool = False
          ) -> Iterator[tuple[int, dict[str, str]]]:
    """(line number, row by lower-case column) of a CSV with a header naming ``required``."""
    reader = csv.reader(f)
    try:
        header = next(reader)
    except StopIteration:
        raise MapError(f"{name}: empty file") from None
    if comment_header and header:
        header[0] = header[0].lstrip("#")
    cols = [c.strip().lstrip("\ufeff").lower() for c in header]
    missing = [c for c in required if c not in cols]
    if missing:
        raise MapError(f"{name}: line 1: the header lacks {', '.join(missing)}")
    for row in reader:
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(cols):
            raise ParameterError(f"{name}: line {reader.line_num}: {len(row)} fields, the "
                                 f"header has {len(cols)}")
        yield reader.line_num, dict(zip(cols, row, strict=True))


def _read_marinecadastre(p: Path, col: _Collector) -> None:
    with _open(p) as f:
        for ln, r in _rows(f, p.name, ("mmsi", "basedatetime", "lat", "lon", "sog", "cog",
                                       "heading")):
            w = f"{p.name}: line {ln}"
            mmsi = _mmsi(r["mmsi"], f"{w}: MMSI")
            t = parse_time(r["basedatetime"], f"{w}: BaseDateTime")
            status = _float(r.get("status", ""), f"{w}: Status", -1.0)
            col.fix(mmsi, t, _float(r["lon"], f"{w}: LON"), _float(r["lat"], f"{w}: LAT"),
                    _float(r["sog"], f"{w}: SOG"), _float(r["cog"], f"{w}: COG"),
                    _float(r["heading"], f"{w}: Heading"), int(status))
            col.static_data(mmsi, length=_float(r.get("length", ""), f"{w}: Length"),
                            beam=_float(r.get("width", ""), f"{w}: Width"),
                            draught=_float(r.get("draft", ""), f"{w}: Draft"),
                            ship_type=_type(r.get("vesseltype", ""), f"{w}: VesselType"),
                            name=r.get("vesselname", "").strip())


def _type(text: str, where: str) -> int | None:
    v = _float(text, where)
    return int(v) if math.isfinite(v) and 0 < v < 100 else None


def _read_dma(p: Path, col: _Collector) -> None:
    with _open(p) as f:
        for ln, r in _rows(f, p.name, ("timestamp", "mmsi", "latitude", "longitude", "sog",
                                       "cog", "heading"), comment_header=True):
            w = f"{p.name}: line {ln}"
            if r.get("type of mobile", "").strip().lower() in ("base station", "aton",
                                                                "search and rescue"
                                                                " transponder"):
                col.log.counts["not a ship"] += 1
                continue
            mmsi = _mmsi(r["mmsi"], f"{w}: MMSI")
            t = parse_time(r["timestamp"], f"{w}: Timestamp", dayfirst=True)
            text = r.get("navigational status", "").strip().lower()
            col.fix(mmsi, t, _float(r["longitude"], f"{w}: Longitude"),
                    _float(r["latitude"], f"{w}: Latitude"), _float(r["sog"], f"{w}: SOG"),
                    _float(r["cog"], f"{w}: COG"), _float(r["heading"], f"{w}: Heading"),
                    DMA_STATUS.get(text, -1))
            a, b = (_float(r.get(k, ""), f"{w}: {k.upper()}") for k in ("a", "b"))
            c, d = (_float(r.get(k, ""), f"{w}: {k.upper()}") for k in ("c", "d"))
            length = _float(r.get("length", ""), f"{w}: Length")
            beam = _float(r.get("width", ""), f"{w}: Width")
            col.static_data(mmsi, length=length if math.isfinite(length) else a + b,
                            beam=beam if math.isfinite(beam) else c + d,
                            draught=_float(r.get("draught", ""), f"{w}: Draught"),
                            name=r.get("name", "").strip())


def _read_folder(p: Path, col: _Collector) -> None:
    for own in sorted(p.glob("*_own.csv")):
        parts = own.name[:-len("_own.csv")].split("_")
        mmsi = _mmsi(parts[-1], f"{own.name}: the MMSI in the file's name")
        with _open(own) as f:
            last = None  # the epoch of the message the last row was
            for ln, r in _rows(f, own.name, ("t", "status", "heading", "course", "speed",
                                             "inter_lat", "inter_lon")):
                w = f"{own.name}: line {ln}"
                if "epoch" in r:  # rows on the 6 s grid that repeat one message are one fix
                    epoch = _float(r["epoch"], f"{w}: epoch")
                    if epoch == last:
                        col.log.counts["repeated rows"] += 1
                        continue
                    last = epoch
                col.fix(mmsi, parse_time(r["t"], f"{w}: t"),
                        _float(r["inter_lon"], f"{w}: inter_lon"),
                        _float(r["inter_lat"], f"{w}: inter_lat"),
                        _float(r["speed"], f"{w}: speed"), _float(r["course"], f"{w}: course"),
                        _float(r["heading"], f"{w}: heading"),
                        int(_float(r["status"], f"{w}: status", -1.0)))
        static = own.with_name(own.name[:-len("_own.csv")] + "_static.csv")
        if not static.is_file():
            col.log.counts["no static data"] += 1
            continue
        with _open(static) as f:
            for ln, r in _rows(f, static.name, ("length", "width", "draught")):
                w = f"{static.name}: line {ln}"
                col.static_data(mmsi, length=_float(r["length"], f"{w}: length"),
                                beam=_float(r["width"], f"{w}: width"),
                                draught=_float(r["draught"], f"{w}: draught"),
                                ship_type=_type(r.get("ship_type", ""), f"{w}: ship_type"))
                break


# -- NMEA -------------------------------------------------------------------------------------
#: An NMEA tag block and its fields.
TAG_BLOCK = re.compile(r"\\([^\\]*)\\")
#: Message types by a payload's first character (6-bit ASCII armouring).
WANTED = {"1": 1, "2": 2, "3": 3, "5": 5, "B": 18, "C": 19, "H": 24}


def _sentence_time(line: str, start: int, where: str) -> float | None:
    """The time of a sentence that begins at ``start`` of ``line``: its tag block's ``c:``
    (unix s or ms), else a leading time column; None where the line has none."""
    head = line[:start]
    for block in TAG_BLOCK.findall(head):
        for item in block.split("*")[0].split(","):
            if item.startswith("c:"):
                v = _float(item[2:], f"{where}: tag block time")
                return v / 1000.0 if v > 1e11 else v
    lead = head.strip().strip(",;").strip()
    lead = TAG_BLOCK.sub("", lead).strip().strip(",;").strip()
    if not lead:
        return None
    try:
        v = float(lead)
    except ValueError:
        return parse_time(lead, f"{where}: time column")
    if not math.isfinite(v):
        raise ParameterError(f"{where}: time column {shown(lead)!r} is not a time")
    return v / 1000.0 if v > 1e11 else v


def _read_nmea(p: Path, col: _Collector) -> None:
    from pyais import NMEAMessage
    from pyais.exceptions import AISBaseException

    counts = col.log.counts
    pending: dict[tuple[str, str], tuple[float, str, list[Any]]] = {}
    with _open(p) as f:
        for ln, line in enumerate(f, 1):
            m = SENTENCE.search(line)
            if m is None:
                if line.strip():
                    counts["not AIS"] += 1
                continue
            where = f"{p.name}: line {ln}"
            t = _sentence_time(line, m.start(), where)
            if t is None:
                raise ParameterError(f"{where}: no time (a tag block \\c:...\\ or a leading "
                                     "time column): a replay needs each sentence's time")
            raw = line[m.start():].strip()
            fields = raw.split(",")
            if len(fields) < 7 or not fields[5]:
                counts["malformed sentences"] += 1
                continue
            try:
                msg = NMEAMessage(raw.encode("ascii", "replace"))
            except AISBaseException:
                counts["malformed sentences"] += 1
                continue
            if not msg.is_valid:
                counts["bad checksum"] += 1
                continue
            head = fields[5][0]
            if msg.frag_cnt > 1:
                key = (str(msg.seq_id), str(msg.channel))
                if msg.frag_num == 1:
                    if key in pending:
                        counts["incomplete multi-part"] += 1
                    pending[key] = (t, head, [msg])
                    continue
                got = pending.get(key)
                if got is None or len(got[2]) != msg.frag_num - 1 or t - got[0] > \
                        FRAGMENT_WAIT_S:
                    counts["incomplete multi-part"] += 1
                    pending.pop(key, None)
                    continue
                got[2].append(msg)
                if msg.frag_num < msg.frag_cnt:
                    continue
                del pending[key]
                head = got[1]  # the message type is in the first part's payload
                try:
                    msg = NMEAMessage.assemble_from_iterable(got[2])
                except AISBaseException:
                    counts["malformed sentences"] += 1
                    continue
            kind = WANTED.get(head)
            if kind is None:
                counts["other messages"] += 1
                continue
            try:
                d = msg.decode()
            except (AISBaseException, ValueError, IndexError):
                counts["malformed sentences"] += 1
                continue
            _message(d, kind, t, col)
    counts["incomplete multi-part"] += len(pending)


def _message(d: Any, kind: int, t: float, col: _Collector) -> None:
    """One decoded message into the collector."""
    mmsi = int(d.mmsi)
    if kind in (1, 2, 3, 18, 19):
        status = int(d.status) if kind <= 3 else -1
        col.fix(mmsi, t, float(d.lon), float(d.lat), float(d.speed), float(d.course),
                float(d.heading), status)
    if kind in (5, 19) or (kind == 24 and int(d.partno) == 1):
        length = float(d.to_bow + d.to_stern)
        beam = float(d.to_port + d.to_starboard)
        extra: dict[str, Any] = {}
        if kind == 5:
            extra["draught"] = float(d.draught) if d.draught else None
        ship_type = int(d.ship_type)
        col.static_data(mmsi, length=length or None, beam=beam or None,
                        ship_type=ship_type if 0 < ship_type < 100 else None,
                        name=str(getattr(d, "shipname", "") or "").strip(), **extra)
    if kind == 24 and int(d.partno) == 0:
        col.static_data(mmsi, name=str(d.shipname or "").strip())
