"""The default end link on every example-robot-data robot: what it is for the robots people know, what it
must be for all (moved by an actuated joint, nothing moving below it but fingers, a leaf, a hand or a tool
frame), and the committed table docs/default_end_links.md is the current one."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

from kinetree.joints import JointType
from kinetree.model import default_end_link, end_link_choice
from kinetree.model._end_link import TOOL_WORDS
from tests.conftest import CORPUS, corpus_id
from tests.fk.test_pinocchio_corpus import NOT_A_ROBOT, _load_kinetree

ROBOTS = [p for p in CORPUS if corpus_id(p) not in NOT_A_ROBOT]
ROOT = Path(__file__).resolve().parent.parent.parent

#: What the default end link of a known robot must be (a set: any of them)
EXPECTED = {
    "panda_description/urdf/panda.urdf": {"panda_hand_tcp"},
    "panda_description/urdf/panda_collision.urdf": {"panda_hand_tcp"},
    "kinova_description/robots/kinova.urdf": {"j2s6s200_end_effector"},
    "anymal_b_simple_description/robots/anymal-kinova.urdf": {"j2s6s200_end_effector"},
    "pr2_description/urdf/pr2.urdf": {"r_gripper_tool_frame", "l_gripper_tool_frame"},
    "tiago_description/robots/tiago.urdf": {"hand_grasping_frame"},
    "tiago_description/robots/tiago_no_hand.urdf": {"wrist_ft_tool_link"},
    "xarm_description/urdf/xarm7.urdf": {"link_eef"},
    "talos_data/robots/talos_full_v2.urdf": {"gripper_left_base_link", "gripper_right_base_link"},
    "g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf": {"left_hand_palm_link", "right_hand_palm_link"},
}
EXPECTED.update({corpus_id(p): {"tool0"} for p in ROBOTS if "ur_description" in str(p)})
#: Legged robots: a foot (or its contact frame), never the trunk, an IMU or a hip
LEGGED = ("a1", "anymal.urdf", "b1.urdf", "bolt", "go1", "go2", "hyq", "laikago", "quadruped", "solo")


def _load(path: Path):
    return _load_kinetree(path)


def test_the_corpus_has_the_robots_named_here():
    ids = {corpus_id(p) for p in ROBOTS}
    assert set(EXPECTED) <= ids
    assert sum(any(k in i for k in LEGGED) for i in ids) >= 10


@pytest.mark.parametrize("path", ROBOTS, ids=corpus_id)
def test_the_default_end_link_is_an_end_of_the_robot(path):
    robot = _load(path)
    choice = end_link_choice(robot)
    link = choice.link
    assert link == default_end_link(robot)
    path_joints = [robot.joints[i] for i in robot.path_to(link)]
    actuated = sum(j.nq > 0 for j in path_joints)
    assert actuated == choice.actuated
    if any(j.nq > 0 for j in robot.joints):
        assert actuated >= 1
    below = _moving_branches(robot, link)
    if choice.hand is None:  # nothing moves below it, and its chain is a longest one
        assert below == []
        most = max(sum(robot.joints[i].nq > 0 for i in robot.path_to(k)) for k in robot.link_names)
        assert actuated == most
    else:  # a hand: two or more fingers, each shorter than the arm
        assert link == choice.hand or _fixed_below(robot, choice.hand, link)
        fingers = _moving_branches(robot, choice.hand)
        assert len(fingers) >= 2 and max(fingers) < actuated
    leaf = not robot.children(link)
    words = set(re.split(r"[^a-z]+", link.lower()))
    tool = bool(words & set(TOOL_WORDS))
    several_frames = sum(j.type is JointType.FIXED for j in robot.children(link)) >= 2
    assert leaf or tool or choice.hand == link or several_frames or robot.dof == 0, link
    cid = corpus_id(path)
    if cid in EXPECTED:
        assert link in EXPECTED[cid], f"{cid}: {link}"
    if any(k in cid for k in LEGGED):
        assert re.search(r"foot|contact", link, re.IGNORECASE), f"{cid}: {link}"


def _moving_branches(robot, link: str) -> list[int]:
    """For each child subtree of ``link`` holding a moving joint, the most actuated joints on a path into it."""
    out = []
    for j in robot.children(link):
        first = robot.link_index(j.child) - 1  # the joint into the branch
        paths = [p[p.index(first):] for k in robot.link_names if first in (p := robot.path_to(k))]
        if any(robot.joints[i].type is not JointType.FIXED for p in paths for i in p):
            out.append(max(sum(robot.joints[i].nq > 0 for i in p) for p in paths))
    return out


def _fixed_below(robot, top: str, link: str) -> bool:
    """``link`` lies below ``top`` through fixed joints only."""
    while link != top:
        joint = robot.parent_joint(link)
        if joint is None or joint.type is not JointType.FIXED:
            return False
        link = joint.parent
    return True


def test_the_committed_table_is_current():
    spec = importlib.util.spec_from_file_location("default_end_links", ROOT / "scripts" / "default_end_links.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    committed = (ROOT / "docs" / "default_end_links.md").read_text(encoding="utf-8")
    assert committed == script.table(), "run python scripts/default_end_links.py and commit docs/default_end_links.md"
    for path in ROBOTS:  # every robot has its row, with its default end link
        assert f"| {corpus_id(path)}" in committed
        assert f"`{default_end_link(_load(path))}`" in committed
