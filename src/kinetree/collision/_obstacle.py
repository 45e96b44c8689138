"""What describing an obstacle needs below the scene and its readers: :class:`SceneError`, the primitive
kinds a MoveIt scene names, and a pose from a position and a unit quaternion."""

from __future__ import annotations

from typing import Any

import numpy as np

from kinetree._errors import KinetreeError
from kinetree.spatial import homogeneous, quat_xyzw_to_matrix

__all__ = ["PRIMITIVES", "UNIT_TOL", "SceneError", "quaternion_pose"]

#: how far a pose's quaternion (or rotation) may be from unit length (orthonormal)
UNIT_TOL = 1e-6
#: the primitive types of a MoveIt collision object (``shape_msgs/SolidPrimitive``) kinetree reads
PRIMITIVES = ("box", "sphere", "cylinder")


class SceneError(KinetreeError, ValueError):
    """A scene file or obstacle that cannot be used: ``file:line: …`` and the object's id."""


def quaternion_pose(position: Any, orientation: Any, what: str) -> np.ndarray:
    """``T (4, 4)`` of a position ``[x, y, z]`` and a unit quaternion ``[x, y, z, w]``."""
    p = np.asarray(position, dtype=float).reshape(-1)
    q = np.asarray(orientation, dtype=float).reshape(-1)
    if p.shape != (3,) or q.shape != (4,) or not np.all(np.isfinite(p)) or not np.all(np.isfinite(q)):
        raise SceneError(f"{what}: a pose is a position [x, y, z] and an orientation [x, y, z, w]")
    n = float(np.linalg.norm(q))
    if abs(n - 1.0) > UNIT_TOL:
        raise SceneError(f"{what}: the orientation {q.tolist()} is not a unit quaternion (|q| = {n:.9g})")
    return homogeneous(quat_xyzw_to_matrix(q), p)
