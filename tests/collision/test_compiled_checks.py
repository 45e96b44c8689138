"""The compiled batch checks (kinetree._collide: coal's C++ narrow phase behind bounding spheres and boxes)
against the checks pair by pair through coal's Python bindings: the same answer for every configuration, with
and without padding, alone or in any batch, on any number of threads."""

from __future__ import annotations

import numpy as np
import pytest

from kinetree.collision import Checker, Scene
from tests.collision._oracle import ROBOTS, SHARE, _load_kinetree
from tests.collision.test_inputs import MOVEIT

PANDA = ROBOTS / "panda_description"


def test_the_compiled_checks_are_built():
    """Installed with coal (the collision extra), the compiled module loads: its library is found."""
    from kinetree import _collide

    assert _collide.CHUNK > 0


@pytest.mark.parametrize("padding", [0.0, 0.02])
def test_compiled_and_python_checks_agree(padding):
    robot = _load_kinetree(PANDA / "urdf/panda.urdf")
    T = np.eye(4)
    T[:3, 3] = (0.45, -0.35, 0.55)
    scene = Scene.from_moveit(MOVEIT / "cage_panda_scene.yaml").with_sphere("ball", 0.08, T).with_capsule(
        "bar", 0.03, 0.6, T)
    checker = Checker(robot, srdf=PANDA / "srdf/panda.srdf", scene=scene, package_roots=[SHARE], padding=padding)
    assert checker._compiled() is not None
    Q = robot.random_configuration(np.random.default_rng(11), (400,))
    compiled = checker.in_collision(Q)
    poses, batch = checker._poses(Q)
    python = checker._in_collision_python(poses, batch)
    assert np.array_equal(compiled, python) and 0.05 < compiled.mean() < 0.95
    for b in (0, 17, 399):
        assert checker.in_collision(Q[b]) == compiled[b]
    assert np.array_equal(checker.in_collision(Q[::-1]), compiled[::-1])
    assert np.array_equal(checker.in_collision(Q.reshape(20, 20, -1)), compiled.reshape(20, 20))


def test_every_pairs_answer_compiled_and_python():
    from kinetree.collision._srdf_write import _hits, _hits_python

    robot = _load_kinetree(PANDA / "urdf/panda.urdf")
    checker = Checker(robot, package_roots=[SHARE])  # no SRDF: adjacent links collide often
    Q = robot.random_configuration(np.random.default_rng(5), (150,))
    compiled = _hits(checker, Q)
    assert compiled.shape == (150, len(checker.pairs)) and 0 < compiled.mean() < 1
    assert np.array_equal(compiled, _hits_python(checker, Q))
    assert np.array_equal(compiled.any(axis=1), checker.in_collision(Q))


def test_any_number_of_threads_gives_the_same_answers():
    robot = _load_kinetree(PANDA / "urdf/panda.urdf")
    scene = Scene.from_moveit(MOVEIT / "cage_panda_scene.yaml")
    Q = robot.random_configuration(np.random.default_rng(2), (500,))
    answers = [Checker(robot, srdf=PANDA / "srdf/panda.srdf", scene=scene, package_roots=[SHARE],
                       threads=n).in_collision(Q) for n in (1, 2, 3)]
    assert all(np.array_equal(a, answers[0]) for a in answers)
    with pytest.raises(Exception, match="threads must be a positive integer"):
        Checker(robot, threads=0)
