"""Joint types, their coordinates and the motion each one allows.

A joint's pose is ``T_parent_child(q) = T_parent_joint @ M(q)``: a constant origin, then the motion
``M`` in the joint frame. Coordinate layouts per type are documented in docs/conventions.md.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from kinetree._errors import ConfigurationError, ModelError, did_you_mean
from kinetree.spatial import axis_angle_to_matrix, quat_xyzw_to_matrix

__all__ = ["Joint", "JointType", "Limits", "Mimic", "MotionKind", "aligned_axis", "motion_matrix",
           "planar_basis"]


class MotionKind(enum.IntEnum):
    """The motion ``M(q)`` a joint allows, as the integer code of the array form (continuous = revolute)."""

    FIXED = 0
    REVOLUTE = 1
    PRISMATIC = 2
    PLANAR = 3
    FLOATING = 4


class JointType(enum.Enum):
    """The URDF joint types. ``nq`` counts coordinates, ``dof`` degrees of freedom."""

    FIXED = "fixed"
    REVOLUTE = "revolute"
    CONTINUOUS = "continuous"
    PRISMATIC = "prismatic"
    PLANAR = "planar"
    FLOATING = "floating"

    @property
    def nq(self) -> int:
        """Number of configuration coordinates: 0, 1, 1, 1, 3 (u, v, θ), 7 (xyz + quaternion xyzw)."""
        return _NQ[self._value_]

    @property
    def dof(self) -> int:
        """Degrees of freedom: 0, 1, 1, 1, 3, 6."""
        return _DOF[self._value_]

    @property
    def motion_kind(self) -> MotionKind:
        """The motion this type allows (continuous and revolute joints share ``MotionKind.REVOLUTE``)."""
        return _MOTION_KIND[self._value_]

    @property
    def uses_axis(self) -> bool:
        """Revolute, continuous, prismatic and planar joints need an axis (planar: the normal)."""
        return self._value_ in _USES_AXIS

    @property
    def can_mimic(self) -> bool:
        """Only one-coordinate joints (revolute, continuous, prismatic) may follow another joint."""
        return _NQ[self._value_] == 1

    @classmethod
    def parse(cls, text: str) -> JointType:
        """The type named ``text``; the error lists the valid names."""
        try:
            return cls(text)
        except ValueError:
            valid = ", ".join(repr(t.value) for t in cls)
            raise ModelError(f"unknown joint type {text!r}; valid types are: {valid}"
                             + did_you_mean(text, [t.value for t in cls])) from None


# keyed by value: hashing a str is cheaper than hashing an enum member (Enum.__hash__ is Python code)
_NQ = {"fixed": 0, "revolute": 1, "continuous": 1, "prismatic": 1, "planar": 3, "floating": 7}
_DOF = {"fixed": 0, "revolute": 1, "continuous": 1, "prismatic": 1, "planar": 3, "floating": 6}
_USES_AXIS = frozenset(("revolute", "continuous", "prismatic", "planar"))
_MOTION_KIND = {"fixed": MotionKind.FIXED, "revolute": MotionKind.REVOLUTE, "continuous": MotionKind.REVOLUTE,
                "prismatic": MotionKind.PRISMATIC, "planar": MotionKind.PLANAR, "floating": MotionKind.FLOATING}


@dataclass(frozen=True)
class Limits:
    """Position limits of a one-coordinate joint (radians or metres), with effort and velocity."""

    lower: float = -math.inf
    upper: float = math.inf
    effort: float = 0.0
    velocity: float = 0.0

    def __post_init__(self) -> None:
        if math.isnan(self.lower) or math.isnan(self.upper):
            raise ModelError(f"joint limits must be numbers, got lower={self.lower}, upper={self.upper}")
        if self.lower > self.upper:
            raise ModelError(f"lower limit {self.lower} is greater than upper limit {self.upper}")


@dataclass(frozen=True)
class Mimic:
    """``q_follower = multiplier * q_leader + offset``; the leader may itself be a mimic joint."""

    joint: str
    multiplier: float = 1.0
    offset: float = 0.0


def planar_basis(axis: Sequence[float] | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """In-plane basis (e1, e2) of a planar joint with unit normal ``axis``, e1 × e2 = axis.

    Axis ±z → (±x, y), ±x → (±y, z), ±y → (±z, x). Any other axis: take the dominant component k
    with sign s, start from (s·e_{k+1}, e_{k+2}) (indices cyclic), project e1 onto the plane, and
    set e2 = axis × e1; this reduces exactly to the aligned rule and is continuous around it.
    """
    n = np.asarray(axis, dtype=float)
    k = int(np.argmax(np.abs(n)))
    s = 1.0 if n[k] > 0 else -1.0
    e1 = np.zeros(3)
    e1[(k + 1) % 3] = s
    e1 = e1 - np.dot(e1, n) * n
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    if np.count_nonzero(n) == 1:  # aligned: exact basis vectors, no rounding
        e1, e2 = np.round(e1), np.round(e2)
    return e1, e2


def aligned_axis(axis: Sequence[float]) -> tuple[int, float] | None:
    """``(k, sign)`` for a unit axis exactly along ``sign · e_k`` (k = 0, 1, 2 for x, y, z), else None."""
    x, y, z = axis
    if y == 0.0 and z == 0.0:
        return (0, x) if x != 0.0 else None
    if x == 0.0 and (y == 0.0 or z == 0.0):
        return (1, y) if z == 0.0 else (2, z)
    return None


_PLANAR = JointType.PLANAR


def _all_finite(values: list[float]) -> bool:
    total = sum(values)  # finite only if every value is (inf - inf is nan); else look at each one
    return total - total == 0.0 or all(map(math.isfinite, values))


@dataclass(frozen=True, eq=False)
class Joint:
    """One joint: ``T_parent_child(q) = T_parent_joint @ motion(q)``.

    ``axis`` is the unit axis in the joint frame (normalised once, here; fixed and floating joints
    ignore it, so there it may be zero); a prismatic joint moves
    exactly ``q`` metres along it, a revolute joint turns ``q`` radians about it (right-handed).
    ``limits`` is None where there are none (fixed, planar, floating); a continuous joint may
    carry effort and velocity with infinite position limits.
    """

    name: str
    type: JointType
    parent: str
    child: str
    T_parent_joint: np.ndarray = field(default_factory=lambda: np.eye(4))
    axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    limits: Limits | None = None
    mimic: Mimic | None = None

    def __post_init__(self) -> None:
        # This runs for every joint of every model loaded: plain Python on the few numbers, one copy of T.
        T = np.array(self.T_parent_joint, dtype=float)  # a copy, frozen below
        if T.shape != (4, 4) or not _all_finite(T.ravel().tolist()):
            raise ModelError(f"joint {self.name!r}: origin must be a finite 4×4 transform, got shape {T.shape}")
        T.setflags(write=False)
        try:
            x, y, z = map(float, self.axis)
        except (TypeError, ValueError):  # not three numbers
            biggest = math.nan
        else:
            biggest = max(abs(x), abs(y), abs(z))
        if not math.isfinite(biggest) or (biggest == 0.0 and self.type.uses_axis):
            raise ModelError(f"joint {self.name!r}: axis must be a finite, non-zero 3-vector, got {self.axis!r}")
        if biggest > 0.0:
            if biggest != 1.0:  # no overflow or underflow in the norm (1e308, 1e-200 …)
                x, y, z = x / biggest, y / biggest, z / biggest
            norm = math.sqrt(sum((x * x, y * y, z * z)))  # sum(): the same rounding on every Python
            if norm != 1.0:
                x, y, z = x / norm, y / norm, z / norm
        axis = (x, y, z)
        # derived once, used by every motion() call
        a = np.array(axis)
        a.setflags(write=False)
        aligned = aligned_axis(axis)  # (k, sign) for an axis along ±e_k
        # frozen: the instance dict is filled directly (one call instead of one object.__setattr__ each)
        self.__dict__.update(T_parent_joint=T, axis=axis, _n=a, _aligned=aligned,
                             _basis=planar_basis(a) if self.type is _PLANAR else None)
        if self.mimic is not None and not self.type.can_mimic:
            raise ModelError(f"joint {self.name!r} of type {self.type.value!r} cannot mimic; "
                             "only revolute, continuous and prismatic joints can")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Joint):
            return NotImplemented
        return (self.name, self.type, self.parent, self.child, self.axis, self.limits, self.mimic) == (
            other.name, other.type, other.parent, other.child, other.axis, other.limits, other.mimic
        ) and bool(np.array_equal(self.T_parent_joint, other.T_parent_joint))

    def __hash__(self) -> int:
        return hash((self.name, self.type, self.parent, self.child))

    @property
    def nq(self) -> int:
        """Coordinates this joint owns in q: 0 for fixed and mimic joints."""
        return 0 if self.mimic is not None else self.type.nq

    def motion(self, q: np.ndarray) -> np.ndarray:
        """Motion ``M(q)`` in the joint frame, ``q: (*batch, type.nq) -> (*batch, 4, 4)``."""
        q = np.asarray(q, dtype=float)
        nq = self.type.nq
        if q.shape[-1:] != (nq,):
            raise ConfigurationError(f"joint {self.name!r} ({self.type.value}) takes {nq} coordinates, "
                                     f"got an array of shape {q.shape}")
        derived = self.__dict__  # set in __post_init__, outside the dataclass fields
        return motion_matrix(self.type.motion_kind, derived["_n"], derived["_aligned"], derived["_basis"], q, self.name)


def motion_matrix(kind: MotionKind, axis: np.ndarray, aligned: tuple[int, float] | None,
                  basis: tuple[np.ndarray, np.ndarray] | None, q: np.ndarray, name: str = "") -> np.ndarray:
    """``M(q)``: ``q (*batch, nq of kind) -> (*batch, 4, 4)`` for a unit ``axis (3,)``, its
    :func:`aligned_axis` and, for a planar joint, its :func:`planar_basis`; ``name`` for errors."""
    out = np.zeros(q.shape[:-1] + (4, 4))
    out[..., 3, 3] = 1.0
    if kind == MotionKind.REVOLUTE:
        out[..., :3, :3] = _rotation(axis, aligned, q[..., 0])
    elif kind == MotionKind.PRISMATIC:
        out[..., :3, :3] = np.eye(3)
        out[..., :3, 3] = q[..., :1] * axis
    elif kind == MotionKind.PLANAR:
        e1, e2 = basis  # type: ignore[misc]  # a planar joint has its basis
        out[..., :3, :3] = _rotation(axis, aligned, q[..., 2])
        out[..., :3, 3] = q[..., :1] * e1 + q[..., 1:2] * e2
    elif kind == MotionKind.FLOATING:
        try:
            out[..., :3, :3] = quat_xyzw_to_matrix(q[..., 3:7])
        except ConfigurationError as e:
            raise ConfigurationError(f"floating joint {name!r}: {e}") from None
        out[..., :3, 3] = q[..., :3]
    else:
        out[..., :3, :3] = np.eye(3)
    return out


def _rotation(axis: np.ndarray, aligned: tuple[int, float] | None, theta: np.ndarray) -> np.ndarray:
    """Rotation by θ about the unit axis; about ±x, ±y, ±z the exact elementary rotation (its on-axis
    entry exactly 1), about any other axis the Rodrigues formula."""
    if aligned is not None:  # the entries of rot_x/rot_y/rot_z, written in place (fewer numpy calls)
        k, sign = aligned
        i, j = (k + 1) % 3, (k + 2) % 3
        c, s = np.cos(theta), np.sin(theta)
        if sign < 0:
            s = -s
        R = np.zeros(np.shape(theta) + (3, 3))
        R[..., k, k] = 1.0
        R[..., i, i] = c
        R[..., j, j] = c
        R[..., i, j] = -s
        R[..., j, i] = s
        return R
    return axis_angle_to_matrix(axis, theta)
