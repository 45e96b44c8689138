"""Bounding boxes of collision shapes and the separating-axis test between two of them (the reference of
the compiled core's box test, which skips the finer tests for pairs whose boxes are apart)."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["boxes_apart", "local_box"]


def local_box(shape: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(centre (3,), half extents (3,))`` of a box holding ``shape``, in its own frame."""
    kind, size = shape.kind, shape.size
    if kind == "box":
        return np.zeros(3), np.asarray(size, dtype=float) / 2
    if kind == "sphere":
        return np.zeros(3), np.full(3, float(size[0]))
    if kind == "cylinder":
        return np.zeros(3), np.array([size[0], size[0], size[1] / 2], dtype=float)
    if kind == "capsule":
        return np.zeros(3), np.array([size[0], size[0], size[1] / 2 + size[0]], dtype=float)
    v = np.asarray(shape.vertices, dtype=float).reshape(-1, 3)
    lo, hi = v.min(axis=0), v.max(axis=0)
    return (lo + hi) / 2, (hi - lo) / 2


def boxes_apart(Ta: np.ndarray, box_a: tuple[np.ndarray, np.ndarray], Tb: np.ndarray,
                box_b: tuple[np.ndarray, np.ndarray], pad: float) -> bool:
    """Whether the boxes of two shapes at ``Ta``, ``Tb (4, 4)`` (box ``a`` grown by ``pad``) are apart along
    one of the 15 axes of the separating-axis test; the |R| terms padded by a relative 1e-9, so that
    near-parallel edges never separate what touches (only "apart" is ever an answer)."""
    Ra, Rb = Ta[:3, :3], Tb[:3, :3]
    ca, cb = Ra @ box_a[0] + Ta[:3, 3], Rb @ box_b[0] + Tb[:3, 3]
    ha, hb = box_a[1] + pad, box_b[1]
    R = Ra.T @ Rb
    A = np.abs(R) + 1e-9
    t = Ra.T @ (cb - ca)
    slack = 1e-9 * (1.0 + np.abs(t).sum())
    if np.any(np.abs(t) > ha + A @ hb + slack):
        return True
    if np.any(np.abs(t @ R) > ha @ A + hb + slack):
        return True
    for i in range(3):
        i1, i2 = (i + 1) % 3, (i + 2) % 3
        for j in range(3):
            j1, j2 = (j + 1) % 3, (j + 2) % 3
            lhs = abs(t[i2] * R[i1, j] - t[i1] * R[i2, j])
            if lhs > ha[i1] * A[i2, j] + ha[i2] * A[i1, j] + hb[j1] * A[i, j2] + hb[j2] * A[i, j1] + slack:
                return True
    return False
