"""Reading maps and routes, writing results: the one layer that touches files.

:mod:`~garsa_ompl.io.readers` tells GeoJSON, OGR files and S-57 cells apart by content
(:func:`read_map`) and reads RTZ routes; :mod:`~garsa_ompl.io.writers` writes JSON, GeoJSON,
GPX, RTZ and trajectories, all through :mod:`~garsa_ompl.io.atomic`'s all-or-nothing writes.
"""

from .atomic import Outputs, write_text
from .readers import read_geojson, read_gis, read_map, read_rtz
from .writers import write_gpx, write_json, write_rtz, write_trajectory

__all__ = ["Outputs", "read_geojson", "read_gis", "read_map", "read_rtz", "write_gpx",
           "write_json", "write_rtz", "write_text", "write_trajectory"]
