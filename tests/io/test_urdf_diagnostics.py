"""Strict mode: one test per diagnostic, each asserting the exact line and the key words of the message."""

from __future__ import annotations

import pytest

from kinetree import URDFError
from kinetree.io.urdf import JOINT_TYPES, check_urdf, check_urdf_string, parse_urdf_string, read_urdf
from tests.io._urdf_helpers import END, ROBOT, ROBOT11, doc, errors, fixed, one_error, revolute

# -- names and duplicates ------------------------------------------------------------------------------


def test_link_without_name():
    d = one_error(doc(ROBOT, '<link name="a"/>', "<link/>", END))
    assert (d.line, d.severity) == (3, "error")
    assert "<link>" in d.message and "'name'" in d.message


def test_joint_without_name():
    d = one_error(doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
                      '<joint type="fixed"><parent link="a"/><child link="b"/></joint>', END))
    assert d.line == 4 and "<joint>" in d.message and "'name'" in d.message


def test_duplicate_link_is_reported_at_the_second():
    d = one_error(doc(ROBOT, '<link name="a"/>', '<link name="a"/>', END))
    assert d.line == 3 and "duplicate link name 'a'" in d.message


def test_duplicate_joint_is_reported_at_the_second():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>',
               fixed("j", "a", "b"), fixed("j", "b", "c"), END)
    d = one_error(text)
    assert d.line == 6 and "duplicate joint name 'j'" in d.message


def test_link_with_two_parents_is_reported_at_the_second_joint():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>',
               fixed("j1", "a", "c"), fixed("j2", "b", "c"), END)
    found = errors(text)
    two = [d for d in found if "two parents" in d.message]
    assert len(two) == 1 and two[0].line == 6
    assert "'j1'" in two[0].message and "'j2'" in two[0].message


def test_cycle():
    text = doc(ROBOT, '<link name="root"/>', '<link name="a"/>', '<link name="b"/>',
               fixed("ab", "a", "b"), fixed("ba", "b", "a"), END)
    d = one_error(text)
    assert "cycle" in d.message and "'ab'" in d.message and "'ba'" in d.message
    assert d.line in (5, 6)  # the line of the joint the message starts from
    assert d.line == {"'ab'": 5, "'ba'": 6}[d.message.split(": ")[1].split(" -> ")[0]]


def test_more_than_one_root_is_reported_at_the_second_root():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>', fixed("j", "a", "b"), END)
    d = one_error(text)
    assert d.line == 4 and "more than one root" in d.message and "'c'" in d.message


def test_no_links():
    d = one_error(doc("", ROBOT, END))
    assert d.line == 2 and "no links" in d.message


@pytest.mark.parametrize("role", ["parent", "child"])
def test_joint_naming_a_missing_link_is_reported_at_that_element(role):
    parent, child = ("x", "a") if role == "parent" else ("a", "x")
    text = doc(ROBOT, '<link name="a"/>', '<joint name="j" type="fixed">', f'<parent link="{parent}"/>',
               f'<child link="{child}"/>', "</joint>", END)
    found = [d for d in errors(text) if "does not exist" in d.message]
    assert len(found) == 1
    assert found[0].line == (4 if role == "parent" else 5)
    assert f"{role} link 'x'" in found[0].message


def test_joint_naming_two_missing_links_reports_each_at_its_element():
    text = doc(ROBOT, '<link name="a"/>', '<joint name="j" type="fixed">', '<parent link="x"/>',
               '<child link="y"/>', "</joint>", END)
    found = [(d.line, d.message) for d in errors(text)]
    assert found == [(4, "joint 'j' names parent link 'x', which does not exist"),
                     (5, "joint 'j' names child link 'y', which does not exist")]


def test_missing_link_line_does_not_depend_on_the_joint_name():
    # a joint named like a message: its line comes from the problem's kind, not from matching its text
    name = "names child link"
    text = doc(ROBOT, '<link name="a"/>', f'<joint name="{name}" type="fixed">', '<parent link="x"/>',
               '<child link="a"/>', "</joint>", END)
    (d,) = [d for d in errors(text) if "does not exist" in d.message]
    assert d.line == 4 and "parent link 'x'" in d.message


@pytest.mark.parametrize("role", ["parent", "child"])
def test_missing_parent_or_child_element(role):
    other = "child" if role == "parent" else "parent"
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<joint name="j" type="fixed">',
               f'<{other} link="a"/>', "</joint>", END)
    found = errors(text)
    missing = [d for d in found if f"no <{role}>" in d.message]
    assert len(missing) == 1 and missing[0].line == 4 and "'j'" in missing[0].message
    assert not [d for d in found if "link ''" in d.message]  # no cascade about an empty link name


def test_parent_without_link_attribute():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<joint name="j" type="fixed">',
               "<parent/>", '<child link="b"/>', "</joint>", END)
    found = errors(text)
    assert any(d.line == 5 and "'link'" in d.message and "<parent>" in d.message for d in found)


# -- joints ----------------------------------------------------------------------------------------


def test_unknown_joint_type_lists_the_valid_types():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               '<joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint>', END)
    d = one_error(text)
    assert d.line == 4 and '"hinge"' in d.message
    assert all(kind in d.message for kind in JOINT_TYPES)


def test_joint_without_type():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               '<joint name="j"><parent link="a"/><child link="b"/></joint>', END)
    d = one_error(text)
    assert d.line == 4 and "no 'type'" in d.message and "revolute" in d.message


@pytest.mark.parametrize("kind", ["revolute", "prismatic"])
def test_limited_joint_without_limit(kind):
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               f'<joint name="j" type="{kind}"><parent link="a"/><child link="b"/></joint>', END)
    d = one_error(text)
    assert d.line == 4 and "<limit>" in d.message and kind in d.message


def test_continuous_joint_needs_no_limit():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               '<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>', END)
    assert errors(text) == []


@pytest.mark.parametrize("attr", ["effort", "velocity"])
def test_limit_without_effort_or_velocity(attr):
    attrs = {"effort": "1", "velocity": "1", "lower": "0", "upper": "1"}
    del attrs[attr]
    limit = "<limit " + " ".join(f'{k}="{v}"' for k, v in attrs.items()) + "/>"
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>', limit, "</joint>", END)
    d = one_error(text)
    assert d.line == 5 and repr(attr) in d.message


@pytest.mark.parametrize("kind", ["revolute", "continuous", "prismatic", "planar"])
def test_zero_axis(kind):
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               f'<joint name="j" type="{kind}"><parent link="a"/><child link="b"/>',
               '<limit effort="1" velocity="1"/>', '<axis xyz="0 0 0"/>', "</joint>", END)
    d = one_error(text)
    assert d.line == 6 and 'axis xyz="0 0 0"' in d.message and "non-zero" in d.message


def test_non_unit_axis_is_legal():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               revolute("j", "a", "b", '<axis xyz="0 0 2"/>'), END)
    assert list(check_urdf_string(text)) == []


def test_lower_greater_than_upper():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               '<joint name="j" type="prismatic"><parent link="a"/><child link="b"/>',
               '<limit effort="1" velocity="1" lower="1" upper="-1"/>', "</joint>", END)
    d = one_error(text)
    assert d.line == 5 and "lower" in d.message and "greater than" in d.message and '"-1"' in d.message


def test_second_origin_in_a_joint():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               fixed("j", "a", "b", '<origin xyz="1 0 0"/>\n<origin xyz="2 0 0"/>'), END)
    d = one_error(text)
    assert d.line == 5 and "second <origin>" in d.message and "line 4" in d.message


# -- mimic -----------------------------------------------------------------------------------------


def test_mimic_naming_an_unknown_joint():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', revolute("j", "a", "b", "\n"
               '<mimic joint="ghost"/>'), END)
    d = one_error(text)
    assert d.line == 5 and "'ghost'" in d.message and "does not exist" in d.message


def test_mimic_loop():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>',
               revolute("j1", "a", "b", '<mimic joint="j2"/>'),
               revolute("j2", "b", "c", '<mimic joint="j1"/>'), END)
    d = one_error(text)
    assert "loop" in d.message and "'j1'" in d.message and "'j2'" in d.message
    assert d.line == 5  # the mimic element of the first joint in the loop


@pytest.mark.parametrize("kind", ["fixed", "planar", "floating"])
def test_mimic_on_a_joint_that_cannot_mimic(kind):
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>', revolute("j1", "a", "b"),
               f'<joint name="j2" type="{kind}"><parent link="b"/><child link="c"/>',
               '<mimic joint="j1"/>', "</joint>", END)
    # a warning, not an error, in strict mode: the <mimic> has no effect on a joint without a coordinate
    robot = parse_urdf_string(text)
    (w,) = robot.diagnostics
    assert w.severity == "warning" and w.line == 7 and f"type {kind} has a <mimic>" in w.message
    assert robot.joints[1].mimic is not None and robot.joints[1].mimic.joint == "j1"  # kept in the data
    from kinetree.io._robot_from_urdf import robot_from_urdf

    model = robot_from_urdf(robot)
    assert model.joint("j2").mimic is None  # ignored by the model


def test_mimic_of_a_fixed_joint():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>', fixed("j1", "a", "b"),
               revolute("j2", "b", "c", '\n<mimic joint="j1"/>'), END)
    d = one_error(text)
    assert d.line == 7 and "'j1' of type fixed" in d.message


def test_mimic_without_joint_attribute():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', revolute("j", "a", "b", "\n<mimic/>"), END)
    d = one_error(text)
    assert d.line == 5 and "<mimic>" in d.message and "'joint'" in d.message


# -- links ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("missing, present", [("mass", '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>'),
                                               ("inertia", '<mass value="1"/>')])
def test_inertial_without_mass_or_inertia(missing, present):
    d = one_error(doc(ROBOT, '<link name="x">', f"<inertial>{present}</inertial>", "</link>", END))
    assert d.line == 3 and f"no <{missing}>" in d.message and "'x'" in d.message


def test_inertia_missing_an_attribute():
    d = one_error(doc(ROBOT, '<link name="x"><inertial><mass value="1"/>',
                      '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0"/></inertial></link>', END))
    assert d.line == 3 and "'izz'" in d.message


@pytest.mark.parametrize("kind", ["visual", "collision"])
def test_visual_or_collision_without_geometry(kind):
    d = one_error(doc(ROBOT, '<link name="x">', f'<{kind}><origin xyz="0 0 0"/></{kind}>', "</link>", END))
    assert d.line == 3 and "no <geometry>" in d.message and kind in d.message


def test_geometry_without_shape_lists_the_shapes():
    d = one_error(doc(ROBOT, '<link name="x"><visual>', "<geometry><cone/></geometry>", "</visual></link>",
                      END))
    assert d.line == 3 and "no shape" in d.message
    assert all(shape in d.message for shape in ("box", "cylinder", "sphere", "mesh", "capsule"))


def test_geometry_with_two_shapes():
    d = one_error(doc(ROBOT, '<link name="x"><visual><geometry><sphere radius="1"/>', '<box size="1 1 1"/>',
                      "</geometry></visual></link>", END))
    assert d.line == 3 and "2 shapes" in d.message


@pytest.mark.parametrize("shape, attr", [("mesh", "filename"), ("cylinder", "length"), ("box", "size"),
                                         ("sphere", "radius")])
def test_shape_missing_its_required_attribute(shape, attr):
    attrs = {"mesh": 'scale="1 1 1"', "cylinder": 'radius="1"', "box": "", "sphere": ""}[shape]
    d = one_error(doc(ROBOT, '<link name="x"><visual><geometry>', f"<{shape} {attrs}/>",
                      "</geometry></visual></link>", END))
    assert d.line == 3 and repr(attr) in d.message


def test_visual_material_that_is_not_defined():
    # a warning in both modes: a color does not change the kinematics
    robot = parse_urdf_string(doc(ROBOT, '<material name="red"><color rgba="1 0 0 1"/></material>',
                                  '<link name="x"><visual><geometry><sphere radius="1"/></geometry>',
                                  '<material name="blue"/>', "</visual></link>", END))
    (d,) = robot.diagnostics
    assert d.severity == "warning"
    assert d.line == 4 and "'blue'" in d.message and "not defined" in d.message and "'red'" in d.message


def test_robot_level_material_defined_twice():
    d = one_error(doc(ROBOT, '<material name="red"><color rgba="1 0 0 1"/></material>',
                      '<material name="red"><color rgba="0.9 0 0 1"/></material>', '<link name="x"/>', END))
    assert d.line == 3 and "'red'" in d.message and "twice" in d.message and "line 2" in d.message


def test_robot_level_material_without_name():
    d = one_error(doc(ROBOT, '<material><color rgba="1 0 0 1"/></material>', '<link name="x"/>', END))
    assert d.line == 2 and "'name'" in d.message


def test_origin_with_rpy_and_quaternion():
    d = one_error(doc(ROBOT11, '<link name="x"><visual>', '<origin rpy="0 0 0" quat_xyzw="0 0 0 1"/>',
                      '<geometry><sphere radius="1"/></geometry></visual></link>', END))
    assert d.line == 3 and "rpy" in d.message and "quat_xyzw" in d.message


def test_zero_quaternion():
    d = one_error(doc(ROBOT11, '<link name="x"><visual>', '<origin quat_xyzw="0 0 0 0"/>',
                      '<geometry><sphere radius="1"/></geometry></visual></link>', END))
    assert d.line == 3 and "non-zero quaternion" in d.message


# -- document ------------------------------------------------------------------------------------------


def test_root_element_not_robot():
    d = one_error(doc('<?xml version="1.0"?>', '<model name="r"><link name="a"/></model>'))
    assert d.line == 2 and "<model>" in d.message and "<robot>" in d.message


def test_robot_without_name():
    d = one_error(doc('<robot>', '<link name="a"/>', END))
    assert d.line == 1 and "<robot>" in d.message and "'name'" in d.message


@pytest.mark.parametrize("version, word", [("2.0", "unsupported"), ("one", "major.minor")])
def test_bad_robot_version(version, word):
    d = one_error(doc(f'<robot name="r" version="{version}">', '<link name="a"/>', END))
    assert d.line == 1 and word in d.message


def test_xml_syntax_error_is_a_diagnostic_with_its_line():
    d = one_error(doc(ROBOT, '<link name="a"/>', '<link name="b">', END))
    assert d.line == 4 and "XML syntax error" in d.message


def test_empty_document():
    d = one_error("")
    assert "XML syntax error" in d.message


def test_every_problem_is_collected_errors_first_in_line_order():
    text = doc(ROBOT, "<link/>", '<link name="a"/>', '<link name="a"/>',
               '<joint name="j" type="hinge"><parent link="a"/><child link="z"/></joint>',
               '<joint name="k" type="fixed"><parent link="a"/><child link="a"/>',
               '<origin xyz="1 2"/></joint>', END)
    found = [d for d in check_urdf_string(text, filename="bad.urdf") if d.severity == "error"]
    assert [d.line for d in found] == sorted(d.line for d in found)
    assert {d.line for d in found} >= {2, 4, 5, 7}
    with pytest.raises(URDFError) as info:
        parse_urdf_string(text, filename="bad.urdf")
    assert info.value.diagnostics == tuple(found)
    assert str(info.value).startswith("bad.urdf:2: error: ")
    assert f"(and {len(found) - 1} more)" in str(info.value)


def test_file_diagnostics_name_the_path_as_given(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "r.urdf").write_text(doc(ROBOT, "<link/>", END))
    with pytest.raises(URDFError) as info:
        read_urdf("sub/r.urdf")
    assert str(info.value).startswith("sub/r.urdf:2: error:")
    assert check_urdf(tmp_path / "sub" / "r.urdf")[0].file == str(tmp_path / "sub" / "r.urdf")


def test_check_urdf_reports_an_unreadable_file(tmp_path):
    (d,) = check_urdf(tmp_path / "missing.urdf")
    assert d.severity == "error" and d.line == 0 and "cannot read" in d.message
    with pytest.raises(FileNotFoundError):
        read_urdf(tmp_path / "missing.urdf")


def test_fixed_joint_mimicking_a_ghost_is_only_a_warning():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', fixed("j", "a", "b", '<mimic joint="ghost"/>'), END)
    robot = parse_urdf_string(text)
    assert [d.severity for d in robot.diagnostics] == ["warning"]


def test_mimic_of_a_joint_with_a_bad_type_gives_one_error():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>',
               '<joint name="j1" type="hinge"><parent link="a"/><child link="b"/></joint>',
               revolute("j2", "b", "c", '<mimic joint="j1"/>'), END)
    errs = errors(text)
    assert len(errs) == 1 and "hinge" in errs[0].message


def test_quat_xyzw_origin_is_exact_near_gimbal_lock():
    import numpy as np

    from kinetree.spatial import quat_xyzw_to_matrix, rpy_to_matrix

    for eps in (1e-5, 1e-7, 1e-9, 0.0):
        half = (np.pi / 2 - eps) / 2
        quat = (0.0, float(np.sin(half)), 0.0, float(np.cos(half)))  # pitch just below π/2
        text = doc(ROBOT11, '<link name="a"/>', '<link name="b"/>',
                   fixed("j", "a", "b", f'<origin quat_xyzw="{" ".join(repr(v) for v in quat)}"/>'), END)
        rpy = parse_urdf_string(text).joints[0].origin.rpy
        assert np.max(np.abs(rpy_to_matrix(np.array(rpy)) - quat_xyzw_to_matrix(np.array(quat)))) < 1e-15


def test_line_numbers_past_the_parser_limit_say_so():
    text = '<robot name="r">' + "\n" * 70_000 + '<link name="a"/><link name="a"/></robot>'
    diagnostics = check_urdf_string(text)
    assert any(d.line == 65535 and "duplicate" in d.message for d in diagnostics)
    assert any(d.severity == "warning" and "65535" in d.message for d in diagnostics)


def test_quat_xyzw_needs_version_1_1_and_new_versions_warn():
    """As urdfdom (its PR #235): quat_xyzw is read from version 1.1 on; in a 1.0 document it is ignored with a
    warning saying why (so kinetree and Pinocchio agree); versions beyond the specification's warn."""
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', fixed("j", "a", "b", '<origin quat_xyzw="0 0 1 0"/>'), END)
    robot = parse_urdf_string(text, strict=True)
    assert robot.joints[0].origin.rpy == (0.0, 0.0, 0.0)
    (w,) = [d for d in robot.diagnostics if d.severity == "warning"]
    assert w.line == 4 and "version 1.1" in w.message and "ignored" in w.message
    text11 = text.replace(ROBOT, ROBOT11)
    assert abs(abs(parse_urdf_string(text11).joints[0].origin.rpy[2]) - 3.141592653589793) < 1e-15
    newer = parse_urdf_string(text.replace(ROBOT, '<robot name="r" version="1.5">'))
    assert any("1.5" in d.message and d.severity == "warning" for d in newer.diagnostics)


def test_a_misspelt_parent_is_the_one_error_with_the_close_link():
    # the joint's child 'l1' is left without a parent: "more than one root link" would only follow from it
    text = doc(ROBOT, '<link name="base"/>', '<link name="l1"/>', '<joint name="j1" type="fixed">',
               '<parent link="bsae"/>', '<child link="l1"/>', "</joint>", END)
    (d,) = check_urdf_string(text, filename="r.urdf")
    assert str(d) == "r.urdf:5: error: joint 'j1' names parent link 'bsae', which does not exist; did you mean 'base'?"
    with pytest.raises(URDFError) as info:
        parse_urdf_string(text)
    assert str(info.value).startswith("<string>:5: error: joint 'j1' names parent link 'bsae'")


def test_a_misspelt_child_and_joint_type_suggest_the_close_names():
    text = doc(ROBOT, '<link name="base"/>', '<link name="arm"/>', '<joint name="j1" type="revolut">',
               '<parent link="base"/>', '<child link="amr"/>', '<limit effort="1" velocity="1"/>', "</joint>", END)
    found = [(d.line, d.message) for d in errors(text)]
    assert found == [(4, 'joint \'j1\' type="revolut" is not a joint type; expected one of '
                         + ", ".join(JOINT_TYPES) + "; did you mean 'revolute'?"),
                     (6, "joint 'j1' names child link 'amr', which does not exist; did you mean 'arm'?")]


def test_a_misspelt_mimic_leader_suggests_the_joint():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>', revolute("j1", "a", "b"),
               revolute("j2", "b", "c", '<mimic joint="j11"/>'), END)
    d = one_error(text)
    assert d.line == 6 and d.message.endswith("which does not exist; did you mean 'j1'?")
