"""Collision shapes: a robot's from its URDF ``<collision>`` elements, and the primitives of a scene.

A :class:`Shape` is pure data in its own frame — a box, sphere, cylinder, capsule, triangle mesh (scale
applied, exactly as the file has it: no decimation) or point cloud (points of a radius) — placed by
``T_parent_shape`` in its link's frame (or, for an obstacle, the robot's root frame). Meshes are found as
the viewer finds them (``package_roots``, ``$ROS_PACKAGE_PATH``, paths relative to the URDF file); one
that is missing or unreadable is an error naming the file and the roots searched, unless
``meshes="ignore"``, which leaves that shape out with one warning.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, Sequence

import numpy as np

from kinetree._errors import KinetreeError, MissingDependencyError, require
from kinetree.io._mesh_files import read_mesh_file
from kinetree.io.urdf._resolve import base_dir_of_file, missing_mesh_message, resolve_mesh_path
from kinetree.io.urdf._types import Box, Capsule, Cylinder, Mesh, Sphere
from kinetree.spatial import homogeneous, rpy_to_matrix

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["MeshError", "Shape", "ShapeKind", "rigid_bodies", "robot_shapes"]

ShapeKind = Literal["box", "sphere", "cylinder", "capsule", "mesh", "points"]
MESH_MODES = ("error", "ignore")


class MeshError(KinetreeError, ValueError):
    """A collision mesh that is missing or cannot be read: the message names the file and the roots searched."""


@dataclass(frozen=True, eq=False)
class Shape:
    """One collision shape. ``size``: a box's (x, y, z) side lengths; a sphere's (radius,); a cylinder's
    and a capsule's (radius, length) about z (a capsule's length without its caps); a point cloud's
    (radius,). ``vertices (n, 3)`` and ``faces (m, 3)``: a mesh's triangles (a point cloud: its points,
    no faces). ``owner``: the link (or obstacle) name; ``index``: its position among the owner's shapes;
    ``line``: the line of the ``<collision>`` (or scene object) in its file (0 when none); ``frame``: an
    obstacle's frame when it is not the robot's root frame (a MoveIt ``header.frame_id``; resolved by
    :meth:`Scene.in_root_frame`); ``file``: the scene file it was read from ("" when none)."""

    owner: str
    index: int
    kind: ShapeKind
    size: tuple[float, ...]
    T_parent_shape: np.ndarray
    vertices: np.ndarray | None = None
    faces: np.ndarray | None = None
    label: str = ""
    line: int = 0
    frame: str = ""
    file: str = ""
    radius: float = field(init=False)

    def __post_init__(self) -> None:
        local = ((self.vertices.min(axis=0) + self.vertices.max(axis=0)) / 2
                 if self.vertices is not None and len(self.vertices) else np.zeros(3))
        local.setflags(write=False)
        object.__setattr__(self, "_center", local)  # derived once: the bound and every checker read it
        object.__setattr__(self, "radius", self._bounding_radius())
        self.T_parent_shape.setflags(write=False)
        for a in (self.vertices, self.faces):
            if a is not None:
                a.setflags(write=False)

    @property
    def center(self) -> np.ndarray:
        """``(3,)`` the centre of the shape's bounding sphere, in the parent frame."""
        return self.T_parent_shape[:3, :3] @ self._local_center() + self.T_parent_shape[:3, 3]

    def _local_center(self) -> np.ndarray:
        """``(3,)`` the bounding sphere's centre in the shape's own frame (read-only)."""
        return self.__dict__["_center"]

    def _bounding_radius(self) -> float:
        """A sphere about :attr:`center` holding the whole shape (every surface point)."""
        if self.kind == "box":
            return float(np.linalg.norm(self.size) / 2)
        if self.kind == "sphere":
            return float(self.size[0])
        if self.kind == "cylinder":
            return float(np.hypot(self.size[0], self.size[1] / 2))
        if self.kind == "capsule":
            return float(self.size[0] + self.size[1] / 2)
        if self.vertices is None or not len(self.vertices):
            return 0.0
        extra = self.size[0] if self.kind == "points" else 0.0
        return float(np.max(np.linalg.norm(self.vertices - self._local_center(), axis=1)) + extra)


def rigid_bodies(robot: Robot) -> dict[str, str]:
    """Each link's rigid body: the link at the top of its chain of fixed joints."""
    body: dict[str, str] = {}
    for name in robot.link_names:
        top = name
        joint = robot.parent_joint(top)
        while joint is not None and joint.type.value == "fixed":
            top = joint.parent
            joint = robot.parent_joint(top)
        body[name] = top
    return body


def _origin(origin: Any) -> np.ndarray:
    return homogeneous(rpy_to_matrix(np.asarray(origin.rpy, dtype=float)), np.asarray(origin.xyz, dtype=float))


def read_mesh(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """``(vertices (n, 3), faces (m, 3))`` of every triangle in a mesh file (STL, OBJ, DAE, … through
    trimesh), as the file has them (:func:`kinetree.io._mesh_files.read_mesh_file`, the viewer's reader)."""
    require("reading collision meshes", "trimesh", extra="collision")
    vertices, faces, _ = read_mesh_file(path, extra="collision")
    return vertices, faces


def primitive_shape(owner: str, index: int, geometry: Any, T: np.ndarray, line: int = 0) -> Shape:
    """The shape of a URDF primitive (``Box``, ``Sphere``, ``Cylinder``, ``Capsule``)."""
    if isinstance(geometry, Box):
        return Shape(owner, index, "box", tuple(map(float, geometry.size)), T, label="box", line=line)
    if isinstance(geometry, Sphere):
        return Shape(owner, index, "sphere", (float(geometry.radius),), T, label="sphere", line=line)
    if isinstance(geometry, Cylinder):
        return Shape(owner, index, "cylinder", (float(geometry.radius), float(geometry.length)), T,
                     label="cylinder", line=line)
    if isinstance(geometry, Capsule):
        return Shape(owner, index, "capsule", (float(geometry.radius), float(geometry.length)), T,
                     label="capsule", line=line)
    raise TypeError(f"not a primitive: {geometry!r}")


def robot_shapes(robot: Robot, *, package_roots: Sequence[str | os.PathLike[str]] = (),
                 base_dir: str | os.PathLike[str] | None = None, meshes: str = "error") -> tuple[Shape, ...]:
    """Every collision shape of ``robot`` (links in ``robot.link_names`` order, each link's in file
    order) from the URDF data it was read from; a link without ``<collision>`` has none. ``meshes``:
    ``"error"`` (a missing or unreadable mesh raises :class:`MeshError`) or ``"ignore"`` (it is left out
    with one ``UserWarning``)."""
    if meshes not in MESH_MODES:
        raise ValueError(f"meshes must be one of {MESH_MODES}, got {meshes!r}")
    source = getattr(robot, "source", None)
    file = getattr(source, "file", None)
    if base_dir is None:
        base_dir = base_dir_of_file(file)
    links = {link.name: link for link in getattr(source, "links", ())}
    cache: dict[Path, tuple[np.ndarray, np.ndarray]] = {}
    shapes: list[Shape] = []
    skipped: list[str] = []
    for name in robot.link_names:
        link = links.get(name)
        for i, element in enumerate(link.collisions if link is not None else ()):
            T = _origin(element.origin)
            geometry = element.geometry
            if not isinstance(geometry, Mesh):
                shapes.append(primitive_shape(name, i, geometry, T, element.line))
                continue
            where = f"{file}:{element.line}: " if file else ""
            path = resolve_mesh_path(geometry.filename, package_roots=package_roots, base_dir=base_dir)
            try:
                if path is None:
                    raise MeshError(f"{where}link {name!r} <collision> {i}: "
                                    + missing_mesh_message(geometry.filename, package_roots=package_roots,
                                                           base_dir=base_dir))
                if path not in cache:
                    try:
                        cache[path] = read_mesh(path)
                    except MissingDependencyError:
                        raise
                    except Exception as e:  # noqa: BLE001 - trimesh raises many kinds
                        raise MeshError(f"{where}link {name!r} <collision> {i}: mesh {geometry.filename!r} "
                                        f"({path}) could not be read: {type(e).__name__}: {e}") from None
            except MeshError as e:
                if meshes == "error":
                    raise
                skipped.append(str(e))
                continue
            vertices, faces = cache[path]
            scale = np.asarray(geometry.scale, dtype=float)
            faces_out = faces if np.prod(np.sign(scale)) > 0 else faces[:, ::-1]  # a mirror keeps normals out
            shapes.append(Shape(name, i, "mesh", tuple(map(float, scale)), T, vertices * scale,
                                np.ascontiguousarray(faces_out), Path(geometry.filename).name, element.line))
    if skipped:
        warnings.warn(f"{len(skipped)} collision mesh(es) left out (meshes='ignore'): " + "; ".join(skipped),
                      UserWarning, stacklevel=2)
    return tuple(shapes)
