"""The Safety Performance Index of a route (the paper's eq. 9)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError
from ..ship import DEFAULT_XI_M, check_xi


def narrowness_penalty(width: np.ndarray, xi: float = DEFAULT_XI_M) -> np.ndarray:
    """Per-sample penalty ``-log10(W / xi)`` where ``W < xi``, else 0 (W and xi in m).

    A sample with W = 0 (touching the shore) has an infinite penalty.
    """
    check_xi(xi)
    w = np.asarray(width, dtype=float)
    with np.errstate(divide="ignore"):
        pen = -np.log10(np.maximum(w, 0.0) / xi)
    return np.where(w < xi, pen, 0.0)


def spi(width: np.ndarray, xi: float = DEFAULT_XI_M) -> float:
    """The Safety Performance Index of a route (eq. 9).

    Parameters
    ----------
    width : array of float
        DWC samples W_i (m) at equal arc-length steps along the route.
    xi : float
        The DWC threshold (m).

    Returns
    -------
    float
        ``mean(W) / sum(-log10(W_i / xi) for W_i < xi)``; ``inf`` when no sample is narrower
        than ``xi``, 0 when the route touches the shore.
    """
    try:
        w = np.asarray(width, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError("width must be an array of DWC samples in metres") from None
    if w.size == 0:
        raise ParameterError("SPI of an empty width profile")
    pen = float(narrowness_penalty(w, xi).sum())
    if pen == 0.0:
        return math.inf
    return float(w.mean()) / pen


def spi_text(value: float) -> str:
    """An SPI for tables and pictures: two decimals, or ``inf`` (no section narrower than xi)."""
    return "inf" if math.isinf(value) else f"{value:.2f}"


def spi_json(value: float) -> float | str:
    """An SPI for JSON (which has no infinity): the number to 6 decimals, or ``"inf"``."""
    return "inf" if math.isinf(value) else round(float(value), 6)
