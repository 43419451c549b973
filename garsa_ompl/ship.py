"""ShipProfile: the ship's size and limits, its clearance needs and a PIANC-derived xi."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import ParameterError

#: PIANC WG 121 (2014) concept design, basic manoeuvring lane W_BM as a multiple of the beam B.
PIANC_MANOEUVRING = {"good": 1.3, "moderate": 1.5, "poor": 1.8}


@dataclass(frozen=True)
class ShipProfile:
    """A ship: sizes in metres, speeds in m/s, turn rate in rad/s, accelerations m/s^2,
    jerk m/s^3. Defaults describe a small harbour vessel."""

    beam: float = 12.0
    length: float = 80.0
    draft: float = 5.0
    v_max: float = 4.0
    r_max: float = math.radians(3.0)
    a_max: float = 0.1
    j_max: float = 0.02
    a_lat_max: float | None = 0.2
    margin: float = 5.0
    manoeuvrability: str = "moderate"

    def __post_init__(self) -> None:
        for name in ("beam", "length", "draft", "v_max", "r_max", "a_max", "j_max"):
            val = getattr(self, name)
            if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0):
                raise ParameterError(f"ship {name} must be a positive number, got {val!r}")
        if not (math.isfinite(self.margin) and self.margin >= 0):
            raise ParameterError(f"ship margin must be >= 0 m, got {self.margin!r}")
        if self.a_lat_max is not None and not (self.a_lat_max > 0):
            raise ParameterError(f"ship a_lat_max must be positive, got {self.a_lat_max!r}")
        if self.manoeuvrability not in PIANC_MANOEUVRING:
            raise ParameterError(f"manoeuvrability must be one of {sorted(PIANC_MANOEUVRING)}")

    @property
    def min_clearance(self) -> float:
        """Distance (m) the ship's centre line keeps from the shore: half beam plus margin."""
        return 0.5 * self.beam + self.margin

    def pianc_xi(self, additional: float = 0.4, bank: float = 0.5) -> float:
        """A DWC threshold xi (m) from the PIANC one-way channel width, halved (DWC is a radius).

        ``W = (W_BM + additional + 2 bank) B`` with W_BM = 1.3 / 1.5 / 1.8 for good /
        moderate / poor manoeuvrability; ``additional`` (default 0.4 B) sums PIANC's
        allowances for a moderate speed, mild cross wind and current, good aids to navigation
        and a smooth bottom; ``bank`` (default 0.5 B per side) is the clearance to sloping
        channel edges at moderate speed.
        """
        width = (PIANC_MANOEUVRING[self.manoeuvrability] + additional + 2 * bank) * self.beam
        return 0.5 * width
