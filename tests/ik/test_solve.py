"""Numeric IK: random reachable targets solved (errors checked by FK), limits never left, unreachable
targets reported as such, trees/mimic/floating/continuous joints, reproducibility, and the errors."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree import ConfigurationError, NameNotFoundError, ik
from kinetree.spatial import so3_log
from tests.conftest import CORPUS, corpus_id
from tests.engine._robots import robot_all_types, robot_general_axes_and_mimic


def _corpus(cid):
    return kinetree.load(next(p for p in CORPUS if corpus_id(p) == cid))


def _fk_errors(robot, q, link, T):
    Tq = robot.fk(q, link)
    pe = np.linalg.norm(Tq[..., :3, 3] - T[..., :3, 3], axis=-1)
    R = T[..., :3, :3] @ np.swapaxes(Tq[..., :3, :3], -1, -2)
    re = np.array([np.linalg.norm(so3_log(x)) for x in R.reshape(-1, 3, 3)]).reshape(pe.shape)
    return pe, re


def _within_limits(robot, q):
    return bool(np.all(q >= robot.lower_limits) and np.all(q <= robot.upper_limits))


@pytest.mark.parametrize(("cid", "link"), [("panda_description/urdf/panda.urdf", "panda_hand"),
                                           ("ur_description/urdf/ur5_robot.urdf", "tool0")])
def test_reachable_full_poses(cid, link):
    robot = _corpus(cid)
    T = robot.fk(robot.random_configuration(np.random.default_rng(4), (200,)), link)
    r = ik.solve(robot, T, link, seeds=16)
    assert r.converged.mean() >= 0.99, r
    pe, re = _fk_errors(robot, r.q, link, T)
    assert np.all(pe[r.converged] <= 1e-6 * (1 + 1e-6)) and np.all(re[r.converged] <= 1e-6 * (1 + 1e-6))
    np.testing.assert_allclose(pe, r.position_error, atol=1e-12)  # the reported errors are the true ones
    np.testing.assert_allclose(re, r.rotation_error, atol=1e-9)
    assert _within_limits(robot, r.q)
    assert r.q.shape == (200, robot.nq) and r.seed.max() < 16 and np.all(r.iterations >= 0)


@pytest.mark.parametrize(("name", "position_only"), [("lecture_chain", False), ("scara", True),
                                                      ("planar_3r", False), ("urdf_exercise", True)])
def test_bundled_robots(name, position_only):
    robot = kinetree.load(name)
    link = robot.link_names[-1]
    T = robot.fk(robot.random_configuration(np.random.default_rng(2), (50,)), link)
    target = T[:, :3, 3] if position_only else T
    r = ik.solve(robot, target, link, position_only=position_only, seeds=16)
    assert r.converged.mean() >= 0.98, r
    pe, re = _fk_errors(robot, r.q, link, T)
    assert np.all(pe[r.converged] <= 1.000001e-6)
    if not position_only:
        assert np.all(re[r.converged] <= 1.000001e-6)
    assert _within_limits(robot, r.q)


def test_unreachable_target_is_reported_with_its_best_residual():
    robot = _corpus("ur_description/urdf/ur5_robot.urdf")
    far = np.array([[3.0, 0.0, 0.5], [0.0, -4.0, 0.0]])
    r = ik.solve(robot, far, "tool0", position_only=True, seeds=4)
    assert not r.converged.any()
    reach = np.linalg.norm(robot.fk(robot.random_configuration(np.random.default_rng(0), (20000,)), "tool0")[:, :3, 3],
                           axis=1).max()
    assert np.all(r.position_error >= np.linalg.norm(far, axis=1) - reach - 1e-3)
    assert np.all(r.position_error <= np.linalg.norm(far, axis=1) - reach + 0.2)  # the arm stretched towards it
    pe, _ = _fk_errors(robot, r.q, "tool0", np.broadcast_to(np.eye(4), (2, 4, 4)).copy() + 0)
    assert _within_limits(robot, r.q)


def test_tree_mimic_and_untouched_joints():
    robot = robot_general_axes_and_mimic()
    q0 = robot.random_configuration(np.random.default_rng(1))
    T = robot.fk(robot.random_configuration(np.random.default_rng(3), (30,)), "l4")
    r = ik.solve(robot, T[:, :3, 3], "l4", position_only=True, q0=q0, seeds=8)
    assert r.converged.mean() >= 0.9
    pe, _ = _fk_errors(robot, r.q, "l4", T)
    assert np.all(pe[r.converged] <= 1.000001e-6)
    moving = {robot.q_slice(n).start for n in ("r_gen", "p_gen", "r_neg", "p_x")}
    others = [k for k in range(robot.nq) if k not in moving]
    assert np.array_equal(r.q[:, others], np.broadcast_to(q0[others], (30, len(others))))
    T8 = robot.fk(robot.random_configuration(np.random.default_rng(5), (30,)), "l8")  # mimic joints on the path
    r8 = ik.solve(robot, T8[:, :3, 3], "l8", position_only=True, seeds=8)
    pe, _ = _fk_errors(robot, r8.q, "l8", T8)
    assert r8.converged.mean() >= 0.9 and np.all(pe[r8.converged] <= 1.000001e-6)


def test_floating_and_planar_joints():
    robot = robot_all_types()
    T = robot.fk(robot.random_configuration(np.random.default_rng(0), (20,)), "l6")
    r = ik.solve(robot, T, "l6", seeds=4)
    assert r.converged.all(), r
    quat = r.q[:, 3:7]
    np.testing.assert_allclose(np.linalg.norm(quat, axis=1), 1.0, atol=1e-12)
    pe, re = _fk_errors(robot, r.q, "l6", T)
    assert pe.max() <= 1.000001e-6 and re.max() <= 1.000001e-6


def test_continuous_joints_wrap_and_limits_hold_for_any_start():
    robot = kinetree.load("lecture_chain")
    link = robot.link_names[-1]
    rng = np.random.default_rng(8)
    T = robot.fk(robot.random_configuration(rng, (40,)), link)
    q0 = robot.random_configuration(rng, (40,))
    r = ik.solve(robot, T, link, q0=q0, seeds=3)
    assert _within_limits(robot, r.q)
    for j, c in zip(robot.joints, robot.coordinates):
        if j.type is kinetree.JointType.CONTINUOUS:
            assert np.all((r.q[:, c.start] > -np.pi) & (r.q[:, c.start] <= np.pi))


def test_reproducible_and_independent_of_threads():
    robot = _corpus("panda_description/urdf/panda.urdf")
    T = robot.fk(robot.random_configuration(np.random.default_rng(6), (64,)), "panda_hand")
    a = ik.solve(robot, T, "panda_hand", threads=1)
    b = ik.solve(robot, T, "panda_hand", threads=2)
    c = ik.solve(robot, T, "panda_hand", rng=0)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.q, c.q) and np.array_equal(a.converged, b.converged)
    d = ik.solve(robot, T, "panda_hand", rng=np.random.default_rng(1))
    assert d.q.shape == a.q.shape
    one = ik.solve(robot, T[5], "panda_hand")
    assert one.q.shape == (robot.nq,) and one.converged.shape == ()


def test_a_target_gets_the_same_bits_alone_or_in_any_batch():
    """Targets run four at a time, one per lane, each lane taking the next target when its own is done:
    a target's result depends on neither its lane nor its neighbours."""
    robot = _corpus("panda_description/urdf/panda.urdf")
    T = robot.fk(robot.random_configuration(np.random.default_rng(9), (23,)), "panda_hand")
    T[4, :3, 3] += 5.0  # unreachable: every seed tried, the lane busy longest
    batch = ik.solve(robot, T, "panda_hand", seeds=6)
    order = np.random.default_rng(2).permutation(len(T))
    shuffled = ik.solve(robot, T[order], "panda_hand", seeds=6)
    for name in ("q", "converged", "position_error", "rotation_error", "iterations", "seed"):
        assert np.array_equal(getattr(shuffled, name), getattr(batch, name)[order]), name
    for k in (0, 4, 22):
        alone = ik.solve(robot, T[k], "panda_hand", seeds=6)
        assert np.array_equal(alone.q, batch.q[k]) and alone.iterations == batch.iterations[k]
    assert not batch.converged[4] and batch.converged[[0, 22]].all()


def test_bad_input_names_the_problem():
    robot = kinetree.load("lecture_chain")
    link = robot.link_names[-1]
    T = robot.fk(robot.neutral_configuration(), link)
    bad = T.copy()
    bad[:3, :3] *= 1.1
    with pytest.raises(ConfigurationError, match="not a rigid transform.*orthonormal"):
        ik.solve(robot, bad, link)
    bad = T.copy()
    bad[0, 3] = np.nan
    with pytest.raises(ConfigurationError, match="not finite"):
        ik.solve(robot, bad, link)
    with pytest.raises(ConfigurationError, match="no actuated joint"):
        ik.solve(robot, T, robot.root_link)
    with pytest.raises(NameNotFoundError, match="flange"):
        ik.solve(robot, T, "flang")
    with pytest.raises(ConfigurationError, match=r"\(\*batch, 4, 4\)"):
        ik.solve(robot, T[:3, 3], link)
    with pytest.raises(ConfigurationError, match=r"\(\*batch, 3\)"):
        ik.solve(robot, T, link, position_only=True)
    with pytest.raises(ConfigurationError, match="seeds"):
        ik.solve(robot, T, link, seeds=0)
    with pytest.raises(ConfigurationError, match="weights"):
        ik.solve(robot, T, link, weights=[1, -1])
    q0 = robot.neutral_configuration()
    lim = next(k for k in range(robot.nq) if np.isfinite(robot.upper_limits[k]))
    q0[lim] = robot.upper_limits[lim] + 0.5
    with pytest.raises(ConfigurationError, match="outside its limits"):
        ik.solve(robot, T, link, q0=q0)


def test_solver_set_up_once_pickles_and_matches_solve():
    import pickle

    robot = kinetree.load("lecture_chain")
    link = robot.link_names[-1]
    T = robot.fk(robot.random_configuration(np.random.default_rng(9), (12,)), link)
    solver = ik.Solver(robot, link, seeds=4)
    again = pickle.loads(pickle.dumps(solver))
    a, b = solver.solve(T), again.solve(T)
    assert np.array_equal(a.q, b.q)
    assert np.array_equal(a.q, ik.solve(robot, T, link, seeds=4).q)
    assert np.array_equal(solver.solve(T[3]).q, a.q[3])  # a target's result does not depend on the batch
    assert "lecture_chain" in repr(solver) and "converged" in repr(a)
    with pytest.raises(AttributeError, match="cannot assign"):  # a frozen dataclass
        solver.seeds = 3
    with pytest.raises(ConfigurationError, match="threads"):
        ik.Solver(robot, link, threads=0)


def test_the_native_problem_refuses_a_rotation_split_from_its_columns():
    """A floating joint's rotation is three columns 0, 1, 2 together: the native record refuses any other
    pattern (its step reads the next two columns after a 0), as it refuses any index out of range."""
    robot = robot_all_types()
    solver = ik.Solver(robot, robot.link_names[-1])
    problem = solver._problem  # the valid record builds
    _, qidx, rot = solver._columns
    start = int(np.flatnonzero(rot == 0)[0])
    st = solver._setup
    lo, hi, wrap = solver._bounds
    args = dict(plan=solver._plan.native, qidx=qidx, lo=lo, hi=hi, wrap=wrap, weights=np.ones(6),
                tol_position=1e-9, tol_rotation=1e-9, max_iterations=10, seeds=1, sample_lo=st["sampling"][0],
                sample_hi=st["sampling"][1], narrow=st["narrow"].astype(np.uint8),
                moving=st["moving_draw"].astype(np.uint8), quaternions=st["quaternions"])
    assert problem is not None and type(problem)(rot_axis=rot, **args) is not None
    for a, r in ((start, 1), (start + 2, 1), (start + 1, 2), (start + 2, -1), (len(rot) - 1, 2)):
        bad = rot.copy()
        bad[a] = r
        assert (bad != rot).any()
        with pytest.raises(ValueError, match="out of range"):
            type(problem)(rot_axis=bad, **args)
