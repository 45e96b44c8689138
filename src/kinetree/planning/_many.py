"""Many problems at once: ``plan_many`` on this machine's cores (threads: the checks release the GIL), or on
a Dask cluster (``client=``, a ``distributed.Client``; the validity is sent once), as the workspace scales out.

Problem ``i`` is planned with its own random stream, ``SeedSequence(rng, spawn_key=(i,))``: its result depends
on the validity, the problem, the options, ``rng`` and ``i`` only — not on the thread or worker that ran it,
nor on how many there are.
"""

from __future__ import annotations

import concurrent.futures
import os
from typing import Any, Sequence

import numpy as np

from kinetree._errors import ConfigurationError

__all__ = ["plan_many"]


def _one(validity: Any, start: Any, goal: Any, key: int, index: int, options: dict) -> Any:
    from kinetree.planning._plan import plan

    rng = np.random.default_rng(np.random.SeedSequence(key, spawn_key=(index,)))
    return plan(validity, start, goal, rng=rng, **options)


def plan_many(validity: Any, problems: Sequence[tuple[Any, Any]], *, threads: int | None = None, client: Any = None,
              rng: int = 0, **options: Any) -> list[Any]:
    """Many planning problems at once, on this process's threads or on a Dask cluster (module docstring).

    Args:
        validity: as :func:`plan`'s.
        problems: ``(start, goal)`` pairs.
        threads: at most this many problems at once here (default: the cores this process may use).
        client: a ``distributed.Client`` to run them on instead.
        rng: a non-negative int key: problem k's stream is spawned from it, so a result does not depend on
            how the problems are spread.
        options: as :func:`plan`'s (``time_limit`` per problem).

    Returns:
        A :class:`PlanResult` per problem, in order.

    Raises:
        ConfigurationError: a bad ``rng`` or ``threads``, or what :func:`plan` raises.
    """
    if isinstance(rng, bool) or not isinstance(rng, (int, np.integer)) or rng < 0:
        raise ConfigurationError(f"plan_many's rng must be a non-negative int key (each problem spawns its own "
                                 f"stream from it), got {rng!r}")
    if "rng" in options:
        raise ConfigurationError("give plan_many one rng key, not a per-problem rng")
    problems = [tuple(p) for p in problems]
    if any(len(p) != 2 for p in problems):
        raise ConfigurationError("problems are (start, goal) pairs")
    if client is not None:
        remote = client.scatter(validity, broadcast=True)
        futures = [client.submit(_one, remote, s, g, int(rng), i, options, pure=False)
                   for i, (s, g) in enumerate(problems)]
        return client.gather(futures)
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or threads < 1):
        raise ConfigurationError(f"threads must be a positive integer or None, got {threads!r}")
    n = threads or (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, min(n, len(problems) or 1))) as pool:
        return list(pool.map(lambda ip: _one(validity, ip[1][0], ip[1][1], int(rng), ip[0], options),
                             enumerate(problems)))
