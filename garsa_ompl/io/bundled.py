"""The bundled maps: the repository's ``maps/`` folder, linked as garsa_ompl/io/bundled_maps."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..errors import MapError

DEFAULT_MAP = "harbour.geojson"


def bundled_map(name: str = DEFAULT_MAP) -> Path:
    """Path of a bundled map file (default: the harbour)."""
    candidates = [Path(__file__).resolve().parents[2] / "maps" / name]
    try:
        candidates.insert(0, Path(str(resources.files("garsa_ompl.io.bundled_maps") / name)))
    except (ModuleNotFoundError, TypeError):
        pass
    for path in candidates:
        if path.is_file():
            return path
    raise MapError(f"bundled map {name!r} is not installed")
