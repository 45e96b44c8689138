"""DH tables: textbook A-matrices = robot_from_dh = URDF models (Panda, a hand-written Puma 560), files, errors."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinetree
from kinetree import KinetreeError, MissingDependencyError
from kinetree.io._dh import DHError, DHRow, load_dh, robot_from_dh
from kinetree.spatial import homogeneous, rpy_to_matrix
from tests.conftest import CORPUS, corpus_id

DATA = Path(__file__).resolve().parent.parent / "data"
PI = math.pi
rng = np.random.default_rng(20260312)


# ----- textbook matrices, written out entry by entry (independent of kinetree's factor products) ----------
def A_standard(a, alpha, d, theta):
    """Spong/Corke: Rz(θ) Tz(d) Tx(a) Rx(α)."""
    ct, st_, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st_ * ca, st_ * sa, a * ct], [st_, ct * ca, -ct * sa, a * st_],
                     [0, sa, ca, d], [0, 0, 0, 1.0]])


def A_modified(a, alpha, d, theta):
    """Craig: Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)."""
    ct, st_, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st_, 0, a], [st_ * ca, ct * ca, -sa, -sa * d],
                     [st_ * sa, ct * sa, ca, ca * d], [0, 0, 0, 1.0]])


def dh_frames(rows, q, convention, base=np.eye(4)):
    """DH frames 0 … N: T_0_i = base A_1 … A_i; the variable adds to θ (R) or d (P)."""
    A = A_standard if convention == "standard" else A_modified
    frames = [np.asarray(base, dtype=float)]
    for row, qi in zip(rows, q):
        theta = row.theta + row.offset + qi if row.kind == "R" else row.theta
        d = row.d + row.offset + qi if row.kind == "P" else row.d
        frames.append(frames[-1] @ A(row.a, row.alpha, d, theta))
    return frames


def Rx(t):
    return homogeneous(rpy_to_matrix(np.array([t, 0.0, 0.0])), np.zeros(3))


def Tx(x):
    return homogeneous(np.eye(3), np.array([x, 0.0, 0.0]))


def Tz(z):
    return homogeneous(np.eye(3), np.array([0.0, 0.0, z]))


# ----- Franka Panda: the modified table is exactly the URDF's frames ---------------------------------------
PANDA_A = (0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088)
PANDA_D = (0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0)
PANDA_ALPHA = (0.0, -PI / 2, PI / 2, PI / 2, -PI / 2, PI / 2, PI / 2)
PANDA_ROWS = [DHRow("R", a, alpha, d) for a, alpha, d in zip(PANDA_A, PANDA_ALPHA, PANDA_D)]
PANDA_FLANGE = Tz(0.107)


def _panda_urdf():
    path = next(p for p in CORPUS if corpus_id(p) == "panda_description/urdf/panda.urdf")
    return kinetree.load(path)


def test_panda_modified_dh_frames_are_the_urdf_links():
    """The Panda URDF is built on the DH frames: DH frame i = panda_link{i} (no constant transform)."""
    urdf = _panda_urdf()
    robot = robot_from_dh(PANDA_ROWS, convention="modified", name="panda", tool=PANDA_FLANGE)
    assert robot.link_names == ("base",) + tuple(f"link{i}" for i in range(1, 8)) + ("flange",)
    assert robot.joint_names == tuple(f"q{i}" for i in range(1, 8))
    q_urdf = urdf.random_configuration(rng, (40,))
    q = q_urdf[:, :7]  # panda_joint1 … 7, then the finger
    for qi, qu in zip(q, q_urdf):
        frames = dh_frames(PANDA_ROWS, qi, "modified")
        for i in range(1, 8):
            np.testing.assert_allclose(frames[i], urdf.fk(qu, f"panda_link{i}"), rtol=0, atol=1e-12)
            np.testing.assert_allclose(robot.fk(qi, f"link{i}"), frames[i], rtol=0, atol=1e-12)
        np.testing.assert_allclose(robot.fk(qi, "flange"), urdf.fk(qu, "panda_link8"), rtol=0, atol=1e-12)
    # batched, in one call
    np.testing.assert_allclose(robot.fk(q, "flange"), urdf.fk(q_urdf, "panda_link8"), rtol=0, atol=1e-12)


def test_panda_toml_file_equals_the_table():
    urdf = _panda_urdf()
    robot = load_dh(DATA / "panda_mdh.toml")
    assert robot.name == "panda"
    np.testing.assert_array_equal(robot.lower_limits, urdf.lower_limits[:7])
    np.testing.assert_array_equal(robot.upper_limits, urdf.upper_limits[:7])
    q_urdf = urdf.random_configuration(rng, (20,))
    np.testing.assert_allclose(robot.fk(q_urdf[:, :7], "flange"), urdf.fk(q_urdf, "panda_link8"),
                               rtol=0, atol=1e-12)


# ----- Puma 560: Corke's standard table vs the hand-written URDF -------------------------------------------
PUMA_ROWS = [DHRow("R", 0.0, PI / 2, 0.0), DHRow("R", 0.4318, 0.0, 0.0), DHRow("R", 0.0203, -PI / 2, 0.15005),
             DHRow("R", 0.0, PI / 2, 0.4318), DHRow("R", 0.0, -PI / 2, 0.0), DHRow("R", 0.0, 0.0, 0.0)]
PUMA_BASE = Tz(0.6718)
#: DH frame i = URDF link{i} @ C_i. The URDF's link frames are parallel to the floor at q = 0 and sit on
#: their joint's axis (tests/data/puma560.urdf); the DH frames at q = 0 are rotated by Rx(±π/2) where z_i
#: is horizontal, and frames 2, 3 sit a2 = 0.4318, a3 = 0.0203 further along x.
PUMA_C = [Rx(PI / 2), Tx(0.4318) @ Rx(PI / 2), Tx(0.0203), Rx(PI / 2), np.eye(4), np.eye(4)]


def test_puma560_standard_dh_frames_match_the_hand_written_urdf():
    urdf = kinetree.load(DATA / "puma560.urdf")
    robot = robot_from_dh(PUMA_ROWS, convention="standard", name="puma560", base=PUMA_BASE)
    # no constants trail joint 6 (a6 = α6 = 0, no tool): link6 is the flange, DH frame 6
    assert robot.link_names == ("base", "link1", "link2", "link3", "link4", "link5", "link6")
    for q in urdf.random_configuration(rng, (40,)):
        frames = dh_frames(PUMA_ROWS, q, "standard", PUMA_BASE)
        np.testing.assert_allclose(urdf.fk(q, "base"), np.eye(4), atol=0)
        for i, row in enumerate(PUMA_ROWS, start=1):
            np.testing.assert_allclose(urdf.fk(q, f"link{i}") @ PUMA_C[i - 1], frames[i], rtol=0, atol=1e-12)
            # standard DH: robot link i is DH frame i−1 moved by joint i; DH frame i = link i Tx(a_i) Rx(α_i)
            T_link = robot.fk(q, f"link{i}")
            np.testing.assert_allclose(T_link @ Tx(row.a) @ Rx(row.alpha), frames[i], rtol=0, atol=1e-12)
            np.testing.assert_allclose(T_link, frames[i - 1] @ A_standard(0, 0, row.d, q[i - 1]), atol=1e-12)


def test_dh_robot_writes_to_urdf_and_reads_back():
    from kinetree.io import parse_urdf_string
    from kinetree.io._robot_from_urdf import robot_from_urdf
    from kinetree.io.urdf import urdf_to_string

    robot = robot_from_dh(PUMA_ROWS, convention="standard", name="puma560", base=PUMA_BASE, tool=Tz(0.05))
    again = robot_from_urdf(parse_urdf_string(urdf_to_string(robot.source)))
    q = robot.random_configuration(rng, (10,))
    np.testing.assert_allclose(again.fk(q), robot.fk(q), rtol=0, atol=1e-12)


def test_puma560_base_height_as_d1_and_toml_file():
    urdf = kinetree.load(DATA / "puma560.urdf")
    rows = [DHRow("R", 0.0, PI / 2, 0.6718)] + PUMA_ROWS[1:]
    with_d1 = robot_from_dh(rows, convention="standard")
    from_file = load_dh(DATA / "puma560_dh.toml")
    np.testing.assert_array_equal(from_file.lower_limits, urdf.lower_limits)
    np.testing.assert_array_equal(from_file.upper_limits, urdf.upper_limits)
    q = urdf.random_configuration(rng, (30,))
    for robot in (with_d1, from_file):
        np.testing.assert_allclose(robot.fk(q, "link6"), urdf.fk(q, "link6"), rtol=0, atol=1e-12)


# ----- a prismatic joint: the Stanford arm (Spong, standard DH) -------------------------------------------
D1, D2, D6 = 0.412, 0.154, 0.263
STANFORD = [DHRow("R", 0, -PI / 2, D1), DHRow("R", 0, PI / 2, D2), DHRow("P", 0, 0, 0),
            DHRow("R", 0, -PI / 2, 0), DHRow("R", 0, PI / 2, 0), DHRow("R", 0, 0, D6)]


def test_stanford_arm_closed_form():
    robot = robot_from_dh(STANFORD, convention="standard", name="stanford")
    assert [robot.joint(n).type.value for n in robot.joint_names] == ["revolute"] * 2 + ["prismatic"] + ["revolute"] * 3
    assert robot.link_names[-1] == "link6"
    for q in robot.random_configuration(rng, (30,)):
        c1, s1, c2, s2 = math.cos(q[0]), math.sin(q[0]), math.cos(q[1]), math.sin(q[1])
        d3 = q[2]
        # hand-derived: R_03 = Rz(q1) Rx(−π/2) Rz(q2) Rx(π/2); p_03 = the wrist centre
        R03 = np.array([[c1 * c2, -s1, c1 * s2], [s1 * c2, c1, s1 * s2], [-s2, 0, c2]])
        p03 = np.array([c1 * s2 * d3 - s1 * D2, s1 * s2 * d3 + c1 * D2, D1 + c2 * d3])
        T3 = robot.fk(q, "link3")  # prismatic: link 3 = DH frame 2 moved by d3 = DH frame 3 (a3 = α3 = 0)
        np.testing.assert_allclose(T3[:3, :3], R03, atol=1e-12)
        np.testing.assert_allclose(T3[:3, 3], p03, atol=1e-12)
        # spherical wrist: R_36 = Rz(q4) Rx(−π/2) Rz(q5) Rx(π/2) Rz(q6), the flange D6 along z6
        c4, s4, c5, s5, c6, s6 = (f(x) for x in q[3:] for f in (math.cos, math.sin))
        R36 = np.array([[c4 * c5 * c6 - s4 * s6, -c4 * c5 * s6 - s4 * c6, c4 * s5],
                        [s4 * c5 * c6 + c4 * s6, -s4 * c5 * s6 + c4 * c6, s4 * s5],
                        [-s5 * c6, s5 * s6, c5]])
        T6 = robot.fk(q, "link6")
        np.testing.assert_allclose(T6[:3, :3], R03 @ R36, atol=1e-12)
        np.testing.assert_allclose(T6[:3, 3], p03 + D6 * (R03 @ R36)[:, 2], atol=1e-12)


def test_prismatic_offset_in_d_and_revolute_offset_in_theta():
    q = np.array([0.3, 0.2])
    plain = robot_from_dh([DHRow("R", 0.5, 0.0, 0.0), DHRow("P", 0.0, 0.0, 0.0)], convention="standard")
    shifted = robot_from_dh([DHRow("R", 0.5, 0.0, 0.0, theta=0.1), DHRow("P", 0.0, 0.0, d=0.05)],
                            convention="standard")
    alias = robot_from_dh([DHRow("R", 0.5, 0.0, 0.0, offset=0.1), DHRow("P", 0.0, 0.0, 0.0, offset=0.05)],
                          convention="standard")
    assert plain.link_names[-1] == "link2"  # nothing trails the prismatic joint: link2 is the flange
    np.testing.assert_allclose(shifted.fk(q, "link2"), plain.fk(q + [0.1, 0.05], "link2"), atol=1e-15)
    np.testing.assert_array_equal(alias.fk(q), shifted.fk(q))
    assert DHRow("R", 0, 0, 0, theta=0.1).joint_offset == DHRow("R", 0, 0, 0, offset=0.1).joint_offset == 0.1
    assert DHRow("P", 0, 0, 0.2, theta=0.1).joint_offset == 0.2  # for P, θ is a constant, not the offset


# ----- standard and modified descriptions of one robot ---------------------------------------------------
def standard_to_modified(rows):
    """Standard row i's (a_i, α_i) move to modified row i+1; the last pair becomes the tool Tx(a_N) Rx(α_N)."""
    a_alpha = [(0.0, 0.0)] + [(r.a, r.alpha) for r in rows]
    out = [DHRow(r.kind, a, al, r.d, r.theta, r.offset, r.lower, r.upper, r.name)
           for r, (a, al) in zip(rows, a_alpha)]
    return out, Tx(rows[-1].a) @ Rx(rows[-1].alpha)


_float = st.floats(-2.0, 2.0, allow_nan=False)
_rows = st.lists(st.tuples(st.sampled_from("RP"), _float, _float, _float, _float), min_size=1, max_size=6)


@settings(max_examples=60, deadline=None)
@given(_rows, st.integers(0, 2**32 - 1))
def test_standard_and_modified_give_the_same_flange(table, seed):
    rows = [DHRow(k, a, alpha, d, theta) for k, a, alpha, d, theta in table]
    modified, tool = standard_to_modified(rows)
    std = robot_from_dh(rows, convention="standard")
    mod = robot_from_dh(modified, convention="modified", tool=tool)
    q = std.random_configuration(np.random.default_rng(seed), (4,))
    np.testing.assert_allclose(mod.fk(q, mod.link_names[-1]), std.fk(q, std.link_names[-1]), atol=1e-12)
    frames = dh_frames(rows, q[0], "standard")
    np.testing.assert_allclose(std.fk(q[0], std.link_names[-1]), frames[-1], atol=1e-12)
    # modified: robot link i is DH frame i
    for i, T in enumerate(dh_frames(modified, q[0], "modified")[1:], start=1):
        np.testing.assert_allclose(mod.fk(q[0], f"link{i}"), T, atol=1e-12)


def test_panda_as_a_standard_table():
    """Craig → standard: a_i, α_i shift up one row; the Panda's α_0 = a_0 = 0, and the flange stays a tool."""
    std_rows = [DHRow("R", a, alpha, d) for a, alpha, d in zip(PANDA_A[1:] + (0.0,), PANDA_ALPHA[1:] + (0.0,),
                                                                PANDA_D)]
    robot = robot_from_dh(std_rows, convention="standard", tool=PANDA_FLANGE)
    urdf = _panda_urdf()
    q_urdf = urdf.random_configuration(rng, (20,))
    np.testing.assert_allclose(robot.fk(q_urdf[:, :7], "flange"), urdf.fk(q_urdf, "panda_link8"), atol=1e-12)


def test_base_and_tool_are_any_rigid_transforms():
    base = homogeneous(rpy_to_matrix(np.array([0.3, -1.2, 2.5])), np.array([0.1, -0.2, 0.3]))
    tool = homogeneous(rpy_to_matrix(np.array([-2.0, 0.4, -0.7])), np.array([0.0, 0.05, 0.12]))
    robot = robot_from_dh(PUMA_ROWS, convention="standard", base=base, tool=tool)
    for q in robot.random_configuration(rng, (10,)):
        expected = dh_frames(PUMA_ROWS, q, "standard", base)[-1] @ tool
        np.testing.assert_allclose(robot.fk(q, "flange"), expected, atol=1e-12)


def test_limits_and_names_from_rows():
    rows = [DHRow("R", 0.1, 0, 0, lower=-1.0, upper=2.0, name="waist"), DHRow("P", 0, 0, 0), DHRow("R", 0, 0, 0)]
    robot = robot_from_dh(rows, convention="modified", name="mixed")
    assert robot.joint_names == ("waist", "q2", "q3")
    np.testing.assert_array_equal(robot.lower_limits, [-1.0, -1.0, -PI])
    np.testing.assert_array_equal(robot.upper_limits, [2.0, 1.0, PI])
    assert robot.link_names == ("base", "link1", "link2", "link3")  # modified, no tool: link3 is the flange


# ----- errors -------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, message", [
    (dict(kind="X", a=0, alpha=0, d=0), "valid kinds are: 'R', 'P'"),
    (dict(kind="R", a="0.1", alpha=0, d=0), "a = '0.1' is not a number"),
    (dict(kind="R", a=0, alpha=math.inf, d=0), "alpha = inf is not finite"),
    (dict(kind="R", a=0, alpha=0, d=0, theta=0.1, offset=0.2), "either as theta = 0.1 or as offset = 0.2"),
    (dict(kind="P", a=0, alpha=0, d=0.1, offset=0.2), "either as d = 0.1 or as offset = 0.2"),
    (dict(kind="R", a=0, alpha=0, d=0, lower=-1.0), "both lower and upper"),
    (dict(kind="R", a=0, alpha=0, d=0, lower=1.0, upper=-1.0), "lower = 1.0 exceeds upper = -1.0"),
    (dict(kind="R", a=0, alpha=0, d=0, lower="a", upper=1.0), "lower = 'a' is not a finite number"),
])
def test_row_errors(kwargs, message):
    with pytest.raises(DHError, match=message):
        DHRow(**kwargs)


def test_table_errors():
    row = DHRow("R", 0, 0, 0)
    with pytest.raises(DHError, match="valid conventions are: 'standard', 'modified'"):
        robot_from_dh([row], convention="craig")  # type: ignore[arg-type]
    with pytest.raises(DHError, match="at least one row"):
        robot_from_dh([], convention="standard")
    with pytest.raises(DHError, match="repeated: j"):
        robot_from_dh([DHRow("R", 0, 0, 0, name="j")] * 2, convention="standard")
    with pytest.raises(DHError, match="row 1 is a tuple"):
        robot_from_dh([("R", 0, 0, 0)], convention="standard")  # type: ignore[list-item]
    shear = np.eye(4)
    shear[0, 1] = 0.5
    with pytest.raises(DHError, match="base is not a rigid transform"):
        robot_from_dh([row], convention="standard", base=shear)
    with pytest.raises(DHError, match=r"tool must be a finite 4x4 .* shape \(3, 3\)"):
        robot_from_dh([row], convention="standard", tool=np.eye(3))
    assert issubclass(DHError, KinetreeError) and issubclass(DHError, ValueError)


GOOD_JOINT = 'type = "R"\na = 0.1\nalpha = 0.0\nd = 0.2\n'


@pytest.mark.parametrize("text, message", [
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT + '[[joint]]\n' + GOOD_JOINT + "alfa = 1.0\n",
     r"joint 2: unknown key 'alfa'; valid keys are: a, alpha, alpha_deg, d, lower, name, offset, theta"
     r"(, \w+)*; did you mean 'alpha'\?"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT + '[[joint]]\ntype = "R"\na = 0.0\nalpha = 0.0\n',
     r"joint 2: missing key 'd'"),
    ('convention = "standard"\n[[joint]]\ntype = "R"\na = 0.0\nd = 0.0\n',
     r"joint 1: missing key 'alpha' \(radians\) or 'alpha_deg' \(degrees\)"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT.replace('"R"', '"H"'),
     r"joint 1: type = 'H' is not valid; valid types are: 'R', 'P'"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT.replace("a = 0.1", 'a = "0.1"'),
     r"joint 1: a = '0.1' \(str\) is not a number"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT.replace("d = 0.2", "d = true"),
     r"joint 1: d = True \(bool\) is not a number"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT + "alpha_deg = 90\n", r"joint 1: give alpha .* not both"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT + "theta = 0.1\noffset = 0.2\n",
     r"joint 1: .*either as theta = 0.1 or as offset = 0.2"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT + "lower = 1.0\n", r"joint 1: .*both lower and upper"),
    ('convention = "dh"\n[[joint]]\n' + GOOD_JOINT,
     r"convention = 'dh' is not valid; valid conventions are: 'standard', 'modified'"),
    ('[[joint]]\n' + GOOD_JOINT, r"missing key 'convention'"),
    ('convention = "standard"\nname = "x"\n', r"missing the \[\[joint\]\] tables"),
    ('convention = "standard"\nrobot = "x"\n[[joint]]\n' + GOOD_JOINT,
     r"unknown key 'robot'; valid keys are: base, convention, joint, name, tool"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT + '[tool]\nxyz = [0, 1]\n',
     r"\[tool\]: xyz = \[0, 1\] must be a list of 3 numbers"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT + '[base]\nrot = [0, 0, 1]\n',
     r"\[base\]: unknown key 'rot'; valid keys are: rpy, xyz"),
    ('convention = "standard"\n[[joint]]\n' + GOOD_JOINT + '[[joint]]\n' + GOOD_JOINT.replace(
        "d = 0.2", 'd = 0.2\nname = "q1"'), r"repeated: q1"),
    ('convention = "standard\n', r"not valid TOML"),
])
def test_file_errors(tmp_path, text, message):
    path = tmp_path / "bad_table.toml"
    path.write_text(text)
    with pytest.raises(DHError, match=message) as info:
        load_dh(path)
    assert str(info.value).startswith(str(path) + ":")


def test_file_defaults_and_missing_file(tmp_path):
    path = tmp_path / "two_link.toml"
    path.write_text('convention = "modified"\n[[joint]]\n' + GOOD_JOINT + 'theta_deg = 90\n'
                    '[[joint]]\ntype = "P"\na = 0.0\nalpha_deg = -90\nd = 0.0\n')
    robot = load_dh(path)
    assert robot.name == "two_link" and robot.joint_names == ("q1", "q2")
    rows = [DHRow("R", 0.1, 0.0, 0.2, theta=PI / 2), DHRow("P", 0.0, -PI / 2, 0.0)]
    q = np.array([0.4, 0.3])
    np.testing.assert_allclose(robot.fk(q, "link2"), dh_frames(rows, q, "modified")[-1], atol=1e-15)
    with pytest.raises(DHError, match=r"missing\.toml: cannot read the DH table"):
        load_dh(tmp_path / "missing.toml")


def test_toml_needs_tomllib_or_tomli(tmp_path, monkeypatch):
    path = tmp_path / "t.toml"
    path.write_text('convention = "standard"\n[[joint]]\n' + GOOD_JOINT)
    monkeypatch.setattr(sys, "version_info", (3, 10, 0, "final", 0))
    monkeypatch.setitem(sys.modules, "tomli", None)  # import tomli raises ImportError
    with pytest.raises(MissingDependencyError, match=r"t\.toml: reading TOML on Python 3\.10 needs tomli: pip install tomli$"):
        load_dh(path)


def test_a_mechanism_toml_is_named_as_such(tmp_path):
    path = tmp_path / "four_bar.toml"
    path.write_text('space = "planar"\nground = "g"\n[[joint]]\ntype = "R"\nbetween = ["g", "a"]\n')
    message = (f"{path}: a mechanism description (space, ground, [[joint]] between), not a DH table; read it with "
               "kinetree.mobility.Mechanism.from_toml (on the command line: kinetree dof FILE)")
    for read in (load_dh, kinetree.load):
        with pytest.raises(DHError) as info:
            read(path)
        assert str(info.value) == message
    path.write_text('[[joint]]\ntype = "R"\na = 0.1\nalpha = 0.0\nd = 0.2\n')  # a DH table without its convention
    with pytest.raises(DHError, match="missing key 'convention'"):
        load_dh(path)
