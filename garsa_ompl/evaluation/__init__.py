"""Judging paths: one scorer for any path (:mod:`~garsa_ompl.evaluation.evaluate`), whatever
planned it (the baselines are in :mod:`garsa_ompl.baselines`)."""

from .evaluate import PathMetrics, evaluate_path

__all__ = ["PathMetrics", "evaluate_path"]
