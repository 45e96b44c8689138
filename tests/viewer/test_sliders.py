"""Sliders: one per joint coordinate within its limits (continuous ±π, prismatic in metres), none for
mimic and fixed joints; the configuration they give, and the values kept across a reload."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import kinetree
from kinetree.io import parse_urdf_string
from kinetree.io._robot_from_urdf import robot_from_urdf
from kinetree.viewer._sliders import (
    SliderSpec,
    carry_over_values,
    configuration_from_sliders,
    slider_specs,
    sliders_from_configuration,
)
from tests.viewer._robots import ALL_JOINTS

ROBOT = robot_from_urdf(parse_urdf_string(ALL_JOINTS))


def test_one_slider_per_coordinate_within_limits():
    specs = {s.label: s for s in slider_specs(ROBOT)}
    assert list(specs) == ["rev", "cont", "pris", "plane.u", "plane.v", "plane.theta",
                           "free.x", "free.y", "free.z", "free.roll", "free.pitch", "free.yaw"]
    assert (specs["rev"].min, specs["rev"].max, specs["rev"].unit) == (-0.5, 2.0, "rad")
    assert (specs["cont"].min, specs["cont"].max) == (-math.pi, math.pi)
    assert (specs["pris"].min, specs["pris"].max, specs["pris"].unit) == (0.1, 0.3, "m")
    assert specs["pris"].initial == 0.1  # neutral: zero moved into the limits
    assert specs["free.pitch"].max == math.pi / 2
    assert all(0 < s.step <= (s.max - s.min) / 100 for s in specs.values())


def test_mimic_joint_follows_its_leader():
    specs = slider_specs(ROBOT)
    q = configuration_from_sliders(ROBOT, specs, {"rev": 0.7})
    Ts = ROBOT.fk(q)
    T_c_d = np.linalg.inv(Ts[ROBOT.link_index("c")]) @ Ts[ROBOT.link_index("d")]
    assert np.isclose(math.atan2(T_c_d[2, 1], T_c_d[1, 1]), 2 * 0.7 + 0.1)  # about x (the default axis)


def test_pinned_joint_is_a_fixed_slider():
    robot = robot_from_urdf(parse_urdf_string(ALL_JOINTS.replace('lower="-0.5" upper="2"', 'lower="0" upper="0"')))
    spec = slider_specs(robot)[0]
    assert spec.fixed and spec.clip(5.0) == 0.0


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=12, max_size=12))
def test_sliders_round_trip_through_q(fractions):
    specs = slider_specs(ROBOT)
    values = {s.label: s.min + (f + 1) / 2 * (s.max - s.min) for s, f in zip(specs, fractions)}
    q = configuration_from_sliders(ROBOT, specs, values)
    back = sliders_from_configuration(ROBOT, specs, q)
    again = configuration_from_sliders(ROBOT, specs, back)
    assert np.allclose(ROBOT.fk(q), ROBOT.fk(again), atol=1e-9)
    for s in specs:
        if not s.label.startswith("free."):
            assert np.isclose(back[s.label], values[s.label])


def test_reload_keeps_values_of_joints_that_still_exist():
    old = {"rev": 1.5, "cont": 0.3, "gone": 0.9}
    edited = robot_from_urdf(parse_urdf_string(ALL_JOINTS.replace('upper="2"', 'upper="1"')
                                               .replace('name="cont"', 'name="renamed"')))
    values = carry_over_values(old, slider_specs(edited))
    assert values["rev"] == 1.0          # kept, clipped into the new limits
    assert values["renamed"] == 0.0      # new joint: its initial value
    assert "gone" not in values and "cont" not in values


def test_bundled_robot_sliders():
    robot = kinetree.load("urdf_exercise")
    assert [(s.label, s.min, s.max) for s in slider_specs(robot)] == [
        ("slide_y", -1.0, 1.0), ("turn_z", -3.14, 3.14), ("tilt_x", -3.14, 3.14)]
    assert isinstance(slider_specs(robot)[0], SliderSpec)
