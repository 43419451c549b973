"""Why, in a chart's words: why a point is refused (its depth, a named obstacle's buffer, land),
what bounds the water at a place, what separates two waters and where, and what the rules cut
(the --verbose summary)."""

from __future__ import annotations

import math
from collections import Counter
from typing import Any

import numpy as np
import shapely

from ..structures import Barrier, Overhead
from .rules import JOIN_TOLERANCE_M, ChartRules

#: A refusal names the barriers within this (m, or half the start-goal distance) of the
#: straight line between start and goal.
SEPARATION_REACH_M = 500.0
#: What a barrier's kind adds to its count of one in a refusal's chain, per rank (locks 0,
#: overheads next, ..., structures last; a dozen kinds): under one, so fewer barriers win.
RANK_WEIGHT = 0.04


class ChartExplainer:
    """Why a local point is not navigable on the chart (depth, a named obstacle, gate,
    hazard or structure, land), the charted depth at points, the areas refused and why, and
    what the rules cut: a :class:`~garsa_ompl.water.waterway.ChartExplanation`."""

    def __init__(self, polys: list[Any], depth: np.ndarray, band: np.ndarray,
                 coverage: list[Any], rules: ChartRules,
                 overheads: list[Overhead] | None = None,
                 barriers: list[Barrier] | None = None, undepthed: list[Any] | None = None,
                 cut: Counter[str] | None = None, repaired: int = 0,
                 deep: list[Any] | None = None) -> None:
        self._tree = shapely.STRtree(polys)
        self._depth, self._band = depth, band
        self._coverage = shapely.union_all(coverage) if coverage else None
        self.rules = rules
        self._draft, self._ukc, self._tide = rules.draft, rules.ukc, rules.tide
        self._blocking = [o for o in overheads or [] if o.blocks]
        self._air = None if rules.air_draft is None else (rules.air_draft, rules.air_margin)
        self.barriers = list(barriers or [])
        self._barrier_tree = shapely.STRtree([b.geometry for b in self.barriers])
        self._undepthed = shapely.union_all(undepthed) if undepthed else None
        self.cut = Counter(cut or {})
        self.repaired = repaired
        #: the water deep enough before the rules' cuts, with the lock basins (local m)
        self._deep = shapely.union_all(deep) if deep else None

    def depth_at(self, xy: np.ndarray) -> np.ndarray:
        """Charted minimum depth (m, DRVAL1 plus the tide; the larger-scale cell winning)
        at local points ``xy`` (n, 2); NaN where no depth area is charted."""
        xy = np.asarray(xy, float).reshape(-1, 2)
        out = np.full(len(xy), np.nan)
        # bounding boxes from the R-tree, then each candidate polygon (prepared) tests its
        # points at once: far faster than a predicate query of complex polygons point by point
        pts, polys = self._tree.query(shapely.points(xy))
        if len(pts) == 0:
            return out
        hit = np.zeros(len(pts), bool)
        geoms = self._tree.geometries
        order = np.argsort(polys, kind="stable")
        pts, polys = pts[order], polys[order]
        starts = np.flatnonzero(np.r_[True, polys[1:] != polys[:-1]])
        for a, b in zip(starts, np.r_[starts[1:], len(polys)], strict=True):
            poly = geoms[polys[a]]
            shapely.prepare(poly)
            sel = pts[a:b]
            hit[a:b] = shapely.intersects_xy(poly, xy[sel, 0], xy[sel, 1])
        pts, polys = pts[hit], polys[hit]
        if len(pts) == 0:
            return out
        band = self._band[polys]
        top = np.full(len(xy), -np.inf)
        np.maximum.at(top, pts, band)
        keep = band == top[pts]
        depth = np.where(np.isfinite(self._depth[polys]), self._depth[polys], np.inf)
        low = np.full(len(xy), np.inf)
        np.minimum.at(low, pts[keep], depth[keep])
        return np.where(np.isfinite(low), low + self._tide, np.nan)

    def blocking(self) -> list[Overhead]:
        """The overhead structures too low for the ship (cut out of the water)."""
        return list(self._blocking)

    def describe(self, o: Overhead) -> str:
        """Why an overhead structure stops the ship, in one phrase."""
        assert self._air is not None
        return o.describe(*self._air)

    def summary(self) -> str:
        """What the rules cut and mended, in one line ("4 mooring dolphins, 9 lateral buoys
        cut; 2 polygons repaired"), or "" where nothing was."""
        parts = [f"{n} {_plural(k, n)}" for k, n in sorted(self.cut.items())]
        text = (", ".join(parts) + " cut") if parts else ""
        if self.repaired:
            text += ("; " if text else "") + (f"{self.repaired} invalid chart polygon"
                                             f"{'s' if self.repaired > 1 else ''} repaired")
        return text

    def refused_areas(self, water: Any, simplify_m: float = 2.0) -> list[tuple[Any, str]]:
        """The charted areas that are not navigable water for this ship, each with its reason
        (local m, simplified by ``simplify_m`` for display): water too shallow (per charted
        depth), charted land, obstacles, gates and hazards with their safety buffers."""
        polys = np.asarray(self._tree.geometries, dtype=object)
        need = self._draft + self._ukc
        out: list[tuple[Any, str]] = []
        shallow = ~(self._depth + self._tide >= need)
        for d in np.unique(self._depth[shallow & np.isfinite(self._depth)]):
            area = shapely.union_all(polys[shallow & (self._depth == d)]).difference(water)
            if not area.is_empty:
                out.append((area, f"charted {d:g} m deep: draft {self._draft:g} m + UKC "
                                  f"{self._ukc:g} m need {need:g} m"))
        unknown = shallow & ~np.isfinite(self._depth)
        if unknown.any():
            area = shapely.union_all(polys[unknown]).difference(water)
            if not area.is_empty:
                out.append((area, "depth not charted"))
        if self._undepthed is not None and self.rules.assume_depth is None:
            area = self._undepthed.difference(water)
            if not area.is_empty:
                out.append((area, "canal or river without charted depth (--assume-depth M)"))
        for o in self._blocking:
            out.append((o.geometry, "under " + self.describe(o)))
        groups: dict[str, list[Barrier]] = {}
        for b in self.barriers:
            groups.setdefault(b.group, []).append(b)
        for group, members in sorted(groups.items()):
            area = shapely.union_all([b.geometry for b in members]).difference(water)
            if not area.is_empty:
                reason = members[0].reason if len(members) == 1 else (
                    f"{len(members)} {_plural(group, len(members))} and their safety buffers")
                out.append((area, reason))
        if self._coverage is not None and len(polys):
            area = self._coverage.difference(shapely.union_all(polys))
            if not area.is_empty:
                out.append((area, "charted land"))
        return [(shapely.simplify(a, simplify_m), why) for a, why in out if not a.is_empty]

    def separation(self, water: Any, start: tuple[float, float],
                   goal: tuple[float, float]) -> list[tuple[str, list[tuple[float, float]]]]:
        """What would join the water of ``start`` to the water of ``goal`` (local m): each
        kind of barrier (lock gates, low overhead structures, depth areas too shallow, a kind
        of obstacle, hazards' buffers) that joins them when taken away alone, or else the
        kinds that do it together, with their members nearest the straight line between them
        (up to three each: reason and where). Taken away, a barrier gives back only the
        water it took (not the land or shoal under its buffer)."""
        parts = list(getattr(water, "geoms", [water]))
        s_pt, g_pt = shapely.Point(start), shapely.Point(goal)
        home = next((p for p in parts if p.intersects(s_pt)), None)
        away = next((p for p in parts if p.intersects(g_pt)), None)
        if home is None or away is None:
            return []
        line = shapely.LineString([start, goal])
        near_home, near_away = home.buffer(1.0), away.buffer(1.0)
        reach = max(SEPARATION_REACH_M, 0.5 * line.length)

        def joins(freed: list[Any]) -> bool:
            joined = shapely.union_all([water, *freed])
            part = next((p for p in getattr(joined, "geoms", [joined]) if p.intersects(s_pt)),
                        None)
            return part is not None and bool(part.intersects(g_pt))

        def places(summary: str | None, members: list[tuple[Any, str]]
                   ) -> tuple[str, list[tuple[float, float]]]:
            # between the two waters where members touch both, else at either of them
            touching = ([m for m in members if near_home.intersects(m[0])
                         and near_away.intersects(m[0])]
                        or [m for m in members if (near_home.intersects(m[0])
                                                   or near_away.intersects(m[0]))
                            and m[0].distance(line) <= reach] or members)
            nearest = sorted(touching, key=lambda m: m[0].distance(line))[:3]
            whys = list(dict.fromkeys(why for _, why in nearest))
            return (summary or "; ".join(whys), [_place(g, line) for g, _ in nearest])

        kinds = []
        for summary, members, opens in self._barrier_kinds():
            freed = shapely.union_all([g for g, _ in members])
            if opens is not None:
                freed = freed.intersection(opens)
            # grown by a hair: its edges meet the water's only to rounding
            kinds.append((summary, members, freed.buffer(JOIN_TOLERANCE_M, quad_segs=1)))
        alone = [places(s, m) for s, m, freed in kinds
                 if freed.intersects(near_home) and joins([freed])]
        if alone or not kinds or not joins([f for _, _, f in kinds]):
            return alone
        # together: the kinds at either water, each named where it meets them
        together = [places(s, m) for s, m, freed in kinds
                    if freed.intersects(near_home) or freed.intersects(near_away)]
        return [(("together: " if k == 0 else "with ") + why, at)
                for k, (why, at) in enumerate(together)]

    def causes(self, water: Any, start: tuple[float, float], goal: tuple[float, float]
               ) -> list[tuple[str, tuple[float, float]]] | None:
        """Every barrier that, with the others named, cuts the water of ``start`` from the
        water of ``goal`` (local m), and only those: the fewest barriers whose removal joins
        the two, found as a shortest chain in the graph of the water's parts and the
        barriers that touch them (each barrier counts one; among chains of as many, the one
        of the kinds a user changes first, then the one nearest the straight line between the
        ends). Each as (what it is and why, where: the middle
        of its crossing of that line, else its point nearest it), the kinds a user would
        change first (locks, overheads, depth, obstacles, hazards, structures) first, along
        the chain within a kind; None where taking every barrier away would not join them."""
        import heapq

        parts = list(getattr(water, "geoms", [water]))
        s_pt, g_pt = shapely.Point(start), shapely.Point(goal)
        home = next((k for k, p in enumerate(parts) if p.intersects(s_pt)), None)
        away = next((k for k, p in enumerate(parts) if p.intersects(g_pt)), None)
        if home is None or away is None or home == away:
            return None
        line = shapely.LineString([start, goal])
        nodes: list[Any] = list(parts)
        info: list[tuple[int, str] | None] = [None] * len(parts)
        freed_all: list[Any] = []
        ranks: list[int] = []
        labels: list[tuple[int, str]] = []
        for rank, (summary, members, opens) in enumerate(self._barrier_kinds()):
            for geom, reason in members:
                freed = geom if opens is None else geom.intersection(opens)
                if freed.is_empty:
                    continue
                freed_all.append(freed)
                ranks.append(rank)
                labels.append((rank, reason if reason != "shallow" or summary is None
                               else summary))
        # where two barriers overlap (a lock gate and its wall's structure buffer, a buffer
        # over a shallow lock chamber) the water comes back only with the kind a user
        # changes first (the gate, the depth): a chain must then pass through each barrier
        # it names, not slip past one inside another's buffer
        if freed_all:
            mtree = shapely.STRtree(freed_all)
            for k, geom in enumerate(freed_all):
                over = [j for j in mtree.query(geom, predicate="intersects").tolist()
                        if ranks[j] < ranks[k]]
                if over:
                    geom = geom.difference(shapely.union_all([freed_all[j] for j in over]))
                # each connected piece a node of its own (a buffer cut in two by another
                # barrier joins nothing across the cut), grown by a hair: its edges meet
                # the water's only to rounding
                for piece in shapely.get_parts(geom):
                    if piece.area > 0:
                        nodes.append(piece.buffer(JOIN_TOLERANCE_M, quad_segs=1))
                        info.append(labels[k])
        tree = shapely.STRtree(nodes)
        far = shapely.distance(np.asarray(nodes, dtype=object), line)
        scale = 1.0 / (1.0 + float(line.length) * 1e3)
        best = {home: 0.0}
        back: dict[int, int] = {}
        heap = [(0.0, home)]
        while heap:
            d, a = heapq.heappop(heap)
            if a == away:
                break
            if d > best.get(a, math.inf):
                continue
            for b in tree.query(nodes[a], predicate="intersects").tolist():
                if b == a or not _joined(nodes[a], nodes[b]):
                    continue
                # each barrier counts one; among as few, the kinds a user changes first
                # (an opening bridge before a drying bank), then nearest the line
                step = 0.0 if info[b] is None else (
                    1.0 + RANK_WEIGHT * info[b][0] + float(far[b]) * scale)  # type: ignore[index]
                if d + step < best.get(b, math.inf):
                    best[b] = d + step
                    back[b] = a
                    heapq.heappush(heap, (d + step, b))
        if away not in best:
            return None
        chain, at = [], away
        while at != home:
            at = back[at]
            if info[at] is not None:
                chain.append(at)
        chain.reverse()
        order = sorted(range(len(chain)), key=lambda i: (info[chain[i]][0], i))  # type: ignore[index]
        return [(info[chain[i]][1], _place(nodes[chain[i]], line))  # type: ignore[index]
                for i in order]

    def _barrier_kinds(self) -> list[tuple[str | None, list[tuple[Any, str]], Any]]:
        """The barriers by kind, in the order a user would change them (locks, overhead
        structures, depth, obstacles, hazards, structures): each kind's summary (None: its
        members' own reasons say it), its members as (geometry, reason), and the water it
        would give back where taken away (None: all of its area)."""
        kinds: dict[str, list[tuple[Any, str]]] = {}
        for b in self.barriers:
            kinds.setdefault(b.group, []).append((b.geometry, b.reason))
        deep = self._deep
        out: list[tuple[str | None, list[tuple[Any, str]], Any]] = []
        for group in ("lock gate", "lock basin", "gate", "flood barrage gate", "caisson",
                      "dyke gate", "sluice"):
            if group in kinds:
                out.append((None, kinds.pop(group), deep))
        if self._blocking:
            out.append((None, [(o.geometry, "under " + self.describe(o))
                               for o in self._blocking], deep))
        need = self._draft + self._ukc
        shallow = np.flatnonzero(~(self._depth + self._tide >= need))
        if len(shallow):
            depths = self._depth[shallow]
            known = depths[np.isfinite(depths)]
            span = (f"{known.min():g}-{known.max():g} m" if len(known) and known.min() < known.max()
                    else f"{known.min():g} m" if len(known) else "of no charted depth")
            polys = self._tree.geometries
            out.append((f"depth areas charted {span} deep (draft {self._draft:g} m + UKC "
                        f"{self._ukc:g} m need {need:g} m{self._tide_note()})",
                        [(polys[k], "shallow") for k in shallow], None))
        rest = sorted(kinds.items(), key=lambda kv: kv[0] in ("hazard", "structure"))
        out.extend((None, members, deep) for _, members in rest)
        return out

    def _tide_note(self) -> str:
        return f", with a {self._tide:g} m tide" if self._tide else ""

    def __call__(self, x: float, y: float) -> str | None:
        p = shapely.Point(x, y)
        for o in self._blocking:
            if o.geometry.intersects(p):
                return "under " + self.describe(o)
        hits = self._barrier_tree.query(p, predicate="intersects")
        if hits.size:
            # the smallest barrier there is the most specific (a pile inside a pier's buffer)
            best = min(hits, key=lambda k: self.barriers[k].geometry.area)
            return self.barriers[int(best)].reason
        hits = self._tree.query(p, predicate="intersects")
        if hits.size == 0:
            if self._undepthed is not None and self._undepthed.intersects(p):
                return ("in a canal or river whose depth is not charted (--assume-depth M "
                        "takes it as M deep)")
            if self._coverage is not None and self._coverage.intersects(p):
                return "on charted land"
            return None  # off the chart: the caller says so
        # the larger-scale cell's depth, as in the merged water
        hits = hits[self._band[hits] == self._band[hits].max()]
        vals = self._depth[hits]
        d = float(np.nanmin(vals)) + self._tide if np.isfinite(vals).any() else math.nan
        need = self._draft + self._ukc
        if not d >= need:
            where = (f"charted {d - self._tide:g} m deep" + (
                f" ({d:g} m with the tide)" if self._tide else "")
                if math.isfinite(d) else "of no charted depth")
            return (f"in water {where}, too shallow for draft {self._draft:g} m + "
                    f"UKC {self._ukc:g} m")
        return "too close to a charted hazard or structure (inside its safety buffer)"


#: Area (m2) two grown pieces must share to count as joined: a metre of common edge (a
#: touch at a point, whose grown pieces share about 3e-4 m2, does not join water).
JOIN_AREA_M2 = 0.01


def _joined(a: Any, b: Any) -> bool:
    """Whether two pieces (each grown by ``JOIN_TOLERANCE_M``) share an edge, not a point."""
    return float(shapely.intersection(a, b).area) > JOIN_AREA_M2


def _place(geometry: Any, line: Any) -> tuple[float, float]:
    """Where a barrier meets the line between start and goal: the middle of its crossing,
    else its point nearest the line."""
    crossing = geometry.intersection(line)
    if not crossing.is_empty:
        c = crossing.centroid
        return (c.x, c.y)
    x, y = shapely.shortest_line(geometry, line).coords[0]
    return (x, y)


def _plural(word: str, n: int) -> str:
    if n == 1:
        return word
    if word.endswith(("s", "sh", "ch", "x")):
        return word + "es"
    if word.endswith("y") and not word.endswith(("ay", "ey", "oy")):
        return word[:-1] + "ies"
    return word + "s"
