"""Strict mode: every numeric attribute rejects non-numbers, nan/inf, wrong counts and (for sizes) negatives."""

from __future__ import annotations

import pytest

from kinetree.io.urdf import check_urdf_string
from tests.io._urdf_helpers import END, ROBOT, ROBOT11, doc, one_error, revolute

JOINT_HEAD = '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
LIMIT = '<limit effort="1" velocity="1" lower="-1" upper="1"/>'

#: (element written on line 5, its tag, attribute, count); the rest of the document is valid.
NUMERIC = [
    (JOINT_HEAD + "\n" + '<origin xyz="{}" rpy="0 0 0"/>' + LIMIT, "origin", "xyz", 3),
    (JOINT_HEAD + "\n" + '<origin rpy="{}"/>' + LIMIT, "origin", "rpy", 3),
    (JOINT_HEAD + "\n" + '<origin quat_xyzw="{}"/>' + LIMIT, "origin", "quat_xyzw", 4),
    (JOINT_HEAD + "\n" + '<axis xyz="{}"/>' + LIMIT, "axis", "xyz", 3),
    (JOINT_HEAD + "\n" + '<limit effort="1" velocity="1" lower="{}" upper="1"/>', "limit", "lower", 1),
    (JOINT_HEAD + "\n" + '<limit effort="1" velocity="1" lower="-1" upper="{}"/>', "limit", "upper", 1),
    (JOINT_HEAD + "\n" + '<limit effort="{}" velocity="1"/>', "limit", "effort", 1),
    (JOINT_HEAD + "\n" + '<limit effort="1" velocity="{}"/>', "limit", "velocity", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<dynamics damping="{}"/>', "dynamics", "damping", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<dynamics friction="{}"/>', "dynamics", "friction", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<calibration rising="{}"/>', "calibration", "rising", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<calibration falling="{}"/>', "calibration", "falling", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<calibration reference_position="{}"/>', "calibration",
     "reference_position", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<safety_controller k_velocity="{}"/>', "safety_controller", "k_velocity", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<safety_controller k_velocity="1" k_position="{}"/>', "safety_controller",
     "k_position", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<safety_controller k_velocity="1" soft_lower_limit="{}"/>',
     "safety_controller", "soft_lower_limit", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<safety_controller k_velocity="1" soft_upper_limit="{}"/>',
     "safety_controller", "soft_upper_limit", 1),
    (JOINT_HEAD + LIMIT + '<mimic joint="k"' + "\n" + 'multiplier="{}"/>', "mimic", "multiplier", 1),
    (JOINT_HEAD + LIMIT + "\n" + '<mimic joint="k" offset="{}"/>', "mimic", "offset", 1),
]
_INERTIA = 'ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"'
#: (line 2 .. the link, with the bad element on line 3), tag, attribute, count.
NUMERIC_LINK = [
    ('<link name="x"><inertial><mass value="1"/>\n<inertia ' + _INERTIA.replace('ixy="0"', 'ixy="{}"')
     + "/></inertial></link>", "inertia", "ixy", 1),
    ('<link name="x"><inertial><inertia ' + _INERTIA + '/>\n<mass value="{}"/></inertial></link>',
     "mass", "value", 1),
    ('<link name="x"><inertial><mass value="1"/><inertia ' + _INERTIA + '/>\n<origin xyz="{}"/>'
     "</inertial></link>", "origin", "xyz", 3),
    ('<link name="x"><visual><geometry>\n<box size="{}"/></geometry></visual></link>', "box", "size", 3),
    ('<link name="x"><visual><geometry>\n<cylinder radius="{}" length="1"/></geometry></visual></link>',
     "cylinder", "radius", 1),
    ('<link name="x"><collision><geometry>\n<cylinder radius="1" length="{}"/></geometry></collision></link>',
     "cylinder", "length", 1),
    ('<link name="x"><visual><geometry>\n<sphere radius="{}"/></geometry></visual></link>', "sphere",
     "radius", 1),
    ('<link name="x"><visual><geometry>\n<capsule radius="{}" length="1"/></geometry></visual></link>',
     "capsule", "radius", 1),
    ('<link name="x"><visual><geometry>\n<mesh filename="m.stl" scale="{}"/></geometry></visual></link>',
     "mesh", "scale", 3),
    ('<link name="x"><visual><geometry><sphere radius="1"/></geometry><material name="m">\n'
     '<color rgba="{}"/></material></visual></link>', "color", "rgba", 4),
]


def _joint_doc(element: str, value: str) -> str:
    """Joint "j" (a -> b) holding ``element`` on line 5, and joint "k" (b -> c) that "j" may mimic."""
    return doc(ROBOT11, '<link name="a"/>', '<link name="b"/>', element.format(value), "</joint>",
               '<link name="c"/>', revolute("k", "b", "c"), END)


def _link_doc(element: str, value: str) -> str:
    return doc(ROBOT, element.format(value), END)


def _bad(count: int, bad_word: str) -> str:
    """A value with the right count whose middle (or only) entry is ``bad_word``."""
    values = ["1"] * count
    values[count // 2] = bad_word
    return " ".join(values)


@pytest.mark.parametrize("bad_word", ["zero", "nan", "inf", "-inf", "NaN", "1e999", "1_0", "0x10", "1,5"])
@pytest.mark.parametrize("element, tag, attr, count", NUMERIC, ids=[f"{t}.{a}" for _, t, a, _ in NUMERIC])
def test_bad_number_in_a_joint(element, tag, attr, count, bad_word):
    value = _bad(count, bad_word)
    d = one_error(_joint_doc(element, value))
    expected = "a finite number" if count == 1 else f"{count} finite numbers"
    assert d.line == 5
    assert f'{tag} {attr}="{value}": expected {expected}' in d.message


@pytest.mark.parametrize("bad_word", ["zero", "nan", "inf"])
@pytest.mark.parametrize("element, tag, attr, count", NUMERIC_LINK,
                         ids=[f"{t}.{a}" for _, t, a, _ in NUMERIC_LINK])
def test_bad_number_in_a_link(element, tag, attr, count, bad_word):
    value = _bad(count, bad_word)
    d = one_error(_link_doc(element, value))
    assert d.line == 3
    assert f'{tag} {attr}="{value}"' in d.message and "finite number" in d.message


def test_origin_message_matches_the_documented_form():
    d = one_error(_joint_doc(NUMERIC[0][0], "1 0 zero"))
    assert d.message == 'origin xyz="1 0 zero": expected 3 finite numbers'


@pytest.mark.parametrize("value, got", [("1 0", 2), ("1 0 0 0", 4), ("", 0)])
def test_wrong_count_of_numbers(value, got):
    d = one_error(_joint_doc(NUMERIC[0][0], value))
    assert d.line == 5 and f"expected 3 finite numbers, got {got}" in d.message


@pytest.mark.parametrize("element, tag, attr, count", [
    (e, t, a, c) for e, t, a, c in NUMERIC_LINK if (t, a) in {("mass", "value"), ("box", "size"),
                                                                ("cylinder", "radius"), ("cylinder", "length"),
                                                                ("sphere", "radius"), ("capsule", "radius")}])
def test_negative_size_or_mass(element, tag, attr, count):
    value = _bad(count, "-0.5")
    d = one_error(_link_doc(element, value))
    assert d.line == 3 and f'{tag} {attr}="{value}"' in d.message and "negative" in d.message


def test_negative_mesh_scale_is_legal():
    text = _link_doc(NUMERIC_LINK[8][0], "-1 1 1")
    assert list(check_urdf_string(text)) == []


@pytest.mark.parametrize("rgba", ["1 0 0 2", "-0.1 0 0 1"])
def test_color_out_of_range(rgba):
    d = one_error(_link_doc(NUMERIC_LINK[-1][0], rgba))
    assert d.line == 3 and "[0, 1]" in d.message and rgba in d.message

