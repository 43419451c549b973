"""The baselines GARSA is judged against, where a reader looks for them: grid A* on the eroded
water (:mod:`~garsa_ompl.baselines.grid_astar`), plain OMPL RRT* in a window round the passage
(:mod:`~garsa_ompl.baselines.plain_rrt`) and the paper's Dynamic Window Approach
(:mod:`~garsa_ompl.baselines.dwa`). Each is scored by the one evaluator,
:func:`garsa_ompl.evaluation.evaluate_path`."""

from .dwa import DwaResult, dwa_follow
from .grid_astar import Grid, GridPath, Window, astar, bounded_astar, rasterise
from .plain_rrt import PLAIN_FIELD_NODES, plain_baseline, plain_resolution

__all__ = ["DwaResult", "Grid", "GridPath", "PLAIN_FIELD_NODES", "Window", "astar",
           "bounded_astar", "dwa_follow", "plain_baseline", "plain_resolution", "rasterise"]
