"""The array form of a robot: every joint of the tree as rows of named, shape-documented arrays.

``Robot.arrays`` builds it once. The reference FK, the Jacobian, the compiled plan, the code generator
and every compiled kernel read only this (never a joint's attributes): one description, one place.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any, Protocol, Sequence

import numpy as np

from kinetree._errors import NameNotFoundError
from kinetree.joints import Joint, MotionKind, planar_basis
from kinetree.joints._types import aligned_axis

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["KinematicArrays", "RobotLike"]


@dataclass(frozen=True, eq=False)
class KinematicArrays:
    """A robot's joints in topological order as arrays (n joints, n + 1 links); joint i moves link i + 1.

    Every array is read-only. ``q`` layout and conventions: docs/conventions.md.
    """

    #: the robot's name (for messages)
    name: str
    #: ``(n + 1,)`` link names, topological order, root first
    link_names: tuple[str, ...]
    #: ``(n,)`` every joint's name, fixed and mimic joints included
    joint_names: tuple[str, ...]
    #: joints that own coordinates, in q order
    actuated_joint_names: tuple[str, ...]
    #: length of q
    nq: int
    #: length of a velocity vector (the robot's degrees of freedom, columns of a Jacobian)
    nv: int
    #: ``(n,)`` int64, index into ``link_names`` of joint i's parent link (always ≤ i)
    parent_indices: np.ndarray
    #: ``(n, 4, 4)`` the joint origins ``T_parent_joint``
    T_parent_joint: np.ndarray
    #: ``(n,)`` int64 :class:`MotionKind` codes (continuous joints are ``REVOLUTE``)
    kind: np.ndarray
    #: ``(n, 3)`` unit axes in the joint frame (a planar joint's normal; fixed/floating: as given)
    axis: np.ndarray
    #: ``(n,)`` int64, k for an axis exactly along ±e_k, −1 for any other axis
    axis_index: np.ndarray
    #: ``(n,)`` the sign of an aligned axis (±1; 1 where ``axis_index`` is −1)
    axis_sign: np.ndarray
    #: ``(n,)`` int64, first coordinate the joint reads in q (its resolved leader's for a mimic joint)
    q_start: np.ndarray
    #: ``(n,)`` int64, coordinates the joint's motion takes (0, 1, 3 or 7; a mimic joint reads 1)
    q_count: np.ndarray
    #: ``(n,)`` int64, first velocity coordinate (Jacobian column) of the joint or its leader; −1: fixed
    v_start: np.ndarray
    #: ``(n,)`` the joint's value is ``multiplier · q[q_start:…] + offset`` (1 and 0 unless mimic)
    multiplier: np.ndarray
    #: ``(n,)`` see ``multiplier``
    offset: np.ndarray
    #: ``(n, 3)`` a planar joint's in-plane basis e1 (zero for other joints)
    planar_e1: np.ndarray
    #: ``(n, 3)`` a planar joint's in-plane basis e2 = axis × e1 (zero for other joints)
    planar_e2: np.ndarray

    def __post_init__(self) -> None:
        for value in vars(self).values():  # read-only, also after unpickling
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    def __reduce__(self) -> tuple:
        return (type(self), tuple(getattr(self, f.name) for f in fields(self)))

    @classmethod
    def build(cls, name: str, link_names: Sequence[str], joints: Sequence[Joint], parent: Sequence[int],
              coordinates: Sequence[Any]) -> KinematicArrays:
        """From joints in topological order: ``parent[i]`` the link index of joint i's parent and
        ``coordinates[i]`` where it reads its value (``start``, ``nq``, ``multiplier``, ``offset``,
        ``leader``: ``Robot.coordinates``, mimic chains resolved)."""
        n = len(joints)
        v_of: dict[str, int] = {}
        nv = 0
        for j in joints:
            if j.nq:
                v_of[j.name] = nv
                nv += j.type.dof
        T = np.empty((n, 4, 4))
        axis, e1, e2 = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
        kind, axis_index = np.empty(n, np.int64), np.full(n, -1, np.int64)
        axis_sign = np.ones(n)
        for i, j in enumerate(joints):
            T[i] = j.T_parent_joint
            axis[i] = j.axis
            kind[i] = j.type.motion_kind
            aligned = aligned_axis(j.axis)
            if aligned is not None:
                axis_index[i], axis_sign[i] = aligned
            if kind[i] == MotionKind.PLANAR:
                e1[i], e2[i] = planar_basis(axis[i])
        start = np.array([c.start for c in coordinates], np.int64).reshape(n)
        count = np.array([c.nq for c in coordinates], np.int64).reshape(n)
        v_start = np.array([v_of.get(c.leader, -1) if k != MotionKind.FIXED else -1
                            for c, k in zip(coordinates, kind)], np.int64).reshape(n)
        return cls(name, tuple(link_names), tuple(j.name for j in joints),
                   tuple(j.name for j in joints if j.nq), sum(j.nq for j in joints), nv,
                   np.array(parent, np.int64).reshape(n), T, kind, axis,
                   axis_index, axis_sign, start, count, v_start,
                   np.array([c.multiplier for c in coordinates], float).reshape(n),
                   np.array([c.offset for c in coordinates], float).reshape(n), e1, e2)

    @property
    def n_joints(self) -> int:
        """Number of joints n (fixed and mimic included)."""
        return len(self.joint_names)

    @property
    def n_links(self) -> int:
        """Number of links, n + 1."""
        return len(self.link_names)

    def path_to(self, link_index: int) -> tuple[int, ...]:
        """Joint indices from the root down to link ``link_index``, root first."""
        path = []
        i = link_index
        while i > 0:
            path.append(i - 1)
            i = int(self.parent_indices[i - 1])
        return tuple(reversed(path))

    @property
    def length_scale(self) -> float:
        """A length that does not depend on the configuration: the sum of the joint origins' offsets (the
        reach of an arm of revolute joints), or 1 m for a robot without offsets."""
        size = float(np.sum(np.linalg.norm(self.T_parent_joint[:, :3, 3], axis=-1)))
        return size if size > 0.0 else 1.0

    def link_index(self, name: str) -> int:
        """Index of link ``name`` in ``link_names``; the error lists the links that exist."""
        try:
            return self.link_names.index(name)
        except ValueError:
            raise NameNotFoundError("link", name, self.link_names) from None

    def aligned(self, i: int) -> tuple[int, float] | None:
        """``(k, sign)`` of joint i's axis when it lies along ±e_k, else None."""
        k = int(self.axis_index[i])
        return None if k < 0 else (k, float(self.axis_sign[i]))

    def basis(self, i: int) -> tuple[np.ndarray, np.ndarray] | None:
        """Joint i's planar basis (e1, e2), None unless it is planar."""
        return (self.planar_e1[i], self.planar_e2[i]) if self.kind[i] == MotionKind.PLANAR else None


class RobotLike(Protocol):
    """A robot as the engine reads it: a :class:`kinetree.Robot` (the engine sits below the model, so it names
    what it uses rather than the class)."""

    @property
    def arrays(self) -> KinematicArrays: ...

    @property
    def dof(self) -> int: ...

    def check_configuration(self, q: ArrayLike) -> np.ndarray: ...
