"""The world a robot may hit: named obstacles posed in the robot's root frame.

A :class:`Scene` is an immutable tuple of obstacle :class:`~kinetree.collision.Shape` s; ``with_box`` and
its siblings return a new scene with one more obstacle. ``Scene.from_moveit(path)`` reads a MoveIt
planning-scene YAML (the MotionBenchMaker format): ``world.collision_objects``, each with ``primitives`` and
``primitive_poses`` (box ``[x, y, z]``, sphere ``[r]``, cylinder ``[height, radius]``) and ``meshes`` and
``mesh_poses`` (``vertices`` and ``triangles``), an optional object ``pose`` the shape poses are relative
to, orientations as ``[x, y, z, w]``, and an optional ``header.frame_id``: a frame of the scene's
``fixed_frame_transforms``, or a robot link (resolved against the robot by :meth:`Scene.in_root_frame`,
which a :class:`~kinetree.collision.Checker` calls); without one, the planning frame, the robot's root.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from kinetree._errors import did_you_mean
from kinetree.collision._obstacle import UNIT_TOL, SceneError
from kinetree.collision._shapes import Shape, read_mesh, rigid_bodies

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["Scene", "SceneError"]

def _pose(T: Any, what: str) -> np.ndarray:
    T = np.eye(4) if T is None else np.array(T, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise SceneError(f"{what}: the pose must be a finite 4×4 matrix, got shape {T.shape}")
    R = T[:3, :3]
    if np.max(np.abs(R.T @ R - np.eye(3))) > UNIT_TOL or np.max(np.abs(T[3] - (0, 0, 0, 1))) > UNIT_TOL:
        raise SceneError(f"{what}: the pose is not rigid (RᵀR ≠ I or last row ≠ 0 0 0 1)")
    return T


def _positive(values: Any, n: int, what: str, names: str) -> tuple[float, ...]:
    v = np.asarray(values, dtype=float).reshape(-1)
    if v.shape != (n,) or not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise SceneError(f"{what}: {names} must be {n} positive numbers, got {list(np.atleast_1d(values))}")
    return tuple(map(float, v))


@dataclass(frozen=True)
class Scene:
    """Obstacles (each a :class:`Shape` whose ``owner`` is its unique name), in the robot's root frame."""

    obstacles: tuple[Shape, ...] = ()

    def __post_init__(self) -> None:
        names = [o.owner for o in self.obstacles]
        for name in names:
            if names.count(name) > 1:
                raise SceneError(f"obstacle names must be unique: {name!r} twice")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(o.owner for o in self.obstacles)

    def __len__(self) -> int:
        return len(self.obstacles)

    def __getitem__(self, name: str) -> Shape:
        for o in self.obstacles:
            if o.owner == name:
                return o
        raise KeyError(f"no obstacle {name!r}; obstacles are: {', '.join(map(repr, self.names)) or '(none)'}"
                       + did_you_mean(name, self.names))

    def _with(self, shape: Shape) -> Scene:
        return Scene(self.obstacles + (shape,))

    def with_box(self, name: str, size: Any, T: Any = None) -> Scene:
        """One more obstacle: a box of side lengths ``size (3,)`` centred at ``T (4, 4)`` (root frame)."""
        what = f"obstacle {name!r}"
        return self._with(Shape(name, 0, "box", _positive(size, 3, what, "size"), _pose(T, what), label="box"))

    def with_sphere(self, name: str, radius: float, T: Any = None) -> Scene:
        what = f"obstacle {name!r}"
        return self._with(Shape(name, 0, "sphere", _positive(radius, 1, what, "radius"), _pose(T, what),
                                label="sphere"))

    def with_cylinder(self, name: str, radius: float, length: float, T: Any = None) -> Scene:
        """A cylinder about ``T``'s z axis, centred at ``T``."""
        what = f"obstacle {name!r}"
        return self._with(Shape(name, 0, "cylinder", _positive((radius, length), 2, what, "radius, length"),
                                _pose(T, what), label="cylinder"))

    def with_capsule(self, name: str, radius: float, length: float, T: Any = None) -> Scene:
        """A capsule: a cylinder of ``length`` about ``T``'s z axis with hemispherical caps."""
        what = f"obstacle {name!r}"
        return self._with(Shape(name, 0, "capsule", _positive((radius, length), 2, what, "radius, length"),
                                _pose(T, what), label="capsule"))

    def with_mesh(self, name: str, mesh: Any, T: Any = None, scale: Any = (1.0, 1.0, 1.0)) -> Scene:
        """A triangle mesh: a file (through trimesh) or ``(vertices (n, 3), faces (m, 3))``."""
        what = f"obstacle {name!r}"
        if isinstance(mesh, (str, os.PathLike)):
            try:
                vertices, faces = read_mesh(mesh)  # type: ignore[arg-type]
            except Exception as e:  # noqa: BLE001 - trimesh raises many kinds: each becomes this error, with the file
                raise SceneError(f"{what}: mesh {os.fspath(mesh)!r} could not be read: {type(e).__name__}: {e}") from None
        else:
            vertices, faces = mesh
        vertices = np.asarray(vertices, dtype=float).reshape(-1, 3) * np.asarray(scale, dtype=float)
        faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        if not len(faces) or faces.min() < 0 or faces.max() >= len(vertices) or not np.all(np.isfinite(vertices)):
            raise SceneError(f"{what}: a mesh needs triangles indexing its {len(vertices)} finite vertices")
        return self._with(Shape(name, 0, "mesh", tuple(map(float, np.broadcast_to(scale, 3))), _pose(T, what),
                                vertices, faces, label="mesh"))

    def with_points(self, name: str, points: Any, radius: float) -> Scene:
        """A point cloud: each point (``(n, 3)``, root frame) a ball of ``radius``."""
        what = f"obstacle {name!r}"
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        if not np.all(np.isfinite(p)):
            raise SceneError(f"{what}: the points must be finite")
        return self._with(Shape(name, 0, "points", _positive(radius, 1, what, "radius"), np.eye(4),
                                np.ascontiguousarray(p), label=f"{len(p)} points"))

    def in_root_frame(self, robot: Robot) -> Scene:
        """The scene with every obstacle posed in ``robot``'s root frame: one given in a link's frame (a
        MoveIt ``header.frame_id``) moved by that link's pose, which must not move (the root link, a link
        fixed to it); ``world`` is the planning frame, the root's, unless the robot has a link of that name.
        :class:`SceneError` for a frame the robot has no link for, or a link that moves."""
        if not any(o.frame for o in self.obstacles):
            return self
        body = rigid_bodies(robot)
        fixed = [name for name in robot.link_names if body[name] == body[robot.root_link]]
        Ts = robot.fk(robot.neutral_configuration())
        out = []
        for o in self.obstacles:
            frame = o.frame.lstrip("/")
            if not frame or (frame == "world" and frame not in body):
                T_root_frame = np.eye(4)
            elif frame in body and body[frame] == body[robot.root_link]:
                T_root_frame = Ts[robot.link_index(frame)]
            else:
                where = f"{o.file}:{o.line}: " if o.file else ""
                why = ("moves with the robot: attached objects are not supported, give the object in a fixed frame"
                       if frame in body else "is not a link of the robot")
                raise SceneError(f"{where}obstacle {o.owner!r}: frame {frame!r} {why}; frames that do not move: "
                                 + ", ".join(map(repr, ["world", *fixed])) + did_you_mean(frame, ["world", *fixed]))
            out.append(replace(o, T_parent_shape=T_root_frame @ o.T_parent_shape, frame=""))
        return Scene(tuple(out))

    @classmethod
    def from_moveit(cls, path: str | os.PathLike[str]) -> Scene:
        """The collision objects of a MoveIt planning scene (module docstring has the format).

        Args:
            path: a ``moveit_msgs/PlanningScene`` YAML file.

        Returns:
            A :class:`Scene`: an object of several shapes gives obstacles ``id``, ``id/1``, …

        Raises:
            SceneError: at ``file:line``: not YAML, an unknown primitive (with a did-you-mean), bad dimensions or a
                quaternion that is not unit length, duplicate ids.
        """
        from kinetree.collision._moveit import moveit_obstacles

        obstacles = moveit_obstacles(path)
        try:
            return cls(obstacles)
        except SceneError as e:
            raise SceneError(f"{os.fspath(path)}: {e}") from None
