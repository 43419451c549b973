"""The COLREG situation between own ship and another, and who keeps out of whose way.

COLREG 1972, Part B, Section II (vessels in sight of one another), between two power-driven
vessels; the sector limits are the Rules' own where they give them and the common reading
where they do not:

* **Overtaking** (Rule 13): a vessel coming up with another "from a direction more than 22.5
  degrees abaft her beam", i.e. seen from the other at a relative bearing between 112.5 and
  247.5 degrees, is overtaking it and keeps out of its way until past and clear.
  ``overtaking`` when own ship is that vessel, ``overtaken`` when the other is.
* **Head-on** (Rule 14): "reciprocal or nearly reciprocal courses"; each ship sees the other
  within 6 degrees of dead ahead, the tolerance most collision-avoidance
  studies take for "nearly" (e.g. Tam and Bucknall, Ocean Eng. 2010; Woerner et al., J.
  Field Robotics 2019). Both alter course to starboard and pass port to port. A vessel "in
  any doubt as to whether such a situation exists shall assume that it does" (Rule 14(c)):
  each seeing the other within ``HEAD_ON_DOUBT_DEG`` (15 degrees) of her bow, the courses
  then within 30 degrees of reciprocal, is taken as head-on too (a ship fine on own port bow
  on a nearly reciprocal course is not a crossing own ship may stand on for).
* **Crossing** (Rules 15-17): otherwise; the vessel that has the other on her own starboard
  side (relative bearing 0-112.5 degrees) keeps out of the way (``crossing-give-way``, Rules
  15 and 16: early and substantial action, not crossing ahead); the other keeps course and
  speed (``crossing-stand-on``, Rule 17), and if she must act, does not turn to port for a
  vessel on her own port side (Rule 17(c)).

In a narrow channel (Rule 9) ships follow the channel, not a straight course: two ships
meeting in it on courses more than ``CHANNEL_MEETING_DEG`` (150 degrees) apart are taken as
meeting head-on (each keeps to her starboard side and they pass port to port), and one coming
up within ``CHANNEL_FOLLOWING_DEG`` (30 degrees) of the other's course as overtaking
(:func:`channel_situation`); the channel's bends would otherwise make a meeting look like a
crossing from one minute to the next.

A situation is judged where a risk of collision first appears (Rule 7: the CPA below the safe
distance within the horizon) and holds until the ships are past and clear (Rule 13(d)).
"""

from __future__ import annotations

import math

import numpy as np

from .cpa import relative_bearing

#: Rule 14(c), in doubt: each within this of the other's bow (deg) is head-on as well.
HEAD_ON_DOUBT_DEG = 15.0
#: More than 22.5 deg abaft the beam (Rule 13): relative bearings 112.5-247.5 deg.
ABAFT_DEG = 112.5

#: In a channel: courses this far apart (deg) meet head-on; this close, one follows the other.
CHANNEL_MEETING_DEG = 150.0
CHANNEL_FOLLOWING_DEG = 30.0

SITUATIONS = ("head-on", "crossing-give-way", "crossing-stand-on", "overtaking", "overtaken",
              "none")
#: The Rule each situation falls under.
RULE_OF = {"head-on": "Rule 14", "crossing-give-way": "Rules 15, 16",
           "crossing-stand-on": "Rule 17", "overtaking": "Rule 13", "overtaken": "Rules 13, 17",
           "none": ""}
#: Whether own ship keeps out of the way in each situation (head-on: both alter).
GIVES_WAY = {"head-on": True, "crossing-give-way": True, "crossing-stand-on": False,
             "overtaking": True, "overtaken": False, "none": False}


def situation(own_xy: np.ndarray, own_heading: float, other_xy: np.ndarray,
              other_heading: float) -> str:
    """The COLREG situation of own ship (at ``own_xy``, heading ``own_heading``, rad) with
    the other (``other_xy``, ``other_heading``); see the module doc. Risk is judged by the
    caller; this only says which Rule applies if there is one."""
    seen = float(relative_bearing(own_xy, own_heading, other_xy)[0])      # other, from own
    seen_by = float(relative_bearing(other_xy, other_heading, own_xy)[0])  # own, from other
    if ABAFT_DEG < seen_by < 360.0 - ABAFT_DEG:
        return "overtaking"
    if ABAFT_DEG < seen < 360.0 - ABAFT_DEG:
        return "overtaken"
    if min(seen, 360.0 - seen) <= HEAD_ON_DOUBT_DEG and \
            min(seen_by, 360.0 - seen_by) <= HEAD_ON_DOUBT_DEG:
        return "head-on"
    if seen < ABAFT_DEG:
        return "crossing-give-way"
    return "crossing-stand-on"


def channel_situation(open_situation: str, own_course: float, other_heading: float,
                      own_xy: np.ndarray | None = None, other_xy: np.ndarray | None = None
                      ) -> str:
    """The situation in a narrow channel (see the module doc), from the open-water one, the
    two courses (rad) and, for one ship following the other, the two positions (m): the one
    astern is the one overtaking."""
    apart = abs(math.degrees(math.remainder(own_course - other_heading, 2.0 * math.pi)))
    if apart >= CHANNEL_MEETING_DEG:
        return "head-on"
    if apart <= CHANNEL_FOLLOWING_DEG and open_situation in ("crossing-give-way",
                                                             "crossing-stand-on", "head-on"):
        if own_xy is None or other_xy is None:
            return "overtaking"
        d = np.asarray(other_xy, float) - np.asarray(own_xy, float)
        ahead = d[0] * math.cos(own_course) + d[1] * math.sin(own_course) >= 0.0
        return "overtaking" if ahead else "overtaken"
    return open_situation
