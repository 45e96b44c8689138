"""Shorter, smoother paths: random shortcuts, a smoothing pass, and resampling to a largest step.

Each works on planned states ``(k, n)`` with a :class:`Validity` and keeps the ends exactly. A shortcut joins two
random waypoints ``i < j − 1`` by a straight edge when that edge is valid, dropping the waypoints between; the
smoothing pass moves each interior waypoint half-way towards the middle of its neighbours when both its new
edges are valid (and the path is no longer); :func:`resample` cuts every edge into equal steps of at most
``max_step`` (max norm over the planned coordinates, continuous joints the short way round).
"""

from __future__ import annotations

import time

import numpy as np

from kinetree.planning._space import Space
from kinetree.planning._validity import Validity

__all__ = ["length", "resample_states", "shortcut_states", "smooth_states"]


def length(validity: Validity, path: np.ndarray) -> float:
    """The path's length: the sum of its edges' Euclidean lengths over the planned coordinates."""
    if len(path) < 2:
        return 0.0
    return float(np.sum(validity.space.distance(path[:-1], path[1:])))


def _radii(path: np.ndarray, i: int, j: int, ends: tuple[float, float]) -> tuple[float, float]:
    return (ends[0] if i == 0 else 0.0), (ends[1] if j == len(path) - 1 else 0.0)


def shortcut_states(validity: Validity, path: np.ndarray, rng: np.random.Generator, max_iterations: int,
                    ends: tuple[float, float] = (0.0, 0.0), deadline: float = np.inf) -> np.ndarray:
    """Random shortcuts (module docstring); ``ends``: the radii known free about the start and the goal; none
    begun after ``deadline`` (``time.perf_counter``)."""
    path = np.array(path, dtype=float)
    refused: set[tuple[bytes, bytes]] = set()  # edges found not valid: never asked again
    for _ in range(max_iterations):
        k = len(path)
        if k < 3 or len(refused) >= (k - 1) * (k - 2) // 2 or time.perf_counter() > deadline:
            break  # no waypoint left to drop, or every shortcut of this path already refused
        i, j = sorted(rng.choice(k, size=2, replace=False))
        key = (path[i].tobytes(), path[j].tobytes())
        if j - i < 2 or key in refused:
            continue
        if validity.edge(path[i], path[j], *_radii(path, i, j, ends)):
            path = np.concatenate([path[: i + 1], path[j:]])
            kept = {w.tobytes() for w in path}
            refused = {r for r in refused if r[0] in kept and r[1] in kept}  # the pairs still on the path
        else:
            refused.add(key)
    return path


def smooth_states(validity: Validity, path: np.ndarray, passes: int = 3,
                  ends: tuple[float, float] = (0.0, 0.0), deadline: float = np.inf) -> np.ndarray:
    """The smoothing pass (module docstring), ``passes`` times over the interior waypoints, no waypoint
    moved after ``deadline``."""
    path = np.array(path, dtype=float)
    space = validity.space
    for _ in range(passes):
        moved = False
        for k in range(1, len(path) - 1):
            if time.perf_counter() > deadline:
                return path
            a, b, c = path[k - 1], path[k], path[k + 1]
            middle = a + space.delta(a, c) / 2
            new = b + space.delta(b, middle) / 2
            before = space.distance(a, b) + space.distance(b, c)
            if space.distance(a, new) + space.distance(new, c) >= before - 1e-12:
                continue
            r0, _ = _radii(path, k - 1, k, ends)
            _, r1 = _radii(path, k, k + 1, ends)
            if validity.edge(a, new, r0, 0.0) and validity.edge(new, c, 0.0, r1):
                path[k], moved = new, True
        if not moved:
            break
    return path


def resample_states(space: Space, path: np.ndarray, max_step: float | None) -> np.ndarray:
    """Every edge cut into equal steps of at most ``max_step`` (max norm over ``space``'s coordinates,
    continuous joints the short way round; None: as they are); the waypoints kept."""
    if max_step is None or len(path) < 2:
        return np.array(path, dtype=float)
    out = [path[:1]]
    for a, b in zip(path[:-1], path[1:]):
        d = space.delta(a, b)
        steps = max(1, int(np.ceil(np.max(np.abs(d)) / max_step - 1e-12)))
        t = np.arange(1, steps + 1)[:, None] / steps
        segment = a + t * d
        segment[-1] = b  # the waypoint exactly
        out.append(segment)
    return np.concatenate(out)
