"""What float64 kinematics can represent (issue 14, items 1 and 4): overflowing mimic compositions, origins and
limits are errors at their line, on every way of building a robot; what is accepted has finite poses over its
limits on the reference and the compiled path alike; mimic chains resolve in linear time; messages never echo
a huge value whole."""

from __future__ import annotations

import math

import numpy as np
import pytest

import kinetree
from kinetree import ModelError
from kinetree._errors import MESSAGE_LIMIT
from kinetree.io.urdf import check_urdf_string
from kinetree.joints import Joint, JointType, Limits, Mimic
from kinetree.model import Robot, TreeProblemKind
from kinetree.model._reach import REACH_LIMIT, reach_problems, resolve_mimics, spans
from kinetree.model._robot import assemble

from ._urdf_helpers import END, ROBOT, doc, errors, fixed, one_error

LINKS = '<link name="a"/><link name="b"/><link name="c"/><link name="d"/>'
LINKS3 = '<link name="a"/><link name="b"/><link name="c"/>'


def revolute(name: str, parent: str, child: str, inner: str = "", limits: str = 'lower="-1" upper="1"') -> str:
    return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
            f'<axis xyz="0 0 1"/><limit effort="1" velocity="1" {limits}/>{inner}</joint>')


def test_composed_mimic_multipliers_that_overflow_are_an_error_at_the_first_mimic_beyond():
    text = doc(ROBOT, LINKS,
               revolute("j1", "a", "b"),
               revolute("j2", "b", "c", '<mimic joint="j1" multiplier="1e100"/>'),
               revolute("j3", "c", "d", '<mimic joint="j2" multiplier="1e100"/>'),  # 1e200 composed
               END)
    e = one_error(text)
    assert e.line == 5
    assert "'j3'" in e.message and "'j1'" in e.message and "through joint 'j2'" in e.message
    assert "1e+200" in e.message and f"{REACH_LIMIT:g}" in e.message


def test_a_chain_that_overflows_is_reported_once_not_at_every_follower():
    text = doc(ROBOT, LINKS,
               revolute("j1", "a", "b"),
               revolute("j2", "b", "c", '<mimic joint="j1" multiplier="1e200"/>'),
               revolute("j3", "c", "d", '<mimic joint="j2" multiplier="1e200"/>'),
               END)
    assert one_error(text).line == 4


def test_offset_and_multiplier_near_the_float_maximum_are_an_error():
    text = doc(ROBOT, LINKS3, revolute("j1", "a", "b"),
               revolute("j2", "b", "c", '<mimic joint="j1" multiplier="1e308" offset="1e308"/>'), END)
    assert one_error(text).line == 4


def test_a_finite_composition_whose_value_over_the_leaders_limits_overflows_is_an_error():
    text = doc(ROBOT, LINKS3, revolute("j1", "a", "b", limits='lower="-1e200" upper="1e200"'),
               revolute("j2", "b", "c", '<mimic joint="j1" multiplier="1e100"/>'), END)
    e = one_error(text)
    assert e.line == 4 and "reaches 1e+300" in e.message and "limits [-1e+200, 1e+200]" in e.message


def test_chained_fixed_origins_beyond_reach_are_an_error_at_the_origin_that_crosses():
    text = doc(ROBOT, LINKS,
               fixed("f1", "a", "b", '<origin xyz="1e149 0 0"/>'),
               fixed("f2", "b", "c", "\n" + '<origin xyz="1e308 0 0"/>'),
               fixed("f3", "c", "d", '<origin xyz="1e308 0 0"/>'),  # beyond already: not reported again
               END)
    e = one_error(text)
    assert e.line == 5 and "link 'c'" in e.message and "joint 'f2'" in e.message


def test_a_prismatic_limit_beyond_reach_is_an_error_at_the_limit():
    text = doc(ROBOT, '<link name="a"/><link name="b"/>',
               '<joint name="p" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>',
               '<limit effort="1" velocity="1" lower="-1e308" upper="1e308"/></joint>', END)
    e = one_error(text)
    assert e.line == 4 and "link 'b'" in e.message


def test_a_prismatic_mimic_moves_by_its_composed_range():
    text = doc(ROBOT, LINKS3,
               '<joint name="p" type="prismatic"><parent link="a"/><child link="b"/>'
               '<limit effort="1" velocity="1" lower="-1e100" upper="1e100"/></joint>',
               '<joint name="q" type="prismatic"><parent link="b"/><child link="c"/>'
               '<limit effort="1" velocity="1" lower="0" upper="0"/><mimic joint="p" multiplier="1e60"/></joint>',
               END)
    e = one_error(text)  # its value over p's limits is already beyond what is representable
    assert e.line == 4 and "reaches 1e+160" in e.message
    text = doc(ROBOT, LINKS3,
               '<joint name="p" type="prismatic"><parent link="a"/><child link="b"/>'
               '<limit effort="1" velocity="1" lower="-1e150" upper="1e150"/></joint>',
               '<joint name="q" type="prismatic"><parent link="b"/><child link="c"/>',
               '<limit effort="1" velocity="1" lower="0" upper="0"/>',
               '<mimic joint="p" multiplier="-1"/></joint>',  # 1e150 + 1e150 from the root
               END)
    e = one_error(text)
    assert e.line == 6 and "link 'c'" in e.message and "2e+150" in e.message


def test_every_way_of_building_a_robot_refuses_the_same():
    eye = np.eye(4)
    far = eye.copy()
    far[0, 3] = 1e150  # twice: beyond
    lim = Limits(-1.0, 1.0)
    with pytest.raises(ModelError, match="link 'c'.*float64"):
        assemble("r", ["a", "b", "c"], [Joint("f1", JointType.FIXED, "a", "b", far),
                                                   Joint("f2", JointType.FIXED, "b", "c", far)])
    with pytest.raises(ModelError, match="composed multiplier"):
        assemble("r", ["a", "b", "c"], [
            Joint("j1", JointType.REVOLUTE, "a", "b", eye, (0, 0, 1), lim),
            Joint("j2", JointType.REVOLUTE, "b", "c", eye, (0, 0, 1), lim, Mimic("j1", math.inf))])
    with pytest.raises(ModelError, match="composed multiplier"):  # a NaN multiplier too
        assemble("r", ["a", "b", "c"], [
            Joint("j1", JointType.REVOLUTE, "a", "b", eye, (0, 0, 1), lim),
            Joint("j2", JointType.REVOLUTE, "b", "c", eye, (0, 0, 1), lim, Mimic("j1", 1.0, math.nan))])


def test_what_is_accepted_has_finite_poses_over_its_limits_on_every_path():
    # right at the edges of what is representable: a long reach, a big composed multiplier, wide limits
    text = doc(ROBOT, LINKS,
               revolute("j1", "a", "b", '<origin xyz="4e149 0 0"/>', limits='lower="-1e50" upper="1e50"'),
               revolute("j2", "b", "c", '<origin xyz="0 4e149 0"/><mimic joint="j1" multiplier="1e99" offset="1e149"/>'),
               '<joint name="p" type="prismatic"><parent link="c"/><child link="d"/><axis xyz="1 1 0"/>'
               '<limit effort="1" velocity="1" lower="-1e149" upper="1e149"/></joint>',
               END)
    assert errors(text) == []
    robot = Robot.from_urdf(text)
    q = np.concatenate([robot.random_configuration(0, (64,)),
                        np.array([robot.lower_limits, robot.upper_limits])])
    reference = robot.fk(q, method="reference")
    assert np.isfinite(reference).all()
    for engine in (kinetree.compile(robot, "d"), kinetree.compile(robot, links=["d"])):
        assert np.isfinite(engine.fk(q)).all() and np.isfinite(engine.fk(q[0])).all()
    assert np.isfinite(kinetree.compile(robot, "d").jacobian(q)).all()
    assert np.isfinite(kinetree.compile(robot, "d").jacobian(q[0])).all()
    # (not compared bit for bit: an angle of 1e149 rad rounded one ulp apart is another angle altogether)
    assert np.isfinite(robot.fk(q, method="fast")).all()


def test_mimic_chains_resolve_in_linear_time():
    class Counting(dict):
        reads = 0

        def __getitem__(self, key):
            Counting.reads += 1
            return super().__getitem__(key)

    n = 5000
    mimic_of = Counting({f"j{i}": (f"j{i - 1}", 1.0, 0.5) for i in range(1, n)})
    composed = resolve_mimics(mimic_of)
    assert Counting.reads <= 2 * n  # each follower read once walking up and once composing
    assert composed[f"j{n - 1}"] == (1.0, 0.5 * (n - 1), "j0")
    assert composed["j1"] == (1.0, 0.5, "j0")


def test_a_long_mimic_chain_loads_and_evaluates():
    n = 3000
    links = "".join(f'<link name="l{i}"/>' for i in range(n + 1))
    joints = [revolute("j0", "l0", "l1", '<origin xyz="0.01 0 0"/>')]
    joints += [revolute(f"j{i}", f"l{i}", f"l{i + 1}",
                        f'<origin xyz="0.01 0 0"/><mimic joint="j{i - 1}" multiplier="1" offset="0.001"/>')
               for i in range(1, n)]
    robot = Robot.from_urdf(doc(ROBOT, links, *joints, END))
    assert robot.nq == 1
    c = robot.coordinates[-1]
    assert (c.leader, c.multiplier) == ("j0", 1.0) and c.offset == pytest.approx(0.001 * (n - 1), rel=1e-12)
    T = robot.fk(np.array([0.2]), link=f"l{n}")
    # joint k turns by 0.2 + 0.001 k: the frame's yaw is the sum of all of them
    yaw = sum(0.2 + 0.001 * k for k in range(n))
    assert math.atan2(T[1, 0], T[0, 0]) == pytest.approx(math.remainder(yaw, 2 * math.pi), abs=1e-9)


def test_representability_problems_name_the_joint_by_kind():
    robot = kinetree.load("planar_3r")
    assert reach_problems(spans(robot.joints), robot.root_link) == []
    far = [s._replace(length=1e200) if i == 1 else s for i, s in enumerate(spans(robot.joints))]
    (problem,) = reach_problems(far, robot.root_link)
    assert problem.kind is TreeProblemKind.OUT_OF_REACH and problem.joint == robot.joints[1].name


def test_messages_never_echo_a_huge_value_whole():
    numbers = " ".join(["1"] * 2_000_000)
    e = one_error(doc(ROBOT, '<link name="a"/><link name="b"/>', fixed("f", "a", "b", f'<origin xyz="{numbers}"/>'),
                      END))
    assert len(e.message) < 400 and "got 2000000" in e.message and "characters]" in e.message
    name = "x" * 1_000_000
    found = check_urdf_string(doc(ROBOT, '<link name="a"/>', fixed(name, "a", "b"), END))
    assert found and all(len(d.message) <= MESSAGE_LIMIT for d in found)


def test_the_cli_never_prints_a_huge_message_whole(tmp_path, capsys):
    from tests.cli._helpers import run

    path = tmp_path / "r.urdf"
    path.write_text(doc(ROBOT, '<link name="a"/><link name="b"/>', fixed("f", "a", "b"), END))
    code, out, err = run(capsys, "fk", str(path), "--link", "y" * 100_000)
    assert code == 2 and out == ""
    assert len(err) < MESSAGE_LIMIT + 100 and "characters]" in err


def test_links_out_of_order_are_reported_as_such_before_what_they_reach():
    far = np.eye(4)
    far[0, 3] = 1e200
    joints = (Joint("f2", JointType.FIXED, "b", "c", far), Joint("f1", JointType.FIXED, "a", "b"))
    with pytest.warns(DeprecationWarning), pytest.raises(ModelError, match="expects link_names in topological order"):
        Robot("r", ("a", "b", "c"), joints)
    with pytest.raises(ModelError, match="link 'c' can lie 1e\\+200 m"):  # once ordered: what it reaches
        assemble("r", ["a", "b", "c"], joints)
