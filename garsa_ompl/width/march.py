"""The paper's iterative virtual-ship march (section II-C, Algorithm 1): the reference engine.

A virtual ship moves at constant speed ``v`` with heading ``phi`` (eq. 3), stepping ``dt``.
Its distance to each boundary element changes at the rates of eqs. 4-6: for a line feature at
``v cos(phi - theta_n)`` with ``theta_n`` the direction of the line's normal towards the ship, for
a point feature at ``v cos(phi - alpha)`` with ``alpha`` the azimuth from the point to the ship.
Algorithm 1's cases:

1. nearer to one element: move straight away from it, ``dD1/dt = v``;
2. equidistant to two: choose ``phi`` with ``dD1/dt = dD2/dt`` (eq. 7), keep going forward and
   record ``w = min(D1, D2)``: the DWC of the cross-section. A small proportional term along the
   difference of the two gradients holds the ship on the ridge between the discrete steps.

Elements are the boundary's line features (segments; a ship "sees" one only inside its
perpendicular slab) and point features (vertices; seen only outside both adjacent slabs), so
neighbouring elements never double-count. The nearest pair is re-evaluated at every step, which
handles the switch from one sub-waterway unit to the next. A point with three or more nearest
elements (section II-D) is located exactly (Newton on ``D1 = D2 = D3``), becomes a node, and
every branch leaving it is explored; a pathway ends at a dead end (the ship meets the shore or
can go no further) or at an already explored node. The result feeds the same pruning and
network construction as the exact engine, so ``assess`` accepts either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from shapely.geometry import MultiPolygon, Polygon

from ..errors import MarchStallError, ParameterError
from ..polyline import segment_lengths
from ..water.waterway import boundary_features
from .medial_axis import Samples

# The march's tuning, in steps of the virtual ship (``step = v dt`` m) where it is a distance:
#: a branch is at a known node when it comes within this many steps of it
NODE_SNAP_STEPS = 1.5
#: a branch leaving a node is already covered when it is within this angle (deg) of one
COVERED_ANGLE_DEG = 25.0
#: three nearest elements within this many steps of each other make a junction (II-D)
JUNCTION_BAND_STEPS = 2.0
#: a branch must have moved this many steps before it can end at a junction ...
MIN_TRAVEL_STEPS = 2
#: ... and this many before the junction it left may count as a new one
LEAVE_NODE_STEPS = 6
#: ... and this many before it may snap back onto the node it left
RETURN_NODE_STEPS = 4
#: Newton's iterations for the exact junction, and how far (steps) it may move from the guess
NEWTON_ITERATIONS = 30
NEWTON_REACH_STEPS = 3.0
#: a branch ends where its clearance drops below this many steps (a dead end), or where it
#: would turn back (cosine of the turn below this)
DEAD_END_STEPS = 0.5
TURN_BACK_COS = -0.2
#: the step budget: this many steps per perimeter step, plus a floor
STEPS_PER_PERIMETER = 20
STEP_FLOOR = 100_000


@dataclass
class _Elements:
    """Line and point features with their adjacency, for vectorised distance queries."""

    a: np.ndarray
    b: np.ndarray
    d: np.ndarray
    len2: np.ndarray
    prev: np.ndarray  # index of the segment ending at vertex k (vertex k = a[k])
    n_seg: int

    @classmethod
    def of(cls, water: Polygon | MultiPolygon) -> _Elements:
        f = boundary_features(water)
        a, b = f.segments[:, 0], f.segments[:, 1]
        d = b - a
        prev = np.empty(len(a), dtype=np.int64)
        for ring in np.unique(f.ring):
            idx = np.flatnonzero(f.ring == ring)
            prev[idx] = np.roll(idx, 1)
        return cls(a, b, d, np.einsum("ij,ij->i", d, d), prev, len(a))

    def distances(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Distances (m) from ``p`` to every element (inf where not seen) and unit gradients."""
        rel = p - self.a
        t = np.einsum("ij,ij->i", rel, self.d) / self.len2
        foot = self.a + t[:, None] * self.d
        line_vec = p - foot
        line_d = np.hypot(line_vec[:, 0], line_vec[:, 1])
        seen_line = (t > 0.0) & (t < 1.0)
        pt_d = np.hypot(rel[:, 0], rel[:, 1])
        seen_pt = (t <= 0.0) & (t[self.prev] >= 1.0)
        dist = np.r_[np.where(seen_line, line_d, np.inf), np.where(seen_pt, pt_d, np.inf)]
        with np.errstate(invalid="ignore", divide="ignore"):
            grad = np.r_[line_vec / line_d[:, None], rel / pt_d[:, None]]
        return dist, grad

    def distance_of(self, i: int, p: np.ndarray) -> tuple[float, np.ndarray]:
        """Smooth distance (m) to element ``i`` (its full line or point) and its gradient."""
        if i < self.n_seg:
            rel = p - self.a[i]
            t = float(rel @ self.d[i]) / float(self.len2[i])
            v = p - (self.a[i] + t * self.d[i])
        else:
            v = p - self.a[i - self.n_seg]
        n = float(np.hypot(*v))
        return n, v / n if n > 0 else v


@dataclass
class MarchAxis:
    """The march's ridge graph, with the interface of
    :class:`~garsa_ompl.width.medial_axis.MedialAxis` that the network needs: vertices with
    clearance, edges with length and stored samples."""

    vertex_xy: np.ndarray
    vertex_r: np.ndarray
    edge_uv: np.ndarray
    edge_length: np.ndarray
    polylines: list[np.ndarray]
    widths: list[np.ndarray]
    ds: float
    steps: int
    n_segments: int
    _bounds: np.ndarray | None = field(default=None, repr=False)

    @property
    def n_edges(self) -> int:
        return int(self.edge_uv.shape[0])

    def sample(self, edges: np.ndarray | None = None, ds: float | None = None,
               reverse: np.ndarray | None = None,
               skip_first: np.ndarray | None = None) -> Samples:
        """The marched samples (spacing v dt) of ``edges`` (default all); backwards where
        ``reverse``, without the first sample where ``skip_first``."""
        ids = np.arange(self.n_edges) if edges is None else np.asarray(edges, dtype=np.int64)
        n = len(ids)
        back = np.zeros(n, bool) if reverse is None else np.asarray(reverse, bool)
        skip = np.zeros(n, bool) if skip_first is None else np.asarray(skip_first, bool)
        xy, r = [], []
        for i, b, k in zip(ids.tolist(), back.tolist(), skip.tolist(), strict=True):
            p, w = self.polylines[i], self.widths[i]
            if b:
                p, w = p[::-1], w[::-1]
            xy.append(p[1:] if k else p)
            r.append(w[1:] if k else w)
        offset = np.zeros(len(ids) + 1, dtype=np.int64)
        np.cumsum([len(x) for x in xy], out=offset[1:])
        return Samples(ids, offset, np.concatenate(xy) if xy else np.empty((0, 2)),
                       np.concatenate(r) if r else np.empty(0))

    def edge_samples(self, e: int) -> tuple[np.ndarray, np.ndarray]:
        return self.polylines[e], self.widths[e]

    def bounds(self) -> np.ndarray:
        if self._bounds is None:
            self._bounds = np.array([np.r_[p.min(axis=0), p.max(axis=0)]
                                     for p in self.polylines]).reshape(-1, 4)
        return self._bounds


def march_axis(
    water: Polygon | MultiPolygon,
    v: float = 1.0,
    dt: float = 1.0,
    max_steps: int | None = None,
) -> MarchAxis:
    """Explore the whole waterway with the virtual ship (speed ``v`` m/s, step ``dt`` s)."""
    for name, val in (("v", v), ("dt", dt)):
        if not (val > 0 and math.isfinite(val)):
            raise ParameterError(f"{name} must be positive, got {val}")
    el = _Elements.of(water)
    step = v * dt
    perimeter = float(water.length)
    budget = max_steps or int(STEPS_PER_PERIMETER * perimeter / step) + STEP_FLOOR
    m = _March(el, step, budget)
    for part in getattr(water, "geoms", [water]):
        m.explore_from(np.asarray(part.representative_point().coords[0]))
    uv = np.asarray(m.edges, dtype=np.int64).reshape(-1, 2)
    lengths = np.array([float(segment_lengths(p).sum()) for p in m.polys])
    return MarchAxis(np.asarray(m.node_xy, float).reshape(-1, 2), np.asarray(m.node_r, float),
                     uv, lengths, m.polys, m.ws, step, m.steps, el.n_seg)


class _March:
    def __init__(self, el: _Elements, step: float, budget: int) -> None:
        self.el = el
        self.step = step
        self.budget = budget
        self.steps = 0
        self.node_xy: list[np.ndarray] = []
        self.node_r: list[float] = []
        self.covered: list[list[np.ndarray]] = []
        self.terminal: list[bool] = []  # dead ends: never joined by another branch
        self.edges: list[tuple[int, int]] = []
        self.polys: list[np.ndarray] = []
        self.ws: list[np.ndarray] = []
        self.todo: list[tuple[int, np.ndarray]] = []

    # -- nodes ---------------------------------------------------------------------------
    def _node(self, xy: np.ndarray, r: float, terminal: bool = False) -> int:
        self.node_xy.append(np.asarray(xy, float))
        self.node_r.append(float(r))
        self.covered.append([])
        self.terminal.append(terminal)
        return len(self.node_xy) - 1

    def _near_node(self, p: np.ndarray, exclude: int | None) -> int | None:
        if not self.node_xy:
            return None
        d = np.linalg.norm(np.asarray(self.node_xy) - p, axis=1)
        d[np.asarray(self.terminal)] = np.inf
        if exclude is not None:
            d[exclude] = np.inf
        j = int(np.argmin(d))
        return j if d[j] < NODE_SNAP_STEPS * self.step else None

    def _is_covered(self, node: int, u: np.ndarray) -> bool:
        cos = math.cos(math.radians(COVERED_ANGLE_DEG))
        return any(float(c @ u) > cos for c in self.covered[node])

    # -- exploration ---------------------------------------------------------------------
    def explore_from(self, seed: np.ndarray) -> None:
        p, g_pair = self._approach(seed)
        if self._near_node(p, None) is not None:
            return  # this part was reached already
        dist, _ = self.el.distances(p)
        start = self._node(p, float(np.min(dist)))
        g1, g2 = g_pair
        u = _perp(g1, g2)
        self.todo += [(start, u), (start, -u)]
        while self.todo:
            node, u = self.todo.pop()
            if not self._is_covered(node, u):
                self._branch(node, u)

    def _approach(self, p: np.ndarray) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
        """Case 1: straight away from the nearest element until equidistant to two."""
        p = p.astype(float)
        while True:
            self._tick(p)
            dist, grad = self.el.distances(p)
            i1, i2 = np.argpartition(dist, 1)[:2]
            if dist[i2] < dist[i1]:
                i1, i2 = i2, i1
            gap = dist[i2] - dist[i1]
            if gap <= self.step:
                return p, (grad[i1], grad[i2])
            p = p + grad[i1] * min(self.step, 0.5 * gap)

    def _branch(self, node: int, u: np.ndarray) -> None:
        el, step = self.el, self.step
        origin = self.node_xy[node]
        self.covered[node].append(u)
        p = origin + u * step
        pts, ws = [origin], [self.node_r[node]]
        u_prev = u
        travelled = step
        while True:
            self._tick(p)
            dist, grad = el.distances(p)
            order = np.argpartition(dist, 2)[:3]
            order = order[np.argsort(dist[order])]
            i1, i2, i3 = (int(k) for k in order)
            d1, d2, d3 = dist[i1], dist[i2], dist[i3]
            if not np.isfinite(d2):
                break
            # Section II-D: three or more nearest elements -> a node.
            if travelled > MIN_TRAVEL_STEPS * step and d3 - d1 < JUNCTION_BAND_STEPS * step:
                junction = self._junction(p, (i1, i2, i3))
                if junction is not None and travelled < LEAVE_NODE_STEPS * step and float(
                        np.hypot(*(junction[0] - origin))) < 1e-6 * max(1.0, ws[0]) + 1e-9:
                    junction = None  # the node this branch leaves from, not a new one
                if junction is not None:
                    x, r = junction
                    known = self._near_node(x, None)
                    pts.append(x)
                    ws.append(r)
                    if known is None:
                        known = self._node(x, r)
                        self._queue_branches(known, x, r, -u_prev)
                    self.covered[known].append(_unit(pts[-2] - x))
                    self._edge(node, known, pts, ws)
                    return
            near = self._near_node(p, node if travelled < RETURN_NODE_STEPS * step else None)
            if near is not None:
                pts.append(self.node_xy[near])
                ws.append(self.node_r[near])
                self.covered[near].append(_unit(p - self.node_xy[near]))
                self._edge(node, near, pts, ws)
                return
            g1, g2 = grad[i1], grad[i2]
            if d2 - d1 > step:  # case 1: off the ridge, move away from the nearer element
                u_new = g1
            else:  # case 2, eq. 7: dD1/dt = dD2/dt, forward, held on the ridge
                u_new = _perp(g1, g2)
                if float(u_new @ u_prev) < 0:
                    u_new = -u_new
                diff = g1 - g2
                nd = float(np.hypot(*diff))
                if nd > 1e-12:
                    u_new = _unit(u_new + min(1.0, (d2 - d1) / step) * diff / nd)
            w = float(min(d1, d2))
            if w < DEAD_END_STEPS * step or float(u_new @ u_prev) < TURN_BACK_COS:
                break
            pts.append(p.copy())
            ws.append(w)
            p = p + u_new * step
            u_prev = u_new
            travelled += step
        end = self._node(pts[-1], ws[-1], terminal=True) if len(pts) > 1 else node
        if end != node:
            pts[-1] = self.node_xy[end]
            self._edge(node, end, pts, ws)

    def _queue_branches(self, node: int, x: np.ndarray, r: float, came: np.ndarray) -> None:
        """Every branch leaving a node: between angularly consecutive nearest elements."""
        dist, grad = self.el.distances(x)
        near = np.flatnonzero(dist <= r + max(1e-6, 1e-4 * r) + 1e-3)
        ang = np.sort(np.arctan2(-grad[near, 1], -grad[near, 0]))
        gaps = np.diff(np.r_[ang, ang[0] + 2 * math.pi])
        self.covered[node].append(_unit(came))
        for a, gap in zip(ang, gaps, strict=True):
            if gap < 1e-6:
                continue
            mid = a + 0.5 * gap
            u = np.array([math.cos(mid), math.sin(mid)])
            if not self._is_covered(node, u):
                self.todo.append((node, u))

    def _junction(self, p: np.ndarray, ids: tuple[int, int, int]) -> tuple[np.ndarray,
                                                                           float] | None:
        """The exact point equidistant to three elements near ``p`` (Newton), if it is one."""
        x = p.copy()
        for _ in range(NEWTON_ITERATIONS):
            d = [self.el.distance_of(i, x) for i in ids]
            f = np.array([d[0][0] - d[1][0], d[0][0] - d[2][0]])
            jac = np.array([d[0][1] - d[1][1], d[0][1] - d[2][1]])
            if abs(np.linalg.det(jac)) < 1e-12:
                return None
            dx = np.linalg.solve(jac, -f)
            x = x + dx
            if float(np.hypot(*dx)) < 1e-9:
                break
        if float(np.hypot(*(x - p))) > NEWTON_REACH_STEPS * self.step:
            return None
        dist, _ = self.el.distances(x)
        r = self.el.distance_of(ids[0], x)[0]
        if not np.isfinite(dist).any() or abs(float(np.min(dist)) - r) > 1e-6 * max(1.0, r):
            return None
        near = dist <= r + 1e-6 * max(1.0, r)
        if int(near.sum()) < 3:
            return None
        return x, float(r)

    def _edge(self, a: int, b: int, pts: list[np.ndarray], ws: list[float]) -> None:
        self.edges.append((a, b))
        self.polys.append(np.asarray(pts, float))
        self.ws.append(np.asarray(ws, float))

    def _tick(self, p: np.ndarray) -> None:
        self.steps += 1
        if self.steps > self.budget:
            raise MarchStallError(
                f"the virtual ship stalled near {p[0]:.1f},{p[1]:.1f} (local m) after "
                f"{self.steps - 1} steps")


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.hypot(*v))
    return v / n if n > 0 else v


def _perp(g1: np.ndarray, g2: np.ndarray) -> np.ndarray:
    """Unit heading with equal distance rates to both elements: perpendicular to g1 - g2."""
    diff = g1 - g2
    if float(np.hypot(*diff)) < 1e-12:  # both elements on the same side: follow either
        return np.array([-g1[1], g1[0]])
    return _unit(np.array([-diff[1], diff[0]]))

