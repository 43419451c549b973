"""Judging paths: one scorer for any path (:mod:`~garsa_ompl.evaluation.evaluate`) and the
non-OMPL baseline, grid A* (:mod:`~garsa_ompl.evaluation.baselines`)."""

from .baselines import Grid, astar, rasterise
from .evaluate import PathMetrics, evaluate_path

__all__ = ["Grid", "PathMetrics", "astar", "evaluate_path", "rasterise"]
