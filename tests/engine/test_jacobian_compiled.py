"""The native Jacobian kernels (``kinetree.compile(robot, link).jacobian``): every frame and a reference
point against the reference, batched and one configuration; a row's Jacobian is its own (huge angles,
non-finite q), whatever the threads; one configuration takes the same kernel whichever way the call goes;
q overlapping out."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError
from kinetree.engine import JacobianFrame
from tests.conftest import CORPUS, corpus_id
from tests.engine._robots import TOL, random_q, robot_general_axes_and_mimic

FRAMES = ("world", "local", "local_world_aligned")


def _cases():
    """(robot, links): general axes and mimic joints on a tree, a chain, two corpus arms."""
    yield robot_general_axes_and_mimic(), ("l4", "l6", "l8")
    yield kinetree.load("lecture_chain"), ("flange",)
    for cid, link in (("panda_description/urdf/panda.urdf", "panda_hand"), ("ur_description/urdf/ur5_robot.urdf",
                                                                           "tool0")):
        yield kinetree.load(next(p for p in CORPUS if corpus_id(p) == cid)), (link,)


def _scale(robot):
    return max(1.0, robot.arrays.length_scale)


@pytest.mark.parametrize(("robot", "links"), list(_cases()), ids=lambda x: getattr(x, "name", ""))
def test_every_frame_against_the_reference(robot, links):
    q = random_q(robot, 7, 300)
    point = np.random.default_rng(1).uniform(-0.3, 0.3, (300, 3))
    for link in links:
        engine = kinetree.compile(robot, link)
        for frame in FRAMES:
            ref = robot.jacobian(q, link, frame=frame, method="reference")
            got = engine.jacobian(q, frame=frame)
            assert np.max(np.abs(got - ref)) <= TOL * _scale(robot), (link, frame)
            one = engine.jacobian(q[3], frame=frame)
            assert np.max(np.abs(one - ref[3])) <= TOL * _scale(robot), (link, frame)
            if frame != "world":
                ref = robot.jacobian(q, link, frame=frame, point=point, method="reference")
                assert np.max(np.abs(engine.jacobian(q, frame=frame, point=point) - ref)) <= TOL * _scale(robot)
                assert np.max(np.abs(engine.jacobian(q[5], frame=frame, point=point[5]) - ref[5])) <= TOL


def test_a_row_is_its_own():
    robot = robot_general_axes_and_mimic()
    engine = kinetree.compile(robot, "l6")
    q = random_q(robot, 3, 1000)
    clean = engine.jacobian(q)
    q[500, 0] = 3.3e6  # beyond the polynomial's range: that row elsewhere
    mixed = engine.jacobian(q)
    rows = np.arange(1000) != 500
    assert np.array_equal(mixed[rows], clean[rows])
    ref = robot.jacobian(q[500], "l6", method="reference")
    assert np.max(np.abs(mixed[500] - ref)) <= 1e-9  # (an angle of 3e6 rad: its rounding is 1e-10 rad)
    assert np.array_equal(mixed[500], engine.jacobian(q[499:501])[1])
    q[200, 1] = np.nan
    with pytest.raises(ConfigurationError, match="finite"):
        engine.jacobian(q)


def test_threads_and_batch_size_do_not_change_a_row():
    robot = kinetree.load(next(p for p in CORPUS if corpus_id(p) == "panda_description/urdf/panda.urdf"))
    q = random_q(robot, 11, 40_000)
    one = kinetree.compile(robot, "panda_hand", threads=1).jacobian(q)
    for threads in (2, 3, 8):
        assert np.array_equal(kinetree.compile(robot, "panda_hand", threads=threads).jacobian(q), one)
    engine = kinetree.compile(robot, "panda_hand")
    assert np.array_equal(engine.jacobian(q[:3]), one[:3])
    assert np.array_equal(engine.jacobian(q[39_999]), one[39_999])
    assert np.array_equal(engine.jacobian(q[::-1])[::-1], one)  # a row's position in the batch


def test_one_configuration_takes_one_kernel_whichever_way():
    robot = kinetree.load("lecture_chain")
    engine = kinetree.compile(robot, robot.link_names[-1])
    q = random_q(robot, 2, 1)[0]
    fast = engine.jacobian(q)
    with pytest.raises(ConfigurationError, match="C-contiguous"):
        engine.jacobian(q, out=np.empty((6, 2 * robot.dof))[:, ::2])
    assert np.array_equal(engine.jacobian(q, out=np.empty((1, 6, robot.dof))[0]), fast)
    assert np.array_equal(engine.jacobian(list(q)), fast)
    assert np.array_equal(engine.jacobian(q, point=np.zeros(3)), fast)
    assert np.array_equal(engine.jacobian(q, frame=JacobianFrame.LOCAL_WORLD_ALIGNED), fast)
    big = np.empty(6 * robot.dof + robot.nq)  # q read from out's own memory
    out = big[:6 * robot.dof].reshape(6, robot.dof)
    big[6 * robot.dof - robot.nq:6 * robot.dof] = q
    q_view = big[6 * robot.dof - robot.nq:6 * robot.dof]
    assert np.array_equal(engine.jacobian(q_view, out=out), fast)
    with pytest.raises(ConfigurationError, match="shape"):
        engine.jacobian(q, out=np.empty((6, robot.dof + 1)))
    q[0] = 2e6  # beyond the polynomial: the reference
    assert np.max(np.abs(engine.jacobian(q) - robot.jacobian(q, robot.link_names[-1], method="reference"))) <= 1e-9
