"""Lenient mode (strict=False): repairable problems become warnings with a documented repair; the rest raise."""

from __future__ import annotations

import pytest

from kinetree import URDFError
from kinetree.io.urdf import Material, UrdfLimit, parse_urdf_string, read_urdf, urdf_to_string
from kinetree.model import Robot
from tests.io._urdf_helpers import END, ROBOT, doc, fixed, revolute


def lenient(text: str):
    return parse_urdf_string(text, strict=False)


def warnings_of(robot) -> list:
    assert all(d.severity == "warning" for d in robot.diagnostics)
    return list(robot.diagnostics)


@pytest.mark.parametrize("kind", ["revolute", "prismatic"])
def test_missing_limit_becomes_zero_limit(kind):
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               f'<joint name="j" type="{kind}"><parent link="a"/><child link="b"/></joint>', END)
    with pytest.raises(URDFError):
        parse_urdf_string(text)
    robot = lenient(text)
    assert robot.joints[0].limit == UrdfLimit(0.0, 0.0, 0.0, 0.0)
    (w,) = warnings_of(robot)
    assert w.line == 4 and "<limit>" in w.message and "lower=upper=effort=velocity=0" in w.message


@pytest.mark.parametrize("attr", ["effort", "velocity"])
def test_missing_effort_or_velocity_becomes_zero(attr):
    other = "velocity" if attr == "effort" else "effort"
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>',
               f'<limit {other}="2" lower="-1" upper="1"/>', "</joint>", END)
    robot = lenient(text)
    limit = robot.joints[0].limit
    assert getattr(limit, attr) == 0.0 and getattr(limit, other) == 2.0
    assert (limit.lower, limit.upper) == (-1.0, 1.0)
    (w,) = warnings_of(robot)
    assert w.line == 5 and f"using {attr}=0" in w.message


def test_missing_k_velocity_becomes_zero():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               revolute("j", "a", "b", '\n<safety_controller k_position="3"/>'), END)
    with pytest.raises(URDFError):
        parse_urdf_string(text)
    robot = lenient(text)
    safety = robot.joints[0].safety_controller
    assert (safety.k_velocity, safety.k_position) == (0.0, 3.0)
    assert warnings_of(robot)[0].line == 5


def test_mimic_of_an_unknown_joint_is_removed_and_the_joint_kept():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>',
               revolute("j1", "a", "b", '<mimic joint="ghost"/>'), revolute("j2", "b", "c", '<mimic joint="j1"/>'),
               END)
    robot = lenient(text)
    assert [j.name for j in robot.joints] == ["j1", "j2"]
    assert robot.joints[0].mimic is None
    assert robot.joints[1].mimic is not None and robot.joints[1].mimic.joint == "j1"
    (w,) = warnings_of(robot)
    assert w.line == 5 and "'ghost'" in w.message and "independent" in w.message


@pytest.mark.parametrize("kind", ["fixed", "planar", "floating"])
def test_mimic_on_a_joint_that_cannot_mimic_is_kept_with_a_warning(kind):
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>', revolute("j1", "a", "b"),
               f'<joint name="j2" type="{kind}"><parent link="b"/><child link="c"/><mimic joint="j1"/></joint>',
               END)
    robot = lenient(text)
    assert robot.joints[1].type == kind and robot.joints[1].mimic is not None
    (w,) = warnings_of(robot)
    assert w.line == 6 and "has no effect" in w.message


def test_mimic_of_a_fixed_joint_is_removed():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>', fixed("j1", "a", "b"),
               revolute("j2", "b", "c", '<mimic joint="j1"/>'), END)
    robot = lenient(text)
    assert robot.joints[1].mimic is None and len(robot.joints) == 2
    assert "of type fixed" in warnings_of(robot)[0].message


def test_undefined_material_keeps_its_name_without_color():
    text = doc(ROBOT, '<link name="x"><visual><geometry><sphere radius="1"/></geometry>',
               '<material name="blue"/></visual></link>', END)
    robot = lenient(text)
    assert robot.links[0].visuals[0].material == Material("blue", None, None)
    assert warnings_of(robot)[0].line == 3


def test_repeated_singleton_uses_the_first():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               fixed("j", "a", "b", '<origin xyz="1 0 0"/>\n<origin xyz="2 0 0"/>'), END)
    robot = lenient(text)
    assert robot.joints[0].origin.xyz == (1.0, 0.0, 0.0)
    (w,) = warnings_of(robot)
    assert w.line == 5 and "the second is ignored" in w.message


@pytest.mark.parametrize("owner, inner, first, second", [
    ("link", "", '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>',
     '<inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'),
    ("inertial", '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>', '<mass value="1"/>',
     '<mass value="2"/>'),
    ("visual", '<geometry><sphere radius="1"/></geometry>', '<origin xyz="1 0 0"/>', '<origin xyz="2 0 0"/>'),
    ("collision", '<geometry><sphere radius="1"/></geometry>', '<origin xyz="1 0 0"/>', '<origin xyz="2 0 0"/>'),
])
def test_repeated_part_of_a_link_uses_the_first(owner, inner, first, second):
    body = f"{first}\n{second}" if owner == "link" else f"<{owner}>{inner}{first}\n{second}</{owner}>"
    robot = lenient(doc(ROBOT, f'<link name="a">{body}</link>', END))
    link = robot.links[0]
    if owner in ("link", "inertial"):
        assert link.inertial.mass == 1.0
    else:
        assert (link.visuals or link.collisions)[0].origin.xyz == (1.0, 0.0, 0.0)
    (w,) = warnings_of(robot)
    assert w.line == 3 and "second <" in w.message and "line 2" in w.message and "the second is ignored" in w.message


_INERTIA = '<inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/>'


@pytest.mark.parametrize("inertial, line, words, mass, inertia", [
    # as in sdformat's own test files: a mass and no <inertia>
    ('<inertial>\n<mass value="2"/></inertial>', 2, ["no <inertia>", "the inertia is taken as zero"], 2.0,
     (0.0,) * 6),
    (f'<inertial>\n{_INERTIA}</inertial>', 2, ["no <mass>", "the mass is taken as 0"], 0.0, (1.0, 0.0, 0.0, 2.0, 0.0, 3.0)),
    (f'<inertial><mass\n/>{_INERTIA}</inertial>', 3, ["<mass>", "no 'value'", "taken as 0"], 0.0,
     (1.0, 0.0, 0.0, 2.0, 0.0, 3.0)),
    ('<inertial><mass value="2"/>\n<inertia ixx="1" iyy="2" izz="3"/></inertial>', 3,
     ["<inertia>", "no 'ixy', 'ixz', 'iyz'", "taken as 0"], 2.0, (1.0, 0.0, 0.0, 2.0, 0.0, 3.0)),
])
def test_what_an_inertial_lacks_is_zero(inertial, line, words, mass, inertia):
    text = doc(ROBOT, f'<link name="a">{inertial}</link>', '<link name="b"/>', revolute("j", "a", "b"), END)
    (error,) = [d for d in parse_error(text).diagnostics]  # strict: an error at the same line
    assert error.severity == "error" and error.line == line
    robot = lenient(text)
    (w,) = warnings_of(robot)
    assert w.line == line and all(word in w.message for word in words) and "link 'a'" in w.message
    got = robot.links[0].inertial
    assert got.mass == mass
    i = got.inertia
    assert (i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz) == inertia
    # the repaired robot has the kinematics of the same file without <inertial>, and writes a valid URDF
    bare = parse_urdf_string(doc(ROBOT, '<link name="a"/>', '<link name="b"/>', revolute("j", "a", "b"), END))
    assert Robot.from_urdf(robot).fk([0.4]).tolist() == Robot.from_urdf(bare).fk([0.4]).tolist()
    again = parse_urdf_string(urdf_to_string(robot))  # strict
    assert again.links[0].inertial.mass == mass and again.links[0].inertial.inertia.izz == inertia[5]


def test_a_bad_inertia_value_is_still_an_error_in_lenient_mode():
    text = doc(ROBOT, '<link name="a"><inertial><mass value="1"/>',
               '<inertia ixx="1" iyy="x" izz="1"/></inertial></link>', END)
    info = parse_error(text, strict=False)
    assert [d.severity for d in info.diagnostics] == ["error", "warning"]
    assert "iyy" in info.diagnostics[0].message and "'ixy', 'ixz', 'iyz'" in info.diagnostics[1].message


def parse_error(text: str, *, strict: bool = True) -> URDFError:
    with pytest.raises(URDFError) as info:
        parse_urdf_string(text, strict=strict)
    return info.value


def test_repeated_robot_level_material_uses_the_first():
    text = doc(ROBOT, '<material name="m"><color rgba="1 0 0 1"/></material>',
               '<material name="m"><color rgba="0 1 0 1"/></material>',
               '<link name="x"><visual><geometry><sphere radius="1"/></geometry><material name="m"/></visual>'
               "</link>", END)
    robot = lenient(text)
    assert robot.materials == (Material("m", (1.0, 0.0, 0.0, 1.0)),)
    assert robot.links[0].visuals[0].material.color == (1.0, 0.0, 0.0, 1.0)


UNREPAIRABLE = {
    "cycle": doc(ROBOT, '<link name="r"/>', '<link name="a"/>', '<link name="b"/>', fixed("ab", "a", "b"),
                 fixed("ba", "b", "a"), END),
    "two parents": doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>',
                       fixed("j1", "a", "c"), fixed("j2", "b", "c"), END),
    "duplicate link": doc(ROBOT, '<link name="a"/>', '<link name="a"/>', END),
    "duplicate joint": doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>',
                           fixed("j", "a", "b"), fixed("j", "b", "c"), END),
    "unknown type": doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
                        '<joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint>', END),
    "bad number": doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
                      fixed("j", "a", "b", '<origin xyz="1 0 zero"/>'), END),
    "missing link": doc(ROBOT, '<link name="a"/>', fixed("j", "a", "b"), END),
    "two roots": doc(ROBOT, '<link name="a"/>', '<link name="b"/>', END),
    "mimic loop": doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>',
                      revolute("j1", "a", "b", '<mimic joint="j2"/>'),
                      revolute("j2", "b", "c", '<mimic joint="j1"/>'), END),
    "lower > upper": doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
                         '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
                         '<limit effort="1" velocity="1" lower="2" upper="1"/></joint>', END),
    "negative mass": doc(ROBOT, '<link name="a"><inertial><mass value="-1"/>'
                         '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>', END),
    "missing parent": doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
                          '<joint name="j" type="fixed"><child link="b"/></joint>', END),
}


@pytest.mark.parametrize("problem", sorted(UNREPAIRABLE))
def test_unrepairable_problems_still_raise(problem):
    with pytest.raises(URDFError) as info:
        lenient(UNREPAIRABLE[problem])
    assert any(d.severity == "error" for d in info.value.diagnostics)


def test_warnings_do_not_hide_errors():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>',
               '<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint>',
               fixed("k", "a", "b"), END)
    with pytest.raises(URDFError) as info:
        lenient(text)
    severities = [d.severity for d in info.value.diagnostics]
    assert severities[0] == "error" and "warning" in severities  # errors first, warnings kept


def test_a_clean_file_has_no_diagnostics(tmp_path):
    path = tmp_path / "r.urdf"
    path.write_text(doc(ROBOT, '<link name="a"/>', '<link name="b"/>', revolute("j", "a", "b"), END))
    assert read_urdf(path).diagnostics == () == read_urdf(path, strict=False).diagnostics
