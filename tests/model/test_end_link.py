"""The default end link, step by step on small trees: the longest actuated chain (mimic joints do not count,
ties to the most moving joints, then document order), a hand stops it, then the tool frame below."""

from __future__ import annotations

import pytest

import kinetree
from kinetree.joints import Joint, JointType, Limits, Mimic
from kinetree.model import EndLinkChoice, Robot, default_end_link, end_link_choice
from kinetree.model._robot import assemble

R, P, F = JointType.REVOLUTE, JointType.PRISMATIC, JointType.FIXED


def tree(*edges: tuple) -> Robot:
    """A robot from ``(parent, child, type[, leader])`` edges in file order (the root is the first parent);
    a fourth item makes the joint a mimic of the joint into that link."""
    links = [edges[0][0]] + [e[1] for e in edges]
    joints = [Joint(f"j_{e[1]}", e[2], e[0], e[1], limits=None if e[2] is F else Limits(-1.0, 1.0),
                    mimic=Mimic(f"j_{e[3]}") if len(e) > 3 else None) for e in edges]
    return assemble("t", links, joints)


def chain(parent: str, names: list[str], kind: JointType = R) -> list[tuple]:
    out, up = [], parent
    for name in names:
        out.append((up, name, kind))
        up = name
    return out


def test_a_serial_arm_ends_at_its_tool_frame_the_best_named_of_equally_deep_ones():
    """UR5's shape: wrist_3 carries ee_link then tool0, both fixed: 'tool' ranks before 'ee'; a fixed frame on
    the base is not it; two frames of the same word: the first."""
    robot = tree(("world", "base_link", F), *chain("base_link", ["l1", "l2", "l3"]), ("l3", "ee_link", F),
                 ("base_link", "base", F), ("l3", "tool0", F))
    assert end_link_choice(robot) == EndLinkChoice("tool0", "l3", None, 3)
    assert end_link_choice(robot).reason() == "fixed to l3, the end of the longest actuated chain"
    robot = tree(*chain("base", ["l1", "l2"]), ("l2", "ee_link", F), ("l2", "left_tool", F), ("l2", "right_tool", F),
                 ("l2", "tcp_mount", F))
    assert default_end_link(robot) == "tcp_mount"
    robot = tree(*chain("base", ["l1", "l2"]), ("l2", "ee_link", F), ("l2", "left_tool", F), ("l2", "right_tool", F))
    assert default_end_link(robot) == "left_tool"


def test_the_deepest_tool_named_frame_wins_and_names_match_by_words():
    """tool0 behind a flange is deeper than ee; 'knee' and 'toolbox' are not tool words; 'ee' is one."""
    robot = tree(*chain("base", ["l1", "l2"]), ("l2", "knee_cover", F), ("knee_cover", "toolbox", F),
                 ("l2", "ee", F), ("l2", "flange", F), ("flange", "tool0", F))
    assert default_end_link(robot) == "tool0"
    robot = tree(*chain("base", ["l1", "l2"]), ("l2", "knee_cover", F), ("knee_cover", "toolbox", F),
                 ("l2", "ee", F))
    assert default_end_link(robot) == "ee"


def test_untitled_fixed_frames_are_followed_only_while_there_is_one():
    one = tree(*chain("base", ["hip", "thigh", "shank"]), ("shank", "adapter", F), ("adapter", "foot", F))
    assert end_link_choice(one) == EndLinkChoice("foot", "shank", None, 3)
    several = tree(*chain("base", ["l1", "l2"]), ("l2", "camera", F), ("camera", "camera_optical", F),
                   ("l2", "imu", F))
    assert default_end_link(several) == "l2"
    assert end_link_choice(several).reason() == "the end of the longest actuated chain"


def test_the_panda_hand_with_a_mimic_finger_ends_at_its_tcp():
    """7 joints, two fixed frames, the hand: a prismatic finger and its mimic (1 and 0 actuated < 7)."""
    arm = chain("link0", [f"link{i}" for i in range(1, 8)])
    robot = tree(*arm, ("link7", "link8", F), ("link8", "hand", F), ("hand", "hand_tcp", F),
                 ("hand", "leftfinger", P), ("hand", "rightfinger", P, "leftfinger"))
    choice = end_link_choice(robot)
    assert choice == EndLinkChoice("hand_tcp", "leftfinger", "hand", 7)
    assert choice.reason() == "fixed to hand, the hand on the longest actuated chain"
    # without the tcp frame the hand itself: never a finger
    robot = tree(*arm, ("link7", "hand", F), ("hand", "leftfinger", P), ("hand", "rightfinger", P, "leftfinger"))
    assert end_link_choice(robot) == EndLinkChoice("hand", "leftfinger", "hand", 7)
    assert end_link_choice(robot).reason() == "the hand on the longest actuated chain"


def test_a_single_moving_branch_is_not_a_hand():
    """One finger and a fixed sensor: the chain goes on to the finger's end (no second moving branch)."""
    robot = tree(*chain("base", ["l1", "l2", "l3"]), ("l3", "camera", F), ("l3", "finger", P))
    assert end_link_choice(robot) == EndLinkChoice("finger", "finger", None, 4)


def test_arms_on_a_torso_are_not_fingers_but_fingers_on_a_palm_are():
    """A waist joint carries two arms of 3 and a head of 1: not shorter than 1, so the chain runs to the
    first arm's end; there a palm carries fingers of 2 and 1 joints below a path of 4: a hand."""
    robot = tree(("pelvis", "torso", R), *chain("torso", ["la1", "la2", "la3"]), ("la3", "lpalm", F),
                 *chain("lpalm", ["lf1", "lf2"]), *chain("lpalm", ["lt1"]),
                 *chain("torso", ["ra1", "ra2", "ra3"]), ("ra3", "rpalm", F), *chain("rpalm", ["rf1", "rf2"]),
                 *chain("rpalm", ["rt1"]), ("torso", "head", R))
    assert end_link_choice(robot) == EndLinkChoice("lpalm", "lf2", "lpalm", 4)


def test_fingers_as_long_as_the_arm_are_not_a_hand():
    robot = tree(*chain("base", ["l1", "l2"]), ("l2", "palm", F), *chain("palm", ["a1", "a2"]),
                 *chain("palm", ["b1", "b2"]))
    assert end_link_choice(robot) == EndLinkChoice("a2", "a2", None, 4)


def test_mimic_joints_do_not_make_a_chain_longer_but_break_ties():
    """Three actuated joints beat two actuated and three mimic ones; between equal actuated chains, the one
    with more moving (mimic) joints; between equal ones, the first in document order."""
    robot = tree(*chain("base", ["a1", "a2"]), ("a2", "m1", R, "a2"), ("m1", "m2", R, "a2"), ("m2", "m3", R, "a2"),
                 *chain("base", ["b1", "b2", "b3"]))
    assert default_end_link(robot) == "b3"
    robot = tree(*chain("base", ["a1", "a2"]), *chain("base", ["b1", "b2"]), ("b2", "m1", R, "b2"))
    assert default_end_link(robot) == "m1"
    legs = tree(*chain("base", ["lf_hip", "lf_knee"]), ("lf_knee", "lf_foot", F),
                *chain("base", ["rf_hip", "rf_knee"]), ("rf_knee", "rf_foot", F))
    assert default_end_link(legs) == "lf_foot"


def test_a_robot_without_actuated_joints_is_its_root_or_the_only_frame_fixed_to_it():
    solid = tree(("world", "base", F), ("base", "imu", F), ("base", "gps", F))
    assert end_link_choice(solid) == EndLinkChoice("base", "world", None, 0)
    assert end_link_choice(solid).reason() == "fixed to world, the root (no joint is actuated)"
    alone = assemble("alone", ["only"], [])
    assert end_link_choice(alone) == EndLinkChoice("only", "only", None, 0)
    assert end_link_choice(alone).reason() == "the root (no joint is actuated)"


def test_the_bundled_robots_and_the_old_name():
    assert {n: default_end_link(kinetree.load(n)) for n in ("planar_3r", "lecture_chain", "scara", "urdf_exercise")} \
        == {"planar_3r": "gripper", "lecture_chain": "flange", "scara": "tool", "urdf_exercise": "tool"}
    from kinetree import spaces

    with pytest.warns(DeprecationWarning, match=r"kinetree\.spaces\.default_link is deprecated .* use "
                                                 r"kinetree\.model\.default_end_link"):
        assert spaces.default_link is default_end_link


@pytest.mark.parametrize("kind", [JointType.CONTINUOUS, JointType.PLANAR, JointType.FLOATING])
def test_a_joint_counts_once_whatever_its_coordinates(kind):
    """A floating or planar base and one joint (2 joints, 7 or 4 coordinates) lose to 3 revolute joints."""
    robot = assemble("k", ["base", "body", "a1", "b1", "b2", "b3"], [
        Joint("free", kind, "base", "body", axis=(0, 0, 1)), Joint("a", R, "body", "a1", limits=Limits(-1, 1)),
        Joint("b", R, "base", "b1", limits=Limits(-1, 1)), Joint("c", R, "b1", "b2", limits=Limits(-1, 1)),
        Joint("d", R, "b2", "b3", limits=Limits(-1, 1))])
    assert end_link_choice(robot) == EndLinkChoice("b3", "b3", None, 3)
