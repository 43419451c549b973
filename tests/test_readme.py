"""The README's Python API runs as written (but for the fleet study, which needs files of its
own and is run by tests/fleet)."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")

README = Path(__file__).resolve().parents[1] / "README.md"
FLEET = ("fleet", "StudyMap", "make_tasks", "read_places", "run_study", "rows =")


def test_the_python_api_of_the_readme_runs():
    block = README.read_text().split("## Python API", 1)[1].split("```python", 1)[1]
    code = "\n".join(line for line in block.split("```", 1)[0].splitlines()
                     if not any(word in line for word in FLEET))
    scope: dict = {}
    exec(compile(code, str(README), "exec"), scope)
    # what it promises: a plan clear of the moored ship, a timed plan, a solved set-up
    assert scope["clear"].metrics.in_water and scope["timed"].rounds >= 1
    assert scope["moored"].distance(*scope["clear"].xy.T).min() >= scope["ship"].min_clearance
    assert scope["pdef"].hasExactSolution()
    assert "PlanResult(BITstar" in repr(scope["path"])
    # and an encounter judged: the ferry met, own ship arrived
    run = scope["run"]
    assert run.arrived and not run.collisions and run.encounters[0].target == "Ferry"
