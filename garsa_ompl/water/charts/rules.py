"""What a chart gives the rules and what the ship asks of them: the charted features of one cell
(:class:`CellLayers`, lon/lat, from :mod:`garsa_ompl.io.s57`: no file format here) and the
ship's side (:class:`ChartRules`: draft, UKC, tide, air draft, the safety buffers, locks)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...errors import ParameterError
from ...ship import DEFAULT_AIR_MARGIN_M, DEFAULT_UKC_M

DEFAULT_HAZARD_BUFFER_M = 20.0


DEFAULT_STRUCTURE_BUFFER_M = 3.0


#: Safety radius (m) round a floating aid: a buoy swings round its sinker with the tide.
DEFAULT_BUOY_BUFFER_M = 5.0


@dataclass(frozen=True)
class ChartedOverhead:
    """An overhead structure as charted (lon/lat): its object class, name and vertical
    clearances (m; NaN where not charted), and whether it is an opening bridge."""

    geometry: Any
    layer: str
    name: str | None
    verclr: float
    verccl: float
    vercop: float
    vercsa: float
    opening: bool
    #: a swing, bascule or draw bridge (CATBRG 3, 5, 7): open, no span stands over the
    #: channel, so it needs no open clearance charted (a lifting bridge does)
    clears_when_open: bool = False

    def clearance(self, bridge_openings: bool) -> float:
        """The vertical clearance (m) that applies to a passage (see :class:`Overhead`):
        with bridge openings an opening bridge's VERCOP, or none at all (infinite) for one
        that swings, folds or draws clear; else its closed clearance."""
        if self.opening:
            if bridge_openings and math.isfinite(self.vercop):
                return float(self.vercop)
            if bridge_openings and self.clears_when_open:
                return math.inf
            return float(self.verccl if math.isfinite(self.verccl) else self.verclr)
        if math.isfinite(self.vercsa):
            return float(self.vercsa)
        return float(self.verclr)


@dataclass(frozen=True)
class ChartedTraffic:
    """A traffic separation scheme part as charted (lon/lat): a lane with its ORIENT (deg
    true) or a separation zone, and its name."""

    geometry: Any
    kind: str
    orient: float | None
    name: str | None


@dataclass(frozen=True)
class ChartedObstacle:
    """An object a hull can strike, or a gate, as charted (lon/lat; a point, line or area):
    its object class, what it is called, whether it floats, and its name."""

    geometry: Any
    layer: str
    label: str
    floating: bool
    name: str | None


@dataclass(frozen=True)
class ChartedLock:
    """A lock basin as charted (lon/lat) with its name, length and width (HORLEN/HORWID or
    Inland ENC's horcll/horclw, m) and depth (DRVAL1, m), NaN where not charted."""

    geometry: Any
    name: str | None
    length: float
    width: float
    depth: float


@dataclass(frozen=True)
class CellLayers:
    """What the rules read of one chart cell (lon/lat): depth areas with DRVAL1, land areas,
    structures and land lines/points, hazards with VALSOU, the coverage (M_COVR CATCOV 1),
    fairways and tracks, overhead structures, traffic areas, obstacles, gates, lock basins,
    waterway axes (Inland ENC ``wtwaxs``) and canal and river areas. ``band`` is the intended
    usage (DSID_INTU): where cells overlap, the higher band wins."""

    name: str
    band: int
    depth_areas: np.ndarray
    depth_min: np.ndarray
    land: list[Any] = field(default_factory=list)
    structures: list[Any] = field(default_factory=list)
    hazards: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=object))
    hazard_depth: np.ndarray = field(default_factory=lambda: np.empty(0))
    coverage: list[Any] = field(default_factory=list)
    fairways: list[Any] = field(default_factory=list)
    overheads: list[ChartedOverhead] = field(default_factory=list)
    traffic: list[ChartedTraffic] = field(default_factory=list)
    obstacles: list[ChartedObstacle] = field(default_factory=list)
    gates: list[ChartedObstacle] = field(default_factory=list)
    locks: list[ChartedLock] = field(default_factory=list)
    axes: list[Any] = field(default_factory=list)
    undepthed: list[Any] = field(default_factory=list)
    #: the hazards' object classes (OBSTRN, WRECKS, UWTROC), one per hazard
    hazard_layer: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=object))


@dataclass(frozen=True)
class ChartRules:
    """What makes charted water navigable for one ship, validated on construction: its
    ``draft`` and under-keel clearance ``ukc`` (m), the safety radii round hazards, round fixed
    structures and land lines, and round floating aids (m), its ``air_draft`` (m above the
    waterline; None: overhead structures are not checked) with ``air_margin`` (m), whether
    opening bridges open (``bridge_openings``), the height of tide at passage (``tide``, m,
    added to every charted depth), whether the ship passes locks (``through_locks``; its
    ``beam`` and ``length``, m, are checked against a lock's charted width and length), and
    the depth (m) taken for canals and rivers charted without depth areas (``assume_depth``;
    None: they are not navigable)."""

    draft: float
    ukc: float = DEFAULT_UKC_M
    hazard_buffer: float = DEFAULT_HAZARD_BUFFER_M
    structure_buffer: float = DEFAULT_STRUCTURE_BUFFER_M
    air_draft: float | None = None
    air_margin: float = DEFAULT_AIR_MARGIN_M
    bridge_openings: bool = False
    tide: float = 0.0
    buoy_buffer: float = DEFAULT_BUOY_BUFFER_M
    through_locks: bool = False
    beam: float | None = None
    length: float | None = None
    assume_depth: float | None = None

    def __post_init__(self) -> None:
        for name, val, positive in (("draft", self.draft, True), ("ukc", self.ukc, False),
                                    ("hazard_buffer", self.hazard_buffer, False),
                                    ("structure_buffer", self.structure_buffer, False),
                                    ("buoy_buffer", self.buoy_buffer, False)):
            if not math.isfinite(val) or val < 0 or (positive and val == 0):
                raise ParameterError(f"{name} must be {'> 0' if positive else '>= 0'} m, "
                                     f"got {val}")
        air = self.air_draft
        if air is not None and not (math.isfinite(air) and air > 0):
            raise ParameterError(f"air draft must be > 0 m, got {air}")
        if not (math.isfinite(self.air_margin) and self.air_margin >= 0):
            raise ParameterError(f"air margin must be >= 0 m, got {self.air_margin}")
        if not math.isfinite(self.tide):
            raise ParameterError(f"tide must be a finite height in m, got {self.tide}")
        for name, given in (("beam", self.beam), ("length", self.length),
                            ("assume_depth", self.assume_depth)):
            if given is not None and not (math.isfinite(given) and given > 0):
                raise ParameterError(f"{name} must be > 0 m, got {given}")

    @property
    def need(self) -> float:
        """The charted depth (m) the ship needs: draft + UKC less the tide."""
        return self.draft + self.ukc - self.tide


#: Gaps (m) between a freed barrier and the water that only rounding made.
JOIN_TOLERANCE_M = 0.01
