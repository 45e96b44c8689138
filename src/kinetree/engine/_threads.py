"""Batches on several threads without collapsing on a busy machine.

A parallel-for (OpenMP, TBB, numba's ``parallel=True``) splits a batch statically and its threads
spin-wait at the end: when other processes keep every core busy, one descheduled thread holds up the
whole call for a time slice. Here every thread working on a batch (the caller's included) runs ONE
compiled call that claims chunks of the batch one at a time from a shared counter (an atomic add), with
the GIL released throughout: a slow or late thread simply claims fewer chunks, and a thread that starts
after the batch is done claims none. The caller waits (blocking, never spinning) only when a chunk that
another thread claimed is still being computed; so that no helper it waits for is stuck behind another
process, it takes only the cores that no other runnable thread of the machine wants at the time. Results do not
depend on the number of threads: each
configuration is computed by the same code whichever thread claims its chunk.
"""

from __future__ import annotations

import math
import os
import threading
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable

import numpy as np

from kinetree.engine._constants import StateSlot

__all__ = ["available_cores", "idle_cores", "run_claimed"]

DONE, N_CHUNKS, ERRORS = StateSlot.DONE, StateSlot.N_CHUNKS, StateSlot.ERRORS
_POOL: list[ThreadPoolExecutor] = []
_POOL_LOCK = threading.Lock()


def available_cores() -> int:
    """Cores this process may use: its CPU affinity, capped by a cgroup CPU quota (a container's
    ``--cpus``), at least 1."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not on Linux
        cores = os.cpu_count() or 1
    try:
        with open("/sys/fs/cgroup/cpu.max") as f:  # cgroup v2: "max 100000" or "<quota> <period>"
            quota, period = f.read().split()
        if quota != "max":
            cores = min(cores, max(1, math.ceil(int(quota) / int(period))))
    except (OSError, ValueError):
        pass
    return max(1, cores)


def idle_cores(threads: int) -> int:
    """How many of ``threads`` to use now, at least 1: the machine's cores less its other runnable
    threads (Linux ``/proc/loadavg``; elsewhere ``threads``). A batch whose helper shares a core with
    another process waits for it at the end, so it takes only cores that nothing else wants."""
    try:
        with open("/proc/loadavg", "rb") as f:
            running = int(f.read().split()[3].split(b"/")[0])
    except (OSError, ValueError, IndexError):
        return threads
    return max(1, min(threads, (os.cpu_count() or 1) - (running - 1)))


def _pool() -> ThreadPoolExecutor:
    if not _POOL:
        with _POOL_LOCK:
            if not _POOL:
                _POOL.append(ThreadPoolExecutor(max(1, available_cores() - 1), thread_name_prefix="kinetree"))
                if hasattr(os, "register_at_fork"):  # a forked child has none of these threads: a new pool
                    os.register_at_fork(after_in_child=_POOL.clear)
    return _POOL[0]


class _Batch:
    """One batch's helpers: each runs ``claim(state)`` once; the last to finish wakes the caller (and so
    does one whose claim was refused or raised: the caller does not wait for chunks nobody will take)."""

    def __init__(self, claim: Callable[[np.ndarray], int], state: np.ndarray, atomic_load: Any) -> None:
        self.claim, self.state, self.atomic_load = claim, state, atomic_load
        self.finished = threading.Event()
        self.error: BaseException | None = None
        self.refused = 0

    def work(self) -> None:
        try:
            self.refused = int(self.claim(self.state))
        except BaseException as e:  # noqa: BLE001 - handed to the caller, raised there
            self.error = e
        finally:
            if (self.atomic_load(self.state, DONE) >= self.state[N_CHUNKS] or self.error is not None
                    or self.refused):
                self.finished.set()


def run_claimed(claim: Callable[[np.ndarray], int], n_chunks: int, threads: int) -> int:
    """Run ``claim(state)`` (a GIL-free native loop over chunks claimed from ``state``, e.g. a plan's
    ``fk_claim``) on up to ``threads`` threads, the caller's included, until all ``n_chunks`` are done;
    the OR of the chunks' error codes, or the code by which ``claim`` refused the arrays (its non-zero
    return, before it claims anything: then no thread computes a chunk)."""
    from kinetree.engine._native import require_native

    atomic_load = require_native("compiled kinematics").atomic_load
    state = np.zeros(StateSlot.SIZE, dtype=np.int64)
    state[N_CHUNKS] = n_chunks
    if threads <= 1 or n_chunks <= 1:
        return int(claim(state)) or int(state[ERRORS])
    batch = _Batch(claim, state, atomic_load)
    pool = _pool()
    for _ in range(min(threads, n_chunks) - 1):
        pool.submit(batch.work)
    refused = int(claim(state))  # (the same arrays for every thread: refused by one, refused by all)
    while not refused and atomic_load(state, DONE) < n_chunks and batch.error is None and not batch.refused:
        batch.finished.wait()  # a helper still computes a chunk it claimed; it sets the event when done
        batch.finished.clear()
    if batch.error is not None:
        raise batch.error
    return refused or batch.refused or int(atomic_load(state, ERRORS))
