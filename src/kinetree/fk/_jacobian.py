"""The spatial (base-frame) Jacobian of a link: the twists the joints give it at a configuration.

``V_root_link = J(q) @ v`` with ``V = (v, ω)`` linear part first, the twist of the link in the base frame
at the base origin (a rotation ω about a line through p has v = p × ω). Velocity coordinates ``v``
(``robot.dof`` of them, actuated joints in q order): one per revolute/continuous/prismatic joint; a planar
joint (u̇, v̇, θ̇) with u, v along its joint frame's e1, e2; a floating joint (ẋ, ẏ, ż) along its joint
frame's axes, then ω along its child frame's axes. A mimic joint adds ``multiplier ×`` its twist to its
leader's column.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from kinetree.engine import KinematicArrays
from kinetree.joints import MotionKind
from kinetree.model import Robot

__all__ = ["spatial_jacobian", "velocity_columns"]


_DOF = {MotionKind.FIXED: 0, MotionKind.REVOLUTE: 1, MotionKind.PRISMATIC: 1, MotionKind.PLANAR: 3,
        MotionKind.FLOATING: 6}


def velocity_columns(robot: Robot) -> dict[str, slice]:
    """The columns of each actuated joint in a Jacobian (its velocity coordinates)."""
    arrays = robot.arrays
    index = {name: i for i, name in enumerate(arrays.joint_names)}
    out = {}
    for name in arrays.actuated_joint_names:
        i = index[name]
        v0 = int(arrays.v_start[i])
        out[name] = slice(v0, v0 + _DOF[MotionKind(int(arrays.kind[i]))])
    return out


def _rotation(p: np.ndarray, omega: np.ndarray) -> np.ndarray:
    return np.concatenate([np.cross(p, omega), omega], axis=-1)


def _translation(d: np.ndarray) -> np.ndarray:
    return np.concatenate([d, np.zeros_like(d)], axis=-1)


def _joint_twists(arrays: KinematicArrays, i: int, T_root_joint: np.ndarray, T_root_child: np.ndarray
                  ) -> list[np.ndarray]:
    """The unit twists ``(*batch, 6)`` of joint i's freedoms in the base frame."""
    R_j, R_c, p = T_root_joint[..., :3, :3], T_root_child[..., :3, :3], T_root_child[..., :3, 3]
    n = arrays.axis[i]
    kind = arrays.kind[i]
    if kind == MotionKind.REVOLUTE:
        return [_rotation(p, R_c @ n)]  # the axis is the same in the joint and the child frame
    if kind == MotionKind.PRISMATIC:
        return [_translation(R_c @ n)]
    if kind == MotionKind.PLANAR:
        return [_translation(R_j @ arrays.planar_e1[i]), _translation(R_j @ arrays.planar_e2[i]),
                _rotation(p, R_c @ n)]
    if kind == MotionKind.FLOATING:
        return ([_translation(R_j[..., :, k]) for k in range(3)]
                + [_rotation(p, R_c[..., :, k]) for k in range(3)])
    return []


def spatial_jacobian(robot: Robot, q: Any, link: str, *, method: str = "auto") -> np.ndarray:
    """``J: (*batch, 6, robot.dof)`` with ``V_root_link = J @ v`` (see the module docstring); ``method``
    the FK path of the poses it is built from (``Robot.fk``)."""
    q = robot.check_configuration(q)
    arrays = robot.arrays
    path = arrays.path_to(arrays.link_index(link))
    Ts = robot.fk(q, method=method)
    J = np.zeros(q.shape[:-1] + (6, arrays.nv))
    for i in path:
        kind = arrays.kind[i]
        if kind == MotionKind.FIXED:
            continue
        T_root_joint = Ts[..., arrays.parent_indices[i], :, :] @ arrays.T_parent_joint[i]
        twists = np.stack(_joint_twists(arrays, i, T_root_joint, Ts[..., i + 1, :, :]), axis=-1)
        v0 = int(arrays.v_start[i])
        J[..., :, v0:v0 + twists.shape[-1]] += arrays.multiplier[i] * twists
    return J
