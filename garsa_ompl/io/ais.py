"""Real traffic: an AIS file read for a map (:func:`read_ais`), cleaned into trips, and the
trips as the targets of an encounter (:class:`AisTraffic`).

Cleaning, in this order, each step counted (``--verbose`` prints the counts):

1. **fixes off the map**: outside the map's lon/lat box, dropped as the file streams
   (:mod:`~garsa_ompl.io.ais_read`);
2. **duplicates**: a second fix of one ship at the same second (two receivers, a repeated
   sentence), dropped;
3. **jumps**: a fix that implies more than :data:`MAX_KN` from the ship's last kept fix
   (beyond :data:`JUMP_SLACK_M` of position noise), dropped;
4. **trips**: a silence longer than :data:`GAP_S` splits a ship's fixes into trips, each a
   target of its own (``MMSI``, then ``MMSI#2``, ...); a trip of one fix is dropped;
5. **moored**: where a ship reports status 1 (at anchor) or 5 (moored), or stays under
   :data:`MOORED_KN` for :data:`MOORED_S`, it is held still at the span's median position,
   at speed 0: a fixed obstacle, not a ship drifting by its GPS noise.

As targets (:meth:`AisTraffic.targets`), a ship silent at her berth between two trips lies
there in between: one that ends a trip under :data:`LAY_MS` and begins her next within
:data:`LAY_M` of it stays there, still, until her next trip begins.

Times stay unix seconds here; :meth:`Trip.target` makes them seconds from own ship's
departure. Positions are the waterway's local frame (m), courses and headings local radians
(counter-clockwise from +x; true north turned by the grid convergence), speeds m/s.
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
from pyproj import Transformer

from ..encounter.targets import KN, Target, Track
from ..errors import ParameterError
from ..polyline import arc_length
from ..water.waterway import WGS84, Waterway, to_lonlat
from .ais_read import AisLog, AisStatic, AisTrack, parse_time, read_log
from .traffic import local_heading

#: Fastest a ship is believed (kn): a fix implying more is a jump.
MAX_KN = 50.0
#: Position noise (m) a jump is allowed beyond MAX_KN.
JUMP_SLACK_M = 50.0
#: A silence (s) that splits a ship's fixes into two trips.
GAP_S = 600.0
#: Under this speed (kn) for MOORED_S (s) a ship is moored.
MOORED_KN = 0.5
MOORED_S = 600.0
#: A ship that ends a trip slower than LAY_MS (m/s) and begins her next within LAY_M (m)
#: of it lay there in the silence between (:meth:`AisTraffic.targets`).
LAY_MS = 1.0
LAY_M = 50.0
#: Navigational status codes of a ship that does not move: at anchor, moored.
MOORED_STATUS = (1, 5)
#: Dimensions (m) of a ship whose static data the file lacks: small craft (AIS types 30-37,
#: fishing, sailing, pleasure) and any other ship.
SMALL_CRAFT = (20.0, 5.0)
UNKNOWN_SHIP = (100.0, 16.0)


@dataclass(frozen=True)
class Trip:
    """One ship's cleaned fixes between two silences, as a :class:`Track` named by the trip
    (its times unix seconds, positions local m, ``sog`` m/s, ``cog`` and ``heading`` local
    rad, heading NaN where not reported, these three float32), where it is ``moored`` (held
    still there) and its static data."""

    mmsi: int
    fixes: Track
    moored: np.ndarray
    static: AisStatic

    @property
    def name(self) -> str:
        return self.fixes.name

    @property
    def t(self) -> np.ndarray:
        return self.fixes.t

    @property
    def xy(self) -> np.ndarray:
        return self.fixes.xy

    @property
    def sog(self) -> np.ndarray:
        return self.fixes.sog

    @property
    def cog(self) -> np.ndarray:
        return self.fixes.cog

    @property
    def heading(self) -> np.ndarray:
        return self.fixes.heading

    @property
    def status(self) -> np.ndarray:
        return self.fixes.status

    @property
    def length(self) -> float:
        """The ship's length (m): its static data, else :data:`SMALL_CRAFT` or
        :data:`UNKNOWN_SHIP`."""
        return self.static.length or self._default()[0]

    @property
    def beam(self) -> float:
        """The ship's beam (m), likewise."""
        return self.static.beam or self._default()[1]

    def _default(self) -> tuple[float, float]:
        kind = self.static.ship_type
        return SMALL_CRAFT if kind is not None and 30 <= kind <= 37 else UNKNOWN_SHIP

    @property
    def distance(self) -> float:
        """How far the ship sails on the trip (m, along its fixes)."""
        return float(arc_length(self.xy)[-1]) if len(self.xy) > 1 else 0.0

    @property
    def underway(self) -> tuple[int, int]:
        """The first and last fix (indices) of the trip that are not moored: its passage
        between berths (both -1 for a trip moored throughout)."""
        free = np.flatnonzero(~self.moored)
        if len(free) == 0:
            return -1, -1
        return int(free[0]), int(free[-1])

    def at(self, t: float) -> np.ndarray:
        """The position (m) at unix time ``t`` (interpolated; the ends beyond)."""
        return np.array([np.interp(t, self.t, self.xy[:, 0]),
                         np.interp(t, self.t, self.xy[:, 1])])

    def track(self, t0: float) -> Track:
        """The trip as a recorded :class:`Track`, its times seconds from ``t0`` (unix s)."""
        return dataclasses.replace(self.fixes, t=self.t - t0)

    def target(self, t0: float, lies_until: float | None = None) -> Target:
        """The trip as an encounter target, times from ``t0`` (unix s); with ``lies_until``
        (unix s, after its last fix) it lies still at its last position until then."""
        tr = self.track(t0)
        if lies_until is not None and lies_until > self.t[-1]:
            f = self.fixes
            tr = Track(f.name, np.append(tr.t, lies_until - t0), np.vstack([f.xy, f.xy[-1:]]),
                       np.append(f.sog, np.float32(0.0)), np.append(f.cog, f.cog[-1]),
                       np.append(f.heading, f.heading[-1]), np.append(f.status, f.status[-1]))
        hd = self.heading[0] if math.isfinite(self.heading[0]) else self.cog[0]
        return Target(self.name, (float(self.xy[0, 0]), float(self.xy[0, 1])),
                      float(hd) if math.isfinite(hd) else 0.0, float(self.sog[0]),
                      float(self.length), float(self.beam), start_s=0.0, track=tr,
                      draught=self.static.draught)


@dataclass
class AisTraffic:
    """An AIS file's trips on a map and what cleaning counted."""

    source: str
    format: str
    trips: list[Trip]
    counts: Counter[str] = field(default_factory=Counter)

    @property
    def span(self) -> tuple[float, float]:
        """The first and last fix of all trips (unix s)."""
        return (min(float(tr.t[0]) for tr in self.trips),
                max(float(tr.t[-1]) for tr in self.trips))

    def trips_of(self, mmsi: int) -> list[Trip]:
        """The trips of one ship, in time order; a ParameterError naming the ship when the
        file has none on the map."""
        out = [tr for tr in self.trips if tr.mmsi == mmsi]
        if not out:
            raise ParameterError(f"{self.source}: no AIS track of MMSI {mmsi} on the map "
                                 f"({len({tr.mmsi for tr in self.trips})} ships are)")
        return out

    def passages(self, min_m: float = 1000.0) -> list[Trip]:
        """The trips in which a ship sails at least ``min_m`` (m) under way."""
        out = []
        for tr in self.trips:
            a, b = tr.underway
            if a >= 0 and b > a and float(arc_length(tr.xy[a:b + 1])[-1]) >= min_m:
                out.append(tr)
        return out

    def targets(self, depart: float, until: float = math.inf, without: str | None = None
                ) -> list[Target]:
        """Every trip on the scene between ``depart`` and ``until`` (unix s) but the one
        named ``without`` (own ship's), as targets timed from ``depart``. A ship silent
        between two trips that ends one slower than ``LAY_MS`` and begins the next within
        ``LAY_M`` of where she was lay there in between (at her berth, her AIS off or not
        received): her target stays there, still, until her next trip begins; not where a
        trip of her is own ship's (own ship is then where she lay)."""
        own = next((tr.mmsi for tr in self.trips if tr.name == without), None)
        out = []
        for k, tr in enumerate(self.trips):
            if tr.name == without:
                continue
            lies = None
            nxt = self.trips[k + 1] if k + 1 < len(self.trips) else None
            if (nxt is not None and nxt.mmsi == tr.mmsi != own and float(tr.sog[-1]) < LAY_MS
                    and float(np.hypot(*(nxt.xy[0] - tr.xy[-1]))) <= LAY_M):
                lies = float(nxt.t[0]) - 1.0
            if max(float(tr.t[-1]), lies or -math.inf) >= depart and tr.t[0] <= until:
                out.append(tr.target(depart, lies))
        return out

    def seen(self, depart: float, without: str | None = None) -> list[Track]:
        """Every trip but the one named ``without`` as recorded, times from ``depart`` (unix
        s): the log a receiver keeps, each fix of which tells an encounter where ships go
        from the moment it was logged on (:mod:`~garsa_ompl.encounter.seen`)."""
        return [tr.track(depart) for tr in self.trips if tr.name != without]

    def line(self) -> str:
        """The cleaning counts in one line (for ``--verbose``)."""
        c = self.counts
        keys = ("fixes", "off the map", "no position", "duplicates", "jumps", "trips",
                "single fixes", "moored spans", "moored ships", "bad checksum",
                "malformed sentences", "incomplete multi-part", "other messages", "not AIS",
                "not a ship", "no static data")
        return f"{self.source} ({self.format}): " + ", ".join(
            f"{k} {c[k]}" for k in keys if c.get(k))


def map_box(waterway: Waterway, margin_m: float = 500.0) -> tuple[float, float, float, float]:
    """The map's lon/lat box (deg), ``margin_m`` beyond the water's extent."""
    x0, y0, x1, y1 = waterway.water.bounds
    x0, y0, x1, y1 = x0 - margin_m, y0 - margin_m, x1 + margin_m, y1 + margin_m
    s = np.linspace(0.0, 1.0, 33)
    ring = np.vstack([np.column_stack([x0 + s * (x1 - x0), np.full_like(s, y0)]),
                      np.column_stack([x0 + s * (x1 - x0), np.full_like(s, y1)]),
                      np.column_stack([np.full_like(s, x0), y0 + s * (y1 - y0)]),
                      np.column_stack([np.full_like(s, x1), y0 + s * (y1 - y0)])])
    ll = to_lonlat(waterway, ring)
    return (float(ll[:, 0].min()), float(ll[:, 1].min()), float(ll[:, 0].max()),
            float(ll[:, 1].max()))


def read_ais(path: str | Path, waterway: Waterway, fmt: str | None = None) -> AisTraffic:
    """The cleaned trips (see the module doc) of an AIS file or folder on ``waterway``."""
    log = read_log(path, map_box(waterway), fmt)
    return clean(log, waterway)


def clean(log: AisLog, waterway: Waterway) -> AisTraffic:
    """A read log's trips on ``waterway``, cleaned as the module doc says."""
    counts = Counter(log.counts)
    to_local = Transformer.from_crs(WGS84, waterway.crs, always_xy=True)
    trips: list[Trip] = []
    for mmsi in list(log.tracks):  # each ship's raw fixes go once its trips are made
        raw = log.tracks.pop(mmsi)
        static = log.static.get(mmsi, AisStatic())
        if mmsi not in log.static and log.format != "folder":  # the folder's reader counts
            counts["no static data"] += 1  # the ships without a static file itself
        xy = np.column_stack(to_local.transform(raw.lon, raw.lat))
        keep = _deduplicate(raw.t, counts) & np.all(np.isfinite(xy), axis=1)
        keep = _without_jumps(raw.t, xy, keep, counts)
        idx = np.flatnonzero(keep)
        pieces = np.split(idx, np.flatnonzero(np.diff(raw.t[idx]) > GAP_S) + 1)
        pieces = [p for p in pieces if len(p)]
        for k, piece in enumerate(pieces):
            if len(piece) < 2:
                counts["single fixes"] += 1
                continue
            name = str(mmsi) if k == 0 else f"{mmsi}#{k + 1}"
            trips.append(_trip(mmsi, name, raw, xy, piece, static, waterway, counts))
    counts["trips"] = len(trips)
    if not trips:
        raise ParameterError(f"{log.source}: no ship's track on the map has two fixes")
    return AisTraffic(log.source, log.format, trips, counts)


def _deduplicate(t: np.ndarray, counts: Counter[str]) -> np.ndarray:
    """False at a second fix within the same second as the one before it."""
    keep = np.ones(len(t), bool)
    keep[1:] = np.floor(t[1:]) != np.floor(t[:-1])
    counts["duplicates"] += int((~keep).sum())
    return keep


def _without_jumps(t: np.ndarray, xy: np.ndarray, keep: np.ndarray, counts: Counter[str]
                   ) -> np.ndarray:
    """``keep`` without the fixes that imply more than MAX_KN from the last kept fix."""
    out = keep.copy()
    last = -1
    limit = MAX_KN * KN
    for i in np.flatnonzero(keep):
        if last >= 0:
            d = math.hypot(xy[i, 0] - xy[last, 0], xy[i, 1] - xy[last, 1])
            if d > limit * (t[i] - t[last]) + JUMP_SLACK_M:
                out[i] = False
                counts["jumps"] += 1
                continue
        last = int(i)
    return out


def _trip(mmsi: int, name: str, raw: AisTrack, xy_all: np.ndarray, piece: np.ndarray,
          static: AisStatic, waterway: Waterway, counts: Counter[str]) -> Trip:
    t = raw.t[piece]
    xy = xy_all[piece].copy()
    sog_kn = raw.sog[piece].astype(float)
    status = raw.status[piece]
    moored = np.isin(status, MOORED_STATUS)
    slow = np.nan_to_num(sog_kn, nan=np.inf) < MOORED_KN
    for a, b in _runs(slow):
        if t[b] - t[a] >= MOORED_S:
            moored[a:b + 1] = True
    sog = np.nan_to_num(sog_kn * KN, nan=0.0)
    for a, b in _runs(moored):
        xy[a:b + 1] = np.median(xy[a:b + 1], axis=0)
        sog[a:b + 1] = 0.0
        counts["moored spans"] += 1
    if moored.all():
        counts["moored ships"] += 1
    cog = local_heading(waterway, xy, raw.cog[piece].astype(float)).astype(np.float32)
    heading = local_heading(waterway, xy, raw.heading[piece].astype(float)).astype(np.float32)
    return Trip(mmsi, Track(name, t, xy, sog.astype(np.float32), cog, heading,
                            status.astype(np.int8)), moored, static)


def _runs(flag: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of every run of True in ``flag``."""
    f = np.concatenate([[False], flag.astype(bool), [False]])
    d = np.diff(f.astype(np.int8))
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1, strict=True))


def parse_depart(text: str) -> float:
    """``--depart`` (ISO 8601, UTC where it names no zone) as unix seconds."""
    return parse_time(text, "--depart")


def iso(t: float) -> str:
    """Unix seconds as an ISO 8601 UTC time (to the second)."""
    return datetime.fromtimestamp(round(t), timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
