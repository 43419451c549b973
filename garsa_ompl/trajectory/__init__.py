"""From a planned path to something a ship can follow: smoothing, a jerk-limited ruckig speed
profile under turn-rate and width-dependent limits, the paper's DWA baseline, and checks."""

from .dwa import DwaResult, dwa_follow
from .follow import follow_path
from .ruckig_profile import TimedTrajectory, speed_limit, time_parameterise
from .smoothing import SmoothPath, smooth_path
from .verify import verify

__all__ = ["DwaResult", "SmoothPath", "TimedTrajectory", "dwa_follow", "follow_path",
           "smooth_path",
           "speed_limit", "time_parameterise", "verify"]
