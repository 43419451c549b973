"""Own ship as a real ship: where its passage starts and ends (:func:`passage_ends`), and its
run held against what the real ship did in the same water at the same time
(:func:`held_against`).

A real ship starts and ends at a berth or a lock, metres from the shore: closer than a
plan's clearance need. Own ship leaves along the real ship's recorded track until the need
is met (the first fix from departure whose clearance has it), and arrives along it from the
last such fix; the distances sailed that way are reported. All local: metres, seconds from
own ship's departure, radians counter-clockwise from +x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..errors import PointError
from ..field.width_field import RES_MAX
from ..polyline import arc_length
from ..ship import KEEP_FRACTION, ShipProfile
from ..water.waterway import Waterway
from .targets import Target, Track
from .verdict import Encounter, hulls, past_ends


def end_need(ship: ShipProfile) -> float:
    """The clearance (m) a passage's start and goal need for a plan: the ship's own need
    with the field's coarsest tolerance, and enough that the kept fraction of it leaves
    that tolerance."""
    tol = 2.0 * RES_MAX
    return float(max(ship.min_clearance + tol, tol / (1.0 - KEEP_FRACTION)))


@dataclass(frozen=True)
class PassageEnds:
    """Where own ship's planned passage starts and ends on a real track: fix indices,
    positions (m), the real times there (s, the track's clock) and the distances (m)
    sailed along the real track before and after."""

    first: int
    last: int
    start: tuple[float, float]
    goal: tuple[float, float]
    t_start: float
    t_goal: float
    lead_in_m: float
    lead_out_m: float


def passage_ends(track: Track, waterway: Waterway, ship: ShipProfile, depart: float,
                 last: int | None = None) -> PassageEnds:
    """The ends of own ship's passage on the real ``track`` (see the module doc): from its
    position at ``depart`` (s, the track's clock) to its fix ``last`` (default its last),
    moved inwards along the track to the first and last fix with :func:`end_need`. A
    PointError naming the ship when the track never has that clearance."""
    t, xy = track.t, track.xy
    last = len(t) - 1 if last is None else int(last)
    i0 = int(np.searchsorted(t, depart - 1e-6))
    if i0 > last:
        raise PointError(f"{track.name} has ended its passage by the departure time")
    need = end_need(ship)
    c = waterway.clearance(xy[i0:last + 1, 0], xy[i0:last + 1, 1])
    ok = np.flatnonzero(c >= need)
    if len(ok) < 2:
        best = float(c.max()) if len(c) else 0.0
        raise PointError(f"{track.name}'s track never keeps {need:.1f} m from the shore (a "
                         f"{ship.beam:g} m beam, {ship.margin:g} m margin plan needs it at "
                         f"start and goal; the track's most is {best:.1f} m)")
    a, b = i0 + int(ok[0]), i0 + int(ok[-1])
    s = arc_length(xy)
    here = np.array([np.interp(depart, t, xy[:, 0]), np.interp(depart, t, xy[:, 1])])
    lead_in = float(s[a] - s[i0]) + float(np.hypot(*(xy[i0] - here)))
    return PassageEnds(a, b, (float(xy[a, 0]), float(xy[a, 1])),
                       (float(xy[b, 0]), float(xy[b, 1])), float(t[a]), float(t[b]),
                       lead_in, float(s[last] - s[b]))


def held_against(result: Encounter, real: Track, ends: PassageEnds, waterway: Waterway,
                 length: float, beam: float, dt: float = 1.0) -> dict[str, Any]:
    """The ``real`` block of ``summary.json``: the real ship's passage between the same ends
    (time s, length m, least hull distance m to the other ships, least clearance m of its
    positions to the shore) beside own ship's, and the lateral offset (m) of own ship's
    positions from the real track (median, p95, max). ``real``'s times and the record's
    share a clock (s from own ship's departure)."""
    t_end = ends.t_goal
    times = np.arange(ends.t_start, t_end + 1e-9, dt)
    if times[-1] < t_end:
        times = np.append(times, t_end)
    xy = np.column_stack([np.interp(times, real.t, real.xy[:, 0]),
                          np.interp(times, real.t, real.xy[:, 1])])
    head = np.interp(times, real.t, np.unwrap(real.headings()))
    real_hulls = hulls(xy[:, 0], xy[:, 1], head, length, beam)
    least, inner = _least_hull(real_hulls, times, list(result.targets))
    rec = result.record
    own = np.asarray(rec.own, float)
    line = shapely.LineString(real.xy[ends.first:ends.last + 1])
    off = shapely.distance(shapely.points(own[:, :2]), line) if len(own) else np.zeros(0)
    real_clear = waterway.clearance(xy[:, 0], xy[:, 1])
    own_clear = waterway.clearance(own[:, 0], own[:, 1]) if len(own) else np.zeros(1)
    path = float(arc_length(xy)[-1])
    return {
        "mmsi": real.name,
        "departed_along_track_m": round(ends.lead_in_m, 1),
        "arrived_along_track_m": round(ends.lead_out_m, 1),
        "passage_s": round(t_end - ends.t_start, 1),
        "path_length_m": round(path, 1),
        "min_distance_m": None if not math.isfinite(least) else round(least, 1),
        "min_distance_past_ends_m": None if not math.isfinite(inner) else round(inner, 1),
        "min_shore_clearance_m": round(float(real_clear.min()), 1),
        "own": {"passage_s": None if result.arrival_s is None
                else round(result.arrival_s, 1),
                "path_length_m": round(result.path_length_m, 1),
                "min_distance_m": None if not math.isfinite(result.min_distance_m)
                else round(result.min_distance_m, 1),
                "min_distance_past_ends_m": None if not math.isfinite(
                    result.min_distance_past_ends_m)
                else round(result.min_distance_past_ends_m, 1),
                "min_shore_clearance_m": round(float(np.min(own_clear)), 1)},
        "lateral_offset_m": {"median": round(float(np.median(off)), 1) if len(off) else None,
                             "p95": round(float(np.percentile(off, 95)), 1)
                             if len(off) else None,
                             "max": round(float(np.max(off)), 1) if len(off) else None},
    }


def _least_hull(real_hulls: np.ndarray, times: np.ndarray, targets: list[Target]
                ) -> tuple[float, float]:
    """The least distance (m) between the real ship's hulls at ``times`` and every other
    ship's hull at the same times, and the least past the passage's ends
    (:func:`~garsa_ompl.encounter.verdict.past_ends`)."""
    least = inner = math.inf
    for tg in targets:
        states = [tg.state(float(t)) for t in times]
        on = np.array([s is not None for s in states])
        if not on.any():
            continue
        st = np.array([(s.x, s.y, s.heading) for s in states if s is not None])
        th = hulls(st[:, 0], st[:, 1], st[:, 2], tg.length, tg.beam)
        d = np.full(len(times), np.inf)
        d[on] = shapely.distance(real_hulls[on], th)
        d[~np.isfinite(d)] = np.inf
        if np.isfinite(d).any():
            least = min(least, float(d.min()))
            inner = min(inner, past_ends(d))
    return least, inner
