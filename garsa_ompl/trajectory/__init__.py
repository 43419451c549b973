"""From a planned path to something a ship can follow: smoothing, a jerk-limited ruckig speed
profile under turn-rate and width-dependent limits, and checks (the paper's DWA baseline is in
:mod:`garsa_ompl.baselines`)."""

from .follow import follow_path
from .ruckig_profile import TimedTrajectory, speed_limit, time_parameterise
from .smoothing import SmoothPath, smooth_path
from .verify import verify

__all__ = ["SmoothPath", "TimedTrajectory", "follow_path", "smooth_path",
           "speed_limit", "time_parameterise", "verify"]
