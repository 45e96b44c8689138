"""Symbolic Jacobians against ``robot.jacobian`` in all three frames at random configurations: the bundled
robots, the lecture's chains with named constants, every joint type, ``point=``, planar chains, a Panda
(its time and size bounded); errors that name the choices."""

from __future__ import annotations

import time

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError, Robot
from kinetree.planar import PlanarChain
from kinetree.robots import BUNDLED

sympy = pytest.importorskip("sympy")
from kinetree import symbolic  # noqa: E402 - after importorskip("sympy")
from tests.conftest import CORPUS, corpus_id  # noqa: E402 - after importorskip("sympy")
from tests.symbolic._helpers import LECTURE_CHAIN, SCARA, evaluate, every_joint_type, rpr_chain  # noqa: E402 - after importorskip("sympy")

TOL = 1e-10
FRAMES = ("world", "local_world_aligned", "local")


def _check_jacobian(robot, links=None, seeds=(0, 1), point=None):
    for link in links or robot.link_names[1:]:
        for frame in FRAMES:
            at = None if frame == "world" else point
            J = symbolic.jacobian(robot, link, frame=frame, point=at)
            assert J.shape == (6, robot.dof)
            for seed in seeds:
                q = robot.random_configuration(np.random.default_rng(seed))
                np.testing.assert_allclose(evaluate(J, robot, q), robot.jacobian(q, link, frame=frame, point=at,
                                                                                 method="reference"),
                                           rtol=0, atol=TOL, err_msg=f"{robot.name}: {link}, {frame}, seed {seed}")


@pytest.mark.parametrize("name", list(BUNDLED))
def test_every_link_of_every_bundled_robot(name):
    _check_jacobian(kinetree.load(name))


@pytest.mark.parametrize("text, params, seen", [(LECTURE_CHAIN, {"L": 0.5}, {"L"}),
                                                (SCARA, {"l0": 0.4, "l1": 0.35, "l2": 0.3}, {"l1", "l2"})])
def test_the_lecture_chains_with_named_constants(text, params, seen):
    robot = Robot.from_expression(text, params)  # (the SCARA's height l0 moves no velocity)
    names = {str(s) for s in symbolic.jacobian(robot, robot.link_names[-1]).free_symbols}
    assert seen <= names and names - {str(s) for s in symbolic.joint_symbols(robot)} <= set(params)
    _check_jacobian(robot, [robot.link_names[-1]])


@pytest.mark.parametrize("robot", every_joint_type(), ids=lambda r: r.name)
def test_every_joint_type_mimic_joints_and_a_point(robot):
    _check_jacobian(robot, seeds=(0,))
    _check_jacobian(robot, [robot.link_names[-1]], point=(0.05, -0.1, 0.2))


def test_a_symbolic_point():
    robot = kinetree.load("planar_3r")
    a = sympy.Symbol("a", real=True)
    J = symbolic.jacobian(robot, "gripper", point=(a, 0, 0))
    q = np.array([0.3, -0.5, 0.8])
    np.testing.assert_allclose(evaluate(J.subs(a, 0.25), robot, q),
                               robot.jacobian(q, "gripper", point=[0.25, 0, 0], method="reference"), atol=TOL)


def test_the_lecture_planar_arm_column_by_column():
    robot = Robot.from_expression("Rz(θ1) Tx(L1) Rz(θ2) Tx(L2)", {"L1": 1.0, "L2": 0.5})
    t1, t2, L1, L2 = sympy.symbols("theta1 theta2 L1 L2", real=True)
    J = symbolic.jacobian(robot, "flange")
    assert J[:2, :] == sympy.Matrix([[-L1 * sympy.sin(t1) - L2 * sympy.sin(t1 + t2), -L2 * sympy.sin(t1 + t2)],
                                     [L1 * sympy.cos(t1) + L2 * sympy.cos(t1 + t2), L2 * sympy.cos(t1 + t2)]])
    assert J[5, :] == sympy.Matrix([[1, 1]]) and J[2:5, :] == sympy.zeros(3, 2)


def test_the_local_jacobian_of_the_lecture_arm_is_compact():
    robot = Robot.from_expression("Rz(θ1) Tx(L1) Rz(θ2) Tx(L2)", {"L1": 1.0, "L2": 0.5})
    t2, L1, L2 = sympy.symbols("theta2 L1 L2", real=True)
    J = symbolic.jacobian(robot, "flange", frame="local")  # the README's example: not L2 sin²θ2 + L2 cos²θ2
    assert J[:2, :] == sympy.Matrix([[L1 * sympy.sin(t2), 0], [L1 * sympy.cos(t2) + L2, L2]])
    q = robot.random_configuration(np.random.default_rng(0))
    np.testing.assert_allclose(evaluate(J, robot, q), robot.jacobian(q, "flange", frame="local"), atol=TOL)


def test_planar_chains():
    chain = rpr_chain()
    J = symbolic.jacobian(chain)
    assert J.shape == (3, 3)
    for seed in range(3):
        q = np.random.default_rng(seed).uniform(-1, 1, 3)
        np.testing.assert_allclose(evaluate(J, chain, q), chain.jacobian(q), atol=TOL)


def _panda() -> Robot:
    return kinetree.load(next(p for p in CORPUS if corpus_id(p) == "panda_description/urdf/panda.urdf"))


def test_a_panda_in_reasonable_time_and_size():
    robot = _panda()
    start = time.perf_counter()
    T = symbolic.fk(robot, "panda_hand")
    seconds = time.perf_counter() - start
    J = symbolic.jacobian(robot, "panda_hand")
    assert seconds < 20 and sympy.count_ops(T) < 2000  # measured: about 1 s, 1,621 (README)
    for seed in range(2):
        q = robot.random_configuration(np.random.default_rng(seed))
        np.testing.assert_allclose(evaluate(T, robot, q), robot.fk(q, "panda_hand", method="reference"), atol=TOL)
        np.testing.assert_allclose(evaluate(J, robot, q), robot.jacobian(q, "panda_hand", method="reference"),
                                   atol=TOL)


def test_errors_name_the_valid_choices():
    robot = kinetree.load("planar_3r")
    with pytest.raises(ConfigurationError, match="frame must be one of .*'world'"):
        symbolic.jacobian(robot, "gripper", frame="body")
    with pytest.raises(ConfigurationError, match="the 'world' Jacobian is the twist at the base origin"):
        symbolic.jacobian(robot, "gripper", frame="world", point=(0, 0, 1))
    with pytest.raises(ConfigurationError, match=r"point must be 3 values \(x, y, z in the link frame\), got 2"):
        symbolic.jacobian(robot, "gripper", point=(0, 1))
    with pytest.raises(ConfigurationError, match="name the link"):
        symbolic.jacobian(robot)
    with pytest.raises(ConfigurationError, match="give no link, frame or point"):
        symbolic.jacobian(PlanarChain.from_structure("RR", [1, 1]), frame="local")
