"""Tree checks: each problem once, with its kind and the element to blame."""

import numpy as np
import pytest

from kinetree.joints import Joint, JointType, Limits, Mimic
from kinetree.model import TreeProblem, TreeProblemKind, structure_problems
from kinetree.model._topology import mimic_problems, tree_topology

F, R, P = JointType.FIXED, JointType.REVOLUTE, JointType.PRISMATIC
K = TreeProblemKind
FAR = np.array([[1.0, 0, 0, 1e200], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])  # beyond what float64 can reach

#: For each kind, the smallest input that has that problem and no other: (links, joints, joint, link).
ONE_PROBLEM = {
    K.DUPLICATE_LINK: (["a", "a"], [], None, "a"),
    K.DUPLICATE_JOINT: (["a", "b", "c"], [Joint("j", F, "a", "b"), Joint("j", F, "b", "c")], "j", None),
    K.MISSING_PARENT_LINK: (["a"], [Joint("j", F, "x", "a")], "j", None),
    K.MISSING_CHILD_LINK: (["a"], [Joint("j", F, "a", "x")], "j", None),
    K.SAME_PARENT_AND_CHILD: (["a"], [Joint("j", F, "a", "a")], "j", None),
    K.TWO_PARENTS: (["a", "b"], [Joint("j", F, "a", "b"), Joint("k", F, "a", "b")], "k", None),
    K.CYCLE: (["r", "a", "b"], [Joint("ab", F, "a", "b"), Joint("ba", F, "b", "a")], "ab", None),
    K.MULTIPLE_ROOTS: (["a", "b"], [], None, "b"),
    K.NO_LINKS: ([], [], None, None),
    K.MISSING_MIMIC_LEADER: (["a", "b"], [Joint("j", R, "a", "b", mimic=Mimic("zz"))], "j", None),
    K.MIMIC_LOOP: (["a", "b", "c"], [Joint("j", R, "a", "b", mimic=Mimic("k")),
                                     Joint("k", R, "b", "c", mimic=Mimic("j"))], "j", None),
    K.UNMIMICKABLE_LEADER: (["a", "b", "c"], [Joint("j", F, "a", "b"),
                                              Joint("k", R, "b", "c", mimic=Mimic("j"))], "k", None),
    K.MIMIC_NOT_REPRESENTABLE: (["a", "b", "c"], [Joint("j", R, "a", "b", limits=Limits(-1, 1)),
                                                  Joint("k", R, "b", "c", mimic=Mimic("j", 1e200))], "k", None),
    K.OUT_OF_REACH: (["a", "b"], [Joint("j", F, "a", "b", FAR)], "j", None),
    K.MOTION_OUT_OF_REACH: (["a", "b"], [Joint("j", P, "a", "b", limits=Limits(0, 1e200))], "j", None),
}


def test_every_kind_is_produced_by_some_input():
    assert set(ONE_PROBLEM) == set(TreeProblemKind)


@pytest.mark.parametrize("kind", list(TreeProblemKind), ids=lambda k: k.name)
def test_each_problem_has_its_kind_and_names_the_element(kind):
    links, joints, joint, link = ONE_PROBLEM[kind]
    (problem,) = structure_problems(links, joints)
    assert (problem.kind, problem.joint, problem.link) == (kind, joint, link)


def test_a_joint_missing_both_links_gives_one_problem_of_each_kind():
    _, problems = tree_topology(["a"], [("j", "x", "y")])
    assert [(p.kind, p.joint) for p in problems] == [(K.MISSING_PARENT_LINK, "j"), (K.MISSING_CHILD_LINK, "j")]
    assert "parent link 'x'" in problems[0].message and "child link 'y'" in problems[1].message


def test_a_problem_needs_a_kind():
    with pytest.raises(TypeError, match="kinds are: DUPLICATE_LINK"):
        TreeProblem("duplicate link name 'a'", "a")  # type: ignore[arg-type]


def test_cycle_with_a_branch_is_reported_once():
    _, problems = tree_topology(["base", "a", "b", "c"], [("ab", "a", "b"), ("ba", "b", "a"), ("ac", "a", "c")])
    cycles = [p for p in problems if p.kind is K.CYCLE]
    assert len(cycles) == 1 and cycles[0].joint in ("ab", "ba")


def test_two_separate_cycles_are_two_problems():
    _, problems = tree_topology(["r", "a", "b", "c", "d"],
                                [("ab", "a", "b"), ("ba", "b", "a"), ("cd", "c", "d"), ("dc", "d", "c")])
    assert [p.kind for p in problems] == [K.CYCLE, K.CYCLE]


def test_mimic_loops_each_once_and_chains_into_loops():
    leader_of = {"a": "b", "b": "a", "c": "a", "x": "y", "y": "z", "z": "x", "solo": "free"}
    problems = mimic_problems(["a", "b", "c", "x", "y", "z", "solo", "free"], leader_of)
    assert [p.kind for p in problems] == [K.MIMIC_LOOP, K.MIMIC_LOOP]


def test_long_mimic_chain_is_linear():
    import time

    n = 20_000
    leader_of = {f"j{i}": f"j{i - 1}" for i in range(1, n)}
    start = time.perf_counter()
    assert mimic_problems([f"j{i}" for i in range(n)], leader_of) == []
    assert time.perf_counter() - start < 5.0
