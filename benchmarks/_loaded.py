"""Batched FK on a machine whose cores are busy with other processes (issue: no collapse under load).

Backgrounds: idle; one busy-loop process per core; two Dask workers (separate processes) each running a
busy task. For each, at B = 2048, 1e4, 1e5 (Panda, one link): the engine on every core (what robot.fk
uses), the same engine on one thread, the numpy reference and a Pinocchio loop, interleaved; and the
link's Jacobian at the largest B, the same engine on every core against one thread.
"""

from __future__ import annotations

import contextlib
import logging
import subprocess
import sys
import time
from collections.abc import Iterator

import numpy as np

import kinetree
from kinetree.engine._threads import available_cores

BUSY = "import time\nt = time.time()\nwhile time.time() - t < 600: pass\n"


@contextlib.contextmanager
def busy_processes(n: int) -> Iterator[None]:
    procs = [subprocess.Popen([sys.executable, "-c", BUSY]) for _ in range(n)]
    time.sleep(0.5)
    try:
        yield
    finally:
        for p in procs:
            p.kill()
        for p in procs:
            p.wait()


def _spin(seconds: float) -> int:
    t = time.time()
    n = 0
    while time.time() - t < seconds:
        n += 1
    return n


@contextlib.contextmanager
def dask_workers(n: int) -> Iterator[None]:
    from dask.distributed import Client, LocalCluster

    # silence_logs: the workers killed while busy at the end log warnings about it, by design here
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        futures = [client.submit(_spin, 600, pure=False) for _ in range(n)]
        time.sleep(1.0)
        try:
            yield
        finally:
            client.cancel(futures)


def loaded_rows(robot_name: str, robot, link: str, pin_one, to_pin, quick: bool, interleave, rows: list,
                notes: list) -> None:
    cores = available_cores()
    engine = kinetree.compile(robot, link)  # every core, as robot.fk
    one_thread = kinetree.compile(robot, link, threads=1)
    J = np.empty((100_000, 6, robot.dof))
    rng = np.random.default_rng(5)
    sizes = (2048, 10_000) if quick else (2048, 10_000, 100_000)
    qs = {B: robot.random_configuration(rng, (B,)) for B in sizes}
    outs = {B: np.empty((B, 4, 4)) for B in sizes}
    pins = {B: to_pin(qs[B][:500]) for B in sizes}
    backgrounds = {"idle": contextlib.nullcontext, f"{cores} busy processes": lambda: busy_processes(cores),
                   "2 Dask workers, busy": lambda: dask_workers(2)}
    for label, background in backgrounds.items():
        try:
            with background():
                for B in sizes:
                    q, out = qs[B], outs[B]
                    fns = {"threads": lambda q=q, o=out: engine.fk(q, o), "one": lambda q=q, o=out: one_thread.fk(q, o),
                           "ref": lambda q=q: robot.fk(q, link, method="reference"),
                           "pin": lambda qps=pins[B]: [pin_one(x) for x in qps]}
                    t = interleave(fns, 5 if quick else 15, 1 if B >= 10_000 else 5)
                    what = f"B={B}, one link, {label}"
                    rows.append((robot_name, what + ": engine (all cores) vs 1 thread", t["threads"] / B,
                                 t["one"] / B, "kinetree threads=1"))
                    rows.append((robot_name, what + ": engine vs numpy reference", t["threads"] / B, t["ref"] / B,
                                 "kinetree reference"))
                    rows.append((robot_name, what + ": engine vs Pinocchio loop", t["threads"] / B,
                                 t["pin"] / len(pins[B]), "pin loop fk+1 frame"))
                q = qs[sizes[-1]][:len(J)]
                J_q = J[:len(q)]
                t = interleave({"threads": lambda q=q, o=J_q: engine.jacobian(q, out=o),
                                "one": lambda q=q, o=J_q: one_thread.jacobian(q, out=o)}, 5 if quick else 15, 1)
                rows.append((robot_name, f"Jacobian B={len(q)}, {label}: engine (all cores) vs 1 thread",
                             t["threads"] / len(q), t["one"] / len(q), "kinetree threads=1"))
        except Exception as e:  # noqa: BLE001 - e.g. Dask not installed
            notes.append(f"{robot_name}: background {label!r} not measured: {type(e).__name__}: {str(e)[:120]}")
