"""MotionBenchMaker-style planning problems for the Panda and the UR5 (benchmarks/_planning.py runs them).

Scenes (each built for a robot's base height): a table with things on it, a shelf of three boards, and an open
box (four walls and a floor, open towards the robot). Each robot is the example-robot-data URDF mounted as VAMP
mounts its own: the Panda at the world origin; the UR5 (``ur5_gripper.urdf``) at z = 0.91 m, turned by π/2 about
z, which puts its tool within a few millimetres of VAMP's UR5 for every configuration (VAMP's model carries a
Robotiq gripper beyond it). A problem is a start and a goal, both free by kinetree's exact check and by VAMP's
spheres; in the shelf and the box, the goal puts the hand inside (between two boards, within the walls), as
MotionBenchMaker's pick problems do.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["Arm", "arms", "draw_problems", "scenes"]


@dataclass(frozen=True)
class Arm:
    """A robot as planned here: ``vamp_name`` its VAMP counterpart, ``joints`` the planned ones, ``hand`` the
    link whose origin must be inside a pick region, ``z`` its base height (the scenes are built around it)."""

    name: str
    robot: object
    urdf: Path
    srdf: Path
    vamp_name: str
    joints: tuple
    hand: str
    z: float


def _at(x: float, y: float, z: float, yaw: float = 0.0) -> np.ndarray:
    T = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = (x, y, z)
    return T


def arms(robots: Path, workdir: Path) -> list[Arm]:
    """The Panda and the mounted UR5, from example-robot-data's ``robots`` folder (the UR5's mounted URDF is
    written to ``workdir``, its meshes still found through ``package://``)."""
    import kinetree

    panda_urdf = robots / "panda_description/urdf/panda.urdf"
    panda = kinetree.load(panda_urdf)
    text = (robots / "ur_description/urdf/ur5_gripper.urdf").read_text()
    mount = '<origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>\n  </joint>\n</robot>'
    assert text.rstrip().endswith(mount), "ur5_gripper.urdf: its world joint is not where the benchmark looks"
    text = text.rstrip()[: -len(mount)] + '<origin rpy="0.0 0.0 1.5707963267948966" xyz="0.0 0.0 0.91"/>\n  </joint>\n</robot>\n'
    ur5_urdf = workdir / "ur5_mounted.urdf"
    ur5_urdf.write_text(text)
    ur5 = kinetree.load(ur5_urdf)
    return [
        Arm("Panda", panda, panda_urdf, robots / "panda_description/srdf/panda.srdf", "panda",
            tuple(f"panda_joint{i}" for i in range(1, 8)), "panda_hand", 0.0),
        Arm("UR5", ur5, ur5_urdf, robots / "ur_description/srdf/ur5_gripper.srdf", "ur5",
            ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
             "wrist_3_joint"), "ee_link", 0.91),
    ]


def scenes(arm: Arm) -> dict[str, tuple[object, tuple | None]]:
    """``{name: (Scene, pick region (lo, hi) in the world or None)}`` around ``arm``: the table top at the
    base's height + 0.3 m for the Panda (its base on the floor of the table's world) and at the base's height −
    0.01 m for the UR5 (mounted above the floor); the shelf and the box in front of it."""
    from kinetree.collision import Scene

    z = 0.30 if arm.z == 0.0 else arm.z - 0.01  # the table top
    x0, y0 = (1.0, 0.0) if arm.name == "Panda" else (0.0, 1.0)  # in front: the UR5 faces +y, turned by π/2
    yaw = 0.0 if arm.name == "Panda" else np.pi / 2

    def put(scene, kind, name, size, dx, dy, dz, turn=0.0):
        x, y = dx * x0 - dy * y0, dx * y0 + dy * x0
        T = _at(x, y, dz, yaw + turn)
        return scene.with_box(name, size, T) if kind == "box" else scene.with_cylinder(name, size[0], size[1], T)

    table = Scene()
    for args in (("box", "table", (0.8, 1.2, 0.04), 0.65, 0.0, z - 0.02),
                 ("box", "crate", (0.2, 0.25, 0.18), 0.55, -0.3, z + 0.09, 0.3),
                 ("box", "book", (0.15, 0.22, 0.05), 0.75, 0.25, z + 0.025, -0.4),
                 ("cylinder", "can", (0.04, 0.14), 0.5, 0.15, z + 0.07),
                 ("cylinder", "bottle", (0.035, 0.26), 0.8, -0.05, z + 0.13)):
        table = put(table, *args)
    shelf, zs = Scene(), (z - 0.05, z + 0.3, z + 0.65)
    for k, zk in enumerate(zs):
        shelf = put(shelf, "box", f"board{k}", (0.35, 0.9, 0.025), 0.75, 0.0, zk)
    for name, size, dx, dy in (("left", (0.35, 0.025, 1.0), 0.75, -0.45), ("right", (0.35, 0.025, 1.0), 0.75, 0.45),
                               ("back", (0.025, 0.9, 1.0), 0.93, 0.0)):
        shelf = put(shelf, "box", name, size, dx, dy, zs[1])
    box = put(Scene(), "box", "floor", (0.4, 0.5, 0.02), 0.6, 0.0, z)
    for name, size, dx, dy in (("far", (0.02, 0.5, 0.3), 0.79, 0.0), ("near", (0.02, 0.5, 0.12), 0.41, 0.0),
                               ("left", (0.4, 0.02, 0.3), 0.6, -0.24), ("right", (0.4, 0.02, 0.3), 0.6, 0.24)):
        box = put(box, "box", name, size, dx, dy, z + size[2] / 2)

    def region(dx0, dx1, dy0, dy1, z0, z1):
        corners = np.array([(dx * x0 - dy * y0, dx * y0 + dy * x0) for dx in (dx0, dx1) for dy in (dy0, dy1)])
        return (np.r_[corners.min(axis=0), z0], np.r_[corners.max(axis=0), z1])

    return {"table": (table, None),
            "shelf": (shelf, region(0.62, 0.85, -0.35, 0.35, zs[1] + 0.06, zs[2] - 0.08)),
            "box": (box, region(0.48, 0.72, -0.17, 0.17, z + 0.08, z + 0.28))}


def draw_problems(arm: Arm, checker, vamp_env, region, n: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """``n`` start–goal pairs for ``arm``: uniform in the planned joints' limits, free by ``checker`` and (when
    given) VAMP's spheres in ``vamp_env``; with a ``region``, the goal's hand origin inside it."""
    robot = arm.robot
    idx = np.array([robot.q_slice(j).start for j in arm.joints])
    rng = np.random.default_rng(seed)
    base = robot.neutral_configuration()
    hand = robot.link_index(arm.hand)

    def free(inside) -> np.ndarray:
        while True:
            q = np.tile(base, (256, 1))
            q[:, idx] = rng.uniform(robot.lower_limits[idx], robot.upper_limits[idx], (256, len(idx)))
            if inside is not None:
                p = robot.fk(q)[:, hand, :3, 3]
                q = q[np.all((p >= inside[0]) & (p <= inside[1]), axis=1)]
            for qi in q:
                if not checker.in_collision(qi) and (vamp_env is None or _vamp_valid(arm, qi, vamp_env)):
                    return qi

    return [(free(None), free(region)) for _ in range(n)]


def _vamp_valid(arm: Arm, q: np.ndarray, env) -> bool:
    import vamp

    idx = [arm.robot.q_slice(j).start for j in arm.joints]
    return bool(getattr(vamp, arm.vamp_name).validate(np.asarray(q[idx], dtype=np.float32), env))


def workdir() -> Path:
    """A temporary folder for the mounted URDF (removed with the process's temporary files)."""
    return Path(tempfile.mkdtemp(prefix="kinetree-bench-"))
