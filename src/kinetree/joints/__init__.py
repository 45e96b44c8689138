"""Joints: types, limits, mimic relations, motion, and the lecture's table of kinematic pairs."""

from kinetree.joints._table import PairFreedom, PairType, Space, pair_freedom, pair_of_joint_type
from kinetree.joints._types import Joint, JointType, Limits, Mimic, MotionKind, planar_basis

__all__ = [
    "Joint",
    "JointType",
    "Limits",
    "Mimic",
    "MotionKind",
    "PairFreedom",
    "PairType",
    "Space",
    "pair_freedom",
    "pair_of_joint_type",
    "planar_basis",
]
