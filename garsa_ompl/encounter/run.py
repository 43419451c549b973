"""The encounter stage's front door: :func:`encounter` runs own ship from a start to a goal
among targets with a follower and returns the judged :class:`~garsa_ompl.encounter.verdict.
Encounter` (what ``garsa-ompl encounter`` writes)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import ParameterError
from ..geometric.request import PlanRequest
from ..network.graph import RouteNetwork
from ..ship import ShipProfile
from ..validate import of_type, point
from .record import EncounterSettings, Record
from .simulate import FOLLOWERS, STALL_S, simulate
from .targets import Target, Track
from .verdict import Encounter, judge_run


def encounter(network: RouteNetwork, start: tuple[float, float], goal: tuple[float, float],
              targets: Sequence[Target], ship: ShipProfile | None = None,
              follower: str = "ruckig", *, speed: float | None = None,
              settings: EncounterSettings | None = None, path: np.ndarray | None = None,
              history: Sequence[Track] = (), **plan_options: Any) -> Encounter:
    """Own ship (``ship``, default :class:`ShipProfile`) from ``start`` to ``goal`` (local m)
    among ``targets`` at ``speed`` m/s (default the ship's ``v_max``), moved by ``follower``
    (``ruckig``: GARSA's planned path with COLREG manoeuvres and online ruckig profiles;
    ``dwa`` or ``vo``: the baselines), every ``settings.dt`` s; ``plan_options`` are
    :class:`PlanRequest` fields for the plan it follows (or ``path``, m, when it is known);
    ``history``: recorded tracks on the encounter's clock (an AIS log), each fix predicting
    from the moment it was logged on where ``settings.seen_ways``
    (:mod:`~garsa_ompl.encounter.seen`).
    The run judged (:mod:`~garsa_ompl.encounter.verdict`), with a reason when own ship did
    not arrive."""
    of_type(network, RouteNetwork, "network")
    start_xy, goal_xy = point(start, "start"), point(goal, "goal")
    if not isinstance(targets, Sequence) or isinstance(targets, (str, bytes)):
        raise ParameterError("targets must be a list of Target")
    for k, tg in enumerate(targets):
        of_type(tg, Target, f"targets[{k}]")
    names = [tg.name for tg in targets]
    if len(set(names)) != len(names):
        raise ParameterError("every target needs a name of its own: "
                             + ", ".join(sorted({n for n in names if names.count(n) > 1})))
    ship = ship if ship is not None else ShipProfile()
    of_type(ship, ShipProfile, "ship")
    if follower not in FOLLOWERS:
        raise ParameterError(f"follower must be one of {', '.join(FOLLOWERS)}, got "
                             f"{follower!r}", field="follower", subject="follower")
    if speed is not None and not (isinstance(speed, (int, float)) and math.isfinite(speed)
                                  and 0.0 < speed <= ship.v_max + 1e-9):
        raise ParameterError(f"speed must be a positive number of m/s up to the ship's v_max "
                             f"({ship.v_max:g} m/s), got {speed!r}", field="speed",
                             subject="speed")
    cfg = settings if settings is not None else EncounterSettings()
    of_type(cfg, EncounterSettings, "settings")
    fields = {f.name for f in dataclasses.fields(PlanRequest)}
    unknown = sorted(set(plan_options) - fields)
    if unknown:
        raise ParameterError(f"unknown plan option(s): {', '.join(unknown)}")
    request = PlanRequest(start=(float(start_xy[0]), float(start_xy[1])),
                          goal=(float(goal_xy[0]), float(goal_xy[1])), ship=ship,
                          **plan_options)
    if not isinstance(history, Sequence) or not all(isinstance(h, Track) for h in history):
        raise ParameterError("history must be a list of Track")
    if cfg.seen_ways and not history:
        raise ParameterError("seen_ways needs the tracks seen (history: an AIS log)",
                             field="seen_ways", subject="seen_ways")
    rec, planned = simulate(network, request, list(targets), follower, cfg, speed, path,
                            history)
    result = judge_run(network, rec, list(targets), ship, cfg, follower, planned)
    if not result.arrived:
        result = dataclasses.replace(result, reason=why_not(network, rec, list(targets),
                                                            result))
    return result


def why_not(network: RouteNetwork, rec: Record, targets: list[Target], result: Encounter
            ) -> str:
    """One line: why own ship did not reach its goal (which target held it, where, what
    would help)."""
    own = np.asarray(rec.own, float)
    x, y = own[-1, 0], own[-1, 1]
    where = network.waterway.where((float(x), float(y)))
    near, name, sit = math.inf, "", "none"
    for k, tg in enumerate(targets):
        st = np.asarray(rec.targets[k], float)
        if np.isfinite(st[-1, 0]):
            d = math.hypot(st[-1, 0] - x, st[-1, 1] - y)
            if d < near:
                near, name, sit = d, tg.name, rec.situations.get(k, ("none", 0.0))[0]
    held = f"; {name} ({sit}) is {near:.0f} m away" if name else ""
    if rec.status == "stalled":
        return (f"own ship made no progress for {STALL_S:.0f} s at {where}{held}: no "
                "manoeuvre in the water kept the distance (a smaller --safe-distance, or a "
                "later departure, would help)")
    return (f"own ship had not arrived when the run's time cap ended it, at {where}{held} "
            f"(least distance {result.min_distance_m:.0f} m)")
