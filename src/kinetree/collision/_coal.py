"""Shapes as coal sees them (the exact narrow phase's Python path; the compiled core builds its own), and a
point cloud as the sphere obstacles both check."""

from __future__ import annotations

from typing import Any, cast

import numpy as np

from kinetree.collision._shapes import Shape

__all__ = ["coal_geometry", "coal_transform", "expand_points"]


def coal_geometry(coal: Any, shape: Shape) -> Any:
    """coal's geometry of ``shape``: its primitive, or a BVH (OBBRSS) of a mesh's triangles."""
    if shape.kind == "box":
        return coal.Box(*shape.size)
    if shape.kind == "sphere":
        return coal.Sphere(shape.size[0])
    if shape.kind == "cylinder":
        return coal.Cylinder(shape.size[0], shape.size[1])
    if shape.kind == "capsule":
        return coal.Capsule(shape.size[0], shape.size[1])
    model = coal.BVHModelOBBRSS()
    vertices, faces = cast(np.ndarray, shape.vertices), cast(np.ndarray, shape.faces)  # a mesh has both
    model.beginModel(len(faces), len(vertices))
    model.addVertices(np.asarray(vertices, dtype=float))
    model.addTriangles(np.asarray(faces, dtype=np.int64))
    model.endModel()
    return model


def coal_transform(coal: Any, T: np.ndarray) -> Any:
    """coal's rigid transform of ``T (4, 4)``."""
    return coal.Transform3s(np.ascontiguousarray(T[:3, :3]), np.ascontiguousarray(T[:3, 3]))


def expand_points(shape: Shape) -> tuple[Shape, ...]:
    """A point cloud as one sphere obstacle per point (named ``name[k]``); other obstacles as they are."""
    if shape.kind != "points":
        return (shape,)
    out = []
    for k, p in enumerate(cast(np.ndarray, shape.vertices)):  # a point cloud's points
        T = np.eye(4)
        T[:3, 3] = p
        out.append(Shape(f"{shape.owner}[{k}]", 0, "sphere", shape.size, T, label="point"))
    return tuple(out)
