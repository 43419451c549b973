"""The built wheel (pip install ., not -e) holds every module of the source tree and the maps."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_wheel_holds_every_module_and_the_bundled_maps(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                           "--no-build-isolation", "-q", "-w", str(tmp_path), str(ROOT)],
                          capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        pytest.fail(f"pip wheel failed: {proc.stderr[-2000:]}")
    (wheel,) = tmp_path.glob("*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    modules = {p.relative_to(ROOT).as_posix() for p in (ROOT / "garsa_ompl").rglob("*.py")}
    assert modules and not modules - names, f"missing from the wheel: {modules - names}"
    maps = {f"garsa_ompl/io/bundled_maps/{p.name}" for p in (ROOT / "maps").glob("*.geojson")}
    assert maps and not maps - names
