"""Chart rules: which charted water is navigable for one ship (S-57 object classes).

An ENC gives draft-aware navigable water: the depth areas (DEPARE) and dredged areas (DRGARE)
whose minimum depth DRVAL1 is at least ``draft + ukc`` (after the tide), minus land (LNDARE),
minus shoreline constructions, pontoons and hulks (SLCONS, PONTON, HULKES) and every other
fixed object in the water a hull can strike (``FIXED_OBSTACLES``: mooring facilities, piles,
beacons, platforms, pylons, dams, ...) buffered by ``structure_buffer``, minus floating aids
(``FLOATING_OBSTACLES``: buoys, light floats and vessels, mooring buoys) buffered by
``buoy_buffer``, and minus the hazards (OBSTRN, WRECKS, UWTROC) whose sounding VALSOU is
shallower than the need or unknown, buffered by ``hazard_buffer``. Gates (GATCON) and lock
basins (LOKBSN) are closed, unless the ship goes ``through_locks``. Several cells merge into one
waterway; where cells overlap, the cell of the larger intended usage (harbour over approach) is
used within its coverage (M_COVR). Traffic separation scheme lane parts (TSSLPT, with ORIENT)
and separation zones (TSEZNE) become the waterway's traffic rules
(:mod:`garsa_ompl.water.traffic`). Invalid polygons (self-intersecting, bow-ties) are repaired,
their polygonal parts kept. The cells' layers come from :mod:`garsa_ompl.io.s57` as
:class:`CellLayers` (lon/lat); this package knows no file format.

One module a job: :mod:`.catalogue` (the object classes and what they mean), :mod:`.rules`
(what a cell gives and what the ship asks), :mod:`.assembly` (cells and rules -> Waterway),
:mod:`.explain` (refusals and limits in a chart's words).
"""

from .assembly import chart_water
from .catalogue import (
    CATEGORY_OF,
    CLEAR_WHEN_OPEN,
    DEPTH_LAYERS,
    FAIRWAY_LAYERS,
    FIXED_OBSTACLES,
    FLOATING_OBSTACLES,
    HAZARD_LAYERS,
    LAND_LAYERS,
    OPENING_BRIDGES,
    OVERHEAD_LAYERS,
    STRUCTURE_LAYERS,
    TRACK_LAYERS,
    UNDEPTHED_LAYERS,
    gate_kind,
    obstacle_kind,
)
from .explain import ChartExplainer
from .rules import (
    DEFAULT_BUOY_BUFFER_M,
    DEFAULT_HAZARD_BUFFER_M,
    DEFAULT_STRUCTURE_BUFFER_M,
    CellLayers,
    ChartedLock,
    ChartedObstacle,
    ChartedOverhead,
    ChartedTraffic,
    ChartRules,
)

__all__ = [
    "CATEGORY_OF", "CLEAR_WHEN_OPEN", "DEFAULT_BUOY_BUFFER_M", "DEFAULT_HAZARD_BUFFER_M",
    "DEFAULT_STRUCTURE_BUFFER_M", "DEPTH_LAYERS", "FAIRWAY_LAYERS", "FIXED_OBSTACLES",
    "FLOATING_OBSTACLES", "HAZARD_LAYERS", "LAND_LAYERS", "OPENING_BRIDGES", "OVERHEAD_LAYERS",
    "STRUCTURE_LAYERS", "TRACK_LAYERS", "UNDEPTHED_LAYERS", "CellLayers", "ChartExplainer",
    "ChartRules", "ChartedLock", "ChartedObstacle", "ChartedOverhead", "ChartedTraffic",
    "chart_water", "gate_kind", "obstacle_kind",
]
