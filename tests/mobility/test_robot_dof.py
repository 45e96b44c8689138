"""DoF of robots: Σ f, mimic coupling, and the end effector's task-space rank."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree.mobility._robot_dof import robot_dof
from tests.conftest import CORPUS, corpus_id

PATHS = {corpus_id(p): p for p in CORPUS}


def test_planar_arm_has_three_task_freedoms():
    d = robot_dof(kinetree.load("planar_3r"))
    assert (d.sum_f, d.grubler, d.mobility, d.task_rank, d.link) == (3, 3, 3, 3, "gripper")
    assert d.breakdown() == "6(5 − 1 − 4) + 3 = 3"


def test_panda_is_redundant_by_one():
    robot = kinetree.load(PATHS["panda_description/urdf/panda.urdf"])
    d = robot_dof(robot, link="panda_link8")
    assert d.mobility == 8 and d.path_dof == 7 and d.task_rank == 6 and d.redundancy == 1
    assert "redundant by 1" in str(d)
    # the fingers: the second finger mimics the first; Grübler counts it, the mobility does not
    full = robot_dof(robot, link="panda_rightfinger")
    assert full.sum_f == 9 and full.mimic_joints == 1 and full.mobility == 8


def test_singular_configuration_has_lower_rank():
    robot = kinetree.load(PATHS["ur_description/urdf/ur5_robot.urdf"])
    generic = robot_dof(robot, link="ee_link")
    assert generic.task_rank == 6
    stretched = robot_dof(robot, link="ee_link", q=np.zeros(robot.nq))  # UR5 at zero: wrist singular
    assert stretched.task_rank < 6
    assert stretched.q == (0.0,) * robot.nq


def test_scara_and_lecture_chain():
    assert robot_dof(kinetree.load("scara")).task_rank == 4  # x, y, z and rotation about z
    assert robot_dof(kinetree.load("lecture_chain")).task_rank == 6


def test_to_dict_keys():
    keys = robot_dof(kinetree.load("scara")).to_dict().keys()
    assert {"space", "links", "joints", "grubler", "mobility", "dependent_constraints"} <= set(keys)


def test_unknown_link():
    with pytest.raises(kinetree.NameNotFoundError, match="gripper"):
        robot_dof(kinetree.load("planar_3r"), link="hand")
