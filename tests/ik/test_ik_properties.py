"""Property tests on hypothesis-generated trees (every joint type, mimic joints, general axes): whatever the
robot, link and start, the returned q is within every limit (floating quaternions unit), only the link's
path moves, and ``converged`` holds exactly when kinetree's FK at q is within the tolerances."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from kinetree import ConfigurationError, ik
from kinetree.joints import JointType
from kinetree.spatial import so3_log
from tests.engine.test_jacobian_trees import SETTINGS, trees


@SETTINGS
@given(trees(max_joints=8), st.integers(0, 2**32 - 1), st.booleans())
def test_limits_hold_and_converged_means_within_tolerance(robot, seed, position_only):
    rng = np.random.default_rng(seed)
    link = robot.link_names[int(rng.integers(1, len(robot.link_names)))]
    T = robot.fk(robot.random_configuration(rng, (3,)), link)
    T[1, :3, 3] += rng.uniform(-3.0, 3.0, 3)  # often out of reach
    q0 = robot.random_configuration(rng)
    try:
        solver = ik.Solver(robot, link, seeds=3, position_only=position_only, max_iterations=60)
    except ConfigurationError as e:  # a link no actuated joint moves
        assert "no actuated joint" in str(e)
        return
    r = solver.solve(T[:, :3, 3] if position_only else T, q0=q0)
    assert np.all(r.q >= robot.lower_limits) and np.all(r.q <= robot.upper_limits)
    for j, c in zip(robot.joints, robot.coordinates):
        if j.nq and j.type is JointType.FLOATING:
            np.testing.assert_allclose(np.linalg.norm(r.q[:, c.start + 3:c.start + 7], axis=1), 1.0, atol=1e-12)
    on_path = set()
    for i in robot.path_to(link):
        joint = robot.joints[i]
        leader = joint
        while leader.mimic is not None:
            leader = robot.joint(leader.mimic.joint)
        if leader.nq:
            s = robot.q_slice(leader.name)
            on_path.update(range(s.start, s.stop))
    off = [k for k in range(robot.nq) if k not in on_path]
    assert np.array_equal(r.q[:, off], np.broadcast_to(q0[off], (3, len(off))))
    Tq = robot.fk(r.q, link, method="reference")
    pe = np.linalg.norm(Tq[:, :3, 3] - T[:, :3, 3], axis=1)
    re = np.array([np.linalg.norm(so3_log(a[:3, :3] @ b[:3, :3].T)) for a, b in zip(T, Tq)])
    scale = 1.0 + float(np.abs(T[:, :3, 3]).max())
    np.testing.assert_allclose(r.position_error, pe, atol=1e-12 * scale)
    within = (pe <= 1e-6 + 1e-12 * scale) & (position_only or (re <= 1e-6 + 1e-9))
    assert np.all(within[r.converged])
    assert not np.any((pe < 1e-6 - 1e-12 * scale) & (position_only or (re < 1e-6 - 1e-9)) & ~r.converged)
