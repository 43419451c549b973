"""Typed exceptions: every user-facing failure is one of these, with a one-line message."""

from __future__ import annotations


class GarsaError(Exception):
    """Base class of every error garsa_ompl raises on bad input."""


class MapError(GarsaError):
    """The map file is missing, unreadable, or holds no usable water polygon."""


class GeometryError(GarsaError):
    """The water geometry is invalid (self-intersecting, empty, zero area)."""


class ParameterError(GarsaError, ValueError):
    """A numeric parameter is out of its meaningful range (xi <= 0, ds <= 0, ...)."""


class PointError(GarsaError):
    """A start or goal point is on land, off the map, or otherwise unusable."""


class NoRouteError(GarsaError):
    """Start and goal lie in waters that are not connected."""


class ResourceError(GarsaError):
    """The request would need more memory or time than the documented limits allow."""
