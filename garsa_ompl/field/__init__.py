"""The width field: O(1) clearance and DWC on tiled grids round a route's corridor
(:mod:`~garsa_ompl.field.width_field`), the compiled loops along motions over its tables
(:mod:`~garsa_ompl.field.kernels`, built ahead of time by :mod:`~garsa_ompl.field.aot`), and the
clearance a starboard-keeping ship sees (:mod:`~garsa_ompl.field.lane`). No OMPL here."""

from .corridor import CorridorDiscs
from .width_field import WidthField

__all__ = ["CorridorDiscs", "WidthField"]
