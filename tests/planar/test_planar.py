"""Planar chains from a structure string: hand-derived formulas = SE(2) products = PlanarChain = its Robot."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinetree
from kinetree import ConfigurationError, ModelError
from kinetree.model import Robot
from kinetree.planar import PlanarChain, PlanarFK, se2_to_se3
from kinetree.spatial import plane, se2_to_xyphi

rng = np.random.default_rng(20260313)


def _close_angle(a, b, atol=1e-12):
    d = (np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi
    np.testing.assert_allclose(d, 0.0, atol=atol)


# ----- RRR: the lecture's arm -----------------------------------------------------------------------------
L = (1.0, 0.8, 0.5)  # planar_3r.urdf


@pytest.mark.parametrize("q", list(rng.uniform(-math.pi, math.pi, (15, 3))) + [np.zeros(3)])
def test_rrr_equals_the_lecture_trig_formula_and_the_bundled_robot(q):
    chain = PlanarChain.from_structure("RRR", L)
    t1, t2, t3 = q
    x = L[0] * math.cos(t1) + L[1] * math.cos(t1 + t2) + L[2] * math.cos(t1 + t2 + t3)
    y = L[0] * math.sin(t1) + L[1] * math.sin(t1 + t2) + L[2] * math.sin(t1 + t2 + t3)
    fk = chain.fk(q)
    assert isinstance(fk, PlanarFK)
    np.testing.assert_allclose(fk.xyphi[:2], [x, y], atol=1e-14)
    _close_angle(fk.xyphi[2], t1 + t2 + t3, atol=1e-14)
    assert -math.pi <= fk.xyphi[2] <= math.pi
    T04 = plane.R(t1) @ plane.Tx(L[0]) @ plane.R(t2) @ plane.Tx(L[1]) @ plane.R(t3) @ plane.Tx(L[2])
    np.testing.assert_allclose(fk.T_base_flange, T04.as_matrix(), atol=1e-14)
    gripper = kinetree.load("planar_3r").fk(q, "gripper")
    np.testing.assert_allclose(se2_to_se3(fk.T_base_flange), gripper, atol=1e-14)


def test_xyphi_is_the_lecture_read_out():
    fk = PlanarChain.from_structure("RRR", L).fk(rng.uniform(-4, 4, (50, 3)))
    T = fk.T_base_flange
    np.testing.assert_array_equal(fk.xyphi[..., 0], T[..., 0, 2])
    np.testing.assert_array_equal(fk.xyphi[..., 1], T[..., 1, 2])
    np.testing.assert_array_equal(fk.xyphi[..., 2], np.arctan2(T[..., 1, 0], T[..., 1, 1]))
    np.testing.assert_array_equal(fk.xyphi, se2_to_xyphi(T))


# ----- prismatic joints: R(l_i) Tx(q_i) -------------------------------------------------------------------
def test_prr_hand_derived():
    a1, l2, l3 = 0.4, 0.7, 0.3  # joint 1 slides along a rail tilted by a1
    chain = PlanarChain.from_structure("PRR", (a1, l2, l3))
    for q in rng.uniform(-1, 1, (20, 3)):
        d1, t2, t3 = q
        x = d1 * math.cos(a1) + l2 * math.cos(a1 + t2) + l3 * math.cos(a1 + t2 + t3)
        y = d1 * math.sin(a1) + l2 * math.sin(a1 + t2) + l3 * math.sin(a1 + t2 + t3)
        fk = chain.fk(q)
        np.testing.assert_allclose(fk.xyphi[:2], [x, y], atol=1e-14)
        _close_angle(fk.xyphi[2], a1 + t2 + t3)
        np.testing.assert_allclose(fk.Ts_base_frame[1, :2, 2], [d1 * math.cos(a1), d1 * math.sin(a1)], atol=1e-15)


def test_rprp_hand_derived():
    l1, a2, l3, a4 = 0.9, math.pi / 2, 0.4, -0.3
    chain = PlanarChain.from_structure("RPRP", (l1, a2, l3, a4))
    for q in rng.uniform(-1, 1, (20, 4)):
        t1, d2, t3, d4 = q
        p1 = t1
        p2 = t1 + a2           # the slide of joint 2 is perpendicular to link 1
        p3 = p2 + t3
        p4 = p3 + a4
        x = l1 * math.cos(p1) + d2 * math.cos(p2) + l3 * math.cos(p3) + d4 * math.cos(p4)
        y = l1 * math.sin(p1) + d2 * math.sin(p2) + l3 * math.sin(p3) + d4 * math.sin(p4)
        # with a2 = π/2: cos(p2) = −sin t1, sin(p2) = cos t1
        np.testing.assert_allclose([math.cos(p2), math.sin(p2)], [-math.sin(t1), math.cos(t1)], atol=1e-15)
        fk = chain.fk(q)
        np.testing.assert_allclose(fk.xyphi[:2], [x, y], atol=1e-14)
        _close_angle(fk.xyphi[2], p4)


def test_base_pose_and_gripper():
    base, g = (0.5, -0.25, 2.0), 0.15
    plain = PlanarChain.from_structure("RPR", (0.6, 0.2, 0.4))
    moved = PlanarChain.from_structure("RPR", (0.6, 0.2, 0.4), base=base, gripper=g)
    T_base_0 = (plane.Tx(base[0]) @ plane.Ty(base[1]) @ plane.R(base[2])).as_matrix()
    for q in rng.uniform(-1, 1, (10, 3)):
        expected = T_base_0 @ plain.fk(q).T_base_flange @ plane.Tx(g).as_matrix()
        fk = moved.fk(q)
        np.testing.assert_allclose(fk.T_base_flange, expected, atol=1e-14)
        np.testing.assert_allclose(fk.Ts_base_frame[0], T_base_0, atol=0)
        np.testing.assert_allclose(fk.Ts_base_frame[-1] @ plane.Tx(g).as_matrix(), fk.T_base_flange, atol=1e-15)
        _close_angle(fk.xyphi[2], base[2] + q[0] + 0.2 + q[2])


@settings(max_examples=60, deadline=None)
@given(st.text("RP", min_size=1, max_size=6), st.integers(0, 2**32 - 1))
def test_frames_are_the_products_of_the_contributions(structure, seed):
    r = np.random.default_rng(seed)
    n = len(structure)
    lengths, base, g = r.uniform(-1, 1, n), r.uniform(-2, 2, 3), r.uniform(-1, 1)
    chain = PlanarChain.from_structure(structure, lengths, base=base, gripper=g)
    q = r.uniform(-2, 2, n)
    fk = chain.fk(q)
    T = plane.Tx(base[0]) @ plane.Ty(base[1]) @ plane.R(base[2])
    np.testing.assert_allclose(fk.Ts_base_frame[0], T.as_matrix(), atol=1e-14)
    for i, letter in enumerate(structure):
        T = T @ (plane.R(q[i]) @ plane.Tx(lengths[i]) if letter == "R" else plane.R(lengths[i]) @ plane.Tx(q[i]))
        np.testing.assert_allclose(fk.Ts_base_frame[i + 1], T.as_matrix(), atol=1e-12)
    np.testing.assert_allclose(fk.T_base_flange, (T @ plane.Tx(g)).as_matrix(), atol=1e-12)


@pytest.mark.parametrize("batch", [(), (1,), (3, 1, 2)])
def test_batch_shapes(batch):
    chain = PlanarChain.from_structure("RPRP", (1.0, 0.5, 0.7, -0.5), base=(0.1, 0.2, 0.3), gripper=0.1)
    q = rng.uniform(-1, 1, batch + (4,))
    fk = chain.fk(q)
    assert fk.T_base_flange.shape == batch + (3, 3)
    assert fk.Ts_base_frame.shape == batch + (5, 3, 3)
    assert fk.xyphi.shape == batch + (3,)
    flat = q.reshape(-1, 4)
    one_by_one = np.stack([chain.fk(qi).T_base_flange for qi in flat]).reshape(batch + (3, 3))
    np.testing.assert_array_equal(fk.T_base_flange, one_by_one)


# ----- the Robot: the same chain in the plane z = 0 --------------------------------------------------------
@pytest.mark.parametrize("structure, lengths, gripper", [
    ("RRR", L, 0.0), ("PRR", (0.4, 0.7, 0.3), 0.2), ("RPRP", (0.9, 1.2, 0.4, -0.3), 0.0), ("P", (0.5,), 0.1),
])
def test_robot_equals_fk(structure, lengths, gripper):
    chain = PlanarChain.from_structure(structure, lengths, base=(0.3, -0.1, 0.7), gripper=gripper,
                                       limits=[(-1.5, 1.5)] * len(structure))
    robot = Robot.from_planar(chain)
    assert robot.name == f"planar_{structure.lower()}"
    assert robot.joint_names == tuple(f"q{i + 1}" for i in range(len(structure)))
    np.testing.assert_array_equal(robot.lower_limits, -1.5)
    for letter, j in zip(structure, robot.joints):
        assert j.type.value == ("revolute" if letter == "R" else "prismatic")
    q = robot.random_configuration(rng, (25,))
    fk = chain.fk(q)
    end = robot.link_names[-1]
    assert end == ("flange" if gripper or structure[-1] == "R" else f"link{len(structure)}")
    np.testing.assert_allclose(robot.fk(q, end), se2_to_se3(fk.T_base_flange), atol=1e-12)
    for i, (letter, l) in enumerate(zip(structure, chain.lengths), start=1):
        T_link = robot.fk(q, f"link{i}")
        frame = se2_to_se3(fk.Ts_base_frame[:, i])
        if letter == "R":  # link i is right after the rotation: frame i = link i Tx(l_i)
            frame_from_link = T_link.copy()
            frame_from_link[..., :3, 3] += l * T_link[..., :3, 0]
            np.testing.assert_allclose(frame_from_link, frame, atol=1e-12)
        else:
            np.testing.assert_allclose(T_link, frame, atol=1e-12)


def test_robot_writes_to_urdf_and_reads_back():
    from kinetree.io import parse_urdf_string
    from kinetree.io._robot_from_urdf import robot_from_urdf
    from kinetree.io.urdf import urdf_to_string

    chain = PlanarChain.from_structure("PRR", (0.4, 0.7, 0.3), base=(0.2, 0.1, -0.5), gripper=0.1)
    text = urdf_to_string(Robot.from_planar(chain).source)
    assert '<joint name="q1" type="prismatic">' in text
    again = robot_from_urdf(parse_urdf_string(text))
    q = rng.uniform(-1, 1, (10, 3))
    np.testing.assert_allclose(again.fk(q, "flange"), se2_to_se3(chain.fk(q).T_base_flange), atol=1e-12)


def test_default_limits():
    chain = PlanarChain.from_structure("RP", (1.0, 0.0))
    assert chain.limits == ((-math.pi, math.pi), (-1.0, 1.0))
    robot = Robot.from_planar(chain)
    np.testing.assert_array_equal(robot.upper_limits, [math.pi, 1.0])


def test_se2_to_se3():
    T = plane.R(0.3) @ plane.Tx(2.0)
    M = se2_to_se3(T.as_matrix())
    np.testing.assert_allclose(M[:3, 3], [2 * math.cos(0.3), 2 * math.sin(0.3), 0.0], atol=1e-15)
    assert M[2, 2] == M[3, 3] == 1.0 and M.shape == (4, 4)
    assert se2_to_se3(np.zeros((2, 5, 3, 3))).shape == (2, 5, 4, 4)
    with pytest.raises(ConfigurationError, match=r"\(\*batch, 3, 3\), got \(4, 4\)"):
        se2_to_se3(np.eye(4))


# ----- errors -------------------------------------------------------------------------------------------
@pytest.mark.parametrize("structure, lengths, kwargs, message", [
    ("RXR", (1, 1, 1), {}, r"letter 'X' at position 2 is not a joint type; valid letters are: 'R' \(revolute\), "
                           r"'P' \(prismatic\)"),
    ("rr", (1, 1), {}, r"letter 'r' at position 1"),
    ("", (), {}, r"non-empty string of joint letters R and P"),
    ("RR", (1.0,), {}, r"'RR' has 2 joints and needs 2 link parameters, got \(1.0,\)"),
    ("RR", (1.0, math.nan), {}, r"lengths\[1\] = nan is not finite"),
    ("RR", (1.0, "a"), {}, r"lengths\[1\] = 'a' is not a number"),
    ("RR", (1.0, 1.0), {"base": (0, 0)}, r"base is the pose \(x, y, phi\)"),
    ("RR", (1.0, 1.0), {"gripper": math.inf}, r"gripper = inf is not finite"),
    ("RR", (1.0, 1.0), {"limits": [(-1, 1)]}, r"needs 2 \(lower, upper\) limit pairs"),
    ("RR", (1.0, 1.0), {"limits": [(-1, 1), 2.0]}, r"needs 2 \(lower, upper\) limit pairs"),
    ("RR", 1.0, {}, r"needs 2 link parameters, got 1.0"),
    ("RR", (1.0, 1.0), {"limits": [(-1, 1), (1, -1)]}, r"limits\[1\]: lower 1.0 exceeds upper -1.0"),
])
def test_model_errors(structure, lengths, kwargs, message):
    with pytest.raises(ModelError, match=message):
        PlanarChain.from_structure(structure, lengths, **kwargs)


def test_configuration_errors():
    chain = PlanarChain.from_structure("RRR", L)
    with pytest.raises(ConfigurationError, match=r"shape \(\*batch, 3\) for structure 'RRR', got shape \(2,\)"):
        chain.fk([0.1, 0.2])
    with pytest.raises(ConfigurationError, match=r"got shape \(\)"):
        chain.fk(0.1)
    with pytest.raises(ConfigurationError, match="non-finite"):
        chain.fk([0.1, math.nan, 0.0])


def test_chain_is_immutable_and_normalised():
    chain = PlanarChain.from_structure("PR", np.array([0.2, 1.0]), base=np.zeros(3), name="slider")
    assert chain.lengths == (0.2, 1.0) and chain.base == (0.0, 0.0, 0.0) and chain.n == 2
    assert all(type(v) is float for v in chain.lengths + chain.base)
    with pytest.raises(AttributeError):
        chain.gripper = 1.0  # type: ignore[misc]
    assert Robot.from_planar(chain).name == "slider"


@pytest.mark.parametrize("structure, lengths", [("RRR", (1.0, 0.8, 0.5)), ("PRR", (0.4, 0.7, 0.3)),
                                                ("RPRP", (1.0, 0.5, 0.7, -0.5)), ("RP", (0.6, 0.2))])
def test_jacobian_is_the_derivative_of_xyphi(structure, lengths):
    chain = PlanarChain.from_structure(structure, lengths, base=(0.3, -0.1, 0.7), gripper=0.15)
    rng = np.random.default_rng(len(structure))
    q = rng.uniform(-2, 2, (5, chain.n))
    J = chain.jacobian(q)
    assert J.shape == (5, 3, chain.n)
    h = 1e-6
    for i in range(chain.n):
        dq = np.zeros(chain.n)
        dq[i] = h
        d = (chain.fk(q + dq).xyphi - chain.fk(q - dq).xyphi) / (2 * h)
        d[..., 2] = (d[..., 2] + np.pi / h) % (2 * np.pi / h) - np.pi / h  # φ wraps at ±π
        np.testing.assert_allclose(J[..., i], d, atol=1e-7)
    robot = Robot.from_planar(chain)  # the same as the spatial robot's x, y and ω_z rows (local_world_aligned)
    Js = robot.jacobian(q, robot.link_names[-1])
    np.testing.assert_allclose(J, Js[..., [0, 1, 5], :], atol=1e-12)


def test_lecture_3r_jacobian_closed_form():
    L1, L2, L3 = 1.0, 0.8, 0.5
    q = np.array([0.3, -0.5, 0.8])
    J = PlanarChain.from_structure("RRR", (L1, L2, L3)).jacobian(q)
    a1, a12, a123 = q[0], q[0] + q[1], q.sum()
    expected = np.array([
        [-L1 * np.sin(a1) - L2 * np.sin(a12) - L3 * np.sin(a123), -L2 * np.sin(a12) - L3 * np.sin(a123), -L3 * np.sin(a123)],
        [L1 * np.cos(a1) + L2 * np.cos(a12) + L3 * np.cos(a123), L2 * np.cos(a12) + L3 * np.cos(a123), L3 * np.cos(a123)],
        [1.0, 1.0, 1.0]])
    np.testing.assert_allclose(J, expected, atol=1e-14)
