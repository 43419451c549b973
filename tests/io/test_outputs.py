"""Where outputs may go (issue 27, items 1-2): devices, links, FIFOs, read-only files and
missing folders, by one rule for every output (garsa_ompl.io.atomic.output_target)."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from garsa_ompl.app import commands as commands_module
from garsa_ompl.app.cli import main
from tests.oracles import one_line

pytest.importorskip("ompl", reason="needs the 'plan' extra (ompl)")


def test_a_character_device_is_written_to_not_replaced(capsys):
    assert main(["assess", "--rtz", "/dev/null"]) == 0
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full on this system")
def test_a_full_device_is_one_line_and_stays_a_device(capsys, tmp_path):
    json_out = tmp_path / "a.json"
    assert main(["assess", "--gpx", "/dev/full", "--json", str(json_out)]) == 2
    assert "No space left on device" in one_line(capsys)
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)


def test_the_same_device_may_take_two_outputs(capsys):
    assert main(["assess", "--rtz", "/dev/null", "--gpx", "/dev/null"]) == 0


def test_a_link_is_written_through_and_stays_a_link(tmp_path):
    target = tmp_path / "real.gpx"
    target.write_text("old\n")
    link = tmp_path / "link.gpx"
    link.symlink_to(target)
    assert main(["assess", "--gpx", str(link)]) == 0
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text().startswith("<?xml")


def test_a_fifo_is_refused_and_left_alone(capsys, tmp_path):
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    assert main(["assess", "--json", str(fifo)]) == 2
    assert "is a FIFO" in one_line(capsys)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


def test_a_read_only_file_is_refused_and_kept_as_it_was(capsys, tmp_path):
    """Refused as root too (mode 444 says nobody is to write it)."""
    ro = tmp_path / "ro.json"
    ro.write_text("keep\n")
    ro.chmod(0o444)
    assert main(["assess", "--json", str(ro)]) == 2
    assert "read-only (mode 444)" in one_line(capsys)
    assert ro.read_text() == "keep\n" and stat.S_IMODE(ro.stat().st_mode) == 0o444


def test_a_replaced_file_keeps_its_permissions(tmp_path):
    f = tmp_path / "a.json"
    f.write_text("{}\n")
    f.chmod(0o640)
    assert main(["assess", "--json", str(f)]) == 0
    assert stat.S_IMODE(f.stat().st_mode) == 0o640 and f.stat().st_size > 100


@pytest.mark.parametrize("argv, needle", [
    (["report", "--out", ""], "no folder name given"),
    (["report", "--out", "/nonexistent/deep/x"], "parent does not exist"),
    (["assess", "--rtz", "/nonexistent/x.rtz"], "the output folder does not exist"),
    (["assess", "--gpx", ""], "no file name given"),
])
def test_one_rule_for_every_output_folder(capsys, argv, needle):
    assert main(argv) == 2
    assert needle in one_line(capsys)
    assert not Path("/nonexistent").exists()


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def test_a_failed_multi_output_run_leaves_earlier_outputs_untouched(capsys, tmp_path,
                                                                    monkeypatch):
    prev = tmp_path / "prev.json"
    prev.write_text('{"earlier": "run"}\n')
    before = prev.read_bytes()

    def full_disk(path, *args, **kwargs):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(commands_module, "write_gpx", full_disk)
    gpx = tmp_path / "r.gpx"
    assert main(["assess", "--json", str(prev), "--gpx", str(gpx)]) == 2
    err = _one_line(capsys)
    assert "r.gpx" in err and ".prev.json." not in err
    assert prev.read_bytes() == before and not gpx.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["prev.json"]  # no temporaries


def test_outputs_get_the_users_umask_and_errors_name_the_users_path(capsys, tmp_path):
    out = tmp_path / "a.json"
    old = os.umask(0o022)
    try:
        assert main(["assess", "--json", str(out)]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(out.stat().st_mode) == 0o644
    capsys.readouterr()
    assert main(["assess", "--json", "/proc/self/x.json"]) == 2
    err = _one_line(capsys)
    assert "/proc/self/x.json" in err and ".x.json." not in err
