"""Charted structures a passage meets, in local metres: overhead structures (bridges, cables,
pipelines, conveyors) and why one stops a ship, locks a ship may pass, and the barriers the
chart rules cut out of the water, each with the reason a user reads."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..errors import article


@dataclass(frozen=True)
class Overhead:
    """A charted overhead structure (local m): its vertical clearance (m above the chart's
    vertical datum for heights; NaN where not charted) as it applies to this passage (an
    opening bridge's closed clearance VERCCL, its open one VERCOP with bridge openings, a
    cable's safe clearance VERCSA where charted, else VERCLR), and whether it stops the ship."""

    geometry: Any
    kind: str
    name: str | None
    clearance: float
    blocks: bool
    opening: bool
    #: an opening bridge's clearance when open (VERCOP, m; NaN where not charted)
    open_clearance: float = math.nan
    #: with bridge openings: an opening bridge that charts no open clearance and does not
    #: swing, fold or draw clear (a lifting bridge without VERCOP): its closed one applies
    charts_no_opening: bool = False
    #: a swing, bascule or draw bridge: open, no span stands over the channel
    clears_when_open: bool = False

    def describe(self, air_draft: float, margin: float) -> str:
        """"'Hylebos Bridge East 11th Street' (bridge): 6.4 m clear, air draft 10 m + 1 m"."""
        label = f"'{self.name}' ({self.kind})" if self.name else f"{article(self.kind)} {self.kind}"
        clear = (f"{self.clearance:g} m clear" if math.isfinite(self.clearance)
                 else "vertical clearance not charted")
        text = f"{label}: {clear}, air draft {air_draft:g} m + {margin:g} m"
        if self.opening and self.charts_no_opening:
            text += " (an opening bridge that charts no open clearance, VERCOP)"
        if self.opening and self.open_clearance > self.clearance:
            text += (f" (it opens to {self.open_clearance:g} m: --bridge-openings)"
                     if self.open_clearance >= air_draft + margin else "")
        elif self.opening and self.clears_when_open and math.isfinite(self.clearance):
            text += " (it opens clear of the channel: --bridge-openings)"
        return text


@dataclass(frozen=True)
class Lock:
    """A lock a ship may pass (``--through-locks``): its basin, or its gates grouped, in local
    metres, with its name where charted."""

    geometry: Any
    name: str | None
    #: "lock basin" or "lock gates"
    kind: str


@dataclass(frozen=True)
class Barrier:
    """Something the chart rules cut out of the water (local m, with its safety buffer):
    ``reason`` says what and why ("within the 3 m --structure-buffer of a pile 'P 4'"),
    ``group`` is the kind it is shown and counted under ("pile")."""

    geometry: Any
    reason: str
    group: str
