"""Primitive meshes are closed, outward-facing and of the URDF's size; decimation bounds the face count."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kinetree.viz._shapes import (
    TriangleMesh,
    box_mesh,
    capsule_mesh,
    cylinder_mesh,
    decimate,
    merge_vertices,
    placeholder_mesh,
    sphere_mesh,
)


def volume(mesh: TriangleMesh) -> float:
    """Signed volume (divergence theorem): positive when the faces point outward."""
    a, b, c = (mesh.vertices[mesh.faces[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def is_closed(mesh: TriangleMesh) -> bool:
    edges = np.concatenate([mesh.faces[:, [0, 1]], mesh.faces[:, [1, 2]], mesh.faces[:, [2, 0]]])
    directed = {tuple(e) for e in edges.tolist()}
    return len(directed) == len(edges) and all((b, a) in directed for a, b in directed)


@pytest.mark.parametrize("mesh, expected", [
    (box_mesh((0.4, 2.0, 0.1)), 0.4 * 2.0 * 0.1),
    (cylinder_mesh(0.05, 1.0, segments=256), math.pi * 0.05 ** 2 * 1.0),
    (sphere_mesh(0.08, segments=128), 4 / 3 * math.pi * 0.08 ** 3),
    (capsule_mesh(0.1, 0.5, segments=128), math.pi * 0.01 * 0.5 + 4 / 3 * math.pi * 0.001),
    (placeholder_mesh(1.0), 4 / 3),
])
def test_primitives_are_closed_outward_and_sized(mesh, expected):
    assert is_closed(mesh)
    assert volume(mesh) == pytest.approx(expected, rel=2e-3)


def test_extents_follow_urdf():
    assert np.allclose(box_mesh((1, 2, 3)).vertices.max(axis=0), (0.5, 1, 1.5))
    assert np.allclose(cylinder_mesh(0.2, 1.0).vertices.max(axis=0)[2], 0.5)  # along z
    assert np.allclose(capsule_mesh(0.2, 1.0).vertices[:, 2].max(), 0.7)   # caps beyond length/2


def test_scaled_mirror_keeps_faces_outward():
    mirrored = box_mesh((1, 1, 1)).scaled((-2.0, 1.0, 1.0))
    assert volume(mirrored) == pytest.approx(2.0)


def test_transformed_maps_points_into_the_parent_frame():
    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    T[:3, 3] = (1, 2, 3)
    out = TriangleMesh(np.array([[1.0, 0, 0]]), np.zeros((0, 3), int)).transformed(T)
    assert np.allclose(out.vertices, [[1, 3, 3]])


def test_decimate_bounds_faces_and_keeps_the_shape():
    dense = sphere_mesh(1.0, segments=200)
    assert len(dense.faces) > 20_000
    small = decimate(dense, 2000)
    assert 100 < len(small.faces) <= 2000
    assert np.allclose(small.vertices.max(axis=0), 1.0, atol=0.1)
    assert volume(small) == pytest.approx(4 / 3 * math.pi, rel=0.1)
    assert decimate(dense, 10 ** 6) is dense


def test_merge_vertices_shares_identical_corners():
    box = box_mesh((1, 1, 1))
    corners = box.vertices[box.faces].reshape(-1, 3).astype(np.float32)
    merged = merge_vertices(corners, np.arange(len(corners)).reshape(-1, 3))
    assert len(merged.vertices) == 8
    assert np.allclose(merged.vertices[merged.faces], box.vertices[box.faces])
