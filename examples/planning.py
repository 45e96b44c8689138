"""Motion planning: the course's planning lab (a planar 5R arm among squares, validity a callable) and, when
example-robot-data is installed, the Panda in the MotionBenchMaker cage and reaching into a shelf (a goal
pose for the hand), every edge proven free against the meshes.

    python examples/planning.py [frames.png]   # with a file name: the shelf path drawn in four frames
"""

import sys
from pathlib import Path

import numpy as np

from kinetree.collision import Checker, PlanarChecker, Scene
from kinetree.planar import PlanarChain
from kinetree.planning import Request, plan, shortcut

# --- the lab: a 5R arm (0.5 m links) among four squares; validity is any callable q -> bool --------------
arm = PlanarChain.from_structure("RRRRR", [0.5] * 5)
squares = [[(x - 0.25, y - 0.25), (x + 0.25, y - 0.25), (x + 0.25, y + 0.25), (x - 0.25, y + 0.25)]
           for x, y in [(1.2, 1.0), (-1.0, 1.3), (0.4, -1.6), (-1.5, -0.6)]]
obstacles = PlanarChecker(arm, squares)
start, goal = np.zeros(5), np.array([2.6, -0.4, 0.3, 0.5, -0.2])
assert not obstacles.in_collision(start) and not obstacles.in_collision(goal)
limits = (np.full(5, -np.pi), np.full(5, np.pi))
raw = plan(lambda Q: ~obstacles.in_collision(Q), start, goal, limits=limits, vectorized=True, simplify=False,
           rng=0)
short = shortcut(lambda Q: ~obstacles.in_collision(Q), raw.path, limits=limits, vectorized=True, max_step=0.2,
                 rng=0)
lengths = [np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)) for p in (raw.path, short)]
print(f"5R: solved={raw.solved} in {raw.time * 1000:.0f} ms, {raw.iterations} iterations; length {lengths[0]:.2f} "
      f"→ {lengths[1]:.2f} rad after shortcuts, {len(short)} waypoints ≤ 0.2 rad apart")
assert raw.solved and lengths[1] <= lengths[0] and np.max(np.abs(np.diff(short, axis=0))) <= 0.2 + 1e-12

# --- the Panda in the MotionBenchMaker cage, against its meshes ---------------------------------------------
from importlib import metadata

import kinetree

try:
    urdf = next(Path(str(f.locate())) for f in metadata.files("example-robot-data") or []
                if str(f).endswith("panda_description/urdf/panda.urdf"))
except (metadata.PackageNotFoundError, StopIteration):
    print("Panda: example-robot-data is not installed (pip install example-robot-data): skipped")
    raise SystemExit(0) from None
panda_dir = urdf.parents[1]
share = panda_dir.parents[2]  # …/share: what package:// URIs resolve from
moveit = Path(__file__).resolve().parents[1] / "tests/data/moveit"
robot = kinetree.load(panda_dir / "urdf/panda.urdf")
scene = Scene.from_moveit(moveit / "cage_panda_scene.yaml")
checker = Checker(robot, srdf=panda_dir / "srdf/panda.srdf", scene=scene, package_roots=[share])
start, goal, joints = Request.from_moveit(moveit / "cage_panda_request.yaml").configurations(robot)
result = plan(checker, start, goal, joints=joints, rng=0, time_limit=30)
print(f"Panda: solved={result.solved} in {result.time:.2f} s ({result.iterations} iterations), "
      f"{len(result.path)} waypoints, every segment proven free against the meshes")
trajectory = None
try:
    trajectory = result.time_parametrize(acceleration=3.0)
    print(f"timed with toppra: {trajectory.duration:.2f} s within the URDF's velocity limits and 3 rad/s²")
except ImportError:
    print("toppra is not installed (pip install 'kinetree[planning]'): not timed")

# --- into a shelf: the goal is a pose of the hand between the middle and the top board -------------------------
shelf = Scene.from_moveit(moveit / "shelf_panda_scene.yaml")
shelf_checker = Checker(robot, srdf=panda_dir / "srdf/panda.srdf", scene=shelf, package_roots=[share])
T_root_hand = np.array([[0.0, 0.0, 1.0, 0.62], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.74], [0.0, 0.0, 0.0, 1.0]])
ready = robot.neutral_configuration()
ready[:7] = [0.0, -0.6, 0.0, -2.2, 0.0, 1.6, 0.8]
into = plan(shelf_checker, ready, T_root_hand, link="panda_hand", joints=joints, rng=0, time_limit=30)
assert into.solved, into.reason
reached = robot.fk(into.path[-1])[robot.link_index("panda_hand")]
print(f"shelf: solved={into.solved} in {into.time:.2f} s, {len(into.path)} waypoints; the hand within "
      f"{np.linalg.norm(reached[:3, 3] - T_root_hand[:3, 3]) * 1000:.2f} mm of the pose")
assert np.allclose(reached, T_root_hand, atol=1e-6)

if len(sys.argv) > 1:  # four frames along the path, side by side
    import tempfile

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from kinetree.viz import render

    s = np.linspace(0, len(into.path) - 1, 4)
    frames = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, t in enumerate(s):
            i = min(int(t), len(into.path) - 2)
            q = into.path[i] + (t - i) * (into.path[i + 1] - into.path[i])
            name = Path(tmp) / f"frame{k}.png"
            render(robot, name, q, package_roots=[share], size=(500, 500), obstacles=shelf, azimuth=-100,
                   elevation=10, title=f"waypoint {t:.1f} of {len(into.path) - 1}")
            frames.append(plt.imread(name))
    fig, axes = plt.subplots(1, 4, figsize=(16, 4.2))
    for ax, image in zip(axes, frames):
        ax.imshow(image)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=80)
    print(f"wrote {sys.argv[1]}")
