"""The three Jacobian frames (and point=) against finite differences of FK, on the bundled robots and a
tree with every joint type and mimic joints; batches, out=, and errors that name the choices."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError, NameNotFoundError
from kinetree.engine import JacobianFrame, velocity_columns
from kinetree.model import Robot
from kinetree.spatial import so3_log
from tests.engine._robots import robot_all_types


def _velocity_fd(robot, q, link, dq, point, h=1e-6):
    """(ṗ of ``point`` (link frame) in base axes, ω in base axes) for a q velocity ``dq``: central differences."""
    T0, T1, T = robot.fk(q - h * dq, link), robot.fk(q + h * dq, link), robot.fk(q, link)
    omega = (so3_log(T1[:3, :3] @ T[:3, :3].T) - so3_log(T0[:3, :3] @ T[:3, :3].T)) / (2 * h)
    p0, p1 = T0[:3, :3] @ point + T0[:3, 3], T1[:3, :3] @ point + T1[:3, 3]
    return (p1 - p0) / (2 * h), omega, T


def _check(robot, link, seed, point=np.zeros(3)):
    q = robot.random_configuration(np.random.default_rng(seed))
    lwa = robot.jacobian(q, link, point=point)
    local = robot.jacobian(q, link, frame="local", point=point)
    world = robot.jacobian(q, link, frame=JacobianFrame.WORLD)
    cols = velocity_columns(robot)
    for name in robot.joint_names:
        if robot.joint(name).type.nq != 1:
            continue
        dq = np.zeros(robot.nq)
        dq[robot.q_slice(name)] = 1.0
        pdot, omega, T = _velocity_fd(robot, q, link, dq, point)
        k = cols[name].start
        np.testing.assert_allclose(lwa[:, k], np.concatenate([pdot, omega]), atol=1e-7)
        np.testing.assert_allclose(local[:, k], np.concatenate([T[:3, :3].T @ pdot, T[:3, :3].T @ omega]), atol=1e-7)
        p = T[:3, :3] @ point + T[:3, 3]  # the world twist: the velocity of the point at the base origin
        np.testing.assert_allclose(world[:, k], np.concatenate([pdot - np.cross(omega, p), omega]), atol=1e-7)


@pytest.mark.parametrize("name", ["planar_3r", "lecture_chain", "scara", "urdf_exercise"])
def test_bundled(name):
    robot = kinetree.load(name)
    for seed, link in enumerate(robot.link_names[1:]):
        _check(robot, link, seed)
    _check(robot, robot.link_names[-1], 9, point=np.array([0.1, -0.2, 0.3]))


def test_every_joint_type_and_mimic():
    robot = robot_all_types()
    for seed, link in enumerate(("l4", "l6", "l7")):
        _check(robot, link, seed, point=np.array([0.05, 0.1, -0.2]))


def test_frames_are_related_by_adjoints_batched_and_out():
    robot = kinetree.load("lecture_chain")
    q = robot.random_configuration(np.random.default_rng(5), (4, 3))
    world, lwa = robot.jacobian(q, "flange", frame="world"), robot.jacobian(q, "flange")
    local = robot.jacobian(q, "flange", frame="local")
    T = robot.fk(q, "flange")
    R, p = T[..., :3, :3], T[..., :3, 3]
    assert world.shape == (4, 3, 6, robot.dof)
    np.testing.assert_allclose(lwa[..., :3, :], world[..., :3, :] + np.cross(world[..., 3:, :], p[..., :, None],
                                                                               axis=-2), atol=1e-14)
    np.testing.assert_allclose(local[..., :3, :], np.swapaxes(R, -1, -2) @ lwa[..., :3, :], atol=1e-14)
    np.testing.assert_allclose(local[..., 3:, :], np.swapaxes(R, -1, -2) @ lwa[..., 3:, :], atol=1e-14)
    out = np.empty(world.shape)
    assert robot.jacobian(q, "flange", frame="local", out=out) is out and np.array_equal(out, local)
    points = np.random.default_rng(6).uniform(-1, 1, (4, 3, 3))  # a point per configuration
    J = robot.jacobian(q, "flange", point=points)
    np.testing.assert_allclose(J[1, 2], robot.jacobian(q[1, 2], "flange", point=points[1, 2]), atol=1e-14)


def test_errors_name_the_choices():
    robot = kinetree.load("scara")
    q = robot.neutral_configuration()
    with pytest.raises(ConfigurationError, match="'world', 'local', 'local_world_aligned'"):
        robot.jacobian(q, "tool", frame="body")
    with pytest.raises(NameNotFoundError, match="tool"):
        robot.jacobian(q, "no_such_link")
    with pytest.raises(ConfigurationError, match="nq = 4"):
        robot.jacobian(q[:3], "tool")
    with pytest.raises(ConfigurationError, match=r"point must be .* shape \(3,\)"):
        robot.jacobian(q, "tool", point=[1.0, 2.0])
    with pytest.raises(ConfigurationError, match="does not broadcast"):
        robot.jacobian(np.zeros((2, 4)), "tool", point=np.zeros((3, 3)))
    with pytest.raises(ConfigurationError, match="'world' Jacobian is the twist at the base origin"):
        robot.jacobian(q, "tool", frame="world", point=[0, 0, 0])
    with pytest.raises(ConfigurationError, match="out must be"):
        robot.jacobian(q, "tool", out=np.empty((6, 3)))


def test_compiled_equals_reference_every_joint_type_and_bad_rows():
    robot = robot_all_types()  # floating, planar (general normal), general axes, mimic
    q = robot.random_configuration(np.random.default_rng(8), (40,))
    q[5, 3:7] *= 1e-160  # an extreme quaternion: that row by the reference
    points = np.random.default_rng(9).uniform(-1, 1, (40, 3))
    for frame in ("world", "local", "local_world_aligned"):
        for link in ("cart", "l4", "l6", "l7"):
            pt = None if frame == "world" else points
            fast = robot.jacobian(q, link, frame=frame, point=pt, method="fast")
            ref = robot.jacobian(q, link, frame=frame, point=pt, method="reference")
            np.testing.assert_allclose(fast, ref, atol=1e-12, rtol=0)
    bad = q.copy()
    bad[3, 0] = np.nan
    with pytest.raises(ConfigurationError, match="non-finite"):
        robot.jacobian(bad, "l6", method="fast")
    engine = kinetree.compile(robot)
    with pytest.raises(ConfigurationError, match="a Jacobian is of one link"):
        engine.jacobian(q)
    one = kinetree.compile(robot, "l6")
    assert np.array_equal(one.jacobian(q[0], "local"), robot.jacobian(q[0], "l6", frame="local"))


@pytest.mark.parametrize("frame", ["world", "local", "local_world_aligned"])
def test_central_difference_matches_the_analytic_jacobian(frame):
    from tests.conftest import CORPUS, corpus_id

    robots = [robot_all_types(), kinetree.load("lecture_chain")] + [
        kinetree.load(p) for p in CORPUS if corpus_id(p) in ("panda_description/urdf/panda.urdf",
                                                              "baxter_description/urdf/baxter.urdf")]
    for robot in robots:  # floating and planar joints, general axes, mimic joints
        q = robot.random_configuration(np.random.default_rng(10), (3,))
        point = None if frame == "world" else np.array([0.1, -0.05, 0.2])
        for link in robot.link_names[-3:]:
            fd = robot.jacobian(q, link, frame=frame, point=point, method="central_difference")
            exact = robot.jacobian(q, link, frame=frame, point=point, method="reference")
            np.testing.assert_allclose(fd, exact, atol=2e-8, rtol=0, err_msg=f"{robot.name} {link}")


def test_metrics_of_the_planar_3r_arm():

    robot = Robot.from_planar("RRR", (1.0, 0.8, 0.5))
    bent, stretched = np.array([0.3, -0.5, 0.8]), np.zeros(3)
    m = robot.jacobian_metrics(np.stack([bent, stretched]), "flange")
    J = robot.jacobian(bent, "flange")
    assert np.isclose(m.manipulability_translation[0], 0.0) and m.manipulability[0] == 0.0  # fewer than 6 freedoms
    planar = J[[0, 1, 5]]  # (ẋ, ẏ, ω_z): the arm's own 3×3 Jacobian
    np.testing.assert_allclose(np.sqrt(np.linalg.det(planar @ planar.T)), abs(np.linalg.det(planar)), rtol=1e-12)
    assert m.sigma_min[0] > 0.05 and np.isfinite(m.condition[0])
    assert m.sigma_min[1] < 1e-12 and m.condition[1] > 1e12  # stretched: a singularity
    assert robot.singular(stretched, "flange") is True and robot.singular(bent, "flange") is False
    assert robot.singular(np.stack([bent, stretched]), "flange").tolist() == [False, True]
    with pytest.raises(ConfigurationError, match="tol must be"):
        robot.singular(bent, "flange", tol=2)


def test_manipulability_of_a_6r_arm_is_frame_independent():
    robot = kinetree.load("lecture_chain")
    q = robot.random_configuration(np.random.default_rng(12), (5,))
    m = robot.jacobian_metrics(q, "flange")
    for frame in ("world", "local"):
        J = robot.jacobian(q, "flange", frame=frame)
        np.testing.assert_allclose(np.sqrt(np.linalg.det(J @ np.swapaxes(J, -1, -2))), m.manipulability, rtol=1e-9)


def _step(robot, q, v, h):
    """q moved for time h at velocity v (a floating joint's quaternion turned about its child axes)."""

    q = q.copy()
    cols = velocity_columns(robot)
    for name in robot.joint_names:
        joint, s, c = robot.joint(name), robot.q_slice(name), cols[name]
        if joint.type.value == "floating":
            q[s.start:s.start + 3] += h * v[c.start:c.start + 3]
            w = v[c.start + 3:c.stop]
            quat = q[s.start + 3:s.stop] / np.linalg.norm(q[s.start + 3:s.stop])
            angle = np.linalg.norm(w) * h
            axis = w / np.linalg.norm(w)
            d = np.concatenate([np.sin(angle / 2) * axis, [np.cos(angle / 2)]])
            x, y, z, ww = quat
            bx, by, bz, bw = d
            q[s.start + 3:s.stop] = [ww * bx + x * bw + y * bz - z * by, ww * by - x * bz + y * bw + z * bx,
                                     ww * bz + x * by - y * bx + z * bw, ww * bw - x * bx - y * by - z * bz]
        else:
            q[s] += h * v[c]
    return q


@pytest.mark.parametrize("frame", ["world", "local", "local_world_aligned"])
def test_jacobian_derivative_is_the_derivative_along_the_motion(frame):
    for robot in (robot_all_types(), kinetree.load("lecture_chain"), kinetree.load("scara")):
        rng = np.random.default_rng(13)
        q, v = robot.random_configuration(rng), rng.uniform(-1, 1, robot.dof)
        point = None if frame == "world" else np.array([0.1, 0.2, -0.1])
        for link in robot.link_names[-3:]:
            Jd = robot.jacobian_derivative(q, v, link, frame=frame, point=point)
            h = 1e-5
            Jp = robot.jacobian(_step(robot, q, v, h), link, frame=frame, point=point, method="reference")
            Jm = robot.jacobian(_step(robot, q, v, -h), link, frame=frame, point=point, method="reference")
            np.testing.assert_allclose(Jd, (Jp - Jm) / (2 * h), atol=1e-8, err_msg=f"{robot.name} {link}")
    batch = kinetree.load("scara")
    qs = batch.random_configuration(np.random.default_rng(14), (4,))
    vs = np.random.default_rng(15).uniform(-1, 1, (4, batch.dof))
    assert batch.jacobian_derivative(qs, vs, "tool", frame=frame).shape == (4, 6, batch.dof)
    with pytest.raises(ConfigurationError, match="dof = 4"):
        batch.jacobian_derivative(qs, vs[:, :3], "tool")


def test_metrics_of_a_row_do_not_depend_on_the_other_rows():
    robot = kinetree.load("lecture_chain")
    q0, q1 = np.full(robot.nq, 0.3), np.full(robot.nq, 2.5)
    alone = robot.jacobian_metrics(q0, "flange")
    both = robot.jacobian_metrics(np.stack([q0, q1]), "flange")
    for a, b in zip(alone, both):
        np.testing.assert_allclose(b[0], a, rtol=1e-12)
    assert robot.singular(np.stack([q0, q1]), "flange", tol=0.1)[0] == robot.singular(q0, "flange", tol=0.1)
    assert robot.singular(q0, "flange", tol=np.float32(1e-3)) in (True, False)
    m = robot.jacobian_metrics(q0, "flange", method="central_difference")
    np.testing.assert_allclose(m.manipulability, alone.manipulability, rtol=1e-6)


def test_manipulability_is_zero_with_fewer_than_six_moving_joints():
    robot = kinetree.load("lecture_chain")
    q = robot.random_configuration(np.random.default_rng(16), (200,))
    assert np.all(robot.jacobian_metrics(q, "link5").manipulability == 0.0)  # five joints move link5
    assert np.all(robot.jacobian_metrics(q, "flange").manipulability > 0.0)


def test_a_point_batch_bigger_than_q_is_an_error():
    robot = kinetree.load("scara")
    for method in ("reference", "fast", "central_difference"):
        with pytest.raises(ConfigurationError, match="does not broadcast"):
            robot.jacobian(np.zeros(robot.nq), "tool", point=np.ones((5, 3)), method=method)
    with pytest.raises(ConfigurationError, match="does not broadcast"):
        robot.jacobian_derivative(np.zeros(robot.nq), np.zeros(robot.dof), "tool", point=np.ones((5, 3)))


