"""Conversions: RPY (with gimbal lock), quaternions (q ~ −q), axis-angle, planar (x, y, φ)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinetree.spatial import (
    SE2,
    SE3,
    SO3,
    axis_angle_to_matrix,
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
    se2_to_xyphi,
    so3_exp,
    xyphi_to_se2,
)

from ._helpers import (
    ATOL,
    SETTINGS,
    assert_close,
    assert_rotation,
    finite,
    generic_angle,
    quaternions,
    rotation_angle,
    rotation_vectors,
    rpys,
    unit_vectors,
)

pytestmark = pytest.mark.filterwarnings("error")


@SETTINGS
@given(rpys())
def test_rpy_convention_is_urdf(rpy: np.ndarray) -> None:
    roll, pitch, yaw = rpy
    R = rpy_to_matrix(rpy)
    assert_rotation(R)
    assert_close(R, rot_z(yaw) @ rot_y(pitch) @ rot_x(roll))
    assert_close(SO3.from_rpy(roll, pitch, yaw).as_matrix(), R)
    assert_close(SO3.from_rpy_array(rpy).as_matrix(), R)


@SETTINGS
@given(rpys())
def test_rpy_round_trip_matrices_including_gimbal_lock(rpy: np.ndarray) -> None:
    R = rpy_to_matrix(rpy)
    back = matrix_to_rpy(R)
    assert -np.pi / 2 <= back[1] <= np.pi / 2
    assert np.all(np.abs(back) <= np.pi)
    assert_close(rpy_to_matrix(back), R)


@SETTINGS
@given(generic_angle, st.floats(-1.5, 1.5), generic_angle)
def test_rpy_round_trip_angles_away_from_lock(roll: float, pitch: float, yaw: float) -> None:
    # Away from gimbal lock (|cos pitch| ≥ 0.07) the angles are unique up to the ±π seam of roll and yaw.
    back = matrix_to_rpy(rpy_to_matrix([roll, pitch, yaw]))
    wrap = lambda a: (a + np.pi) % (2 * np.pi) - np.pi  # noqa: E731 - a one-line helper beside its data
    # Angle error ≤ eps / |cos pitch| ≈ 3e-15 here.
    assert_close(wrap(back - [roll, pitch, yaw]), np.zeros(3), atol=1e-13)


@pytest.mark.parametrize("pitch", [np.pi / 2, -np.pi / 2])
@SETTINGS
@given(roll=generic_angle, yaw=generic_angle)
def test_gimbal_lock_rule_roll_is_zero(pitch: float, roll: float, yaw: float) -> None:
    R = rpy_to_matrix([roll, pitch, yaw])
    back = matrix_to_rpy(R)
    assert back[0] == 0.0
    assert abs(back[1] - pitch) < ATOL  # pitch = atan2(−R[2,0], hypot(R[0,0], R[1,0])) is exact here
    assert_close(rpy_to_matrix(back), R)


@SETTINGS
@given(quaternions())
def test_quaternion_round_trip_up_to_sign(q_wxyz: np.ndarray) -> None:
    q = q_wxyz / np.linalg.norm(q_wxyz)
    R = quat_wxyz_to_matrix(q_wxyz)
    assert_rotation(R)
    back = matrix_to_quat_wxyz(R)
    assert back[0] >= 0
    assert_close(np.linalg.norm(back), 1.0)
    assert min(np.abs(back - q).max(), np.abs(back + q).max()) < ATOL
    assert_close(quat_wxyz_to_matrix(back), R)


@SETTINGS
@given(quaternions())
def test_quaternion_orders_agree(q_wxyz: np.ndarray) -> None:
    q_xyzw = np.roll(q_wxyz, -1)
    assert_close(quat_xyzw_to_matrix(q_xyzw), quat_wxyz_to_matrix(q_wxyz))
    R = quat_wxyz_to_matrix(q_wxyz)
    assert_close(matrix_to_quat_xyzw(R), np.roll(matrix_to_quat_wxyz(R), -1))
    assert_close(SO3.from_quat_xyzw(q_xyzw).as_quat_wxyz(), SO3.from_quat_wxyz(q_wxyz).as_quat_wxyz())


@SETTINGS
@given(unit_vectors(), rotation_angle)
def test_quaternion_of_axis_angle(axis: np.ndarray, angle: float) -> None:
    # Defining identity: q = (cos θ/2, sin θ/2 · u), Hamilton convention, scalar first.
    q = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])
    assert_close(quat_wxyz_to_matrix(q), axis_angle_to_matrix(axis, angle))
    R = axis_angle_to_matrix(axis, angle)  # angles near π: trace ≈ −1, Shepperd picks a diagonal pivot
    back = matrix_to_quat_wxyz(R)
    assert min(np.abs(back - q).max(), np.abs(back + q).max()) < ATOL


@SETTINGS
@given(quaternions(), quaternions())
def test_quaternion_product_is_matrix_product(a: np.ndarray, b: np.ndarray) -> None:
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    w1, v1, w2, v2 = a[0], a[1:], b[0], b[1:]
    ab = np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
    assert_close(quat_wxyz_to_matrix(ab), quat_wxyz_to_matrix(a) @ quat_wxyz_to_matrix(b))


def test_quaternion_known_value() -> None:
    s = np.sqrt(0.5)
    assert_close(quat_xyzw_to_matrix([0, 0, s, s]), rot_z(np.pi / 2))
    assert_close(matrix_to_quat_xyzw(rot_z(np.pi / 2)), [0, 0, s, s])
    assert_close(matrix_to_quat_wxyz(np.diag([1.0, -1.0, -1.0])), [0, 1, 0, 0])  # π about x, w = 0


@SETTINGS
@given(unit_vectors(), rotation_angle)
def test_axis_angle_round_trip(axis: np.ndarray, angle: float) -> None:
    R = axis_angle_to_matrix(axis * 3.0, angle)  # the axis is normalised inside
    assert_rotation(R)
    assert_close(R, axis_angle_to_matrix(axis, angle))
    u, t = matrix_to_axis_angle(R)
    assert 0.0 <= t <= np.pi
    assert_close(np.linalg.norm(u), 1.0)
    assert_close(axis_angle_to_matrix(u, t), R)
    if angle < np.pi - 1e-13:
        # u · t (not u alone: for t ~ 1e-12 the axis is determined only to eps / t).
        assert_close(u * t, axis * angle)


def test_axis_angle_at_identity() -> None:
    u, t = matrix_to_axis_angle(np.eye(3))
    assert t == 0.0
    assert_close(u, [1.0, 0.0, 0.0])


@SETTINGS
@given(rotation_vectors())
def test_so3_class_conversions_match_functions(omega: np.ndarray) -> None:
    R = SO3.exp(omega)
    assert_close(R.as_matrix(), so3_exp(omega))
    assert_close(R.as_rpy(), matrix_to_rpy(R.matrix))
    assert_close(R.as_quat_xyzw(), matrix_to_quat_xyzw(R.matrix))
    u, t = R.as_axis_angle()
    assert_close(SO3.from_axis_angle(u, t).as_matrix(), R.as_matrix())
    assert_close(SO3.from_rpy_array(R.as_rpy()).as_matrix(), R.as_matrix())
    assert_close(SO3.from_quat_wxyz(R.as_quat_wxyz()).as_matrix(), R.as_matrix())


@SETTINGS
@given(st.lists(finite, min_size=3, max_size=3), rpys())
def test_se3_xyz_rpy_round_trip(xyz: list[float], rpy: np.ndarray) -> None:
    T = SE3.from_xyz_rpy(xyz, rpy)
    assert_close(T.translation(), xyz)
    assert_close(T.rotation().as_matrix(), rpy_to_matrix(rpy))
    xyz2, rpy2 = T.as_xyz_rpy()
    assert_close(SE3.from_xyz_rpy(xyz2, rpy2).as_matrix(), T.as_matrix())


@SETTINGS
@given(finite, finite, generic_angle)
def test_xyphi_round_trip(x: float, y: float, phi: float) -> None:
    T = xyphi_to_se2([x, y, phi])
    assert_rotation(T[:2, :2])
    back = se2_to_xyphi(T)
    assert_close(back[:2], [x, y])
    assert -np.pi <= back[2] <= np.pi
    assert_close([np.cos(back[2] - phi), np.sin(back[2] - phi)], [1.0, 0.0])  # equal on the circle (±π seam)
    # Lecture, 1-based: x = T13, y = T23, φ = atan2(T21, T22).
    assert back[0] == T[0, 2] and back[1] == T[1, 2]
    assert back[2] == np.arctan2(T[1, 0], T[1, 1])
    assert_close(SE2.from_xyphi(x, y, phi).as_xyphi(), back)
    assert_close(SE2.from_xyphi_array([x, y, phi]).as_matrix(), T)


def test_axis_angle_of_a_subnormal_angle() -> None:
    # |w| of a rotation vector ~1e-162 underflows in a plain norm (found by hypothesis)
    u, t = matrix_to_axis_angle(axis_angle_to_matrix(np.array([0.0, 0.0, 1.0]), 1.8061395937121853e-162))
    assert_close(u, [0.0, 0.0, 1.0])
    assert t == 1.8061395937121853e-162


def test_axis_angle_of_a_deeply_subnormal_angle() -> None:
    # w ~ 1e-313 carries few bits per component; the axis must still be a unit vector (found by hypothesis)
    axis = np.array([0.0, 0.7071067811865476, 0.7071067811865476])
    u, t = matrix_to_axis_angle(axis_angle_to_matrix(axis, 2.2250738585e-313))
    assert_close(np.linalg.norm(u), 1.0)
    assert_close(u * t, axis * 2.2250738585e-313)
