"""Triangle meshes of the URDF primitives, vertex-clustering decimation, and the missing-mesh placeholder.

Every shape is centred on its own frame as URDF defines it: a box of side lengths (x, y, z), a cylinder
and a capsule along z (``length`` between the cap centres for a capsule), a sphere. Lengths in metres.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

__all__ = ["TriangleMesh", "box_mesh", "capsule_mesh", "cylinder_mesh", "decimate", "merge_vertices", "placeholder_mesh",
           "sphere_mesh"]


class TriangleMesh(NamedTuple):
    """``vertices: (V, 3)`` float64 in the shape's frame (metres) and ``faces: (F, 3)`` vertex indices,
    counter-clockwise seen from outside."""

    vertices: np.ndarray
    faces: np.ndarray

    def transformed(self, T_a_shape: np.ndarray) -> TriangleMesh:
        """The same mesh with its vertices mapped into frame a: ``p_a = R p_shape + t``."""
        T = np.asarray(T_a_shape, dtype=float)
        return TriangleMesh(self.vertices @ T[:3, :3].T + T[:3, 3], self.faces)

    def scaled(self, scale: tuple[float, float, float]) -> TriangleMesh:
        """Each vertex coordinate multiplied by ``scale``; faces flipped when the scale mirrors."""
        s = np.asarray(scale, dtype=float)
        faces = self.faces[:, ::-1] if np.prod(s) < 0 else self.faces
        return TriangleMesh(self.vertices * s, np.ascontiguousarray(faces))


def box_mesh(size: tuple[float, float, float]) -> TriangleMesh:
    """A box of side lengths ``size`` centred on the origin: 8 vertices, 12 triangles."""
    h = np.asarray(size, dtype=float) / 2.0
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float) * h
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5],   # -x, +x
                      [0, 4, 5], [0, 5, 1], [2, 3, 7], [2, 7, 6],   # -y, +y
                      [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])  # -z, +z
    return TriangleMesh(corners, faces)


def _revolved(profile: np.ndarray, segments: int) -> TriangleMesh:
    """Revolve ``profile`` (rows (r, z), bottom to top, r = 0 only at the ends) about the z axis."""
    angles = np.linspace(0.0, 2 * math.pi, segments, endpoint=False)
    ring = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    vertices: list[list[float]] = []
    rows: list[list[int]] = []
    for r, z in profile:
        if r == 0.0:
            rows.append([len(vertices)])
            vertices.append([0.0, 0.0, z])
        else:
            rows.append(list(range(len(vertices), len(vertices) + segments)))
            vertices += [[r * c, r * s, z] for c, s in ring]
    faces = []
    for lower, upper in zip(rows[:-1], rows[1:]):
        for k in range(segments):
            k1 = (k + 1) % segments
            if len(lower) == 1:
                faces.append([lower[0], upper[k1], upper[k]])
            elif len(upper) == 1:
                faces.append([lower[k], lower[k1], upper[0]])
            else:
                faces += [[lower[k], lower[k1], upper[k1]], [lower[k], upper[k1], upper[k]]]
    return TriangleMesh(np.array(vertices, dtype=float), np.array(faces, dtype=np.int64))


def cylinder_mesh(radius: float, length: float, segments: int = 32) -> TriangleMesh:
    """A closed cylinder along z, centred on the origin."""
    h = length / 2.0
    return _revolved(np.array([[0.0, -h], [radius, -h], [radius, h], [0.0, h]]), segments)


def sphere_mesh(radius: float, segments: int = 24) -> TriangleMesh:
    """A UV sphere centred on the origin."""
    polar = np.linspace(math.pi, 0.0, segments // 2 + 1)
    profile = np.stack([radius * np.sin(polar), radius * np.cos(polar)], axis=-1)
    profile[0, 0] = profile[-1, 0] = 0.0
    return _revolved(profile, segments)


def capsule_mesh(radius: float, length: float, segments: int = 24) -> TriangleMesh:
    """A cylinder of ``length`` along z with hemispherical caps of ``radius`` (total height length + 2r)."""
    quarter = np.linspace(0.0, math.pi / 2, segments // 4 + 1)
    h = length / 2.0
    bottom = [[radius * math.sin(a), -h - radius * math.cos(a)] for a in quarter]
    top = [[radius * math.cos(a), h + radius * math.sin(a)] for a in quarter]
    profile = np.array(bottom + top)
    profile[0, 0] = profile[-1, 0] = 0.0
    return _revolved(profile, segments)


def placeholder_mesh(size: float = 0.05) -> TriangleMesh:
    """What a missing mesh is drawn as: an octahedron of half-diagonal ``size`` at the mesh origin."""
    v = np.array([[size, 0, 0], [-size, 0, 0], [0, size, 0], [0, -size, 0], [0, 0, size], [0, 0, -size]],
                 dtype=float)
    faces = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
    return TriangleMesh(v, faces)


def decimate(mesh: TriangleMesh, max_faces: int) -> TriangleMesh:
    """At most about ``max_faces`` triangles by vertex clustering: vertices are snapped to a grid whose
    cell is coarsened until few enough faces survive; cells merge into their mean vertex and collapsed
    triangles are dropped. A mesh already small enough is returned unchanged."""
    if len(mesh.faces) <= max_faces or len(mesh.vertices) == 0:
        return mesh
    lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    extent = float(np.max(hi - lo)) or 1.0
    cells = max(8, round(math.sqrt(max_faces / 2.0)) * 2)
    best = mesh
    for _ in range(30):
        out = _cluster(mesh, lo, extent / cells)
        best = out
        if len(out.faces) <= max_faces or cells <= 2:
            break
        cells = max(2, int(cells * 0.8))
    return best


def _cluster(mesh: TriangleMesh, origin: np.ndarray, cell: float) -> TriangleMesh:
    cells = np.floor((mesh.vertices - origin) / cell).astype(np.int64)
    n = int(cells.max()) + 1 if len(cells) else 1
    keys = (cells[:, 0] * n + cells[:, 1]) * n + cells[:, 2]
    _, inverse, counts = np.unique(keys, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    sums = np.zeros((len(counts), 3))
    np.add.at(sums, inverse, mesh.vertices)
    vertices = sums / counts[:, None]
    faces = inverse[mesh.faces]
    keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
    return TriangleMesh(vertices, faces[keep])


def merge_vertices(vertices: np.ndarray, faces: np.ndarray) -> TriangleMesh:
    """The same triangles with bit-identical vertices shared (STL files repeat every corner)."""
    v = np.ascontiguousarray(vertices)
    _, first, inverse = np.unique(v.view(np.dtype((np.void, v.dtype.itemsize * 3))).reshape(-1),
                                  return_index=True, return_inverse=True)
    return TriangleMesh(v[first].astype(float), inverse.reshape(-1)[faces])
