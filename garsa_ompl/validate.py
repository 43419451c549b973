"""Checks of values handed to the library: numbers that are numbers, points, polylines and
types, each failing with the typed error (:mod:`garsa_ompl.errors`) that names the value; the
ranges values may take (:class:`Range`) and how a request's field is declared as a
command-line option (:class:`Option`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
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


@dataclass(frozen=True)
class Range:
    """Allowed values ``lo..hi`` (``lo`` itself excluded where ``above``), in ``unit``."""

    lo: float
    hi: float
    unit: str = ""
    above: bool = False
    integer: bool = False

    def text(self) -> str:
        """The range in words: "from 0 to 600 s", "more than 0 and at most 30 m"."""
        unit = f" {self.unit}" if self.unit else ""
        lo, hi = (f"{int(v):d}" if self.integer else f"{v:g}" for v in (self.lo, self.hi))
        if self.above:
            return f"more than {lo} and at most {hi}{unit}"
        return f"from {lo} to {hi}{unit}"

    def holds(self, value: float) -> bool:
        """Whether ``value`` (a finite number) lies in the range."""
        if not math.isfinite(value):
            return False
        if self.integer and value != int(value):
            return False
        return (value > self.lo if self.above else value >= self.lo) and value <= self.hi


@dataclass(frozen=True)
class Option:
    """How a field of a request (a dataclass) is given on the command line: its ``flag``,
    its ``help`` (``{name}`` placeholders are filled by the front end: the planners, the
    objectives, ...), the argparse ``type`` or ``action`` (``store_true``; ``store_false``
    for a ``--no-...`` flag of a field that defaults to True), its ``choices`` and its
    numeric ``range``. One declaration on the field is the whole of an option: the parser,
    the range check, the refusal's wording and the request's construction read it."""

    flag: str
    help: str
    type: Any = None
    action: str | None = None
    range: Range | None = None
    choices: tuple[str, ...] | None = None

    @property
    def dest(self) -> str:
        """The argparse name: ``--no-corridor`` -> ``no_corridor``."""
        return self.flag.lstrip("-").replace("-", "_")


def option(flag: str, help: str, **kw: Any) -> dict[str, Option]:
    """Field metadata declaring the command-line :class:`Option` of a request's field."""
    return {"option": Option(flag, help, **kw)}
