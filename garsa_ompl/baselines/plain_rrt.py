"""The plain OMPL RRT* baseline: what a user would plan without GARSA (OMPL's path length, no
corridor, lane, fairways or headings) on the same budget and seed, in a window round the
passage at the finest field resolution a node budget allows."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from ..errors import ResourceError
from ..geometric.request import PlanRequest

#: Field nodes the plain RRT* baseline may use (its field is the window's water, not a
#: corridor: some 60 bytes a node, 0.25 GB at the limit).
PLAIN_FIELD_NODES = 4_000_000


def plain_baseline(request: PlanRequest, window: Any, res: float,
                   until_solved: int | None = None) -> PlanRequest:
    """The plain OMPL RRT* baseline of ``request``: what a user would plan without GARSA
    (RRT*, OMPL's path length, no corridor, lane, fairways or headings) on the same budget
    and seed, in the ``window`` polygon (m) with a field of ``res`` m (see
    :func:`plain_resolution`); ``until_solved``: its budget extends until a first solution,
    up to that many iterations."""
    return dataclasses.replace(request, planner="RRTstar", objective="length", corridor=False,
                               lane="centre", prefer_fairways=False, start_heading=None,
                               goal_heading=None, reverse=False, window=window,
                               field_res=float(res), until_solved=until_solved)


def plain_resolution(area_m2: float, finest: float, coarsest: float,
                     nodes: int = PLAIN_FIELD_NODES) -> float:
    """The finest field resolution (m, at least ``finest``) whose grid over ``area_m2`` m2
    of water (tiles cost some 30 % beyond it) stays within ``nodes`` nodes; a ResourceError
    when that is coarser than ``coarsest`` m (what the ends' clearance allows)."""
    res = max(float(finest), math.sqrt(max(area_m2, 0.0) * 1.3 / nodes))
    if res > coarsest:
        raise ResourceError(f"RRT*: within {nodes:.2g} field nodes the window's "
                            f"{area_m2 / 1e6:.0f} km2 of water needs {res:.1f} m nodes, "
                            f"coarser than the {coarsest:.1f} m its ends' clearance allows")
    return res
