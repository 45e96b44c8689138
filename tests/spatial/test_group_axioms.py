"""Group axioms and value-type behaviour of SO2, SE2, SO3, SE3: identity, inverse, associativity, exp/log."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinetree._errors import ConfigurationError
from kinetree.spatial import SE2, SE3, SO2, SO3, SpatialInputError, rot_z

from ._helpers import ATOL, SETTINGS, assert_close, assert_rotation, finite, planar_twists, rotation_vectors, twists

pytestmark = pytest.mark.filterwarnings("error")

# (group, strategy of tangent vectors, tolerance). SE tolerances are 10× because translation entries reach ~10.
so2_tangents = planar_twists().map(lambda t: t[2:])
GROUPS = [
    (SO2, so2_tangents, ATOL),
    (SE2, planar_twists(), 10 * ATOL),
    (SO3, rotation_vectors(), ATOL),
    (SE3, twists(), 10 * ATOL),
]
IDS = ["SO2", "SE2", "SO3", "SE3"]
TANGENT_DIM = {SO2: 1, SE2: 3, SO3: 3, SE3: 6}


def _elements(strategy: st.SearchStrategy, group: type) -> st.SearchStrategy:
    return strategy.map(group.exp)


def _check_element(g) -> None:
    k = g._ROT_DIM
    assert_rotation(g.as_matrix()[..., :k, :k])
    if g.as_matrix().shape[-1] > k:
        assert_close(g.as_matrix()[..., k, :], np.eye(k + 1)[k])


@pytest.mark.parametrize(("group", "tangents", "atol"), GROUPS, ids=IDS)
@SETTINGS
@given(data=st.data())
def test_identity_and_inverse(group, tangents, atol, data) -> None:
    g = data.draw(_elements(tangents, group))
    _check_element(g)
    n = g.as_matrix().shape[-1]
    eye = group.identity()
    assert_close((eye @ g).as_matrix(), g.as_matrix())
    assert_close((g @ eye).as_matrix(), g.as_matrix())
    assert_close((g @ g.inverse()).as_matrix(), np.eye(n), atol=atol)
    assert_close((g.inverse() @ g).as_matrix(), np.eye(n), atol=atol)
    assert_close(g.inverse().inverse().as_matrix(), g.as_matrix())
    _check_element(g.inverse())


@pytest.mark.parametrize(("group", "tangents", "atol"), GROUPS, ids=IDS)
@SETTINGS
@given(data=st.data())
def test_associativity_and_inverse_of_product(group, tangents, atol, data) -> None:
    a, b, c = (data.draw(_elements(tangents, group)) for _ in range(3))
    assert_close(((a @ b) @ c).as_matrix(), (a @ (b @ c)).as_matrix(), atol=10 * atol)  # three products
    assert_close((a @ b).inverse().as_matrix(), (b.inverse() @ a.inverse()).as_matrix(), atol=atol)
    _check_element(a @ b @ c)


@pytest.mark.parametrize(("group", "tangents", "atol"), GROUPS, ids=IDS)
@SETTINGS
@given(data=st.data())
def test_exp_log_round_trip(group, tangents, atol, data) -> None:
    xi = data.draw(tangents)
    g = group.exp(xi)
    back = g.log()
    assert back.shape == xi.shape
    assert_close(group.exp(back).as_matrix(), g.as_matrix(), atol=atol)
    rot = xi[-3:] if group in (SO3, SE3) else xi[-1:]
    if np.linalg.norm(rot) < np.pi - 1e-13:  # at exactly π the logarithm is unique only up to sign
        assert_close(back, xi, atol=atol)
        assert_close(g.inverse().log(), -xi, atol=atol)


@pytest.mark.parametrize(("group", "tangents", "atol"), GROUPS, ids=IDS)
@SETTINGS
@given(data=st.data())
def test_apply_matches_matrix_and_composition(group, tangents, atol, data) -> None:
    a, b = (data.draw(_elements(tangents, group)) for _ in range(2))
    k = a._ROT_DIM
    p = np.array(data.draw(st.lists(finite, min_size=k, max_size=k)))
    M = a.as_matrix()
    expected = M[:k, :k] @ p + (M[:k, k] if M.shape[-1] > k else 0.0)
    assert_close(a.apply(p), expected, atol=10 * atol)
    # p_a = T_a_b.apply(T_b_c.apply(p_c)) = (T_a_b @ T_b_c).apply(p_c)
    assert_close((a @ b).apply(p), a.apply(b.apply(p)), atol=100 * atol)  # entries up to ~30


@pytest.mark.parametrize("group", [SO2, SE2, SO3, SE3], ids=IDS)
def test_value_type_is_immutable_and_float64(group) -> None:
    g = group.identity((2,))
    assert g.matrix.dtype == np.float64
    with pytest.raises(ValueError):
        g.matrix[0, 0, 0] = 3.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        g.matrix = np.eye(3)  # type: ignore[misc]
    src = np.array(group.identity().as_matrix(), dtype=np.float32)
    h = group(src)
    src[0, 0] = 5.0
    assert h.matrix[0, 0] == 1.0 and h.matrix.dtype == np.float64  # stored a copy


@pytest.mark.parametrize("group", [SO2, SE2, SO3, SE3], ids=IDS)
def test_matmul_only_between_same_group(group) -> None:
    g = group.identity()
    n = g.as_matrix().shape[-1]
    with pytest.raises(TypeError, match="apply"):
        g @ np.zeros(n - 1)
    with pytest.raises(TypeError, match="apply"):
        np.eye(n) @ g
    other = SE3.identity() if group is not SE3 else SO3.identity()
    with pytest.raises(TypeError):
        g @ other


@pytest.mark.parametrize("group", [SO2, SE2, SO3, SE3], ids=IDS)
def test_from_matrix_validates(group) -> None:
    g = group.exp(np.full(TANGENT_DIM[group], 0.3))
    assert_close(group.from_matrix(g.as_matrix()).as_matrix(), g.as_matrix())
    n = g.as_matrix().shape[-1]
    k = group._ROT_DIM
    bad = np.array(g.as_matrix())
    bad[..., :k, :k] *= 1.001
    with pytest.raises(SpatialInputError, match=r"RᵀR − I\| = 0.002"):
        group.from_matrix(bad)
    assert group.from_matrix(bad, atol=0.01).matrix.shape == (n, n)
    reflect = np.array(g.as_matrix())
    reflect[..., 0, :k] *= -1
    with pytest.raises(SpatialInputError, match="det"):
        group.from_matrix(reflect)
    with pytest.raises(ConfigurationError, match=rf"\(\*batch, {n}, {n}\); got shape \({n + 1}, {n + 1}\)"):
        group.from_matrix(np.eye(n + 1))
    with pytest.raises(SpatialInputError, match="non-finite"):
        group.from_matrix(np.full((n, n), np.nan))
    if n > k:
        last = np.array(g.as_matrix())
        last[k, 0] = 0.5
        with pytest.raises(SpatialInputError, match="last row"):
            group.from_matrix(last)


def test_se3_composition_of_parts() -> None:
    R = SO3.from_rpy(0.1, -0.4, 2.0)
    T = SE3.from_rotation_and_translation(R, [1.0, 2.0, 3.0])
    assert_close(T.rotation().as_matrix(), R.as_matrix())
    assert_close(T.translation(), [1, 2, 3])
    assert_close((SE3.from_translation([1.0, 2.0, 3.0]) @ SE3.from_rotation(R)).as_matrix(), T.as_matrix())
    assert isinstance(T.rotation(), SO3) and not isinstance(T, SO3)
    with pytest.raises(TypeError):
        SE3.from_rotation_and_translation(rot_z(0.1), [0, 0, 0])  # an array, not an SO3
    P = SE2.from_rotation_and_translation(SO2.from_angle(0.7), [1.0, -1.0])
    assert_close(P.as_xyphi(), [1.0, -1.0, 0.7])
    assert_close(P.rotation().as_angle(), 0.7)
    assert_close(P.translation(), [1, -1])


def test_repr_is_short() -> None:
    assert repr(SE3.from_xyz_rpy([1.0, 2.0, 3.0], [0.1, 0.0, 0.0])) == "SE3(xyz=[1, 2, 3], rpy=[0.1, 0, 0])"
    assert repr(SO3.identity()) == "SO3(rpy=[0, 0, 0])"
    assert repr(SO2.from_angle(0.5)) == "SO2(theta=0.5)"
    assert repr(SE2.from_xyphi(1.0, 2.0, 0.5)) == "SE2(xyphi=[1, 2, 0.5])"
    assert repr(SE3.identity((3, 1, 2))) == "SE3(batch_shape=(3, 1, 2))"
