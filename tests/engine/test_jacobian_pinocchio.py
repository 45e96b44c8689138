"""Jacobians in the three frames against Pinocchio's computeFrameJacobian (WORLD, LOCAL,
LOCAL_WORLD_ALIGNED) on every example-robot-data robot it loads: random q, every link, 1e-12.

Velocity coordinates are mapped by joint name. Pinocchio (mimic=False) gives a mimic joint its own column;
kinetree adds ``multiplier ×`` that column to its leader's. Robots with planar or floating joints are left
out: their velocity coordinates differ by convention (docs/conventions.md; Pinocchio's planar joint also
ignores its axis), and there are none in the corpus (asserted).
"""

from __future__ import annotations

import zlib

import numpy as np
import pytest

from kinetree.joints import JointType
from tests.conftest import CORPUS, corpus_id
from tests.fk.test_pinocchio_corpus import NOT_A_ROBOT, _load_kinetree, _pin_q

pin = pytest.importorskip("pinocchio")

TOL = 1e-12
FRAMES = {"world": "WORLD", "local": "LOCAL", "local_world_aligned": "LOCAL_WORLD_ALIGNED"}


def _columns(model, robot) -> np.ndarray:
    """``M (model.nv, robot.dof)``: kinetree's Jacobian = Pinocchio's @ M."""
    from kinetree.engine import velocity_columns

    cols = velocity_columns(robot)
    M = np.zeros((model.nv, robot.dof))
    for joint, c in zip(robot.joints, robot.coordinates):
        if joint.type is JointType.FIXED:
            continue
        leader = joint
        while leader.mimic is not None:
            leader = robot.joint(leader.mimic.joint)
        jm = model.joints[model.getJointId(joint.name)]
        col = cols[leader.name]
        for k in range(jm.nv):
            M[jm.idx_v + k, col.start + k] += c.multiplier
    return M


@pytest.mark.parametrize("method", ["fast", "reference"])
@pytest.mark.parametrize("path", [p for p in CORPUS if corpus_id(p) not in NOT_A_ROBOT], ids=corpus_id)
def test_jacobians_match_pinocchio(path, method):
    robot = _load_kinetree(path)
    assert not any(j.type in (JointType.PLANAR, JointType.FLOATING) for j in robot.joints)
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    M = _columns(model, robot)
    rng = np.random.default_rng(zlib.crc32(corpus_id(path).encode()))
    frame_ids = [model.getFrameId(name, pin.BODY) for name in robot.link_names]
    worst = 0.0
    for q in robot.random_configuration(rng, (2,)):
        q_pin = _pin_q(model, robot, q)
        for name, fid in zip(robot.link_names, frame_ids):
            for frame, ref in FRAMES.items():
                J_pin = pin.computeFrameJacobian(model, data, q_pin, fid, getattr(pin.ReferenceFrame, ref)) @ M
                J = robot.jacobian(q, name, frame=frame, method=method)
                worst = max(worst, float(np.max(np.abs(J - J_pin), initial=0.0)))
    assert worst <= TOL, f"{corpus_id(path)}: max |J_kinetree − J_pinocchio| = {worst:.3g}"
