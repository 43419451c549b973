"""A study on an embedded 2-worker LocalCluster with one worker killed (SIGKILL) as soon as
the first task is in, while the other is busy: what the study returns, and that it did."""

from __future__ import annotations

import os
import signal
from collections.abc import Callable
from typing import Any


def run_killing_a_worker(tasks: list[Any], fn: Callable[[Any], Any] | None = None,
                         need_bytes: int | None = None) -> list[Any]:
    """The results of ``tasks`` run with ``fn`` (default the fleet task) on two workers,
    one of them killed mid-study; an AssertionError if none was."""
    import distributed

    from garsa_ompl.fleet.study import run_on_client, run_task

    killed: list[int] = []
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster, set_as_default=False) as client:
        pids = list(client.run(os.getpid).values())

        def progress(done: int, total: int) -> None:
            if not killed:  # one task is in: the other worker is busy with another
                os.kill(pids[1], signal.SIGKILL)
                killed.append(pids[1])

        results = run_on_client(client, tasks, progress, fn or run_task, need_bytes)
    assert killed
    return results
