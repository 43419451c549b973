"""The bundled channel's ridge as the encounter tests sail it: a lane beside the ridge."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from garsa_ompl import build_network
from garsa_ompl.io import read_map

CHANNEL = Path(__file__).resolve().parents[2] / "maps" / "channel.geojson"


def lane(offset: float = 12.0, towards_goal: bool = True):
    """The waterway and its ridge (local m) from the map's default start to its goal (or
    back), moved ``offset`` m to its own starboard."""
    w = read_map([str(CHANNEL)])
    net = build_network(w)
    start, goal = w.to_local(np.array([w.default_start, w.default_goal]))
    first = start if towards_goal else goal
    pw = next(iter(net.graph.edges(data="pathway")))[2]
    ridge = pw.xy if np.hypot(*(pw.xy[0] - first)) < np.hypot(*(pw.xy[-1] - first)) else \
        pw.xy[::-1]
    d = np.gradient(ridge, axis=0)
    n = np.hypot(*d.T)
    return w, ridge + offset * np.column_stack([d[:, 1] / n, -d[:, 0] / n])
