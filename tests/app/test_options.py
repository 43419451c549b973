"""Every numeric option has a range, shown in --help and refused outside it; options that do not
apply to the map (chart options on GeoJSON, GIS options on a chart) are refused."""

from __future__ import annotations

import pytest

from garsa_ompl.app.cli import main
from tests.oracles import one_line

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")
pytest.importorskip("ruckig", reason="needs the 'plan' extra (ruckig)")


@pytest.mark.parametrize("argv, needle", [
    (["assess", "--tide", "1e308"], "--tide must be"),
    (["assess", "--tolerance", "1e9"], "--tolerance must be"),
    (["assess", "--rtz", "/dev/null", "--speed", "1e308"], "--speed must be"),
    (["assess", "--beam", "1e308"], "--beam must be"),
    (["assess", "--ukc", "inf"], "--ukc must be"),
    (["assess", "--xi", "nan"], "--xi must be"),
    (["plan", "--seed", "-1"], "--seed must be"),
    (["plan", "--keep", "1"], "--keep must be"),
    (["network", "--ds", "0"], "--ds must be"),
])
def test_every_number_has_a_range(capsys, argv, needle):
    """Item 12: 309-digit depths, 1e308 speeds and 1e9 tolerances were accepted."""
    assert main(argv) == 2
    err = one_line(capsys)
    assert needle in err and len(err) < 200


def test_the_ranges_are_in_the_help(capsys):
    with pytest.raises(SystemExit):
        main(["assess", "--help"])
    assert "(range: from -20 to 20 m)" in " ".join(capsys.readouterr().out.split())


@pytest.mark.parametrize("argv, needle", [
    (["assess", "--air-draft", "10"], "--air-draft applies to S-57 charts only"),
    (["assess", "--draft", "5"], "--draft applies to S-57 charts only"),
    (["assess", "--tide", "1"], "--tide applies to S-57 charts only"),
    (["assess", "--bridge-openings"], "--bridge-openings applies"),
    (["assess", "--hazard-buffer", "5"], "--hazard-buffer applies"),
    (["plan", "--follower", "dwa"], "--follower applies with --trajectory"),
    (["plan", "--dt", "0.5"], "--dt applies with --trajectory"),
])
def test_options_that_do_not_apply_are_refused(capsys, argv, needle):
    """Item 13: chart options on a plain map were silently ignored."""
    assert main(argv) == 2
    assert needle in one_line(capsys)


def test_gis_options_on_a_chart_are_refused(capsys):
    from tests.conftest import SHARED_DATA

    tacoma = SHARED_DATA / "noaa_us5wa22m_tacoma"
    if not tacoma.is_dir():
        pytest.skip(f"chart data not present at {tacoma}")
    assert main(["network", str(tacoma), "--draft", "8", "--layer", "DEPARE"]) == 2
    assert "--layer applies to GIS files" in one_line(capsys)
