"""The numpy Jacobian of a link (the definition the native kernels are tested against): each joint's unit
twists in the base frame, summed along the link's path, then moved to the frame asked for
(:mod:`kinetree.engine._jacobian` has the conventions)."""

from __future__ import annotations

from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._arrays import KinematicArrays
from kinetree.engine._choices import JacobianFrame
from kinetree.engine._reference import reference_fk
from kinetree.joints import MotionKind

__all__ = ["check_point", "joint_twists", "reference_jacobian", "skew"]


def _rotation(p: np.ndarray, omega: np.ndarray) -> np.ndarray:
    return np.concatenate([np.cross(p, omega), omega], axis=-1)


def _translation(d: np.ndarray) -> np.ndarray:
    return np.concatenate([d, np.zeros_like(d)], axis=-1)


def joint_twists(arrays: KinematicArrays, i: int, T_root_joint: np.ndarray, T_root_child: np.ndarray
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
        twists = np.stack(joint_twists(arrays, i, T_root_joint, Ts[..., i + 1, :, :]), axis=-1)
        v0 = int(arrays.v_start[i])
        J[..., :, v0:v0 + twists.shape[-1]] += arrays.multiplier[i] * twists
    return J


def skew(p: np.ndarray) -> np.ndarray:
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
        J[..., :3, :] -= skew(p) @ J[..., 3:, :]  # v_point = v + ω × p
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
