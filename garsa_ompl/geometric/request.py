"""What a plan is asked for and what it answers: :class:`PlanRequest` (validated once, frozen)
and :class:`PlanResult`, with the planners a request may name."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from dataclasses import field as dc_field
from typing import Any

import numpy as np
import shapely

from ..base.registry import DEFAULT_LENGTH_WEIGHT, check_objective
from ..errors import ParameterError
from ..evaluation.evaluate import PathMetrics
from ..field.corridor import CorridorDiscs
from ..field.lane import LANES, check_lane
from ..field.obstacles import Obstacles
from ..field.width_field import WidthField
from ..network.ranking import MAX_DETOUR, check_max_detour
from ..network.routes import Route
from ..ship import DEFAULT_XI_M, KEEP_FRACTION, ShipProfile, check_xi
from ..validate import Range, is_int, is_number, option, point

#: Planners that work with a Python objective (each tested) and the GARSA planner itself.
PLANNERS = ("RRTstar", "InformedRRTstar", "SORRTstar", "BITstar", "AORRTC", "FMT", "RRT",
            "RRTConnect", "GARSA")
#: Planners refused, and why: PRM and PRM* deadlock with Python callbacks in these bindings;
#: the others are not bound in them.
_UNBOUND = "compiled into the OMPL 2.0.1 wheel's libompl.so but not bound in its Python module"
REFUSED = {"PRM": "deadlocks with a Python objective", "PRMstar":
           "deadlocks with a Python objective", "LazyPRMstar": _UNBOUND,
           "AITstar": _UNBOUND, "ABITstar": _UNBOUND, "EITstar": _UNBOUND, "TRRT": _UNBOUND,
           "CForest": _UNBOUND}
#: Planners refused with headings (Dubins or Reeds-Shepp curves), and why.
NO_HEADINGS = {
    "FMT": "FMT* connects each sample to its neighbours within a radius that assumes a "
           "metric space, and Dubins curves are not one (the distance is not symmetric): "
           "each of its samples meets nearly every other, so even 300 samples run for "
           "minutes; use RRTstar, InformedRRTstar, BITstar, AORRTC or RRTConnect",
    "GARSA": "the GARSA planner returns the route's polyline; with headings the route's own "
             "curves are a candidate of every other planner",
}
#: Metres per OMPL state coordinate in plan(): states are in km.
UNIT = 1000.0
#: plan() picks the SPI-best of this many shortest candidate routes (Yen's enumeration is
#: the cost on charts with many islets).
PLAN_MAX_ROUTES = 100
#: Time cap (s) of a solve bounded by iterations alone.
MAX_SOLVE_S = 600.0


@dataclass(frozen=True, repr=False)
class PlanResult:
    """A planned path (local m) with the route it refines and the evaluator's scores.

    ``vertices`` is the planner's tree size (for BIT*, the samples it drew); ``corridor`` the
    corridor's discs (``corridor.polygon()`` draws it); ``c_offer`` (m)
    the clearance the route offers and ``required_clearance`` (m) what every state kept;
    ``from_route`` is True when the route's own polyline (with headings, its curves) cost
    less than the planner's path and was returned; ``field`` is the width field planned on;
    ``timings`` the seconds of each stage (routes, field, setup, solve, simplify, evaluate)
    and, as ``checks``, the termination checks the OMPL solves made (their iterations);
    ``legs`` the number of legs the corridor was planned in; ``request`` the request.
    """

    route: Route
    xy: np.ndarray
    planner: str
    metrics: PathMetrics
    solve_time_s: float
    vertices: int
    corridor: CorridorDiscs | None
    c_offer: float = math.nan
    required_clearance: float = math.nan
    from_route: bool = False
    field: WidthField | None = None
    timings: dict[str, float] | None = None
    legs: int = 1
    #: what was asked for
    request: PlanRequest | None = None
    #: with ``lane="starboard"``: the share (0-1) of the path, 2 xi from its ends, on the
    #: starboard half where the route is narrower than 2 xi (NaN: nowhere that narrow)
    starboard_share: float | None = None
    #: the route's taut string (the shortest path in its channel at a clearance level) cost
    #: less than the planner's path and is returned
    from_taut: bool = False

    def __repr__(self) -> str:
        """A short summary, not the arrays: planner, lengths, clearances, time."""
        m = self.metrics
        own = (", the route's own line" if self.from_route else
               ", the route's taut string" if self.from_taut else "")
        return (f"PlanResult({self.planner}{own}: path {m.length_m:.0f} m along a "
                f"{self.route.length:.0f} m route, {len(self.xy)} vertices, min clearance "
                f"{m.min_clearance_m:.1f} m (offered {self.c_offer:.1f} m, kept "
                f"{self.required_clearance:.1f} m), {self.legs} leg"
                f"{'s' if self.legs != 1 else ''}, solved in {self.solve_time_s:.2f} s, "
                f"{self.vertices} planner vertices)")

    __str__ = __repr__




def wrap_heading(h: float) -> float:
    """A heading (rad) in [-pi, pi), OMPL's SO2 range: pi itself is out of its bounds there,
    so a heading of 180 degrees (clockwise, from north) becomes -pi, as 270 does."""
    out = math.fmod(h + math.pi, 2 * math.pi)
    return (out + 2 * math.pi if out < 0 else out) - math.pi


def check_planner(name: object) -> str:
    """``name`` if it is one of :data:`PLANNERS`, else a ParameterError saying why not."""
    if isinstance(name, str) and name in REFUSED:
        raise ParameterError(f"planner {name} is refused: it {REFUSED[name]}")
    if not isinstance(name, str) or name not in PLANNERS:
        raise ParameterError(f"unknown planner {name!r}; choose one of {', '.join(PLANNERS)}")
    return name


@dataclass(frozen=True)
class PlanRequest:
    """What one plan is asked for, validated once on construction (local metres, seconds,
    radians); see :func:`plan` for the meaning of each field.

    ``time_limit`` None becomes 1 s alone, or the cap ``MAX_SOLVE_S`` beside ``iterations``;
    headings are wrapped into [-pi, pi).
    """

    start: tuple[float, float]
    goal: tuple[float, float]
    ship: ShipProfile = dc_field(default_factory=ShipProfile)
    planner: str = dc_field(default="RRTstar", metadata=option(
        "--planner", "OMPL planner, or GARSA (the route itself): {planners} (default "
        "{default_planner})"))
    time_limit: float | None = dc_field(default=None, metadata=option(
        "--time", "planning time (s, default 1; with --iterations, whichever ends first)",
        type=float, range=Range(0.0, MAX_SOLVE_S, "s", above=True)))
    iterations: int | None = dc_field(default=None, metadata=option(
        "--iterations", "planner iterations (reproducible with --seed; bounded by --time "
        "too, 600 s when --time is not given)", type=int,
        range=Range(1, 100_000_000, integer=True)))
    seed: int | None = dc_field(default=None, metadata=option(
        "--seed", "OMPL random seed", type=int, range=Range(0, 2**32 - 1, integer=True)))
    xi: float = DEFAULT_XI_M
    corridor: bool = dc_field(default=True, metadata=option(
        "--no-corridor", "plan in the whole waterway", action="store_false"))
    length_weight: float = DEFAULT_LENGTH_WEIGHT
    field_res: float | None = None
    simplify: bool = True
    objective: str = dc_field(default="dwc", metadata=option(
        "--objective", "optimisation objective: dwc (clearance and DWC, default) or length "
        "(OMPL's path length, the plain baseline; with --no-corridor), or one registered with "
        "base.register_objective", choices=("{objectives}",)))
    start_heading: float | None = None
    goal_heading: float | None = None
    keep: float = dc_field(default=KEEP_FRACTION, metadata=option(
        "--keep", "fraction of the clearance the route offers that every point of the path "
        "keeps (default {keep})", type=float, range=Range(0.0, 0.99)))
    prefer_fairways: bool = dc_field(default=False, metadata=option(
        "--prefer-fairways", "ENC: water in fairways and along recommended tracks costs less "
        "(the planner leans towards them)", action="store_true"))
    lane: str = dc_field(default="centre", metadata=option(
        "--lane", "centre (the paper's, default) or starboard: keep to the starboard half "
        "where the channel is narrower than 2 xi (COLREG Rule 9)", choices=LANES))
    max_detour: float = dc_field(default=MAX_DETOUR, metadata=option(
        "--max-detour", "with the ship's PIANC width, the largest ratio of a route's taut "
        "length to the shortest suitable route's before SPI stops buying it (default "
        "{max_detour}; see network.ranking)", type=float, range=Range(1.0, 100.0)))
    reverse: bool = dc_field(default=False, metadata=option(
        "--reverse", "with headings: Reeds-Shepp curves, astern allowed (berthing); off by "
        "default", action="store_true"))
    #: plan a long corridor in legs (off: in one piece)
    split: bool = True
    #: without the corridor: the polygon (m, shapely) the field and the states keep to
    #: (default the whole water)
    window: Any = None
    #: go on past the budget until a first exact solution, up to this many termination
    #: checks in all (OMPL planners; the report's plain baseline: what RRT* needs alone)
    until_solved: int | None = None
    #: obstacles in time (:mod:`garsa_ompl.field.obstacles`) every state and motion keeps the
    #: ship's own clearance need from; the plan's states carry no clock, so a moving one is
    #: kept clear of at every time it exists
    obstacles: Obstacles | None = None

    def __post_init__(self) -> None:
        put = object.__setattr__
        put(self, "start", point(self.start, "start"))
        put(self, "goal", point(self.goal, "goal"))
        if not isinstance(self.ship, ShipProfile):
            raise ParameterError(f"ship must be a ShipProfile, got {type(self.ship).__name__}")
        check_xi(self.xi)
        put(self, "xi", float(self.xi))
        it = self.iterations
        if it is not None and not (is_int(it) and it > 0):
            raise ParameterError(f"iterations must be a positive integer, got {it!r}",
                                 field="iterations")
        limit = self.time_limit
        if limit is None:
            limit = 1.0 if it is None else MAX_SOLVE_S
        if not (is_number(limit) and limit > 0 and math.isfinite(limit)):
            raise ParameterError(f"time limit must be a positive number of seconds, got "
                                 f"{limit!r}", field="time_limit", subject="time limit")
        put(self, "time_limit", float(limit))
        if self.seed is not None and not (is_int(self.seed) and 0 <= self.seed < 2**32):
            raise ParameterError(f"seed must be an integer from 0 to 2**32 - 1, got "
                                 f"{self.seed!r}", field="seed")
        if not (is_number(self.keep) and 0.0 <= self.keep < 1.0):
            raise ParameterError(f"keep must be a fraction in [0, 1), got {self.keep!r}",
                                 field="keep")
        put(self, "keep", float(self.keep))
        res = self.field_res
        if res is not None and not (is_number(res) and res > 0 and math.isfinite(res)):
            raise ParameterError(f"field_res must be a positive number of metres, got {res!r}")
        lw = self.length_weight
        if not (is_number(lw) and lw > 0 and math.isfinite(lw)):
            raise ParameterError(f"length_weight must be a positive number, got {lw!r}")
        put(self, "max_detour", check_max_detour(self.max_detour))
        check_planner(self.planner)
        check_objective(self.objective)
        check_lane(self.lane)
        if self.lane != "centre" and (self.objective == "length" or not self.corridor):
            raise ParameterError(f"lane {self.lane} needs the dwc objective in the route's "
                                 "corridor (it steers by the clearance the objective sees)")
        if (self.start_heading is None) != (self.goal_heading is None):
            raise ParameterError("give both headings or neither")
        for name in ("start_heading", "goal_heading"):
            h = getattr(self, name)
            if h is None:
                continue
            if not (is_number(h) and math.isfinite(h)):
                raise ParameterError("headings must be finite numbers of radians")
            put(self, name, wrap_heading(float(h)))
        if self.window is not None:
            w = self.window
            if not (isinstance(w, shapely.Geometry) and w.geom_type in (
                    "Polygon", "MultiPolygon") and not w.is_empty and w.is_valid):
                raise ParameterError(f"window must be a valid shapely polygon in metres, got "
                                     f"{type(w).__name__}")
            if self.corridor:
                raise ParameterError("a window applies to plans without the corridor (the "
                                     "corridor is the window of a GARSA plan)")
        us = self.until_solved
        if us is not None and not (is_int(us) and us > 0):
            raise ParameterError(f"until_solved must be a positive integer, got {us!r}")
        put(self, "obstacles", Obstacles.of(self.obstacles) or None)
        if not isinstance(self.reverse, bool):
            raise ParameterError(f"reverse must be True or False, got {self.reverse!r}")
        if self.planner in NO_HEADINGS and self.start_heading is not None:
            raise ParameterError(f"planner {self.planner} is not run with headings: "
                                 f"{NO_HEADINGS[self.planner]}", field="planner")
        if self.reverse and self.start_heading is None:
            raise ParameterError("reverse (Reeds-Shepp curves, astern allowed) needs headings "
                                 "at the start and the goal", field="reverse")

    @property
    def headings(self) -> tuple[float, float] | None:
        """(start, goal) headings (rad, counter-clockwise from +x), or None."""
        if self.start_heading is None or self.goal_heading is None:
            return None
        return (self.start_heading, self.goal_heading)

    @property
    def solve_limit(self) -> float:
        """The solve's time limit (s)."""
        assert self.time_limit is not None  # set in __post_init__
        return self.time_limit


def request_options() -> dict[str, tuple[str, Any]]:
    """The request's command-line options: argparse name -> (field name, its
    :class:`~garsa_ompl.validate.Option`), in the fields' order."""
    out = {}
    for f in dataclasses.fields(PlanRequest):
        opt = f.metadata.get("option")
        if opt is not None:
            out[opt.dest] = (f.name, opt)
    return out
