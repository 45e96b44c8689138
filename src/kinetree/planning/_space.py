"""The space a planner searches: the robot's scalar coordinates that may move, their limits and metric.

A :class:`Space` picks the coordinates of the revolute, continuous and prismatic joints (mimic joints follow
their leaders, so they have none of their own; fixed joints have none); ``joints`` narrows them to a group
(the others stay as ``base``, the start's values). Planar, floating and spherical joints are never planned:
they stay at ``base``. A continuous joint's difference is taken the short way round, in (−π, π]; every other
coordinate moves within its limits. Distances are Euclidean over the planned coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from kinetree._errors import KinetreeError, did_you_mean

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["Space"]

_PLANNED = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True, eq=False)
class Space:
    """``index (n,)``: the planned coordinates (into q); ``wrap (n,)``: which are continuous; ``lower``,
    ``upper (n,)``: their bounds (a continuous joint's: ±π, for sampling); ``base (nq,)``: every
    coordinate's value off the plan; ``names``: the planned joints."""

    robot: Robot | None  # None: a box of limits (a validity callable)
    index: np.ndarray
    wrap: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    base: np.ndarray
    names: tuple[str, ...]

    @classmethod
    def of(cls, robot: Robot, base: np.ndarray, joints: Sequence[str] | None = None) -> Space:
        """The planned coordinates of ``robot`` (those of ``joints`` only, when given), the rest at ``base``."""
        by_name = {j.name: j for j in robot.joints}
        planned = [(j, c) for j, c in zip(robot.joints, robot.coordinates)
                   if c.nq == 1 and c.leader == j.name and j.type.value in _PLANNED]
        if joints is not None:
            names = [j.name for j, _ in planned]
            for name in joints:
                if name not in names:
                    why = ("does not move on its own (fixed, mimic, planar or floating)" if name in by_name
                           else "is not a joint of the robot")
                    raise KinetreeError(f"joint {name!r} {why}; the joints that can be planned: "
                                        + ", ".join(names) + did_you_mean(name, names))
            planned = [(j, c) for j, c in planned if j.name in set(joints)]
        index = np.array([c.start for _, c in planned], dtype=np.int64)
        wrap = np.array([j.type.value == "continuous" for j, _ in planned], dtype=bool)
        lower, upper = robot.lower_limits[index].copy(), robot.upper_limits[index].copy()
        lower[wrap], upper[wrap] = -np.pi, np.pi
        bad = ~(np.isfinite(lower) & np.isfinite(upper))
        if bad.any():
            name = planned[int(np.flatnonzero(bad)[0])][0].name
            raise KinetreeError(f"joint {name!r} has no finite limits: a planner samples within limits; give it "
                                "<limit lower= upper=> (or make it continuous)")
        for a in (index, wrap, lower, upper):
            a.setflags(write=False)
        base = np.array(base, dtype=float)
        base.setflags(write=False)
        return cls(robot, index, wrap, lower, upper, base, tuple(j.name for j, _ in planned))

    @classmethod
    def box(cls, lower: Any, upper: Any) -> Space:
        """A space of no robot: the box ``[lower, upper]`` (``(n,)`` each, finite, lower ≤ upper)."""
        lower, upper = (np.array(a, dtype=float).reshape(-1) for a in (lower, upper))
        if lower.shape != upper.shape or not len(lower) or not np.all(np.isfinite(lower) & np.isfinite(upper)) \
                or np.any(lower > upper):
            raise KinetreeError(f"limits must be (lower, upper), two arrays of the same length n ≥ 1, finite, lower ≤ "
                                f"upper; got shapes {lower.shape} and {upper.shape}")
        for a in (lower, upper):
            a.setflags(write=False)
        index = np.arange(len(lower))
        wrap = np.zeros(len(lower), dtype=bool)
        base = np.zeros(len(lower))
        for a in (index, wrap, base):
            a.setflags(write=False)
        return cls(None, index, wrap, lower, upper, base, tuple(f"q[{k}]" for k in range(len(lower))))

    @property
    def n(self) -> int:
        return len(self.index)

    def full(self, x: np.ndarray) -> np.ndarray:
        """``(*batch, nq)``: the robot's configurations for planned values ``x (*batch, n)``."""
        x = np.asarray(x, dtype=float)
        q = np.broadcast_to(self.base, x.shape[:-1] + self.base.shape).copy()
        q[..., self.index] = x
        return q

    def planned(self, q: np.ndarray) -> np.ndarray:
        """``(*batch, n)``: the planned coordinates of configurations ``q (*batch, nq)``."""
        return np.asarray(q, dtype=float)[..., self.index]

    def delta(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``b − a`` (broadcast), continuous coordinates the short way round (in (−π, π])."""
        d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
        if self.wrap.any():
            w = d[..., self.wrap]
            d[..., self.wrap] = w - 2 * np.pi * np.ceil((w - np.pi) / (2 * np.pi))
        return d

    def distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.linalg.norm(self.delta(a, b), axis=-1)

    def sample(self, rng: np.random.Generator, count: int) -> np.ndarray:
        """``(count, n)`` uniform within the bounds."""
        return rng.uniform(self.lower, self.upper, size=(count, self.n))

    def outside(self, x: np.ndarray) -> str:
        """Why ``x (n,)`` is outside the limits ("" when it is not): the joint, its value and its limits."""
        x = np.asarray(x, dtype=float)
        limited = ~self.wrap
        for k in np.flatnonzero(limited & ((x < self.lower - 1e-12) | (x > self.upper + 1e-12))):
            return (f"joint {self.names[k]!r} at {x[k]:.6g} is outside its limits "
                    f"[{self.lower[k]:.6g}, {self.upper[k]:.6g}]")
        if not np.all(np.isfinite(x)):
            return f"joint {self.names[int(np.flatnonzero(~np.isfinite(x))[0])]!r} is not a finite number"
        return ""
