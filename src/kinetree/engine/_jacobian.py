"""Jacobians of a link: the twists its joints give it at a configuration, in the frame the caller asks for.

``V = J(q) @ v`` with ``V = (v, ω)`` linear part first. ``frame`` (docs/conventions.md, "Jacobians"):
``"world"`` — the twist in the base frame at the base origin (a rotation ω about a line through p has
v = p × ω; Pinocchio's WORLD); ``"local_world_aligned"`` — the velocity of the link origin (or of
``point``, given in the link frame) and ω, both in base-frame axes (Pinocchio's LOCAL_WORLD_ALIGNED);
``"local"`` — the body twist, both in the link frame (Pinocchio's LOCAL). With p the point in the base
frame and R the link's rotation: ``J_lwa = [[I, −[p]×], [0, I]] J_world`` and ``J_local = diag(Rᵀ, Rᵀ) J_lwa``. Velocity coordinates ``v``
(``robot.dof`` of them, actuated joints in q order): one per revolute/continuous/prismatic joint; a planar
joint (u̇, v̇, θ̇) with u, v along its joint frame's e1, e2; a floating joint (ẋ, ẏ, ż) along its joint
frame's axes, then ω along its child frame's axes. A mimic joint adds ``multiplier ×`` its twist to its
leader's column.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import enum

from kinetree._errors import ConfigurationError
from kinetree.engine._arrays import KinematicArrays
from kinetree.engine._dispatch import FKMethod, default_engine, parse_choice, use_compiled
from kinetree.engine._reference import reference_fk
from kinetree.engine._validate import check_configuration, check_out
from kinetree.joints import MotionKind

__all__ = ["JacobianFrame", "jacobian", "spatial_jacobian", "velocity_columns"]


class JacobianFrame(enum.Enum):
    """The frame of a Jacobian's twists (docs/conventions.md, "Jacobians")."""

    WORLD = "world"
    LOCAL = "local"
    LOCAL_WORLD_ALIGNED = "local_world_aligned"

    @classmethod
    def parse(cls, frame: "JacobianFrame | str") -> "JacobianFrame":
        """``frame`` as a member; the error lists the valid names."""
        return parse_choice(cls, frame, "frame", "kinetree.fk.JacobianFrame")


_DOF = {MotionKind.FIXED: 0, MotionKind.REVOLUTE: 1, MotionKind.PRISMATIC: 1, MotionKind.PLANAR: 3,
        MotionKind.FLOATING: 6}


def velocity_columns(robot: Any) -> dict[str, slice]:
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


def _world(arrays: KinematicArrays, Ts: np.ndarray, link_index: int) -> np.ndarray:
    """``(*batch, 6, nv)`` twists at the base origin, from the poses ``Ts (*batch, n_links, 4, 4)``."""
    J = np.zeros(Ts.shape[:-3] + (6, arrays.nv))
    for i in arrays.path_to(link_index):
        if arrays.kind[i] == MotionKind.FIXED:
            continue
        T_root_joint = Ts[..., arrays.parent_indices[i], :, :] @ arrays.T_parent_joint[i]
        twists = np.stack(_joint_twists(arrays, i, T_root_joint, Ts[..., i + 1, :, :]), axis=-1)
        v0 = int(arrays.v_start[i])
        J[..., :, v0:v0 + twists.shape[-1]] += arrays.multiplier[i] * twists
    return J


def _skew(p: np.ndarray) -> np.ndarray:
    S = np.zeros(p.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2], S[..., 1, 2] = -p[..., 2], p[..., 1], -p[..., 0]
    S[..., 1, 0], S[..., 2, 0], S[..., 2, 1] = p[..., 2], -p[..., 1], p[..., 0]
    return S


def reference_jacobian(arrays: KinematicArrays, q: np.ndarray, link_index: int, frame: JacobianFrame,
                       point: np.ndarray | None) -> np.ndarray:
    """The numpy Jacobian (the definition the compiled kernels are tested against)."""
    Ts = reference_fk(arrays, q)
    J = _world(arrays, Ts, link_index)
    if frame is not JacobianFrame.WORLD:
        R, p = Ts[..., link_index, :3, :3], Ts[..., link_index, :3, 3]
        if point is not None:
            p = p + np.einsum("...ij,...j->...i", R, point)
        J[..., :3, :] -= _skew(p) @ J[..., 3:, :]  # v_point = v + ω × p
        if frame is JacobianFrame.LOCAL:
            Rt = np.swapaxes(R, -1, -2)
            J[..., :3, :] = Rt @ J[..., :3, :]
            J[..., 3:, :] = Rt @ J[..., 3:, :]
    return J


def check_point(point: Any, frame: JacobianFrame, batch: tuple[int, ...]) -> np.ndarray | None:
    """``point`` as a float ``(3,)`` or ``(*batch, 3)`` array (None stays None), or the error saying why not."""
    if point is None:
        return None
    if frame is JacobianFrame.WORLD:
        raise ConfigurationError("point= moves the reference point of the 'local' and 'local_world_aligned' "
                                 "frames; the 'world' Jacobian is the twist at the base origin")
    try:
        point = np.asarray(point, dtype=float)
    except (TypeError, ValueError) as e:
        raise ConfigurationError(f"point must be 3 numbers (x, y, z in the link frame): {e}") from None
    if point.shape[-1:] != (3,) or not np.all(np.isfinite(point)):
        raise ConfigurationError(f"point must be a finite array of shape (3,) or (*batch, 3) in the link "
                                 f"frame, got shape {point.shape}")
    try:
        fits = np.broadcast_shapes(point.shape[:-1], batch) == tuple(batch)
    except ValueError:
        fits = False
    if not fits:
        raise ConfigurationError(f"point of shape {point.shape} does not broadcast with the batch {batch} "
                                 f"of q: give (3,) or (*batch, 3)") from None
    return point


def jacobian(robot: Any, q: Any, link: str, *, frame: JacobianFrame | str = JacobianFrame.LOCAL_WORLD_ALIGNED,
             point: Any = None, out: np.ndarray | None = None, method: FKMethod | str = FKMethod.AUTO) -> np.ndarray:
    """``J: (*batch, 6, robot.dof)``, linear rows first, of ``link`` at ``q (*batch, nq)`` in ``frame``
    (module docstring); ``point (3,)`` or ``(*batch, 3)``, in the link frame, moves the reference point of
    ``"local_world_aligned"`` and ``"local"`` off the link origin. ``out`` is filled and returned.
    ``method`` as :meth:`Robot.fk` (the native core's kernels of ``kinetree.compile(robot, link)``),
    or ``"central_difference"``: finite differences of the reference FK, to check derivations against."""
    if method == "central_difference":
        frame = JacobianFrame.parse(frame)
        arrays = robot.arrays
        q = check_configuration(arrays, q)
        from kinetree.engine._jacobian_fd import central_difference_jacobian

        J = central_difference_jacobian(arrays, q, arrays.link_index(link), frame.value,
                                        check_point(point, frame, q.shape[:-1]))
    elif use_compiled(method):
        return default_engine(robot, link).jacobian(q, frame, point, out)
    else:
        frame = JacobianFrame.parse(frame)
        arrays = robot.arrays
        q = check_configuration(arrays, q)
        J = reference_jacobian(arrays, q, arrays.link_index(link), frame, check_point(point, frame, q.shape[:-1]))
    if out is None:
        return J
    check_out(out, J.shape)[...] = J
    return out


def spatial_jacobian(robot: Any, q: Any, link: str, *, method: FKMethod | str = FKMethod.AUTO) -> np.ndarray:
    """``J: (*batch, 6, robot.dof)`` with ``V_root_link = J @ v``, the twist at the base origin: the
    ``"world"`` frame of :func:`jacobian`."""
    return jacobian(robot, q, link, frame=JacobianFrame.WORLD, method=method)
