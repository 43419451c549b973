"""The navigable water: the :class:`Waterway` model in a local metric CRS (polygons, boundary
features, clearance), the chart rules that make water navigable for one ship (depth against
draft, hazards, overhead structures), and the traffic rules (COLREG 10). No file formats here:
:mod:`garsa_ompl.io` reads files and hands geometry to this stage."""

from .traffic import TrafficArea, TrafficRules
from .waterway import BoundaryFeatures, Waterway

__all__ = ["BoundaryFeatures", "TrafficArea", "TrafficRules", "Waterway"]
