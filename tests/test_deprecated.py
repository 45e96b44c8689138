"""Every deprecated way still works, warns with a ``DeprecationWarning`` naming its one replacement, and gives
what that replacement gives."""

from __future__ import annotations

import contextlib
import dataclasses
from pathlib import Path

import numpy as np
import pytest

import kinetree
from kinetree import engine, spaces
from kinetree.io import DHRow
from kinetree.model import Robot, default_end_link
from kinetree.planar import PlanarChain
from kinetree.robots import bundled_path

DATA = Path(__file__).parent / "data"


@contextlib.contextmanager
def _warns(match: str):
    """A DeprecationWarning matching ``match``, blamed on the line in this file that used the deprecated way
    (so Python's default filters show it to a user's script)."""
    with pytest.warns(DeprecationWarning, match=match) as record:
        yield
    ours = [w for w in record if issubclass(w.category, DeprecationWarning)]
    assert ours and all(w.filename == __file__ for w in ours), [(w.filename, w.lineno) for w in ours]


def _same(a: Robot, b: Robot) -> None:
    q = np.linspace(-0.5, 0.5, a.nq)
    assert a.link_names == b.link_names and np.array_equal(a.fk(q), b.fk(q))


def test_robot_constructors_that_are_not_the_one_way_warn_and_name_it():
    scara = kinetree.load("scara")
    with _warns(r"Robot\.from_urdf\(path\) is deprecated .* use kinetree\.load\(path\)"):
        _same(Robot.from_urdf(bundled_path("scara")), scara)
    with _warns(r"Robot\.from_dh\(path\) is deprecated .* use kinetree\.load\(path\)"):
        _same(Robot.from_dh(DATA / "puma560_dh.toml"), kinetree.load(DATA / "puma560_dh.toml"))
    with _warns(r"Robot\.from_joints is deprecated .* kinetree\.io\.RobotBuilder"):
        _same(Robot.from_joints(scara.name, scara.link_names, scara.joints), scara)
    with _warns(r"Robot\(name, link_names, joints\) is deprecated .* Robot\.from_urdf"):
        _same(Robot(scara.name, scara.link_names, scara.joints), scara)
    chain = PlanarChain.from_structure("RPR", [1.0, 0.5, 0.3], gripper=0.1)
    with _warns(r"PlanarChain\.robot\(\) is deprecated .* Robot\.from_planar\(chain\)"):
        _same(chain.robot(), Robot.from_planar(chain))
    _same(Robot.from_planar(chain), Robot.from_planar("RPR", [1.0, 0.5, 0.3], gripper=0.1))
    with _warns(r"Robot\(name, link_names, joints\) is deprecated"):  # a new value by dataclasses.replace too
        renamed = dataclasses.replace(scara, name="renamed")
    assert renamed.name == "renamed"


def test_a_star_import_of_kinetree_fk_still_binds_the_old_names_with_their_warnings():
    namespace: dict = {}
    with pytest.warns(DeprecationWarning, match=r"kinetree\.fk\.\w+(\(.*\))? is deprecated") as record:
        exec("from kinetree.fk import *", namespace)
    assert {str(w.message).split(" is ")[0] for w in record} >= {"kinetree.fk.jacobian", "kinetree.fk.compile"}
    assert namespace["jacobian"] is engine.jacobian and namespace["compile"] is kinetree.compile


def test_the_one_ways_do_not_warn(recwarn):
    kinetree.load("scara")
    Robot.from_urdf(bundled_path("scara").read_text())
    Robot.from_expression("Rz(q1) Tx(1)")
    Robot.from_dh([DHRow("R", a=1.0, alpha=0.0, d=0.0, theta=0.0)], convention="standard")
    Robot.from_planar("RR", [1.0, 0.5])
    Robot.from_planar(PlanarChain.from_structure("RR", [1.0, 0.5]))
    assert not [w for w in recwarn if issubclass(w.category, DeprecationWarning)]


def test_from_planar_takes_a_chain_alone():
    chain = PlanarChain.from_structure("RR", [1.0, 0.5])
    with pytest.raises(kinetree.ConfigurationError, match="the chain alone"):
        Robot.from_planar(chain, [1.0])
    with pytest.raises(kinetree.ConfigurationError, match="structure and its lengths"):
        Robot.from_planar("RR")


@pytest.mark.parametrize("name", ["Engine", "FKMethod", "JacobianFrame", "JacobianMetrics", "jacobian",
                                  "jacobian_derivative", "jacobian_metrics", "singular", "spatial_jacobian",
                                  "velocity_columns"])
def test_kinetree_fk_names_warn_and_are_the_engine_s(name):
    import kinetree.fk

    with _warns(rf"kinetree\.fk\.{name} is deprecated .* use kinetree\.engine\.{name}"):
        assert getattr(kinetree.fk, name) is getattr(engine, name)


def test_compile_has_one_home():
    import kinetree.fk

    for where in (kinetree.fk, engine):
        with _warns(r"\.compile is deprecated .* use kinetree\.compile"):
            assert where.compile is kinetree.compile
    robot = kinetree.load("planar_3r")
    q = np.array([0.3, -0.5, 0.8])
    with _warns(r"kinetree\.fk\.forward_kinematics\(robot, q, …\) .* robot\.fk\(q, …\)"):
        assert np.array_equal(kinetree.fk.forward_kinematics(robot, q, "gripper"), robot.fk(q, "gripper"))
    with _warns(r"robot\.relative_pose\(q, frame, of\)"):
        assert np.array_equal(kinetree.fk.relative_pose(robot, q, "link1", "gripper"),
                              robot.relative_pose(q, "link1", "gripper"))
    with pytest.raises(AttributeError):
        kinetree.fk.nothing  # noqa: B018 - the access is the test


def test_aliases_warn_and_name_the_one_home():
    with _warns(r"kinetree\.spaces\.default_link .* kinetree\.model\.default_end_link"):
        assert spaces.default_link is default_end_link


def test_errors_name_the_one_home_of_a_choice():
    robot = kinetree.load("planar_3r")
    with pytest.raises(kinetree.ConfigurationError, match=r"kinetree\.engine\.JacobianFrame"):
        robot.jacobian(np.zeros(3), "gripper", frame="body")
    with pytest.raises(kinetree.ConfigurationError, match=r"kinetree\.engine\.FKMethod"):
        robot.fk(np.zeros(3), method="quick")
