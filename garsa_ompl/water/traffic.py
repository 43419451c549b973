"""Traffic separation schemes (COLREG Rule 10): one-way lanes and separation zones.

A chart's traffic lane parts (S-57 TSSLPT, direction ORIENT) and separation zones (TSEZNE), or
GeoJSON features marked ``"rule": "traffic lane"`` (with ``"orient"``) or ``"separation
zone"``, become :class:`TrafficArea` objects on the waterway (local metres). The rules:

* **Lanes.** A motion inside a lane whose heading deviates from the lane's direction by more
  than :data:`TSS_MAX_DEVIATION` (90 degrees) runs against the traffic and is not valid. At
  exactly 90 degrees nothing of the motion is against the flow: crossing a lane at right angles
  (Rule 10(c)) and joining or leaving it from the side stay valid, going back along it does
  not.
* **Separation zones.** A motion inside a separation zone is valid only within
  :data:`TSS_CROSS_TOLERANCE` (15 degrees) of a right angle to the zone's direction (the long
  axis of its minimum rotated rectangle: a zone is a strip along the traffic): it may cross
  the zone, not run along or across it obliquely.
* A motion is *inside* an area where it reaches more than :data:`TSS_EDGE_M` into it, so a
  path along a lane's edge, outside, is not held to the lane.
* **Pathways.** A route network pathway through a lane is one-way in the lane's direction (its
  net displacement inside the lane decides); one that crosses the lane within the crossing
  tolerance of a right angle stays two-way; one through a separation zone other than at a
  right angle is closed both ways (:meth:`TrafficRules.pathway_direction`).

Directions are radians counter-clockwise from the local +x axis (east); a chart's ORIENT is a
true bearing, converted at the area's centroid through the waterway's CRS.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..errors import article

#: Largest deviation (rad) of a motion's heading from a lane's direction (90 degrees).
TSS_MAX_DEVIATION = math.radians(90.0)
#: "At right angles" holds within this (rad): a lane's direction is charted to a tenth of a
#: degree (ORIENT), and the grid's convergence turns a true bearing by a fraction of one.
TSS_RIGHT_ANGLE_TOLERANCE = math.radians(0.1)
#: A motion in a separation zone must be within this (rad) of a right angle to the zone.
TSS_CROSS_TOLERANCE = math.radians(15.0)
#: Depth (m) a motion must reach into an area to count as inside it.
TSS_EDGE_M = 0.5
#: Chords (m) a curved motion (Dubins) is checked along near traffic areas.
TRAFFIC_CHORD_M = 5.0

#: Directions a pathway may be travelled in, relative to its own orientation (u to v): both
#: ways, u to v only, v to u only, neither (closed). The route enumeration
#: (:mod:`garsa_ompl.network.simple_paths`) takes them per edge.
BOTH, FORWARD, BACKWARD, NEITHER = 0, 1, -1, 2

LANE = "traffic lane"
ZONE = "separation zone"


@dataclass(frozen=True)
class TrafficArea:
    """A lane part or separation zone (local m): ``direction`` (rad, counter-clockwise from
    +x) is a lane's traffic direction or a zone's long axis; ``name`` as charted (or None)."""

    geometry: Any
    kind: str
    direction: float
    name: str | None = None
    #: the charted ORIENT (degrees true) of a lane, for messages
    orient_deg: float | None = None

    def label(self) -> str:
        """"'Northbound Puget Sound Traffic Lane' (traffic lane, 050 deg)"."""
        what = self.kind + (f", {self.orient_deg:03.0f} deg" if self.orient_deg is not None
                            else "")
        return f"'{self.name}' ({what})" if self.name else f"{article(what)} {what}"

    def allows(self, heading: float) -> bool:
        """Whether a motion with ``heading`` (rad) may run inside this area."""
        c = math.cos(heading - self.direction)
        if self.kind == LANE:
            return c >= math.cos(TSS_MAX_DEVIATION + TSS_RIGHT_ANGLE_TOLERANCE)
        return abs(c) <= math.sin(TSS_CROSS_TOLERANCE) + 1e-9


def zone_direction(polygon: Any) -> float:
    """The long axis (rad) of a polygon's minimum rotated rectangle."""
    ring = np.asarray(shapely.minimum_rotated_rectangle(polygon).exterior.coords)
    if len(ring) < 4:
        return 0.0
    sides = np.diff(ring[:3], axis=0)
    k = int(np.argmax(np.hypot(sides[:, 0], sides[:, 1])))
    return math.atan2(sides[k, 1], sides[k, 0])


def bearing_direction(crs: Any, x: float, y: float, bearing_deg: float) -> float:
    """The local direction (rad, counter-clockwise from +x) of a true ``bearing_deg`` (degrees
    clockwise from north) at local point (x, y) m in projected ``crs``."""
    from pyproj import CRS, Geod, Transformer

    wgs = CRS.from_epsg(4326)
    to_ll = Transformer.from_crs(crs, wgs, always_xy=True)
    to_xy = Transformer.from_crs(wgs, crs, always_xy=True)
    lon, lat = to_ll.transform(x, y)
    lon2, lat2, _ = Geod(ellps="WGS84").fwd(lon, lat, bearing_deg, 100.0)
    x2, y2 = to_xy.transform(lon2, lat2)
    return math.atan2(y2 - y, x2 - x)


class TrafficRules:
    """The traffic areas of a waterway, prepared for O(1)-when-far motion checks (metres)."""

    def __init__(self, areas: tuple[TrafficArea, ...] | list[TrafficArea]) -> None:
        self.areas = tuple(areas)
        inner = [shapely.buffer(a.geometry, -TSS_EDGE_M) for a in self.areas]
        keep = [i for i, g in enumerate(inner) if not g.is_empty]
        self.areas = tuple(self.areas[i] for i in keep)
        self._inner = [inner[i] for i in keep]
        for g in self._inner:
            shapely.prepare(g)
        self._boxes = np.array([g.bounds for g in self._inner], float).reshape(-1, 4)
        self.bounds = ((float(self._boxes[:, 0].min()), float(self._boxes[:, 1].min()),
                        float(self._boxes[:, 2].max()), float(self._boxes[:, 3].max()))
                       if len(self._inner) else (math.inf, math.inf, -math.inf, -math.inf))

    def __bool__(self) -> bool:
        return bool(self.areas)

    def _candidates(self, x1: float, y1: float, x2: float, y2: float) -> list[int]:
        b = self._boxes
        lo_x, hi_x = min(x1, x2), max(x1, x2)
        lo_y, hi_y = min(y1, y2), max(y1, y2)
        hit = (b[:, 0] <= hi_x) & (b[:, 2] >= lo_x) & (b[:, 1] <= hi_y) & (b[:, 3] >= lo_y)
        return np.flatnonzero(hit).tolist()

    def near(self, x1: float, y1: float, x2: float, y2: float, pad: float = 0.0) -> bool:
        """Whether a motion's bounding box (grown by ``pad`` m) meets any area's box."""
        x0, y0, xx, yy = self.bounds
        return not (max(x1, x2) + pad < x0 or min(x1, x2) - pad > xx
                    or max(y1, y2) + pad < y0 or min(y1, y2) - pad > yy)

    def blocking(self, x1: float, y1: float, x2: float, y2: float) -> TrafficArea | None:
        """The first area a straight motion (m) runs inside against its rule, or None."""
        if not self.near(x1, y1, x2, y2):
            return None
        cand = self._candidates(x1, y1, x2, y2)
        if not cand:
            return None
        heading = math.atan2(y2 - y1, x2 - x1)
        seg = None
        for i in cand:
            area = self.areas[i]
            if (x1 == x2 and y1 == y2) or area.allows(heading):
                continue
            seg = seg if seg is not None else shapely.LineString([(x1, y1), (x2, y2)])
            if self._inner[i].intersects(seg):
                return area
        return None

    def allows(self, x1: float, y1: float, x2: float, y2: float) -> bool:
        """Whether a straight motion (m) keeps every traffic rule."""
        return self.blocking(x1, y1, x2, y2) is None

    def entry_fraction(self, x1: float, y1: float, x2: float, y2: float) -> float:
        """The fraction (0-1) of a straight motion at which it first enters an area against
        its rule; 1.0 when it keeps every rule."""
        if self.allows(x1, y1, x2, y2):
            return 1.0
        seg = shapely.LineString([(x1, y1), (x2, y2)])
        heading = math.atan2(y2 - y1, x2 - x1)
        first = 1.0
        for i in self._candidates(x1, y1, x2, y2):
            if self.areas[i].allows(heading):
                continue
            part = self._inner[i].intersection(seg)
            if part.is_empty:
                continue
            pts = shapely.get_coordinates(part)
            first = min(first, float(shapely.line_locate_point(
                seg, shapely.points(pts), normalized=True).min()))
        return max(0.0, first - 1e-9)

    def violations(self, xy: np.ndarray) -> list[tuple[int, TrafficArea]]:
        """Every leg (index) of a polyline (m) that runs inside an area against its rule."""
        xy = np.asarray(xy, float)
        out = []
        for k in range(len(xy) - 1):
            area = self.blocking(xy[k, 0], xy[k, 1], xy[k + 1, 0], xy[k + 1, 1])
            if area is not None:
                out.append((k, area))
        return out

    def pathway_direction(self, xy: np.ndarray) -> int:
        """How a pathway polyline (m, tail to head) may be travelled: BOTH, FORWARD (tail to
        head only), BACKWARD or NEITHER (see the module docstring)."""
        xy = np.asarray(xy, float)
        if not self or not self.near(xy[:, 0].min(), xy[:, 1].min(), xy[:, 0].max(),
                                     xy[:, 1].max()):
            return BOTH
        line = shapely.LineString(xy)
        fwd = bwd = True
        for i in self._candidates(xy[:, 0].min(), xy[:, 1].min(), xy[:, 0].max(),
                                  xy[:, 1].max()):
            part = self._inner[i].intersection(line)
            if part.is_empty or part.length < 1.0:
                continue
            net = np.zeros(2)
            for piece in getattr(part, "geoms", [part]):
                c = np.asarray(piece.coords) if piece.geom_type == "LineString" else None
                if c is not None and len(c) >= 2:
                    # the piece in the pathway's own direction
                    a, b = (line.project(shapely.Point(c[0])), line.project(shapely.Point(c[-1])))
                    net += (c[-1] - c[0]) if b >= a else (c[0] - c[-1])
            size = float(np.hypot(*net))
            if size < 1.0:
                continue
            area = self.areas[i]
            heading = math.atan2(net[1], net[0])
            crossing = abs(math.cos(heading - area.direction)) <= math.sin(TSS_CROSS_TOLERANCE)
            if area.kind == LANE:
                if crossing:
                    continue
                along = math.cos(heading - area.direction) > 0.0
                fwd, bwd = fwd and along, bwd and not along
            elif not crossing:
                fwd = bwd = False
        if fwd and bwd:
            return BOTH
        return FORWARD if fwd else BACKWARD if bwd else NEITHER

    def passages(self, xy: np.ndarray) -> list[tuple[TrafficArea, float]]:
        """Each area a polyline (m) runs inside, with the largest deviation (rad) of its legs
        there from the area's direction (a lane's traffic; for a zone, from a right angle
        to its axis)."""
        xy = np.asarray(xy, float)
        out = []
        for area, inner in zip(self.areas, self._inner, strict=True):
            worst = -1.0
            for k in range(len(xy) - 1):
                (x1, y1), (x2, y2) = xy[k], xy[k + 1]
                if (x1 == x2 and y1 == y2) or not inner.intersects(
                        shapely.LineString([(x1, y1), (x2, y2)])):
                    continue
                dev = abs(math.remainder(math.atan2(y2 - y1, x2 - x1) - area.direction,
                                         2 * math.pi))
                worst = max(worst, dev if area.kind == LANE else abs(dev - math.pi / 2))
            if worst >= 0.0:
                out.append((area, worst))
        return out

    @staticmethod
    def rule_of(area: TrafficArea) -> str:
        """The area's rule in words: "one way, headings within 90 deg of 050 deg"."""
        if area.kind == LANE:
            of = (f"{area.orient_deg:03.0f} deg" if area.orient_deg is not None
                  else "its direction")
            return f"one way, headings within {math.degrees(TSS_MAX_DEVIATION):.0f} deg of {of}"
        return (f"crossed only within {math.degrees(TSS_CROSS_TOLERANCE):.0f} deg of a right "
                "angle")

    def describe(self, xy: np.ndarray) -> list[str]:
        """One phrase per area a polyline (m) passes through: "'X' (traffic lane, 050 deg):
        one way, headings within 90 deg of 050 deg"."""
        return [f"{area.label()}: {self.rule_of(area)}" for area, _ in self.passages(xy)]
