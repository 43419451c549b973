"""What a run did, judged: per target the situation, the closest approach, the side it passed
on, whether own ship crossed its track ahead or astern, own ship's largest alterations from
its planned course while the encounter lasted, the DWC where they met, and which rule, if
any, was broken. One evaluator for every follower (ruckig, DWA, VO).

Distances are between hulls (length x beam rectangles at each ship's position and heading,
exact polygon distance), every ``dt`` of the record; a distance of 0 is a collision. Beside
the least distance the run reports the least *past its ends*: a ship nearer own ship at its
start (or at its goal) than she ever comes in between is not counted (a ship moored beside
the berth a real passage leaves from: no manoeuvre keeps a distance the start itself does
not have). The verdict of a target is ``ok`` or what was broken:

* ``collision``; closer than the distance kept (the safe distance in open water, the ship's
  margin in a channel);
* ``met where the channel is too narrow for two (Rule 9)``: the DWC at own ship's position
  at the CPA is under ``(B_own + B_other + 3 margin) / 2`` in a channel;
* head-on (Rule 14): passed starboard to starboard;
* crossing, own ship giving way (Rule 15): crossed ahead of the other;
* crossing, own ship standing on (Rule 17(c)): an alteration to port of more than
  ``PORT_TOLERANCE_DEG`` while the other is on her port side.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely

from ..field.axis import ridge_dwc
from ..network.graph import RouteNetwork
from ..ship import ShipProfile
from .colreg import RULE_OF
from .cpa import relative_bearing
from .record import EncounterSettings, Record
from .simulate import open_water
from .targets import Target

#: A port alteration under this (deg) is steering, not a turn (Rule 17(c)).
PORT_TOLERANCE_DEG = 5.0
#: Coming this much (m) nearer a ship than at the ends is coming nearer (a hull distance
#: sampled every dt wobbles with the headings).
PAST_ENDS_TOL_M = 1.0


def past_ends(d: np.ndarray) -> float:
    """The least of the hull distances ``d`` (m, one ship's, in time order; inf where she is
    not on the scene) that the first and last do not impose (see the module doc): inf when
    none in between is nearer than both ends by ``PAST_ENDS_TOL_M``."""
    d = np.asarray(d, float)
    if len(d) < 3:
        return math.inf
    inner = float(d[1:-1].min())
    return inner if inner < min(float(d[0]), float(d[-1])) - PAST_ENDS_TOL_M else math.inf


@dataclass(frozen=True)
class TargetEncounter:
    """One target's encounter with own ship, judged (see the module doc): distances m,
    times s from departure, angles deg."""

    target: str
    situation: str
    rule: str
    cpa_m: float
    t_cpa_s: float
    passing_side: str
    crossed: str
    own_max_starboard_deg: float
    own_max_port_deg: float
    meeting_dwc_m: float
    channel: bool
    verdict: str

    def to_json(self) -> dict[str, Any]:
        """The ``encounters`` entry of ``summary.json``."""
        return {"target": self.target, "situation": self.situation, "rule": self.rule,
                "cpa_m": round(self.cpa_m, 1), "t_cpa_s": round(self.t_cpa_s, 1),
                "passing_side": self.passing_side, "crossed": self.crossed,
                "own_max_starboard_deg": round(self.own_max_starboard_deg, 1),
                "own_max_port_deg": round(self.own_max_port_deg, 1),
                "meeting_dwc_m": round(self.meeting_dwc_m, 1), "verdict": self.verdict}


@dataclass(frozen=True)
class Encounter:
    """A run of own ship among targets, judged: the ``summary.json`` fields, the per-target
    encounters, and the record itself (positions every ``dt`` s, local m, headings rad
    counter-clockwise from +x, speeds m/s) with the planned path (m)."""

    follower: str
    collisions: tuple[str, ...]
    min_distance_m: float
    safe_distance_m: float
    arrived: bool
    arrival_s: float | None
    path_length_m: float
    cycle_ms: dict[str, float]
    encounters: tuple[TargetEncounter, ...]
    status: str
    reason: str
    record: Record = field(repr=False)
    planned: np.ndarray = field(repr=False)
    targets: tuple[Target, ...] = field(repr=False)
    #: the least hull distance (m) past the run's ends (see the module doc)
    min_distance_past_ends_m: float = math.inf

    @property
    def ok(self) -> bool:
        """Arrived, no collision, every verdict ``ok``."""
        return self.arrived and not self.collisions and all(
            e.verdict == "ok" for e in self.encounters)

    def to_json(self) -> dict[str, Any]:
        """The document ``summary.json`` holds."""
        doc: dict[str, Any] = {
            "follower": self.follower, "collisions": list(self.collisions),
            "min_distance_m": None if not math.isfinite(self.min_distance_m)
            else round(self.min_distance_m, 1),
            "min_distance_past_ends_m": None if not math.isfinite(
                self.min_distance_past_ends_m) else round(self.min_distance_past_ends_m, 1),
            "safe_distance_m": self.safe_distance_m, "arrived": self.arrived,
            "arrival_s": None if self.arrival_s is None else round(self.arrival_s, 1),
            "path_length_m": round(self.path_length_m, 1), "cycle_ms": self.cycle_ms,
            "encounters": [e.to_json() for e in self.encounters],
            "replans": self.record.replans, "status": self.status}
        if self.reason:
            doc["reason"] = self.reason
        return doc

    def __repr__(self) -> str:
        worst = ", ".join(f"{e.target}: {e.situation} {e.cpa_m:.0f} m {e.verdict}"
                          for e in self.encounters)
        return (f"Encounter({self.follower}, {'arrived' if self.arrived else self.status}, "
                f"least distance {self.min_distance_m:.0f} m; {worst})")


def hulls(x: np.ndarray, y: np.ndarray, heading: np.ndarray, length: float, beam: float
          ) -> np.ndarray:
    """Hull rectangles (shapely polygons, (n,)) of ``length`` x ``beam`` m at positions
    (m) and headings (rad); None where the position is NaN."""
    x, y, h = (np.asarray(a, float) for a in (x, y, heading))
    c, s = np.cos(h), np.sin(h)
    a = np.array([0.5, -0.5, -0.5, 0.5, 0.5]) * length
    b = np.array([0.5, 0.5, -0.5, -0.5, 0.5]) * beam
    px = x[:, None] + a[None, :] * c[:, None] - b[None, :] * s[:, None]
    py = y[:, None] + a[None, :] * s[:, None] + b[None, :] * c[:, None]
    out = np.full(len(x), None, dtype=object)
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(h)
    if ok.any():
        out[ok] = shapely.polygons(np.stack([px[ok], py[ok]], axis=-1))
    return out


def judge_run(network: RouteNetwork, record: Record, targets: list[Target],
              ship: ShipProfile, settings: EncounterSettings, follower: str,
              planned: np.ndarray) -> Encounter:
    """The :class:`Encounter` of a finished run (see the module doc); a target met where
    the two ships had no room for the safe distance (:func:`~garsa_ompl.encounter.
    simulate.open_water`, at the CPA) was met in a channel and passes by the margins."""
    t = np.asarray(record.t, float)
    own = np.asarray(record.own, float).reshape(-1, 4)
    own_h = hulls(own[:, 0], own[:, 1], own[:, 2], ship.length, ship.beam)
    planned_h = np.asarray(record.planned_heading, float)
    out: list[TargetEncounter] = []
    least = inner = math.inf
    for k, tg in enumerate(targets):
        st = np.asarray(record.targets[k], float).reshape(-1, 4)
        on = np.isfinite(st[:, 0])
        if not on.any():
            continue
        th = hulls(st[:, 0], st[:, 1], st[:, 2], tg.length, tg.beam)
        d = np.full(len(t), np.inf)
        d[on] = shapely.distance(own_h[on], th[on])
        i = int(np.argmin(d))
        least = min(least, float(d[i]))
        inner = min(inner, past_ends(d))
        sit, start = record.situations.get(k, ("none", math.nan))
        side = float(relative_bearing(own[i, :2], own[i, 2], st[i:i + 1, :2])[0])
        passing = "starboard" if side < 180.0 else "port"
        crossed = _crossed(t, own[:, :2], st[:, :2], on, i)
        stbd = port = port_for_port = 0.0
        if sit != "none":
            end = record.ended.get(k, float(t[i]) + 60.0)
            win = np.flatnonzero((t >= start) & (t <= end) & on)
            if len(win):
                alt = np.degrees(np.remainder(planned_h[win] - own[win, 2] + math.pi,
                                              2 * math.pi) - math.pi)
                stbd, port = float(max(0.0, alt.max())), float(max(0.0, -alt.min()))
                # the bearing of the other from own ship's bow at each of those times
                seen = np.array([relative_bearing(own[j, :2], own[j, 2], st[j:j + 1, :2])[0]
                                 for j in win])
                on_port = seen > 180.0
                if on_port.any():
                    # a turn made for this ship: beyond the alteration to port own ship had
                    # already made when the situation arose (a return to the route begun
                    # before this ship was a risk is not an alteration for it)
                    before = max(0.0, -float(alt[0]))
                    port_for_port = float(max(0.0, -alt[on_port].min() - before))
        xy = own[i:i + 1, :2]
        dwc = float(ridge_dwc(network, xy, network.waterway.clearance(xy[:, 0], xy[:, 1]))[0])
        # met in a channel where, at the CPA, the two had no room for the safe distance
        channel = not open_water(network, (float(own[i, 0]), float(own[i, 1])),
                                 (float(st[i, 0]), float(st[i, 1])), settings.safe_distance,
                                 ship, tg.beam)
        broken = _broken(sit, float(d[i]), passing, crossed, port_for_port, dwc, channel,
                         ship, tg, settings)
        out.append(TargetEncounter(tg.name, sit, RULE_OF[sit], float(d[i]), float(t[i]),
                                   passing, crossed, stbd, port, dwc, channel,
                                   "; ".join(broken) or "ok"))
    cyc = np.asarray(record.cycle_ms, float)
    cycle = ({"median": round(float(np.median(cyc)), 2),
              "p95": round(float(np.percentile(cyc, 95)), 2),
              "max": round(float(cyc.max()), 2)} if len(cyc) else
             {"median": 0.0, "p95": 0.0, "max": 0.0})
    run = float(np.sum(np.hypot(*np.diff(own[:, :2], axis=0).T))) if len(own) > 1 else 0.0
    arrived = record.status == "arrived"
    return Encounter(follower, tuple(e.target for e in out if e.cpa_m <= 0.0), least,
                     float(settings.safe_distance), arrived,
                     float(t[-1]) if arrived and len(t) else None, run, cycle, tuple(out),
                     record.status, "", record, np.asarray(planned, float), tuple(targets),
                     inner)


def _crossed(t: np.ndarray, own: np.ndarray, other: np.ndarray, on: np.ndarray,
             at: int) -> str:
    """Whether own ship crossed the other's track ahead of it (reached the crossing point
    first), astern of it, or not at all (the crossing nearest the CPA, sample ``at``)."""
    idx = np.flatnonzero(on)
    if len(idx) < 2 or len(own) < 2:
        return "no"
    a = shapely.linestrings(own)
    b = shapely.linestrings(other[idx])
    x = shapely.intersection(a, b)
    pts = shapely.get_coordinates(x)
    if len(pts) == 0:
        return "no"
    s_own = shapely.line_locate_point(a, shapely.points(pts))
    s_oth = shapely.line_locate_point(b, shapely.points(pts))
    run_own = np.r_[0.0, np.cumsum(np.hypot(*np.diff(own, axis=0).T))]
    run_oth = np.r_[0.0, np.cumsum(np.hypot(*np.diff(other[idx], axis=0).T))]
    t_own = np.interp(s_own, run_own, t)
    t_oth = np.interp(s_oth, run_oth, t[idx])
    j = int(np.argmin(np.abs(t_own - t[at])))
    return "ahead" if t_own[j] < t_oth[j] else "astern"


def _broken(sit: str, cpa_m: float, passing: str, crossed: str, port: float, dwc: float,
            channel: bool, ship: ShipProfile, tg: Target, settings: EncounterSettings
            ) -> list[str]:
    out = []
    keep = ship.margin if channel else settings.safe_distance
    if cpa_m <= 0.0:
        out.append("collision")
    elif cpa_m < keep:
        out.append(f"closer than the {'margin' if channel else 'safe distance'} "
                   f"({cpa_m:.0f} m < {keep:g} m)")
    both = 0.5 * (ship.beam + tg.beam) + 1.5 * ship.margin
    if channel and sit != "none" and dwc < both:
        out.append(f"met where the channel is too narrow for two (DWC {dwc:.1f} m < "
                   f"{both:.1f} m, Rule 9)")
    if sit == "head-on" and passing == "starboard":
        out.append("passed starboard to starboard (Rule 14)")
    if sit == "crossing-give-way" and crossed == "ahead":
        out.append("crossed ahead of it (Rule 15)")
    if sit == "crossing-stand-on" and port > PORT_TOLERANCE_DEG:
        out.append(f"turned {port:.0f} deg to port for a vessel on her port side "
                   "(Rule 17(c))")
    return out
