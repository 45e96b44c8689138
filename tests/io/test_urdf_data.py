"""The typed data: every URDF element, the spec defaults, material resolution, extras kept verbatim."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from kinetree.io.urdf import (
    Box,
    Calibration,
    Capsule,
    Collision,
    Cylinder,
    Dynamics,
    Extra,
    Inertia,
    Inertial,
    Material,
    Mesh,
    Origin,
    SafetyController,
    Sphere,
    UrdfJoint,
    UrdfLimit,
    UrdfLink,
    UrdfMimic,
    UrdfRobot,
    Visual,
    parse_urdf_string,
)
from tests.io._urdf_helpers import END, ROBOT, doc

FULL = """<?xml version="1.0"?>
<robot name="full" version="1.0">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <material name="skin"><texture filename="package://p/skin.png"/></material>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.1" ixy="0.01" ixz="0.02" iyy="0.2" iyz="0.03" izz="0.3"/>
    </inertial>
    <visual name="body">
      <origin xyz="1 2 3" rpy="0.1 0.2 0.3"/>
      <geometry><box size="1 2 3"/></geometry>
      <material name="red"/>
    </visual>
    <visual>
      <geometry><mesh filename="package://p/m.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="blue"><color rgba="0 0 1 0.5"/></material>
    </visual>
    <collision name="hull">
      <geometry><cylinder radius="0.5" length="2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 1"/>
      <geometry><sphere radius="0.25"/></geometry>
    </collision>
    <collision>
      <geometry><capsule radius="0.1" length="0.4"/></geometry>
    </collision>
  </link>
  <link name="arm"/>
  <link name="hand"/>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 1" rpy="0 0 1.5"/>
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <calibration rising="0.5" falling="-0.5" reference_position="0.25"/>
    <dynamics damping="0.7" friction="0.1"/>
    <limit lower="-2" upper="2" effort="30" velocity="1.5"/>
    <safety_controller soft_lower_limit="-1.9" soft_upper_limit="1.9" k_position="15" k_velocity="10"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="arm"/>
    <child link="hand"/>
    <mimic joint="shoulder" multiplier="-2" offset="0.5"/>
  </joint>
</robot>
"""


@pytest.fixture(scope="module")
def full() -> UrdfRobot:
    return parse_urdf_string(FULL, filename="full.urdf")


def test_every_element_is_read(full):
    red = Material("red", (1.0, 0.0, 0.0, 1.0))
    assert full.name == "full" and full.version == "1.0" and full.file == "full.urdf"
    assert full.materials == (red, Material("skin", None, "package://p/skin.png"))
    base = UrdfLink(
        "base",
        Inertial(Origin((0.0, 0.0, 0.5)), 2.5, Inertia(0.1, 0.01, 0.02, 0.2, 0.03, 0.3)),
        (Visual("body", Origin((1.0, 2.0, 3.0), (0.1, 0.2, 0.3)), Box((1.0, 2.0, 3.0)),
                dataclasses.replace(red, reference=True)),  # names the robot-level "red"
         Visual(None, Origin(), Mesh("package://p/m.stl", (0.001, 0.001, 0.001)),
                Material("blue", (0.0, 0.0, 1.0, 0.5)))),
        (Collision("hull", Origin(), Cylinder(0.5, 2.0)),
         Collision(None, Origin((0.0, 0.0, 1.0)), Sphere(0.25)),
         Collision(None, Origin(), Capsule(0.1, 0.4))),
    )
    assert full.links == (base, UrdfLink("arm"), UrdfLink("hand"))
    shoulder = UrdfJoint(
        "shoulder", "revolute", "base", "arm", Origin((0.0, 0.0, 1.0), (0.0, 0.0, 1.5)), (0.0, 0.0, 1.0),
        Calibration(0.5, -0.5, 0.25), Dynamics(0.7, 0.1), UrdfLimit(-2.0, 2.0, 30.0, 1.5), None,
        SafetyController(-1.9, 1.9, 15.0, 10.0))
    wrist = UrdfJoint("wrist", "continuous", "arm", "hand", mimic=UrdfMimic("shoulder", -2.0, 0.5))
    assert full.joints == (shoulder, wrist)
    assert full.extras == () and full.diagnostics == ()


def test_lines_are_the_source_lines(full):
    lines = FULL.splitlines()

    def line_of(fragment: str, start: int = 0) -> int:
        return next(i + 1 for i, text in enumerate(lines) if i >= start and fragment in text)

    base = full.links[0]
    assert base.line == line_of('<link name="base">')
    assert base.inertial.line == line_of("<inertial>")
    assert base.inertial.inertia.line == line_of("<inertia ")
    assert base.visuals[0].line == line_of('<visual name="body">')
    assert base.visuals[0].geometry.line == line_of("<box ")
    assert base.visuals[0].material.line == line_of('<material name="red"/>')
    assert base.collisions[1].origin.line == line_of('<origin xyz="0 0 1"/>')
    shoulder, wrist = full.joints
    assert shoulder.line == line_of('<joint name="shoulder"')
    assert shoulder.limit.line == line_of("<limit ")
    assert shoulder.safety_controller.line == line_of("<safety_controller")
    assert shoulder.calibration.line == line_of("<calibration")
    assert shoulder.dynamics.line == line_of("<dynamics")
    assert wrist.mimic.line == line_of("<mimic ")
    assert full.materials[1].line == line_of('<material name="skin">')


def test_values_are_python_floats_in_tuples(full):
    def walk(value):
        if dataclasses.is_dataclass(value):
            for f in dataclasses.fields(value):
                yield from walk(getattr(value, f.name))
        elif isinstance(value, (tuple, list)):
            assert isinstance(value, tuple), value
            for item in value:
                yield from walk(item)
        else:
            yield value

    leaves = list(walk(full))
    assert any(isinstance(v, float) for v in leaves)
    assert all(type(v) in (float, int, str, bool, type(None)) for v in leaves)
    assert all(type(v) is float for v in walk(full.joints[0].limit) if not isinstance(v, int))


def test_data_is_frozen(full):
    with pytest.raises(dataclasses.FrozenInstanceError):
        full.joints[0].name = "x"  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        full.links[0].inertial.mass = 1.0  # type: ignore[misc]


def test_equality_ignores_lines():
    assert Origin((1.0, 0.0, 0.0), line=3) == Origin((1.0, 0.0, 0.0), line=9)
    assert Origin((1.0, 0.0, 0.0)) != Origin((2.0, 0.0, 0.0))


def test_defaults():
    text = doc(ROBOT, '<link name="a"><visual><geometry><mesh filename="m.stl"/></geometry></visual></link>',
               '<link name="b"/>', '<link name="c"/>',
               '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
               '<limit effort="1" velocity="2"/><dynamics/><calibration/><safety_controller k_velocity="1"/>'
               "</joint>",
               '<joint name="k" type="prismatic"><parent link="b"/><child link="c"/><origin/><axis/>'
               '<limit effort="1" velocity="1"/><mimic joint="j"/></joint>', END)
    robot = parse_urdf_string(text)
    j, k = robot.joints
    assert robot.version == "1.0"
    assert j.origin == Origin((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)) and j.origin.line == 0  # absent
    assert j.axis == (1.0, 0.0, 0.0) and k.axis == (1.0, 0.0, 0.0)
    assert k.origin == Origin() and k.origin.line == 6  # present, empty
    assert j.limit == UrdfLimit(0.0, 0.0, 1.0, 2.0)
    assert j.dynamics == Dynamics(0.0, 0.0)
    assert j.calibration == Calibration(None, None, None)
    assert j.safety_controller == SafetyController(0.0, 0.0, 0.0, 1.0)
    assert k.mimic == UrdfMimic("j", 1.0, 0.0)
    assert (j.mimic, k.calibration, k.dynamics, k.safety_controller) == (None, None, None, None)
    visual = robot.links[0].visuals[0]
    assert visual.name is None and visual.material is None and visual.origin == Origin()
    assert visual.geometry == Mesh("m.stl", (1.0, 1.0, 1.0))
    assert robot.links[1] == UrdfLink("b", None, (), (), ())


def test_axis_is_stored_as_written():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               '<joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 -3 4"/>'
               "</joint>", END)
    assert parse_urdf_string(text).joints[0].axis == (0.0, -3.0, 4.0)


def test_numbers_in_every_decimal_form():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>',
               '<joint name="j" type="fixed"><parent link="a"/><child link="b"/>'
               '<origin xyz="  +1.5e-3\t-.25\n 7. "/></joint>', END)
    assert parse_urdf_string(text).joints[0].origin.xyz == (0.0015, -0.25, 7.0)


@pytest.mark.parametrize("quat", [(0.0, 0.0, 0.0, 1.0), (0.1, -0.7, 0.3, 0.5), (0.5, 0.5, 0.5, -0.5),
                                  (0.0, 0.70710678, 0.0, 0.70710678), (2.0, 0.0, 0.0, 0.0)])
def test_quat_xyzw_becomes_rpy(quat):
    text = doc('<robot name="r" version="1.1">', '<link name="a"/>', '<link name="b"/>',
               '<joint name="j" type="fixed"><parent link="a"/><child link="b"/>'
               f'<origin quat_xyzw="{" ".join(map(str, quat))}"/></joint>', END)
    roll, pitch, yaw = parse_urdf_string(text).joints[0].origin.rpy
    x, y, z, w = np.array(quat) / np.linalg.norm(quat)
    R_quat = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])

    def rot(axis: int, angle: float) -> np.ndarray:
        c, s = math.cos(angle), math.sin(angle)
        i, j = [(1, 2), (2, 0), (0, 1)][axis]
        R = np.eye(3)
        R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
        return R

    R_rpy = rot(2, yaw) @ rot(1, pitch) @ rot(0, roll)
    np.testing.assert_allclose(R_rpy, R_quat, atol=1e-7)


def test_visual_material_resolves_to_the_robot_level_material():
    text = doc(ROBOT, '<material name="grey"><color rgba="0.5 0.5 0.5 1"/><texture filename="t.png"/>'
               "</material>",
               '<link name="a"><visual><geometry><sphere radius="1"/></geometry><material name="grey"/></visual>'
               "</link>", END)
    robot = parse_urdf_string(text)
    material = robot.links[0].visuals[0].material
    assert material == Material("grey", (0.5, 0.5, 0.5, 1.0), "t.png", reference=True)
    assert material.line == 3  # where the visual names it


def test_inline_material_with_a_name_can_be_referenced_later():
    text = doc(ROBOT,
               '<link name="a"><visual><geometry><sphere radius="1"/></geometry>'
               '<material name="m"><color rgba="0 1 0 1"/></material></visual></link>',
               '<link name="b"><visual><geometry><sphere radius="1"/></geometry><material name="m"/></visual>'
               "</link>",
               '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>', END)
    robot = parse_urdf_string(text)
    assert robot.links[1].visuals[0].material.color == (0.0, 1.0, 0.0, 1.0)
    assert robot.materials == ()  # only robot-level definitions


def test_empty_material_name_and_empty_texture_are_legal():
    text = doc(ROBOT, '<link name="a"><visual><geometry><sphere radius="1"/></geometry>'
               '<material name=""><texture/><color rgba="0 0 0 1"/></material></visual></link>', END)
    assert parse_urdf_string(text).links[0].visuals[0].material == Material("", (0.0, 0.0, 0.0, 1.0), None)


TRANSMISSION = """<transmission name="t1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="m1"><mechanicalReduction>50</mechanicalReduction></actuator>
  </transmission>"""
GAZEBO = """<gazebo reference="a">
    <material>Gazebo/Grey</material>
    <!-- a comment is kept -->
    <mu1 value="0.2"/>
  </gazebo>"""


def test_extras_round_trip_verbatim():
    text = doc(ROBOT, '<link name="a">', '  <self_collision_checking><sphere radius="1"/></self_collision_checking>',
               "</link>", '<link name="b"/>',
               '<joint name="j" type="fixed"><parent link="a"/><child link="b"/>'
               '<hardware_interface kind="x"/></joint>',
               "  " + TRANSMISSION, "  " + GAZEBO, '<sensor name="s" type="camera"/>', END)
    robot = parse_urdf_string(text)
    assert robot.extras == (Extra("transmission", TRANSMISSION), Extra("gazebo", GAZEBO),
                            Extra("sensor", '<sensor name="s" type="camera"/>'))
    assert [e.line for e in robot.extras] == [7, 12, 17]
    assert robot.links[0].extras == (
        Extra("self_collision_checking", '<self_collision_checking><sphere radius="1"/></self_collision_checking>',
              3),)
    assert robot.joints[0].extras == (Extra("hardware_interface", '<hardware_interface kind="x"/>'),)
    assert robot.extras[0].xml in text and robot.extras[1].xml in text


def test_unknown_elements_deep_inside_a_link_are_link_extras():
    text = doc(ROBOT, '<link name="a">', '<visual><geometry><sphere radius="1"/><fancy/></geometry>',
               "<shiny/></visual>", '<collision><geometry><box size="1 1 1"/></geometry><material name="x"/>',
               "</collision>", "</link>", END)
    link = parse_urdf_string(text).links[0]
    assert [(e.tag, e.line) for e in link.extras] == [("fancy", 3), ("shiny", 4), ("material", 5)]


def test_namespaced_extras_keep_their_prefix():
    text = doc('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">', '<link name="a"/>',
               '<xacro:property name="p" value="1"/>', END)
    (extra,) = parse_urdf_string(text).extras
    assert extra.tag == "xacro:property" and extra.line == 3 and 'name="p"' in extra.xml


def test_comments_and_processing_instructions_are_skipped():
    text = doc(ROBOT, "<!-- a -->", "<?pi x?>", '<link name="a"><!-- b --></link>', END)
    robot = parse_urdf_string(text)
    assert robot.extras == () and robot.links == (UrdfLink("a"),)


def test_bytes_honour_the_encoding_declaration():
    text = '<?xml version="1.0" encoding="ISO-8859-1"?>\n<robot name="caf\xe9"><link name="a"/></robot>'
    assert parse_urdf_string(text.encode("latin-1")).name == "caf\xe9"
    assert parse_urdf_string(text).name == "caf\xe9"  # a str ignores the declaration


def test_reading_never_touches_mesh_files(tmp_path):
    text = doc(ROBOT, '<link name="a"><visual><geometry><mesh filename="file:///nonexistent/m.stl"/>'
               '</geometry></visual><collision><geometry><mesh filename="http://example.invalid/m.stl"/>'
               "</geometry></collision></link>", END)
    link = parse_urdf_string(text).links[0]
    assert link.visuals[0].geometry.filename == "file:///nonexistent/m.stl"
    assert link.collisions[0].geometry.filename == "http://example.invalid/m.stl"


def test_a_start_tag_over_several_lines_has_the_line_of_its_end():
    text = doc(ROBOT, '<link name="a"/>', '<link name="b"/>', "<joint", '  name="j" type="fixed">',
               '<parent link="a"/><child link="b"/></joint>', END)
    assert parse_urdf_string(text).joints[0].line == 5
