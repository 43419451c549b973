"""Starboard keeping in narrow channels (COLREG Rule 9): ``plan(..., lane="starboard")``.

Where the route's cross-section is narrower than ``2 xi`` (its DWC ``W < xi``), the ship keeps
to the starboard half in its direction of travel. The route's own line (the medial axis, the
centre of each cross-section) becomes a virtual edge of the water: the clearance the objective
sees is

``c_lane(x) = min(c(x), d(x))``,

where ``c`` is the clearance to the shore and ``d`` the signed distance from the route's line
(positive to starboard of it). In a narrow cross-section of DWC ``W``, ``c_lane`` is largest,
``W / 2``, on the starboard half's centre line, so the objective's penalty ``p(min(c_lane,
xi))`` steers the path there; on the port half ``d < 0`` and the water costs what land costs.
Reversing start and goal reverses the route's line and so the side. Points with ``c >= xi``
keep ``c_lane = c``: the lane binds only where the ship lacks xi from the shore, and the
objective's free zones (``c > xi``) stay exactly where they were.

What the route offers the ship is then its starboard half: ``W / 2`` where ``W < xi``
(:func:`starboard_offer`); the path keeps the configured share of that, measured on the
water polygon itself like every clearance. Where ``W / 2`` is less than the ship's own
minimum clearance the ship keeps that minimum and stays as far to starboard as it allows.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..polyline import arc_length
from .width_field import WidthField

#: The lane disciplines plan() knows: the paper's centre line, or starboard keeping.
LANES = ("centre", "starboard")


def check_lane(lane: object) -> str:
    """``lane`` if it is one of :data:`LANES`, else a ParameterError."""
    if not isinstance(lane, str) or lane not in LANES:
        raise ParameterError(f"lane must be one of {', '.join(LANES)}, got {lane!r}")
    return lane


def _frames(route_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangents (n, 2) along a polyline (central differences) and starboard normals."""
    xy = np.asarray(route_xy, float)
    d = np.gradient(xy, axis=0) if len(xy) > 2 else np.repeat(
        (xy[-1] - xy[0])[None, :], len(xy), axis=0)
    t = d / np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-12)[:, None]
    return t, np.column_stack([t[:, 1], -t[:, 0]])  # t rotated 90 degrees clockwise


def starboard_distance(route_xy: np.ndarray, route_width: np.ndarray, xi: float,
                       xy: np.ndarray) -> np.ndarray:
    """Signed distance (m) of points ``xy`` (n, 2) from the route's line, positive to
    starboard in the route's direction; +inf where the nearest route sample's DWC is at least
    ``xi`` m (no lane there)."""
    route_xy = np.asarray(route_xy, float)
    xy = np.asarray(xy, float).reshape(-1, 2)
    _, normal = _frames(route_xy)
    if len(xy) == 0:
        return np.empty(0)
    from scipy.spatial import cKDTree

    _, k = cKDTree(route_xy).query(xy)
    d = np.einsum("ij,ij->i", xy - route_xy[k], normal[k])
    return np.where(np.asarray(route_width, float)[k] < xi, d, np.inf)


def starboard_clearance(field: WidthField, route_xy: np.ndarray, route_width: np.ndarray,
                        xi: float) -> np.ndarray:
    """Per field node (shaped like ``field.clearance_tiles``): ``c_lane = min(c, d)`` where
    the shore clearance ``c`` is below ``xi`` m and the nearest route sample is narrow, else
    ``c`` (see the module docstring)."""
    c = field.clearance_tiles
    out = c.copy()
    near = c < xi
    if not near.any():
        return out
    gx, gy = field.node_xy()
    pts = np.column_stack([gx[near], gy[near]])
    out[near] = np.minimum(c[near], starboard_distance(route_xy, route_width, xi, pts))
    return out


def starboard_offer(route_width: np.ndarray, xi: float) -> np.ndarray:
    """The clearance (m) the starboard half offers at each route sample: ``W / 2`` where the
    DWC ``W < xi``, else ``W``."""
    w = np.asarray(route_width, float)
    return np.where(w < xi, w / 2.0, w)


def starboard_line(route_xy: np.ndarray, route_width: np.ndarray, xi: float,
                   keep_clear: float = 0.0) -> np.ndarray:
    """The route's line moved onto the starboard half's centre line (``W / 2`` to starboard)
    where the DWC ``W < xi`` m, but no nearer the shore than ``keep_clear`` m: the lane's
    own candidate path, as the route's line is the paper's. Its ends stay put."""
    route_xy = np.asarray(route_xy, float)
    w = np.asarray(route_width, float)
    _, normal = _frames(route_xy)
    shift = np.where(w < xi, np.clip(np.minimum(w / 2.0, w - keep_clear), 0.0, None), 0.0)
    shift[[0, -1]] = 0.0
    return route_xy + normal * shift[:, None]


def starboard_share(route_xy: np.ndarray, route_width: np.ndarray, xi: float,
                    path_xy: np.ndarray, step: float = 1.0, skip_m: float = 0.0) -> float:
    """Share (0-1) of a path's length, sampled every ``step`` m and ``skip_m`` m away from
    its ends, that lies on the starboard half (``d > 0``) where the lane applies; NaN where
    it applies nowhere along the path."""
    path_xy = np.asarray(path_xy, float)
    s = arc_length(path_xy)
    if not 2.0 * skip_m < s[-1]:
        return float("nan")  # the path is too short to leave anything past its ends
    inner = np.arange(skip_m, s[-1] - skip_m, step)
    if len(inner) == 0:
        return float("nan")
    pts = np.column_stack([np.interp(inner, s, path_xy[:, 0]),
                           np.interp(inner, s, path_xy[:, 1])])
    d = starboard_distance(route_xy, route_width, xi, pts)
    applies = np.isfinite(d)
    if not applies.any():
        return float("nan")
    return float(np.mean(d[applies] > 0.0))
