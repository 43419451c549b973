"""A validity checker that keeps states inside the corridor of one route.

The corridor is the union of the maximal inscribed discs along the route (radius the route
sample's clearance, capped at a few xi), each shrunk by the ship's half beam: the room the
ship's centre has without leaving the route's own sub-waterways. A planner restricted to it
refines the SPI-best route and cannot jump to another topology (another side of an island, a
narrow shortcut). The discs are :class:`~garsa_ompl.field.CorridorDiscs`; the field built with
them (``WidthField.from_network(net, corridor=discs)``) holds the corridor's signed distance
(exact outside, a lower bound inside, 1-Lipschitz), so membership is an O(1) lookup and motion
checks step by the distance to the corridor's edge as they do for the shore.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ParameterError
from ..field.width_field import WidthField
from .validity import WidthValidityChecker


class CorridorValidityChecker(WidthValidityChecker):
    """:class:`WidthValidityChecker` that also requires the state to be in the field's
    corridor (the field must have been built with one)."""

    def __init__(self, si: Any, field: WidthField, min_clearance: float,
                 unit: float = 1.0, **obstacles: Any) -> None:
        """``obstacles``: as :class:`WidthValidityChecker` takes them (``obstacles``,
        ``obstacle_need``, ``clock``)."""
        if field.corridor_tiles is None:
            raise ParameterError("this field has no corridor: build it with "
                                 "WidthField.from_network(net, corridor=CorridorDiscs...)")
        super().__init__(si, field, min_clearance, unit, **obstacles)
        # valid where both the shore margin and the depth into the corridor are >= 0
        corridor = field.corridor_tiles
        self._set_margin(field.cached(
            ("corridor margin", self.threshold),
            lambda: np.minimum(field.clearance_tiles - self.threshold, corridor)))
