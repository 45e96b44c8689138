"""Goals given as a pose: collision-free IK solutions, the nearest to the start first.

``pose_goals(validity, space, start, T, link, count)`` asks :class:`kinetree.ik.Solver` for up to ``count``
solutions of ``link`` at ``T_root_link (4, 4)`` (each from its own seed stream), keeps those that converged,
lie within the planned joints' limits and are free by the checker, takes the start's values for every
coordinate not planned, drops repeats (within 1e-6), and orders them by distance from the start.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError

__all__ = ["pose_goals"]


def pose_goals(validity: Any, space: Any, start: np.ndarray, T: Any, link: str | None, count: int = 16,
               rng_key: int = 0) -> list[np.ndarray]:
    """``[(nq,), …]``: goal configurations for ``link`` at pose ``T`` (module docstring)."""
    from kinetree.ik import Solver

    if link is None:
        raise ConfigurationError("a goal given as a pose T_root_link (4, 4) needs link=, the link to put there")
    robot = space.robot
    if robot is None:
        raise ConfigurationError("a goal given as a pose needs a kinetree.collision.Checker (a robot), not a callable")
    T = np.asarray(T, dtype=float)
    solver = Solver(robot, link)
    found: list[np.ndarray] = []
    for k in range(count):
        result = solver.solve(T, rng=rng_key * 1_000_003 + k)
        if not bool(result.converged):
            continue
        q = np.array(start, dtype=float)
        q[space.index] = np.asarray(result.q)[space.index]
        x = space.planned(q)
        if space.outside(x) or any(np.allclose(x, space.planned(g), atol=1e-6) for g in found):
            continue
        if validity.free(x[None])[0]:
            found.append(q)
    x0 = space.planned(start)
    found.sort(key=lambda g: float(space.distance(x0, space.planned(g))))
    return found
