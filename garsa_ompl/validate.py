"""Checks of values handed to the library: numbers that are numbers, points, polylines and
types, each failing with the typed error (:mod:`garsa_ompl.errors`) that names the value."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .errors import ParameterError, PointError


def is_int(value: Any) -> bool:
    """An integer (Python or numpy), not a bool."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def is_number(value: Any) -> bool:
    """A real number (Python or numpy), not a bool."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_))


def point(value: Any, name: str) -> tuple[float, float]:
    """``value`` as an (x, y) pair of finite numbers, or a :class:`PointError` naming it."""
    try:
        x, y = value
    except (TypeError, ValueError):
        raise PointError(f"{name} must be an (x, y) pair of numbers, got {value!r}") from None
    if not (is_number(x) and is_number(y) and math.isfinite(x) and math.isfinite(y)):
        raise PointError(f"{name} must be an (x, y) pair of finite numbers, got {value!r}")
    return float(x), float(y)


def polyline(value: Any, name: str, min_points: int = 2) -> np.ndarray:
    """``value`` as an (n, 2) float array of finite points (n >= ``min_points``), or a
    :class:`ParameterError` naming it."""
    try:
        xy = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be an (n, 2) array of x, y in metres") from None
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < min_points:
        raise ParameterError(f"{name} must be an (n, 2) array of at least {min_points} points "
                             f"(x, y in metres), got shape {xy.shape}")
    if not np.isfinite(xy).all():
        raise ParameterError(f"{name} has coordinates that are not finite")
    return xy


def of_type(value: Any, cls: type, name: str) -> Any:
    """``value`` if it is a ``cls``, else a :class:`ParameterError` naming it."""
    if not isinstance(value, cls):
        raise ParameterError(f"{name} must be a {cls.__name__}, got {type(value).__name__}")
    return value
