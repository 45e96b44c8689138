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

from kinetree.joints import JointType
from kinetree.model import Robot

__all__ = ["spatial_jacobian", "velocity_columns"]


def velocity_columns(robot: Robot) -> dict[str, slice]:
    """The columns of each actuated joint in a Jacobian (its velocity coordinates)."""
    out, start = {}, 0
    for joint in robot.joints:
        if joint.nq:
            out[joint.name] = slice(start, start + joint.type.dof)
            start += joint.type.dof
    return out


def _rotation(p: np.ndarray, omega: np.ndarray) -> np.ndarray:
    return np.concatenate([np.cross(p, omega), omega], axis=-1)


def _translation(d: np.ndarray) -> np.ndarray:
    return np.concatenate([d, np.zeros_like(d)], axis=-1)


def _joint_twists(joint, T_root_joint: np.ndarray, T_root_child: np.ndarray) -> list[np.ndarray]:  # noqa: ANN001
    """The unit twists ``(*batch, 6)`` of ``joint``'s freedoms in the base frame."""
    R_j, R_c, p = T_root_joint[..., :3, :3], T_root_child[..., :3, :3], T_root_child[..., :3, 3]
    n = joint._n  # the unit axis, as an array
    if joint.type in (JointType.REVOLUTE, JointType.CONTINUOUS):
        return [_rotation(p, R_c @ n)]  # the axis is the same in the joint and the child frame
    if joint.type is JointType.PRISMATIC:
        return [_translation(R_c @ n)]
    if joint.type is JointType.PLANAR:
        e1, e2 = joint._basis
        return [_translation(R_j @ e1), _translation(R_j @ e2), _rotation(p, R_c @ n)]
    if joint.type is JointType.FLOATING:
        return ([_translation(R_j[..., :, k]) for k in range(3)]
                + [_rotation(p, R_c[..., :, k]) for k in range(3)])
    return []


def spatial_jacobian(robot: Robot, q: Any, link: str) -> np.ndarray:
    """``J: (*batch, 6, robot.dof)`` with ``V_root_link = J @ v`` (see the module docstring)."""
    q = robot.check_configuration(q)
    path = robot.path_to(link)
    Ts = robot.fk(q)
    J = np.zeros(q.shape[:-1] + (6, robot.dof))
    columns = velocity_columns(robot)
    for index in path:
        joint = robot.joints[index]
        if joint.type is JointType.FIXED:
            continue
        T_root_joint = Ts[..., robot.parent_indices[index], :, :] @ joint.T_parent_joint
        twists = np.stack(_joint_twists(joint, T_root_joint, Ts[..., index + 1, :, :]), axis=-1)
        leader = joint
        while leader.mimic is not None:
            leader = robot.joint(leader.mimic.joint)
        J[..., :, columns[leader.name]] += robot.coordinates[index].multiplier * twists
    return J
