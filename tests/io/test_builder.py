"""The builder: the same robot as the URDF file, the reader's diagnostics at the script's lines."""

from __future__ import annotations

import inspect
import math

import numpy as np
import pytest

import kinetree
from kinetree import URDFError
from kinetree.io import RobotBuilder, box, cylinder, sphere
from kinetree.spatial import Rz, Tx


def _exercise() -> RobotBuilder:
    b = RobotBuilder("urdf_exercise")
    b.material("grey", rgba=(0.55, 0.55, 0.6, 1)).material("red", rgba=(0.85, 0.2, 0.15, 1))
    b.material("green", rgba=(0.2, 0.7, 0.3, 1))
    b.link("base", box(0.4, 2.0, 0.1, xyz=(0, 0, 0.05), material="grey"), mass=5.0)
    b.link("carriage", box(0.2, 0.2, 0.05, xyz=(0, 0, 0.025), material="grey"), mass=1.0)
    b.link("column", cylinder(0.05, 1.0, xyz=(0, 0, 0.5), material="red"), mass=2.0)
    b.link("ball", sphere(0.08, material="green"), mass=0.5)
    b.link("arm", cylinder(0.04, 0.6, xyz=(0, 0, 0.3), material="red"), mass=1.0)
    b.link("tool")
    b.joint("slide_y", "prismatic", "base", "carriage", xyz=(0, 0, 0.1), axis=(0, 1, 0), limits=(-1, 1),
            effort=100, velocity=0.5)
    b.joint("turn_z", "revolute", "carriage", "column", xyz=(0, 0, 0.05), axis=(0, 0, 1),
            limits=(-3.14, 3.14), effort=10, velocity=2)
    b.joint("j0", "fixed", "column", "ball", xyz=(0, 0, 1))
    b.joint("tilt_x", "revolute", "ball", "arm", axis=(1, 0, 0), limits=(-3.14, 3.14), effort=10, velocity=2)
    b.joint("tool_joint", "fixed", "arm", "tool", xyz=(0, 0, 0.6))
    return b


def test_builder_matches_the_bundled_urdf():
    built = _exercise().build()
    shipped = kinetree.load("urdf_exercise")
    assert built.link_names == shipped.link_names
    assert built.joints == shipped.joints
    q = shipped.random_configuration(np.random.default_rng(0), (50,))
    np.testing.assert_array_equal(built.fk(q), shipped.fk(q))
    links = {link.name: link for link in built.source.links}
    ref = {link.name: link for link in shipped.source.links}
    for name in ("base", "column", "ball", "arm"):
        assert links[name].visuals[0].geometry == ref[name].visuals[0].geometry
        assert links[name].visuals[0].material.color == ref[name].visuals[0].material.color
        assert links[name].collisions[0].geometry == ref[name].collisions[0].geometry
    for name in ("base", "carriage", "column", "ball", "arm"):  # the file's inertias: uniform solids, 5 digits
        built_inertial, shipped_inertial = links[name].inertial, ref[name].inertial
        assert built_inertial.mass == shipped_inertial.mass
        assert built_inertial.origin.xyz == shipped_inertial.origin.xyz
        for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
            assert getattr(shipped_inertial.inertia, key) == pytest.approx(getattr(built_inertial.inertia, key),
                                                                            rel=1e-4), (name, key)


def test_inertia_of_solid_primitives():
    b = RobotBuilder("r").link("c", cylinder(0.1, 2.0, xyz=(0, 0, 1)), mass=3.0).link("s", sphere(0.5), mass=2.0)
    b.link("b", box(1, 2, 3), mass=12.0)
    b.joint("j", "fixed", "c", "s").joint("k", "fixed", "c", "b")
    links = {link.name: link for link in b.description().links}
    c = links["c"].inertial
    assert c.origin.xyz == (0.0, 0.0, 1.0) and c.mass == 3.0
    assert c.inertia.ixx == pytest.approx(3 * (3 * 0.01 + 4) / 12) and c.inertia.izz == pytest.approx(0.015)
    assert links["s"].inertial.inertia.iyy == pytest.approx(0.2)
    i = links["b"].inertial.inertia
    assert (i.ixx, i.iyy, i.izz) == pytest.approx((13.0, 10.0, 5.0))


def test_origin_as_transform():
    T = (Tx(0.3) @ Rz(math.pi / 3)).as_matrix()
    robot = (RobotBuilder("r").link("a").link("b").joint("j", "fixed", "a", "b", origin=T).build())
    np.testing.assert_allclose(robot.fk(np.zeros(0), "b"), T, atol=1e-15)


def _line_of(marker: str) -> int:
    source, start = inspect.getsourcelines(test_diagnostics_point_at_the_script_line)
    return start + next(i for i, text in enumerate(source) if marker in text)


def test_diagnostics_point_at_the_script_line():
    b = RobotBuilder("bad")
    b.link("a").link("b").link("c")
    b.joint("hinge", "hinge", "a", "b")  # marker: type
    b.joint("r", "revolute", "b", "c", axis=(0, 0, 0))  # marker: no limit, zero axis
    b.joint("x", "fixed", "a", "nowhere")  # marker: missing link
    b.joint("n", "fixed", "c", "a", xyz=(0, math.nan, 0))  # marker: nan
    with pytest.raises(URDFError) as info:
        b.build()
    errors = {(d.line, d.message.split(":")[0]) for d in info.value.diagnostics if d.severity == "error"}
    by_line: dict[int, list[str]] = {}
    for d in info.value.diagnostics:
        assert d.file == __file__
        by_line.setdefault(d.line, []).append(d.message)
    assert any("hinge" in m and "revolute" in m for m in by_line[_line_of("marker: type")])
    msgs = " ".join(by_line[_line_of("marker: no limit")])
    assert "no <limit>" in msgs and "non-zero" in msgs
    assert any("'nowhere', which does not exist" in m for m in by_line[_line_of("marker: missing link")])
    assert any("finite" in m for m in by_line[_line_of("marker: nan")])
    assert errors


def test_lenient_build_repairs_like_the_reader():
    b = RobotBuilder("r").link("a").link("b").joint("j", "revolute", "a", "b", axis=(0, 0, 1))
    with pytest.raises(URDFError, match="no <limit>"):
        b.build()
    robot = b.build(strict=False)
    assert robot.joint("j").limits.lower == 0.0 == robot.joint("j").limits.upper
    assert any("no <limit>" in d.message for d in robot.source.diagnostics)


def test_all_optional_joint_elements():
    b = RobotBuilder("r").link("a").link("b").link("c")
    b.joint("j", "revolute", "a", "b", limits=(-1, 1), effort=3, velocity=4, damping=0.1, friction=0.2,
            safety={"soft_lower_limit": -0.9, "soft_upper_limit": 0.9, "k_position": 10, "k_velocity": 5},
            calibration={"rising": 0.5})
    b.joint("k", "revolute", "b", "c", limits=(-1, 1), mimic=("j", -2.0, 0.25))
    b.extra('<transmission name="t"><type>x</type></transmission>')
    data = b.description()
    j = data.joints[0]
    assert (j.limit.effort, j.limit.velocity, j.dynamics.damping, j.dynamics.friction) == (3, 4, 0.1, 0.2)
    assert j.safety_controller.k_velocity == 5 and j.calibration.rising == 0.5
    assert data.joints[1].mimic.joint == "j" and data.joints[1].mimic.multiplier == -2.0
    assert [e.tag for e in data.extras] == ["transmission"]
    robot = b.build()
    T = robot.fk([0.4])
    np.testing.assert_allclose(T[robot.link_index("c")][:3, :3],
                               Rz(0).as_matrix()[:3, :3] @ __import__("kinetree").spatial.rot_x(0.4 - 0.8 + 0.25),
                               atol=1e-15)
