"""Array-level functions: closed forms against definitions and independent references."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinetree._errors import ConfigurationError, KinetreeError
from kinetree.spatial import (
    SpatialInputError,
    axis_angle_to_matrix,
    hat,
    homogeneous,
    inverse_transform,
    quat_wxyz_to_matrix,
    quat_xyzw_to_matrix,
    rot_x,
    rot_y,
    rot_z,
    rpy_to_matrix,
    se2_exp,
    se2_log,
    se3_exp,
    se3_log,
    so3_exp,
    so3_log,
    transform_points,
    vee,
)

from ._helpers import (
    ATOL,
    SETTINGS,
    assert_close,
    assert_rotation,
    expm_reference,
    finite,
    generic_angle,
    planar_twists,
    rotation_vectors,
    twist_matrix,
    twists,
    unit_vectors,
)

pytestmark = pytest.mark.filterwarnings("error")  # every branch must be computed without warnings


def test_elementary_rotations_known_values() -> None:
    c, s = np.cos(0.3), np.sin(0.3)
    assert_close(rot_x(0.3), [[1, 0, 0], [0, c, -s], [0, s, c]])
    assert_close(rot_y(0.3), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    assert_close(rot_z(0.3), [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    # Right-handed: Rz(π/2) maps x to y.
    assert_close(rot_z(np.pi / 2) @ [1.0, 0, 0], [0, 1, 0])


@SETTINGS
@given(generic_angle)
def test_elementary_rotations_are_axis_angle(theta: float) -> None:
    for rot, axis in ((rot_x, [1, 0, 0]), (rot_y, [0, 1, 0]), (rot_z, [0, 0, 1])):
        assert_rotation(rot(theta))
        assert_close(rot(theta), axis_angle_to_matrix(np.array(axis, float), theta))


@SETTINGS
@given(st.lists(finite, min_size=3, max_size=3), st.lists(finite, min_size=3, max_size=3))
def test_hat_is_cross_product_and_vee_inverts(w: list[float], p: list[float]) -> None:
    assert_close(hat(w) @ p, np.cross(w, p), atol=1e-12 * 25)  # entries up to 25 in magnitude
    assert_close(vee(hat(w)), w)


@SETTINGS
@given(rotation_vectors())
def test_so3_exp_matches_series_reference(omega: np.ndarray) -> None:
    R = so3_exp(omega)
    assert_rotation(R)
    assert_close(R, expm_reference(hat(omega)), atol=1e-13 * 10)  # reference rounding ~1e-14


@SETTINGS
@given(unit_vectors(), generic_angle)
def test_so3_exp_is_rodrigues(axis: np.ndarray, angle: float) -> None:
    assert_close(so3_exp(axis * angle), axis_angle_to_matrix(axis, angle))


@SETTINGS
@given(twists())
def test_se3_exp_matches_series_reference(twist: np.ndarray) -> None:
    T = se3_exp(twist)
    assert_rotation(T[:3, :3])
    assert_close(T[:3, :3], so3_exp(twist[3:]))
    # Translation entries are up to ~9 in magnitude; the reference's own rounding is ~1e-14 relative.
    assert_close(T, expm_reference(twist_matrix(twist)), atol=1e-12 * 10)


@SETTINGS
@given(st.lists(finite, min_size=3, max_size=3))
def test_se3_exp_of_pure_translation(v: list[float]) -> None:
    T = se3_exp(np.array(v + [0.0, 0.0, 0.0]))
    assert_close(T, homogeneous(np.eye(3), v))


@SETTINGS
@given(planar_twists())
def test_se2_exp_is_planar_se3_exp(twist: np.ndarray) -> None:
    vx, vy, w = twist
    T3 = se3_exp(np.array([vx, vy, 0.0, 0.0, 0.0, w]))
    T2 = se2_exp(twist)
    assert_close(T2[:2, :2], T3[:2, :2])
    assert_close(T2[:2, 2], T3[:2, 3], atol=1e-12 * 5)  # translation entries up to ~7
    assert_close(T2[2], [0, 0, 1])


@SETTINGS
@given(rotation_vectors())
def test_so3_log_inverts_exp(omega: np.ndarray) -> None:
    R = so3_exp(omega)
    w = so3_log(R)
    assert np.linalg.norm(w) <= np.pi + 1e-15
    assert_close(so3_exp(w), R)
    if np.linalg.norm(omega) < np.pi - 1e-13:  # exactly at π, ±ω are both valid logarithms
        assert_close(w, omega)
    else:
        assert min(np.abs(w - omega).max(), np.abs(w + omega).max()) < ATOL


@SETTINGS
@given(twists())
def test_se3_log_inverts_exp(twist: np.ndarray) -> None:
    T = se3_exp(twist)
    xi = se3_log(T)
    # Entries up to ~9; V⁻¹ amplifies rounding by at most |V⁻¹| ≈ 1 + π/2 near π.
    assert_close(se3_exp(xi), T, atol=1e-12 * 10)
    if np.linalg.norm(twist[3:]) < np.pi - 1e-13:
        assert_close(xi, twist, atol=1e-12 * 10)


@SETTINGS
@given(planar_twists())
def test_se2_log_inverts_exp(twist: np.ndarray) -> None:
    xi = se2_log(se2_exp(twist))
    assert_close(xi, twist, atol=1e-12 * 10)  # |v| up to 7 and (ω/2)cot(ω/2) → 0 at π


def test_exact_angle_pi_log() -> None:
    for axis in np.eye(3):
        R = so3_exp(np.pi * axis)
        assert_close(np.abs(so3_log(R)), np.pi * axis)
    R = np.diag([1.0, -1.0, -1.0])  # rotation by π about x, given exactly
    assert_close(so3_log(R), [np.pi, 0, 0])  # largest axis component positive when skew part is 0


@SETTINGS
@given(st.lists(st.floats(-1e-9, 1e-9), min_size=3, max_size=3))
def test_so3_small_angle_is_first_order(omega: list[float]) -> None:
    # exp(ω) = I + hat(ω) + O(|ω|²) and |ω|² ≤ 3e-18: the series branch must be exact to rounding.
    assert_close(so3_exp(omega), np.eye(3) + hat(omega), atol=1e-17)
    assert_close(so3_log(np.eye(3) + hat(omega)), omega, atol=1e-17)


@SETTINGS
@given(twists(), st.lists(finite, min_size=3, max_size=3))
def test_inverse_transform_and_transform_points(twist: np.ndarray, p: list[float]) -> None:
    T = se3_exp(twist)
    Ti = inverse_transform(T)
    assert_close(Ti @ T, np.eye(4), atol=1e-12 * 10)
    assert_close(T @ Ti, np.eye(4), atol=1e-12 * 10)
    assert_close(transform_points(T, p), (T @ np.append(p, 1.0))[:3], atol=1e-12 * 10)
    assert_close(transform_points(Ti, transform_points(T, p)), p, atol=1e-12 * 50)


@SETTINGS
@given(planar_twists(), st.lists(finite, min_size=2, max_size=2))
def test_inverse_transform_and_transform_points_planar(twist: np.ndarray, p: list[float]) -> None:
    T = se2_exp(twist)
    assert_close(inverse_transform(T) @ T, np.eye(3), atol=1e-12 * 10)
    assert_close(transform_points(T, p), (T @ np.append(p, 1.0))[:2], atol=1e-12 * 10)


def test_homogeneous_layout() -> None:
    T = homogeneous(rot_z(0.2), [1.0, 2.0, 3.0])
    assert T.shape == (4, 4)
    assert_close(T[:3, :3], rot_z(0.2))
    assert_close(T[:3, 3], [1, 2, 3])
    assert_close(T[3], [0, 0, 0, 1])
    T2 = homogeneous(np.eye(2), [4.0, 5.0])
    assert_close(T2, [[1, 0, 4], [0, 1, 5], [0, 0, 1]])


@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: rpy_to_matrix(np.zeros(2)), "(*batch, 3)"),
        (lambda: so3_log(np.eye(4)), "(4, 4)"),
        (lambda: se3_exp(np.zeros(3)), "(*batch, 6)"),
        (lambda: se3_log(np.eye(3)), "(3, 3)"),
        (lambda: homogeneous(np.eye(4), np.zeros(4)), "(*batch, 3, 3) or (*batch, 2, 2)"),
        (lambda: homogeneous(np.eye(3), np.zeros(2)), "(2,)"),
        (lambda: inverse_transform(np.eye(5)), "(5, 5)"),
        (lambda: transform_points(np.eye(4), np.zeros(2)), "(*batch, 3)"),
        (lambda: axis_angle_to_matrix(np.zeros(3), 1.0), "non-zero"),
        (lambda: quat_wxyz_to_matrix(np.zeros(4)), "non-zero quaternion"),
        (lambda: quat_xyzw_to_matrix(np.zeros((2, 4))), "non-zero quaternion"),
        (lambda: rot_x("abc"), "real numeric"),
        (lambda: so3_exp([[1, 2], [3, 4]]), "(2, 2)"),
    ],
)
def test_bad_input_raises_configuration_error(call, needle: str) -> None:
    with pytest.raises(SpatialInputError) as info:
        call()
    assert isinstance(info.value, ConfigurationError)
    assert isinstance(info.value, KinetreeError)
    assert isinstance(info.value, ValueError)
    assert needle in str(info.value)


def _series(x: float, coeffs: list[float]) -> float:
    return math.fsum(c * x**k for k, c in enumerate(coeffs))


@pytest.mark.parametrize("theta", [1e-9, 1e-6, 1e-4, 3e-3, 9.999e-3, 1e-2, 1.0001e-2, 2e-2, 0.0999, 0.1, 0.1001])
def test_series_coefficients_against_long_series(theta: float) -> None:
    # The short series in _exp_log against 12-term series (exact to rounding for θ ≤ 2e-2); relative 1e-15,
    # far below what the 1e-12 round trips can see, so a wrong higher-order coefficient is caught here.
    from kinetree.spatial import _exp_log as E

    x = theta * theta
    fact = math.factorial
    refs = {
        E._sin_over: [(-1) ** k / fact(2 * k + 1) for k in range(12)],
        E._one_minus_cos_over_sq: [(-1) ** k / fact(2 * k + 2) for k in range(12)],
        E._theta_minus_sin_over_cube: [(-1) ** k / fact(2 * k + 3) for k in range(12)],
        # (θ/2) cot(θ/2) = Σ (−1)ⁿ B₂ₙ θ²ⁿ / (2n)!  (Bernoulli numbers)
        E._half_cot_half: [1.0, -1 / 12, -1 / 720, -1 / 30240, -1 / 1209600, -1 / 47900160],
    }
    bad = []
    for fn, coeffs in refs.items():
        got = float(fn(np.array(theta)))
        want = _series(x, coeffs)
        rel = 4e-16  # two ulps
        if fn is E._theta_minus_sin_over_cube and theta >= E._SMALL_CANCEL:
            # Closed form θ − sin θ cancels: relative error up to 6 eps/θ²; it multiplies K² (norm θ²) in V,
            # so the absolute effect stays below 1e-15.
            rel = 6 * 2.2e-16 / theta**2
        if abs(got - want) > rel * abs(want):
            bad.append((fn.__name__, got, want))
    assert not bad, bad


@pytest.mark.parametrize("theta", [0.05, 0.0999, 0.1, 0.1001])
def test_se3_log_coefficient_against_long_series(theta: float) -> None:
    # D(θ) = (1 − (θ/2) cot(θ/2)) / θ² of V⁻¹, checked through se3_log of a known transform.
    D = _series(theta * theta, [1 / 12, 1 / 720, 1 / 30240, 1 / 1209600, 1 / 47900160, 1 / 1892437580.3])
    w = np.array([0.0, 0.0, theta])
    K = hat(w)
    v = np.array([0.3, -0.7, 0.2])
    T = se3_exp(np.concatenate([v, w]))
    V_inv = np.eye(3) - 0.5 * K + D * (K @ K)
    assert_close(se3_log(T)[:3], V_inv @ T[:3, 3], atol=1e-16)
