"""Generated ``UrdfRobot`` data (trees of 1-8 links, every optional element sometimes present, names with XML
special characters and unicode, floats including subnormal, huge and negative zero) round-trips exactly.

The data is built in code (every ``line`` is 0), within what the reader accepts without an error.
"""

from __future__ import annotations

import dataclasses

from hypothesis import given, settings
from hypothesis import strategies as st
from lxml import etree

from kinetree.io.urdf import (
    JOINT_TYPES,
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
    urdf_to_string,
)
from tests.io._urdf_helpers import bits

SETTINGS = settings(deadline=None, max_examples=100)
CAN_MIMIC = ("revolute", "continuous", "prismatic")
HAS_AXIS = ("revolute", "continuous", "prismatic", "planar")
NEEDS_LIMIT = ("revolute", "prismatic")
XACRO = "http://www.ros.org/wiki/xacro"


# -- numbers and text -------------------------------------------------------------------------------------

SPECIAL = [0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, -1e300, 1e-300,
           0.1, 1 / 3, 1e16, 123456789.123456789, 1.0, -1.0]
numbers = st.floats(allow_nan=False, allow_infinity=False) | st.sampled_from(SPECIAL)
nonneg = st.floats(min_value=0.0, allow_infinity=False) | st.sampled_from([-0.0, 0.0, 5e-324, 1e308])
unit = st.floats(min_value=0.0, max_value=1.0) | st.sampled_from([-0.0, 5e-324, 1.0])
vec3 = st.tuples(numbers, numbers, numbers)
# what moves links (joint origins, position limits, mimics) must be representable (model/_reach.py): up to 8
# joints of such numbers, mimic chains composed, stay well within 1e150
KINEMATIC_SPECIAL = [0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e15, -1e15, 1e-300, 0.1, 1 / 3,
                     123456789.123456789, 1.0, -1.0]
kinematic = st.floats(-1e15, 1e15) | st.sampled_from(KINEMATIC_SPECIAL)


xml_chars = st.one_of(  # the characters XML 1.0 allows, the special ones often
    st.sampled_from(list("<>&\"' \t\n\r]é漢🤖")),
    st.characters(min_codepoint=0x20, max_codepoint=0xD7FF),
    st.characters(min_codepoint=0xE000, max_codepoint=0xFFFD),
    st.characters(min_codepoint=0x10000, max_codepoint=0x10FFFF),
)
text = st.text(xml_chars, max_size=8)
nonempty = st.text(xml_chars, min_size=1, max_size=8)


def unique(prefix: str, n: int) -> st.SearchStrategy[list[str]]:
    """``n`` distinct names with ``text`` around a counter (never blank)."""
    return st.lists(st.tuples(text, text), min_size=n, max_size=n).map(
        lambda parts: [f"{a}{prefix}{i}{b}" for i, (a, b) in enumerate(parts)])


origins = (st.builds(Origin, vec3, vec3) | st.just(Origin())
           | st.builds(Origin, st.just((-0.0, 0.0, 0.0)), st.just((0.0, -0.0, 0.0))))
joint_origins = (st.builds(Origin, st.tuples(kinematic, kinematic, kinematic), vec3) | st.just(Origin())
                 | st.builds(Origin, st.just((-0.0, 0.0, 0.0)), st.just((0.0, -0.0, 0.0))))
geometries = st.one_of(
    st.builds(Box, st.tuples(nonneg, nonneg, nonneg)),
    st.builds(Cylinder, nonneg, nonneg),
    st.builds(Capsule, nonneg, nonneg),
    st.builds(Sphere, nonneg),
    st.builds(Mesh, nonempty, vec3 | st.just((1.0, 1.0, 1.0)) | st.just((1.0, -0.0, 1.0))),
)
colors = st.none() | st.tuples(unit, unit, unit, unit)
textures = st.none() | nonempty


# -- extras ---------------------------------------------------------------------------------------------------

@st.composite
def extras(draw, tags: list[str]) -> Extra:
    """An unknown element with special-character attributes and text, nested children, a comment."""
    tag = draw(st.sampled_from(tags))
    if tag == "xacro:property":
        elem = etree.Element(f"{{{XACRO}}}property", nsmap={"xacro": XACRO})
    else:
        elem = etree.Element(tag)
    for key in draw(st.lists(st.sampled_from(["name", "reference", "value", "type"]), unique=True, max_size=3)):
        elem.set(key, draw(text))
    shape = draw(st.sampled_from(["empty", "text", "children", "indented"]))
    if shape == "text":
        elem.text = draw(text)
    elif shape in ("children", "indented"):
        gap = "\n      " if shape == "indented" else None
        elem.text = gap
        for _ in range(draw(st.integers(1, 3))):
            kid = etree.SubElement(elem, draw(st.sampled_from(["plugin", "mu1", "joint", "origin", "visual"])))
            kid.text = draw(st.none() | text)
            kid.tail = gap
        if draw(st.booleans()):
            elem.append(etree.Comment(" a comment "))
    # as the reader stores it: lxml's serialisation of the parsed element (``<a></a>`` reads as ``<a/>``)
    parsed = etree.fromstring(etree.tostring(elem))
    return Extra(tag, etree.tostring(parsed, encoding="unicode"))


robot_extras = extras(["gazebo", "transmission", "sensor", "ros2_control", "xacro:property"])
link_extras = extras(["contact", "gazebo", "self_filter", "material", "origin"])
joint_extras = extras(["gazebo", "actuator", "hardware_hint"])


# -- links and joints --------------------------------------------------------------------------------------

@st.composite
def visual_materials(draw, robot_materials: list[Material]) -> Material | None:
    """None, an inline material, an undefined reference, or a reference resolved as the reader does."""
    kind = draw(st.sampled_from(["none", "inline", "undefined", "resolved"]))
    if kind == "inline":
        names = [m.name for m in robot_materials] + [draw(text)]
        color, texture = draw(st.tuples(colors, textures).filter(lambda ct: ct != (None, None)))
        return Material(draw(st.sampled_from(names)), color, texture)
    if kind == "undefined":  # "?" names are never defined, so the reference stays unresolved
        return Material("?" + draw(text))
    if kind == "resolved" and robot_materials:
        m = draw(st.sampled_from(robot_materials))
        return Material(m.name, m.color, m.texture, reference=True)
    return None


@st.composite
def links(draw, name: str, robot_materials: list[Material]) -> UrdfLink:
    inertial = draw(st.none() | st.builds(Inertial, origins, nonneg, st.builds(Inertia, *[numbers] * 6)))
    visuals = draw(st.lists(st.builds(Visual, st.none() | text, origins, geometries,
                                      visual_materials(robot_materials)), max_size=2))
    collisions = draw(st.lists(st.builds(Collision, st.none() | text, origins, geometries), max_size=2))
    return UrdfLink(name, inertial, tuple(visuals), tuple(collisions), tuple(draw(st.lists(link_extras, max_size=2))))


@st.composite
def joints(draw, name: str, parent: str, child: str, earlier: list[UrdfJoint]) -> UrdfJoint:
    kind = draw(st.sampled_from(JOINT_TYPES))
    if kind in HAS_AXIS:
        axis = draw(vec3.filter(lambda v: any(x != 0.0 for x in v)))
    else:
        axis = draw(vec3 | st.just((1.0, 0.0, 0.0)))
    if kind in NEEDS_LIMIT:
        lower, upper = sorted(draw(st.tuples(kinematic, kinematic)))
        limit = UrdfLimit(lower, upper, draw(numbers), draw(numbers))
    else:
        limit = draw(st.none() | st.builds(UrdfLimit, numbers, numbers, numbers, numbers))
    leaders = [j.name for j in earlier if j.type in CAN_MIMIC]  # earlier joints only: no mimic loops
    mimic = (draw(st.none() | st.builds(UrdfMimic, st.sampled_from(leaders), kinematic, kinematic))
             if leaders else None)
    maybe = st.none() | numbers
    return UrdfJoint(
        name, kind, parent, child, draw(joint_origins), axis,
        draw(st.none() | st.builds(Calibration, maybe, maybe, maybe)),
        draw(st.none() | st.builds(Dynamics, numbers, numbers)),
        limit, mimic,
        draw(st.none() | st.builds(SafetyController, numbers, numbers, numbers, numbers)),
        tuple(draw(st.lists(joint_extras, max_size=2))))


@st.composite
def robots(draw) -> UrdfRobot:
    n = draw(st.integers(1, 8))
    link_names = draw(unique("#", n))
    joint_names = draw(unique("~", n - 1))
    material_names = draw(unique("m", draw(st.integers(0, 3))))
    materials = [Material(m, draw(colors), draw(textures)) for m in material_names]
    made = [draw(links(name, materials)) for name in link_names]
    made_joints: list[UrdfJoint] = []
    for i in range(1, n):
        parent = link_names[draw(st.integers(0, i - 1))]
        made_joints.append(draw(joints(joint_names[i - 1], parent, link_names[i], made_joints)))
    return UrdfRobot(
        draw(nonempty) + "!", tuple(draw(st.permutations(made))), tuple(draw(st.permutations(made_joints))),
        tuple(materials), tuple(draw(st.lists(robot_extras, max_size=3))), draw(st.sampled_from(["1.0", "1.1"])))


@SETTINGS
@given(robots())
def test_generated_robots_round_trip_exactly(robot):
    text = urdf_to_string(robot)
    again = parse_urdf_string(text)
    assert bits(dataclasses.replace(again, diagnostics=())) == bits(robot)
    assert dataclasses.replace(again, diagnostics=()) == robot
    assert urdf_to_string(again) == text

