"""One way from a planned path to a timed trajectory that keeps the path's clearance."""

from __future__ import annotations

import numpy as np

from ..field.axis import ridge_dwc
from ..network.graph import RouteNetwork
from ..polyline import arc_length, resample
from ..ship import DEFAULT_XI_M, ShipProfile
from ..validate import polyline
from .ruckig_profile import TimedTrajectory, time_parameterise
from .smoothing import SmoothPath, smooth_path

#: How much clearance (m) smoothing may give up against the planned path.
CLEARANCE_GIVE_M = 1.0


def follow_path(network: RouteNetwork, xy: np.ndarray, ship: ShipProfile,
                xi: float = DEFAULT_XI_M, dt: float = 1.0) -> tuple[SmoothPath,
                                                                    TimedTrajectory]:
    """The one path -> trajectory chain: smoothing, then a jerk-limited ruckig profile.

    Parameters
    ----------
    network : the route network (its water and DWC).
    xy : array (n, 2)
        The planned path, local metres.
    ship : the ship's speed (m/s), acceleration (m/s^2), jerk (m/s^3), turn-rate (rad/s) and
        lateral-acceleration limits, and its minimum clearance (m).
    xi : float
        DWC threshold (m) of the width speed limit.
    dt : float
        Sample step (s) of the trajectory.

    Returns
    -------
    (SmoothPath, TimedTrajectory)
        The smoothed path, which keeps the path's own minimum clearance less
        ``CLEARANCE_GIVE_M`` (never below ``ship.min_clearance``), and its time samples.
    """
    ww = network.waterway
    xy = polyline(xy, "path")
    length = float(arc_length(xy)[-1])
    dense = resample(xy, max(2, int(length) + 1))
    path_min = float(ww.clearance(dense[:, 0], dense[:, 1]).min())
    keep = max(ship.min_clearance, path_min - CLEARANCE_GIVE_M)
    smooth = smooth_path(ww, xy, keep)
    own = ww.boundary_distance(smooth.xy[:, 0], smooth.xy[:, 1])
    depth = ww.depth_at(smooth.xy) if ship.draft is not None else None
    traj = time_parameterise(smooth, ridge_dwc(network, smooth.xy, own), ship, xi=xi, dt=dt,
                             depth=depth)
    return smooth, traj
