"""The package's shape: stages in the order data flows, no import cycle, and the layer
contracts in pyproject.toml (import-linter) that keep it so."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "garsa_ompl"

grimp = pytest.importorskip("grimp", reason="import-linter (the dev extra) is not installed")


def _lint_imports(cwd: Path) -> subprocess.CompletedProcess[str]:
    exe = shutil.which("lint-imports")
    if exe is None:
        pytest.skip("lint-imports (import-linter, the dev extra) is not on PATH")
    return subprocess.run([exe, "--config", str(cwd / "pyproject.toml"), "--no-cache"],
                          cwd=cwd, capture_output=True, text=True, timeout=300,
                          env={"PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin",
                               "PYTHONPATH": str(cwd)})


def test_the_import_graph_has_no_cycle():
    import networkx as nx

    graph = grimp.build_graph("garsa_ompl", exclude_type_checking_imports=True)
    g = nx.DiGraph()
    for module in graph.modules:
        for imported in graph.find_modules_directly_imported_by(module):
            g.add_edge(module, imported)
    cycles = sorted(nx.simple_cycles(g), key=len)
    assert not cycles, f"import cycles, e.g. {' -> '.join(cycles[0])}"


def test_at_most_six_modules_sit_at_the_top():
    top = sorted(p.name for p in PACKAGE.glob("*.py") if p.name != "__init__.py")
    assert len(top) <= 6, top


def test_the_layer_contracts_hold():
    proc = _lint_imports(ROOT)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    assert "3 kept, 0 broken" in proc.stdout


@pytest.mark.parametrize("module, line, broken", [
    # the model reaching up to the planner
    ("water/waterway.py", "from ..geometric import plan_request", "stages import only"),
    # a stage below base/ importing OMPL itself
    ("field/lane.py", "from ompl import base", "OMPL only"),
    # the library importing the application
    ("io/records.py", "from ..app import cli", "never imports the application"),
])
@pytest.mark.slow
def test_the_contracts_catch_a_reversed_import(tmp_path, module, line, broken):
    """A copy of the package with one import pointing the wrong way fails lint-imports,
    naming the broken contract."""
    shutil.copytree(PACKAGE, tmp_path / "garsa_ompl", symlinks=True,
                    ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    target = tmp_path / "garsa_ompl" / module
    text = target.read_text(encoding="utf-8")
    anchor = "from __future__ import annotations\n"
    assert anchor in text
    target.write_text(text.replace(anchor, anchor + "\n" + line + "  # noqa\n", 1),
                      encoding="utf-8")
    proc = _lint_imports(tmp_path)
    assert proc.returncode != 0
    assert f"{broken}" in proc.stdout and "BROKEN" in proc.stdout
