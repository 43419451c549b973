"""Pictures and the HTML report are produced without a display and reference no URL."""

from __future__ import annotations

import re

import matplotlib
import numpy as np

from garsa_ompl import assess
from garsa_ompl.app.cli import main
from garsa_ompl.app.plot import plot_assessment, plot_comparison


def test_plots_render_headless(tmp_path, harbour, harbour_net):
    s, g = harbour.to_local(np.array([harbour.default_start, harbour.default_goal]))
    res = assess(harbour_net, tuple(s), tuple(g))
    a = plot_assessment(harbour_net, res, tmp_path / "a.png")
    b = plot_comparison(harbour_net, {"route": res.routes[0].xy}, tmp_path / "b.png")
    assert matplotlib.get_backend().lower() == "agg"
    for p in (a, b):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 20_000


def test_report_is_self_contained(tmp_path, capsys):
    assert main(["report", "--out", str(tmp_path / "rep"), "--iterations", "2000"]) == 0
    page = (tmp_path / "rep" / "index.html").read_text()
    body = page.split('<script type="application/json" id="garsa-data">')
    assert len(body) == 2
    # no URL anywhere outside the embedded data (whose strings are names and numbers)
    code = body[0] + body[1].split("</script>", 1)[1]
    assert not re.search(r"https?:|//[a-z0-9.-]+/|url\(|<link|src=", code, flags=re.I)
    assert "Candidate routes" in page and "Paths (one evaluator)" in page
    assert sorted(p.name for p in (tmp_path / "rep").iterdir()) == ["index.html"]


def test_plotting_leaves_the_process_matplotlib_state_alone(tmp_path):
    """No pyplot, no backend switched: a user's interactive session is left as it was."""
    import subprocess
    import sys

    code = ("import sys, matplotlib; matplotlib.use('svg'); "
            "from garsa_ompl import build_network, read_geojson; "
            "from garsa_ompl.io.bundled import bundled_map; "
            "from garsa_ompl.app.plot import plot_assessment; "
            "net = build_network(read_geojson(bundled_map())); "
            f"plot_assessment(net, None, {str(tmp_path / 'n.png')!r}); "
            "print(matplotlib.get_backend(), 'matplotlib.pyplot' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["svg", "False"]
    assert (tmp_path / "n.png").stat().st_size > 10_000
