"""Twist (screw) coordinates of every joint freedom at the given configuration, in normalised units.

Spatial twists are ``(v, ω)``, linear part first (docs/conventions.md), the velocity ``v`` being that of the
body point at the reference origin: a rotation about the line through p with unit axis ω is ``(p × ω, ω)``;
P along d is ``(d, 0)``; H of pitch h is ``(p × ω + h ω, ω)``; C is R and P on one axis; U two R through
one point; S three R about x, y, z through its centre. Planar twists are ``(v_x, v_y, ω)``: R at p about
±z is ``±(p_y, −p_x, 1)``, P along d is ``(d_x, d_y, 0)``.

Lengths are normalised: points are taken relative to the centroid ``o`` of the joint points and divided by
the characteristic length ``ℓ`` (the largest distance between two joint points; 1 if they all coincide), so
linear and angular parts are comparable and a rank tolerance is meaningful at any size or position.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence, cast

import numpy as np

from kinetree.joints import PairType, Space

from ._mechanism import MechanismJoint

__all__ = ["Normalisation", "freedom_labels", "freedom_twists", "normalisation", "slide_freedoms"]


@dataclass(frozen=True, eq=False)
class Normalisation:
    """Points map to ``(p − origin) / length``, pitches to ``pitch / length``; ``origin``: ``(dim,)``."""

    origin: np.ndarray
    length: float

    def point(self, p: Sequence[float]) -> np.ndarray:
        """The normalised point, shape ``(dim,)``."""
        return (np.asarray(p, dtype=float) - self.origin) / self.length


def normalisation(joints: Sequence[MechanismJoint], dim: int) -> Normalisation:
    """Centroid and largest pairwise distance of the joint points (length 1 when they all coincide)."""
    points = np.array([j.at for j in joints if j.at is not None], dtype=float).reshape(-1, dim)
    if len(points) == 0:
        return Normalisation(np.zeros(dim), 1.0)
    origin = points.mean(axis=0)
    centred = points - origin
    length = float(np.max(np.linalg.norm(centred[:, None, :] - centred[None, :, :], axis=-1)))
    return Normalisation(origin, length if length > 0.0 else 1.0)


def freedom_labels(joint: MechanismJoint) -> list[str]:
    """One label per freedom: ``name`` for f = 1; ``name.turn/.slide`` (C), ``.axis1/.axis2`` (U), ``.x/.y/.z`` (S)."""
    suffixes = {PairType.C: ("turn", "slide"), PairType.U: ("axis1", "axis2"), PairType.S: ("x", "y", "z"),
                PairType.FIXED: ()}.get(joint.type)
    return [joint.name] if suffixes is None else [f"{joint.name}.{s}" for s in suffixes]


def slide_freedoms(joint: MechanismJoint) -> list[bool]:
    """Per freedom, whether its rate is a length rate (P, the slide of C) rather than an angle rate."""
    return {PairType.P: [True], PairType.C: [False, True]}.get(joint.type, [False] * len(freedom_labels(joint)))


def freedom_twists(joint: MechanismJoint, space: Space, norm: Normalisation) -> np.ndarray:
    """The joint's freedom twists as rows, shape ``(f, 3)`` planar or ``(f, 6)`` spatial, normalised units.

    Each row is the twist of link ``between[1]`` relative to ``between[0]`` for a unit rate of that freedom.
    Needs the geometry (:meth:`Mechanism.missing_geometry` empty for this joint).
    """
    kind = joint.type
    if kind is PairType.FIXED:
        return np.zeros((0, space.m))
    p = norm.point(cast("tuple[float, ...]", joint.at))  # the analysis runs on complete geometry only
    if space is Space.PLANAR:
        if kind is PairType.R:
            sign = 1.0 if joint.axis is None else joint.axis[2]
            return sign * np.array([[p[1], -p[0], 1.0]])
        return np.array([[joint.axis[0], joint.axis[1], 0.0]])  # P
    if kind is PairType.S:
        return np.stack([_rotation(p, e) for e in np.eye(3)])
    if kind is PairType.U:
        return np.stack([_rotation(p, np.asarray(u)) for u in joint.axis])
    axis = np.asarray(joint.axis, dtype=float)
    slide = np.concatenate([axis, np.zeros(3)])
    if kind is PairType.P:
        return slide[None]
    turn = _rotation(p, axis)
    if kind is PairType.H:
        turn[:3] += cast(float, joint.pitch) / norm.length * axis  # an H joint has its pitch
        return turn[None]
    return np.stack([turn, slide]) if kind is PairType.C else turn[None]


def _rotation(p: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The unit rotation about the line through ``p`` along ``w``: ``(p × w, w)``, shape ``(6,)``."""
    return np.concatenate([np.cross(p, w), w])
