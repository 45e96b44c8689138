"""Collision checking on a robot written here: a two-link arm of boxes among a wall and a post.

One configuration and a batch, which pairs touch and how far the arm is from contact, and a planar 3R
chain among polygons; the script checks the answers it can derive by hand and exits non-zero otherwise.
Needs the collision extra (pip install "kinetree[collision]"); without it, it says so and exits 0.
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

import kinetree
from kinetree.collision import Checker, PlanarChecker, Scene
from kinetree.planar import PlanarChain

URDF = """<robot name="box_arm">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="upper"><collision><origin xyz="0.5 0 0"/><geometry><box size="0.8 0.08 0.08"/></geometry></collision></link>
  <link name="fore"><collision><origin xyz="0.3 0 0" rpy="0 1.5707963267948966 0"/>
    <geometry><cylinder radius="0.04" length="0.6"/></geometry>
    </collision></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="1 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>
</robot>
"""

try:
    import coal  # noqa: F401 - only: is the collision extra installed?
except ImportError:
    print('this example needs coal: pip install "kinetree[collision]"')
    sys.exit(0)

with tempfile.TemporaryDirectory() as tmp:
    path = Path(tmp) / "box_arm.urdf"
    path.write_text(URDF)
    robot = kinetree.load(path)

wall = np.eye(4)
wall[:3, 3] = (1.5, 0.0, 0.1)  # a wall across x = 1.45 … 1.55
post = np.eye(4)
post[:3, 3] = (0.0, 1.2, 0.3)
scene = Scene().with_box("wall", (0.1, 3.0, 1.0), wall).with_cylinder("post", 0.1, 0.6, post)
checker = Checker(robot, scene=scene)
print(checker)

stretched = np.array([0.0, 0.0])  # the forearm reaches x = 1.6: through the wall
print("stretched:", checker.in_collision(stretched), checker.colliding_pairs(stretched))
assert checker.colliding_pairs(stretched) == [("fore", "wall")]
folded = np.array([0.0, 2.0])
distance, pair = checker.distance(folded)
print(f"folded: free, {distance:.3f} m from {pair}")
assert not checker.in_collision(folded) and pair == ("base", "upper")
assert abs(distance - 0.01) < 1e-9  # the base's top at z = 0.05, the upper box's bottom at 0.1 − 0.04

Q = robot.random_configuration(np.random.default_rng(0), (10_000,))
hits = checker.in_collision(Q)  # one call, every configuration, on every idle core
print(f"{hits.mean():.1%} of 10,000 random configurations collide")
assert all(checker.in_collision(Q[b]) == hits[b] for b in range(20))

fast = Checker(robot, scene=scene, method="spheres")  # sphere covers: may say collision early, never free early
rough = fast.in_collision(Q)
print(f"spheres: {rough.mean():.1%} collide; free by the spheres but not exactly: {int(np.sum(hits & ~rough))}")
assert not np.any(hits & ~rough)

arm = PlanarChain.from_structure("RRR", [1.0, 0.8, 0.4])  # the lecture's planar arm among two polygons
planar = PlanarChecker(arm, [[(1.5, -1.0), (2.0, -1.0), (2.0, 1.0), (1.5, 1.0)], [(-1, 1), (-0.5, 1), (-0.7, 2)]])
print("planar 3R stretched:", planar.colliding_links([0.0, 0.0, 0.0]))
assert planar.colliding_links([0.0, 0.0, 0.0]) == [(1, 0), (2, 0)]
print("planar 3R up:", planar.in_collision([np.pi / 2, 0.0, 0.0]))
