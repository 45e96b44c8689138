"""The kinematic tree: ordering, names, q layout, limits, configurations, look-up errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kinetree import ConfigurationError, ModelError, NameNotFoundError
from kinetree.joints import Joint, JointType, Limits, Mimic
from kinetree.model import Robot
from kinetree.model._robot import assemble

R, P, F = JointType.REVOLUTE, JointType.PRISMATIC, JointType.FIXED


def _branched() -> Robot:
    # given out of order on purpose: the tree must come out parent-first
    joints = [
        Joint("wrist", R, "arm", "hand", axis=(0, 1, 0), limits=Limits(-1, 1)),
        Joint("shoulder", R, "base", "arm", axis=(0, 0, 1), limits=Limits(-2, 2)),
        Joint("mount", F, "base", "camera"),
        Joint("finger", P, "hand", "finger_link", limits=Limits(0.0, 0.04)),
        Joint("finger2", P, "hand", "finger2_link", limits=Limits(0.0, 0.04), mimic=Mimic("finger", -1.0, 0.01)),
        Joint("finger3", P, "hand", "finger3_link", limits=Limits(0.0, 0.04), mimic=Mimic("finger2", 2.0, 0.5)),
    ]
    links = ["hand", "finger_link", "base", "arm", "camera", "finger2_link", "finger3_link"]
    return assemble("branched", links, joints)


def test_topological_order_and_names():
    robot = _branched()
    assert robot.root_link == "base"
    assert set(robot.link_names) == {"hand", "finger_link", "base", "arm", "camera", "finger2_link",
                                     "finger3_link"}
    for j, child in zip(robot.joints, robot.link_names[1:]):
        assert j.child == child
        assert robot.link_names.index(j.parent) < robot.link_names.index(j.child)
    assert robot.joint_names == ("shoulder", "wrist", "finger")
    assert robot.nq == 3 and robot.dof == 3
    assert "mount" in robot.all_joint_names and "finger2" in robot.all_joint_names


def test_mimic_chain_resolves_to_leader():
    robot = _branched()
    c = {x.name: x for x in robot.coordinates}
    assert c["finger2"].start == robot.q_slice("finger").start
    assert (c["finger2"].multiplier, c["finger2"].offset) == (-1.0, 0.01)
    # finger3 = 2 * finger2 + 0.5 = 2 * (-finger + 0.01) + 0.5
    assert c["finger3"].multiplier == pytest.approx(-2.0)
    assert c["finger3"].offset == pytest.approx(0.52)
    q = robot.configuration({"finger": 0.03})
    T = robot.fk(q)
    x3 = T[robot.link_index("finger3_link"), 0, 3] - T[robot.link_index("hand"), 0, 3]
    x1 = T[robot.link_index("finger_link"), 0, 3] - T[robot.link_index("hand"), 0, 3]
    assert x1 == pytest.approx(0.03, abs=1e-15)
    assert x3 == pytest.approx(-2 * 0.03 + 0.52, abs=1e-15)


def test_limits_neutral_random():
    robot = _branched()
    assert robot.lower_limits.tolist() == [-2, -1, 0.0]
    assert robot.upper_limits.tolist() == [2, 1, 0.04]
    assert not robot.lower_limits.flags.writeable
    assert robot.neutral_configuration().tolist() == [0.0, 0.0, 0.0]
    q = robot.random_configuration(np.random.default_rng(1), (1000,))
    assert q.shape == (1000, 3)
    assert np.all(q >= robot.lower_limits) and np.all(q <= robot.upper_limits)
    q2 = robot.random_configuration(np.random.default_rng(1), (1000,))
    np.testing.assert_array_equal(q, q2)
    with pytest.raises(ConfigurationError, match="Generator"):
        robot.random_configuration(1.5)  # type: ignore[arg-type]
    np.testing.assert_array_equal(robot.random_configuration(1, (3,)), robot.random_configuration(
        np.random.default_rng(1), (3,)))  # an int seed


def test_neutral_moves_into_limits():
    robot = assemble("r", ["a", "b"], [Joint("j", R, "a", "b", limits=Limits(0.5, 1.0))])
    assert robot.neutral_configuration().tolist() == [0.5]


def test_lookup_errors_list_valid_names():
    robot = _branched()
    with pytest.raises(NameNotFoundError, match=r"link 'hnd' not found; links are: .*'hand'"):
        robot.link_index("hnd")
    with pytest.raises(NameNotFoundError, match=r"actuated joint 'mount' not found; .*'shoulder'"):
        robot.joint_index("mount")
    with pytest.raises(NameNotFoundError, match="'finger'"):
        robot.q_slice("finger2")
    with pytest.raises(NameNotFoundError, match="link 'nope' not found"):
        robot.fk(np.zeros(3), "nope")


def test_configuration_shape_errors():
    robot = _branched()
    with pytest.raises(ConfigurationError, match=r"nq = 3 \(shoulder, wrist, finger\), got shape \(2,\)"):
        robot.fk(np.zeros(2))
    with pytest.raises(ConfigurationError, match="non-finite"):
        robot.fk([0.0, math.nan, 0.0])
    with pytest.raises(ConfigurationError, match="takes 1 value"):
        robot.configuration({"shoulder": [1.0, 2.0]})


@pytest.mark.parametrize("links, joints, message", [
    (["a", "b"], [Joint("j", F, "a", "c")], "child link 'c', which does not exist"),
    (["a", "b", "c"], [Joint("j", F, "a", "b"), Joint("k", F, "c", "b")], "two parents"),
    (["a", "b", "c"], [Joint("j", F, "a", "b")], "more than one root"),
    (["a", "b", "c"], [Joint("j", F, "a", "b"), Joint("k", F, "b", "c"), Joint("l", F, "c", "b")], "two parents"),
    (["a", "b", "c"], [Joint("j", F, "b", "c"), Joint("k", F, "c", "b"), Joint("l", F, "a", "a")], "itself"),
    (["a", "b"], [Joint("j", R, "a", "b", mimic=Mimic("zz"))], "mimics joint 'zz', which does not exist"),
    (["a", "b", "c"], [Joint("j", R, "a", "b", mimic=Mimic("k")), Joint("k", R, "b", "c", mimic=Mimic("j"))],
     "loop"),
    (["a", "b", "c"], [Joint("j", F, "a", "b"), Joint("k", R, "b", "c", mimic=Mimic("j"))],
     "a leader must be revolute"),
])
def test_invalid_trees_are_rejected(links, joints, message):
    with pytest.raises(ModelError, match=message):
        assemble("bad", links, joints)


def test_cycle_detected():
    from kinetree.model import TreeProblemKind
    from kinetree.model._topology import tree_topology

    topo, problems = tree_topology(["a", "b", "c", "d"], [("j", "a", "b"), ("k", "c", "d"), ("l", "d", "c")])
    assert topo is None
    assert [p for p in problems if p.kind is TreeProblemKind.CYCLE and "cycle" in p.message]
    assert any(p.joint in ("k", "l") for p in problems)


def test_robot_is_immutable():
    robot = _branched()
    with pytest.raises(AttributeError):
        robot.name = "x"  # type: ignore[misc]
    with pytest.raises(ValueError):
        robot.joints[0].T_parent_joint[0, 0] = 2.0


def test_direct_construction_is_validated():
    """``Robot(...)`` is deprecated, and still validates what it is given."""
    a = Joint("j", R, "a", "b", mimic=Mimic("k"))
    b = Joint("k", R, "b", "c", mimic=Mimic("j"))
    with pytest.warns(DeprecationWarning), pytest.raises(ModelError, match="loop"):
        Robot("r", ("a", "b", "c"), (a, b))
    with pytest.warns(DeprecationWarning), pytest.raises(ModelError, match="topological order"):
        Robot("r", ("a", "c", "b"), (Joint("j", F, "a", "b"), Joint("k", F, "b", "c")))


def test_parent_indices():
    robot = _branched()
    for i, (j, p) in enumerate(zip(robot.joints, robot.parent_indices)):
        assert robot.link_names[p] == j.parent and p <= i


def test_random_configuration_one_sided_and_huge_limits():
    robot = assemble("r", ["a", "b", "c", "d"], [
        Joint("up", R, "a", "b", limits=Limits(upper=-5.0)),
        Joint("low", R, "b", "c", limits=Limits(lower=2.0)),
        Joint("huge", R, "c", "d", limits=Limits(-1e308, 1e308)),  # (a prismatic one is out of reach)
    ])
    q = robot.random_configuration(np.random.default_rng(0), (10_000,))
    assert np.all(np.isfinite(q))
    assert np.all((q[:, 0] <= -5.0) & (q[:, 0] >= -5.0 - 2 * math.pi))
    assert np.all((q[:, 1] >= 2.0) & (q[:, 1] <= 2.0 + 2 * math.pi))
    assert q[:, 2].min() < -1e307 and q[:, 2].max() > 1e307


def test_long_chain_is_fast_and_drawn(capsys):
    import time

    from kinetree.cli._format import tree_text

    n = 3000
    joints = [Joint(f"j{i}", R, f"l{i}", f"l{i + 1}", limits=Limits(-1, 1),
                    mimic=Mimic(f"j{i - 1}") if i % 2 else None) for i in range(n)]
    start = time.perf_counter()
    robot = assemble("long", [f"l{i}" for i in range(n + 1)], joints)
    for name in robot.joint_names:
        robot.q_slice(name)
    text = tree_text(robot)
    assert time.perf_counter() - start < 10.0  # was minutes: O(n²)/O(n³) look-ups (generous bound)
    assert text.count("\n") == n
    # indentation stops growing at TREE_DEPTH_DRAWN levels (it was O(n²) characters); each deeper line says its depth
    assert max(map(len, text.splitlines())) < 200 and f"(depth {n}) l{n}" in text
