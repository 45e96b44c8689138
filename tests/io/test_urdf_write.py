"""``write_urdf`` / ``urdf_to_string``: each element is written, absent ones are not, numbers and names exactly."""

from __future__ import annotations

import dataclasses

import pytest
from lxml import etree

import kinetree
import kinetree.io
import kinetree.io.urdf as urdf
from kinetree import KinetreeError
from kinetree.io.urdf import (
    Box,
    Extra,
    Material,
    Mesh,
    Origin,
    UrdfJoint,
    UrdfLink,
    UrdfRobot,
    Visual,
    parse_urdf_string,
    read_urdf,
    urdf_to_string,
    write_urdf,
)
from kinetree.model._robot import assemble
from tests.io._urdf_helpers import END, ROBOT, doc, fixed, revolute

SAFE = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, remove_comments=False)


def rewrite(text: str, *, strict: bool = True):
    """(the robot read from ``text``, the text written for it, its root element, the robot read back)."""
    robot = parse_urdf_string(text, strict=strict)
    out = urdf_to_string(robot)
    again = parse_urdf_string(out, strict=strict)
    assert dataclasses.replace(again, diagnostics=()) == dataclasses.replace(robot, diagnostics=())
    return robot, out, etree.fromstring(out.encode("utf-8"), SAFE), again


def two_links(joint_extra: str = "", link_body: str = "") -> str:
    return doc(ROBOT, f'<link name="a">{link_body}</link>', '<link name="b"/>',
               revolute("j", "a", "b", joint_extra), END)


def attrs(root, path: str) -> dict[str, str]:
    (elem,) = root.findall(path)
    return dict(elem.attrib)


# -- the public surface --------------------------------------------------------------------------------------

def test_writers_are_exported_and_documented():
    for name in ("write_urdf", "urdf_to_string"):
        assert name in urdf.__all__ and name in kinetree.io.__all__
        assert getattr(kinetree.io, name) is getattr(urdf, name)
        assert getattr(urdf, name).__doc__.strip()


def test_write_urdf_returns_the_text_and_writes_utf8_with_a_declaration(tmp_path):
    robot = parse_urdf_string(doc('<robot name="bot">', '<link name="kéy🤖"/>', END))
    path = tmp_path / "bot.urdf"
    text = write_urdf(robot, path)
    assert text == urdf_to_string(robot) == write_urdf(robot)
    raw = path.read_bytes()
    assert raw.startswith(b'<?xml version="1.0" encoding="utf-8"?>\n<robot name="bot">')
    assert raw.decode("utf-8") == text and "kéy🤖".encode() in raw
    assert read_urdf(path).links[0].name == "kéy🤖"


def test_write_urdf_accepts_a_str_path(tmp_path):
    robot = parse_urdf_string(doc(ROBOT, '<link name="a"/>', END))
    write_urdf(robot, str(tmp_path / "r.urdf"))
    assert read_urdf(tmp_path / "r.urdf").links == robot.links


def test_output_is_two_space_indented():
    _, out, _, _ = rewrite(two_links())
    lines = out.splitlines()
    assert lines[1:4] == ['<robot name="r">', '  <link name="a"/>', '  <link name="b"/>']
    assert '  <joint name="j" type="revolute">' in lines and '    <parent link="a"/>' in lines
    assert lines[-1] == "</robot>" and out.endswith("</robot>\n")


def test_a_kinematic_robot_is_written_from_its_source(tmp_path):
    path = tmp_path / "r.urdf"
    path.write_text(two_links('<dynamics damping="0.5"/>'))
    robot = kinetree.load(path)
    assert write_urdf(robot) == write_urdf(robot.source)


def test_a_kinematic_robot_without_a_description_is_refused():
    robot = assemble("lonely", ["base"], [])
    with pytest.raises(KinetreeError, match="'lonely' has no description to write"):
        write_urdf(robot)


def test_other_objects_are_a_type_error():
    with pytest.raises(TypeError, match="UrdfRobot"):
        urdf_to_string("<robot/>")


# -- each element is written ---------------------------------------------------------------------------------

def test_mimic_is_written():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', '<link name="c"/>', revolute("j1", "a", "b"),
               revolute("j2", "b", "c", '<mimic joint="j1" multiplier="-2.5" offset="0.125"/>'), END)
    robot, _, root, again = rewrite(text)
    assert attrs(root, "joint[@name='j2']/mimic") == {"joint": "j1", "multiplier": "-2.5", "offset": "0.125"}
    assert again.joints[1].mimic == robot.joints[1].mimic and robot.joints[1].mimic is not None


def test_safety_controller_is_written():
    _, _, root, again = rewrite(two_links('<safety_controller soft_lower_limit="-1.5" soft_upper_limit="2" '
                                          'k_position="10" k_velocity="0.5"/>'))
    assert attrs(root, "joint/safety_controller") == {"soft_lower_limit": "-1.5", "soft_upper_limit": "2.0",
                                                      "k_position": "10.0", "k_velocity": "0.5"}
    assert again.joints[0].safety_controller.k_velocity == 0.5


def test_calibration_is_written_with_exactly_its_attributes():
    _, _, root, again = rewrite(two_links('<calibration rising="0.25"/>'))
    assert attrs(root, "joint/calibration") == {"rising": "0.25"}
    assert (again.joints[0].calibration.rising, again.joints[0].calibration.falling) == (0.25, None)
    _, _, root, again = rewrite(two_links("<calibration/>"))
    assert attrs(root, "joint/calibration") == {} and again.joints[0].calibration is not None


def test_dynamics_and_all_four_limit_attributes_are_written():
    _, _, root, _ = rewrite(two_links('<dynamics damping="0.7" friction="-0.0"/>'))
    assert attrs(root, "joint/dynamics") == {"damping": "0.7", "friction": "-0.0"}
    assert attrs(root, "joint/limit") == {"lower": "-1.0", "upper": "1.0", "effort": "1.0", "velocity": "1.0"}


def test_material_color_and_texture_are_written_at_robot_level_and_inline():
    text = doc(ROBOT, '<material name="skin"><color rgba="0.1 0.2 0.3 1"/><texture filename="s.png"/></material>',
               '<link name="a"><visual><geometry><sphere radius="1"/></geometry>',
               '<material name="own"><texture filename="own &amp; &lt;t&gt;.png"/></material></visual></link>', END)
    _, out, root, again = rewrite(text)
    assert attrs(root, "material/color") == {"rgba": "0.1 0.2 0.3 1.0"}
    assert attrs(root, "material/texture") == {"filename": "s.png"}
    assert attrs(root, "link/visual/material/texture") == {"filename": "own & <t>.png"}
    assert "own &amp; &lt;t&gt;.png" in out
    assert again.links[0].visuals[0].material == Material("own", None, "own & <t>.png")


def test_a_material_reference_is_written_as_a_reference():
    text = doc(ROBOT, '<material name="skin"><color rgba="0.5 0.5 0.5 1"/></material>',
               '<link name="a"><visual><geometry><sphere radius="1"/></geometry><material name="skin"/>',
               "</visual></link>", END)
    robot, _, root, again = rewrite(text)
    assert attrs(root, "link/visual/material") == {"name": "skin"}
    assert len(root.find("link/visual/material")) == 0  # no inline color: the bare reference it was
    assert again.links[0].visuals[0].material == robot.links[0].visuals[0].material
    assert again.links[0].visuals[0].material.color == (0.5, 0.5, 0.5, 1.0)


def test_an_undefined_material_reference_stays_a_reference():
    text = doc(ROBOT, '<link name="a"><visual><geometry><sphere radius="1"/></geometry>',
               '<material name="FlatBlack"/></visual></link>', END)
    _, _, root, _ = rewrite(text)
    assert len(root.find("link/visual/material")) == 0


def test_mesh_scale_is_written_only_when_it_is_not_the_default():
    body = '<visual><geometry><mesh filename="m.stl" scale="0.001 -1 1e-3"/></geometry></visual>'
    _, _, root, again = rewrite(two_links(link_body=body))
    assert attrs(root, "link/visual/geometry/mesh") == {"filename": "m.stl", "scale": "0.001 -1.0 0.001"}
    _, _, root, again = rewrite(two_links(link_body='<collision><geometry><mesh filename="m.stl"/></geometry>'
                                                    "</collision>"))
    assert attrs(root, "link/collision/geometry/mesh") == {"filename": "m.stl"}
    assert again.links[0].collisions[0].geometry == Mesh("m.stl")


@pytest.mark.parametrize("shape, expected", [
    ('<box size="1 2 3"/>', ("box", {"size": "1.0 2.0 3.0"})),
    ('<cylinder radius="0.5" length="2"/>', ("cylinder", {"radius": "0.5", "length": "2.0"})),
    ('<capsule radius="0.5" length="2"/>', ("capsule", {"radius": "0.5", "length": "2.0"})),
    ('<sphere radius="0.25"/>', ("sphere", {"radius": "0.25"})),
])
def test_every_shape_is_written(shape, expected):
    _, _, root, _ = rewrite(two_links(link_body=f"<collision><geometry>{shape}</geometry></collision>"))
    (elem,) = root.find("link/collision/geometry")
    assert (elem.tag, dict(elem.attrib)) == expected


def test_inertial_is_written():
    body = ('<inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="2.5"/>'
            '<inertia ixx="1" ixy="-0.1" ixz="0" iyy="2" iyz="0" izz="3e-07"/></inertial>')
    robot, _, root, again = rewrite(two_links(link_body=body))
    assert attrs(root, "link/inertial/mass") == {"value": "2.5"}
    assert attrs(root, "link/inertial/inertia") == {"ixx": "1.0", "ixy": "-0.1", "ixz": "0.0", "iyy": "2.0",
                                                   "iyz": "0.0", "izz": "3e-07"}
    assert attrs(root, "link/inertial/origin") == {"xyz": "0.0 0.0 0.1", "rpy": "0.0 0.0 0.0"}
    assert again.links[0].inertial == robot.links[0].inertial is not None


def test_visual_and_collision_names_are_written_and_absent_names_are_not():
    body = ('<visual name="look &quot;here&quot;"><geometry><sphere radius="1"/></geometry></visual>'
            '<collision name=""><geometry><sphere radius="1"/></geometry></collision>'
            '<collision><geometry><sphere radius="1"/></geometry></collision>')
    _, _, root, again = rewrite(two_links(link_body=body))
    assert root.find("link/visual").get("name") == 'look "here"'
    assert [c.get("name") for c in root.findall("link/collision")] == ["", None]
    assert [c.name for c in again.links[0].collisions] == ["", None]


def test_robot_version_is_written_when_not_the_default():
    _, _, root, _ = rewrite(doc('<robot name="r" version="1.1">', '<link name="a"/>', END))
    assert root.get("version") == "1.1"
    _, _, root, _ = rewrite(doc(ROBOT, '<link name="a"/>', END))
    assert root.get("version") is None


# -- absent elements, numbers, names ------------------------------------------------------------------------

def test_absent_origins_and_axes_are_omitted_present_ones_written():
    text = doc(ROBOT, '<link name="a"><visual><geometry><sphere radius="1"/></geometry></visual></link>',
               '<link name="b"/>', '<link name="c"/>', fixed("f", "a", "b"), fixed("g", "b", "c", "<origin/>"), END)
    _, _, root, _ = rewrite(text)
    assert root.find("link/visual/origin") is None
    assert root.find("joint[@name='f']/origin") is None and root.find("joint[@name='f']/axis") is None
    assert attrs(root, "joint[@name='g']/origin") == {"xyz": "0.0 0.0 0.0", "rpy": "0.0 0.0 0.0"}
    for absent in ("calibration", "dynamics", "limit", "mimic", "safety_controller"):
        assert root.find(f"joint/{absent}") is None


def test_floats_are_written_shortest_round_tripping_and_negative_zero_kept():
    values = [0.1, 1 / 3, -0.0, 5e-324, 1.7976931348623157e308, 1e16, 2.0000000000000004]
    robot = UrdfRobot("r", (UrdfLink("a"), UrdfLink("b")), (UrdfJoint(
        "j", "floating", "a", "b", Origin((values[0], values[1], values[2]), tuple(values[3:6])),
        axis=(values[6], -0.0, 1.0)),))
    _, out, root, again = rewrite(urdf_to_string(robot))
    assert attrs(root, "joint/origin") == {"xyz": "0.1 0.3333333333333333 -0.0",
                                          "rpy": "5e-324 1.7976931348623157e+308 1e+16"}
    assert attrs(root, "joint/axis") == {"xyz": "2.0000000000000004 -0.0 1.0"}
    got = again.joints[0].origin.xyz + again.joints[0].origin.rpy + again.joints[0].axis
    assert [v.hex() for v in got] == [v.hex() for v in values + [-0.0, 1.0]]


def test_negative_zero_origin_is_not_taken_for_an_absent_one():
    robot = UrdfRobot("r", (UrdfLink("a"), UrdfLink("b")),
                      (UrdfJoint("j", "fixed", "a", "b", Origin((-0.0, 0.0, 0.0))),))
    again = parse_urdf_string(urdf_to_string(robot))
    assert again.joints[0].origin.xyz[0].hex() == "-0x0.0p+0"


def test_non_finite_numbers_are_refused():
    robot = UrdfRobot("r", (UrdfLink("a"), UrdfLink("b")),
                      (UrdfJoint("j", "fixed", "a", "b", Origin((0.0, float("nan"), 0.0))),))
    with pytest.raises(KinetreeError, match=r"joint 'j' origin xyz = nan: URDF numbers must be finite"):
        urdf_to_string(robot)


def test_names_are_escaped():
    name = 'a<b>&"c\'\t\nd é'
    robot = UrdfRobot(name, (UrdfLink(name), UrdfLink(name + "2")), (UrdfJoint(name, "fixed", name, name + "2"),))
    out = urdf_to_string(robot)
    again = parse_urdf_string(out)
    assert again.name == again.links[0].name == again.joints[0].parent == again.joints[0].name == name
    assert "&lt;" in out and "&amp;" in out and "&quot;" in out and "&#10;" in out


def test_quat_xyzw_is_written_as_rpy():
    _, _, root, again = rewrite(doc('<robot name="r" version="1.1">', '<link name="a"/>', '<link name="b"/>',
                                    fixed("f", "a", "b", '<origin quat_xyzw="0 0 1 0"/>'), END))
    assert set(attrs(root, "joint/origin")) == {"xyz", "rpy"} and again.joints[0].origin.rpy[2] != 0.0


def test_a_lenient_repair_is_written_out():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               '<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint>', END)
    _, out, root, _ = rewrite(text, strict=False)
    assert attrs(root, "joint/limit") == {"lower": "0.0", "upper": "0.0", "effort": "0.0", "velocity": "0.0"}
    assert parse_urdf_string(out).diagnostics == ()  # the repaired text reads in strict mode


# -- extras and order ---------------------------------------------------------------------------------------

def test_extras_are_written_verbatim_at_each_level():
    gazebo = '<gazebo reference="a"><mu1>0.5</mu1><plugin name="p &amp; q"><x/></plugin></gazebo>'
    text = doc(ROBOT, '<link name="a"><contact><lateral_friction value="1"/></contact></link>', gazebo,
               '<link name="b"/>', revolute("j", "a", "b", "<hint>  spaced  </hint>"), END)
    robot, out, root, again = rewrite(text)
    assert gazebo in out  # not re-indented: no whitespace added inside the extra
    assert [e.xml for e in again.extras] == [gazebo]
    assert again.links[0].extras == robot.links[0].extras and len(robot.links[0].extras) == 1
    assert [e.xml for e in again.joints[0].extras] == ["<hint>  spaced  </hint>"]
    assert root.find("joint/hint") is not None and root.find("link/contact") is not None


def test_extras_inside_a_visual_are_written_in_the_link():
    body = '<visual><geometry><sphere radius="1"/></geometry><material name="m"><gz/></material></visual>'
    robot, _, root, again = rewrite(two_links(link_body=body))
    assert [e.tag for e in robot.links[0].extras] == ["gz"]
    assert root.find("link/gz") is not None and root.find("link/visual/material/gz") is None
    assert again.links[0].extras == robot.links[0].extras


def test_namespaced_extras_keep_their_namespace():
    text = doc('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">',
               '<xacro:property name="p" value="1"/>', '<link name="a"/>', END)
    robot, out, _, again = rewrite(text)
    assert again.extras == robot.extras and again.extras[0].tag == "xacro:property"
    assert 'xmlns:xacro="http://www.ros.org/wiki/xacro"' in out


def test_robot_level_order_follows_the_file():
    text = doc(ROBOT, '<link name="a"/>', '<gazebo reference="a"/>', revolute("j", "a", "b"),
               '<transmission name="t"/>', '<link name="b"/>', '<material name="m"/>', END)
    _, _, root, _ = rewrite(text)
    assert [(e.tag, e.get("name") or e.get("reference")) for e in root] == [
        ("material", "m"), ("link", "a"), ("gazebo", "a"), ("joint", "j"), ("transmission", "t"), ("link", "b")]


def test_elements_built_in_code_are_written_links_joints_then_extras():
    robot = UrdfRobot("r", (UrdfLink("a"), UrdfLink("b")), (UrdfJoint("j", "fixed", "a", "b"),),
                      extras=(Extra("gazebo", "<gazebo/>"),))
    root = etree.fromstring(urdf_to_string(robot).encode("utf-8"))
    assert [e.tag for e in root] == ["link", "link", "joint", "gazebo"]


def test_link_children_follow_the_file():
    body = ('<collision><geometry><sphere radius="1"/></geometry></collision><self_filter/>'
            '<visual><geometry><sphere radius="2"/></geometry></visual>'
            '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>')
    _, _, root, _ = rewrite(two_links(link_body=body.replace("><", ">\n<")))
    assert [e.tag for e in root.find("link")] == ["collision", "self_filter", "visual", "inertial"]


def test_an_extra_that_would_read_as_a_urdf_element_is_refused():
    # a <visual> nested inside a <visual> is a link extra; at link level it would become a second visual
    body = '<visual><geometry><sphere radius="1"/></geometry><visual/></visual>'
    robot = parse_urdf_string(two_links(link_body=body))
    assert [e.tag for e in robot.links[0].extras] == ["visual"]
    with pytest.raises(KinetreeError, match=r"extra <visual> of link 'a' \(line \d+\) cannot be written"):
        urdf_to_string(robot)


def test_a_malformed_extra_is_refused():
    robot = UrdfRobot("r", (UrdfLink("a"),), (), extras=(Extra("gazebo", "<gazebo>"),))
    with pytest.raises(KinetreeError, match="extra <gazebo> of robot 'r' is not well-formed"):
        urdf_to_string(robot)


def test_an_extra_built_in_code_reads_back_as_lxml_serialises_it():
    robot = UrdfRobot("r", (UrdfLink("a"),), (), extras=(Extra("gazebo", "<gazebo  a='1'></gazebo>"),))
    again = parse_urdf_string(urdf_to_string(robot))
    assert again.extras == (Extra("gazebo", '<gazebo a="1"/>'),)


def test_visual_data_built_in_code_round_trips():
    visual = Visual("v", Origin((1.0, 2.0, 3.0)), Box((1.0, 1.0, 1.0)), Material("m", (1.0, 0.0, 0.0, 1.0)))
    robot = UrdfRobot("r", (UrdfLink("a", visuals=(visual,)),), ())
    assert parse_urdf_string(urdf_to_string(robot)).links[0].visuals == (visual,)
