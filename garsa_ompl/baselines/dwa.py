"""The paper's path modification (section III-B): the Dynamic Window Approach, as a baseline.

Waypoints are taken along the route every ``spacing`` metres; the ship (x, y, heading, speed,
turn rate) is steered to them one by one. Every ``dt`` the dynamic window of speeds and turn
rates reachable with the ship's acceleration and turn-rate limits is sampled; each candidate is
simulated over ``horizon`` seconds and scored by heading to the waypoint, distance to shore
(from the width field, candidates closer than ``min_clearance`` rejected) and speed. The result
says honestly whether the ship reached the goal, stalled or ran out of steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from ..field.width_field import WidthField
from ..polyline import arc_length, resample
from ..ship import ShipProfile
from ..trajectory.ruckig_profile import TimedTrajectory, check_samples

#: seconds to reach the full turn rate from rest (the turn-rate acceleration is r_max / this)
TURN_RATE_RISE_S = 10.0
#: clearance (multiples of the ship's need) beyond which the clearance term is full
CLEARANCE_SATURATION = 4.0
#: a ship slower than this share of v_max for STALL_S seconds has stalled
STALL_SPEED_SHARE = 0.05
STALL_S = 60.0
#: minimum goal tolerance (m); otherwise half the waypoint spacing
MIN_GOAL_TOLERANCE_M = 10.0
#: Shortest control period (s): a smaller --dt samples the trajectory more densely, the
#: controller still decides this often (its cost grows as the inverse square of the period).
MIN_CONTROL_S = 0.5


@dataclass(frozen=True)
class DwaResult:
    """The followed trajectory and how it ended: 'reached', 'stalled', 'collision' or
    'step limit'."""

    trajectory: TimedTrajectory
    status: str
    waypoints: np.ndarray

    @property
    def reached(self) -> bool:
        return self.status == "reached"


def dwa_follow(route_xy: np.ndarray, field: WidthField, ship: ShipProfile,
               spacing: float = 60.0, dt: float = 1.0, horizon: float = 20.0,
               weights: tuple[float, float, float] = (1.0, 0.4, 0.6),
               goal_tolerance: float | None = None, max_steps: int | None = None,
               n_v: int = 7, n_w: int = 11) -> DwaResult:
    """Follow a route (local m) with DWA; see the module docstring. The controller decides
    every ``max(dt, MIN_CONTROL_S)`` s (its cost grows as the inverse square of its period);
    the trajectory is sampled every ``dt`` s."""
    out_dt, dt = dt, max(dt, MIN_CONTROL_S)
    line = shapely.LineString(np.asarray(route_xy, float))
    n_wp = max(2, int(line.length / spacing) + 1)
    wps = resample(np.asarray(route_xy, float), n_wp)[1:]
    tol = goal_tolerance if goal_tolerance is not None else max(MIN_GOAL_TOLERANCE_M,
                                                                 0.5 * spacing)
    x, y = float(route_xy[0][0]), float(route_xy[0][1])
    d0 = np.asarray(route_xy[1]) - np.asarray(route_xy[0])
    hd, v, w = math.atan2(d0[1], d0[0]), 0.0, 0.0
    ang_acc = ship.r_max / TURN_RATE_RISE_S
    steps = max_steps or int(8 * line.length / (ship.v_max * dt)) + 200
    rows = [(0.0, x, y, hd, v, 0.0, w)]
    need = ship.min_clearance + field.error_m
    k, stall = 0, 0
    status = "step limit"
    h_steps = max(1, int(horizon / dt))
    a1, a2, a3 = weights
    for step in range(1, steps + 1):
        target = wps[k]
        last = k == len(wps) - 1
        best, best_score = None, -math.inf
        for vc in np.linspace(max(0.0, v - ship.a_max * dt), min(ship.v_max, v + ship.a_max * dt),
                              n_v):
            for wc in np.linspace(max(-ship.r_max, w - ang_acc * dt),
                                  min(ship.r_max, w + ang_acc * dt), n_w):
                px, py, ph = x, y, hd
                clear = math.inf
                for _ in range(h_steps):
                    ph += wc * dt
                    px += vc * math.cos(ph) * dt
                    py += vc * math.sin(ph) * dt
                    clear = min(clear, field.clearance(px, py))
                if clear < need:
                    continue
                err = abs((math.atan2(target[1] - py, target[0] - px) - ph + math.pi)
                          % (2 * math.pi) - math.pi)
                room = min(clear / (CLEARANCE_SATURATION * need), 1.0)
                score = a1 * (1 - err / math.pi) + a2 * room + a3 * vc / ship.v_max
                if score > best_score:
                    best, best_score = (vc, wc), score
        if best is None:  # nothing in the window is safe: brake hard, keep heading
            vc, wc = max(0.0, v - ship.a_max * dt), 0.0
        else:
            vc, wc = best
        a = (vc - v) / dt
        hd += wc * dt
        x += vc * math.cos(hd) * dt
        y += vc * math.sin(hd) * dt
        v, w = vc, wc
        rows.append((step * dt, x, y, hd, v, a, w))
        if field.clearance(x, y) < ship.min_clearance:
            status = "collision"
            break
        if math.hypot(target[0] - x, target[1] - y) < (tol if last else spacing * 0.5):
            if last:
                status = "reached"
                break
            k += 1
        stall = stall + 1 if v < STALL_SPEED_SHARE * ship.v_max else 0
        if stall > STALL_S / dt:
            status = "stalled"
            break
    arr = np.array(rows)
    if out_dt < dt:  # resampled at the step asked for (headings unwrapped first)
        check_samples(float(arr[-1, 0]), out_dt)
        t_out = np.arange(0.0, arr[-1, 0] + 1e-9, out_dt)
        arr[:, 3] = np.unwrap(arr[:, 3])
        arr = np.column_stack([t_out] + [np.interp(t_out, arr[:, 0], arr[:, c])
                                         for c in range(1, arr.shape[1])])
    t = arr[:, 0]
    acc = arr[:, 5]
    jerk = np.r_[np.diff(acc) / np.diff(t), 0.0] if len(t) > 1 else np.zeros(1)
    s = arc_length(arr[:, 1:3])
    traj = TimedTrajectory(t, s, arr[:, 1], arr[:, 2], arr[:, 3], arr[:, 4], acc, jerk,
                           arr[:, 6], np.full(len(t), ship.v_max))
    return DwaResult(traj, status, wps)
