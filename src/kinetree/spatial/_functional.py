"""Array-level rotations and transforms: elementary rotations, RPY, axis-angle, quaternions, SE(2)/SE(3).

Everything is float64 and broadcasts over leading batch dimensions ``(*batch, ...)``. Conventions are
written once here and in docs/conventions.md: RPY is URDF's ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``;
quaternions are unit, returned with ``w >= 0``; twists are ``(v, ω)`` linear first (Pinocchio's Motion).
"""

from __future__ import annotations

import numpy as np

from ._checks import SpatialInputError, as_float_array, stack_matrix
from ._exp_log import hat, se2_exp, se2_log, se3_exp, se3_log, so3_exp, so3_log, vee

__all__ = [
    "axis_angle_to_matrix",
    "hat",
    "homogeneous",
    "inverse_transform",
    "matrix_to_axis_angle",
    "matrix_to_quat_wxyz",
    "matrix_to_quat_xyzw",
    "matrix_to_rpy",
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

_GIMBAL_TOL = 1e-14  # |cos(pitch)| below this is gimbal lock: roll := 0 (matrix error ≤ π · 1e-14)


def _cs(theta: object, name: str = "theta") -> tuple[np.ndarray, np.ndarray]:
    t = as_float_array(theta, name)
    return np.cos(t), np.sin(t)


def rot_x(theta: np.ndarray) -> np.ndarray:
    """Rotation about x by ``theta`` (right-handed): ``(*batch,) -> (*batch, 3, 3)``."""
    c, s = _cs(theta)
    o, z = np.ones_like(c), np.zeros_like(c)
    return stack_matrix([[o, z, z], [z, c, -s], [z, s, c]])


def rot_y(theta: np.ndarray) -> np.ndarray:
    """Rotation about y by ``theta`` (right-handed): ``(*batch,) -> (*batch, 3, 3)``."""
    c, s = _cs(theta)
    o, z = np.ones_like(c), np.zeros_like(c)
    return stack_matrix([[c, z, s], [z, o, z], [-s, z, c]])


def rot_z(theta: np.ndarray) -> np.ndarray:
    """Rotation about z by ``theta`` (right-handed): ``(*batch,) -> (*batch, 3, 3)``."""
    c, s = _cs(theta)
    o, z = np.ones_like(c), np.zeros_like(c)
    return stack_matrix([[c, -s, z], [s, c, z], [z, z, o]])


def rpy_to_matrix(rpy: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw ``(r, p, y)`` to ``Rz(y) @ Ry(p) @ Rx(r)``: ``(*batch, 3) -> (*batch, 3, 3)``."""
    a = as_float_array(rpy, "rpy", (3,))
    cr, sr = np.cos(a[..., 0]), np.sin(a[..., 0])
    cp, sp = np.cos(a[..., 1]), np.sin(a[..., 1])
    cy, sy = np.cos(a[..., 2]), np.sin(a[..., 2])
    return stack_matrix(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def matrix_to_rpy(R: np.ndarray) -> np.ndarray:
    """Inverse of :func:`rpy_to_matrix`, pitch in [−π/2, π/2]: ``(*batch, 3, 3) -> (*batch, 3)``.

    Gimbal lock (``|cos pitch| < 1e-14``): roll = 0 and yaw carries the whole rotation about z. Near the
    lock, yaw is computed after removing roll, so ``rpy_to_matrix(matrix_to_rpy(R))`` stays exact.
    """
    R = as_float_array(R, "R", (3, 3))
    locked = np.hypot(R[..., 2, 1], R[..., 2, 2]) < _GIMBAL_TOL
    roll = np.where(locked, 0.0, np.arctan2(R[..., 2, 1], R[..., 2, 2]))
    pitch = np.arctan2(-R[..., 2, 0], np.hypot(R[..., 0, 0], R[..., 1, 0]))
    # M = R @ Rx(roll)ᵀ = Rz(yaw) @ Ry(pitch): yaw from its O(1) entries M[0,1] = −sin yaw, M[1,1] = cos yaw.
    cr, sr = np.cos(roll), np.sin(roll)
    m01 = R[..., 0, 1] * cr - R[..., 0, 2] * sr
    m11 = R[..., 1, 1] * cr - R[..., 1, 2] * sr
    yaw = np.arctan2(-m01, m11)
    return np.stack([roll, pitch, yaw], axis=-1)


def axis_angle_to_matrix(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rodrigues rotation by ``angle`` about ``axis`` (normalised here; zero raises).

    Shapes ``(*batch, 3), (*batch,) -> (*batch, 3, 3)``.
    """
    u = as_float_array(axis, "axis", (3,))
    t = as_float_array(angle, "angle")
    norm = np.linalg.norm(u, axis=-1)
    if np.any(norm == 0) or not np.all(np.isfinite(norm)):
        raise SpatialInputError(f"axis must be a finite non-zero 3-vector; got norms {norm.ravel()[:8]}")
    u = u / norm[..., None]
    c, s = np.cos(t)[..., None, None], np.sin(t)[..., None, None]
    one_minus_c = (2 * np.sin(t / 2) ** 2)[..., None, None]
    K = hat(u)
    uuT = u[..., :, None] * u[..., None, :]
    return c * np.eye(3) + s * K + one_minus_c * uuT


def matrix_to_axis_angle(R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit axis and angle in [0, π] of a rotation: ``(*batch, 3, 3) -> ((*batch, 3), (*batch,))``.

    At angle 0 the axis is ``(1, 0, 0)``; at angle π the axis sign follows :func:`so3_log`.
    """
    w = so3_log(R)
    scale = np.max(np.abs(w), axis=-1, keepdims=True)  # no underflow in |w| for angles ~1e-160
    safe = np.where(scale == 0, 1.0, scale)
    direction = w / safe
    length = np.linalg.norm(direction, axis=-1)
    angle = np.minimum(scale[..., 0] * length, np.pi)  # |θ u| may exceed π by one ulp
    zero = angle == 0
    # the axis from the scaled vector: a unit vector even when w is subnormal (angles ~1e-313)
    axis = np.where(zero[..., None], np.array([1.0, 0.0, 0.0]),
                    direction / np.where(zero, 1.0, length)[..., None])
    return axis, angle


def _unit_quat(q: object, name: str) -> np.ndarray:
    q = as_float_array(q, name, (4,))
    with np.errstate(over="ignore"):  # |q|² beyond float64: the error below, not a RuntimeWarning first
        norm = np.linalg.norm(q, axis=-1)
    if np.any(norm == 0) or not np.all(np.isfinite(norm)):
        raise SpatialInputError(f"{name} must be a finite non-zero quaternion; got norms {norm.ravel()[:8]}")
    return q / norm[..., None]


def quat_wxyz_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation of a quaternion ``(w, x, y, z)`` (scalar first, normalised here): ``(*batch, 4) -> (*batch, 3, 3)``."""
    q = _unit_quat(q, "q_wxyz")
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return stack_matrix(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_xyzw_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation of a quaternion ``(x, y, z, w)`` (scalar last, normalised here): ``(*batch, 4) -> (*batch, 3, 3)``."""
    q = as_float_array(q, "q_xyzw", (4,))
    return quat_wxyz_to_matrix(np.roll(q, 1, axis=-1))


def matrix_to_quat_wxyz(R: np.ndarray) -> np.ndarray:
    """Unit quaternion ``(w, x, y, z)`` with ``w >= 0`` (Shepperd's method): ``(*batch, 3, 3) -> (*batch, 4)``."""
    R = as_float_array(R, "R", (3, 3))
    r00, r11, r22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    tr = r00 + r11 + r22
    # Candidate k has its k-th component (w, x, y, z) from a square root, the others from off-diagonals.
    d = np.stack([1 + tr, 1 + r00 - r11 - r22, 1 - r00 + r11 - r22, 1 - r00 - r11 + r22], axis=-1)
    k = np.argmax(d, axis=-1)
    big = 0.5 * np.sqrt(np.maximum(np.take_along_axis(d, k[..., None], axis=-1)[..., 0], 1e-300))
    f = 0.25 / big
    a = (R[..., 2, 1] - R[..., 1, 2]) * f  # 4 w x / (4 big) etc.
    b = (R[..., 0, 2] - R[..., 2, 0]) * f
    c = (R[..., 1, 0] - R[..., 0, 1]) * f
    xy = (R[..., 0, 1] + R[..., 1, 0]) * f
    xz = (R[..., 0, 2] + R[..., 2, 0]) * f
    yz = (R[..., 1, 2] + R[..., 2, 1]) * f
    cand = np.stack(
        [
            np.stack([big, a, b, c], axis=-1),
            np.stack([a, big, xy, xz], axis=-1),
            np.stack([b, xy, big, yz], axis=-1),
            np.stack([c, xz, yz, big], axis=-1),
        ],
        axis=-2,
    )
    q = np.take_along_axis(cand, k[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def matrix_to_quat_xyzw(R: np.ndarray) -> np.ndarray:
    """Unit quaternion ``(x, y, z, w)`` with ``w >= 0`` (Shepperd's method): ``(*batch, 3, 3) -> (*batch, 4)``."""
    return np.roll(matrix_to_quat_wxyz(R), -1, axis=-1)


def homogeneous(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``[[R, p], [0, 1]]``: ``(*batch, n, n), (*batch, n) -> (*batch, n+1, n+1)`` for n = 2 or 3."""
    R = as_float_array(R, "R")
    if R.ndim < 2 or R.shape[-1] != R.shape[-2] or R.shape[-1] not in (2, 3):
        raise SpatialInputError(f"R must have shape (*batch, 3, 3) or (*batch, 2, 2); got shape {R.shape}")
    n = R.shape[-1]
    p = as_float_array(p, "p", (n,))
    batch = np.broadcast_shapes(R.shape[:-2], p.shape[:-1])
    T = np.zeros(batch + (n + 1, n + 1))
    T[..., :n, :n] = R
    T[..., :n, n] = p
    T[..., n, n] = 1.0
    return T


def _transform_dim(T: np.ndarray) -> int:
    if T.ndim < 2 or T.shape[-1] != T.shape[-2] or T.shape[-1] not in (3, 4):
        raise SpatialInputError(f"T must have shape (*batch, 4, 4) or (*batch, 3, 3); got shape {T.shape}")
    return T.shape[-1] - 1


def inverse_transform(T: np.ndarray) -> np.ndarray:
    """Rigid inverse ``[[Rᵀ, −Rᵀ p], [0, 1]]``: ``(*batch, 4, 4) -> (*batch, 4, 4)`` (or 3×3 for SE(2))."""
    T = as_float_array(T, "T")
    n = _transform_dim(T)
    Rt = np.swapaxes(T[..., :n, :n], -1, -2)
    return homogeneous(Rt, -(Rt @ T[..., :n, n, None])[..., 0])


def transform_points(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``p_a = R p_b + t`` for ``T_a_b``: ``(*batch, 4, 4), (*batch, 3) -> (*batch, 3)`` (or 3×3 and 2)."""
    T = as_float_array(T, "T")
    n = _transform_dim(T)
    p = as_float_array(p, "p", (n,))
    return (T[..., :n, :n] @ p[..., None])[..., 0] + T[..., :n, n]


def se2_to_xyphi(T: np.ndarray) -> np.ndarray:
    """``(x, y, φ) = (T13, T23, atan2(T21, T22))`` (1-based, as in the lecture): ``(*batch, 3, 3) -> (*batch, 3)``.

    In 0-based indexing φ = atan2(T[1, 0], T[1, 1]); for a rotation T[1, 1] = T[0, 0] = cos φ.
    φ is in [−π, π] (atan2).
    """
    T = as_float_array(T, "T", (3, 3))
    return np.stack([T[..., 0, 2], T[..., 1, 2], np.arctan2(T[..., 1, 0], T[..., 1, 1])], axis=-1)


def xyphi_to_se2(xyphi: np.ndarray) -> np.ndarray:
    """Planar pose ``(x, y, φ)`` to ``[[c, −s, x], [s, c, y], [0, 0, 1]]``: ``(*batch, 3) -> (*batch, 3, 3)``."""
    a = as_float_array(xyphi, "xyphi", (3,))
    x, y, phi = a[..., 0], a[..., 1], a[..., 2]
    c, s = np.cos(phi), np.sin(phi)
    z, o = np.zeros_like(c), np.ones_like(c)
    return stack_matrix([[c, -s, x], [s, c, y], [z, z, o]])
