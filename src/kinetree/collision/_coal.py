"""A shape as coal's geometry (the exact narrow phase's Python path; the compiled core builds its own)."""

from __future__ import annotations

from typing import Any, cast

import numpy as np

from kinetree.collision._shapes import Shape

__all__ = ["coal_geometry"]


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
