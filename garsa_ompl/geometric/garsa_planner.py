"""The GARSA route as an OMPL planner: the SPI-best route as a valid polyline.

:class:`GarsaPlanner` is an ``ompl.base.Planner``: ``solve(ptc)`` reads start and goal from
the planner input states, attaches them to the route network, takes the best-ranked route the
ship fits, simplifies it as far as the space information's motion checks allow and hands it to
the problem definition as a ``PathGeometric``. It runs in ``SimpleSetup`` and in
``ompl.tools.Benchmark`` beside OMPL's own planners; ``bench.setPostRunEvent(record_best_cost)``
gives its runs a best cost (its path's cost under the problem's objective), as RRT*'s have.

In these bindings (OMPL 2.0.1, nanobind) the start must be read through
``getPlannerInputStates().nextStart()``: ``ProblemDefinition.getStartState()`` hands Python
ownership of a state the problem definition also frees, and the process aborts when the
problem definition goes (that was the crash first blamed on ``addSolutionPath``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from ..base.validity import xy_reader
from ..errors import GarsaError, ParameterError
from ..network.graph import RouteNetwork
from ..network.routes import Route
from ..ship import DEFAULT_XI_M, ShipProfile, offered_clearance, required_clearance
from .corridor_field import open_resolution, plan_field, plan_resolution
from .garsa import route_polyline, ship_route
from .request import UNIT, check_planner
from .setup import PlanningSetup, ompl_log_level, state_space
from .simplification import legs_valid, set_xy


class GarsaPlanner(ob.Planner):
    """OMPL planner answering with the SPI-best route of ``network`` (local metres; states
    in units of ``unit`` metres, RealVector(2)). ``ship`` decides which routes fit (min DWC
    at least its ``min_clearance``); ``xi`` (m) is the SPI's threshold.

    With ``refine`` (an OMPL planner's name, e.g. ``"RRTstar"``) the route is refined by that
    planner inside its corridor for ``refine_time`` s, set up as a plan sets up a leg (the
    corridor's field, the DWC objective, :class:`~garsa_ompl.geometric.PlanningSetup`; the
    termination condition OMPL passes cannot be read for a time, so the budget is set here),
    and the refined path is returned where every leg passes this planner's own motion checks,
    the route otherwise: "GARSA + RRT*" as one planner in a Benchmark. The planner is a leaf:
    it calls the building blocks of a plan, never the whole of :func:`plan`.
    """

    def __init__(self, si: Any, network: RouteNetwork, ship: ShipProfile | None = None,
                 xi: float | None = None, unit: float = 1.0, max_routes: int = 100,
                 refine: str | None = None, refine_time: float = 1.0) -> None:
        super().__init__(si, "GARSA" if refine is None else f"GARSA+{refine}")
        self.refine = refine
        self.refine_time = float(refine_time)
        if not isinstance(si.getStateSpace(), ob.RealVectorStateSpace):
            raise ParameterError("GarsaPlanner returns polylines: use a RealVector(2) space")
        self.network = network
        self.ship = ship or ShipProfile()
        self.xi = float(xi if xi is not None else DEFAULT_XI_M)
        self.unit = float(unit)
        self.max_routes = int(max_routes)
        self._xy = xy_reader(si.getStateSpace())
        self.route: Route | None = None  # the last route answered with
        #: the last answer's cost under the problem's objective (None without one)
        self.best_cost: float | None = None

    def clear(self) -> None:
        self.route = None
        super().clear()

    def solve(self, ptc: Any) -> Any:  # noqa: D401 - OMPL's name
        si = self.getSpaceInformation()
        inputs = self.getPlannerInputStates()
        inputs.restart()  # every solve answers the problem's first start and goal afresh
        start = inputs.nextStart()
        if start is None:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        goal = inputs.nextGoal(ptc)
        if goal is None:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)
        u = self.unit
        (sx, sy), (gx, gy) = self._xy(start), self._xy(goal)
        try:
            self.route = ship_route(self.network, (sx * u, sy * u), (gx * u, gy * u),
                                    self.ship, self.xi, self.max_routes)
        except GarsaError:
            return ob.PlannerStatus(ob.PlannerStatus.INFEASIBLE)
        xy = route_polyline(si, self.route.xy, u)
        if xy is None:
            return ob.PlannerStatus(ob.PlannerStatus.INFEASIBLE)
        if self.refine is not None:
            try:
                refined = self._refined(self.route, (sx * u, sy * u), (gx * u, gy * u))
            except GarsaError:
                refined = None
            if refined is not None and legs_valid(si, refined / u):
                xy = refined / u
        path = og.PathGeometric(si)
        scratch = si.allocState()  # Python owns it (never si.freeState it: a double free)
        for x, y in xy:
            set_xy(scratch, x, y)
            path.append(scratch)  # copies the state
        pdef = self.getProblemDefinition()
        objective = pdef.getOptimizationObjective() if pdef.hasOptimizationObjective() else None
        self.best_cost = None if objective is None else float(path.cost(objective).value())
        pdef.addSolutionPath(path, False, 0.0, self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)


    def _refined(self, route: Route, start: tuple[float, float],
                 goal: tuple[float, float]) -> np.ndarray | None:
        """The route refined by the OMPL planner ``refine`` for ``refine_time`` s in its own
        corridor (local m), with the DWC objective, as a plan sets it up (the corridor's
        field, the clearance the route offers, :class:`PlanningSetup`); None where it finds
        no path."""
        ww, ship, xi = self.network.waterway, self.ship, self.xi
        c_start, c_goal = (float(ww.clearance(*p)) for p in (start, goal))
        offer = offered_clearance(xi, route.min_dwc, c_start, c_goal)
        need = required_clearance(ship, offer)
        res = plan_resolution(offer, min(c_start, c_goal) - need)
        field, _ = plan_field(self.network, route, ship, xi, res, True, False, offer, need,
                              open_res=open_resolution(route.min_dwc,
                                                       min(c_start, c_goal) - need))
        space = state_space(unit=UNIT)
        with ompl_log_level(), PlanningSetup(space, field, need, corridor=True,
                                             unit=UNIT) as setup:
            setup.set_objective("dwc", xi=xi)
            pdef = setup.problem(start, goal)
            planner = getattr(og, check_planner(self.refine))(setup.si)
            planner.setProblemDefinition(pdef)
            planner.setup()
            planner.solve(ob.timedPlannerTerminationCondition(self.refine_time))
            if not pdef.hasExactSolution():
                return None
            path = pdef.getSolutionPath()
            xy = np.array([(path.getState(i)[0], path.getState(i)[1])
                           for i in range(path.getStateCount())]) * UNIT
            del planner, path, pdef
        return xy


#: The run property OMPL's Benchmark and Planner Arena read a run's best cost from.
BEST_COST = "best cost REAL"


class BestCosts:
    """Gives a GarsaPlanner's runs in an ``ompl.tools.Benchmark`` their best cost (the path's
    cost under the problem's objective), the column Planner Arena compares RRT*'s on::

        costs = BestCosts()
        bench.setPostRunEvent(costs)   # records each GARSA run's cost
        bench.benchmark(request)
        costs.apply(bench)             # writes them into the experiment, before saving

    Two steps, because these bindings hand the post-run event a copy of the run's
    properties: what the event writes there never reaches the experiment, while the
    experiment's planner records can be replaced as a whole.
    """

    def __init__(self) -> None:
        #: per planner name, the cost of each of its runs in order (None: no answer)
        self.costs: dict[str, list[float | None]] = {}

    def __call__(self, planner: Any, run: Any) -> None:
        if isinstance(planner, GarsaPlanner):
            self.costs.setdefault(planner.getName(), []).append(planner.best_cost)

    def apply(self, bench: Any) -> int:
        """Write the recorded costs into ``bench``'s experiment; the number of runs given
        one."""
        exp = bench.getRecordedExperimentData()
        planners = exp.planners
        done = 0
        for rec in planners:
            # Benchmark names its planners by their kind and name: "geometric_" + name
            costs = next((c for name, c in self.costs.items()
                          if rec.name in (name, "geometric_" + name)), None)
            if costs is None:
                continue
            runs = rec.runs
            for run, cost in zip(runs, costs, strict=False):
                if cost is not None and BEST_COST not in run:
                    run[BEST_COST] = repr(float(cost))
                    done += 1
            rec.runs = runs
        exp.planners = planners
        return done
