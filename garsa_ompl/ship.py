"""The ship and the safety policy: :class:`ShipProfile` (size, limits, clearance and depth
needs, a PIANC-derived xi), the SPI's threshold xi, and what clearance a plan keeps.

The one description of the ship: chart loading reads its draft and under-keel clearance, the
planner its minimum clearance, the trajectory its speed, turn-rate, acceleration and jerk
limits, the RTZ export its beam, and ``--xi pianc`` its PIANC channel width. The policy (the
paper's xi, the share of the offered clearance a path keeps, :func:`offered_clearance` and
:func:`required_clearance`) lives here too, so that every stage that applies it imports it from
one place.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import ParameterError
from .validate import Range, is_number

#: The paper's DWC threshold xi (m): cross-sections narrower than this are penalised.
DEFAULT_XI_M = 70.0
#: Fraction of the clearance the route offers that every state of a planned path keeps.
KEEP_FRACTION = 0.8

#: Under-keel clearance (m) kept below the keel by default over the charted depth.
DEFAULT_UKC_M = 1.0
#: Clearance (m) kept below overhead structures beyond the air draft, by default.
DEFAULT_AIR_MARGIN_M = 1.0

#: The ranges a ship's sizes and needs can have (m; v_max m/s), the same for the command line
#: and for every file that describes ships (fleet files): values outside are refused.
SHIP_RANGES: dict[str, Range] = {
    "draft": Range(0.0, 30.0, "m", above=True),
    "ukc": Range(0.0, 10.0, "m"),
    "air_draft": Range(0.0, 100.0, "m", above=True),
    "air_margin": Range(0.0, 20.0, "m"),
    "beam": Range(0.0, 100.0, "m", above=True),
    "margin": Range(0.0, 500.0, "m"),
    "length": Range(0.0, 500.0, "m", above=True),
    "block_coefficient": Range(0.3, 1.0),
    "v_max": Range(0.0, 25.7, "m/s", above=True),
}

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


@dataclass(frozen=True)
class ShipClass:
    """One class of a fleet: its name and its ship (metres, m/s)."""

    name: str
    ship: ShipProfile


def check_xi(xi: float) -> None:
    """A ParameterError unless ``xi`` is a positive, finite number of metres."""
    if not (is_number(xi) and xi > 0 and math.isfinite(xi)):
        raise ParameterError(f"xi must be a positive number of metres, got {xi}")


def offered_clearance(xi: float, route_min_dwc: float, *end_clearances: float) -> float:
    """What a route offers a ship (m): its narrowest DWC, capped at ``xi`` (past it the
    paper counts no section narrow) and at the clearance of the passage's ends."""
    return float(min(xi, route_min_dwc, *end_clearances))


def required_clearance(ship: ShipProfile, offered: float, keep: float = KEEP_FRACTION,
                       in_corridor: bool = True) -> float:
    """The clearance (m) every state of a plan keeps: the ship's own need (half beam +
    margin), and in a route's corridor ``keep`` of what the route ``offered`` too, so the
    path keeps the clearance its route offers (outside a corridor, the plain baselines, the
    ship's need alone)."""
    return float(max(ship.min_clearance, keep * offered if in_corridor else 0.0))
