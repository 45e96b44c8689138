"""The lecture's table of kinematic pairs: degrees of freedom f and constraints c, with f + c = m.

m = 3 in the plane and 6 in space. Used by Grübler's formula n = m(L − 1 − N) + Σ f_i.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from kinetree._errors import ModelError
from kinetree.joints._types import JointType

__all__ = ["PairType", "Space", "pair_freedom", "pair_of_joint_type"]


class Space(enum.Enum):
    """Where a mechanism moves: the plane (m = 3) or space (m = 6)."""

    PLANAR = "planar"
    SPATIAL = "spatial"

    @property
    def m(self) -> int:
        """Degrees of freedom of one free rigid body: 3 in the plane, 6 in space."""
        return 3 if self is Space.PLANAR else 6


class PairType(enum.Enum):
    """Kinematic pairs: the lecture's R, P, H, C, U, S and fixed, plus the plane pair E and free F."""

    R = "R"  # revolute
    P = "P"  # prismatic
    H = "H"  # helical (screw)
    C = "C"  # cylindrical
    U = "U"  # universal
    S = "S"  # spherical
    E = "E"  # planar pair (URDF "planar")
    F = "F"  # free (URDF "floating")
    FIXED = "fixed"

    @property
    def dof(self) -> int:
        """Degrees of freedom f of the pair (the same in the plane where it exists)."""
        return _DOF[self]

    @classmethod
    def parse(cls, text: str) -> PairType:
        """The pair named ``text`` (case-insensitive, 'fixed' or the letter); lists the valid names."""
        for pair in cls:
            if text.lower() == pair.value.lower():
                return pair
        valid = ", ".join(repr(p.value) for p in cls)
        raise ModelError(f"unknown joint type {text!r}; valid types are: {valid}")


_DOF = {PairType.R: 1, PairType.P: 1, PairType.H: 1, PairType.C: 2, PairType.U: 2, PairType.S: 3,
        PairType.E: 3, PairType.F: 6, PairType.FIXED: 0}
_PLANAR = {PairType.R, PairType.P, PairType.FIXED, PairType.E}


@dataclass(frozen=True)
class PairFreedom:
    """A pair in a space: ``dof`` freedoms and ``constraints`` = m − dof removed."""

    pair: PairType
    space: Space
    dof: int
    constraints: int


def pair_freedom(pair: PairType, space: Space) -> PairFreedom:
    """f and c of ``pair`` in ``space``; H, C, U, S and F exist only in space."""
    if space is Space.PLANAR and pair not in _PLANAR:
        valid = ", ".join(sorted(p.value for p in _PLANAR))
        raise ModelError(f"joint type {pair.value!r} is spatial only; planar mechanisms allow {valid}")
    return PairFreedom(pair, space, pair.dof, space.m - pair.dof)


_OF_JOINT = {JointType.FIXED: PairType.FIXED, JointType.REVOLUTE: PairType.R,
             JointType.CONTINUOUS: PairType.R, JointType.PRISMATIC: PairType.P,
             JointType.PLANAR: PairType.E, JointType.FLOATING: PairType.F}


def pair_of_joint_type(joint_type: JointType) -> PairType:
    """The kinematic pair a URDF joint type realises (continuous is R, floating is F)."""
    return _OF_JOINT[joint_type]
