"""ShipProfile: the ship's size and limits, its clearance and depth needs, a PIANC-derived xi.

The one description of the ship: chart loading reads its draft and under-keel clearance, the
planner its minimum clearance, the trajectory its speed, turn-rate, acceleration and jerk
limits, the RTZ export its beam, and ``--xi pianc`` its PIANC channel width.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import ParameterError, is_number

#: Under-keel clearance (m) kept below the keel by default over the charted depth.
DEFAULT_UKC_M = 1.0
#: Clearance (m) kept below overhead structures beyond the air draft, by default.
DEFAULT_AIR_MARGIN_M = 1.0

#: PIANC WG 121 (2014) concept design, basic manoeuvring lane W_BM as a multiple of the beam B.
PIANC_MANOEUVRING = {"good": 1.3, "moderate": 1.5, "poor": 1.8}


@dataclass(frozen=True)
class ShipProfile:
    """A ship: sizes in metres, speeds in m/s, turn rate in rad/s, accelerations m/s^2,
    jerk m/s^3. Defaults describe a small harbour vessel.

    ``draft`` (m, None: not given) and ``ukc`` (under-keel clearance, m) decide which charted
    water is deep enough (``io.read_map(ship=...)``); ``margin`` (m) is the clearance the
    ship keeps beyond half its beam.
    """

    beam: float = 12.0
    length: float = 80.0
    draft: float | None = None
    ukc: float = DEFAULT_UKC_M
    #: height (m) of the ship's highest point above the waterline; None: not given
    air_draft: float | None = None
    #: clearance (m) kept below overhead structures beyond the air draft
    air_margin: float = DEFAULT_AIR_MARGIN_M
    #: block coefficient C_B (underwater volume / (L B T)), for squat (trajectory.squat)
    block_coefficient: float = 0.75
    v_max: float = 4.0
    r_max: float = math.radians(3.0)
    a_max: float = 0.1
    j_max: float = 0.02
    a_lat_max: float | None = 0.2
    margin: float = 5.0
    manoeuvrability: str = "moderate"

    def __post_init__(self) -> None:
        for name in ("beam", "length", "draft", "air_draft", "v_max", "r_max", "a_max",
                     "j_max"):
            val = getattr(self, name)
            if val is None and name in ("draft", "air_draft"):
                continue
            if not (is_number(val) and math.isfinite(val) and val > 0):
                raise ParameterError(f"ship {name} must be a positive number, got {val!r}")
        for name in ("margin", "ukc", "air_margin"):
            val = getattr(self, name)
            if not (is_number(val) and math.isfinite(val) and val >= 0):
                raise ParameterError(f"ship {name} must be >= 0 m, got {val!r}")
        if self.a_lat_max is not None and not (self.a_lat_max > 0):
            raise ParameterError(f"ship a_lat_max must be positive, got {self.a_lat_max!r}")
        if not (is_number(self.block_coefficient) and 0.3 <= self.block_coefficient <= 1.0):
            raise ParameterError("ship block_coefficient must be in [0.3, 1], got "
                                 f"{self.block_coefficient!r}")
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
