"""Scale-out on Dask: the workspace chunks as tasks on a local or remote ``distributed`` cluster.

Each task computes the exact stats of samples ``[start, stop)`` (the stream does not depend on the
chunking, see ``_sampling``); results are merged in this process as they arrive (min, max, integer counts,
set union: exact and order-independent), with at most a few tasks per worker in flight so memory stays
flat. Needs the ``dask`` extra (``dask[distributed]``).
"""

from __future__ import annotations

import contextlib
from typing import Any, Callable, Iterator

from kinetree._errors import KinetreeError, require
from kinetree.spaces._occupancy import ChunkStats
from kinetree.spaces._sampling import BLOCK, chunk_ranges

__all__ = ["DASK_THRESHOLD", "DaskError", "dask_client", "run_on_dask"]

#: Sample counts from which ``kinetree workspace`` uses a local Dask cluster unless told otherwise.
DASK_THRESHOLD = 20_000_000


class DaskError(KinetreeError):
    """A Dask scheduler that cannot be reached or a cluster that cannot be started."""


@contextlib.contextmanager
def dask_client(scheduler: str | None = None, workers: int | None = None, *, processes: bool = True,
                timeout: float = 30.0) -> Iterator[Any]:
    """A ``distributed.Client``: connected to ``scheduler`` (an address such as ``tcp://host:8786``), or on a
    new ``LocalCluster`` with ``workers`` workers (default: one per core) of one thread each, closed on exit."""
    distributed = require("running on Dask", "distributed", extra="dask")
    if scheduler is not None:
        try:
            client = distributed.Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError, ValueError) as e:
            raise DaskError(f"cannot connect to the Dask scheduler at {scheduler!r}: {e}") from None
        try:
            yield client
        finally:
            client.close()
        return
    if workers is not None and workers < 1:
        raise DaskError(f"a local Dask cluster needs at least 1 worker, got {workers}")
    try:
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=processes,
                                           dashboard_address=":0", silence_logs=50)
    except Exception as e:  # noqa: BLE001 - distributed raises many kinds
        raise DaskError(f"cannot start a local Dask cluster: {type(e).__name__}: {e}") from None
    try:
        with distributed.Client(cluster, timeout=timeout) as client:
            yield client
    finally:
        cluster.close()


def _workers(client: Any) -> int:
    try:
        return max(len(client.scheduler_info().get("workers", {})), 1)
    except Exception:  # noqa: BLE001 - a scheduler that cannot say counts as one worker
        return 1


def run_on_dask(client: Any, chunk: Callable[[Any, int, int], ChunkStats], spec: Any, samples: int,
                chunk_size: int | None, progress: Any) -> ChunkStats:
    """Merged :class:`ChunkStats` of ``chunk(spec, start, stop)`` over samples ``[0, samples)``, computed on
    ``client``'s workers (``chunk`` a module-level function, so the workers unpickle it by name)."""
    distributed = require("running on Dask", "distributed", extra="dask")

    n_workers = _workers(client)
    if chunk_size is None:  # a whole number of blocks, ~8 tasks per worker, at most 4 blocks each
        chunk_size = BLOCK * min(max(samples // (8 * n_workers * BLOCK), 1), 4)
    ranges = iter(chunk_ranges(samples, chunk_size))
    [spec_future] = client.scatter([spec], broadcast=True)
    window = 2 * n_workers + 2
    sizes: dict[Any, int] = {}

    def submit() -> Any:
        start, stop = next(ranges)
        future = client.submit(chunk, spec_future, start, stop, pure=False)
        sizes[future] = stop - start
        return future

    pending = []
    for _ in range(window):
        try:
            pending.append(submit())
        except StopIteration:
            break
    stats = ChunkStats()
    done = distributed.as_completed(pending)
    for future in done:
        stats.add(future.result())
        progress.advance(sizes.pop(future))
        future.release()
        try:
            done.add(submit())
        except StopIteration:
            pass
    return stats
