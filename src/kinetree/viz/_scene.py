"""The scene description: what to draw for each link, in the link's frame, and where the links are at q.

Pure data, no server: the browser viewer and the static renderer both draw a :class:`Scene`.
A geometry's vertices are in its own frame; ``T_link_geometry`` places it in its link's frame (the URDF
``<origin>``, mesh ``scale`` already applied to the vertices), and ``robot.fk(q)`` gives ``Ts_root_link``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Sequence

import numpy as np

from kinetree.io.urdf._resolve import base_dir_of_file
from kinetree.io.urdf._types import Box, Capsule, Collision, Cylinder, Mesh, Sphere, Visual
from kinetree.spatial import homogeneous, rpy_to_matrix
from kinetree.viz._meshes import DEFAULT_MAX_FACES, MeshLoader
from kinetree.viz._shapes import TriangleMesh, box_mesh, capsule_mesh, cylinder_mesh, sphere_mesh

__all__ = ["DEFAULT_RGBA", "Scene", "SceneGeometry", "base_dir_of", "build_scene", "link_poses", "robot_size"]

#: The colour of a visual without a material colour (and of every collision shape, half transparent).
DEFAULT_RGBA = (0.72, 0.72, 0.75, 1.0)
COLLISION_RGBA = (0.95, 0.55, 0.1, 0.45)
PLACEHOLDER_RGBA = (1.0, 0.0, 1.0, 1.0)

Kind = Literal["visual", "collision"]


@dataclass(frozen=True, eq=False)
class SceneGeometry:
    """One visual or collision element of link ``link``: ``mesh`` (in its own frame, scale applied)
    placed at ``T_link_geometry``; ``rgba`` in [0, 1]; ``label`` names the element (``"box 0.4×2×0.1"``,
    the mesh file; ``"missing: a.stl"`` or ``"unreadable: a.dae"`` for a placeholder); ``warning`` is set when
    a mesh was replaced by a placeholder."""

    link: str
    kind: Kind
    index: int
    label: str
    mesh: TriangleMesh
    T_link_geometry: np.ndarray
    rgba: tuple[float, float, float, float]
    warning: str | None = None

    @property
    def is_placeholder(self) -> bool:
        """True when the mesh file was missing or unreadable and a placeholder stands in for it."""
        return self.warning is not None


@dataclass(frozen=True, eq=False)
class Scene:
    """Every geometry of a robot (``geometries``, links in ``robot.link_names`` order) and the
    warnings met while building it (missing meshes, unreadable files)."""

    robot_name: str
    link_names: tuple[str, ...]
    geometries: tuple[SceneGeometry, ...]
    warnings: tuple[str, ...] = ()

    def of_kind(self, kind: Kind) -> tuple[SceneGeometry, ...]:
        """The visual or the collision geometries."""
        return tuple(g for g in self.geometries if g.kind == kind)

    def world_meshes(self, Ts_root_link: np.ndarray, kind: Kind = "visual") -> list[tuple[SceneGeometry, TriangleMesh]]:
        """Each geometry of ``kind`` with its mesh in the base frame, for ``Ts_root_link = robot.fk(q)``."""
        index = {name: i for i, name in enumerate(self.link_names)}
        return [(g, g.mesh.transformed(Ts_root_link[index[g.link]] @ g.T_link_geometry)) for g in self.of_kind(kind)]


def base_dir_of(robot) -> Path | None:  # noqa: ANN001 - a Robot
    """The folder of the URDF file a robot was read from (relative mesh paths start there), or None."""
    return base_dir_of_file(getattr(getattr(robot, "source", None), "file", None))


def _origin_matrix(origin) -> np.ndarray:  # noqa: ANN001 - an Origin
    return homogeneous(rpy_to_matrix(np.asarray(origin.rpy, dtype=float)), np.asarray(origin.xyz, dtype=float))


def _fmt(x: float) -> str:
    return f"{x:.4g}"


def _primitive(geometry) -> tuple[TriangleMesh, str]:  # noqa: ANN001 - a Geometry
    if isinstance(geometry, Box):
        return box_mesh(geometry.size), "box " + "×".join(_fmt(s) for s in geometry.size)
    if isinstance(geometry, Cylinder):
        return cylinder_mesh(geometry.radius, geometry.length), f"cylinder r={_fmt(geometry.radius)} l={_fmt(geometry.length)}"
    if isinstance(geometry, Capsule):
        return capsule_mesh(geometry.radius, geometry.length), f"capsule r={_fmt(geometry.radius)} l={_fmt(geometry.length)}"
    if isinstance(geometry, Sphere):
        return sphere_mesh(geometry.radius), f"sphere r={_fmt(geometry.radius)}"
    raise TypeError(f"not a primitive: {geometry!r}")


def build_scene(robot, *, package_roots: Sequence[str | os.PathLike[str]] = (),  # noqa: ANN001 - a Robot
                base_dir: str | os.PathLike[str] | None = None, kinds: Sequence[Kind] = ("visual", "collision"),
                loader: MeshLoader | None = None, max_faces: int = DEFAULT_MAX_FACES) -> Scene:
    """The scene of ``robot`` from the URDF data it was read from (``robot.source``); a robot without
    one (or a link without visuals) draws nothing. ``base_dir`` defaults to the URDF file's folder.
    Missing or unreadable meshes become placeholders, listed in ``Scene.warnings``; never raises for them."""
    if loader is None:
        loader = MeshLoader(package_roots, base_dir if base_dir is not None else base_dir_of(robot), max_faces)
    source = getattr(robot, "source", None)
    links = {link.name: link for link in getattr(source, "links", ())}
    geometries: list[SceneGeometry] = []
    warnings: list[str] = []
    for name in robot.link_names:
        link = links.get(name)
        if link is None:
            continue
        for kind in kinds:
            elements = link.visuals if kind == "visual" else link.collisions
            for i, element in enumerate(elements):
                g = _geometry(name, kind, i, element, loader)
                geometries.append(g)
                if g.warning:
                    warnings.append(f"link {name!r} {kind} {i}: {g.warning}")
    return Scene(robot.name, tuple(robot.link_names), tuple(geometries), tuple(warnings))


def _geometry(link: str, kind: Kind, index: int, element: Visual | Collision, loader: MeshLoader) -> SceneGeometry:
    T_link_geometry = _origin_matrix(element.origin)
    rgba = COLLISION_RGBA if kind == "collision" else DEFAULT_RGBA
    material = getattr(element, "material", None)
    urdf_rgba = tuple(material.color) if material is not None and material.color is not None else None
    geometry = element.geometry
    if not isinstance(geometry, Mesh):
        mesh, label = _primitive(geometry)
        if kind == "visual" and urdf_rgba is not None:
            rgba = urdf_rgba
        return SceneGeometry(link, kind, index, label, mesh, T_link_geometry, rgba)
    loaded = loader.load(geometry.filename)
    label = Path(geometry.filename).name or geometry.filename
    if loaded.warning is not None:
        why = "missing" if loaded.path is None else "unreadable"
        return SceneGeometry(link, kind, index, f"{why}: {label}", loaded.mesh, T_link_geometry,
                             PLACEHOLDER_RGBA, loaded.warning)
    if kind == "visual":
        rgba = urdf_rgba or loaded.rgba or DEFAULT_RGBA
    return SceneGeometry(link, kind, index, label, loaded.mesh.scaled(geometry.scale), T_link_geometry, rgba)


def link_poses(robot, q) -> np.ndarray:  # noqa: ANN001 - a Robot and (nq,)
    """``Ts_root_link`` at ``q``: ``(n_links, 4, 4)``, as ``robot.fk(q)``."""
    return np.asarray(robot.fk(np.asarray(q, dtype=float)))


def robot_size(scene: Scene, Ts_root_link: np.ndarray) -> float:
    """A length that sets the scale of frames and the camera: the diagonal of the drawn geometry's
    bounding box at ``Ts_root_link`` (the link origins' when nothing is drawn), at least 0.1 m."""
    points = [m.vertices for _, m in scene.world_meshes(Ts_root_link)]
    points.append(Ts_root_link[:, :3, 3])
    p = np.concatenate(points)
    return max(0.1, float(np.linalg.norm(p.max(axis=0) - p.min(axis=0)))) if len(p) else 1.0

