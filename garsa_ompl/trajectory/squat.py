"""Squat: how far a moving ship sinks (and trims), and the speed that still leaves its UKC.

Barrass's simplified formulas (C. B. Barrass, *Ship Squat and Interaction*, 2004): the maximum
squat, at bow or stern, is

``S_max = C_B * V_k**2 / 100`` m in open water, ``S_max = C_B * V_k**2 / 50`` m in a confined
channel,

with ``C_B`` the block coefficient and ``V_k`` the speed through the water in knots. The
channel counts as confined where the blockage factor ``S = (B T) / (w h)`` (the ship's
midship section over the channel's cross-section; here ``w`` is twice the DWC, the width of
the cross-section's largest inscribed circle, and ``h`` the charted depth plus tide) is 0.1
or more. Valid, as Barrass states, for ``C_B`` 0.5-0.85, ``h / T`` 1.1-1.4 in confined water
(larger ratios give less squat, so the formula is conservative there) and speeds up to about
15 kn. The squat speed limit is the speed at which ``T + S_max + UKC`` reaches the depth.
"""

from __future__ import annotations

import numpy as np

#: Metres per second in one knot.
KNOT_MS = 1852.0 / 3600.0
#: Blockage factor from which the channel counts as confined.
CONFINED_BLOCKAGE = 0.1
OPEN_WATER_K = 100.0
CONFINED_K = 50.0


def blockage(beam: float, draft: float, width: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """Blockage factor ``B T / (w h)`` (beam, draft, cross-section width and depth in m)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return (beam * draft) / (np.maximum(width, 1e-9) * np.maximum(depth, 1e-9))


def max_squat(speed: np.ndarray, block_coefficient: float, block: np.ndarray) -> np.ndarray:
    """Barrass's maximum squat (m) at ``speed`` (m/s) for blockage factors ``block``."""
    k = np.where(np.asarray(block) >= CONFINED_BLOCKAGE, CONFINED_K, OPEN_WATER_K)
    vk = np.asarray(speed, float) / KNOT_MS
    return block_coefficient * vk * vk / k


def squat_speed_limit(depth: np.ndarray, width: np.ndarray, beam: float, draft: float,
                      ukc: float, block_coefficient: float) -> np.ndarray:
    """The speed (m/s) at which draft + squat + UKC reaches ``depth`` (m; NaN: not charted,
    no limit) in a cross-section ``width`` (m) wide; 0 where even at rest it does not."""
    depth = np.asarray(depth, float)
    block = blockage(beam, draft, np.asarray(width, float), depth)
    k = np.where(block >= CONFINED_BLOCKAGE, CONFINED_K, OPEN_WATER_K)
    spare = depth - draft - ukc
    with np.errstate(invalid="ignore"):
        vk = np.sqrt(np.maximum(spare, 0.0) * k / block_coefficient)
    return np.where(np.isfinite(depth), vk * KNOT_MS, np.inf)
