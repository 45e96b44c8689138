"""Reading MoveIt planning-scene YAML (``Scene.from_moveit``), with ``file:line`` in every error.

PyYAML's safe loader, with each mapping remembering the line it starts on; nothing but plain YAML data
is constructed (no tags, no code).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from kinetree._errors import did_you_mean, require
from kinetree.collision._obstacle import PRIMITIVES, SceneError, quaternion_pose
from kinetree.collision._shapes import Shape

__all__ = ["load_yaml", "moveit_obstacles"]


class _Map(dict):
    line = 0


def load_yaml(path: str | os.PathLike[str]) -> Any:
    """The data of a YAML file, each mapping a dict with ``.line`` (1-based); SceneError when unreadable."""
    yaml = require("reading MoveIt YAML", "yaml", extra="collision")

    class Loader(yaml.SafeLoader):  # type: ignore[name-defined]  # yaml comes from require() at run time
        pass

    def mapping(loader: Any, node: Any) -> _Map:
        m = _Map(loader.construct_mapping(node, deep=True))
        m.line = node.start_mark.line + 1
        return m

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise SceneError(f"{os.fspath(path)}: cannot read the scene: {e.strerror or e}") from None
    try:
        return yaml.load(text, Loader=Loader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"{os.fspath(path)}:{mark.line + 1}" if mark is not None else os.fspath(path)
        raise SceneError(f"{where}: not YAML: {getattr(e, 'problem', None) or e}") from None


def _at(file: str, node: Any) -> str:
    line = getattr(node, "line", 0)
    return f"{file}:{line}" if line else file


def _pose_of(file: str, node: Any, what: str) -> np.ndarray:
    if not isinstance(node, dict) or "position" not in node or "orientation" not in node:
        raise SceneError(f"{_at(file, node)}: {what}: a pose needs position and orientation")
    position, orientation = node["position"], node["orientation"]
    if isinstance(position, dict):  # {x: …, y: …, z: …} as ROS messages write it
        position = [position.get(k, 0.0) for k in "xyz"]
    if isinstance(orientation, dict):
        orientation = [orientation.get(k, 0.0 if k != "w" else 1.0) for k in "xyzw"]
    try:
        return quaternion_pose(position, orientation, f"{_at(file, node)}: {what}")
    except (TypeError, ValueError) as e:
        if isinstance(e, SceneError):
            raise
        raise SceneError(f"{_at(file, node)}: {what}: a pose's values must be numbers") from None


def _dimensions(file: str, node: Any, kind: str, what: str) -> tuple[float, ...]:
    dims = node.get("dimensions")
    n = {"box": 3, "sphere": 1, "cylinder": 2}[kind]
    try:
        v = np.asarray(dims, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        v = np.empty(0)
    if v.shape != (n,) or not np.all(np.isfinite(v)) or np.any(v <= 0):
        form = {"box": "[x, y, z]", "sphere": "[radius]", "cylinder": "[height, radius]"}[kind]
        raise SceneError(f"{_at(file, node)}: {what}: a {kind}'s dimensions are {form}, positive, got {dims!r}")
    if kind == "cylinder":  # MoveIt: [height, radius]; a Shape: (radius, length)
        return (float(v[1]), float(v[0]))
    return tuple(map(float, v))


def _mesh(file: str, node: Any, what: str) -> tuple[np.ndarray, np.ndarray]:
    try:
        vertices = np.array([[p["x"], p["y"], p["z"]] if isinstance(p, dict) else p for p in node["vertices"]],
                            dtype=float).reshape(-1, 3)
        faces = np.array([t["vertex_indices"] if isinstance(t, dict) else t for t in node["triangles"]],
                         dtype=np.int64).reshape(-1, 3)
    except (KeyError, TypeError, ValueError):
        raise SceneError(f"{_at(file, node)}: {what}: a mesh needs vertices [x, y, z] and triangles "
                         "(vertex_indices of three)") from None
    if not len(faces) or faces.min() < 0 or faces.max() >= len(vertices) or not np.all(np.isfinite(vertices)):
        raise SceneError(f"{_at(file, node)}: {what}: a mesh needs triangles indexing its {len(vertices)} "
                         "finite vertices")
    return vertices, faces


def _fixed_frames(file: str, data: Any) -> dict[str, np.ndarray]:
    """``fixed_frame_transforms``: each ``child_frame_id``'s pose in the planning frame."""
    out: dict[str, np.ndarray] = {}
    for node in (data.get("fixed_frame_transforms") or []) if isinstance(data, dict) else []:
        child = node.get("child_frame_id") if isinstance(node, dict) else None
        transform = node.get("transform") if isinstance(node, dict) else None
        if not isinstance(child, str) or not isinstance(transform, dict):
            raise SceneError(f"{_at(file, node)}: a fixed frame transform has child_frame_id and transform")
        pose = _with_line({"position": transform.get("translation", [0, 0, 0]),
                           "orientation": transform.get("rotation", [0, 0, 0, 1])}, transform)
        out[child.lstrip("/")] = _pose_of(file, pose, f"fixed frame {child!r}")
    return out


def _with_line(values: dict, node: Any) -> _Map:
    m = _Map(values)
    m.line = getattr(node, "line", 0)
    return m


def moveit_obstacles(path: str | os.PathLike[str]) -> tuple[Shape, ...]:
    """Every collision object of the planning scene at ``path`` as obstacles (``Scene.from_moveit`` makes
    them a :class:`~kinetree.collision.Scene`; the format: :mod:`kinetree.collision._scene`); an object of
    several shapes gives obstacles ``id``, ``id/1``, ``id/2``, …"""
    file = os.fspath(path)
    data = load_yaml(path)
    world = data.get("world") if isinstance(data, dict) else None
    objects = world.get("collision_objects", []) if isinstance(world, dict) else None
    if not isinstance(objects, list):
        raise SceneError(f"{_at(file, data)}: a MoveIt planning scene has world: collision_objects: [...]")
    frames = _fixed_frames(file, data)
    shapes: list[Shape] = []
    for k, obj in enumerate(objects):
        if not isinstance(obj, dict):
            raise SceneError(f"{file}: collision object {k} is not a mapping")
        oid = obj.get("id")
        if not isinstance(oid, str) or not oid:
            raise SceneError(f"{_at(file, obj)}: collision object {k} has no id")
        what = f"collision object {oid!r}"
        header = obj.get("header")
        frame = header.get("frame_id", "") if isinstance(header, dict) else ""
        if not isinstance(frame, str):
            raise SceneError(f"{_at(file, header)}: {what}: header.frame_id must be a frame's name, got {frame!r}")
        frame = frame.lstrip("/")
        T_frame = frames.get(frame)
        T_object = _pose_of(file, obj["pose"], what) if "pose" in obj else np.eye(4)
        if T_frame is not None:  # a frame of the scene's own: posed in the planning frame
            T_object, frame = T_frame @ T_object, ""
        pieces: list[tuple[str, tuple[float, ...], np.ndarray, Any]] = []
        primitives, poses = obj.get("primitives") or [], obj.get("primitive_poses") or []
        if len(primitives) != len(poses):
            raise SceneError(f"{_at(file, obj)}: {what}: {len(primitives)} primitives but {len(poses)} primitive_poses")
        for prim, pose in zip(primitives, poses):
            kind = prim.get("type") if isinstance(prim, dict) else None
            if kind not in PRIMITIVES:
                raise SceneError(f"{_at(file, prim)}: {what}: unknown primitive type {kind!r}; valid: "
                                 + ", ".join(PRIMITIVES) + (did_you_mean(kind, PRIMITIVES) if isinstance(kind, str) else ""))
            pieces.append((kind, _dimensions(file, prim, kind, what), T_object @ _pose_of(file, pose, what), None))
        meshes, mesh_poses = obj.get("meshes") or [], obj.get("mesh_poses") or []
        if len(meshes) != len(mesh_poses):
            raise SceneError(f"{_at(file, obj)}: {what}: {len(meshes)} meshes but {len(mesh_poses)} mesh_poses")
        for mesh, pose in zip(meshes, mesh_poses):
            pieces.append(("mesh", (1.0, 1.0, 1.0), T_object @ _pose_of(file, pose, what), _mesh(file, mesh, what)))
        for i, (kind, size, T, mesh) in enumerate(pieces):
            name = oid if i == 0 else f"{oid}/{i}"
            vertices, faces = mesh if mesh is not None else (None, None)
            shapes.append(Shape(name, 0, kind, size, T, vertices, faces, label=kind,  # type: ignore[arg-type]
                                line=getattr(obj, "line", 0), frame=frame, file=file))
    return tuple(shapes)
