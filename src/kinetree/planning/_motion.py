"""How far any point of the robot's collision geometry can move along a straight segment in joint space.

For a link L and a planned coordinate c, ``bound[L, c]`` is an upper bound, over every configuration, of how
fast any point of L's collision shapes moves per unit of c: Σ over the joints k that c drives (c's own, and the
mimic joints that follow it, by |multiplier|) on L's chain of
- a prismatic k: 1 (a unit axis moves every point of L by the joint's travel);
- a revolute or continuous k: the largest distance from k's axis to a point of L, bounded by the lengths along
  the chain from k's origin to L's origin (each later joint's offset, a later prismatic joint's largest travel)
  plus the reach of L's shapes from L's origin.
Along a straight segment x(t) = a + t Δ, each point of L then moves at most ``bound[L] · |Δ|`` (the velocity of
a point is Σ_k q̇_k ω_k × (p − o_k) for revolute k and Σ q̇_k u_k for prismatic k), whatever the configuration:
:func:`displacement` of an edge is the largest over the links.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["displacement", "motion_bounds"]


def _reach(checker: Any) -> dict[str, float]:
    """Each link's farthest collision-shape point from its origin (links without shapes: absent)."""
    out: dict[str, float] = {}
    for s in checker.shapes:
        r = float(np.linalg.norm(s.center)) + float(s.radius)
        out[s.owner] = max(out.get(s.owner, 0.0), r)
    return out


def _offset(j: Any, c: Any, robot: Robot, space: Any) -> float:
    """How far joint ``j``'s child frame can be from its parent's origin (a prismatic joint's largest travel
    added; a planar or floating joint's translation at the start)."""
    extra = 0.0
    if j.type.value == "prismatic" and c.nq:
        q = c.multiplier * np.array([robot.lower_limits[c.start], robot.upper_limits[c.start]]) + c.offset
        extra = float(np.max(np.abs(q))) if np.all(np.isfinite(q)) else np.inf
    elif j.type.value in ("planar", "floating") and c.nq:
        n_trans = 2 if j.type.value == "planar" else 3
        extra = float(np.linalg.norm(space.base[c.start:c.start + n_trans]))
    return float(np.linalg.norm(j.T_parent_joint[:3, 3])) + extra


def motion_bounds(space: Any, checker: Any) -> np.ndarray:
    """``(n_links_with_shapes, n)``: the per-unit motion bound of every link that has collision shapes, for
    each planned coordinate of ``space`` (module docstring)."""
    robot = space.robot
    coord = {c.name: c for c in robot.coordinates}
    column = {int(start): k for k, start in enumerate(space.index)}
    offset: dict[str, float] = {}  # each joint's, computed once
    rows = []
    for link, reach in _reach(checker).items():
        chain = []  # the joints from the root to link, root first
        joint = robot.parent_joint(link)
        while joint is not None:
            chain.append(joint)
            joint = robot.parent_joint(joint.parent)
        chain.reverse()
        for j in chain:
            if j.name not in offset:
                offset[j.name] = _offset(j, coord[j.name], robot, space)
        offsets = [offset[j.name] for j in chain]
        row = np.zeros(space.n)
        for i, j in enumerate(chain):
            c = coord[j.name]
            k = column.get(int(c.start)) if c.nq == 1 else None
            if k is None or j.type.value not in ("revolute", "continuous", "prismatic"):
                continue
            if j.type.value == "prismatic":
                rate = 1.0
            else:
                rate = sum(offsets[i + 1:]) + reach
            row[k] += abs(c.multiplier) * rate
        rows.append(row)
    out = np.array(rows).reshape(-1, space.n)
    out.setflags(write=False)
    return out


def displacement(bounds: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """``(*batch,)``: the most any point of the robot's geometry moves along the segments ``delta (*batch, n)``."""
    if not len(bounds):
        return np.zeros(np.shape(delta)[:-1])
    return (np.abs(np.asarray(delta)) @ bounds.T).max(axis=-1)

