"""One attribute text used many times in a document: each distinct text is parsed once per read, and every
occurrence is still checked where it stands (count, sign) and reported at its own line."""

from __future__ import annotations

import dataclasses
import inspect

import pytest

from kinetree.io import urdf
from kinetree.io.urdf import check_urdf_string, parse_urdf_string
from tests.io._urdf_helpers import END, ROBOT, doc, errors


def test_a_text_valid_in_one_place_is_still_checked_in_the_next():
    text = doc(ROBOT,
               '<link name="a"><inertial><origin xyz="1 -2 3"/><mass value="-1"/>',  # mass: negative
               '<inertia ixx="-1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>',
               '<visual><origin rpy="1 -2 3"/><geometry><box size="1 -2 3"/></geometry></visual>',  # negative
               '<collision><geometry><sphere radius="1 -2 3"/></geometry></collision></link>',  # count
               END)
    found = [(d.line, d.message) for d in errors(text)]
    assert found == [
        (2, 'mass value="-1": expected a finite number >= 0 (negative value)'),
        (4, 'box size="1 -2 3": expected 3 finite numbers >= 0 (negative value)'),
        (5, 'sphere radius="1 -2 3": expected a finite number >= 0, got 3'),
    ]


def test_a_bad_text_is_reported_at_every_occurrence():
    text = doc(ROBOT, '<link name="a"><visual><origin xyz="nan 0 0"/><geometry><sphere radius="1"/></geometry>',
               '</visual><collision><origin xyz="nan 0 0"/><geometry><sphere radius="1"/></geometry></collision>',
               '</link>', END)
    assert [(d.line, d.message) for d in errors(text)] == [(2, 'origin xyz="nan 0 0": expected 3 finite numbers'),
                                                        (3, 'origin xyz="nan 0 0": expected 3 finite numbers')]


def test_repeated_texts_give_equal_values_in_every_place():
    text = doc(ROBOT, '<link name="a"><inertial><origin xyz="0.5 0.5 0.5" rpy="0.5 0.5 0.5"/><mass value="0.5"/>',
               '<inertia ixx="0.5" ixy="0.5" ixz="0.5" iyy="0.5" iyz="0.5" izz="0.5"/></inertial>',
               '<visual><geometry><box size="0.5 0.5 0.5"/></geometry></visual></link>', END)
    link = parse_urdf_string(text).links[0]
    assert link.inertial.origin.xyz == link.inertial.origin.rpy == link.visuals[0].geometry.size == (0.5,) * 3
    assert link.inertial.mass == 0.5
    assert dataclasses.astuple(link.inertial.inertia)[:6] == (0.5,) * 6


@pytest.mark.parametrize("strict", [True, False])
def test_limit_with_some_attributes_missing_reads_them_one_by_one(strict):
    joint = ('<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
             '<limit lower="-1" upper="1" velocity="1"/><safety_controller k_position="2"/></joint>')
    found = check_urdf_string(doc(ROBOT, '<link name="a"/><link name="b"/>', joint, END), strict=strict)
    assert [d.message.split(";")[0] for d in found] == [
        "<limit> of joint 'j' has no 'effort' attribute (required)",
        "<safety_controller> of joint 'j' has no 'k_velocity' attribute (required)",
    ]
    assert {d.severity for d in found} == {"error" if strict else "warning"}


VALUE_TYPES = [getattr(urdf, name) for name in urdf.__all__ if dataclasses.is_dataclass(getattr(urdf, name))]


@pytest.mark.parametrize("cls", VALUE_TYPES, ids=lambda c: c.__name__)
def test_value_types_keep_the_dataclass_constructor(cls):
    """The faster ``__init__`` takes the fields, in order, with their defaults; instances stay frozen."""
    params = list(inspect.signature(cls).parameters.values())
    fields = dataclasses.fields(cls)
    assert [p.name for p in params] == [f.name for f in fields]
    assert [p.default for p in params] == [inspect.Parameter.empty if f.default is dataclasses.MISSING
                                           else f.default for f in fields]
    values = {f.name: object() for f in fields}
    obj = cls(**values)
    assert vars(obj) == values and list(vars(obj)) == list(values)
    assert cls(*values.values()) == obj and dataclasses.replace(obj) == obj
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(obj, fields[0].name, 1)
    with pytest.raises(TypeError):
        cls(*values.values(), 0)
