"""Jacobians on generated kinematic trees (issue 12, item 7): branching trees of 1-10 joints of every type
(revolute, continuous, prismatic, fixed, floating, planar), axes along ±x/±y/±z, nearly so or general (given
unnormalised), origins with general rpy and with exact ±π/2 turns (signed permutations), mimic joints of
every one-coordinate type following any one-coordinate joint — a mimic among them, so chains of mimics —
anywhere in the tree; built with ``assemble`` (what the readers build with) or read from URDF text.

For every link, in the three frames, with and without ``point``:
- the analytic Jacobian (the default method, the native core, and ``method="reference"``) against
  ``method="central_difference"``, and compiled against reference;
- ``J v`` against the derivative of ``robot.fk`` along the configuration curve ``q(t)`` of velocity ``v``,
  derived here independently of the library's finite differences (a floating joint's quaternion turned
  about its child axes by a quaternion exponential written here; ω from Ṙ Rᵀ, never a logarithm);
- ``robot.jacobian_derivative(q, v)`` against the derivative of the Jacobian along the same curve;
- a batch of configurations gives, row by row, the single-configuration results (bit for bit compiled).

Tolerances are relative to the size of the configuration (1 m plus the farthest link origin plus |point|).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinetree.engine import velocity_columns
from kinetree.joints import Joint, JointType, Limits, Mimic
from kinetree.model import Robot
from kinetree.model._robot import assemble
from kinetree.spatial import rpy_to_matrix

# derandomized: the same trees every run (a failure is reproducible from the test's name alone)
SETTINGS = settings(deadline=None, max_examples=30, derandomize=True)

FRAMES = ("world", "local_world_aligned", "local")
#: (frame, with a point?): the world Jacobian takes no point; the compiled one-configuration kernel runs
#: only without one, the batched kernel with one
CASES = (("world", False), ("local_world_aligned", False), ("local_world_aligned", True), ("local", False),
         ("local", True))

# relative to the size; over 400 random trees each the worst errors were 4e-11 (the library's central
# differences, h = 6e-6: rounding ε/h), 2e-15 (compiled vs reference), 1e-13 (J v against our five-point
# derivative of FK along q(t)) and 2e-14 (J̇ against the five-point derivative of J)
FD_TOL = 2e-9
COMPILED_TOL = 1e-12
CURVE_TOL = 1e-11
JDOT_TOL = 1e-11

CAN_MIMIC = (JointType.REVOLUTE, JointType.CONTINUOUS, JointType.PRISMATIC)
QUARTER = (0.0, math.pi / 2, -math.pi / 2, math.pi, -math.pi)
ALIGNED = [tuple(s * (k == i) * 1.0 for i in range(3)) for k in range(3) for s in (1.0, -1.0)]


# -- the strategy -------------------------------------------------------------------------------------------

@st.composite
def axes(draw: st.DrawFn) -> tuple[float, float, float]:
    """Along ±x/±y/±z (unit or not), within 1e-12 of one, or general; never normalised here."""
    kind = draw(st.sampled_from(["aligned", "aligned_scaled", "nearly_aligned", "general", "general"]))
    if kind.startswith("aligned"):
        a = np.array(draw(st.sampled_from(ALIGNED)))
        if kind == "aligned_scaled":
            a = a * draw(st.sampled_from([0.25, 2.5, 1e-3, 40.0]))
        return tuple(a)
    if kind == "nearly_aligned":
        a = np.array(draw(st.sampled_from(ALIGNED)))
        return tuple(a + np.array(draw(st.lists(st.sampled_from([0.0, 1e-12, -3e-13]), min_size=3, max_size=3))))
    v = draw(st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 0.05))
    return tuple(v)


@st.composite
def origins(draw: st.DrawFn) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(xyz, rpy): zero, quarter turns (signed permutations: cos(π/2) is 6e-17, not 0), near quarter turns,
    general angles (pitch sometimes at gimbal lock)."""
    xyz = draw(st.sampled_from(["zero", "axis", "general", "general"]))
    if xyz == "zero":
        p = (0.0, 0.0, 0.0)
    elif xyz == "axis":
        p = tuple(np.array(draw(st.sampled_from(ALIGNED))) * draw(st.floats(-1.0, 1.0)))
    else:
        p = tuple(draw(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3)))
    rot = draw(st.sampled_from(["zero", "quarter", "quarter", "near_quarter", "general", "general"]))
    if rot == "zero":
        rpy = (0.0, 0.0, 0.0)
    elif rot == "quarter":
        rpy = tuple(draw(st.lists(st.sampled_from(QUARTER), min_size=3, max_size=3)))
    elif rot == "near_quarter":
        rpy = tuple(a + d for a, d in zip(draw(st.lists(st.sampled_from(QUARTER), min_size=3, max_size=3)),
                                          draw(st.lists(st.sampled_from([0.0, 1e-15, -4e-15, 1e-9]),
                                                        min_size=3, max_size=3))))
    else:
        pitch = st.floats(-math.pi / 2, math.pi / 2) | st.sampled_from([math.pi / 2, -math.pi / 2])
        rpy = (draw(st.floats(-math.pi, math.pi)), draw(pitch), draw(st.floats(-math.pi, math.pi)))
    return p, rpy


def _origin_matrix(xyz, rpy) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = rpy_to_matrix(np.array(rpy)), xyz
    return T


JOINT_TYPES = st.sampled_from([JointType.REVOLUTE, JointType.REVOLUTE, JointType.CONTINUOUS, JointType.PRISMATIC,
                               JointType.PRISMATIC, JointType.FIXED, JointType.FLOATING, JointType.PLANAR])


@st.composite
def tree_specs(draw: st.DrawFn, max_joints: int = 10) -> list[dict]:
    """Joint descriptions of a tree: joint i moves link L{i+1} from a random earlier link (branching)."""
    n = draw(st.integers(1, max_joints))
    specs: list[dict] = []
    for i in range(n):
        kind = draw(JOINT_TYPES)
        if kind is JointType.FLOATING and sum(s["type"] is JointType.FLOATING for s in specs) >= 2:
            kind = JointType.CONTINUOUS  # at most two floating joints: 6 columns each
        xyz, rpy = draw(origins())
        spec = {"name": f"j{i}", "type": kind, "parent": f"L{draw(st.integers(0, i))}", "child": f"L{i + 1}",
                "xyz": xyz, "rpy": rpy, "axis": draw(axes()) if kind.uses_axis else (1.0, 0.0, 0.0),
                "limits": None, "mimic": None}
        if kind is JointType.REVOLUTE:
            lo = draw(st.floats(-3.0, 0.0))
            spec["limits"] = Limits(lo, lo + draw(st.floats(0.0, 4.0)), 10.0, 1.0)
        elif kind is JointType.PRISMATIC:
            lo = draw(st.floats(-1.0, 0.5))
            spec["limits"] = Limits(lo, lo + draw(st.floats(0.0, 1.5)), 10.0, 1.0)
        leaders = [s["name"] for s in specs if s["type"] in CAN_MIMIC]  # earlier joints: no mimic loops
        if kind in CAN_MIMIC and leaders and draw(st.integers(0, 2)) == 0:
            spec["mimic"] = Mimic(draw(st.sampled_from(leaders)),
                                  draw(st.floats(-2.0, 2.0) | st.sampled_from([1.0, -1.0, 0.5])),
                                  draw(st.floats(-1.0, 1.0) | st.just(0.0)))
        specs.append(spec)
    return specs


def _urdf(specs: list[dict], order: list[int]) -> str:
    """The tree as URDF text (numbers as repr: read back exactly), joints in ``order``."""
    def num(*xs):
        return " ".join(repr(float(x)) for x in xs)

    parts = ['<robot name="generated">'] + [f'<link name="L{i}"/>' for i in range(len(specs) + 1)]
    for i in order:
        s = specs[i]
        xml = (f'<joint name="{s["name"]}" type="{s["type"].value}"><parent link="{s["parent"]}"/>'
               f'<child link="{s["child"]}"/><origin xyz="{num(*s["xyz"])}" rpy="{num(*s["rpy"])}"/>')
        if s["type"].uses_axis:
            xml += f'<axis xyz="{num(*s["axis"])}"/>'
        if s["limits"] is not None:
            lim = s["limits"]
            xml += f'<limit lower="{num(lim.lower)}" upper="{num(lim.upper)}" effort="10" velocity="1"/>'
        if s["mimic"] is not None:
            m = s["mimic"]
            xml += f'<mimic joint="{m.joint}" multiplier="{num(m.multiplier)}" offset="{num(m.offset)}"/>'
        parts.append(xml + "</joint>")
    return "".join(parts) + "</robot>"


@st.composite
def trees(draw: st.DrawFn, max_joints: int = 10) -> Robot:
    """A random tree (``tree_specs``), joints given in a random order, built with ``assemble`` (what the readers build with) or
    read from URDF text."""
    specs = draw(tree_specs(max_joints))
    order = draw(st.permutations(range(len(specs))))
    if draw(st.booleans()):
        return Robot.from_urdf(_urdf(specs, order))
    joints = [Joint(s["name"], s["type"], s["parent"], s["child"], _origin_matrix(s["xyz"], s["rpy"]),
                    axis=s["axis"], limits=s["limits"], mimic=s["mimic"]) for s in (specs[i] for i in order)]
    links = [f"L{i}" for i in range(len(specs) + 1)]
    return assemble("generated", [links[0]] + draw(st.permutations(links[1:])), joints)


# -- configurations, velocities and the curve q(t) -----------------------------------------------------------

def _configuration(robot: Robot, rng: np.random.Generator, batch: tuple[int, ...] = ()) -> np.ndarray:
    """Random within limits; continuous angles up to ±8 turns off [−π, π) (argument reduction); floating
    quaternions scaled off the unit sphere (normalised on use)."""
    q = robot.random_configuration(rng, batch)
    for name in robot.joint_names:
        kind, s = robot.joint(name).type, robot.q_slice(name)
        if kind is JointType.CONTINUOUS:
            q[..., s.start] += 2 * math.pi * rng.integers(-8, 9, batch)
        elif kind is JointType.FLOATING:
            q[..., s.start + 3:s.stop] *= rng.uniform(0.2, 5.0, batch + (1,))
    return q


def _columns(robot: Robot) -> dict[str, slice]:
    """Velocity columns by the documented layout: actuated joints in q order, 1/3/6 each."""
    cols, v0 = {}, 0
    for name in robot.joint_names:
        dof = {JointType.PLANAR: 3, JointType.FLOATING: 6}.get(robot.joint(name).type, 1)
        cols[name], v0 = slice(v0, v0 + dof), v0 + dof
    assert v0 == robot.dof
    return cols


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of xyzw quaternions, vector form: (a_w b_v + b_w a_v + a_v × b_v, a_w b_w − a_v·b_v)."""
    av, aw, bv, bw = a[:3], a[3], b[:3], b[3]
    return np.concatenate([aw * bv + bw * av + np.cross(av, bv), [aw * bw - av @ bv]])


def _along(robot: Robot, q: np.ndarray, v: np.ndarray, t: float) -> np.ndarray:
    """q(t) of the motion through q with velocity v: coordinates q + t·v, except a floating joint's
    quaternion, turned about its child frame's axes: quat ⊗ (sin(|ω|t/2) ω/|ω|, cos(|ω|t/2))."""
    out = q.copy()
    cols = _columns(robot)
    for name in robot.joint_names:
        s, c = robot.q_slice(name), cols[name]
        if robot.joint(name).type is JointType.FLOATING:
            out[s.start:s.start + 3] += t * v[c.start:c.start + 3]
            w = v[c.start + 3:c.stop]
            speed = np.linalg.norm(w)
            if speed > 0.0:
                half = 0.5 * speed * t
                d = np.concatenate([math.sin(half) * w / speed, [math.cos(half)]])
                out[s.start + 3:s.stop] = _quat_mul(q[s.start + 3:s.stop], d)
        else:
            out[s] += t * v[c]
    return out


#: five-point central stencil: f'(0) ≈ Σ w_k f(k h) / h, error h⁴ f⁽⁵⁾ / 30
STENCIL = ((-2, 1 / 12), (-1, -8 / 12), (1, 8 / 12), (2, -1 / 12))


def _curve_derivative(f, h: float):
    return sum(w * f(k * h) for k, w in STENCIL) / h


def _size(robot: Robot, q: np.ndarray, point: np.ndarray) -> float:
    """1 m + the farthest link origin + |point|: the lengths a Jacobian's linear rows are made of."""
    T = robot.fk(q, method="reference")
    return 1.0 + float(np.max(np.linalg.norm(T[..., :3, 3], axis=-1))) + float(np.linalg.norm(point))


def _leaders_gain(robot: Robot) -> float:
    """The largest |multiplier| of a resolved mimic chain (at least 1): derivatives scale with its powers."""
    return max([1.0] + [abs(c.multiplier) for c in robot.coordinates])


def _speed(robot: Robot, v: np.ndarray) -> float:
    """1 + Σ|v| times the largest mimic gain: how fast the motion turns and slides (rad/s or m/s per m)."""
    return 1.0 + float(np.abs(v).sum()) * _leaders_gain(robot)


def _assert_close(actual, desired, atol: float, what: str) -> None:
    err = float(np.max(np.abs(np.asarray(actual) - np.asarray(desired)), initial=0.0))
    assert err <= atol, f"{what}: max error {err:.3g} > {atol:.3g}"


# -- the tests ----------------------------------------------------------------------------------------------

@SETTINGS
@given(trees(), st.integers(0, 2**32 - 1))
def test_analytic_jacobians_match_central_differences(robot, seed):
    rng = np.random.default_rng(seed)
    q = _configuration(robot, rng)
    point = rng.uniform(-1.0, 1.0, 3)
    size = _size(robot, q, point) * _leaders_gain(robot) ** 3
    assert velocity_columns(robot) == _columns(robot)
    for link in robot.link_names:
        for frame, with_point in CASES:
            pt = point if with_point else None
            what = f"{link} {frame}{' point' if with_point else ''}"
            fd = robot.jacobian(q, link, frame=frame, point=pt, method="central_difference")
            ref = robot.jacobian(q, link, frame=frame, point=pt, method="reference")
            auto = robot.jacobian(q, link, frame=frame, point=pt)
            assert ref.shape == auto.shape == fd.shape == (6, robot.dof)
            _assert_close(ref, fd, FD_TOL * size, f"reference vs central difference, {what}")
            _assert_close(auto, ref, COMPILED_TOL * size, f"default (compiled) vs reference, {what}")


def _motion(robot: Robot, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    """(q, a velocity v, a point in the link frame, the speed v gives the farthest point, the curve step h)."""
    rng = np.random.default_rng(seed)
    q = _configuration(robot, rng)
    v = rng.uniform(-1.0, 1.0, robot.dof)
    point = rng.uniform(-1.0, 1.0, 3)
    speed = _speed(robot, v)
    return q, v, point, speed, 2e-3 / speed


@SETTINGS
@given(trees(), st.integers(0, 2**32 - 1))
def test_jacobian_times_velocity_is_the_derivative_of_fk_along_the_motion(robot, seed):
    q, v, point, speed, h = _motion(robot, seed)
    T = robot.fk(q, method="reference")
    dT = _curve_derivative(lambda t: robot.fk(_along(robot, q, v, t), method="reference"), h)
    size = _size(robot, q, point) * speed
    for i, link in enumerate(robot.link_names):
        R, p, Rd, pd = T[i, :3, :3], T[i, :3, 3], dT[i, :3, :3], dT[i, :3, 3]
        W = Rd @ R.T
        W = (W - W.T) / 2  # Ṙ Rᵀ = [ω]×
        omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
        for frame, with_point in CASES:
            pt = point if with_point else np.zeros(3)
            p_point, v_point = R @ pt + p, Rd @ pt + pd
            expected = {"world": np.concatenate([pd - np.cross(omega, p), omega]),
                        "local_world_aligned": np.concatenate([v_point, omega]),
                        "local": np.concatenate([R.T @ v_point, R.T @ omega])}[frame]
            assert p_point.shape == (3,)
            for method in ("auto", "reference"):
                J = robot.jacobian(q, link, frame=frame, point=pt if with_point else None, method=method)
                _assert_close(J @ v, expected, CURVE_TOL * size, f"J v, {link} {frame} {method} point={with_point}")


@SETTINGS
@given(trees(), st.integers(0, 2**32 - 1))
def test_jacobian_derivative_is_the_derivative_of_the_jacobian_along_the_motion(robot, seed):
    q, v, point, speed, h = _motion(robot, seed)
    curve = np.stack([_along(robot, q, v, k * h) for k, _ in STENCIL])
    size = _size(robot, q, point) * speed
    for link in robot.link_names:
        for frame, with_point in CASES:
            pt = point if with_point else None
            Jd = robot.jacobian_derivative(q, v, link, frame=frame, point=pt)
            Js = robot.jacobian(curve, link, frame=frame, point=pt, method="reference")
            fd = sum(w * Js[n] for n, (_, w) in enumerate(STENCIL)) / h
            assert Jd.shape == (6, robot.dof)
            _assert_close(Jd, fd, JDOT_TOL * size, f"J̇, {link} {frame} point={with_point}")


@settings(SETTINGS, max_examples=20)
@given(trees(), st.integers(0, 2**32 - 1), st.sampled_from([(1,), (5,), (2, 3)]))
def test_a_batch_gives_each_row_its_single_configuration_result(robot, seed, batch):
    rng = np.random.default_rng(seed)
    qs = _configuration(robot, rng, batch)
    vs = rng.uniform(-1.0, 1.0, batch + (robot.dof,))
    points = rng.uniform(-1.0, 1.0, batch + (3,))
    size = max(_size(robot, qs[b], points[b]) for b in np.ndindex(*batch))
    for link in robot.link_names:
        numpy_too = link == robot.link_names[-1]  # the numpy paths (finite differences, J̇) for one link
        for frame, with_point in CASES:
            pts = points if with_point else None
            fast = robot.jacobian(qs, link, frame=frame, point=pts, method="fast")
            ref = robot.jacobian(qs, link, frame=frame, point=pts, method="reference")
            if numpy_too:
                fd = robot.jacobian(qs, link, frame=frame, point=pts, method="central_difference")
                jd = robot.jacobian_derivative(qs, vs, link, frame=frame, point=pts)
            shared = None if not with_point else points.reshape(-1, 3)[0]  # one point for every row
            if with_point:
                one_point = robot.jacobian(qs, link, frame=frame, point=shared, method="fast")
            for b in np.ndindex(*batch):
                pt = None if not with_point else points[b]
                what = f"{link} {frame} point={with_point} row {b}"
                single = robot.jacobian(qs[b], link, frame=frame, point=pt, method="fast")
                assert np.array_equal(fast[b], single), f"compiled batch vs single, {what}"
                if with_point:
                    alone = robot.jacobian(qs[b], link, frame=frame, point=shared, method="fast")
                    assert np.array_equal(one_point[b], alone), f"compiled shared point, {what}"
                _assert_close(ref[b], robot.jacobian(qs[b], link, frame=frame, point=pt, method="reference"),
                              1e-14 * size, f"reference batch vs single, {what}")
                if not numpy_too:
                    continue
                _assert_close(fd[b], robot.jacobian(qs[b], link, frame=frame, point=pt, method="central_difference"),
                              1e-9 * size, f"central difference batch vs single, {what}")
                _assert_close(jd[b], robot.jacobian_derivative(qs[b], vs[b], link, frame=frame, point=pt),
                              1e-14 * size * (1 + np.abs(vs[b]).sum()), f"J̇ batch vs single, {what}")




def test_the_strategy_covers_every_joint_type_mimic_chains_and_quarter_turns():
    """The generator reaches what the tests claim (asserted over a fixed sample of its trees)."""
    seen: dict[str, int] = {}

    def saw(key: str) -> None:
        seen[key] = seen.get(key, 0) + 1

    @settings(SETTINGS, max_examples=100)
    @given(trees())
    def sample(robot):
        saw("urdf" if robot.source is not None else "from_joints")
        if any(len(robot.children(link)) > 1 for link in robot.link_names):
            saw("branching")
        for joint in robot.joints:
            saw(joint.type.value)
            axis = np.asarray(joint.axis)
            if joint.type.uses_axis:
                saw("aligned_axis" if np.count_nonzero(axis) == 1 else "general_axis")
            R = joint.T_parent_joint[:3, :3]
            if np.all(np.isin(np.round(R, 12), (-1.0, 0.0, 1.0))) and not np.array_equal(R, np.eye(3)):
                saw("signed_permutation_origin")
            if joint.mimic is not None:
                saw(f"{joint.type.value}_mimic")
                leader = robot.joint(joint.mimic.joint)
                if leader.mimic is not None:
                    saw("mimic_of_mimic")
                if leader.type is not joint.type:
                    saw("mimic_of_another_type")
                if robot.joints.index(leader) > robot.joints.index(joint):
                    saw("leader_after_follower")

    sample()
    for key in ("urdf", "from_joints", "branching", "revolute", "continuous", "prismatic", "fixed", "floating",
                "planar", "aligned_axis", "general_axis", "signed_permutation_origin", "revolute_mimic",
                "continuous_mimic", "prismatic_mimic", "mimic_of_mimic", "mimic_of_another_type",
                "leader_after_follower"):
        assert seen.get(key, 0) > 0, f"the strategy never generated {key}: {seen}"


pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")
