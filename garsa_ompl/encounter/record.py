"""What the encounter loop is told (:class:`EncounterSettings`) and what it keeps of a run
(:class:`Record`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np

from ..errors import ParameterError
from ..validate import is_number

if TYPE_CHECKING:
    from .manoeuvre import Other

#: Seconds between the predicted tracks a record keeps (for the page).
PREDICTION_EVERY_S = 10.0


@dataclass(frozen=True)
class EncounterSettings:
    """What the loop keeps and how it looks ahead: the hull-to-hull ``safe_distance`` (m) in
    open water, the prediction ``horizon`` (s), the step ``dt`` (s), the time cap (s) and
    own ship's speed at the start (m/s: 0 departs from rest, a ship underway at its
    cruising speed for the Imazu cases); ``seen_ways``: ships are also predicted along the
    ways ships were seen to sail, from the AIS log's fixes before each moment (the history
    an encounter is given; :mod:`~garsa_ompl.encounter.seen`)."""

    safe_distance: float = 500.0
    horizon: float = 600.0
    dt: float = 1.0
    max_time: float | None = None
    start_speed: float = 0.0
    seen_ways: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.seen_ways, bool):
            raise ParameterError(f"seen_ways must be True or False, got {self.seen_ways!r}",
                                 field="seen_ways", subject="seen_ways")
        for name, lo, hi in (("safe_distance", 0.0, 20_000.0), ("horizon", 10.0, 7200.0),
                             ("dt", 0.1, 60.0)):
            v = getattr(self, name)
            if not (is_number(v) and lo < float(v) <= hi):
                raise ParameterError(f"{name} must be a number in ({lo:g}, {hi:g}], got {v!r}",
                                     field=name, subject=name)
        if not (is_number(self.start_speed) and 0.0 <= float(self.start_speed) <= 30.0):
            raise ParameterError(f"start_speed must be 0-30 m/s, got {self.start_speed!r}",
                                 field="start_speed", subject="start_speed")
        if self.max_time is not None and not (is_number(self.max_time)
                                              and 0.0 < float(self.max_time) <= 7 * 86400.0):
            raise ParameterError(f"max_time must be a positive number of seconds up to a "
                                 f"week, got {self.max_time!r}", field="max_time",
                                 subject="max_time")


@dataclass
class Record:
    """What the loop saw, every ``dt``: own ship (t, x, y, heading, speed, planned heading)
    and every target's state (NaN where not on the scene), its decisions and timings."""

    t: list[float] = field(default_factory=list)
    own: list[tuple[float, float, float, float]] = field(default_factory=list)
    planned_heading: list[float] = field(default_factory=list)
    targets: list[list[tuple[float, float, float, float]]] = field(default_factory=list)
    situations: dict[int, tuple[str, float]] = field(default_factory=dict)
    #: targets not under way when their situation was last judged, or seen stopped since:
    #: under way again, they are judged again
    stopped: set[int] = field(default_factory=set)
    #: targets whose encounter is past and clear: their heading then
    cleared: dict[int, float] = field(default_factory=dict)
    #: when each target's encounter ended (s)
    ended: dict[int, float] = field(default_factory=dict)
    #: whether each target was met in a channel (where ships pass by their margins)
    channel: dict[int, bool] = field(default_factory=dict)
    #: every ``PREDICTION_EVERY_S``, each target's predicted track (t, xy (m, 2), m)
    predictions: dict[str, list[tuple[float, np.ndarray]]] = field(default_factory=dict)
    decisions: list[tuple[float, float, float, str]] = field(default_factory=list)
    cycle_ms: list[float] = field(default_factory=list)
    replans: int = 0
    status: str = "time cap"


class Follower(Protocol):
    """What moves own ship in the loop (GARSA's ruckig follower, DWA, VO): its pose
    (x, y m; heading rad; speed m/s), whether it is at its goal, and one step of ``dt`` s
    among the other ships as predicted."""

    def pose(self) -> tuple[float, float, float, float]:
        """(x m, y m, heading rad, speed m/s) now."""
        ...

    def arrived(self) -> bool:
        """Whether own ship is at its goal."""
        ...

    def step(self, t: float, dt: float, others: list[Other], rec: Record) -> None: ...
