"""Boundary simplification with its deviation measured: how far (m) the simplified boundary
lies from the original's vertices, the amount every width measured in it is lowered by.

Douglas-Peucker runs on every ring as an *open* line from its first vertex round to itself.
GEOS (3.12 on) also drops a ring's start vertex when it can, and then keeps no promise about
the vertices beside it (0.80 m off at a 0.48 m tolerance on a lake of 2,500 islands), so a ring
simplified as a ring would make every width carry a repair. As open lines, every vertex a line
loses lies within the tolerance of the segment that replaced it, and that segment is known:
the kept vertices before and after it, so the deviation is measured in linear time.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from .polygons import polygonal_part, ring_count


@dataclass(frozen=True)
class Simplified:
    """Simplified water (local m) and ``deviation`` (m): an upper bound of the distance from
    any vertex of the original boundary to the simplified boundary."""

    water: Polygon | MultiPolygon
    deviation: float


def simplify(water: Polygon | MultiPolygon, tolerance: float) -> Simplified:
    """Simplify ``water``'s rings by Douglas-Peucker at ``tolerance`` (m), keeping every part
    and island; the deviation measured (see the module doc). Falls back to GEOS's
    topology-preserving simplification of the whole polygon (deviation measured against an
    R-tree of its segments) where the rings simplified one by one would cross."""
    if tolerance <= 0.0:
        return Simplified(water, 0.0)
    parts = shapely.get_parts(water)
    rings, part_of = shapely.get_rings(parts, return_index=True)
    coords, ring_of = shapely.get_coordinates(rings, return_index=True)
    lines = shapely.simplify(shapely.linestrings(coords, indices=ring_of), tolerance,
                             preserve_topology=False)
    if int(shapely.get_num_coordinates(lines).min()) >= 4:
        simple = _polygons(lines, part_of)
        if (simple.is_valid and ring_count(simple) == ring_count(water)
                and simple.area > 0.0):
            dev = _deviation(coords, ring_of, lines)
            if dev is not None:
                return Simplified(simple, dev)
            return Simplified(simple, nearest_deviation(water, simple))
    kept = shapely.simplify(water, tolerance, preserve_topology=True)
    kept = polygonal_part(kept if kept.is_valid else shapely.make_valid(kept))
    return Simplified(kept, nearest_deviation(water, kept))


def nearest_deviation(original: Any, simplified: Any) -> float:
    """Largest distance (m) from a vertex of ``original``'s boundary to ``simplified``'s
    boundary (0 when they are the same geometry); an R-tree of the simplified segments."""
    if original is simplified:
        return 0.0
    pts = shapely.get_coordinates(original.boundary)
    segs = []
    for line in shapely.get_parts(shapely.line_merge(simplified.boundary)):
        c = shapely.get_coordinates(line)
        segs.append(np.stack([c[:-1], c[1:]], axis=1))
    if not segs or len(pts) == 0:
        return 0.0
    tree = shapely.STRtree(shapely.linestrings(np.concatenate(segs)))
    _, dist = tree.query_nearest(shapely.points(pts), return_distance=True, all_matches=False)
    return float(dist.max()) if len(dist) else 0.0


def _polygons(lines: np.ndarray, part_of: np.ndarray) -> Polygon | MultiPolygon:
    """Polygons from closed lines, the first of each part its shell and the rest its holes."""
    coords, ring_of = shapely.get_coordinates(lines, return_index=True)
    rings = shapely.linearrings(coords, indices=ring_of)
    starts = np.flatnonzero(np.r_[True, part_of[1:] != part_of[:-1]])
    ends = np.r_[starts[1:], len(rings)]
    polys = [Polygon(rings[a], rings[a + 1:b]) for a, b in zip(starts.tolist(), ends.tolist(),
                                                               strict=True)]
    return polys[0] if len(polys) == 1 else MultiPolygon(polys)


def _deviation(coords: np.ndarray, ring_of: np.ndarray, lines: np.ndarray) -> float | None:
    """Largest distance (m) from an original vertex to the simplified segment that replaced
    it; None where the kept vertices cannot be told apart (a ring through one point twice)."""
    kc, k_ring = shapely.get_coordinates(lines, return_index=True)
    if len(kc) == len(coords):
        return 0.0
    # one hash per (ring, vertex): a kept vertex keeps its coordinates bit for bit; a hash
    # shared by accident marks one vertex too many, which the count per ring below finds
    def keys(ring: np.ndarray, xy: np.ndarray) -> np.ndarray:
        bits = np.ascontiguousarray(xy, np.float64).view(np.uint64)
        with np.errstate(over="ignore"):
            return (bits[:, 0] * np.uint64(0x9E3779B97F4A7C15)
                    ^ bits[:, 1] * np.uint64(0xC2B2AE3D27D4EB4F)
                    ^ ring.astype(np.uint64) * np.uint64(0x165667B19E3779F9))

    kept = np.isin(keys(ring_of, coords), keys(k_ring, kc))
    n_rings = int(ring_of.max()) + 1
    if not np.array_equal(np.bincount(ring_of[kept], minlength=n_rings),
                          np.bincount(k_ring, minlength=n_rings)):
        return None
    # each ring starts and ends (closing vertex) with a kept vertex: the kept vertices
    # before and after every vertex lie in its own ring
    idx = np.arange(len(coords))
    before = np.maximum.accumulate(np.where(kept, idx, 0))
    after = np.minimum.accumulate(np.where(kept, idx, len(coords))[::-1])[::-1]
    gone = ~kept
    p, a, b = coords[gone], coords[before[gone]], coords[after[gone]]
    ab = b - a
    den = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.where(den > 0.0, den, 1.0), 0.0, 1.0)
    d = np.hypot(*(p - a - t[:, None] * ab).T)
    return float(d.max()) if len(d) else 0.0
