"""One ship class between every pair of places on one waterway: the rows of the access table.

A pair's row is the best route of ``assess`` for that ship and pair that the ship fits (its
least DWC at least half the beam plus the margin): its rank in ``assess``'s list, SPI, DWC,
length, least charted depth and lowest overhead structure, the same numbers ``assess --json``
gives that route. ``limit`` says what binds it, the least spare of width, depth and overhead
("width 20.8 m at 47.26,-122.38: ...", "charted depth 8.5 m", "bridge 'X': 6.4 m clear"), or,
for a pair the class cannot make, why not: a place on land or too shallow for it, waters not
connected (what closes them, where), or no route wide enough (its narrowest point). Every
row carries the limit's position in the map's CRS.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely

from ..errors import NoRouteError, PointError
from ..io.records import overhead_clearance, route_record
from ..network.attach import anchor, off_water
from ..network.graph import RouteNetwork
from ..network.routes import Route, assess, route_limit
from ..ship import ShipClass
from ..water.places import Place
from ..water.waterway import Waterway

#: A row's route line is the route simplified by this (m): a study's results stay small
#: (55 kB a row unsimplified on Tacoma) and the line stays within it of the route.
ROUTE_TOLERANCE_M = 2.0


@dataclass
class AccessRow:
    """One class and one unordered pair of places (see the module doc); lengths in m, the
    limit's position in the map's CRS, the route (map CRS, simplified by ROUTE_TOLERANCE_M)
    for the JSON."""

    ship: str
    origin: str
    destination: str
    reachable: bool
    limit: str
    limit_xy: tuple[float, float] | None
    spi: float | str | None = None
    min_dwc_m: float | None = None
    mean_dwc_m: float | None = None
    length_m: float | None = None
    min_depth_m: float | None = None
    lowest_overhead_m: float | None = None
    route_rank: int | None = None
    geometry: list[list[float]] = field(default_factory=list)

    def record(self, with_geometry: bool = False) -> dict[str, Any]:
        """The row as the table's columns (``limit_lon``/``limit_lat``: the position)."""
        out: dict[str, Any] = {
            "ship": self.ship, "origin": self.origin, "destination": self.destination,
            "reachable": self.reachable, "spi": self.spi, "min_dwc_m": self.min_dwc_m,
            "mean_dwc_m": self.mean_dwc_m, "length_m": self.length_m,
            "min_depth_m": self.min_depth_m, "lowest_overhead_m": self.lowest_overhead_m,
            "limit": self.limit,
            "limit_lon": None if self.limit_xy is None else self.limit_xy[0],
            "limit_lat": None if self.limit_xy is None else self.limit_xy[1],
            "route_rank": self.route_rank}
        if with_geometry:
            out["geometry"] = self.geometry
        return out


def places_local(waterway: Waterway, places: list[Place]) -> np.ndarray:
    """The places' positions in the waterway's local metres (each from its own CRS)."""
    if not places:
        return np.empty((0, 2))
    return waterway.to_local(np.array([p.in_crs(waterway.map_crs) for p in places]))


def _map_xy(waterway: Waterway, xy: Any) -> tuple[float, float]:
    m = waterway.to_map(np.asarray(xy, float).reshape(1, 2))[0]
    digits = 7 if waterway.map_crs.is_geographic else 2
    return round(float(m[0]), digits), round(float(m[1]), digits)


def access_rows(waterway: Waterway, network: RouteNetwork, ship_class: ShipClass,
                places: list[Place], xi: float, max_routes: int) -> list[AccessRow]:
    """The rows of one class: every unordered pair of ``places`` (file order, origin first),
    assessed on ``network`` (the class's own water) with threshold ``xi`` (m). Each place is
    attached to the network once, and the barriers between two waters found once."""
    local = places_local(waterway, places)
    problems: list[str | None] = []
    anchors: list[Any] = []
    for p in local:
        why = off_water(waterway, float(p[0]), float(p[1]))
        a = None
        if why is None:
            try:
                a = anchor(network, (float(p[0]), float(p[1])))
            except PointError as exc:  # inside a separation zone, say
                why = " ".join(str(exc).split())
        problems.append(why)
        anchors.append(a)
    study = _Pairs(waterway, network, ship_class, places, local, problems, anchors, xi,
                   max_routes)
    return [study.row(i, j) for i in range(len(places)) for j in range(i + 1, len(places))]


@dataclass
class _Pairs:
    """One class's places, attached, and the barriers found between its waters so far."""

    waterway: Waterway
    network: RouteNetwork
    ship_class: ShipClass
    places: list[Place]
    local: np.ndarray
    problems: list[str | None]
    anchors: list[Any]
    xi: float
    max_routes: int
    barriers: dict[tuple[int, int], tuple[float, float] | None] = field(default_factory=dict)

    def row(self, i: int, j: int) -> AccessRow:
        ww, places, local = self.waterway, self.places, self.local
        a, b = places[i], places[j]
        base: dict[str, Any] = {"ship": self.ship_class.name, "origin": a.name,
                                "destination": b.name}
        for k in (i, j):
            if self.problems[k] is not None:
                return AccessRow(**base, reachable=False,
                                 limit=f"{places[k].name!r} is {self.problems[k]} for this "
                                       "class", limit_xy=_map_xy(ww, local[k]))
        s = (float(local[i, 0]), float(local[i, 1]))
        g = (float(local[j, 0]), float(local[j, 1]))
        if math.dist(s, g) < 1.0:  # two names for one place: nothing to sail
            return AccessRow(**base, reachable=True, length_m=0.0,
                             limit="the same place: the two are less than 1 m apart, "
                                   "nothing to sail",
                             limit_xy=_map_xy(ww, s))
        try:
            result = assess(self.network, s, g, xi=self.xi, max_routes=self.max_routes,
                            anchors=(self.anchors[i], self.anchors[j]))
        except NoRouteError as exc:
            return AccessRow(**base, reachable=False, limit=" ".join(str(exc).split()),
                             limit_xy=self._barrier(i, j))
        need = self.ship_class.ship.min_clearance
        fits = [k for k, r in enumerate(result.routes) if r.min_dwc >= need]
        if not fits:
            widest = max(result.routes, key=lambda r: r.min_dwc)
            lim = route_limit(ww, widest)
            return AccessRow(**base, reachable=False,
                             limit=f"width {lim.width:.1f} m, the class needs {need:g} m (half "
                                   f"beam + margin): {lim.text}",
                             limit_xy=_map_xy(ww, lim.xy))
        rank = fits[0]
        route = result.routes[rank]
        rec = route_record(ww, route, rank + 1)
        text, where = _binding(ww, route, self.ship_class, need, rec)
        return AccessRow(**base, reachable=True, limit=text, limit_xy=_map_xy(ww, where),
                         spi=rec["spi"], min_dwc_m=rec["min_dwc_m"],
                         mean_dwc_m=rec["mean_dwc_m"], length_m=rec["length_m"],
                         min_depth_m=rec.get("min_depth_m"),
                         lowest_overhead_m=rec.get("overhead_clearance_m"),
                         route_rank=rank + 1, geometry=_line(ww, route.xy))

    def _barrier(self, i: int, j: int) -> tuple[float, float] | None:
        """Where the first barrier between the waters of places i and j lies (map CRS),
        found once per pair of waters."""
        ww = self.waterway
        pi = ww.part_index(self.anchors[i].point)
        pj = ww.part_index(self.anchors[j].point)
        key = (min(pi, pj), max(pi, pj))
        if key not in self.barriers:
            where = None
            found = ww.barriers(self.anchors[i].point, self.anchors[j].point)
            if found and found[0][1]:
                where = _map_xy(ww, found[0][1][0])
            self.barriers[key] = where
        return self.barriers[key]


def _line(waterway: Waterway, xy: np.ndarray) -> list[list[float]]:
    """A route (local m) simplified by ROUTE_TOLERANCE_M, in the map's CRS."""
    simple = shapely.get_coordinates(shapely.simplify(shapely.LineString(xy),
                                                      ROUTE_TOLERANCE_M))
    digits = 7 if waterway.map_crs.is_geographic else 2
    return np.round(waterway.to_map(simple), digits).tolist()


def _binding(waterway: Waterway, route: Route, ship_class: ShipClass, need: float,
             record: dict[str, Any]) -> tuple[str, tuple[float, float]]:
    """What binds a route the class makes: the least spare (m) of its width over what the
    class needs, of the charted depth over draft + UKC, and of the lowest overhead structure
    over air draft + margin; the text and where (local m). ``record``: the route's
    ``route_record`` (its narrowest point and why)."""
    ship = ship_class.ship
    narrow = record.get("limit_xy")
    at = (waterway.to_local(np.array([narrow]))[0] if narrow is not None
          else route.xy[int(np.argmin(route.width))])
    choices = [(route.min_dwc - need, f"width {route.min_dwc:.1f} m: {record.get('limit', '')}",
                (float(at[0]), float(at[1])))]
    if waterway.has_depths and ship.draft is not None:
        d = waterway.depth_at(route.xy)
        if np.isfinite(d).any():
            k = int(np.nanargmin(d))
            choices.append((float(d[k]) - (ship.draft + ship.ukc),
                            f"charted depth {float(d[k]):.1f} m",
                            (float(route.xy[k, 0]), float(route.xy[k, 1]))))
    low = overhead_clearance(waterway, route.xy)
    if low is not None and ship.air_draft is not None:
        clear, name = low
        spare = clear - (ship.air_draft + ship.air_margin) if math.isfinite(clear) else 0.0
        line = shapely.LineString(route.xy)
        under = [o for o in waterway.overheads if o.name == name and o.geometry.intersects(line)]
        at = (line.intersection(under[0].geometry).representative_point() if under
              else line.interpolate(0.5, normalized=True))
        label = f"{name!r}" if name else "an overhead structure"
        choices.append((spare, f"{label}: {clear:.1f} m clear" if math.isfinite(clear)
                        else f"{label}: clearance not charted", (at.x, at.y)))
    _, text, where = min(choices, key=lambda c: c[0])
    return text, where


__all__ = ["AccessRow", "access_rows", "places_local"]
