"""Typed exceptions: every failure the library reports is one of these, with a one-line
message. The command line prints it and exits with status 2 (bad input or a request that
cannot be met)."""

from __future__ import annotations

from typing import Any

import numpy as np


class GarsaError(Exception):
    """Base class of every error garsa_ompl raises on bad input."""


class MapError(GarsaError):
    """The map file is missing, unreadable, or holds no usable water polygon."""


class GeometryError(GarsaError):
    """The water geometry is invalid (self-intersecting, empty, zero area)."""


class NoWaterError(GeometryError):
    """A chart leaves no water for this ship: none is deep enough for its draft and UKC, or
    what is lies within the safety buffers (a fleet study makes this a row per pair)."""


class ParameterError(GarsaError, ValueError):
    """A parameter is out of its meaningful range (xi <= 0, ds <= 0, ...). ``field`` names
    the parameter where one is at fault (a :class:`~garsa_ompl.geometric.PlanRequest` field,
    say), so that a front end can name its own option for it; ``subject`` is how the message
    begins to name it."""

    def __init__(self, message: str, *, field: str | None = None,
                 subject: str | None = None) -> None:
        super().__init__(message)
        self.field = field
        self.subject = subject if subject is not None else field


class PointError(GarsaError):
    """A start or goal point is on land, off the map, or otherwise unusable."""


class NoRouteError(GarsaError):
    """Start and goal lie in waters that are not connected."""


class ResourceError(GarsaError):
    """The request would need more memory or time than the documented limits allow."""


class OutputError(GarsaError):
    """An output cannot be written where it was asked for (no such folder, not writable,
    not a regular file)."""


class PlanningError(GarsaError):
    """No valid path was found within the budget, or the planner is unusable."""


class TrajectoryError(GarsaError):
    """The path could not be time-parameterised (the profile generator refused it)."""


class MarchStallError(GarsaError):
    """The virtual ship (the paper's Algorithm 1) made no progress within its step budget."""


def shown(value: Any, limit: int = 60) -> str:
    """A value as a refusal quotes it: floats to 6 significant digits, long text cut."""
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.6g}"
    text = str(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def article(word: str) -> str:
    """"a" or "an" before ``word`` in a message ("an overhead cable", "a bridge")."""
    return "an" if word[:1].lower() in "aeiou" and word[:1] else "a"
