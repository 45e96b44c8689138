"""The finite-difference Jacobian (``method="central_difference"``): for users who check their own
derivations, and for the tests of the analytic one.

Each velocity coordinate is moved by ±h and the link's motion measured: h = 6e-6 (≈ ε^⅓, the central
difference's best step) in radians for angles and in metres times the robot's size for lengths; a
floating joint's rotation coordinates turn its quaternion about the child frame's axes
(``quat ⊗ exp(±h e_k / 2)``), so the quaternion stays a rotation. Mimic joints follow their leaders.
Error ≈ h² times the third derivative: about 1e-10 for robots of metre size.
"""

from __future__ import annotations

import numpy as np

from kinetree.engine._arrays import KinematicArrays
from kinetree.engine._reference import reference_fk
from kinetree.joints import MotionKind
from kinetree.spatial import so3_log

__all__ = ["central_difference_jacobian"]

H = 6e-6


def _moves(arrays: KinematicArrays, q: np.ndarray, scale: float) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """For each velocity coordinate: (q + h·d, q − h·d, h), q of shape (*batch, nq)."""
    moves: list = [None] * arrays.nv
    index = {name: i for i, name in enumerate(arrays.joint_names)}
    for name in arrays.actuated_joint_names:
        i = index[name]
        kind, q0, v0 = int(arrays.kind[i]), int(arrays.q_start[i]), int(arrays.v_start[i])
        if kind == MotionKind.FLOATING:
            for k in range(3):
                moves[v0 + k] = _shift(q, q0 + k, H * scale)
            quat = q[..., q0 + 3:q0 + 7]
            quat = quat / np.linalg.norm(quat, axis=-1, keepdims=True)
            for k in range(3):
                plus, minus = q.copy(), q.copy()
                plus[..., q0 + 3:q0 + 7] = _turn(quat, k, H)
                minus[..., q0 + 3:q0 + 7] = _turn(quat, k, -H)
                moves[v0 + 3 + k] = (plus, minus, H)
        elif kind == MotionKind.PLANAR:
            for k, h in ((0, H * scale), (1, H * scale), (2, H)):
                moves[v0 + k] = _shift(q, q0 + k, h)
        else:
            moves[v0] = _shift(q, q0, H if kind == MotionKind.REVOLUTE else H * scale)
    return moves


def _shift(q: np.ndarray, j: int, h: float) -> tuple[np.ndarray, np.ndarray, float]:
    plus, minus = q.copy(), q.copy()
    plus[..., j] += h
    minus[..., j] -= h
    return plus, minus, h


def _turn(quat_xyzw: np.ndarray, k: int, angle: float) -> np.ndarray:
    """``quat ⊗ exp(angle e_k / 2)``: the rotation turned by ``angle`` about its own axis k."""
    d = np.zeros(4)
    d[k], d[3] = np.sin(angle / 2), np.cos(angle / 2)
    x, y, z, w = np.moveaxis(quat_xyzw, -1, 0)
    bx, by, bz, bw = d
    return np.stack([w * bx + x * bw + y * bz - z * by, w * by - x * bz + y * bw + z * bx,
                     w * bz + x * by - y * bx + z * bw, w * bw - x * bx - y * by - z * bz], axis=-1)


def central_difference_jacobian(arrays: KinematicArrays, q: np.ndarray, link_index: int, frame: str,
                                point: np.ndarray | None) -> np.ndarray:
    """``(*batch, 6, nv)`` by central differences of the reference FK, in ``frame`` ("world",
    "local_world_aligned", "local"); ``point`` in the link frame."""
    T0 = reference_fk(arrays, q, link_index)
    scale = max(1.0, arrays.length_scale)  # the same for every configuration: a row depends on that row only
    p_link = np.zeros(3) if point is None else point
    J = np.zeros(q.shape[:-1] + (6, arrays.nv))
    R0 = T0[..., :3, :3]
    for k, (plus, minus, h) in enumerate(_moves(arrays, q, scale)):
        Tp, Tm = reference_fk(arrays, plus, link_index), reference_fk(arrays, minus, link_index)
        R0t = np.swapaxes(R0, -1, -2)
        omega = (so3_log(Tp[..., :3, :3] @ R0t) - so3_log(Tm[..., :3, :3] @ R0t)) / (2 * h)
        pp = np.einsum("...ij,...j->...i", Tp[..., :3, :3], p_link) + Tp[..., :3, 3]
        pm = np.einsum("...ij,...j->...i", Tm[..., :3, :3], p_link) + Tm[..., :3, 3]
        v = (pp - pm) / (2 * h)  # the velocity of the point, base axes
        if frame == "world":
            v = v - np.cross(omega, T0[..., :3, 3])
        elif frame == "local":
            v, omega = np.einsum("...ji,...j->...i", R0, v), np.einsum("...ji,...j->...i", R0, omega)
        J[..., :3, k], J[..., 3:, k] = v, omega
    return J
