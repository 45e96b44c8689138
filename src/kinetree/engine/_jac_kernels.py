"""numba kernels of the Jacobian of one link: one walk over the link's root path by the walk of
:mod:`kinetree.engine._single` (the pose in scalars), each joint's world twist columns added as it is
passed, then the frame.

Columns as :func:`kinetree.engine.jacobian` (docs/conventions.md, "Jacobians"): a revolute joint
``(p × ω, ω)`` with ω = R_child · axis and p its child origin, a prismatic one ``(R_child · axis, 0)``, a
planar one ``(R_joint e1, R_joint e2)`` then its rotation, a floating one the joint frame's axes then the
child frame's rotations; a mimic joint adds ``multiplier ×`` to its leader's column. Frames: 0 world
(twists at the base origin), 1 local_world_aligned, 2 local. Imported only by the engine.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from kinetree.engine._kernels import DONE, ERRORS, N_CHUNKS, NEXT, fetch_add, fetch_or
from kinetree.engine._plan import STEP
from kinetree.engine._single import _own, _walk

__all__ = ["CHUNK", "jacobian_batch", "jacobian_claim", "jacobian_one", "jacobian_one_at"]

CHUNK = 128  # rows per claimed chunk

_FM = {"contract"}
_jit = nb.njit(cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath=_FM)
_inline = nb.njit(cache=True, inline="always", error_model="numpy", boundscheck=False, fastmath=_FM)


@_inline
def _one(q, steps, J, frame, point):  # noqa: ANN001, ANN202
    """The Jacobian of one configuration into ``J (6, nv)``: J zeroed, then one walk; 0 or its error code."""
    for r in range(6):
        for c in range(J.shape[1]):
            J[r, c] = 0.0
    return _walk(q, steps, J[None, :, :], True, J, frame, point)


@_inline
def _rows(q, steps, J, frame, points, errs, b0, b1):  # noqa: ANN001, ANN202
    err = 0
    for b in range(b0, b1):
        e = _one(q[b], steps, J[b], frame, points[b if points.shape[0] > 1 else 0])
        errs[b] = e
        err |= e
    return err


@_jit
def jacobian_batch(q, steps, J, frame, points, errs, c0, c1):  # noqa: ANN001, ANN201
    """Rows of chunks ``c0 … c1 - 1`` (``CHUNK`` rows each) of ``q (B, nq)`` into ``J[b] (6, nv)`` with the
    reference point ``points[b]`` (or ``points[0]`` for every row when there is one); each row's error code
    into ``errs[b]``, their OR returned."""
    B = q.shape[0]
    return _rows(q, steps, J, frame, points, errs, min(c0 * CHUNK, B), min(c1 * CHUNK, B))


@_jit
def jacobian_claim(q, steps, J, frame, points, errs, state):  # noqa: ANN001, ANN201
    """As :func:`jacobian_batch`, chunks claimed from a shared state (:func:`kinetree.engine._kernels.fk_claim`)."""
    n_chunks = state[N_CHUNKS]
    while True:
        c = fetch_add(state, NEXT, 1)
        if c >= n_chunks:
            return 0
        err = jacobian_batch(q, steps, J, frame, points, errs, c, c + 1)
        if err:
            fetch_or(state, ERRORS, err)
        fetch_add(state, DONE, 1)


_SIG = (nb.float64[:], nb.from_dtype(STEP)[::1], nb.float64[:, ::1], nb.int64, nb.int64, nb.int64)
_ORIGIN = np.zeros(3)


@nb.njit(nb.int64(*_SIG), cache=True, error_model="numpy", boundscheck=False, fastmath=_FM)
def jacobian_one(q, steps, J, frame, nq, nv):  # noqa: ANN001, ANN201
    """One configuration ``q (nq,)`` into ``J (6, nv)`` at the link origin, by the link's plan; 0, the error
    code of the walk (J then undefined), or 3: q or J of another shape, J's rows not contiguous (nothing
    written). Compiled eagerly: the engine calls its entry point, with exactly these types."""
    if q.shape[0] != nq or J.shape[0] != 6 or J.strides[0] != 8 * J.shape[1] or J.shape[1] != nv:
        return 3
    return _one(_own(q, J), steps, J, frame, _ORIGIN)


@_jit
def jacobian_one_at(q, steps, J, frame, nq, nv, point):  # noqa: ANN001, ANN201
    """As :func:`jacobian_one`, at ``point (3,)`` given in the link frame (compiled on first use)."""
    if (q.shape[0] != nq or J.shape[0] != 6 or J.strides[0] != 8 * J.shape[1] or J.shape[1] != nv
            or point.shape[0] != 3):
        return 3
    return _one(_own(q, J), steps, J, frame, point)
