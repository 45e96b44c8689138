"""Symbolic poses against the numeric FK at random configurations: the bundled robots, the lecture's chains
with their named constants, every joint type, planar chains; symbol names, exact numbers, compactness."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError, ModelError, NameNotFoundError, Robot
from kinetree.planar import PlanarChain
from kinetree.robots import BUNDLED

sympy = pytest.importorskip("sympy")
from kinetree import symbolic  # noqa: E402 - after importorskip("sympy")
from kinetree.model._building import building  # noqa: E402 - after importorskip("sympy")
from kinetree.model._robot import assemble  # noqa: E402 - after importorskip("sympy")
from tests.symbolic._helpers import LECTURE_CHAIN, PLANAR_3R, SCARA, evaluate, every_joint_type, rpr_chain  # noqa: E402 - after importorskip("sympy")

TOL = 1e-10


def _check_fk(robot, links=None, seeds=(0, 1, 2)):
    for link in links or robot.link_names[1:]:
        T = symbolic.fk(robot, link)
        assert T.shape == (4, 4) and list(T[3, :]) == [0, 0, 0, 1]
        for seed in seeds:
            q = robot.random_configuration(np.random.default_rng(seed))
            np.testing.assert_allclose(evaluate(T, robot, q), robot.fk(q, link, method="reference"), rtol=0,
                                       atol=TOL, err_msg=f"{robot.name}: {link}, seed {seed}")


@pytest.mark.parametrize("name", list(BUNDLED))
def test_every_link_of_every_bundled_robot(name):
    _check_fk(kinetree.load(name))


@pytest.mark.parametrize("text, params", [(LECTURE_CHAIN, {"L": 0.5}),
                                          (SCARA, {"l0": 0.4, "l1": 0.35, "l2": 0.3}),
                                          (PLANAR_3R, {"L1": 1.0, "L2": 0.8, "L3": 0.5})])
def test_the_lecture_chains_keep_their_named_constants(text, params):
    robot = Robot.from_expression(text, params)
    T = symbolic.fk(robot, robot.link_names[-1])
    names = {str(s) for s in T.free_symbols}
    assert set(params) <= names and not names - set(params) - {str(s) for s in symbolic.joint_symbols(robot)}
    assert {k: float(v) for k, v in symbolic.parameters(robot).items()} == {
        sympy.Symbol(k, real=True): v for k, v in params.items()}
    _check_fk(robot)


def test_the_expression_and_the_bundled_urdf_give_the_same_pose():
    expression, urdf = Robot.from_expression(LECTURE_CHAIN, {"L": 0.5}), kinetree.load("lecture_chain")
    assert symbolic.parameters(urdf) == {}
    q = urdf.random_configuration(np.random.default_rng(3))
    np.testing.assert_allclose(evaluate(symbolic.fk(expression, "flange"), expression, q),
                               evaluate(symbolic.fk(urdf, "flange"), urdf, q), rtol=0, atol=TOL)


def test_planar_3r_is_the_lecture_formula():
    robot = Robot.from_expression(PLANAR_3R, {"L1": 1.0, "L2": 0.8, "L3": 0.5})
    t1, t2, t3, L1, L2, L3 = sympy.symbols("theta1 theta2 theta3 L1 L2 L3", real=True)
    pose = symbolic.planar_pose(robot, "flange")
    assert sympy.simplify(pose.x - (L1 * sympy.cos(t1) + L2 * sympy.cos(t1 + t2) + L3 * sympy.cos(t1 + t2 + t3))) == 0
    assert sympy.simplify(pose.y - (L1 * sympy.sin(t1) + L2 * sympy.sin(t1 + t2) + L3 * sympy.sin(t1 + t2 + t3))) == 0
    assert pose.phi == t1 + t2 + t3
    T = symbolic.fk(robot, "flange")
    assert T[0, 0] == sympy.cos(t1 + t2 + t3) and T[1, 0] == sympy.sin(t1 + t2 + t3)


def _trig_factors(term):
    return sum(isinstance(f, (sympy.sin, sympy.cos)) for f in sympy.Mul.make_args(term))


def test_the_compact_form_collects_sums_of_angles():
    robot = kinetree.load("planar_3r")
    x = symbolic.planar_pose(robot, "gripper").x
    t1, t2 = sympy.symbols("theta1 theta2", real=True)
    assert sympy.cos(t1 + t2) in x.atoms(sympy.cos)
    assert all(_trig_factors(term) == 1 for term in sympy.Add.make_args(x))  # no cos θ1 cos θ2 products
    assert all(_trig_factors(term) <= 1 for term in sympy.Add.make_args(symbolic.fk(robot, "gripper")[0, 0]))


def test_parallel_axes_apart_are_collected_too():
    robot = Robot.from_expression("Rz(θ1) Rx(π) Rz(θ2) Tx(1)")  # Rz(θ1) Rx(π) Rz(θ2) = Rz(θ1 − θ2) Rx(π)
    t1, t2 = symbolic.joint_symbols(robot)
    assert symbolic.fk(robot, "flange")[0, 0] == sympy.cos(t1 - t2)
    assert symbolic.fk(robot, "flange")[0, 3] == sympy.cos(t1 - t2)
    plain = symbolic.fk(robot, "flange", simplify=False)[0, 0]  # expanded only: the products stay
    assert plain == sympy.cos(t1) * sympy.cos(t2) + sympy.sin(t1) * sympy.sin(t2)
    _check_fk(robot)


def test_the_planar_read_out_of_a_scara_ignores_its_vertical_slide():
    robot = kinetree.load("scara")
    pose = symbolic.planar_pose(robot, "tool")
    for seed in range(3):
        q = robot.random_configuration(np.random.default_rng(seed))
        x, y, phi = (evaluate(sympy.Matrix([v]), robot, q)[0, 0] for v in pose)
        T = robot.fk(q, "tool", method="reference")
        np.testing.assert_allclose((x, y), T[:2, 3], atol=TOL)
        assert abs(np.angle(np.exp(1j * (phi - np.arctan2(T[1, 0], T[0, 0]))))) < TOL  # φ = atan2 mod 2π


def test_symbols_are_named_after_the_joints():
    assert [str(s) for s in symbolic.joint_symbols(kinetree.load("planar_3r"))] == ["theta1", "theta2", "theta3"]
    assert sympy.pretty(symbolic.joint_symbols(kinetree.load("planar_3r"))[0]) == "θ₁"
    assert [str(s) for s in symbolic.joint_symbols(kinetree.load("urdf_exercise"))][0] == "d_slide_y"
    floating, planar, general = every_joint_type()
    names = [[str(s) for s in symbolic.joint_symbols(r)] for r in (floating, planar, general)]
    assert names == [["x_float", "y_float", "z_float", "qx_float", "qy_float", "qz_float", "qw_float", "theta_shoulder"],
                     ["u_plane", "v_plane", "theta_plane", "u_plane_z", "v_plane_z", "theta_plane_z", "theta_r_z"],
                     ["theta_r_gen", "d_p_gen", "theta_r_neg", "d_p_x"]]
    assert all(s.is_real for s in symbolic.joint_symbols(floating))
    follower = symbolic.fk(general, "l6")
    assert "theta_r_neg" in {str(s) for s in follower.free_symbols} and "theta_mim" not in str(follower)
    assert {str(s) for s in symbolic.joint_symbols(Robot.from_expression("Rz(q1) Tx(d2)"))} == {"q1", "d2"}


@pytest.mark.parametrize("robot", every_joint_type(), ids=lambda r: r.name)
def test_every_joint_type_and_mimic_joints(robot):
    _check_fk(robot)  # random_configuration draws unit quaternions, as the symbolic pose assumes


def test_exact_rotations_and_numbers_as_written():
    text = ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
            '<child link="b"/><origin xyz="0 0.333 0" rpy="1.57079632679 0 0"/><axis xyz="0 0 1"/>'
            '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    robot = Robot.from_urdf(text)
    T = symbolic.fk(robot, "b")
    theta = symbolic.joint_symbols(robot)[0]
    assert T[:3, :3] == sympy.Matrix([[sympy.cos(theta), -sympy.sin(theta), 0], [0, 0, -1],
                                      [sympy.sin(theta), sympy.cos(theta), 0]])  # cos(1.57079632679) is 5e-12
    assert T[1, 3] == sympy.Float("0.333") and str(T[1, 3]).startswith("0.333")
    _check_fk(robot)


def test_a_small_tilt_of_a_turned_origin_is_kept():
    # R[2, 2] = cos(4e-6) is 1 within 1e-11: a turn about z by 0.3 alone would drop the 4e-6 rad roll
    text = ('<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
            '<joint name="f" type="fixed"><parent link="a"/><child link="b"/><origin rpy="4e-6 0 0.3"/></joint>'
            '<joint name="j" type="revolute"><parent link="b"/><child link="c"/><origin xyz="1 0 1"/>'
            '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    _check_fk(Robot.from_urdf(text))


def test_a_constant_turn_about_the_joint_axis_joins_its_angle():
    path = next(p for p in __import__("tests.conftest", fromlist=["CORPUS"]).CORPUS
                if p.as_posix().endswith("panda_description/urdf/panda.urdf"))
    robot = kinetree.load(path)
    T = symbolic.fk(robot, "panda_hand")  # joint 7 about z, then the hand turned by −π/4 about z
    theta7 = symbolic.joint_symbols(robot)[6]
    assert theta7 + sympy.pi / 4 in {a.args[0] for a in T.atoms(sympy.sin, sympy.cos)}
    assert not any(isinstance(a, sympy.Pow) for a in T.atoms(sympy.Pow) if a.base == 2)  # no √2/2 products
    q = robot.random_configuration(np.random.default_rng(1))
    np.testing.assert_allclose(evaluate(T, robot, q), robot.fk(q, "panda_hand", method="reference"), atol=TOL)


def test_a_stale_expression_falls_back_to_numbers():
    a, b = Robot.from_expression("Rz(θ1) Tx(L)", {"L": 0.5}), Robot.from_expression("Rz(θ1) Tx(L)", {"L": 0.7})
    with building():  # a value no constructor makes: kinetree's own way, without the deprecation
        swapped = dataclasses.replace(a, source_expression=b.source_expression)  # its joints say L = 0.5
    assert symbolic.parameters(swapped) == {} and not {"L"} & {str(s) for s in symbolic.fk(swapped, "link1").free_symbols}
    _check_fk(swapped)


@pytest.mark.parametrize("text, params", [("Rz(θ1) Tx(theta1)", {"theta1": 0.5}), ("Rz(theta1) Tx(θ1)", {"θ1": 0.5})])
def test_a_constant_named_as_a_joint_symbol_is_a_number(text, params):
    robot = Robot.from_expression(text, params)  # the joint θ1 is the symbol theta1, shown θ₁
    T = symbolic.fk(robot, "flange")
    assert symbolic.parameters(robot) == {} and T[0, 3] == sympy.Float(0.5) * sympy.cos(symbolic.joint_symbols(robot)[0])
    _check_fk(robot)


def test_too_large_to_simplify_warns_and_stays_correct():
    robot = kinetree.load("lecture_chain")
    with pytest.warns(symbolic.SimplificationSkipped, match=r"'flange'.*skipped for size.*budget=5"):
        T = symbolic.fk(robot, "flange", budget=5)
    q = robot.random_configuration(np.random.default_rng(0))
    np.testing.assert_allclose(evaluate(T, robot, q), robot.fk(q, "flange", method="reference"), atol=TOL)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        symbolic.fk(robot, "flange")  # the default budget: no warning
    with pytest.raises(ConfigurationError, match="budget must be a non-negative int"):
        symbolic.fk(robot, "flange", budget=-1)


def test_planar_pose_of_a_spatial_path_fails_before_deriving(monkeypatch):
    from kinetree.symbolic import _fk

    def derive(*args, **kwargs):  # kinetree fk/info --symbolic try planar_pose after fk: not a second derivation
        raise AssertionError("derived before the checks")

    monkeypatch.setattr(_fk, "path_poses", derive)
    with pytest.raises(ModelError, match="joint 'theta2' turns about"):
        symbolic.planar_pose(kinetree.load("lecture_chain"), "flange")


def test_planar_chains_in_se2():
    chain = rpr_chain()
    T = symbolic.fk(chain)
    assert T.shape == (3, 3)
    for seed in range(3):
        q = np.random.default_rng(seed).uniform(-1, 1, 3)
        fk = chain.fk(q)
        np.testing.assert_allclose(evaluate(T, chain, q), fk.T_base_flange, atol=TOL)
        for i in range(chain.n + 1):
            np.testing.assert_allclose(evaluate(symbolic.fk(chain, i), chain, q), fk.Ts_base_frame[i], atol=TOL)
        x, y, phi = (evaluate(sympy.Matrix([v]), chain, q)[0, 0] for v in symbolic.planar_pose(chain))
        np.testing.assert_allclose((x, y), fk.xyphi[:2], atol=TOL)
        assert abs(np.angle(np.exp(1j * (phi - fk.xyphi[2])))) < TOL
    q1, q2, q3 = symbolic.joint_symbols(chain)
    assert symbolic.planar_pose(chain).phi == q1 + q3 + sympy.Float("0.4") + sympy.Float("0.3")


def test_errors_name_the_valid_choices():
    robot = kinetree.load("lecture_chain")
    with pytest.raises(ConfigurationError, match="name the link: lecture_chain has links 'base', 'link1'"):
        symbolic.fk(robot)
    with pytest.raises(NameNotFoundError, match="link 'nope' not found; links are: 'base'"):
        symbolic.fk(robot, "nope")
    with pytest.raises(ModelError, match="joint 'theta2' turns about .*not ±z"):
        symbolic.planar_pose(robot, "flange")
    with pytest.raises(ModelError, match="the origin of joint 'float' turns about another axis than z"):
        symbolic.planar_pose(every_joint_type()[0], "base")
    floating = assemble("f", ["a", "b"], [kinetree.Joint("free", kinetree.JointType.FLOATING, "a", "b")])
    with pytest.raises(ModelError, match="joint 'free' is floating; planar_pose needs a path that turns about z"):
        symbolic.planar_pose(floating, "b")
    with pytest.raises(ConfigurationError, match=r"frames are 0 … 2 \(or None for the flange\), got 5"):
        symbolic.fk(PlanarChain.from_structure("RR", [1, 1]), 5)
