"""The compiled FK path against the exact reference: bundled robots, the example-robot-data corpus,
every joint type (planar, floating, general axes, mimic), large angles, ``out=``, errors, dispatch."""

from __future__ import annotations

import zlib

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError, KinetreeError
from kinetree.engine import _dispatch, _engine
from kinetree.joints import Joint, JointType, Mimic
from kinetree.model import Robot
from kinetree.robots import BUNDLED, bundled_path

from tests.conftest import CORPUS, corpus_id

pytest.importorskip("numba")

TOL = 1e-12
SKIP = {"ur_description/urdf/ur3.urdf"}  # not a robot (see test_pinocchio_corpus)


def _random_q(robot: Robot, seed: int, n: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = robot.random_configuration(rng, (n,))
    for joint, c in zip(robot.joints, robot.coordinates):  # large angles: argument reduction
        if joint.nq and joint.type in (JointType.CONTINUOUS, JointType.REVOLUTE):
            q[: n // 2, c.start] = rng.uniform(-50.0, 50.0, size=n // 2)
    return q


def _check(robot: Robot, q: np.ndarray, links=None) -> None:
    ref = robot.fk(q, method="reference")
    fast = robot.fk(q, method="fast")
    assert fast.shape == ref.shape
    assert np.max(np.abs(fast - ref), initial=0.0) <= TOL
    for link in links if links is not None else robot.link_names:
        i = robot.link_index(link)
        one = robot.fk(q, link, method="fast")
        assert np.max(np.abs(one - ref[..., i, :, :]), initial=0.0) <= TOL, link


@pytest.mark.parametrize("name", list(BUNDLED))
def test_bundled_robots(name):
    robot = kinetree.load(bundled_path(name))
    _check(robot, _random_q(robot, 1, 40))
    _check(robot, robot.neutral_configuration())


def _corpus():
    return [p for p in CORPUS if corpus_id(p) not in SKIP]


@pytest.mark.parametrize("path", _corpus(), ids=corpus_id)
def test_corpus(path):
    robot = kinetree.load(path, strict=False)
    q = _random_q(robot, zlib.crc32(corpus_id(path).encode()), 24)
    leaves = [link for link in robot.link_names if not robot.children(link)]
    _check(robot, q, links=leaves[:6] + [robot.root_link])


def test_parallel_kernel_and_batch_shapes():
    robot = kinetree.load(next(p for p in CORPUS if corpus_id(p) == "panda_description/urdf/panda.urdf"))
    q = _random_q(robot, 7, 3 * (8000 + 41)).reshape(3, -1, robot.nq)  # parallel, ragged tail
    _check(robot, q, links=["panda_hand", "panda_link4"])
    assert robot.fk(q[:, :0], method="fast").shape == (3, 0, len(robot.link_names), 4, 4)


def test_huge_angles_use_libm():
    robot = kinetree.load(bundled_path("planar_3r"))
    q = np.array([[1e6, -3e7, 2.5e5], [1e5 + 0.1, 12345.6, -99999.9]])
    _check(robot, q)


def test_sincos_polynomial_accuracy():
    from kinetree.engine._kernels import sincos_array

    x = np.concatenate([np.random.default_rng(0).uniform(-1e5, 1e5, 200_000),
                        np.arange(-400, 400) * (np.pi / 2), [0.0, -0.0, 1e-300, 5e-324]])
    s, c = np.empty_like(x), np.empty_like(x)
    sincos_array(x, s, c)
    assert np.max(np.abs(s - np.sin(x))) <= 3.3e-16
    assert np.max(np.abs(c - np.cos(x))) <= 3.3e-16


def T(xyz, rpy) -> np.ndarray:
    """The 4×4 pose of a URDF origin: rotation ``rpy`` then translation ``xyz``."""
    from kinetree.spatial import rpy_to_matrix

    M = np.eye(4)
    M[:3, :3], M[:3, 3] = rpy_to_matrix(rpy), xyz
    return M


def _robot_all_types() -> Robot:
    joints = [
        Joint("float", JointType.FLOATING, "world", "base", T((0.1, 0, 0.2), (0.3, 0.2, 0.1))),
        Joint("plane", JointType.PLANAR, "base", "cart", T((0, 0.1, 0), (0, 0, 0)), axis=(0.2, 0.3, 1.0)),
        Joint("plane_z", JointType.PLANAR, "cart", "cart2", axis=(0, 0, -1)),
        Joint("r_gen", JointType.REVOLUTE, "cart2", "l1", T((0.1, 0.2, 0.3), (1.0, -0.5, 2.0)),
              axis=(1.0, 2.0, -0.5)),
        Joint("p_gen", JointType.PRISMATIC, "l1", "l2", T((0, 0, 0.3), (0, np.pi / 2, 0)), axis=(0.0, 1.0, 1.0)),
        Joint("r_neg", JointType.CONTINUOUS, "l2", "l3", T((0.2, 0, 0), (np.pi / 2, 0, -np.pi / 2)),
              axis=(0, -1, 0)),
        Joint("p_x", JointType.PRISMATIC, "l3", "l4", axis=(-1, 0, 0)),
        Joint("fix", JointType.FIXED, "l4", "l5", T((0.1, 0.1, 0.1), (0.1, 0.2, 0.3))),
        Joint("mim", JointType.REVOLUTE, "l5", "l6", T((0, 0, 0.1), (0, 0, np.pi)), axis=(1, 0, 0),
              mimic=Mimic("r_neg", -1.5, 0.25)),
        Joint("mim2", JointType.PRISMATIC, "l3", "l7", axis=(0, 0, 1), mimic=Mimic("p_x", 2.0, -0.1)),
    ]
    links = ["world", "base", "cart", "cart2", "l1", "l2", "l3", "l4", "l5", "l6", "l7"]
    return Robot.from_joints("all_types", links, joints)


def test_every_joint_type_and_mimic():
    robot = _robot_all_types()
    q = _random_q(robot, 3, 50)
    q[:, 3:7] *= np.random.default_rng(4).uniform(0.1, 3.0, (50, 1))  # quaternion normalised on use
    _check(robot, q)


def test_out_parameter():
    robot = kinetree.load(bundled_path("lecture_chain"))
    q = _random_q(robot, 5, 10)
    for method in ("fast", "reference", "auto"):
        out = np.full((10, len(robot.link_names), 4, 4), np.nan)
        assert robot.fk(q, out=out, method=method) is out
        assert np.max(np.abs(out - robot.fk(q, method="reference"))) <= TOL
        out1 = np.empty((10, 4, 4))
        assert robot.fk(q, "link3", out=out1, method=method) is out1
    with pytest.raises(ConfigurationError, match="out must be"):
        robot.fk(q, out=np.empty((10, 4, 4)), method="fast")
    with pytest.raises(ConfigurationError, match="out must be"):
        robot.fk(q, out=np.empty((10, 4, 4)), method="reference")
    with pytest.raises(ConfigurationError, match="method must be"):
        robot.fk(q, method="turbo")


def test_invalid_configurations_raise_as_reference():
    robot = _robot_all_types()
    q = _random_q(robot, 6, 4)
    for bad_value in (np.nan, np.inf):
        bad = q.copy()
        bad[2, -1] = bad_value
        with pytest.raises(ConfigurationError, match="non-finite"):
            robot.fk(bad, method="fast")
    zero = q.copy()
    zero[1, 3:7] = 0.0
    with pytest.raises(ConfigurationError, match="floating joint 'float'"):
        robot.fk(zero, method="fast")
    with pytest.raises(ConfigurationError, match="nq = "):
        robot.fk(q[:, :-1], method="fast")
    assert np.allclose(robot.fk(q.tolist(), method="fast"), robot.fk(q, method="reference"), atol=TOL)


def test_without_numba_falls_back_to_reference(monkeypatch):
    robot = kinetree.load(bundled_path("scara"))
    q = _random_q(robot, 8, 300)
    monkeypatch.setattr(_engine, "_available", [False])
    monkeypatch.setattr(_dispatch, "_COMPILED", None)
    assert np.array_equal(robot.fk(q), robot.fk(q, method="reference"))  # auto: the reference itself
    assert np.array_equal(robot.fk(q[0]), robot.fk(q[0], method="reference"))
    with pytest.raises(KinetreeError, match=r"kinetree\[fast\]"):
        robot.fk(q, method="fast")


def test_a_robot_is_freed_with_its_compiled_plan():
    import gc
    import weakref

    robot = kinetree.load(bundled_path("scara"))
    robot.fk(_random_q(robot, 9, 100), method="fast")
    robot.fk(_random_q(robot, 9, 100), "tool", method="fast")
    robot.fk(robot.neutral_configuration(), method="fast")
    alive = weakref.ref(robot)
    del robot
    gc.collect()
    assert alive() is None  # the plan cache is weak-keyed: nothing in it may hold the robot


def test_the_suite_compiles_into_a_temporary_cache():
    import tempfile
    from pathlib import Path

    from kinetree.engine._codegen import cache_dir

    tmp = Path(tempfile.gettempdir()).resolve()
    assert tmp in cache_dir().resolve().parents
    import numba

    assert tmp in Path(numba.config.CACHE_DIR).resolve().parents


def test_a_robot_stays_a_plain_value():
    import pickle

    robot = kinetree.load(bundled_path("scara"))
    q = _random_q(robot, 15, 1)[0]
    before = set(robot.__dict__)
    T = robot.fk(q, method="fast")
    robot.fk(q[None].repeat(3000, 0))
    robot.fk(q, "tool")
    from functools import cached_property

    derived = {name for name, v in vars(Robot).items() if isinstance(v, cached_property)}
    assert set(robot.__dict__) - before <= derived  # memoised derivations only: no compiled state, no counters
    copy = pickle.loads(pickle.dumps(robot))
    assert np.array_equal(copy.fk(q), T)
