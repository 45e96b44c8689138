"""Rotations and rigid transforms: array functions and immutable SO2/SE2/SO3/SE3 value types.

Conventions (docs/conventions.md): RPY = URDF ``Rz(yaw) @ Ry(pitch) @ Rx(roll)``; twists ``(v, ω)`` linear
first; quaternions returned with ``w >= 0``; ``T_a_c = T_a_b @ T_b_c`` (``@`` only between elements of the
same group; ``T_a_b.apply(p_b)`` for points). Planar elementary transforms live in :mod:`kinetree.spatial.plane`.
"""

from . import plane
from ._checks import SpatialInputError
from ._elementary import Rx, Ry, Rz, Tx, Ty, Tz
from ._functional import (
    axis_angle_to_matrix,
    hat,
    homogeneous,
    inverse_transform,
    matrix_to_axis_angle,
    matrix_to_quat_wxyz,
    matrix_to_quat_xyzw,
    matrix_to_rpy,
    quat_wxyz_to_matrix,
    quat_xyzw_to_matrix,
    rot_x,
    rot_y,
    rot_z,
    rpy_to_matrix,
    se2_exp,
    se2_log,
    se2_to_xyphi,
    se3_exp,
    se3_log,
    so3_exp,
    so3_log,
    transform_points,
    vee,
    xyphi_to_se2,
)
from ._se2 import SE2
from ._se3 import SE3
from ._so2 import SO2
from ._so3 import SO3

__all__ = [
    "SE2",
    "SE3",
    "SO2",
    "SO3",
    "Rx",
    "Ry",
    "Rz",
    "SpatialInputError",
    "Tx",
    "Ty",
    "Tz",
    "axis_angle_to_matrix",
    "hat",
    "homogeneous",
    "inverse_transform",
    "matrix_to_axis_angle",
    "matrix_to_quat_wxyz",
    "matrix_to_quat_xyzw",
    "matrix_to_rpy",
    "plane",
    "quat_wxyz_to_matrix",
    "quat_xyzw_to_matrix",
    "rot_x",
    "rot_y",
    "rot_z",
    "rpy_to_matrix",
    "se2_exp",
    "se2_log",
    "se2_to_xyphi",
    "se3_exp",
    "se3_log",
    "so3_exp",
    "so3_log",
    "transform_points",
    "vee",
    "xyphi_to_se2",
]
