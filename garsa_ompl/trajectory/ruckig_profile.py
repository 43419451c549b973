"""A jerk-limited arc-length profile s(t) with ruckig, under the path's speed limits.

The speed limit along the smoothed path is

``v_lim(s) = min(v_max, r_max / |k(s)|, sqrt(a_lat_max / |k(s)|), v_width(W(s)), v_squat(s))``

with ``k`` the curvature, ``W`` the DWC and the width-dependent limit
``v_width = v_max * clip(W / xi, width_floor, 1)`` (default floor 0.3): full speed where the
waterway is at least xi wide, proportionally slower in narrower sections, never below 30 %.
``v_squat`` is the speed at which the ship's squat (:mod:`garsa_ompl.trajectory.squat`) still
leaves its UKC over the charted depth (no limit where no depth is charted); every sample
records which limit binds there (``LIMITS``).

The limit is made piecewise constant (steps of 5 % of v_max, runs shorter than ``min_run`` m
merged into their neighbour with the lower limit). Boundary speeds between runs are chosen by a
backward then a forward pass with the exact rest-to-rest distance of a jerk-limited speed change
(so the ship brakes before tight or narrow sections), and each run is one ruckig state-to-state
calculation (Community version, offline, no intermediate waypoints) from (s_i, v_i, 0) to
(s_{i+1}, v_{i+1}, 0) under the run's limit, a_max and j_max. The chained trajectories are
sampled at a fixed dt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory

from ..errors import ParameterError, ResourceError, TrajectoryError
from ..ship import DEFAULT_XI_M, ShipProfile
from .smoothing import SmoothPath
from .squat import squat_speed_limit

WIDTH_FLOOR = 0.3
#: The limits on the speed, as recorded per sample in ``TimedTrajectory.binding``.
LIMITS = ("v_max", "turn rate", "lateral acceleration", "width", "squat")


@dataclass(frozen=True)
class TimedTrajectory:
    """Samples at fixed ``dt``: t (s), s (m), x, y (m), heading (rad), speed (m/s),
    acceleration (m/s^2), jerk (m/s^3), turn rate (rad/s); ``v_lim`` at each sample (m/s)."""

    t: np.ndarray
    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    turn_rate: np.ndarray
    v_lim: np.ndarray
    #: per sample: index into ``LIMITS`` of the limit that binds there
    binding: np.ndarray | None = None
    #: per sample: charted depth (m, plus tide; NaN where not charted)
    depth: np.ndarray | None = None

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @property
    def xy(self) -> np.ndarray:
        return np.column_stack([self.x, self.y])

    def as_rows(self) -> list[dict[str, Any]]:
        cols = ("t", "s", "x", "y", "heading", "speed", "acceleration", "jerk", "turn_rate",
                "v_lim")
        arrays = [getattr(self, c) for c in cols]
        rows: list[dict[str, Any]] = [dict(zip(cols, (float(a[i]) for a in arrays), strict=True))
                                      for i in range(len(self.t))]
        for i, row in enumerate(rows):
            if self.depth is not None:
                row["depth"] = float(self.depth[i]) if math.isfinite(self.depth[i]) else None
            if self.binding is not None:
                row["limit"] = LIMITS[int(self.binding[i])]
        return rows

    def stretches(self) -> list[tuple[float, float, str]]:
        """(from s, to s in m, binding limit) along the trajectory, merged where equal."""
        if self.binding is None or len(self.s) == 0:
            return []
        out: list[tuple[float, float, str]] = []
        start = 0
        for i in range(1, len(self.s) + 1):
            if i == len(self.s) or self.binding[i] != self.binding[start]:
                out.append((float(self.s[start]), float(self.s[i - 1]),
                            LIMITS[int(self.binding[start])]))
                start = i
        return out


def speed_limit(path: SmoothPath, width: np.ndarray, ship: ShipProfile,
                xi: float = DEFAULT_XI_M, width_floor: float = WIDTH_FLOOR,
                depth: np.ndarray | None = None) -> np.ndarray:
    """v_lim (m/s) at every sample of ``path`` given the DWC ``width`` (m) there (and the
    charted ``depth``, m, for the squat limit)."""
    return speed_limits(path, width, ship, xi, width_floor, depth)[0]


def speed_limits(path: SmoothPath, width: np.ndarray, ship: ShipProfile,
                 xi: float = DEFAULT_XI_M, width_floor: float = WIDTH_FLOOR,
                 depth: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """v_lim (m/s) at every sample of ``path`` and the index into ``LIMITS`` of the limit
    that binds there; the squat limit applies where ``depth`` (m) is charted and the ship's
    draft is known."""
    k = np.abs(path.curvature)
    n = len(path.s)
    with np.errstate(divide="ignore"):
        each = [np.full(n, ship.v_max), ship.r_max / k,
                np.sqrt(ship.a_lat_max / k) if ship.a_lat_max is not None else np.full(n, np.inf),
                ship.v_max * np.clip(np.asarray(width, float) / xi, width_floor, 1.0)]
    if depth is not None and ship.draft is not None:
        each.append(squat_speed_limit(np.asarray(depth, float), 2.0 * np.asarray(width, float),
                                      ship.beam, ship.draft, ship.ukc, ship.block_coefficient))
    else:
        each.append(np.full(n, np.inf))
    stack = np.vstack(each)
    binding = np.argmin(stack, axis=0)
    return stack[binding, np.arange(n)], binding


def _change_distance(v1: float, v2: float, a: float, j: float) -> float:
    """Distance (m) of a time-optimal jerk-limited speed change v1 -> v2 (zero acceleration at
    both ends): the mean speed times the duration of the acceleration profile."""
    dv = abs(v2 - v1)
    if dv == 0.0:
        return 0.0
    dur = dv / a + a / j if dv >= a * a / j else 2.0 * math.sqrt(dv / j)
    return 0.5 * (v1 + v2) * dur


def _reachable(v_from: float, length: float, cap: float, a: float, j: float) -> float:
    """Largest speed <= cap reachable from (or braking to) ``v_from`` within ``length`` m."""
    if _change_distance(v_from, cap, a, j) <= length:
        return cap
    lo, hi = min(v_from, cap), cap
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if _change_distance(v_from, mid, a, j) <= length:
            lo = mid
        else:
            hi = mid
    return lo


def _runs(s: np.ndarray, lim: np.ndarray, v_max: float, min_run: float) -> list[list[float]]:
    """[start s, end s, limit] runs of the quantised (rounded down) limit."""
    q = 0.05 * v_max
    ql = np.maximum(np.floor(lim / q + 1e-9) * q, q)
    runs: list[list[float]] = []
    start = 0
    for i in range(1, len(s) + 1):
        if i == len(s) or ql[i] != ql[start]:
            runs.append([float(s[start]), float(s[min(i, len(s) - 1)]), float(ql[start])])
            start = i
    runs[-1][1] = float(s[-1])
    changed = True
    while changed and len(runs) > 1:
        changed = False
        for k, r in enumerate(runs):
            if r[1] - r[0] < min_run:
                nb = k - 1 if k == len(runs) - 1 or (k > 0 and runs[k - 1][2] <= runs[k + 1][2]
                                                     ) else k + 1
                lo, hi = min(k, nb), max(k, nb)
                runs[lo] = [runs[lo][0], runs[hi][1], min(runs[lo][2], runs[hi][2])]
                del runs[hi]
                changed = True
                break
    return runs


#: A trajectory of more samples than this is refused up front (about 100 MB of samples).
MAX_SAMPLES = 2_000_000


def check_samples(duration: float, dt: float) -> None:
    """A ResourceError where a trajectory of ``duration`` s sampled every ``dt`` s would
    exceed :data:`MAX_SAMPLES`."""
    n = duration / dt
    if not n <= MAX_SAMPLES:
        raise ResourceError(
            f"a {duration:.0f} s trajectory sampled every {dt:g} s would have {n:.2g} "
            f"samples (limit {MAX_SAMPLES:.0e}): give a --dt of at least "
            f"{duration / MAX_SAMPLES:.2g} s")


def time_parameterise(path: SmoothPath, width: np.ndarray, ship: ShipProfile,
                      xi: float = DEFAULT_XI_M, dt: float = 0.5, v_start: float = 0.0,
                      v_end: float = 0.0, min_run: float = 20.0,
                      depth: np.ndarray | None = None) -> TimedTrajectory:
    """Jerk-limited trajectory along ``path`` (see module docstring), sampled every ``dt`` s;
    ``depth`` (m) at the path's samples adds the squat limit."""
    if not (dt > 0 and math.isfinite(dt)):
        raise ParameterError(f"dt must be positive, got {dt}")
    lim, bind = speed_limits(path, width, ship, xi, depth=depth)
    if v_start > lim[0] + 1e-9 or v_end > lim[-1] + 1e-9 or v_start < 0 or v_end < 0:
        raise ParameterError("start/end speed outside [0, v_lim] at the path's ends")
    runs = _runs(path.s, lim, ship.v_max, min_run)
    n = len(runs)
    a, j = ship.a_max, ship.j_max
    v = [v_start] + [min(runs[k][2], runs[k + 1][2]) for k in range(n - 1)] + [v_end]
    for k in range(n - 1, -1, -1):  # backward: brake in time
        v[k] = min(v[k], _reachable(v[k + 1], runs[k][1] - runs[k][0], runs[k][2], a, j))
    for k in range(n):  # forward: accelerate only as far as possible
        v[k + 1] = min(v[k + 1], _reachable(v[k], runs[k][1] - runs[k][0], runs[k][2], a, j))
    otg = Ruckig(1)
    pieces: list[tuple[float, Trajectory]] = []
    t0 = 0.0
    for k, (s0, s1, cap) in enumerate(runs):
        inp = InputParameter(1)
        inp.current_position, inp.current_velocity, inp.current_acceleration = [s0], [v[k]], [0.0]
        inp.target_position, inp.target_velocity, inp.target_acceleration = [s1], [v[k + 1]], [0.0]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [cap], [a], [j]
        traj = Trajectory(1)
        res = otg.calculate(inp, traj)
        if res not in (Result.Working, Result.Finished):
            raise TrajectoryError(f"ruckig could not profile section {k} ({res})")
        pieces.append((t0, traj))
        t0 += traj.duration
    check_samples(t0, dt)
    t = np.arange(0.0, t0 + 1e-9, dt)
    if t[-1] < t0:
        t = np.r_[t, t0]
    s_out, v_out, a_out = (np.empty(len(t)) for _ in range(3))
    starts = np.array([p[0] for p in pieces])
    which = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(pieces) - 1)
    for i, (ti, w) in enumerate(zip(t, which, strict=True)):
        start, traj = pieces[w]
        pos, vel, acc = traj.at_time(min(ti - start, traj.duration))
        s_out[i], v_out[i], a_out[i] = pos[0], vel[0], acc[0]
    jerk = np.r_[np.diff(a_out) / np.diff(t), 0.0]
    x = np.interp(s_out, path.s, path.xy[:, 0])
    y = np.interp(s_out, path.s, path.xy[:, 1])
    heading = np.interp(s_out, path.s, path.heading)
    kappa = np.interp(s_out, path.s, path.curvature)
    near = np.clip(np.searchsorted(path.s, s_out), 0, len(path.s) - 1)
    before = np.maximum(near - 1, 0)
    # a sample between two path vertices gets the lesser of their depths and speed limits:
    # where the vertices straddle the edge of a depth area the sample may lie on either side
    # of it, and the shallower side's is the figure that does not flatter
    return TimedTrajectory(t, s_out, x, y, heading, v_out, a_out, jerk, kappa * v_out,
                           np.minimum(lim[before], lim[near]), bind[near],
                           None if depth is None else np.minimum(
                               np.asarray(depth, float)[before], np.asarray(depth, float)[near]))
