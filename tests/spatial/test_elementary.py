"""The lecture's elementary transforms (space: Rx..Tz, plane: R, Tx, Ty) and the planar 3R chain."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinetree.spatial import SE2, SE3, SO3, Rx, Ry, Rz, Tx, Ty, Tz, plane, rot_x, rot_y, rot_z, se2_to_xyphi

from ._helpers import ATOL, SETTINGS, assert_close, assert_rotation, finite, generic_angle

pytestmark = pytest.mark.filterwarnings("error")

lengths = st.floats(0.0, 3.0)


@SETTINGS
@given(generic_angle, finite)
def test_space_elementary_transforms(theta: float, d: float) -> None:
    for R, rot in ((Rx, rot_x), (Ry, rot_y), (Rz, rot_z)):
        T = R(theta)
        assert isinstance(T, SE3)
        assert_rotation(T.rotation().as_matrix())
        assert_close(T.rotation().as_matrix(), rot(theta))
        assert_close(T.translation(), np.zeros(3))
    for T, axis in ((Tx(d), 0), (Ty(d), 1), (Tz(d), 2)):
        assert_close(T.rotation().as_matrix(), np.eye(3))
        assert_close(T.translation(), d * np.eye(3)[axis])


@SETTINGS
@given(generic_angle, generic_angle, finite, finite)
def test_space_elementary_group_laws(a: float, b: float, d: float, e: float) -> None:
    for R in (Rx, Ry, Rz):
        assert_close((R(a) @ R(b)).as_matrix(), R(a + b).as_matrix())
        assert_close(R(a).inverse().as_matrix(), R(-a).as_matrix())
    for T in (Tx, Ty, Tz):
        assert_close((T(d) @ T(e)).as_matrix(), T(d + e).as_matrix(), atol=10 * ATOL)  # entries up to 10
    # A rotation about an axis commutes with a translation along the same axis.
    for R, T in ((Rx, Tx), (Ry, Ty), (Rz, Tz)):
        assert_close((R(a) @ T(d)).as_matrix(), (T(d) @ R(a)).as_matrix(), atol=10 * ATOL)


@SETTINGS
@given(generic_angle, lengths)
def test_rotate_then_translate_reads_left_to_right(theta: float, L: float) -> None:
    # Rz(θ) @ Tx(L): move along the rotated x axis, so the origin lands at L (cos θ, sin θ, 0).
    assert_close((Rz(theta) @ Tx(L)).translation(), [L * np.cos(theta), L * np.sin(theta), 0.0])
    assert_close((plane.R(theta) @ plane.Tx(L)).translation(), [L * np.cos(theta), L * np.sin(theta)])
    assert_close((plane.R(theta) @ plane.Ty(L)).translation(), [-L * np.sin(theta), L * np.cos(theta)])


@SETTINGS
@given(generic_angle, finite)
def test_plane_elementary_transforms(theta: float, d: float) -> None:
    T = plane.R(theta)
    assert isinstance(T, SE2)
    assert_rotation(T.rotation().as_matrix())
    assert_close(T.as_matrix(), [[np.cos(theta), -np.sin(theta), 0], [np.sin(theta), np.cos(theta), 0], [0, 0, 1]])
    assert_close(plane.Tx(d).as_matrix(), [[1, 0, d], [0, 1, 0], [0, 0, 1]])
    assert_close(plane.Ty(d).as_matrix(), [[1, 0, 0], [0, 1, d], [0, 0, 1]])
    # The plane is the xy-plane of space: SE2 R(θ) is the top-left block of SE3 Rz(θ).
    assert_close(Rz(theta).as_matrix()[:2, :2], T.as_matrix()[:2, :2])


def _wrap(a: np.ndarray) -> np.ndarray:
    """Wrap to (−π, π]."""
    w = np.mod(a + np.pi, 2 * np.pi) - np.pi
    return np.where(w == -np.pi, np.pi, w)


@SETTINGS
@given(generic_angle, generic_angle, generic_angle, lengths, lengths, lengths)
def test_planar_3r_chain_matches_trig(t1, t2, t3, L1, L2, L3) -> None:
    T_0_3 = plane.R(t1) @ plane.Tx(L1) @ plane.R(t2) @ plane.Tx(L2) @ plane.R(t3) @ plane.Tx(L3)
    x, y, phi = se2_to_xyphi(T_0_3.as_matrix())
    c1, c12, c123 = np.cos(t1), np.cos(t1 + t2), np.cos(t1 + t2 + t3)
    s1, s12, s123 = np.sin(t1), np.sin(t1 + t2), np.sin(t1 + t2 + t3)
    # Entries up to 9 and six products: 10·ATOL covers the accumulated rounding.
    assert_close(x, L1 * c1 + L2 * c12 + L3 * c123, atol=10 * ATOL)
    assert_close(y, L1 * s1 + L2 * s12 + L3 * s123, atol=10 * ATOL)
    # Compare angles on the circle (both sides may sit at the ±π seam).
    d = _wrap(phi - (t1 + t2 + t3))
    assert abs(d) < ATOL or abs(abs(d) - 2 * np.pi) < ATOL
    assert_close(T_0_3.as_xyphi(), [x, y, phi])


def test_planar_3r_chain_batched() -> None:
    rng = np.random.default_rng(7)
    t = rng.uniform(-np.pi, np.pi, size=(3, 1, 2, 3))
    L1, L2, L3 = 1.0, 0.7, np.array([0.2, 0.5])  # link length broadcasts against the (…, 2) batch
    T = plane.R(t[..., 0]) @ plane.Tx(L1) @ plane.R(t[..., 1]) @ plane.Tx(L2) @ plane.R(t[..., 2]) @ plane.Tx(L3)
    assert T.batch_shape == (3, 1, 2)
    s = np.cumsum(t, axis=-1)
    x = L1 * np.cos(s[..., 0]) + L2 * np.cos(s[..., 1]) + L3 * np.cos(s[..., 2])
    y = L1 * np.sin(s[..., 0]) + L2 * np.sin(s[..., 1]) + L3 * np.sin(s[..., 2])
    xyphi = T.as_xyphi()
    assert_close(xyphi[..., 0], x, atol=10 * ATOL)
    assert_close(xyphi[..., 1], y, atol=10 * ATOL)
    assert_close(np.cos(xyphi[..., 2] - s[..., 2]), np.ones((3, 1, 2)), atol=ATOL)


@SETTINGS
@given(generic_angle, generic_angle, generic_angle, st.lists(finite, min_size=3, max_size=3))
def test_urdf_origin_is_translation_then_rpy(r, p, y, xyz) -> None:
    # URDF <origin>: T = Trans(xyz) · Rz(y) Ry(p) Rx(r).
    T = Tx(xyz[0]) @ Ty(xyz[1]) @ Tz(xyz[2]) @ Rz(y) @ Ry(p) @ Rx(r)
    assert_close(T.as_matrix(), SE3.from_xyz_rpy(xyz, [r, p, y]).as_matrix(), atol=10 * ATOL)
    assert_close(T.rotation().as_matrix(), SO3.from_rpy(r, p, y).as_matrix())
