"""The robot against a scene of boxes, cylinders, spheres and capsules around the Panda and the UR5, against
Pinocchio + coal (obstacles on the universe joint, paired with every robot geometry): fixed scenes and
hypothesis-generated ones, random in-limit configurations; a disagreement only within 1e-4 m of contact."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinetree.collision import Checker, Scene
from kinetree.spatial import homogeneous, quat_xyzw_to_matrix
from tests.collision._oracle import ROBOTS, SHARE, Oracle, _load_kinetree, coal

ROBOT_FILES = {"panda": ("panda_description/urdf/panda.urdf", "panda_description/srdf/panda.srdf"),
               "ur5": ("ur_description/urdf/ur5_robot.urdf", "ur_description/srdf/ur5.srdf")}


def _rotation(u: np.ndarray) -> np.ndarray:
    """A rotation from three numbers in [0, 1) (Shoemake's uniform quaternion)."""
    a, b, c = u
    return quat_xyzw_to_matrix([np.sqrt(1 - a) * np.sin(2 * np.pi * b), np.sqrt(1 - a) * np.cos(2 * np.pi * b),
                                np.sqrt(a) * np.sin(2 * np.pi * c), np.sqrt(a) * np.cos(2 * np.pi * c)])


def _scene(specs) -> tuple[Scene, list]:
    scene, obstacles = Scene(), []
    for k, (kind, sizes, position, u) in enumerate(specs):
        T = homogeneous(_rotation(np.asarray(u)), np.asarray(position))
        name = f"{kind}{k}"
        if kind == "box":
            scene, shape = scene.with_box(name, sizes, T), coal.Box(*sizes)
        elif kind == "sphere":
            scene, shape = scene.with_sphere(name, sizes[0], T), coal.Sphere(sizes[0])
        elif kind == "cylinder":
            scene, shape = scene.with_cylinder(name, sizes[0], sizes[1], T), coal.Cylinder(sizes[0], sizes[1])
        else:
            scene, shape = scene.with_capsule(name, sizes[0], sizes[1], T), coal.Capsule(sizes[0], sizes[1])
        obstacles.append((name, shape, T))
    return scene, obstacles


def _compare(name: str, specs, n: int, seed: int) -> float:
    urdf, srdf = (ROBOTS / f for f in ROBOT_FILES[name])
    robot = _load_kinetree(urdf)
    scene, obstacles = _scene(specs)
    checker = Checker(robot, srdf=srdf, scene=scene, package_roots=[SHARE])
    oracle = Oracle(robot, urdf, srdf, obstacles)
    assert len(checker.pairs) == len(oracle.geom.collisionPairs)
    Q = robot.random_configuration(np.random.default_rng(seed), (n,))
    ours = checker.in_collision(Q)
    theirs = np.array([oracle.in_collision(q) for q in Q])
    for b in np.flatnonzero(ours != theirs):
        d, pair = checker.distance(Q[b])
        assert abs(d) < 1e-4, f"q[{b}]: kinetree {ours[b]}, Pinocchio {theirs[b]}, nearest {pair} at {d} m"
    return float(theirs.mean())


TABLE = [("box", (1.2, 1.2, 0.04), (0.3, 0.0, -0.03), (0, 0, 0)),
         ("box", (0.3, 0.4, 0.5), (0.55, 0.2, 0.25), (0.2, 0.1, 0.7)),
         ("cylinder", (0.06, 0.8), (0.0, -0.45, 0.4), (0.5, 0.3, 0.1)),
         ("sphere", (0.15,), (0.3, 0.3, 0.7), (0, 0, 0)),
         ("capsule", (0.05, 0.5), (-0.4, 0.1, 0.5), (0.9, 0.6, 0.2))]


@pytest.mark.parametrize("name", list(ROBOT_FILES))
def test_a_table_scene_matches_pinocchio(name):
    assert 0.05 < _compare(name, TABLE, 60, 3) < 0.98  # free and colliding configurations both met


_unit = st.floats(0.0, 0.999)
_spec = st.tuples(st.sampled_from(["box", "sphere", "cylinder", "capsule"]),
                  st.tuples(*[st.floats(0.02, 0.5)] * 3),
                  st.tuples(st.floats(-0.8, 0.8), st.floats(-0.8, 0.8), st.floats(-0.2, 1.1)),
                  st.tuples(_unit, _unit, _unit))


@settings(max_examples=12, deadline=None)
@given(specs=st.lists(_spec, min_size=1, max_size=5), name=st.sampled_from(list(ROBOT_FILES)),
       seed=st.integers(0, 2**16))
def test_generated_primitive_scenes_match_pinocchio(specs, name, seed):
    _compare(name, [(k, s if k == "box" else s[:1] if k == "sphere" else s[:2], p, u) for k, s, p, u in specs],
             12, seed)
