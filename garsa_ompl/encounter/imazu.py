"""The Imazu problem: 22 standard encounters of one to three ships in open water.

Imazu (1987) set collision-avoidance methods a fixed exam: own ship sails from (-6, 0) NM to
(6, 0) NM heading east at its speed; every target heads for the origin so that, if no one
acts, it arrives there when own ship does. The cases differ by each target's heading relative
to own ship's (clockwise, degrees) and whether it is a slower ship being overtaken (at half
speed). The table is the one of Sawada, Sato and Majima (J. Mar. Sci. Technol. 26:509-524,
2021) as the public TUD_RL environments (MMG_Imazu) encode it: case 1 head-on, 2 crossing
from starboard, 3 overtaking, 4 crossing from port, 5-11 their combinations with two ships,
12-22 with three (cases 5 and 8 coincide there, and so they do here).

:func:`imazu_case` returns the targets of a case in a local frame whose origin is the meeting
point (x east, y north, m); :func:`open_sea` the water they sail in.
"""

from __future__ import annotations

import math

import shapely

from ..errors import ParameterError
from ..validate import is_int
from .targets import KN, Target

NM = 1852.0
#: Own ship's start and goal (m) and speed (m/s).
OWN_START = (-6.0 * NM, 0.0)
OWN_GOAL = (6.0 * NM, 0.0)
OWN_SPEED_KN = 10.0
#: Each case's targets: (heading relative to own ship's, deg clockwise; speed factor).
CASES: dict[int, tuple[tuple[float, float], ...]] = {
    1: ((180, 1),), 2: ((270, 1),), 3: ((0, 0.5),), 4: ((45, 1),),
    5: ((180, 1), (270, 1)), 6: ((350, 1), (315, 1)), 7: ((0, 0.5), (315, 1)),
    8: ((180, 1), (270, 1)), 9: ((330, 1), (270, 1)), 10: ((270, 1), (15, 1)),
    11: ((90, 1), (330, 1)), 12: ((180, 1), (315, 1), (350, 1)),
    13: ((180, 1), (10, 1), (45, 1)), 14: ((350, 1), (315, 1), (270, 1)),
    15: ((0, 0.5), (315, 1), (270, 1)), 16: ((45, 1), (90, 1), (270, 1)),
    17: ((0, 0.5), (10, 1), (315, 1)), 18: ((225, 1), (345, 1), (330, 1)),
    19: ((15, 1), (345, 1), (225, 1)), 20: ((0, 0.5), (345, 1), (270, 1)),
    21: ((345, 1), (15, 1), (270, 1)), 22: ((0, 0.5), (315, 1), (270, 1)),
}


def imazu_case(case: int, speed_kn: float = OWN_SPEED_KN, length: float = 100.0,
               beam: float = 16.0) -> list[Target]:
    """The targets (``length`` x ``beam`` m) of Imazu case ``case`` (1-22) for own ship at
    ``speed_kn`` knots from :data:`OWN_START` heading east (see the module doc)."""
    if not (is_int(case) and case in CASES):
        raise ParameterError(f"Imazu case must be 1-22, got {case!r}")
    own_heading_true = 90.0
    meet = (OWN_GOAL[0] - OWN_START[0]) / 2.0 / (speed_kn * KN)  # s to the origin
    out = []
    for k, (rel, factor) in enumerate(CASES[case]):
        true = (own_heading_true + rel) % 360.0
        course = math.radians(90.0 - true)  # counter-clockwise from +x
        speed = speed_kn * factor * KN
        run = speed * meet
        x, y = -run * math.cos(course), -run * math.sin(course)
        out.append(Target(f"T{k + 1}", (float(x), float(y)), course, speed, length, beam))
    return out


def open_sea(half_width_nm: float = 10.0) -> shapely.Polygon:
    """Open water round the Imazu scene: a square ``2 half_width_nm`` NM on a side (m)."""
    r = half_width_nm * NM
    return shapely.box(-r, -r, r, r)

