"""Batches on several threads without collapsing on a busy machine.

numba's ``parallel=True`` (OpenMP, TBB or its workqueue) splits a batch statically and its threads
spin-wait at the end: when other processes keep every core busy, one descheduled thread holds up the
whole call for a time slice (tens of ms for a call that takes 0.1 ms). Here a batch is cut into more
tasks than threads, each thread (the caller included) claims the next task until none is left, and the
caller waits (blocking, not spinning) only for tasks already claimed: a slow or late thread simply does
fewer tasks. The kernels release the GIL. Results do not depend on the number of threads: each
configuration is computed by the same code whichever thread runs its chunk.
"""

from __future__ import annotations

import itertools
import os
import threading
from concurrent.futures import ThreadPoolExecutor
from typing import Callable

__all__ = ["available_cores", "run_tasks"]

_POOL: list[ThreadPoolExecutor] = []
_POOL_LOCK = threading.Lock()


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # not on Linux
        return max(1, os.cpu_count() or 1)


def _pool() -> ThreadPoolExecutor:
    if not _POOL:
        with _POOL_LOCK:
            if not _POOL:
                _POOL.append(ThreadPoolExecutor(max(1, available_cores() - 1), thread_name_prefix="kinetree"))
    return _POOL[0]


class _Job:
    """``n_tasks`` calls ``task(t)``, claimed one at a time by whichever thread asks next."""

    def __init__(self, task: Callable[[int], int], n_tasks: int) -> None:
        self.task, self.n_tasks = task, n_tasks
        self.claims = itertools.count()  # next() is atomic under the GIL
        self.lock = threading.Lock()
        self.done = 0
        self.err = 0
        self.error: BaseException | None = None
        self.finished = threading.Event()

    def work(self) -> None:
        while (t := next(self.claims)) < self.n_tasks:
            err = 0
            try:
                err = self.task(t)
            except BaseException as e:  # noqa: BLE001 - handed to the caller, raised there
                self.error = e
            with self.lock:
                self.err |= err
                self.done += 1
                if self.done == self.n_tasks:
                    self.finished.set()


def run_tasks(task: Callable[[int], int], n_tasks: int, threads: int) -> int:
    """Run ``task(0) … task(n_tasks − 1)`` (each releasing the GIL, returning an error code) on up to
    ``threads`` threads, the caller's included; the OR of the codes."""
    if threads <= 1 or n_tasks <= 1:
        err = 0
        for t in range(n_tasks):
            err |= task(t)
        return err
    job = _Job(task, n_tasks)
    pool = _pool()
    for _ in range(min(threads, n_tasks) - 1):
        pool.submit(job.work)
    job.work()
    job.finished.wait()
    if job.error is not None:
        raise job.error
    return job.err
