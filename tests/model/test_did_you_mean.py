"""A misspelt name is answered with the close ones ("did you mean …?"), on every path that looks names up."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import kinetree
from kinetree import KinetreeError, ModelError, NameNotFoundError
from kinetree._errors import close_names, did_you_mean
from kinetree.joints import Joint, JointType, Mimic
from kinetree.model import Robot, TreeProblemKind, structure_problems
from kinetree.model._robot import assemble

F, R = JointType.FIXED, JointType.REVOLUTE


@pytest.mark.parametrize("name, valid, expected", [
    ("bsae", ["base", "l1"], ("base",)),
    ("Tool", ["base", "tool"], ("tool",)),  # a difference of case only comes first
    ("lnk2", ["base", "link1", "link2", "link3"], ("link2",)),  # only those as close as the best
    ("link", ["link1", "link2", "base"], ("link1", "link2")),
    ("x", ["base", "tool"], ()),
    ("base", ["base"], ()),  # the name itself is no suggestion
])
def test_close_names(name, valid, expected):
    assert close_names(name, valid) == expected


def test_did_you_mean_wording():
    assert did_you_mean("bsae", ["base"]) == "; did you mean 'base'?"
    assert did_you_mean("link", ["link1", "link2"]) == "; did you mean 'link1' or 'link2'?"
    assert did_you_mean("zzz", ["base"]) == ""


def test_robot_lookups_suggest_the_close_name():
    robot = kinetree.load("scara")  # links base, link1, link2, link3, tool; joints theta1…theta4
    q = robot.neutral_configuration()
    calls = {
        "link_index": lambda: robot.link_index("tol"),
        "fk": lambda: robot.fk(q, "tol"),
        "jacobian": lambda: robot.jacobian(q, "tol"),
        "compile": lambda: kinetree.compile(robot, "tol"),
    }
    for what, call in calls.items():
        with pytest.raises(NameNotFoundError) as info:
            call()
        assert str(info.value).endswith("; did you mean 'tool'?"), what
        assert "links are: 'base'" in str(info.value), what  # the valid names stay listed
        assert info.value.suggestions == ("tool",)
    with pytest.raises(NameNotFoundError, match=r"actuated joint 'theta11' not found; .*did you mean 'theta1'\?$"):
        robot.configuration({"theta11": 0.3})
    with pytest.raises(NameNotFoundError, match=r"did you mean 'theta2'\?$"):
        robot.q_slice("Theta2")
    with pytest.raises(NameNotFoundError) as info:
        robot.joint("nothing_like_it")
    assert "did you mean" not in str(info.value) and info.value.suggestions == ()


def test_name_not_found_error_pickles():  # a Dask worker sends it back pickled
    error = NameNotFoundError("link", "tol", ("base", "tool"))
    copy = pickle.loads(pickle.dumps(error))
    assert (type(copy), str(copy), copy.suggestions) == (NameNotFoundError, str(error), ("tool",))


def test_unknown_bundled_robot_suggests_the_close_one():
    with pytest.raises(KinetreeError, match=r"not a bundled robot .*; did you mean 'scara'\?$"):
        kinetree.load("scra")


def test_a_parent_typo_is_the_only_problem():
    # 'bsae' leaves 'l1' without a parent: "more than one root link" would be a consequence, not a cause
    problems = structure_problems(["base", "l1", "l2"], [Joint("j1", R, "bsae", "l1"), Joint("j2", R, "l1", "l2")])
    assert [(p.kind, p.joint) for p in problems] == [(TreeProblemKind.MISSING_PARENT_LINK, "j1")]
    assert problems[0].message == "joint 'j1' names parent link 'bsae', which does not exist; did you mean 'base'?"
    with pytest.raises(ModelError, match=r"^joint 'j1' names parent link 'bsae'.*did you mean 'base'\?$"):
        assemble("r", ["base", "l1", "l2"], [Joint("j1", R, "bsae", "l1"), Joint("j2", R, "l1", "l2")])


def test_a_child_typo_is_the_only_problem():
    problems = structure_problems(["base", "l1"], [Joint("j1", R, "base", "l11")])
    assert [p.kind for p in problems] == [TreeProblemKind.MISSING_CHILD_LINK]
    assert problems[0].message.endswith("did you mean 'l1'?")


def test_a_child_named_twice_is_the_only_problem():
    # 'k' meant 'c' but names 'b' again: 'c' without a parent follows from it
    problems = structure_problems(["a", "b", "c"], [Joint("j", F, "a", "b"), Joint("k", F, "a", "b")])
    assert [(p.kind, p.joint) for p in problems] == [(TreeProblemKind.TWO_PARENTS, "k")]


def test_roots_that_no_broken_joint_explains_are_still_reported():
    # one joint lost its child ('x'): it may explain one parentless link, not two
    problems = structure_problems(["a", "b", "c"], [Joint("j", F, "a", "x")])
    kinds = [p.kind for p in problems]
    assert kinds == [TreeProblemKind.MISSING_CHILD_LINK, TreeProblemKind.MULTIPLE_ROOTS]
    # a misspelt parent explains its own child only: 'c' is a second root all the same
    problems = structure_problems(["a", "b", "c"], [Joint("j", F, "aa", "b")])
    assert [p.kind for p in problems] == [TreeProblemKind.MISSING_PARENT_LINK, TreeProblemKind.MULTIPLE_ROOTS]
    assert "'a', 'c'" in problems[1].message and problems[1].link == "c"


def test_mimic_of_a_misspelt_leader_suggests_it():
    joints = [Joint("j1", R, "a", "b"), Joint("j2", R, "b", "c", mimic=Mimic("j11"))]
    (problem,) = structure_problems(["a", "b", "c"], joints)
    assert problem.message.endswith("which does not exist; did you mean 'j1'?")


def test_unknown_joint_type_suggests_the_close_one():
    with pytest.raises(ModelError, match=r"did you mean 'prismatic'\?$"):
        JointType.parse("prismatc")


def test_expression_parameter_typo_suggests_it():
    with pytest.raises(KinetreeError, match=r"unknown name 'L'.*did you mean 'l'\?"):
        Robot.from_expression("Rz(q1) Tx(L)", {"l": 1.0})
    assert np.isfinite(Robot.from_expression("Rz(q1) Tx(l)", {"l": 1.0}).fk([0.0], "link1")).all()


def test_suggestions_stop_after_a_few_misspelt_names():
    # each suggestion compares with every name: a file of thousands of typos must not take quadratic time
    from kinetree.model._topology import SUGGESTED_NAMES

    n = 3 * SUGGESTED_NAMES
    links = [f"link_{i}" for i in range(n + 1)]
    joints = [Joint(f"j{i}", F, f"lnk_{i}", f"link_{i + 1}") for i in range(n)]
    joints += [Joint("k", F, "lnk_0", "link_0")]  # a name asked again keeps its suggestion
    problems = structure_problems(links, joints)
    missing = [p for p in problems if p.kind is TreeProblemKind.MISSING_PARENT_LINK]
    assert len(missing) == n + 1
    suggested = [p for p in missing if "did you mean" in p.message]
    assert len(suggested) == SUGGESTED_NAMES + 1
    assert "did you mean 'link_0'" in suggested[0].message and suggested[-1].joint == "k"
    leaders = [Joint(f"m{i}", R, "link_0" if i == 0 else f"link_{i}", f"link_{i + 1}",
                     mimic=Mimic(f"mm{i}") if i else None) for i in range(n)]
    problems = structure_problems(links[:n + 1], leaders)
    assert sum("did you mean" in p.message for p in problems) <= SUGGESTED_NAMES


def test_a_joint_is_not_suggested_as_its_own_leader_nor_a_child_as_its_parent():
    # alex_psyonic_hands.urdf: 'Left_index_q2' mimics 'index_q1'; the joint itself is no candidate
    joints = [Joint("Left_index_q1", R, "a", "b"), Joint("Left_index_q2", R, "b", "c", mimic=Mimic("index_q1"))]
    (problem,) = structure_problems(["a", "b", "c"], joints)
    assert problem.message.endswith("did you mean 'Left_index_q1'?")
    problems = structure_problems(["base", "link1", "link2"], [Joint("j1", R, "lnk1", "link1"),
                                                               Joint("j2", R, "link1", "link2")])
    assert "did you mean" not in problems[0].message  # 'link1' is the joint's child already
