"""The native one-configuration path (``Plan.fk_one``, n = 1 of the batched kernels) against the exact reference:
every bundled and corpus robot (all links, leaves, the root; angles within limits, large and huge),
every joint type with mimic, what falls back to the general path, errors, pickling, auto dispatch."""

from __future__ import annotations

import zlib

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError
from kinetree.joints import JointType
from kinetree.robots import BUNDLED, bundled_path
from tests.conftest import CORPUS, corpus_id
from tests.engine._robots import SKIP, TOL, random_q, robot_all_types


@pytest.fixture
def one_entry(monkeypatch):
    """Every well-formed one-configuration call must take the one-configuration entry, never the batch
    path (the inputs it cannot take, below, go the general way: the same kernel with n = 1)."""
    from kinetree.engine import _compiled

    def refuse(*args):
        raise AssertionError("the batch path ran for one configuration")

    monkeypatch.setattr(_compiled, "run_fk_batch", refuse)


def _configs(robot, seed: int) -> list[np.ndarray]:
    qs = list(random_q(robot, seed, 6))  # half of them with revolute angles in ±50 rad
    huge = robot.neutral_configuration()
    for joint, c in zip(robot.joints, robot.coordinates):
        if joint.nq and joint.type in (JointType.CONTINUOUS, JointType.REVOLUTE):
            huge[c.start] = 1e6 + c.start  # beyond the batched kernels' polynomial range: libm here
    return qs + [robot.neutral_configuration(), huge]


def _check_single(robot, qs, links) -> None:
    for q in qs:
        ref = robot.fk(q, method="reference")
        T = robot.fk(q, method="fast")
        assert T.shape == ref.shape and T.flags.c_contiguous
        assert np.max(np.abs(T - ref), initial=0.0) <= TOL
        for link in links:
            one = robot.fk(q, link, method="fast")
            assert one.shape == (4, 4)
            assert np.max(np.abs(one - ref[robot.link_index(link)])) <= TOL, link


@pytest.mark.usefixtures("one_entry")
@pytest.mark.parametrize("name", list(BUNDLED))
def test_bundled_robots_every_link(name):
    robot = kinetree.load(bundled_path(name))
    _check_single(robot, _configs(robot, 11), robot.link_names)


@pytest.mark.usefixtures("one_entry")
@pytest.mark.parametrize("path", [p for p in CORPUS if corpus_id(p) not in SKIP], ids=corpus_id)
def test_corpus(path):
    robot = kinetree.load(path, strict=False)
    leaves = [link for link in robot.link_names if not robot.children(link)]
    _check_single(robot, _configs(robot, zlib.crc32(corpus_id(path).encode())), leaves[:8] + [robot.root_link])


@pytest.mark.usefixtures("one_entry")
def test_every_joint_type_and_mimic():
    robot = robot_all_types()  # planar, floating (quaternion normalised on use), prismatic, mimic
    qs = _configs(robot, 12)
    for q in qs:
        q[3:7] *= 2.5
    _check_single(robot, qs, robot.link_names)


def test_inputs_the_kernel_cannot_take_go_the_general_way():
    robot = kinetree.load(bundled_path("lecture_chain"))
    q = random_q(robot, 13, 1)[0]
    ref = robot.fk(q, method="reference")
    for variant in (q.tolist(), q.astype(np.float32), q.astype(">f8"), np.repeat(q, 2)[::2]):
        assert np.max(np.abs(robot.fk(variant) - ref)) <= 1e-6  # float32 input rounds q
    strided = np.repeat(q, 2)[::2]  # a float64 view with stride 16: the kernel takes any stride
    assert np.max(np.abs(robot.fk(strided) - ref)) <= TOL
    out = np.full(ref.shape, np.nan)
    assert robot.fk(q, out=out) is out and np.max(np.abs(out - ref)) <= TOL
    with pytest.raises(ConfigurationError, match="out must be"):
        robot.fk(q, out=np.empty(ref.shape)[:, :, ::-1])
    with pytest.raises(ConfigurationError, match="out must be"):
        robot.fk(q, out=np.empty(ref.shape, dtype=np.float32))
    with pytest.raises(ConfigurationError, match="nq = "):
        robot.fk(q[:-1])


def test_errors_are_the_references():
    robot = robot_all_types()
    q = random_q(robot, 14, 1)[0]
    robot.fk(q, method="fast")
    for bad_value in (np.nan, np.inf, -np.inf):
        bad = q.copy()
        bad[-1] = bad_value
        with pytest.raises(ConfigurationError, match="non-finite"):
            robot.fk(bad)
    zero = q.copy()
    zero[3:7] = 0.0
    with pytest.raises(ConfigurationError, match="floating joint 'float'"):
        robot.fk(zero)
    with pytest.raises(ConfigurationError, match="floating joint 'float'"):
        robot.fk(zero, robot.link_names[-1], method="fast")


def test_extreme_quaternions_and_out_overlapping_q():
    robot = robot_all_types()
    q = random_q(robot, 16, 1)[0]
    for scale in (1e-160, 1e-120, 1e120, 1e155):  # 2 / |quat|² beyond range: the reference's own answer
        big = q.copy()
        big[3:7] = q[3:7] * scale
        try:
            ref = robot.fk(big, method="reference")
        except ConfigurationError as e:
            with pytest.raises(ConfigurationError, match=str(e)[:40].replace("(", r"\(").replace(")", r"\)")):
                robot.fk(big)
        else:
            assert np.max(np.abs(robot.fk(big) - ref)) <= TOL, scale
    out = np.zeros((len(robot.link_names), 4, 4))
    for offset in (0, 5):
        shared = out.reshape(-1)[offset:offset + robot.nq]  # q is a view into out
        shared[:] = q
        assert np.max(np.abs(robot.fk(shared, out=out) - robot.fk(q, method="reference"))) <= TOL
