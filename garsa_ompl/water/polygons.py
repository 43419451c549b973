"""Polygon helpers the water stages share: the polygons of any geometry, and ring counts."""

from __future__ import annotations

from typing import Any

from shapely.geometry import MultiPolygon, Polygon


def ring_count(geom: Polygon | MultiPolygon) -> tuple[int, int]:
    """(number of polygons, number of holes) of a polygonal geometry."""
    parts = getattr(geom, "geoms", [geom])
    return len(parts), sum(len(p.interiors) for p in parts)


def collect_polygons(geometry: Any) -> list[Polygon]:
    """Every polygon in a geometry, a collection or a list of them (m)."""
    if geometry is None:
        return []
    if isinstance(geometry, (list, tuple)):
        out: list[Polygon] = []
        for g in geometry:
            out.extend(collect_polygons(g))
        return out
    if isinstance(geometry, Polygon):
        return [geometry]
    if hasattr(geometry, "geoms"):
        return collect_polygons(list(geometry.geoms))
    return []


def polygonal_part(geom: Any) -> Polygon | MultiPolygon:
    """The polygons of any geometry (m), as one Polygon or MultiPolygon (empty if none)."""
    polys = [p for p in collect_polygons(geom) if not p.is_empty and p.area > 0]
    if not polys:
        return Polygon()
    return polys[0] if len(polys) == 1 else MultiPolygon(polys)
