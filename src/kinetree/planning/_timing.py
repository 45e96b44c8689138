"""Time-optimal timing of a planned path with toppra (the ``planning`` extra), its geometry unchanged.

Each straight segment of the path is timed on its own, at rest at both ends (so the robot follows exactly the
segments the planner proved free; a spline through the waypoints would cut corners), by TOPP-RA (Pham & Pham
2018) within each planned joint's velocity limit (the URDF's ``<limit velocity=>``, or ``velocity``) and the
given ``acceleration`` limits; the segments are then joined end to end.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError, require

__all__ = ["Trajectory", "time_parametrize"]


@dataclass(frozen=True)
class Trajectory:
    """``times (N,)`` seconds from 0 to ``duration``; ``positions``, ``velocities``, ``accelerations``
    ``(N, nq)`` at those times (the coordinates not planned constant, their rates 0)."""

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.times[-1]) if len(self.times) else 0.0

    def at(self, t: float) -> np.ndarray:
        """``(nq,)``: the position at time ``t`` (linear between samples, clamped to [0, duration])."""
        t = float(np.clip(t, 0.0, self.duration))
        return np.array([np.interp(t, self.times, self.positions[:, k]) for k in range(self.positions.shape[1])])


def _limits(value: Any, n: int, name: str) -> np.ndarray:
    try:
        v = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy() if np.ndim(value) <= 1 else None
    except (TypeError, ValueError):
        v = None
    if v is None or v.shape != (n,) or not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise ConfigurationError(f"{name} must be a positive number or {n} positive numbers (one per planned joint), "
                                 f"got {value!r}")
    return v


def time_parametrize(path: np.ndarray, index: np.ndarray, velocity: Any, acceleration: Any,
                     dt: float = 0.01) -> Trajectory:
    """Time ``path (K, nq)`` over its coordinates ``index`` (module docstring); samples every ``dt`` seconds
    within each segment, and at its ends."""
    ta = require("timing a path", "toppra", extra="planning")
    from toppra import algorithm, constraint

    ta.setup_logging("WARNING")
    n = len(index)
    v, a = _limits(velocity, n, "velocity"), _limits(acceleration, n, "acceleration")
    if not (np.isfinite(dt) and dt > 0):
        raise ConfigurationError(f"dt must be a positive number of seconds, got {dt!r}")
    path = np.asarray(path, dtype=float)
    constraints = [constraint.JointVelocityConstraint(np.column_stack([-v, v])),
                   constraint.JointAccelerationConstraint(np.column_stack([-a, a]))]
    times, pos, vel, acc = [np.zeros(1)], [path[:1]], [np.zeros((1, path.shape[1]))], [np.zeros((1, path.shape[1]))]
    t_end = 0.0
    for p, q in zip(path[:-1], path[1:]):
        if np.array_equal(p[index], q[index]):
            continue
        segment = ta.SplineInterpolator([0.0, 1.0], np.array([p[index], q[index]]))  # a straight line
        timed = algorithm.TOPPRA(constraints, segment, parametrizer="ParametrizeConstAccel").compute_trajectory(0, 0)
        if timed is None:
            raise ConfigurationError("toppra found no timing for a segment (limits too tight?)")
        steps = max(1, int(np.ceil(timed.duration / dt)))
        t = np.linspace(0.0, timed.duration, steps + 1)[1:]
        x = np.broadcast_to(p, (len(t), len(p))).copy()
        x[:, index] = timed(t)
        x[-1] = q  # the waypoint exactly
        dx, ddx = np.zeros_like(x), np.zeros_like(x)
        dx[:, index], ddx[:, index] = timed(t, 1), timed(t, 2)
        times.append(t_end + t)
        pos.append(x)
        vel.append(dx)
        acc.append(ddx)
        t_end += float(timed.duration)
    out = [np.concatenate(a) for a in (times, pos, vel, acc)]
    for array in out:
        array.setflags(write=False)
    return Trajectory(*out)
