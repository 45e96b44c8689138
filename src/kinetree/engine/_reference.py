"""The exact reference FK over the array form: one vectorised numpy pass over the joints.

``T_root_child = T_root_parent @ T_parent_joint @ M(v)`` for each joint in topological order, with
``v = multiplier · q[q_start:q_start + q_count] + offset``; no loop over configurations. Every compiled
path is tested against this one (docs/conventions.md, "FK paths").
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from kinetree.engine._arrays import KinematicArrays
from kinetree.engine._validate import check_configuration
from kinetree.joints import MotionKind
from kinetree.joints._types import motion_matrix

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["joint_values", "reference_fk"]


def joint_values(arrays: KinematicArrays, q: np.ndarray, i: int) -> np.ndarray:
    """``(*batch, q_count[i])`` the values joint i's motion takes (mimic relations applied)."""
    start = int(arrays.q_start[i])
    values = q[..., start:start + int(arrays.q_count[i])]
    m, o = float(arrays.multiplier[i]), float(arrays.offset[i])
    if m != 1.0 or o != 0.0:
        values = m * values + o
    return values


def _step(arrays: KinematicArrays, q: np.ndarray, i: int, T_root_parent: np.ndarray) -> np.ndarray:
    T_root_joint = T_root_parent @ arrays.T_parent_joint[i]
    kind = int(arrays.kind[i])
    if kind == MotionKind.FIXED:
        return T_root_joint
    M = motion_matrix(MotionKind(kind), arrays.axis[i], arrays.aligned(i), arrays.basis(i),
                      joint_values(arrays, q, i), arrays.joint_names[i])
    return T_root_joint @ M


def reference_fk(arrays: KinematicArrays, q: ArrayLike, link_index: int | None = None) -> np.ndarray:
    """``(*batch, nq) -> (*batch, n_links, 4, 4)`` base-frame poses, or ``(*batch, 4, 4)`` of one link."""
    q = check_configuration(arrays, q)
    batch = q.shape[:-1]
    if link_index is not None:
        T_root_link = np.broadcast_to(np.eye(4), batch + (4, 4)).copy()
        for i in arrays.path_to(link_index):
            T_root_link = _step(arrays, q, i, T_root_link)
        return T_root_link
    Ts_root_link = np.empty(batch + (arrays.n_links, 4, 4))
    Ts_root_link[..., 0, :, :] = np.eye(4)
    for i, parent in enumerate(arrays.parent_indices.tolist()):
        Ts_root_link[..., i + 1, :, :] = _step(arrays, q, i, Ts_root_link[..., parent, :, :])
    return Ts_root_link
