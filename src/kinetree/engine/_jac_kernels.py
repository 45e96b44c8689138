"""numba kernels of the Jacobian of one link: the FK walk of :mod:`kinetree.engine._single` over the
link's root path (every step's pose kept), then each joint's twist columns, then the frame.

Columns as :func:`kinetree.engine.jacobian` (docs/conventions.md, "Jacobians"): a revolute joint
``(p × ω, ω)`` with ω = R_child · axis and p its child origin, a prismatic one ``(R_child · axis, 0)``, a
planar one ``(R_joint e1, R_joint e2)`` then its rotation, a floating one the joint frame's axes then the
child frame's rotations; a mimic joint adds ``multiplier ×`` to its leader's column. Frames: 0 world
(twists at the base origin), 1 local_world_aligned, 2 local. Imported only by the engine.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from kinetree.engine._plan import FIXED, FLOATING, PLANAR, PRISM_ALIGNED, PRISM_GENERAL, STEP
from kinetree.engine._single import _walk

__all__ = ["jacobian_batch", "jacobian_one"]

_FM = {"contract"}
_jit = nb.njit(cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath=_FM)
_inline = nb.njit(cache=True, inline="always", error_model="numpy", boundscheck=False, fastmath=_FM)


@_inline
def _add_rotation(J, col, m, px, py, pz, wx, wy, wz):  # noqa: ANN001, ANN202
    J[0, col] += m * (py * wz - pz * wy)
    J[1, col] += m * (pz * wx - px * wz)
    J[2, col] += m * (px * wy - py * wx)
    J[3, col] += m * wx
    J[4, col] += m * wy
    J[5, col] += m * wz


@_inline
def _one(q, steps, poses, J, frame, point):  # noqa: ANN001, ANN202, C901
    """The Jacobian of one configuration into ``J (6, nv)``; 0, or the error code of ``_walk``."""
    err = _walk(q, steps, poses)
    if err:
        return err
    for r in range(6):
        for c in range(J.shape[1]):
            J[r, c] = 0.0
    K = steps.shape[0]
    for k in range(K):
        kind = steps[k].motion
        if kind == FIXED:
            continue
        col, m = steps[k].v_start, steps[k].multiplier
        C = poses[k]
        px, py, pz = C[0, 3], C[1, 3], C[2, 3]
        axis = steps[k].axis
        ax, ay, az = axis[0], axis[1], axis[2]
        if kind == PLANAR or kind == FLOATING:  # the joint frame: the parent pose times the origin
            O = steps[k].origin
            Rj = np.empty((3, 3))
            for r in range(3):
                a0, a1, a2 = (1.0 if r == 0 else 0.0), (1.0 if r == 1 else 0.0), (1.0 if r == 2 else 0.0)
                if k > 0:
                    a0, a1, a2 = poses[k - 1, r, 0], poses[k - 1, r, 1], poses[k - 1, r, 2]
                for c in range(3):
                    Rj[r, c] = a0 * O[c] + a1 * O[4 + c] + a2 * O[8 + c]
            if kind == PLANAR:
                for r in range(3):
                    J[r, col] += Rj[r, 0] * steps[k].e1[0] + Rj[r, 1] * steps[k].e1[1] + Rj[r, 2] * steps[k].e1[2]
                    J[r, col + 1] += Rj[r, 0] * steps[k].e2[0] + Rj[r, 1] * steps[k].e2[1] + Rj[r, 2] * steps[k].e2[2]
                col += 2
            else:
                for j in range(3):
                    for r in range(3):
                        J[r, col + j] += Rj[r, j]
                    _add_rotation(J, col + 3 + j, 1.0, px, py, pz, C[0, j], C[1, j], C[2, j])
                continue
        wx = C[0, 0] * ax + C[0, 1] * ay + C[0, 2] * az
        wy = C[1, 0] * ax + C[1, 1] * ay + C[1, 2] * az
        wz = C[2, 0] * ax + C[2, 1] * ay + C[2, 2] * az
        if kind == PRISM_ALIGNED or kind == PRISM_GENERAL:
            J[0, col] += m * wx
            J[1, col] += m * wy
            J[2, col] += m * wz
        else:
            _add_rotation(J, col, m, px, py, pz, wx, wy, wz)
    if frame == 0:
        return 0
    L = poses[K - 1]
    qx, qy, qz = point[0], point[1], point[2]
    Px = L[0, 3] + L[0, 0] * qx + L[0, 1] * qy + L[0, 2] * qz
    Py = L[1, 3] + L[1, 0] * qx + L[1, 1] * qy + L[1, 2] * qz
    Pz = L[2, 3] + L[2, 0] * qx + L[2, 1] * qy + L[2, 2] * qz
    for c in range(J.shape[1]):
        wx, wy, wz = J[3, c], J[4, c], J[5, c]
        vx = J[0, c] + wy * Pz - wz * Py  # v_point = v + ω × P
        vy = J[1, c] + wz * Px - wx * Pz
        vz = J[2, c] + wx * Py - wy * Px
        if frame == 2:  # the link's axes
            vx, vy, vz = (L[0, 0] * vx + L[1, 0] * vy + L[2, 0] * vz, L[0, 1] * vx + L[1, 1] * vy + L[2, 1] * vz,
                          L[0, 2] * vx + L[1, 2] * vy + L[2, 2] * vz)
            wx, wy, wz = (L[0, 0] * wx + L[1, 0] * wy + L[2, 0] * wz, L[0, 1] * wx + L[1, 1] * wy + L[2, 1] * wz,
                          L[0, 2] * wx + L[1, 2] * wy + L[2, 2] * wz)
            J[3, c], J[4, c], J[5, c] = wx, wy, wz
        J[0, c], J[1, c], J[2, c] = vx, vy, vz
    return 0


@_jit
def jacobian_batch(q, steps, J, frame, points, errs):  # noqa: ANN001, ANN201
    """Row b of ``q (B, nq)`` into ``J[b] (6, nv)`` with the reference point ``points[b]`` (or
    ``points[0]`` for every row when there is one); each row's error code into ``errs[b]``, their OR returned."""
    poses = np.empty((steps.shape[0], 4, 4))
    err = 0
    for b in range(q.shape[0]):
        e = _one(q[b], steps, poses, J[b], frame, points[b if points.shape[0] > 1 else 0])
        errs[b] = e
        err |= e
    return err


@nb.njit(nb.int64(nb.float64[:], nb.from_dtype(STEP)[::1], nb.float64[:, ::1], nb.int64, nb.float64[::1]),
         cache=True, error_model="numpy", boundscheck=False, fastmath=_FM)
def jacobian_one(q, steps, J, frame, point):  # noqa: ANN001, ANN201
    """One configuration ``q (nq,)`` into ``J (6, nv)``; 0 or the error code (J then undefined). Compiled
    eagerly: the engine calls its entry point, with exactly these types."""
    poses = np.empty((steps.shape[0], 4, 4))
    return _one(q, steps, poses, J, frame, point)
