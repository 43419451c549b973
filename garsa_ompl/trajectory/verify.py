"""``verify()``: every limit checked on a trajectory's samples; returns the violations."""

from __future__ import annotations

import numpy as np

from ..ship import ShipProfile
from ..water.waterway import Waterway
from .ruckig_profile import TimedTrajectory

#: Relative slack for sampling round-off (the jerk is a finite difference of samples).
TOLERANCE = 0.02


def verify(traj: TimedTrajectory, ship: ShipProfile, waterway: Waterway | None = None,
           tolerance: float = TOLERANCE) -> list[str]:
    """Violations of speed (and v_lim), acceleration, jerk, turn rate and, with a waterway,
    clearance; an empty list when the trajectory respects them all."""
    out: list[str] = []

    def check(name: str, values: np.ndarray, limit: float | np.ndarray) -> None:
        excess = np.abs(values) - np.asarray(limit) * (1 + tolerance) - 1e-9
        bad = np.flatnonzero(excess > 0)
        if bad.size:
            i = int(bad[np.argmax(excess[bad])])
            lim = float(np.broadcast_to(limit, values.shape)[i])
            out.append(f"{name} {values[i]:.4g} over its limit {lim:.4g} at t = {traj.t[i]:.1f} s "
                       f"({bad.size} samples)")

    check("speed", traj.speed, ship.v_max)
    check("speed vs v_lim(s)", traj.speed, traj.v_lim)
    check("acceleration", traj.acceleration, ship.a_max)
    check("jerk", traj.jerk, ship.j_max)
    check("turn rate", traj.turn_rate, ship.r_max)
    if np.any(np.diff(traj.s) < -1e-9):
        out.append("the ship moves backwards along the path")
    if waterway is not None:
        inside = waterway.contains(traj.x, traj.y)
        clear = waterway.boundary_distance(traj.x, traj.y)
        if not inside.all():
            out.append(f"{int((~inside).sum())} samples are not in water")
        if clear.min() < ship.min_clearance - 1e-6:
            out.append(f"clearance {clear.min():.2f} m under {ship.min_clearance:g} m")
    return out
