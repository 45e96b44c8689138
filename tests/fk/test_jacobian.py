"""The spatial Jacobian against finite differences of FK, for every joint type and mimic joints."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree.engine import spatial_jacobian
from kinetree.spatial import so3_log
from tests.conftest import CORPUS, corpus_id


def _twist_fd(robot, q, link, dq, h=1e-6):
    """Base-frame twist of ``link`` for a q velocity ``dq``, by central differences."""
    T0, T1 = robot.fk(q - h * dq, link), robot.fk(q + h * dq, link)
    T = robot.fk(q, link)
    omega = (so3_log(T1[:3, :3] @ T[:3, :3].T) - so3_log(T0[:3, :3] @ T[:3, :3].T)) / (2 * h)
    pdot = (T1[:3, 3] - T0[:3, 3]) / (2 * h)
    return np.concatenate([pdot - np.cross(omega, T[:3, 3]), omega])


def _check(robot, link, seeds=3):
    rng = np.random.default_rng(0)
    for _ in range(seeds):
        q = robot.random_configuration(rng)
        J = spatial_jacobian(robot, q, link)
        assert J.shape == (6, robot.dof)
        for _k, name in enumerate(robot.joint_names):
            if robot.joint(name).type.nq != 1:
                continue
            dq = np.zeros(robot.nq)
            dq[robot.q_slice(name)] = 1.0
            col = kinetree.engine.velocity_columns(robot)[name]
            np.testing.assert_allclose(J[:, col][:, 0], _twist_fd(robot, q, link, dq), atol=1e-7)


@pytest.mark.parametrize("name", ["planar_3r", "lecture_chain", "scara", "urdf_exercise"])
def test_bundled(name):
    robot = kinetree.load(name)
    _check(robot, robot.link_names[-1])


@pytest.mark.parametrize("path", [p for p in CORPUS if corpus_id(p) in (
    "panda_description/urdf/panda.urdf", "ur_description/urdf/ur5_robot.urdf",
    "baxter_description/urdf/baxter.urdf")], ids=corpus_id)
def test_corpus_robots_with_mimic(path):
    robot = kinetree.load(path)
    for link in robot.link_names[-3:]:
        _check(robot, link, seeds=2)


def _robot(joint_xml: str):
    from kinetree.io import parse_urdf_string
    from kinetree.io._robot_from_urdf import robot_from_urdf

    return robot_from_urdf(parse_urdf_string(
        '<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
        f'{joint_xml}<joint name="r" type="revolute"><parent link="b"/><child link="c"/>'
        '<origin xyz="0.3 -0.2 0.5" rpy="0.2 0.4 -0.1"/><axis xyz="0.2 1 0.3"/>'
        '<limit lower="-2" upper="2" effort="1" velocity="1"/></joint></robot>'))


def test_planar_and_floating_columns_are_the_documented_twists():
    rng = np.random.default_rng(3)
    planar = _robot('<joint name="e" type="planar"><parent link="a"/><child link="b"/>'
                    '<origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.1"/><axis xyz="0.3 0.4 0.5"/></joint>')
    q = planar.random_configuration(rng)
    J = spatial_jacobian(planar, q, "c")
    for k in range(3):  # u̇, v̇, θ̇ are derivatives of the planar coordinates themselves
        dq = np.zeros(4)
        dq[k] = 1.0
        np.testing.assert_allclose(J[:, k], _twist_fd(planar, q, "c", dq), atol=1e-7)
    free = _robot('<joint name="f" type="floating"><parent link="a"/><child link="b"/>'
                  '<origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.1"/></joint>')
    q = free.random_configuration(rng)
    J = spatial_jacobian(free, q, "c")
    for k in range(3):  # translations along the joint frame's axes: the position derivatives
        dq = np.zeros(8)
        dq[k] = 1.0
        np.testing.assert_allclose(J[:, k], _twist_fd(free, q, "c", dq), atol=1e-7)
    # rotations about the child frame's axes: T_child · exp(ε e_k) moves c with twist Ad(T_child)(0, e_k)
    from kinetree.spatial import rot_x, rot_y, rot_z

    T_b = free.fk(q, "b")
    for k, rot in enumerate((rot_x, rot_y, rot_z)):
        h = 1e-6
        R_plus, R_minus = T_b[:3, :3] @ rot(h), T_b[:3, :3] @ rot(-h)
        omega = (so3_log(R_plus @ T_b[:3, :3].T) - so3_log(R_minus @ T_b[:3, :3].T)) / (2 * h)
        np.testing.assert_allclose(J[3:, 3 + k], omega, atol=1e-7)
        np.testing.assert_allclose(J[:3, 3 + k], np.cross(T_b[:3, 3], omega), atol=1e-7)


def test_batched_shape():
    robot = kinetree.load("lecture_chain")
    q = robot.random_configuration(np.random.default_rng(0), (3, 1, 2))
    assert spatial_jacobian(robot, q, "flange").shape == (3, 1, 2, 6, 6)
