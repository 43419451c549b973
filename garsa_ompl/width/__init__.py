"""The dynamic width characteristic (DWC): the exact medial axis of the water
(:mod:`~garsa_ompl.width.medial_axis`, Boost's segment Voronoi) and the paper's virtual-ship
march (:mod:`~garsa_ompl.width.march`, Algorithm 1, the reference engine)."""

from .march import MarchAxis, march_axis
from .medial_axis import MedialAxis, Samples, medial_axis

__all__ = ["MarchAxis", "MedialAxis", "Samples", "march_axis", "medial_axis"]
