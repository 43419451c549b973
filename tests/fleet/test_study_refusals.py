"""A study refuses what it cannot run in one line, soon, naming the cause (issue 34): scheduler
addresses that are not Dask's, peers that accept and never speak or answer as a web server
(loopback only), files that are FIFOs or devices, outputs that cannot all be written, names
that would break a page, a spreadsheet or a terminal, and Ctrl-C twice."""

from __future__ import annotations

import json
import os
import signal
import socket
import socketserver
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from garsa_ompl import bundled_map
from garsa_ompl.app.cli import main
from garsa_ompl.errors import ParameterError
from garsa_ompl.fleet.study import probe_scheduler, scheduler_address
from tests.fleet.test_fleet import FLEET, PLACES, _places
from tests.oracles import one_line

HARBOUR = str(bundled_map())


@pytest.fixture()
def study(tmp_path):
    fleet = tmp_path / "fleet.csv"
    fleet.write_text(FLEET)
    return fleet, _places(tmp_path / "places.geojson", PLACES)


@pytest.mark.parametrize("address,needle", [
    ("", "no address given"), ("garbage", "no port"), ("http://127.0.0.1:8786", "web address"),
    ("tls://127.0.0.1:1", "TLS certificates"), ("inproc://x", "same process"),
    ("ucx://127.0.0.1:1", "needs UCX"), ("tcp://127.0.0.1", "no port"),
    ("tcp://127.0.0.1:99999", "from 1 to 65535"), ("tcp://127.0.0.1:port", "from 1 to 65535")])
def test_an_address_that_is_not_a_schedulers_is_named(address, needle):
    with pytest.raises(ParameterError, match=needle):
        scheduler_address(address)


class _Silent(socketserver.BaseRequestHandler):
    def handle(self):  # accept, then say nothing until the client goes
        self.request.settimeout(30)
        try:
            self.request.recv(1)
        except OSError:
            pass


class _Web(socketserver.BaseRequestHandler):
    def handle(self):
        self.request.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")


@pytest.fixture()
def peer(request):
    server = socketserver.ThreadingTCPServer(("127.0.0.1", 0), request.param)
    server.daemon_threads = True
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"tcp://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


@pytest.mark.parametrize("peer,needle", [(_Silent, "sent nothing"), (_Web, "not as a Dask")],
                         indirect=["peer"])
def test_a_peer_that_is_not_a_scheduler_is_found_out_within_seconds(peer, needle, study,
                                                                     tmp_path, capsys):
    t0 = time.monotonic()
    with pytest.raises(ParameterError, match=needle):
        probe_scheduler(peer, timeout=2.0)
    fleet, places = study
    assert main(["fleet", HARBOUR, "--fleet", str(fleet), "--places", str(places), "--out",
                 str(tmp_path / "o"), "--scheduler", peer]) == 2
    assert needle in one_line(capsys) and not (tmp_path / "o").exists()
    assert time.monotonic() - t0 < 20.0


def test_nothing_listening_is_said_so():
    with socket.socket() as s:  # a port that was free a moment ago
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with pytest.raises(ParameterError, match="nothing listens"):
        probe_scheduler(f"tcp://127.0.0.1:{port}", timeout=2.0)


@pytest.mark.parametrize("which", ["fleet", "places", "map"])
def test_a_fifo_or_a_device_as_an_input_is_refused_not_read(which, study, tmp_path, capsys):
    fleet, places = study
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    for bad, kind in ((fifo, "a FIFO"), (Path("/dev/zero"), "a character device")):
        argv = {"fleet": [HARBOUR, "--fleet", str(bad), "--places", str(places)],
                "places": [HARBOUR, "--fleet", str(fleet), "--places", str(bad)],
                "map": [str(bad), "--fleet", str(fleet), "--places", str(places)]}[which]
        assert main(["fleet", *argv, "--out", str(tmp_path / "o"), "--workers", "1"]) == 2
        assert f"is {kind}, not a" in one_line(capsys)


def test_a_full_device_among_the_outputs_replaces_none_and_says_which(study, tmp_path,
                                                                      capsys):
    fleet, places = study
    out = tmp_path / "o"
    out.mkdir()
    for name in ("access.csv", "access.json"):
        (out / name).write_text("old\n")
    (out / "index.html").symlink_to("/dev/full")
    assert main(["fleet", HARBOUR, "--fleet", str(fleet), "--places", str(places), "--out",
                 str(out), "--workers", "1"]) == 2
    captured = capsys.readouterr()
    assert "No space left on device" in captured.err and "index.html" in captured.err
    assert "fleet:" not in captured.out  # no summary of a run that failed
    assert [(out / n).read_text() for n in ("access.csv", "access.json")] == ["old\n"] * 2


def test_a_dangling_link_or_a_read_only_folder_as_out_is_refused_before_work(study, tmp_path,
                                                                             capsys):
    fleet, places = study
    args = [HARBOUR, "--fleet", str(fleet), "--places", str(places), "--workers", "1"]
    dangling = tmp_path / "gone"
    dangling.symlink_to(tmp_path / "nowhere")
    assert main(["fleet", *args, "--out", str(dangling)]) == 2
    assert "which does not exist" in one_line(capsys)
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    try:
        for out in (locked, locked / "inner"):
            assert main(["fleet", *args, "--out", str(out)]) == 2
            assert "read-only (mode 555)" in one_line(capsys)  # as root too
    finally:
        locked.chmod(0o755)


def test_names_that_would_break_a_page_a_spreadsheet_or_a_terminal(study, tmp_path, capsys):
    fleet, _ = study
    places = _places(tmp_path / "p.geojson", {"<!--<script>": PLACES["dock 1"],
                                             "=HYPERLINK(\"x\")": PLACES["dock 4"],
                                             "+SUM(1)": PLACES["river east"]})
    out = tmp_path / "o"
    assert main(["fleet", HARBOUR, "--fleet", str(fleet), "--places", str(places), "--out",
                 str(out), "--workers", "1"]) == 0
    page = (out / "index.html").read_text()
    data = page.split('<script type="application/json" id="garsa-fleet">')[1]
    data = data.split("</script>", 1)[0]
    assert "<" not in data and ">" not in data and "\\u003c!--\\u003cscript" in data
    assert json.loads(data)["places"][0]["name"] == "<!--<script>"
    csv = (out / "access.csv").read_text()
    assert "'=HYPERLINK" in csv and "'+SUM(1)" in csv and ",=HYPERLINK" not in csv
    capsys.readouterr()
    esc = _places(tmp_path / "esc.geojson", {"dock\x1b[2J": PLACES["dock 1"],
                                             "x\u202e": PLACES["dock 4"]})
    assert main(["fleet", HARBOUR, "--fleet", str(fleet), "--places", str(esc), "--out",
                 str(tmp_path / "e"), "--workers", "1"]) == 2
    assert "U+001B" in one_line(capsys)


def test_a_second_ctrl_c_still_ends_in_one_line_and_exit_130(study, tmp_path):
    pytest.importorskip("distributed")
    fleet, places = study
    proc = subprocess.Popen([sys.executable, "-m", "garsa_ompl.app.cli", "fleet", HARBOUR,
                             "--fleet", str(fleet), "--places", str(places), "--out",
                             str(tmp_path / "o"), "--workers", "2", "--verbose"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True,
                            # as from a terminal: Ctrl-C not ignored, whatever this test
                            # process's own disposition is by now
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    # the first task done (the cluster is up and the others run): a fixed wait would fall in
    # the cluster's start on a loaded machine, while the workers are made to ignore Ctrl-C
    head = []
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline:
        line = proc.stderr.readline()
        head.append(line)
        if not line or "fleet: 1/" in line:
            break
    assert "fleet: 1/" in head[-1], "".join(head)
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C reaches the whole group
    time.sleep(0.3)
    os.killpg(proc.pid, signal.SIGINT)
    _, rest = proc.communicate(timeout=120)
    err = "".join(head) + rest
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "leaked" not in err
    assert lines[-1] == "garsa-ompl: interrupted"
    assert not (tmp_path / "o" / "access.csv").exists()
