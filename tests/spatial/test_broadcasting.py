"""Every operation on batch shapes (), (1,), (3, 1, 2), and broadcasting of (3, 1, 2) with (2,) / (1, 2)."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree.spatial as ks
from kinetree.spatial import SE2, SE3, SO2, SO3, plane

from ._helpers import ATOL, assert_close

pytestmark = pytest.mark.filterwarnings("error")
BATCHES = [(), (1,), (3, 1, 2)]
PAIRS = [((3, 1, 2), (2,)), ((3, 1, 2), (1, 2)), ((2,), (3, 1, 2)), ((), (3, 1, 2)), ((1,), (1,))]


def _rng() -> np.random.Generator:
    return np.random.default_rng(1234)


def _rotvecs(batch: tuple[int, ...]) -> np.ndarray:
    rng = _rng()
    w = rng.normal(size=batch + (3,))
    w /= np.linalg.norm(w, axis=-1, keepdims=True)
    angles = rng.choice([0.0, 1e-9, 0.3, 2.0, np.pi - 1e-9, np.pi], size=batch)  # every branch in one batch
    return w * angles[..., None]


def _twists(batch):
    return np.concatenate([_rng().normal(size=batch + (3,)), _rotvecs(batch)], axis=-1)


def _planar(batch):
    rng = _rng()
    return np.concatenate([rng.normal(size=batch + (2,)), rng.uniform(-np.pi, np.pi, size=batch + (1,))], -1)


# (function, input maker, per-element trailing input shape, trailing output shape)
UNARY = [
    (ks.rot_x, lambda b: _rng().normal(size=b), (3, 3)),
    (ks.rot_y, lambda b: _rng().normal(size=b), (3, 3)),
    (ks.rot_z, lambda b: _rng().normal(size=b), (3, 3)),
    (ks.rpy_to_matrix, lambda b: _rng().normal(size=b + (3,)), (3, 3)),
    (ks.matrix_to_rpy, lambda b: ks.so3_exp(_rotvecs(b)), (3,)),
    (ks.quat_xyzw_to_matrix, lambda b: _rng().normal(size=b + (4,)), (3, 3)),
    (ks.quat_wxyz_to_matrix, lambda b: _rng().normal(size=b + (4,)), (3, 3)),
    (ks.matrix_to_quat_xyzw, lambda b: ks.so3_exp(_rotvecs(b)), (4,)),
    (ks.matrix_to_quat_wxyz, lambda b: ks.so3_exp(_rotvecs(b)), (4,)),
    (ks.so3_exp, _rotvecs, (3, 3)),
    (ks.so3_log, lambda b: ks.so3_exp(_rotvecs(b)), (3,)),
    (ks.se3_exp, _twists, (4, 4)),
    (ks.se3_log, lambda b: ks.se3_exp(_twists(b)), (6,)),
    (ks.se2_exp, _planar, (3, 3)),
    (ks.se2_log, lambda b: ks.se2_exp(_planar(b)), (3,)),
    (ks.se2_to_xyphi, lambda b: ks.se2_exp(_planar(b)), (3,)),
    (ks.xyphi_to_se2, _planar, (3, 3)),
    (ks.inverse_transform, lambda b: ks.se3_exp(_twists(b)), (4, 4)),
    (ks.inverse_transform, lambda b: ks.se2_exp(_planar(b)), (3, 3)),
    (ks.hat, _rotvecs, (3, 3)),
    (ks.vee, lambda b: ks.hat(_rotvecs(b)), (3,)),
]


def _elements(x: np.ndarray, trailing_in: int) -> list[np.ndarray]:
    batch = x.shape[: x.ndim - trailing_in]
    return [x[i] for i in np.ndindex(batch)] if batch else [x]


@pytest.mark.parametrize("batch", BATCHES, ids=str)
@pytest.mark.parametrize(("fn", "make", "out"), UNARY, ids=lambda v: getattr(v, "__name__", ""))
def test_unary_functions_batch_elementwise(fn, make, out, batch) -> None:
    x = make(batch)
    y = fn(x)
    assert y.shape == batch + out and y.dtype == np.float64
    trailing_in = x.ndim - len(batch)
    flat = [fn(e) for e in _elements(x, trailing_in)]
    assert_close(y.reshape((-1,) + out), np.stack(flat).reshape((-1,) + out), atol=ATOL)


@pytest.mark.parametrize("batch", BATCHES, ids=str)
def test_axis_angle_batched(batch) -> None:
    R = ks.so3_exp(_rotvecs(batch))
    axis, angle = ks.matrix_to_axis_angle(R)
    assert axis.shape == batch + (3,) and angle.shape == batch
    assert_close(ks.axis_angle_to_matrix(axis, angle), R, atol=ATOL)


@pytest.mark.parametrize(("ba", "bb"), PAIRS, ids=str)
def test_two_argument_functions_broadcast(ba, bb) -> None:
    expected = np.broadcast_shapes(ba, bb)
    R = ks.so3_exp(_rotvecs(ba))
    p = _rng().normal(size=bb + (3,))
    T = ks.homogeneous(R, p)
    assert T.shape == expected + (4, 4)
    assert_close(T[..., :3, :3], np.broadcast_to(R, expected + (3, 3)), atol=0.0)
    assert_close(T[..., :3, 3], np.broadcast_to(p, expected + (3,)), atol=0.0)
    assert ks.homogeneous(R[..., :2, :2], p[..., :2]).shape == expected + (3, 3)
    q = ks.transform_points(T[(0,) * len(expected)] if expected else T, p)
    assert q.shape == bb + (3,)
    pts = ks.transform_points(ks.se3_exp(_twists(ba)), p)
    assert pts.shape == expected + (3,)
    axis = _rng().normal(size=ba + (3,))
    angle = _rng().normal(size=bb)
    M = ks.axis_angle_to_matrix(axis, angle)
    assert M.shape == expected + (3, 3)
    assert_close(M, ks.so3_exp(axis / np.linalg.norm(axis, axis=-1, keepdims=True) * angle[..., None]), atol=ATOL)


TANGENTS = {SO2: lambda b: _planar(b)[..., 2:], SE2: _planar, SO3: _rotvecs, SE3: _twists}
POINT_DIM = {SO2: 2, SE2: 2, SO3: 3, SE3: 3}


@pytest.mark.parametrize("group", [SO2, SE2, SO3, SE3], ids=lambda g: g.__name__)
@pytest.mark.parametrize("batch", BATCHES, ids=str)
def test_group_methods_batch(group, batch) -> None:
    g = group.exp(TANGENTS[group](batch))
    assert g.batch_shape == batch
    n = g.as_matrix().shape[-1]
    assert group.identity(batch).as_matrix().shape == batch + (n, n)
    assert g.inverse().batch_shape == batch and (g @ g).batch_shape == batch
    assert g.log().shape == batch + TANGENTS[group](()).shape
    assert g.apply(np.zeros(POINT_DIM[group])).shape == batch + (POINT_DIM[group],)
    if batch:
        assert len(g) == batch[0]
        for i, gi in enumerate(g):
            assert_close(gi.as_matrix(), g.as_matrix()[i], atol=0.0)
        assert_close(g[0].as_matrix(), g.as_matrix()[0], atol=0.0)
        assert g[..., 0].batch_shape == batch[:-1]
        assert "batch_shape" in repr(g)
    else:
        with pytest.raises(TypeError, match="unbatched"):
            g[0]
        with pytest.raises(TypeError, match="unbatched"):
            len(g)


@pytest.mark.parametrize("group", [SO2, SE2, SO3, SE3], ids=lambda g: g.__name__)
@pytest.mark.parametrize(("ba", "bb"), PAIRS, ids=str)
def test_group_composition_broadcasts(group, ba, bb) -> None:
    a, b = group.exp(TANGENTS[group](ba)), group.exp(TANGENTS[group](bb))
    ab = a @ b
    expected = np.broadcast_shapes(ba, bb)
    assert ab.batch_shape == expected
    assert_close(ab.as_matrix(), a.as_matrix() @ b.as_matrix(), atol=ATOL)
    pts = _rng().normal(size=bb + (POINT_DIM[group],))
    assert_close(a.apply(pts), (a.as_matrix()[..., : POINT_DIM[group], : POINT_DIM[group]] @ pts[..., None])[..., 0]
                 + (a.as_matrix()[..., : POINT_DIM[group], -1] if group in (SE2, SE3) else 0.0), atol=ATOL)


@pytest.mark.parametrize("batch", BATCHES, ids=str)
def test_named_constructors_batch(batch) -> None:
    rng = _rng()
    r, p, y = rng.normal(size=(3,) + batch)
    assert SO3.from_rpy(r, p, y).batch_shape == batch
    assert SO3.from_rpy(r, 0.0, 0.0).batch_shape == batch  # scalars broadcast against arrays
    assert SO3.from_rpy_array(rng.normal(size=batch + (3,))).batch_shape == batch
    assert SO3.from_quat_xyzw(rng.normal(size=batch + (4,))).batch_shape == batch
    assert SO3.from_quat_wxyz(rng.normal(size=batch + (4,))).batch_shape == batch
    assert SO3.from_axis_angle(rng.normal(size=batch + (3,)), r).batch_shape == batch
    assert SO3.exp(_rotvecs(batch)).as_quat_wxyz().shape == batch + (4,)
    assert SO3.exp(_rotvecs(batch)).as_rpy().shape == batch + (3,)
    axis, angle = SO3.exp(_rotvecs(batch)).as_axis_angle()
    assert axis.shape == batch + (3,) and angle.shape == batch
    T = SE3.from_xyz_rpy(rng.normal(size=batch + (3,)), rng.normal(size=(3,)))
    assert T.batch_shape == batch and T.translation().shape == batch + (3,)
    assert T.rotation().batch_shape == batch
    assert SE3.from_translation(rng.normal(size=batch + (3,))).batch_shape == batch
    assert SE2.from_xyphi(r, p, 0.0).as_xyphi().shape == batch + (3,)
    assert SE2.from_xyphi_array(rng.normal(size=batch + (3,))).batch_shape == batch
    assert SO2.from_angle(r).as_angle().shape == batch
    for elem in (ks.Rx, ks.Ry, ks.Rz, ks.Tx, ks.Ty, ks.Tz, plane.R, plane.Tx, plane.Ty):
        assert elem(r).batch_shape == batch
