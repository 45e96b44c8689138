"""Joint motion for every type and arbitrary axes, and the lecture's table of pairs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinetree import ConfigurationError, ModelError
from kinetree.joints import (
    Joint,
    JointType,
    Limits,
    Mimic,
    PairType,
    Space,
    pair_freedom,
    pair_of_joint_type,
    planar_basis,
)
from kinetree.spatial import axis_angle_to_matrix, quat_xyzw_to_matrix

axes = st.tuples(*[st.floats(-5, 5, allow_nan=False) for _ in range(3)]).filter(
    lambda a: np.linalg.norm(a) > 1e-3)


@given(axes, st.floats(-10, 10))
def test_prismatic_moves_exactly_q_metres_along_the_unit_axis(axis, q):
    j = Joint("p", JointType.PRISMATIC, "a", "b", axis=axis, limits=Limits(-10, 10))
    M = j.motion(np.array([q]))
    n = np.asarray(axis) / np.linalg.norm(axis)
    np.testing.assert_allclose(M[:3, 3], q * n, atol=1e-14)
    assert np.linalg.norm(M[:3, 3]) == pytest.approx(abs(q), abs=1e-13)
    np.testing.assert_array_equal(M[:3, :3], np.eye(3))


@given(axes, st.floats(-10, 10))
def test_revolute_turns_about_unit_axis_orthonormally(axis, q):
    j = Joint("r", JointType.REVOLUTE, "a", "b", axis=axis, limits=Limits(-10, 10))
    R = j.motion(np.array([q]))[:3, :3]
    n = np.asarray(axis) / np.linalg.norm(axis)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-14)
    np.testing.assert_allclose(R @ n, n, atol=1e-14)  # the axis is fixed
    np.testing.assert_allclose(R, axis_angle_to_matrix(n, q), atol=1e-15)


@pytest.mark.parametrize("axis, e1, e2", [
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
    ((1, 0, 0), (0, 1, 0), (0, 0, 1)), ((-1, 0, 0), (0, -1, 0), (0, 0, 1)),
    ((0, 1, 0), (0, 0, 1), (1, 0, 0)), ((0, -1, 0), (0, 0, -1), (1, 0, 0)),
])
def test_planar_basis_aligned(axis, e1, e2):
    b1, b2 = planar_basis(np.array(axis, float))
    np.testing.assert_array_equal(b1, e1)
    np.testing.assert_array_equal(b2, e2)


@given(axes)
def test_planar_basis_is_right_handed_in_plane(axis):
    n = np.asarray(axis) / np.linalg.norm(axis)
    e1, e2 = planar_basis(n)
    np.testing.assert_allclose(np.cross(e1, e2), n, atol=1e-14)
    assert abs(e1 @ n) < 1e-14 and abs(e2 @ n) < 1e-14


@given(axes, st.floats(-3, 3), st.floats(-3, 3), st.floats(-10, 10))
def test_planar_motion_stays_in_plane(axis, u, v, theta):
    j = Joint("e", JointType.PLANAR, "a", "b", axis=axis)
    n = np.asarray(axis) / np.linalg.norm(axis)
    M = j.motion(np.array([u, v, theta]))
    e1, e2 = planar_basis(n)
    np.testing.assert_allclose(M[:3, 3], u * e1 + v * e2, atol=1e-13)
    np.testing.assert_allclose(M[:3, :3], axis_angle_to_matrix(n, theta), atol=1e-15)
    assert abs(M[:3, 3] @ n) < 1e-12


def test_floating_layout_xyz_quat_xyzw():
    j = Joint("f", JointType.FLOATING, "a", "b")
    quat = np.array([0.1, -0.2, 0.3, 0.9])
    M = j.motion(np.array([1.0, 2.0, 3.0, *quat]))
    np.testing.assert_allclose(M[:3, 3], [1, 2, 3])
    np.testing.assert_allclose(M[:3, :3], quat_xyzw_to_matrix(quat / np.linalg.norm(quat)), atol=1e-15)
    assert JointType.FLOATING.nq == 7 and JointType.FLOATING.dof == 6


def test_motion_batches():
    j = Joint("r", JointType.REVOLUTE, "a", "b", axis=(0, 0, 1), limits=Limits(-1, 1))
    for shape in [(), (1,), (3, 1, 2)]:
        assert j.motion(np.zeros(shape + (1,))).shape == shape + (4, 4)
    with pytest.raises(ConfigurationError, match="takes 1 coordinates"):
        j.motion(np.zeros(2))


def test_joint_validation():
    with pytest.raises(ModelError, match="non-zero 3-vector"):
        Joint("r", JointType.REVOLUTE, "a", "b", axis=(0, 0, 0))
    with pytest.raises(ModelError, match="cannot mimic"):
        Joint("e", JointType.PLANAR, "a", "b", mimic=Mimic("x"))
    with pytest.raises(ModelError, match="greater than upper"):
        Limits(1.0, 0.0)
    with pytest.raises(ModelError, match="valid types are: 'fixed', 'revolute'"):
        JointType.parse("hinge")
    assert Joint("r", JointType.REVOLUTE, "a", "b", axis=(0, 0, 2)).axis == (0.0, 0.0, 1.0)


def test_joint_types_nq_dof():
    assert [t.nq for t in JointType] == [0, 1, 1, 1, 3, 7]
    assert [t.dof for t in JointType] == [0, 1, 1, 1, 3, 6]


# The lecture's table: f and c with f + c = m.
@pytest.mark.parametrize("pair, f, c_planar, c_spatial", [
    ("R", 1, 2, 5), ("P", 1, 2, 5), ("H", 1, None, 5), ("C", 2, None, 4), ("U", 2, None, 4),
    ("S", 3, None, 3), ("fixed", 0, 3, 6),
])
def test_lecture_pair_table(pair, f, c_planar, c_spatial):
    p = PairType.parse(pair)
    assert pair_freedom(p, Space.SPATIAL).dof == f
    assert pair_freedom(p, Space.SPATIAL).constraints == c_spatial
    if c_planar is None:
        with pytest.raises(ModelError, match="spatial only"):
            pair_freedom(p, Space.PLANAR)
    else:
        assert pair_freedom(p, Space.PLANAR).constraints == c_planar


def test_pair_of_joint_type():
    assert pair_of_joint_type(JointType.CONTINUOUS) is PairType.R
    assert pair_of_joint_type(JointType.PLANAR) is PairType.E
    with pytest.raises(ModelError, match="valid types"):
        PairType.parse("Q")


@pytest.mark.parametrize("axis", [(1e308, 1e308, 0.0), (1e-200, 1e-200, 0.0), (0.0, -1e-310, 0.0)])
def test_axis_normalisation_without_overflow(axis):
    j = Joint("r", JointType.REVOLUTE, "a", "b", axis=axis, limits=Limits(-1, 1))
    assert np.linalg.norm(j.axis) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(j.axis, np.sign(axis) / np.sqrt(np.count_nonzero(axis)), atol=1e-15)


def test_zero_floating_quaternion_names_the_joint():
    j = Joint("base_free", JointType.FLOATING, "a", "b")
    with pytest.raises(ConfigurationError, match="base_free"):
        j.motion(np.zeros(7))
