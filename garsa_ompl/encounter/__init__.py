"""Own ship among things that move (issue 35): targets and their predicted motion, CPA and
the COLREG situation, the manoeuvres the rules ask for, and the loop that runs own ship with
GARSA's ruckig follower (or the DWA and velocity-obstacle baselines) and judges the run.
OMPL-free but for the one replanning call (:mod:`~garsa_ompl.encounter.replan`).

Front door: :func:`encounter` returns an :class:`Encounter` (what ``garsa-ompl encounter``
writes). The static loop plan -> time -> check -> replan is :func:`plan_in_time`.
"""

from .colreg import RULE_OF, SITUATIONS, situation
from .cpa import cpa, hull_distance, relative_bearing, velocity
from .domain import MovingShip, hull_gap
from .imazu import NM, imazu_case, open_sea
from .loop import Conflict, TimedPlan, conflicts, plan_in_time
from .prediction import Prediction, Predictor
from .record import EncounterSettings, Record
from .run import encounter
from .simulate import FOLLOWERS, planned_path, simulate
from .targets import KN, Target, TargetState, Track
from .verdict import Encounter, TargetEncounter

__all__ = [
    "FOLLOWERS", "KN", "NM", "RULE_OF", "SITUATIONS", "Conflict", "Encounter",
    "EncounterSettings", "MovingShip", "Prediction", "Predictor", "Record", "Target",
    "TargetEncounter", "TargetState", "TimedPlan", "Track", "conflicts", "cpa", "encounter",
    "hull_distance", "hull_gap", "imazu_case", "open_sea", "plan_in_time", "planned_path",
    "relative_bearing", "simulate", "situation", "velocity",
]
