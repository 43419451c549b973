"""A fleet study: every ship class against every pair of places, one task per (chart set,
class), run in this process or on a Dask cluster.

A task reads its water (the chart rules for that class: its draft, UKC, air draft) and
builds its network once, then assesses every pair (:func:`~garsa_ompl.fleet.access.access_rows`).
Tasks are pure: they read the charts where they are (a path every worker can open) and return
small results (rows, the route lines, a simplified outline of the water), so a task whose
worker dies is simply run again elsewhere and no row is lost. Results come back in task order,
whatever order the workers finish in: a study on N workers equals the serial one.

Memory is bounded before anything runs: a task needs about ``TASK_BYTES_PER_CHART_BYTE``
times the size of its chart files (measured on the NOAA and Inland ENC cells, see
benchmarks/RESULTS.md) plus ``TASK_BASE_BYTES``; a study whose task would not fit a worker's
memory limit is refused.
"""

from __future__ import annotations

import math
import os
import resource
import signal
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import shapely

from ..errors import GarsaError, NoWaterError, ParameterError, ResourceError, shown
from ..io import read_map
from ..network.graph import build_network
from ..ship import DEFAULT_XI_M, ShipClass
from ..water.places import Place
from .access import AccessRow, access_rows

#: A task's memory: a base (the interpreter, numpy, shapely, GDAL) and a multiple of its chart
#: files' bytes. Measured on the seven cell sets of ../shared/data (benchmarks/fleet_charts.py):
#: a worker's peak RSS stays within 150 MB + 64 x its charts' bytes; the bound is generous.
TASK_BASE_BYTES = 400 * 2**20
TASK_BYTES_PER_CHART_BYTE = 120.0
#: The outline of each class's water returned for the page, simplified by this (m).
OUTLINE_TOLERANCE_M = 10.0


@dataclass(frozen=True)
class StudyMap:
    """The chart set (or map) of a study and how it is read: ``read`` holds
    :func:`~garsa_ompl.io.read_map`'s options but the ship's, ``network``
    :func:`~garsa_ompl.network.graph.build_network`'s."""

    paths: tuple[str, ...]
    read: tuple[tuple[str, Any], ...] = ()
    network: tuple[tuple[str, Any], ...] = ()

    def files_bytes(self) -> int:
        """Bytes of the files the map reads (cells with their updates, or the one file)."""
        total = 0
        for p in self.paths:
            path = Path(p)
            if path.is_dir():
                total += sum(f.stat().st_size for f in path.rglob("*") if f.is_file())
            elif path.exists():
                total += sum(f.stat().st_size for f in path.parent.glob(path.stem + ".*")
                             if f.is_file())
        return total


@dataclass(frozen=True)
class Task:
    """One (chart set, class) task: ``xi`` in m, or "pianc" for the class's own."""

    index: int
    map: StudyMap
    ship_class: ShipClass
    places: tuple[Place, ...]
    xi: float | str = DEFAULT_XI_M
    max_routes: int = 20


@dataclass
class TaskResult:
    """What a task sends back: rows (the table's records with the routes' geometry), the
    class's water outline (map CRS), its wall time (s) and its worker's peak RSS (kB)."""

    index: int
    ship: str
    rows: list[dict[str, Any]]
    outline: list[list[list[float]]] = field(default_factory=list)
    seconds: float = 0.0
    peak_rss_kb: int = 0
    worker: str = ""


def task_bytes(study_map: StudyMap) -> int:
    """The memory (bytes) one task of this map is expected to need."""
    return int(TASK_BASE_BYTES + TASK_BYTES_PER_CHART_BYTE * study_map.files_bytes())


def run_task(task: Task) -> TaskResult:
    """Read the class's water, build its network, assess every pair (runs on a worker)."""
    t0 = time.perf_counter()
    ship = task.ship_class.ship
    try:
        water = read_map(list(task.map.paths), ship=ship, **dict(task.map.read))
    except NoWaterError as exc:  # the chart leaves this class no water: every pair says so
        dry = [AccessRow(task.ship_class.name, a.name, b.name, False,
                         f"no charted water for this class: {exc}", _lonlat(a)).record(True)
               for i, a in enumerate(task.places) for b in task.places[i + 1:]]
        return TaskResult(task.index, task.ship_class.name, dry, [],
                          time.perf_counter() - t0,
                          int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss),
                          _worker_name())
    net = build_network(water, **dict(task.map.network))
    xi = ship.pianc_xi() if task.xi == "pianc" else float(task.xi)
    rows = access_rows(water, net, task.ship_class, list(task.places), xi, task.max_routes)
    outline = []
    simple = shapely.simplify(water.water, OUTLINE_TOLERANCE_M)
    geo = water.map_crs.is_geographic
    for part in getattr(simple, "geoms", [simple]):
        for ring in [part.exterior, *part.interiors]:
            coords = water.to_map(shapely.get_coordinates(ring))
            outline.append([[round(float(x), 6 if geo else 1), round(float(y), 6 if geo else 1)]
                            for x, y in coords])
    return TaskResult(task.index, task.ship_class.name, [r.record(True) for r in rows],
                      outline, time.perf_counter() - t0,
                      int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss), _worker_name())


def _lonlat(place: Place) -> tuple[float, float] | None:
    """A place's lon/lat (a chart's map CRS), or None where it cannot be had."""
    try:
        return place.in_crs("EPSG:4326")
    except Exception:  # noqa: BLE001 - a position is a courtesy here, not a result
        return None


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return str(get_worker().address)
    except (ImportError, ValueError):
        return f"pid {os.getpid()}"


def make_tasks(study_map: StudyMap, classes: Sequence[ShipClass], places: Sequence[Place],
               xi: float | str = DEFAULT_XI_M, max_routes: int = 20) -> list[Task]:
    """The study's tasks: one per class, in the fleet file's order."""
    if len(classes) == 0 or len(places) < 2:
        raise ParameterError("a study needs at least one ship class and two places")
    if not (isinstance(max_routes, int) and max_routes >= 1):
        raise ParameterError(f"max_routes must be a positive integer, got {max_routes!r}")
    if xi != "pianc" and not (isinstance(xi, (int, float)) and xi > 0 and math.isfinite(xi)):
        raise ParameterError(f"xi must be a positive number of metres or 'pianc', got {xi!r}")
    return [Task(k, study_map, c, tuple(places), xi, max_routes) for k, c in enumerate(classes)]


Progress = Callable[[int, int], None]


def run_study(tasks: Sequence[Any], workers: int = 1, scheduler: str | None = None,
              progress: Progress | None = None, fn: Callable[[Any], Any] = run_task,
              need_bytes: int | None = None,
              priority: Callable[[Any], float] | None = None) -> list[Any]:
    """Run the tasks: in this process (``workers`` 1, no ``scheduler``), on an embedded Dask
    ``LocalCluster`` of ``workers`` processes, or as a client of the Dask scheduler at
    ``scheduler`` ("tcp://host:port"); results in task order; ``progress(done, total)`` is
    called as tasks finish. A worker lost mid-study costs its running tasks a rerun. ``fn``
    runs one task (default a fleet :class:`Task`; any picklable function of a task with an
    ``index`` whose result has the same ``index``), ``need_bytes`` is a task's memory
    (default the fleet task's estimate from its charts). ``priority`` (a task's expected cost,
    any unit) starts the costliest tasks first on a cluster, so that a long one does not run
    alone at the end while the other workers idle."""
    if not (isinstance(workers, int) and workers >= 1):
        raise ParameterError(f"workers must be a positive integer, got {workers!r}")
    total = len(tasks)
    if scheduler is None and workers == 1:
        out = []
        for k, task in enumerate(tasks):
            out.append(fn(task))
            if progress is not None:
                progress(k + 1, total)
        return out
    dd = _distributed()
    if scheduler is not None:
        address = probe_scheduler(scheduler)
        try:
            client = dd.Client(address, timeout="10s", set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise ParameterError(f"--scheduler {scheduler}: no Dask scheduler answers there "
                                 f"({exc.__class__.__name__})") from None
        with client:
            return run_on_client(client, tasks, progress, fn, need_bytes, priority)
    limit = _worker_memory(workers)
    need = need_bytes if need_bytes is not None else max(
        (task_bytes(t.map) for t in tasks), default=0)
    if need > limit:
        raise ResourceError(f"a task would need about {need / 2**30:.1f} GB (its charts' "
                            f"files times {TASK_BYTES_PER_CHART_BYTE:g}), more than the "
                            f"{limit / 2**30:.1f} GB each of {workers} workers has here; "
                            "use fewer workers or a smaller chart set")
    import logging

    import dask

    # A worker holds one task at a time (Dask's default lets it queue a second behind a long
    # one while another worker idles): tasks differ tenfold in cost, by the class's water.
    previous = signal.getsignal(signal.SIGINT)
    try:
        # the workers start with Ctrl-C ignored (a terminal's interrupt reaches the whole
        # process group): this process ends the study and shuts them down in order
        saturation = dask.config.set({"distributed.scheduler.worker-saturation": 1.0,
                                      **QUIET_WORKERS})
        _ignore_interrupts()
        try:
            with saturation:
                cluster = dd.LocalCluster(n_workers=workers, threads_per_worker=1,
                                          processes=True, memory_limit=limit,
                                          dashboard_address=None,
                                          silence_logs=logging.CRITICAL)
        finally:
            _restore_interrupts(previous)
        with cluster, dd.Client(cluster, set_as_default=False) as client:
            try:
                return run_on_client(client, tasks, progress, fn, need_bytes, priority)
            except KeyboardInterrupt:
                # the first Ctrl-C ends the study; the cluster then shuts its workers down
                # whole (a second Ctrl-C would cut that short: leaked semaphores, a
                # traceback), so further ones are ignored until it has
                _ignore_interrupts()
                raise
    finally:
        _restore_interrupts(previous)


#: An embedded cluster's workers: a task holds its worker for seconds to minutes, and its
#: results are small. The worker's own periodic work beside the task (the statistical
#: profiler every 10 ms, the event loop's tick every 20 ms, the memory and system monitors
#: every 100-500 ms) shares the task's GIL and core; less often, the passage of a real ship
#: took 24.9 s in a worker against 29.6 s (medians of 8 runs, two workers, alternated;
#: benchmarks/RESULTS.md). Memory is still watched (every 5 s), and a worker over its limit
#: is still ended.
QUIET_WORKERS = {"distributed.worker.profile.enabled": False,
                 "distributed.admin.tick.interval": "1s",
                 "distributed.admin.system-monitor.interval": "5s",
                 "distributed.worker.memory.monitor-interval": "5s",
                 "distributed.worker.memory.target": False,
                 "distributed.worker.memory.spill": False,
                 "distributed.worker.memory.pause": False}

#: Seconds a scheduler's address has to accept a connection, and then to greet it.
PROBE_TIMEOUT_S = 5.0


def scheduler_address(text: object) -> tuple[str, int]:
    """The host and port of a Dask scheduler address ``tcp://HOST:PORT`` (or ``HOST:PORT``),
    or a ParameterError saying what is wrong with it: another scheme (``tls://`` needs
    security settings, ``inproc://`` and ``ucx://`` do not reach another process or need
    UCX; this command connects over TCP), no host, no port, a port out of range."""
    if not isinstance(text, str) or not text.strip():
        raise ParameterError("--scheduler: no address given (tcp://HOST:PORT)")
    raw = text.strip()
    scheme, sep, rest = raw.partition("://")
    if not sep:
        scheme, rest = "tcp", raw
    if scheme != "tcp":
        why = {"tls": "needs TLS certificates this command does not take",
               "inproc": "reaches only the same process", "ucx": "needs UCX",
               "http": "is a web address", "https": "is a web address",
               "ws": "is a WebSocket address", "wss": "is a WebSocket address"}.get(
                   scheme, "is not a Dask scheme")
        raise ParameterError(f"--scheduler {shown(raw)}: {scheme}:// {why}; give the "
                             "scheduler's tcp://HOST:PORT")
    host, colon, port_text = rest.rstrip("/").rpartition(":")
    if not colon or not host:
        raise ParameterError(f"--scheduler {shown(raw)}: no port (tcp://HOST:PORT, Dask's "
                             "default port is 8786)")
    host = host.strip("[]")
    if not port_text.isdigit() or not 1 <= int(port_text) <= 65535:
        raise ParameterError(f"--scheduler {shown(raw)}: the port must be a number from 1 to "
                             f"65535, got {shown(port_text)!r}")
    return host, int(port_text)


def probe_scheduler(text: str, timeout: float = PROBE_TIMEOUT_S) -> str:
    """The address ``tcp://HOST:PORT`` of a Dask scheduler, checked before Dask connects:
    something must accept a TCP connection there within ``timeout`` s and greet it as a Dask
    scheduler does (its handshake, unasked); a ParameterError in one line saying what was
    tried and what was found. (Dask's own client waits past its connect timeout for a peer
    that accepts and never speaks, and reads a web server's answer as a frame length.)"""
    import socket

    host, port = scheduler_address(text)
    where = f"{host}:{port}"
    try:
        sock = socket.create_connection((host, port), timeout=timeout)
    except socket.gaierror:
        raise ParameterError(f"--scheduler {shown(text)}: no such host {shown(host)!r}"
                             ) from None
    except ConnectionRefusedError:
        raise ParameterError(f"--scheduler {shown(text)}: nothing listens at {where} "
                             "(connection refused): is the scheduler running?") from None
    except TimeoutError:
        raise ParameterError(f"--scheduler {shown(text)}: no answer from {where} within "
                             f"{timeout:g} s") from None
    except OSError as exc:
        raise ParameterError(f"--scheduler {shown(text)}: cannot connect to {where} "
                             f"({exc.strerror or exc})") from None
    with sock:
        sock.settimeout(timeout)
        data = b""
        try:
            while len(data) < 4096 and b"pickle-protocol" not in data:
                chunk = sock.recv(4096)
                if not chunk:
                    break
                data += chunk
        except (TimeoutError, OSError):
            pass
    if b"pickle-protocol" in data or b"compression" in data:
        return f"tcp://{where}"
    if not data:
        raise ParameterError(f"--scheduler {shown(text)}: something at {where} accepts "
                             f"connections but sent nothing within {timeout:g} s: not a "
                             "Dask scheduler (it greets every client at once)")
    first = data[:40].decode("latin-1").splitlines()[0] if data else ""
    raise ParameterError(f"--scheduler {shown(text)}: {where} answered, but not as a Dask "
                         f"scheduler (it sent {shown(first)!r})")


def _ignore_interrupts() -> None:
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def _restore_interrupts(previous: Any) -> None:
    """Put back the Ctrl-C handler from before (Python's own where it was not one of
    Python's: ``getsignal`` gives None, and leaving Ctrl-C ignored is no way back)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.default_int_handler if previous is None
                      else previous)


def _distributed() -> Any:
    try:
        import distributed
    except ImportError:  # pragma: no cover - depends on the installed extras
        raise ParameterError("studies on more than one worker need the 'fleet' extra (pip "
                             "install 'garsa-ompl[fleet]': dask.distributed)") from None
    return distributed


def _worker_memory(workers: int) -> int:
    """Bytes each of ``workers`` local workers may use: the machine's memory shared out."""
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        total = 8 * 2**30
    return int(total / workers)


def run_on_client(client: Any, tasks: Sequence[Any], progress: Progress | None = None,
                  fn: Callable[[Any], Any] = run_task, need_bytes: int | None = None,
                  priority: Callable[[Any], float] | None = None) -> list[Any]:
    """Submit every task to a Dask ``client`` and gather the results in task order (a task
    whose worker is lost is rerun by the scheduler on another); ``fn``, ``need_bytes`` and
    ``priority`` as :func:`run_study` takes them."""
    dd = _distributed()
    info = client.scheduler_info()
    limits = [w.get("memory_limit") or 0 for w in info.get("workers", {}).values()]
    need = need_bytes if need_bytes is not None else max(
        (task_bytes(t.map) for t in tasks), default=0)
    if limits and all(0 < lim < need for lim in limits):
        raise ResourceError(f"a task would need about {need / 2**30:.1f} GB, more than any "
                            f"of the cluster's workers has ({max(limits) / 2**30:.1f} GB)")
    stamp = f"{os.getpid()}-{time.time_ns()}"
    if priority is None:
        futures = client.map(fn, list(tasks), pure=False,
                             key=[f"garsa-fleet-{stamp}-{t.index}" for t in tasks])
    else:
        # Dask starts a higher priority first: the costliest task gets the highest, and is
        # submitted first (a free worker starts what has arrived)
        ranked = sorted(range(len(tasks)), key=lambda i: priority(tasks[i]), reverse=True)
        futures = [client.submit(fn, tasks[i], pure=False,
                                 key=f"garsa-fleet-{stamp}-{tasks[i].index}",
                                 priority=len(tasks) - r) for r, i in enumerate(ranked)]
    results: dict[int, Any] = {}
    try:
        for done, fut in enumerate(dd.as_completed(futures, loop=client.loop), start=1):
            try:
                res = fut.result()
            except GarsaError:
                raise
            except Exception as exc:
                raise ResourceError(f"a study task failed on the cluster: "
                                    f"{exc.__class__.__name__}: {exc}") from None
            results[res.index] = res
            if progress is not None:
                progress(done, len(futures))
    finally:
        for fut in futures:
            fut.release()
    return [results[t.index] for t in tasks]


__all__ = ["StudyMap", "Task", "TaskResult", "make_tasks", "run_on_client", "run_study",
           "run_task", "task_bytes"]
