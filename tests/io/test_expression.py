"""Lecture-style transform expressions: the lecture's chains equal the bundled URDFs, errors point at the
column, and robot → expression → robot keeps every pose."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinetree
import kinetree.robots
from kinetree._errors import KinetreeError, ModelError
from kinetree.io import RobotBuilder
from kinetree.io._expression import (
    ExpressionError,
    expression_of,
    format_expression,
    parse_expression,
    robot_from_expression,
)
from kinetree.io._factors import Factor, robot_from_factors
from kinetree.joints import JointType
from kinetree.model._robot import assemble
from kinetree.spatial import rot_z

LECTURE_CHAIN = "Rz(θ1) Tz(−L) Rx(θ2) Ty(L) Ty(θ3) Tz(L + θ4) Ty(L) Ry(θ5) Rz(−θ6) Tz(L) Rz(π/2) Rx(π)"
LECTURE_CHAIN_ASCII = ("Rz(theta1) * Tz(-L) * Rx(theta2) * Ty(L) * Ty(theta3) * Tz(L + theta4) * Ty(L) * "
                       "Ry(theta5) * Rz(-theta6) * Tz(L) * Rz(pi/2) * Rx(pi)")
SCARA = "Tz(l0) Rz(θ1) Ty(l1) Rz(θ2) Ty(l2) Rz(θ3) Tz(−θ4)"
SCARA_ASCII = "Tz(l0)*Rz(theta1)*Ty(l1)*Rz(theta2)*Ty(l2)*Rz(theta3)*Tz(-theta4)"
SCARA_PARAMS = {"l0": 0.4, "l1": 0.35, "l2": 0.3}


def _same_poses(a: kinetree.Robot, link_a: str, b: kinetree.Robot, link_b: str, atol: float, n: int = 200) -> None:
    assert a.joint_names == b.joint_names
    q = a.random_configuration(np.random.default_rng(7), (n,))
    np.testing.assert_allclose(a.fk(q, link_a), b.fk(q, link_b), rtol=0, atol=atol)


# ----- the lecture's chains -------------------------------------------------------------------------
@pytest.mark.parametrize("text", [LECTURE_CHAIN, LECTURE_CHAIN_ASCII])
def test_lecture_spatial_chain_is_the_bundled_urdf(text):
    robot = robot_from_expression(text, {"L": 0.5})
    shipped = kinetree.load("lecture_chain")
    assert robot.link_names == shipped.link_names  # base, link1 … link6, flange
    assert [(j.type, j.axis) for j in robot.joints] == [(j.type, j.axis) for j in shipped.joints]
    _same_poses(shipped, "flange", robot, "flange", 1e-12)


@pytest.mark.parametrize("text", [SCARA, SCARA_ASCII])
def test_lecture_scara_is_the_bundled_urdf(text):
    robot = robot_from_expression(text, SCARA_PARAMS, link_names=["link1", "link2", "link3", "tool"])
    shipped = kinetree.load("scara")
    assert robot.joint("theta4").type is JointType.PRISMATIC and robot.joint("theta4").axis == (0.0, 0.0, -1.0)
    _same_poses(shipped, "tool", robot, "tool", 1e-12)


def test_planar_3r_is_the_bundled_urdf():
    robot = robot_from_expression("Rz(q1) Tx(1.0) Rz(q2) Tx(0.8) Rz(q3) Tx(0.5)")
    shipped = kinetree.load("planar_3r")
    q = shipped.random_configuration(np.random.default_rng(3), (200,))
    np.testing.assert_allclose(robot.fk(q, "flange"), shipped.fk(q, "gripper"), rtol=0, atol=1e-12)
    assert robot.joint_names == ("q1", "q2", "q3")


# ----- signs, offsets, spellings ---------------------------------------------------------------------
def test_negative_variable_is_a_joint_about_minus_z():
    robot = robot_from_expression("Rz(−θ6)")
    joint = robot.joint("theta6")
    assert joint.type is JointType.REVOLUTE and joint.axis == (0.0, 0.0, -1.0)
    np.testing.assert_allclose(robot.fk([0.3], "link1")[:3, :3], rot_z(-0.3), atol=1e-15)


@pytest.mark.parametrize("text, sign", [("Tz(L+θ4)", 1.0), ("Tz(L − θ4)", -1.0)])
def test_offset_goes_into_the_origin(text, sign):
    robot = robot_from_expression(text, {"L": 0.5})
    joint = robot.joint("theta4")
    assert joint.type is JointType.PRISMATIC and joint.axis == (0.0, 0.0, sign)
    assert joint.T_parent_joint[2, 3] == 0.5
    assert robot.fk([0.0], "link1")[2, 3] == 0.5
    assert robot.fk([0.2], "link1")[2, 3] == pytest.approx(0.5 + sign * 0.2, abs=1e-15)


@pytest.mark.parametrize("text, factor", [
    ("Rz(θ1 + π/2)", Factor("R", "z", math.pi / 2, "theta1", 1.0)),
    ("Rz(-(θ1 - 0.1))", Factor("R", "z", 0.1, "theta1", -1.0)),
    ("Rz(−(theta1 − 0.1))", Factor("R", "z", 0.1, "theta1", -1.0)),
    ("Tz(1e-3)", Factor("T", "z", 1e-3)),
    ("Tz(2.5E+1 / 10)", Factor("T", "z", 2.5)),
    ("Rx(3π/4)", Factor("R", "x", 3 * math.pi / 4)),
    ("Rx(3*pi/4)", Factor("R", "x", 3 * math.pi / 4)),
    ("Ry(−π)", Factor("R", "y", -math.pi)),
    ("Ty(l0 * 2 - (l0 + 1) / 4)", Factor("T", "y", 0.4 * 2 - (0.4 + 1) / 4)),
    ("Tx(+q2 - -1)", Factor("T", "x", 1.0, "q2", 1.0)),
    ("Tx(d3)", Factor("T", "x", 0.0, "d3", 1.0)),
])
def test_argument_values(text, factor):
    (parsed,) = parse_expression(text, {"l0": 0.4})
    assert parsed == factor
    assert parsed.constant == factor.constant  # bit for bit, evaluated in the usual order


def test_separators_and_theta_spellings():
    expected = parse_expression("Rz(theta1) Tx(1) Rz(theta2)")
    for text in ("Rz(θ1)*Tx(1)*Rz(θ2)", "Rz(θ1) · Tx(1) · Rz(theta2)", "Rz(θ1)Tx(1)Rz(θ2)",
                 "Rz(θ1)\n  Tx(1)\tRz(θ2)"):
        assert parse_expression(text) == expected
    assert [f.variable for f in expected] == ["theta1", None, "theta2"]


def test_a_repeated_variable_is_a_mimic_joint():
    robot = robot_from_expression("Rz(θ1) Tx(1) Rz(θ1)")
    assert robot.joint_names == ("theta1",) and robot.joints[1].mimic.joint == "theta1"


def test_params_take_precedence_over_variable_spellings():
    assert parse_expression("Tz(d1)", {"d1": 0.2}) == (Factor("T", "z", 0.2),)


def test_limits_by_either_spelling():
    robot = robot_from_expression("Rz(θ1) Tz(θ2)", limits={"θ1": (-1.0, 1.0), "theta2": (0.0, 0.3)})
    np.testing.assert_array_equal(robot.lower_limits, [-1.0, 0.0])
    np.testing.assert_array_equal(robot.upper_limits, [1.0, 0.3])


# ----- errors point at the column ---------------------------------------------------------------------
ERRORS = [  # text, column, words in the message
    ("Rz(θ1) Tz(−M) Rx(θ2)", 12, ["unknown name 'M'", "parameters are: L", "θ1, theta1, q1"]),
    ("Rz(θ1) Rw(1)", 8, ["unknown transform 'Rw'", "Rx, Ry, Rz, Tx, Ty, Tz"]),
    ("Rz(θ1) rz(1)", 8, ["did you mean Rz?"]),
    ("Rz θ1", 4, ["expected '(' after Rz"]),
    ("Rz(θ1 Tz(1)", 7, ["expected ')' to close the '(' at column 3", "'Tz'"]),
    ("Rz(θ1", 6, ["expected ')'", "end of the expression"]),
    ("Tz((L + 1) Rz(1)", 12, ["expected ')' to close the '(' at column 3"]),
    ("Tz((L + 1 Rz(1)", 11, ["expected ')' to close the '(' at column 4"]),
    ("Rz(θ1) Tz()", 11, ["empty argument of Tz()"]),
    ("Rz(θ1) Tz(1) )", 14, ["expected a factor", "found ')'"]),
    ("Rz(θ1) Tz(1) 0.5", 14, ["expected a factor", "found '0.5'"]),
    ("Rz(θ1) Tz(1) *", 15, ["after '*'", "end of the expression"]),
    ("Rz(θ1) ] Tz(1)", 8, ["unexpected character ']'"]),
    ("", 1, ["empty expression"]),
    ("Rz(θ1 + θ2)", 9, ["two joint variables", "'θ1' and 'θ2'"]),
    ("Rz(θ1 − theta1)", 9, ["'theta1' appears twice"]),
    ("Rz(θ1*θ2)", 6, ["product of joint variables", "not linear"]),
    ("Rz(2*θ1)", 6, ["coefficient +1 or −1", "coefficient is 2"]),
    ("Rz(2θ1)", 5, ["coefficient is 2"]),
    ("Rz(θ1/2)", 4, ["coefficient is 0.5"]),
    ("Rz(1/θ1)", 5, ["dividing by joint variable 'θ1'"]),
    ("Rz(sin(θ1))", 4, ["unknown name 'sin'", "functions are not supported"]),
    ("Tz(L/(L - L))", 5, ["division by zero"]),
    ("Tz(1e999)", 4, ["too large"]),
    ("Tz(1e300 * 1e300)", 3, ["evaluates to inf"]),
    ("Rz(θ1)\nTz(x)", 4, ["unknown name 'x'"]),
]


@pytest.mark.parametrize("text, column, words", ERRORS)
def test_error_column_and_message(text, column, words):
    with pytest.raises(ExpressionError) as info:
        parse_expression(text, {"L": 0.5})
    error = info.value
    assert error.column == column
    message = str(error)
    assert message.startswith(f"expression:{error.line}:{column}: ")
    for word in words:
        assert word in message
    assert message.splitlines()[-1] == "  " + " " * (column - 1) + "^"


def test_error_message_layout():
    with pytest.raises(ExpressionError) as info:
        parse_expression("Rz(θ1) Tz(−M) Rx(θ2)", {"L": 0.5})
    assert str(info.value) == ("expression:1:12: unknown name 'M'; parameters are: L; joint variables look like "
                               "θ1, theta1, q1, d1\n  Rz(θ1) Tz(−M) Rx(θ2)\n             ^")
    assert isinstance(info.value, KinetreeError) and isinstance(info.value, ValueError)


def test_error_on_second_line_shows_that_line():
    with pytest.raises(ExpressionError) as info:
        parse_expression("Rz(θ1)\nTz(x)")
    assert (info.value.line, info.value.column) == (2, 4)
    assert str(info.value).splitlines()[1:] == ["  Tz(x)", "     ^"]


@pytest.mark.parametrize("value, words", [(math.inf, "is not finite"), (math.nan, "is not finite"),
                                          ("long", "is not a number")])
def test_a_bad_parameter_is_reported_where_it_is_used(value, words):
    with pytest.raises(ExpressionError, match=words) as info:
        parse_expression("Rz(θ1) Tz(L)", {"L": value})
    assert info.value.column == 11


@pytest.mark.parametrize("params", [{"pi": 3.0}, {"π": 3.0}, {"Rz": 1.0}, {"a b": 1.0}])
def test_reserved_or_invalid_parameter_names(params):
    with pytest.raises(ExpressionError, match="parameter name"):
        parse_expression("Tz(1)", params)


# ----- writing -----------------------------------------------------------------------------------------
def test_lecture_chain_written_back():
    shipped = kinetree.load("lecture_chain")
    text = expression_of(shipped, params={"L": 0.5})
    assert text == "Rz(θ1) Tz(−L) Rx(θ2) Ty(L + θ3) Tz(L + θ4) Ty(L) Ry(θ5) Rz(−θ6) Tz(L) Rz(π/2) Rx(π)"
    ascii_text = expression_of(shipped, ascii=True)
    assert ascii_text == ("Rz(theta1) Tz(-0.5) Rx(theta2) Ty(0.5 + theta3) Tz(0.5 + theta4) Ty(0.5) Ry(theta5) "
                          "Rz(-theta6) Tz(0.5) Rz(pi/2) Rx(pi)")
    for t in (text, ascii_text):
        _same_poses(shipped, "flange", robot_from_expression(t, {"L": 0.5}), "flange", 1e-12)


def test_scara_written_back():
    shipped = kinetree.load("scara")
    text = expression_of(shipped, params=SCARA_PARAMS)
    assert text == SCARA
    assert expression_of(shipped, ascii=True) == "Tz(0.4) Rz(theta1) Ty(0.35) Rz(theta2) Ty(0.3) Rz(theta3) Tz(-theta4)"
    _same_poses(shipped, "tool", robot_from_expression(text, SCARA_PARAMS), "link4", 1e-12)


def test_constant_rotation_merges_into_the_joint_on_the_same_axis():
    b = RobotBuilder("r").link("a").link("b").link("c")
    b.joint("theta1", "revolute", "a", "b", xyz=(0, 0, 1), rpy=(0, 0, math.pi / 2), axis=(0, 0, 1), limits=(-1, 1))
    b.joint("theta2", "continuous", "b", "c", rpy=(0, 0, -math.pi / 2), axis=(0, 0, -1))
    robot = b.build()
    assert expression_of(robot) == "Tz(1) Rz(θ1 + π/2) Rz(−θ2 − π/2)"
    assert expression_of(robot, ascii=True) == "Tz(1) Rz(theta1 + pi/2) Rz(-theta2 - pi/2)"
    _same_poses(robot, "c", robot_from_expression(expression_of(robot)), "link2", 1e-12)


def test_names_that_are_not_variables_become_q1_to_qn():
    robot = kinetree.load("urdf_exercise")  # slide_y, turn_z, tilt_x and fixed joints
    text = expression_of(robot)
    assert text == "Tz(0.1) Ty(q1) Tz(0.05) Rz(q2) Tz(1) Rx(q3) Tz(0.6)"
    again = robot_from_expression(text)
    q = robot.random_configuration(np.random.default_rng(0), (100,))
    np.testing.assert_allclose(again.fk(q, "flange"), robot.fk(q, "tool"), rtol=0, atol=1e-12)


@pytest.mark.parametrize("value, unicode, ascii", [
    (math.pi, "π", "pi"), (-math.pi, "−π", "-pi"), (3 * math.pi / 4, "3π/4", "3*pi/4"),
    (2 * math.pi, "2π", "2*pi"), (math.pi / 12, "π/12", "pi/12"), (-2 * math.pi / 3, "−2π/3", "-2*pi/3"),
    (1.5708, "1.5708", "1.5708"), (0.1, "0.1", "0.1"), (-1e-05, "−1e-05", "-1e-05"),
])
def test_rotation_constants(value, unicode, ascii):
    assert format_expression([Factor("R", "x", value)]) == f"Rx({unicode})"
    assert format_expression([Factor("R", "x", value)], ascii=True) == f"Rx({ascii})"
    (parsed,) = parse_expression(f"Rx({unicode})")
    assert parsed.constant == pytest.approx(value, rel=1e-12)


def test_translations_are_not_written_with_pi_and_params_by_name():
    assert format_expression([Factor("T", "x", math.pi / 2)]) == "Tx(1.5708)"
    assert format_expression([Factor("T", "x", math.pi / 2)], digits=17) == "Tx(1.5707963267948966)"
    factors = [Factor("T", "z", -0.5), Factor("T", "z", 0.5, "theta4", -1.0), Factor("T", "y", 0.3)]
    assert format_expression(factors, params={"L": 0.5, "M": -0.3}) == "Tz(−L) Tz(L − θ4) Ty(−M)"
    assert format_expression([]) == "Tx(0)"
    assert robot_from_expression("Tx(0)").link_names == ("base",)


def test_mimic_joints_repeat_their_leader():
    b = RobotBuilder("m").link("a").link("b").link("c")
    b.joint("q1", "revolute", "a", "b", axis=(1, 0, 0), limits=(-1, 1))
    b.joint("q2", "revolute", "b", "c", xyz=(1, 0, 0), axis=(1, 0, 0), limits=(-1, 1), mimic="q1")
    assert expression_of(b.build()) == "Rx(q1) Tx(1) Rx(q1)"
    b2 = RobotBuilder("m").link("a").link("b").link("c")
    b2.joint("q1", "revolute", "a", "b", axis=(1, 0, 0), limits=(-1, 1))
    b2.joint("q2", "revolute", "b", "c", axis=(1, 0, 0), limits=(-1, 1), mimic=("q1", 2.0, 0.0))
    with pytest.raises(ModelError, match="'q2' mimics 'q1' with multiplier 2"):
        expression_of(b2.build())


def _two_joint_robot(type_: str, axis=(0, 0, 1), branch: bool = False) -> kinetree.Robot:
    b = RobotBuilder("w").link("a").link("b").link("c")
    limits = (-1, 1) if type_ in ("revolute", "prismatic") else None
    b.joint("q1", type_, "a", "b", axis=axis, limits=limits)
    b.joint("q2", "revolute", "a" if branch else "b", "c", axis=(0, 0, 1), limits=(-1, 1))
    return b.build()


@pytest.mark.parametrize("robot, words", [
    (lambda: _two_joint_robot("revolute", branch=True), "link 'a' has 2 child joints ('q1', 'q2')"),
    (lambda: _two_joint_robot("revolute", axis=(1, 1, 0)), "joint 'q1' (revolute) has axis (0.707107, 0.707107, 0)"),
    (lambda: _two_joint_robot("prismatic", axis=(0, 0.6, 0.8)), "joint 'q1' (prismatic) has axis (0, 0.6, 0.8)"),
    (lambda: _two_joint_robot("planar"), "joint 'q1' is planar"),
    (lambda: _two_joint_robot("floating"), "joint 'q1' is floating"),
])
def test_robots_that_cannot_be_written(robot, words):
    with pytest.raises(ModelError, match=words.replace("(", r"\(").replace(")", r"\)")):
        expression_of(robot())


def test_writer_argument_checks():
    robot = kinetree.load("scara")
    with pytest.raises(ExpressionError, match="digits"):
        expression_of(robot, digits=0)
    with pytest.raises(ExpressionError, match="names of joint variables"):
        expression_of(robot, params={"theta1": 1.0})
    with pytest.raises(ExpressionError, match="not finite"):
        expression_of(robot, params={"L": math.inf})


# ----- properties ---------------------------------------------------------------------------------------
_CONSTANTS = st.one_of(st.floats(-3, 3, allow_nan=False), st.sampled_from([0.0, 0.5, -0.5, math.pi / 2, -math.pi]),
                       st.floats(1e-9, 1e-3), st.integers(-24, 24).map(lambda k: k * math.pi / 12))
_FACTORS = st.builds(Factor, st.sampled_from("RT"), st.sampled_from("xyz"), _CONSTANTS,
                     st.sampled_from([None, None, "theta1", "theta2", "q3", "d4"]), st.sampled_from([1.0, -1.0]))


def _canonical(f: Factor) -> Factor:  # parsing a constant factor gives sign +1
    return f if f.variable is not None else Factor(f.kind, f.axis, f.constant)


@settings(max_examples=150, deadline=None)
@given(st.lists(_FACTORS, min_size=1, max_size=8), st.booleans(), st.booleans())
def test_factors_to_text_and_back(factors, ascii, with_params):
    params = {"L": 0.5} if with_params else None
    text = format_expression(factors, params=params, digits=17, ascii=ascii)
    parsed = parse_expression(text, params)
    assert len(parsed) == len(factors)
    for got, want in zip(parsed, map(_canonical, factors)):
        assert (got.kind, got.axis, got.variable, got.sign) == (want.kind, want.axis, want.variable, want.sign)
        assert got.constant == pytest.approx(want.constant, rel=1e-15, abs=1e-13)
    if any(f.variable for f in factors):
        a, b = robot_from_factors("a", factors), robot_from_expression(text, params)
        _same_poses(a, a.link_names[-1], b, b.link_names[-1], 1e-12, n=20)


@settings(max_examples=100, deadline=None)
@given(st.lists(_FACTORS, min_size=1, max_size=10), st.booleans())
def test_robot_to_text_and_back(factors, ascii):
    if not any(f.variable for f in factors):
        factors = [*factors, Factor("R", "z", 0.0, "theta9")]
    robot = robot_from_factors("r", factors)
    text = expression_of(robot, digits=17, ascii=ascii)
    again = robot_from_expression(text)
    _same_poses(robot, robot.link_names[-1], again, again.link_names[-1], 1e-12, n=20)
    assert [j.type for j in again.joints if j.nq] == [j.type for j in robot.joints if j.nq]


@pytest.mark.parametrize("name", sorted(kinetree.robots.BUNDLED))
def test_every_bundled_robot_round_trips_at_default_digits(name):
    robot = kinetree.load(name)
    for as_ascii in (False, True):
        again = robot_from_expression(expression_of(robot, ascii=as_ascii))
        q = robot.random_configuration(np.random.default_rng(1), (100,))
        np.testing.assert_allclose(again.fk(q, again.link_names[-1]), robot.fk(q, robot.link_names[-1]),
                                   rtol=0, atol=1e-9)


def test_constants_are_kept_as_written_and_the_robot_keeps_its_product():
    import pickle

    text = "Tz(l0) Rz(θ1 + π/2) Ty(−L/2) Tz(L + θ4)"
    factors = parse_expression(text, {"l0": 0.4, "L": 0.5, "unused": 1.0})
    assert [f.formula for f in factors] == [
        ("name", "l0"), ("+", ("num", "0"), ("/", ("pi",), ("num", "2"))),
        ("/", ("neg", ("name", "L")), ("num", "2")), ("+", ("name", "L"), ("num", "0"))]  # unary minus first
    assert factors[1] == Factor("R", "z", math.pi / 2, "theta1")  # the formula takes no part in equality
    robot = kinetree.Robot.from_expression(text, {"l0": 0.4, "L": 0.5, "unused": 1.0})
    src = robot.source_expression
    assert (src.text, src.params, src.factors) == (text, (("l0", 0.4), ("L", 0.5)), factors)
    assert pickle.loads(pickle.dumps(robot)).source_expression == src and "source_expression" not in repr(robot)
    assert kinetree.load("lecture_chain").source_expression is None


def test_a_mimic_of_a_mimic_repeats_the_first_leader_in_linear_time():
    import time

    from kinetree.joints import Joint, Limits, Mimic

    def chain(n, bad=None):
        joints = [Joint(f"q{i + 1}", JointType.REVOLUTE, f"l{i}", f"l{i + 1}", axis=(1.0, 0.0, 0.0),
                        limits=Limits(-1.0, 1.0), mimic=None if i == 0 else Mimic(f"q{i}", 2.0 if i == bad else 1.0))
                  for i in range(n)]
        return assemble("c", [f"l{i}" for i in range(n + 1)], joints)

    assert expression_of(chain(3)) == "Rx(q1) Rx(q1) Rx(q1)"
    with pytest.raises(ModelError, match="'q3' mimics 'q2' with multiplier 2"):
        expression_of(chain(5, bad=2))
    robot = chain(15000)  # walking each chain up to its leader would take n²/2 steps
    start = time.perf_counter()
    assert expression_of(robot, ascii=True).count("Rx(q1)") == 15000
    assert time.perf_counter() - start < 5.0


@pytest.mark.parametrize("make", [lambda: kinetree.Robot.from_expression("Rz(q1) Tx(1e200)"),
                                  lambda: kinetree.Robot.from_planar("RR", [1e200, 1.0])])
def test_an_unrepresentable_expression_is_a_model_error_without_a_callers_file_line(make):
    # the URDF behind an expression is built inside kinetree: the builder's file:line would be the caller's
    with pytest.raises(ModelError, match=r"^\w+: link '\w+' can lie 1e\+200 m from the root link 'base'") as info:
        make()
    assert __file__ not in str(info.value) and ".py:" not in str(info.value)
