"""Other ships: :class:`Target` (a ship with its size and how it moves) and its true state at a
time. No file formats here (:mod:`garsa_ompl.io.traffic` and :mod:`garsa_ompl.io.ais` read
them into these).

A target moves in one of three ways: straight at its course and speed from its position; along
its own waypoints (``route``, local m) at its speed, and straight on along the last leg after
the last; or as recorded (``track``, an AIS track: positions at times, interpolated). It is on
the scene from ``start_s`` seconds after own ship's departure (at its position; a recorded
track from its first fix to its last). All in the waterway's local frame: metres, seconds,
headings in radians counter-clockwise from +x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ParameterError
from ..polyline import arc_length
from ..validate import is_number, polyline

#: Knots to metres per second.
KN = 1852.0 / 3600.0
#: Fixes further apart than this (s) have a silence between them (a ship under way reports
#: every 2-10 s, class B every 30 s): across it a ship moves as she made good, not as the
#: last fix said (:meth:`Track.state`).
SILENCE_S = 60.0
#: Slower than this (m/s) made good, a ship keeps the heading she reported.
MOVED_MS = 0.5


@dataclass(frozen=True)
class TargetState:
    """Where a target is at a time: position (m), heading (rad), speed (m/s)."""

    x: float
    y: float
    heading: float
    speed: float

    @property
    def xy(self) -> np.ndarray:
        return np.array([self.x, self.y])

    @property
    def velocity(self) -> np.ndarray:
        return np.array([self.speed * math.cos(self.heading),
                         self.speed * math.sin(self.heading)])


@dataclass(frozen=True)
class Track:
    """A recorded motion (AIS): times ``t`` (s from own ship's departure, increasing),
    positions ``xy`` (m), speed over ground ``sog`` (m/s), course over ground ``cog`` (rad)
    and heading (rad; NaN where not reported) at each; its ship's ``name`` (the MMSI for AIS)
    and, per fix, its navigational status (AIS code; -1 unknown)."""

    name: str
    t: np.ndarray
    xy: np.ndarray
    sog: np.ndarray
    cog: np.ndarray
    heading: np.ndarray
    status: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))

    def headings(self) -> np.ndarray:
        """The heading at each fix (rad): reported, else the course over ground, else the
        direction to the next fix."""
        h = np.where(np.isfinite(self.heading), self.heading, self.cog).astype(float)
        d = np.diff(self.xy, axis=0)
        d = np.vstack([d, d[-1:]]) if len(d) else np.zeros((1, 2))
        return np.where(np.isfinite(h), h, np.arctan2(d[:, 1], d[:, 0]))

    def state(self, t: float) -> TargetState | None:
        """The track at time ``t`` (s): positions interpolated linearly between fixes, the
        heading where reported else the course over ground; None outside the track. Across
        a silence of more than ``SILENCE_S`` between two fixes, her speed and (where she
        moved at ``MOVED_MS`` or more) her course are what she made good between them: the
        SOG and heading of a fix minutes old are not the ship's (a ferry reporting 8 kn,
        then silent at her pier)."""
        times = self.t
        if len(times) == 0 or t < times[0] - 1e-9 or t > times[-1] + 1e-9:
            return None
        k = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 1))
        hd = self.heading[k] if math.isfinite(self.heading[k]) else self.cog[k]
        if k == len(times) - 1:
            x, y = self.xy[k]
            v = float(self.sog[k])
        else:
            span = max(float(times[k + 1] - times[k]), 1e-9)
            f = (t - times[k]) / span
            d = self.xy[k + 1] - self.xy[k]
            x, y = self.xy[k] + f * d
            v = float(self.sog[k] + f * (self.sog[k + 1] - self.sog[k]))
            if span > SILENCE_S:
                v = float(np.hypot(d[0], d[1])) / span
                if v >= MOVED_MS:
                    hd = math.atan2(d[1], d[0])
        if not math.isfinite(hd) and k < len(times) - 1:
            d = self.xy[k + 1] - self.xy[k]
            hd = math.atan2(d[1], d[0])
        return TargetState(float(x), float(y), float(hd if math.isfinite(hd) else 0.0), v)


@dataclass(frozen=True)
class Target:
    """Another ship (see the module doc): its name, position (m) at ``start_s`` (s), course
    (rad, counter-clockwise from +x), speed (m/s), length and beam (m), and optionally its
    waypoints or its recorded track."""

    name: str
    position: tuple[float, float]
    course: float
    speed: float
    length: float = 100.0
    beam: float = 16.0
    route: np.ndarray | None = None
    start_s: float = 0.0
    track: Track | None = None
    #: the ship's draught (m) where known (AIS static data)
    draught: float | None = None

    def __post_init__(self) -> None:
        name = f"target {self.name!r}"
        for key in ("course", "speed", "length", "beam", "start_s"):
            value = getattr(self, key)
            if not (is_number(value) and math.isfinite(float(value))):
                raise ParameterError(f"{name}: {key} must be a finite number, got {value!r}")
        if self.speed < 0 or self.length <= 0 or self.beam <= 0 or self.start_s < 0:
            raise ParameterError(f"{name}: speed and start_s must be >= 0, length and beam > 0")
        if self.route is not None:
            pts = polyline(np.vstack([np.asarray(self.position, float).reshape(1, 2),
                                      np.asarray(self.route, float).reshape(-1, 2)]),
                           f"{name}'s route", min_points=2)
            object.__setattr__(self, "_path", pts)
            object.__setattr__(self, "_s", arc_length(pts))

    def state(self, t: float) -> TargetState | None:
        """The target's true state at time ``t`` (s from own ship's departure), or None when
        it is not on the scene."""
        if self.track is not None:
            return self.track.state(t)
        if t < self.start_s - 1e-9:
            return None
        run = self.speed * (t - self.start_s)
        x0, y0 = self.position
        if self.route is None:
            return TargetState(x0 + run * math.cos(self.course), y0 + run * math.sin(self.course),
                               self.course, self.speed)
        path: np.ndarray = self._path  # type: ignore[attr-defined]
        s: np.ndarray = self._s  # type: ignore[attr-defined]
        k = int(np.clip(np.searchsorted(s, run, side="right") - 1, 0, len(s) - 2))
        d = path[k + 1] - path[k]
        seg = float(np.hypot(*d)) or 1e-9
        heading = math.atan2(d[1], d[0])
        x, y = path[k] + d * ((run - s[k]) / seg)
        return TargetState(float(x), float(y), heading, self.speed)

    @property
    def ends(self) -> float:
        """When the target leaves the scene (s; inf for one that sails on)."""
        return float(self.track.t[-1]) if self.track is not None else math.inf

    def with_motion(self, **changes: Any) -> Target:
        """A copy with some fields changed."""
        import dataclasses

        return dataclasses.replace(self, **changes)
