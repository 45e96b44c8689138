"""Classic spatial mechanisms with known mobility: Bennett, Sarrus, RSSR, Stewart–Gough (SPS, UPS), and more.

Each geometry is checked to be a closed, rigid mechanism (the links fit) before its mobility is asserted.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from kinetree.mobility import Mechanism, MechanismJoint, mobility


def spatial(ground, joints):
    """A spatial mechanism from ``(name, type, a, b, at, axis)`` rows (pitch via a 7th entry)."""
    return Mechanism("spatial", ground, tuple(MechanismJoint(*row[:2], tuple(row[2:4]), *row[4:]) for row in joints))


def twist(p, w):
    return np.concatenate([np.cross(p, w), w])


def link_twist(result, mech, path):
    """Twists of the link reached along ``path`` (joint names from the ground, all in their own direction)."""
    by_name = {j.name: j for j in mech.joints}
    rows = dict(zip(result.freedoms, result.velocities))
    total = np.zeros((6, result.velocities.shape[1]))
    for name in path:
        j = by_name[name]
        p, kind = np.asarray(j.at), j.type.value
        if kind == "R":
            total += np.outer(twist(p, np.asarray(j.axis)), rows[name])
        elif kind == "P":
            total += np.outer(np.concatenate([j.axis, np.zeros(3)]), rows[name])
        elif kind == "S":
            for k, e in zip("xyz", np.eye(3)):
                total += np.outer(twist(p, e), rows[f"{name}.{k}"])
        elif kind == "U":
            for k, u in enumerate(j.axis, 1):
                total += np.outer(twist(p, np.asarray(u)), rows[f"{name}.axis{k}"])
    return total


# ---------------------------------------------------------------- Bennett linkage
def dh(theta, a, alpha):
    """Standard DH with d = 0: Rz(θ) Tx(a) Rx(α)."""
    c, s, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[c, -s * ca, s * sa, a * c], [s, c * ca, -c * sa, a * s], [0, sa, ca, 0], [0, 0, 0, 1.0]])


A_LEN, ALPHA, BETA = 1.0, np.radians(40.0), np.radians(70.0)
B_LEN = A_LEN * np.sin(BETA) / np.sin(ALPHA)  # Bennett: a / sin α = b / sin β


def bennett_angles(theta1):
    """The Bennett closure: tan(θ1/2) tan(θ2/2) = sin((β+α)/2) / sin((β−α)/2), θ3 = −θ1, θ4 = −θ2."""
    k = np.sin((BETA + ALPHA) / 2) / np.sin((BETA - ALPHA) / 2)
    theta2 = 2 * np.arctan(k / np.tan(theta1 / 2))
    return np.array([theta1, theta2, -theta1, -theta2])


def bennett_frames(theta1):
    """DH frames 0..4 of the loop: link i carries (a_i, α_i) = (a, α), (b, β), (a, α), (b, β)."""
    params = [(A_LEN, ALPHA), (B_LEN, BETA), (A_LEN, ALPHA), (B_LEN, BETA)]
    frames = [np.eye(4)]
    for theta, (a, alpha) in zip(bennett_angles(theta1), params):
        frames.append(frames[-1] @ dh(theta, a, alpha))
    return frames


def bennett(theta1):
    frames = bennett_frames(theta1)
    links = ["ground", "l1", "l2", "l3", "ground"]
    return spatial("ground", [(f"J{i + 1}", "R", links[i], links[i + 1], tuple(frames[i][:3, 3]),
                               tuple(frames[i][:3, 2])) for i in range(4)])


def line_distance_and_angle(p1, z1, p2, z2):
    n = np.cross(z1, z2)
    return abs((p2 - p1) @ n) / np.linalg.norm(n), np.arccos(np.clip(z1 @ z2, -1, 1))


@pytest.mark.parametrize("theta1", [0.5, 1.2, 2.4])
def test_bennett_geometry_closes_and_satisfies_the_bennett_conditions(theta1):
    frames = bennett_frames(theta1)
    np.testing.assert_allclose(frames[4], np.eye(4), atol=1e-12)  # the loop closes: the links fit
    axes = [(f[:3, 3], f[:3, 2]) for f in frames[:4]]
    lengths, twists = zip(*(line_distance_and_angle(*axes[i], *axes[(i + 1) % 4]) for i in range(4)))
    np.testing.assert_allclose(lengths, [A_LEN, B_LEN, A_LEN, B_LEN], atol=1e-12)
    np.testing.assert_allclose(twists, [ALPHA, BETA, ALPHA, BETA], atol=1e-12)
    assert A_LEN / np.sin(ALPHA) == pytest.approx(B_LEN / np.sin(BETA))
    for i in range(4):  # zero offsets d_i: consecutive common normals meet each axis at one point
        before = frames[(i - 1) % 4]
        assert (frames[i][:3, 3] - before[:3, 3]) @ before[:3, 2] == pytest.approx(0, abs=1e-12)


@pytest.mark.parametrize("theta1", [0.5, 1.2, 2.4])
def test_bennett_linkage_moves_with_one_dof_against_grubler_minus_two(theta1):
    result = mobility(bennett(theta1))
    assert (result.grubler.n, result.mobility, result.dependent_constraints, result.rank) == (-2, 1, 3, 3)
    assert result.effective == 1 and result.idle == ()
    assert str(result.grubler) == "6(4 − 1 − 4) + 4 = −2"
    # the one allowed velocity is the derivative of the closed-form finite motion
    h = 1e-6
    rate = (bennett_angles(theta1 + h) - bennett_angles(theta1 - h)) / (2 * h)
    basis = result.velocities[:, 0]
    assert abs(rate @ basis) / np.linalg.norm(rate) / np.linalg.norm(basis) == pytest.approx(1, abs=1e-8)


def test_a_generic_spatial_4r_loop_is_rigid():
    """Negative control for Bennett: the same loop with the twist of link 3 changed is a structure."""
    mech = bennett(0.9)
    j3 = mech.joints[3]
    tilted = MechanismJoint(j3.name, j3.type, j3.between, j3.at, tuple(np.asarray(j3.axis) + [0.05, -0.02, 0.03]))
    result = mobility(Mechanism("spatial", "ground", mech.joints[:3] + (tilted,)))
    assert (result.mobility, result.rank) == (0, 4)


# ---------------------------------------------------------------- planar four-bar in space
def test_planar_four_bar_modelled_in_space():
    pts = [(0, 0, 0), (0.5, 1.2, 0), (2.6, 1.9, 0), (3, 0, 0)]
    links = ["ground", "crank", "coupler", "rocker", "ground"]
    mech = spatial("ground", [(n, "R", links[i], links[i + 1], pts[i], (0, 0, 1)) for i, n in enumerate("ABCD")])
    result = mobility(mech)
    assert (result.grubler.n, result.mobility, result.dependent_constraints) == (-2, 1, 3)
    assert "3 constraints are dependent" in result.explanation


# ---------------------------------------------------------------- RSSR
RSSR = [("A", "R", "ground", "crank", (0, 0, 0), (0, 0, 1)), ("B", "S", "crank", "coupler", (0.8, 0.3, 0.1)),
        ("C", "S", "coupler", "rocker", (2.1, 1.2, 0.9)), ("D", "R", "rocker", "ground", (2.5, 0.4, 0.2), (1, 0, 0))]


def test_rssr_has_one_idle_freedom_the_coupler_spin():
    mech = spatial("ground", RSSR)
    result = mobility(mech)
    assert (result.grubler.n, result.mobility, len(result.idle), result.effective) == (2, 2, 1, 1)
    assert result.dependent_constraints == 0
    idle = result.idle[0]
    assert idle.links == ("coupler",) and idle.joints == ("B", "C")
    u = np.subtract(RSSR[2][4], RSSR[1][4])
    np.testing.assert_allclose(idle.direction, u / np.linalg.norm(u))
    # the spin (B's rates = u, C's rates = −u, nothing else) is an allowed velocity
    spin = np.zeros(len(result.freedoms))
    for k, axis in enumerate("xyz"):
        spin[result.freedoms.index(f"B.{axis}")] = idle.direction[k]
        spin[result.freedoms.index(f"C.{axis}")] = -idle.direction[k]
    coefficients, residual, *_ = np.linalg.lstsq(result.velocities, spin, rcond=None)
    np.testing.assert_allclose(result.velocities @ coefficients, spin, atol=1e-12)
    assert "idle" in result.explanation and "effective mobility 1" in result.explanation


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-2, 2), min_size=12, max_size=12))
def test_random_rssr_has_mobility_two_one_idle(values):
    A, B, C, D = np.reshape(values, (4, 3))
    assume(min(np.linalg.norm(x - y) for x, y in ((A, B), (B, C), (C, D), (A, D))) > 0.1)
    za, zd = np.array([0.3, 0.1, 1.0]), np.array([1.0, -0.2, 0.4])
    mech = spatial("ground", [("A", "R", "ground", "crank", A, za), ("B", "S", "crank", "coupler", B),
                              ("C", "S", "coupler", "rocker", C), ("D", "R", "rocker", "ground", D, zd)])
    result = mobility(mech)
    assert (result.grubler.n, result.mobility, len(result.idle), result.effective) == (2, 2, 1, 1)


# ---------------------------------------------------------------- Stewart–Gough platforms
def stewart_points():
    base_angles = np.radians([0, 100, 120, 220, 240, 340])
    top_angles = np.radians([45, 75, 165, 195, 285, 315])
    base = np.stack([2.0 * np.cos(base_angles), 2.0 * np.sin(base_angles), np.zeros(6)], axis=1)
    top = np.stack([1.1 * np.cos(top_angles), 1.1 * np.sin(top_angles), np.full(6, 1.6)], axis=1) + [0.1, -0.05, 0]
    return base, top


def stewart(lower):
    """6 legs ground –lower(b_i)– cylinder_i –P– piston_i –S(p_i)– platform; lower is "S" or "U"."""
    base, top = stewart_points()
    rows = []
    for i, (b, p) in enumerate(zip(base, top), 1):
        d = (p - b) / np.linalg.norm(p - b)
        u1 = np.cross(d, [0, 0, 1.0])
        u1 /= np.linalg.norm(u1)
        axis = (tuple(u1), tuple(np.cross(d, u1))) if lower == "U" else None
        rows += [(f"base{i}", lower, "ground", f"cylinder{i}", b, axis),
                 (f"P{i}", "P", f"cylinder{i}", f"piston{i}", (b + p) / 2, d),
                 (f"top{i}", "S", f"piston{i}", "platform", p)]
    return spatial("ground", rows)


def platform_rank(result, mech):
    """Rank of the platform's twists over the allowed motions, computed along each leg (they must agree)."""
    legs = [link_twist(result, mech, [f"base{i}", f"P{i}", f"top{i}"]) for i in range(1, 7)]
    for leg in legs[1:]:
        np.testing.assert_allclose(leg, legs[0], atol=1e-9)  # the loops close: every leg moves the platform alike
    return np.linalg.matrix_rank(legs[0], tol=1e-9)


def test_6sps_stewart_platform_has_six_idle_leg_spins():
    mech = stewart("S")
    result = mobility(mech)
    assert (result.grubler.links, result.grubler.joints) == (14, 18)
    assert str(result.grubler) == "6(14 − 1 − 18) + " + "(" + " + ".join(["3", "1", "3"] * 6) + ") = 12"
    assert (result.grubler.n, result.mobility, len(result.idle), result.effective) == (12, 12, 6, 6)
    assert sorted(i.links for i in result.idle) == sorted((f"cylinder{i}", f"piston{i}") for i in range(1, 7))
    assert len(result.loops) == 5 and result.dependent_constraints == 0
    assert platform_rank(result, mech) == 6


def test_6ups_stewart_platform_has_six_dof_and_no_idle_freedom():
    mech = stewart("U")
    result = mobility(mech)
    assert (result.grubler.n, result.mobility, result.idle, result.effective) == (6, 6, (), 6)
    assert platform_rank(result, mech) == 6


def test_stewart_leg_lengths_locked_is_a_structure():
    """Negative control: replace every P by a fixed joint (6-SS struts): only the six leg spins remain."""
    mech = stewart("S")
    locked = tuple(MechanismJoint(j.name, "fixed", j.between) if j.type.value == "P" else j for j in mech.joints)
    result = mobility(Mechanism("spatial", "ground", locked))
    assert (result.mobility, len(result.idle), result.effective) == (6, 6, 0)


# ---------------------------------------------------------------- Sarrus linkage
def sarrus(height, bar=1.0):
    """Two hinged limbs of two bars (length ``bar``), hinge axes along x in one and along y in the other."""
    w = np.sqrt(bar ** 2 - (height / 2) ** 2)
    pts = {"A1": (0, -1, 0), "A2": (0, -1 - w, height / 2), "A3": (0, -1, height),
           "B1": (1, 0, 0), "B2": (1 + w, 0, height / 2), "B3": (1, 0, height)}
    rows = [("A1", "ground", "a1", (1, 0, 0)), ("A2", "a1", "a2", (1, 0, 0)), ("A3", "a2", "top", (1, 0, 0)),
            ("B1", "ground", "b1", (0, 1, 0)), ("B2", "b1", "b2", (0, 1, 0)), ("B3", "b2", "top", (0, 1, 0))]
    return spatial("ground", [(n, "R", a, b, pts[n], axis) for n, a, b, axis in rows]), pts


def test_sarrus_geometry_is_a_rigid_closed_linkage():
    (_, low), (_, high) = sarrus(0.8), sarrus(1.4)
    dist = lambda pts, p, q: np.linalg.norm(np.subtract(pts[p], pts[q]))  # noqa: E731 - a one-line helper beside its data
    for a, b in (("A1", "A2"), ("A2", "A3"), ("B1", "B2"), ("B2", "B3"), ("A3", "B3"), ("A1", "B1")):
        assert dist(low, a, b) == pytest.approx(dist(high, a, b))  # every link keeps its shape
    shift = np.subtract(high["A3"], low["A3"])
    np.testing.assert_allclose(np.subtract(high["B3"], low["B3"]), shift)  # the top only translates
    np.testing.assert_allclose(shift, [0, 0, 0.6])


def test_sarrus_linkage_translates_with_one_dof_against_grubler_zero():
    mech, _ = sarrus(1.0)
    result = mobility(mech)
    assert (result.grubler.n, result.mobility, result.dependent_constraints) == (0, 1, 1)
    top = link_twist(result, mech, ["A1", "A2", "A3"])[:, 0]
    np.testing.assert_allclose(top, link_twist(result, mech, ["B1", "B2", "B3"])[:, 0], atol=1e-12)
    assert abs(top[2]) > 0.1
    np.testing.assert_allclose(np.delete(top, 2), 0, atol=1e-12)  # a pure vertical translation


# ---------------------------------------------------------------- screws and cylinders
@pytest.mark.parametrize("pitch", [0.0, 0.01, -0.2])
def test_screw_and_nut_pitch_couples_turning_and_sliding(pitch):
    """ground –R– screw –H(pitch)– nut –P– ground on one axis: the nut advances pitch per radian."""
    z, p = (0, 0, 1), (0.3, -0.1, 0.0)
    mech = spatial("ground", [("turn", "R", "ground", "screw", p, z), ("thread", "H", "screw", "nut", p, z, pitch),
                              ("guide", "P", "nut", "ground", (0.3, -0.1, 0.5), z)])
    result = mobility(mech)
    assert (result.grubler.n, result.mobility) == (-3, 1)
    v = dict(zip(result.freedoms, result.velocities[:, 0]))
    assert v["thread"] == pytest.approx(-v["turn"])
    assert v["guide"] == pytest.approx(pitch * v["turn"], abs=1e-12)


def test_cylindrical_pair_equals_revolute_plus_prismatic_on_one_axis():
    """g –C– b –R– c –P– g, all on one axis: the loop allows C's two freedoms, taken up by R and P."""
    axis, at = (0.0, 0.6, 0.8), (0.2, 0.1, -0.3)
    rows = [("c", "C", "g", "b", at, axis), ("r", "R", "b", "c", at, axis), ("p", "P", "c", "g", (1, 1, 1), axis)]
    result = mobility(spatial("g", rows))
    assert (result.grubler.n, result.mobility, result.rank) == (6 * (3 - 1 - 3) + 4, 2, 2)
    for v in result.velocities.T:
        d = dict(zip(result.freedoms, v))
        assert d["r"] == pytest.approx(-d["c.turn"], abs=1e-12) and d["p"] == pytest.approx(-d["c.slide"], abs=1e-12)
    moved = rows[:2] + [("p", "P", "c", "g", (1, 1, 1), (0.0, 0.8, 0.6))]  # P off the axis: C can only turn
    assert mobility(spatial("g", moved)).mobility == 1
