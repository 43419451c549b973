"""The path own ship follows in the loop (dense samples, headings, the speed limits the path
and its water set) and its speed along it: a ruckig profile regenerated online each step."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..field.axis import ridge_dwc
from ..network.graph import RouteNetwork
from ..polyline import arc_length, densify
from ..ship import ShipProfile
from ..trajectory.ruckig_profile import speed_limits


class OwnPath:
    """A path own ship follows: dense samples, arc length, headings, speed limits."""

    def __init__(self, xy: np.ndarray, network: RouteNetwork, ship: ShipProfile, xi: float,
                 step: float = 2.0) -> None:
        xy, _ = densify(np.asarray(xy, float), step)
        keep = np.r_[True, np.any(np.diff(xy, axis=0) != 0.0, axis=1)]
        self.xy = xy[keep]
        self.s = arc_length(self.xy)
        d = np.gradient(self.xy, axis=0)
        self.heading = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
        ds = np.gradient(self.s)
        ds[ds == 0] = 1.0
        curvature = np.gradient(self.heading) / ds
        smooth = dataclasses.make_dataclass("P", ["xy", "s", "heading", "curvature"])(
            self.xy, self.s, self.heading, curvature)
        own = network.waterway.clearance(self.xy[:, 0], self.xy[:, 1])
        self.clear = own  # the shore's clearance (m) at every sample
        width = ridge_dwc(network, self.xy, own)
        self.v_lim, _ = speed_limits(smooth, width, ship, xi=xi)  # type: ignore[arg-type]

    @property
    def length(self) -> float:
        return float(self.s[-1])

    def at(self, s: float) -> tuple[float, float, float]:
        s = float(np.clip(s, 0.0, self.s[-1]))
        return (float(np.interp(s, self.s, self.xy[:, 0])),
                float(np.interp(s, self.s, self.xy[:, 1])),
                float(np.interp(s, self.s, self.heading)))

    def limit_ahead(self, s: float, v: float, a_max: float) -> float:
        """The speed (m/s) that lets the ship meet every limit within its braking distance."""
        reach = v * v / max(2.0 * a_max, 1e-9) + 20.0
        sel = (self.s >= s) & (self.s <= s + reach)
        if not sel.any():
            return float(self.v_lim[-1])
        ahead = self.s[sel] - s
        # the speed from which the ship can slow to each limit over the distance to it
        return float(np.min(np.sqrt(self.v_lim[sel] ** 2 + 2.0 * a_max * ahead)))

    def project(self, xy: np.ndarray) -> float:
        """The arc position (m) of the path point nearest ``xy``."""
        d = np.hypot(*(self.xy - xy).T)
        return float(self.s[int(np.argmin(d))])


class OnlineSpeed:
    """Own ship's speed along its path: a ruckig velocity-interface profile, regenerated
    every step from the current speed and acceleration (jerk-limited)."""

    def __init__(self, ship: ShipProfile, dt: float, v0: float = 0.0) -> None:
        from ruckig import ControlInterface, InputParameter, OutputParameter, Ruckig

        self.otg = Ruckig(1, dt)
        self.inp = InputParameter(1)
        self.out = OutputParameter(1)
        self.inp.control_interface = ControlInterface.Velocity
        self.inp.current_position = [0.0]
        self.inp.current_velocity = [v0]
        self.inp.current_acceleration = [0.0]
        self.inp.target_acceleration = [0.0]
        self.inp.max_velocity = [ship.v_max]
        self.inp.max_acceleration = [ship.a_max]
        self.inp.max_jerk = [ship.j_max]

    def step(self, target: float) -> tuple[float, float, float]:
        """One step towards ``target`` m/s: (distance run, speed, acceleration)."""
        self.inp.target_velocity = [max(0.0, target)]
        self.inp.current_position = [0.0]
        self.otg.update(self.inp, self.out)
        run = float(self.out.new_position[0])
        v, a = float(self.out.new_velocity[0]), float(self.out.new_acceleration[0])
        self.out.pass_to_input(self.inp)
        if v < 0.0:  # never astern
            v, a = 0.0, 0.0
            self.inp.current_velocity = [0.0]
            self.inp.current_acceleration = [0.0]
        return max(run, 0.0), v, a

    @property
    def v(self) -> float:
        return float(self.inp.current_velocity[0])
