"""The UR5 (example-robot-data's ``ur5_robot.urdf`` with its SRDF) planned into an open box on a table: the
path checked by the Pinocchio + coal oracle along every segment, finer than the planner looks."""

from __future__ import annotations

import numpy as np

from kinetree.collision import Checker, Scene
from kinetree.planning import plan
from tests.collision._oracle import ROBOTS, SHARE, Oracle, _load_kinetree, coal
from tests.planning.test_panda_planning import _dense

URDF, SRDF = "ur_description/urdf/ur5_robot.urdf", "ur_description/srdf/ur5.srdf"


def _at(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def test_a_ur5_reaching_into_a_box_on_a_table_is_free_by_the_oracle():
    robot = _load_kinetree(ROBOTS / URDF)
    scene = (Scene().with_box("table", (0.8, 1.2, 0.04), _at(0.6, 0.0, -0.05))
             .with_box("floor", (0.4, 0.5, 0.02), _at(0.55, 0.0, -0.02))
             .with_box("far", (0.02, 0.5, 0.3), _at(0.76, 0.0, 0.14))
             .with_box("near", (0.02, 0.5, 0.12), _at(0.34, 0.0, 0.05))
             .with_box("left", (0.4, 0.02, 0.3), _at(0.55, -0.26, 0.14))
             .with_box("right", (0.4, 0.02, 0.3), _at(0.55, 0.26, 0.14)))
    checker = Checker(robot, srdf=ROBOTS / SRDF, scene=scene, package_roots=[SHARE])
    oracle = Oracle(robot, ROBOTS / URDF, ROBOTS / SRDF,
                    [(o.owner, coal.Box(*o.size), o.T_parent_shape) for o in scene.obstacles])
    rng = np.random.default_rng(4)
    hand = robot.link_index("ee_link")
    ends = []
    while len(ends) < 2:  # a free start anywhere; a free goal with the tool inside the box
        q = rng.uniform(-np.pi, np.pi, (512, 6))
        if len(ends) == 1:
            p = robot.fk(q)[:, hand, :3, 3]
            q = q[np.all((p > (0.42, -0.18, 0.05)) & (p < (0.68, 0.18, 0.25)), axis=1)]
        free = [qi for qi in q if not checker.in_collision(qi) and not oracle.in_collision(qi)]
        if free:
            ends.append(free[0])
    result = plan(checker, *ends, rng=0, time_limit=60)
    assert result.solved, result.reason
    assert np.array_equal(result.path[0], ends[0]) and np.array_equal(result.path[-1], ends[1])
    dense = _dense(result.path, 0.002)
    hits = [k for k, q in enumerate(dense) if oracle.in_collision(q)]
    assert not hits, f"{len(hits)} of {len(dense)} configurations along the path collide"
