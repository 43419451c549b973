"""The baselines the loop runs beside GARSA's follower: the paper's Dynamic Window Approach with
the other ships in its clearance term, and a velocity-obstacle avoider over the same
predictions; both steer a unicycle within the ship's limits for a carrot on the planned path."""

from __future__ import annotations

import math

import numpy as np

from ..geometric.request import PlanRequest
from ..network.graph import RouteNetwork
from ..ship import ShipProfile
from .manoeuvre import (
    Other,
)
from .own_path import OwnPath
from .record import EncounterSettings, Record


class Kinematic:
    """A ship steered by speed and turn-rate commands (DWA, VO): a unicycle within the
    ship's acceleration and turn-rate limits, steering for a carrot on the planned path
    (pure pursuit: the path point ``LOOKAHEAD_L`` ship lengths beyond the ship's foot on
    it, the foot searched forward only)."""

    LOOKAHEAD_L = 4.0

    def __init__(self, network: RouteNetwork, base: OwnPath, ship: ShipProfile, cruise: float,
                 cfg: EncounterSettings, request: PlanRequest) -> None:
        self.network, self.base, self.ship, self.cruise, self.cfg = network, base, ship, \
            cruise, cfg
        self.foot = 0.0
        x, y, h = base.at(0.0)
        self.x, self.y, self.h, self.v, self.w = x, y, h, min(cfg.start_speed, ship.v_max), 0.0
        self.goal = np.asarray(request.goal, float)
        self.lookahead = max(self.LOOKAHEAD_L * ship.length, 50.0)

    def pose(self) -> tuple[float, float, float, float]:
        return (self.x, self.y, self.h, self.v)

    def arrived(self) -> bool:
        return math.hypot(self.x - self.goal[0], self.y - self.goal[1]) < 1.0

    def _waypoint(self) -> np.ndarray:
        b = self.base
        window = (b.s >= self.foot - 1.0) & (b.s <= self.foot + 4.0 * self.lookahead + 50.0)
        k = np.flatnonzero(window)
        near = k[int(np.argmin(np.hypot(b.xy[k, 0] - self.x, b.xy[k, 1] - self.y)))]
        self.foot = max(self.foot, float(b.s[near]))
        x, y, _ = b.at(self.foot + self.lookahead)
        return np.array([x, y])

    def _move(self, v_cmd: float, w_cmd: float, dt: float) -> None:
        dv = float(np.clip(v_cmd - self.v, -self.ship.a_max * dt, self.ship.a_max * dt))
        self.v = float(np.clip(self.v + dv, 0.0, self.ship.v_max))
        self.w = float(np.clip(w_cmd, -self.ship.r_max, self.ship.r_max))
        self.h += self.w * dt
        self.x += self.v * math.cos(self.h) * dt
        self.y += self.v * math.sin(self.h) * dt

    def _moving_clearance(self, px: np.ndarray, py: np.ndarray, times: np.ndarray,
                          others: list[Other]) -> np.ndarray:
        """Least distance (m) of points at times (s from now) to the other ships' hulls."""
        out = np.full(px.shape, math.inf)
        for o in others:
            oxy, _ = o.prediction.at(o.prediction.t[0] + times)
            d = np.hypot(px - oxy[..., 0], py - oxy[..., 1]) - 0.5 * (self.ship.length
                                                                        + o.length)
            need = o.required if o.required >= 0 else self.ship.margin
            out = np.minimum(out, d - need)
        return out


class DwaFollower(Kinematic):
    """The paper's Dynamic Window Approach (speeds and turn rates reachable in one control
    period, each rolled out for ``ROLLOUT_S`` s, scored by heading to the carrot, clearance
    and speed) with the other ships' predicted hulls in its clearance term: a rollout, and
    the straight run at its final heading and speed for ``LOOK_S`` s after it, that comes
    closer to a ship than the distance kept is refused (the ships are met minutes ahead, so
    a rollout of seconds alone would see them too late)."""

    ROLLOUT_S = 60.0
    LOOK_S = 300.0
    STEP_S = 5.0

    def step(self, t: float, dt: float, others: list[Other], rec: Record) -> None:
        others = [o for o in others if not o.spread]  # the paper's window: predicted tracks
        target = self._waypoint()
        field_clear = self.network.waterway.clearance
        need = self.ship.min_clearance
        n_roll = max(1, int(self.ROLLOUT_S / self.STEP_S))
        n_look = max(1, int(self.LOOK_S / self.STEP_S))
        t_roll = np.arange(1, n_roll + 1) * self.STEP_S
        t_all = np.arange(1, n_roll + n_look + 1) * self.STEP_S
        best, best_score = None, -math.inf
        least_bad, least_bad_d = (0.0, 0.0), -math.inf
        ang = self.ship.r_max
        for vc in np.linspace(max(0.0, self.v - self.ship.a_max * self.STEP_S),
                              min(self.cruise, self.v + self.ship.a_max * self.STEP_S), 5):
            for wc in np.linspace(-ang, ang, 9):
                h = np.r_[self.h + wc * t_roll, np.full(n_look, self.h + wc * t_roll[-1])]
                px = self.x + np.cumsum(vc * np.cos(h) * self.STEP_S)
                py = self.y + np.cumsum(vc * np.sin(h) * self.STEP_S)
                shore = float(np.min(field_clear(px[:2 * n_roll], py[:2 * n_roll])))
                if shore < need:
                    continue
                ships = float(np.min(self._moving_clearance(px, py, t_all, others))) \
                    if others else math.inf
                if ships < 0.0:
                    if ships > least_bad_d:  # none admissible: the one that keeps furthest
                        least_bad, least_bad_d = (vc, wc), ships
                    continue
                k = n_roll - 1
                err = abs(math.remainder(math.atan2(target[1] - py[k], target[0] - px[k])
                                         - h[k], 2 * math.pi))
                room = min(min(shore, ships + need) / (4.0 * need), 1.0)
                score = 1.0 * (1 - err / math.pi) + 0.4 * room + 0.6 * vc / self.cruise
                if score > best_score:
                    best, best_score = (vc, wc), score
        vc, wc = best if best is not None else least_bad
        self._move(vc, wc, dt)


class VoFollower(Kinematic):
    """Classic velocity obstacles (Fiorini and Shiller 1998) over the predicted ships: the
    admissible velocity nearest the one that heads for the carrot at cruising speed, outside
    every ship's collision cone within the horizon (the cone's radius the two half lengths
    and the distance kept) and keeping the shore's clearance for a look-ahead; where none is
    admissible, the one that misses by most. Headings within 90 deg of the present one are
    tried; the ship turns to the chosen one at its turn rate."""

    LOOK_S = 60.0

    def step(self, t: float, dt: float, others: list[Other], rec: Record) -> None:
        others = [o for o in others if not o.spread]  # cones of the present velocities
        if not hasattr(self, "h_cmd"):
            self.h_cmd = self.h
        target = self._waypoint()
        want = math.atan2(target[1] - self.y, target[0] - self.x)
        pref = np.array([math.cos(want), math.sin(want)]) * self.cruise
        headings = self.h + np.radians(np.arange(-90.0, 91.0, 7.5))
        speeds = np.array([1.0, 0.75, 0.5, 0.25, 0.0]) * self.cruise
        H, V = np.meshgrid(headings, speeds)
        vx, vy = V * np.cos(H), V * np.sin(H)
        ok = np.ones(H.shape, bool)
        miss = np.full(H.shape, np.inf)  # the least miss distance beyond the cone's radius
        p = np.array([self.x, self.y])
        for o in others:
            oxy, _ = o.prediction.at(o.prediction.t[:2])
            ovel = (oxy[1] - oxy[0]) / max(o.prediction.t[1] - o.prediction.t[0], 1e-9)
            radius = 0.5 * (self.ship.length + o.length) + (
                o.required if o.required >= 0 else self.ship.margin)
            rel = oxy[0] - p
            rvx, rvy = vx - ovel[0], vy - ovel[1]
            rv2 = rvx * rvx + rvy * rvy
            tc = (rel[0] * rvx + rel[1] * rvy) / np.maximum(rv2, 1e-9)
            cx, cy = rel[0] - rvx * tc, rel[1] - rvy * tc
            # a velocity is in the cone when it closes (TCPA ahead, within the horizon) and
            # misses by less than the radius; one that opens the distance is admissible
            gap = np.where((tc > 0.0) & (tc <= self.cfg.horizon),
                           np.hypot(cx, cy) - radius, np.inf)
            ok &= gap >= 0.0
            miss = np.minimum(miss, gap)
        look = np.linspace(0.2, 1.0, 5)[:, None, None] * self.LOOK_S
        px, py = self.x + vx * look, self.y + vy * look
        dry = np.min(self.network.waterway.clearance(px.ravel(), py.ravel()).reshape(px.shape),
                     axis=0) < self.ship.min_clearance
        # nearest the preferred velocity, and a little for every change of heading (without
        # it the choice flips between the cone's two edges as the ship turns)
        cost = np.hypot(vx - pref[0], vy - pref[1]) + 0.5 * self.cruise * np.abs(
            np.remainder(H - self.h_cmd + math.pi, 2 * math.pi) - math.pi)
        cost = np.where(ok & ~dry, cost, np.inf)
        i, j = np.unravel_index(int(np.argmin(cost)), cost.shape)
        if not np.isfinite(cost[i, j]):  # nothing admissible: the wet one missing by most
            i, j = np.unravel_index(int(np.argmax(np.where(dry, -np.inf, miss))), cost.shape)
        v_cmd, h_cmd = float(V[i, j]), float(H[i, j])
        self.h_cmd = h_cmd
        w_cmd = math.remainder(h_cmd - self.h, 2 * math.pi) / max(dt, 1e-9)
        self._move(v_cmd, w_cmd, dt)
