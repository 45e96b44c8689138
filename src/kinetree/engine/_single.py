"""numba kernels for ONE configuration: the plan's steps walked in scalars, no per-robot compilation.

A single configuration has nothing to vectorise across, and its cost from Python is mostly the call
itself (entering compiled code, allocating the output; benchmarks/results.md), so these kernels are
generic over robots (compiled once, cached on disk, shared by every robot: no per-robot compilation).
sin/cos as the batched kernels: the polynomial of :mod:`kinetree.engine._kernels` for revolute joints
about ±x, ±y, ±z (libm beyond 1e5 rad), libm for other axes and planar joints. The current pose is carried in 12 scalars along each
chain (reloaded from ``out`` only where the tree branches).
Compiled eagerly for one signature each: :mod:`kinetree.engine._engine` calls the compiled entry point
directly, skipping the dispatcher's type resolution: it passes float64 arrays of the signature's
dimensions (the entry point does not check them) and the kernels check shapes and strides themselves.
Imported only by :mod:`kinetree.engine._engine`.
"""

from __future__ import annotations

import math

import numba as nb

from kinetree.engine._kernels import BIG, _sincos

from kinetree.engine._plan import FIXED, FLOATING, PLANAR, PRISM_ALIGNED, PRISM_GENERAL, REV_ALIGNED, STEP

__all__ = ["fk_one_all", "fk_one_link"]

_FM = {"contract"}
_STEPS = nb.from_dtype(STEP)[::1]  # the plan: one record per step


@nb.njit(cache=True, inline="always", nogil=True, error_model="numpy", boundscheck=False, fastmath=_FM)
def _own(q, out):  # noqa: ANN001, ANN202
    """``q``, or a copy of it when its bytes overlap ``out``'s (``_walk`` reads q while writing out)."""
    a = q.ctypes.data
    b = a + (q.shape[0] - 1) * q.strides[0]
    lo, hi = min(a, b), max(a, b) + 8
    o = out.ctypes.data
    if hi > o and lo < o + 8 * out.size:
        return q.copy()
    return q


@nb.njit(cache=True, inline="always", error_model="numpy", boundscheck=False, fastmath=_FM)
def _pick(i, a, b, c):  # noqa: ANN001, ANN202
    return a if i == 0 else (b if i == 1 else c)


@nb.njit(cache=True, inline="always", nogil=True, error_model="numpy", boundscheck=False, fastmath=_FM)
def _walk(q, steps, out, jac, J, frame, point, keep=False):  # noqa: ANN001, ANN202, C901, PLR0913 - by joint kind
    """The plan's steps; step k's pose goes to ``out[steps[k].out_index]`` when that is ≥ 0 (parents are read
    back from ``out`` when a step does not continue the previous one); 0, 1 for a non-finite q, 2
    for a zero or extreme quaternion (out then undefined).

    ``jac`` (a constant at each call site: the other branch is compiled away): the plan is a chain and
    instead of storing poses, each joint's world twist columns are added into ``J (6, nv)`` as the walk
    passes it (columns as :mod:`kinetree.engine._jac_kernels`), then turned into ``frame`` (1 or 2) at
    ``point`` by :func:`to_frame`; ``J`` must be zero on entry. The link's pose then goes to ``out`` only with
    ``keep`` (a constant too)."""
    for j in range(q.shape[0]):
        if not math.isfinite(q[j]):
            return 1
    cur = 0  # the slot whose pose the scalars hold: the root (identity) before the first step
    r00, r01, r02, t0 = 1.0, 0.0, 0.0, 0.0
    r10, r11, r12, t1 = 0.0, 1.0, 0.0, 0.0
    r20, r21, r22, t2 = 0.0, 0.0, 1.0, 0.0
    for k in range(steps.shape[0]):
        par = max(steps[k].parent, 0)  # -1: the root, slot 0
        if par != cur:
            P = out[par]
            r00, r01, r02, t0 = P[0, 0], P[0, 1], P[0, 2], P[0, 3]
            r10, r11, r12, t1 = P[1, 0], P[1, 1], P[1, 2], P[1, 3]
            r20, r21, r22, t2 = P[2, 0], P[2, 1], P[2, 2], P[2, 3]
        O = steps[k].origin  # the origin, 3×4 row-major
        t0 += r00 * O[3] + r01 * O[7] + r02 * O[11]
        t1 += r10 * O[3] + r11 * O[7] + r12 * O[11]
        t2 += r20 * O[3] + r21 * O[7] + r22 * O[11]
        if steps[k].perm:  # a signed permutation (e.g. rpy ±π/2): column j = sign_j · column src_j
            c0, c1, c2 = steps[k].src[0], steps[k].src[1], steps[k].src[2]
            s0, s1, s2 = steps[k].col_sign[0], steps[k].col_sign[1], steps[k].col_sign[2]
            r00, r01, r02 = s0 * _pick(c0, r00, r01, r02), s1 * _pick(c1, r00, r01, r02), s2 * _pick(c2, r00, r01, r02)
            r10, r11, r12 = s0 * _pick(c0, r10, r11, r12), s1 * _pick(c1, r10, r11, r12), s2 * _pick(c2, r10, r11, r12)
            r20, r21, r22 = s0 * _pick(c0, r20, r21, r22), s1 * _pick(c1, r20, r21, r22), s2 * _pick(c2, r20, r21, r22)
        else:
            r00, r01, r02 = r00 * O[0] + r01 * O[4] + r02 * O[8], r00 * O[1] + r01 * O[5] + r02 * O[9], \
                r00 * O[2] + r01 * O[6] + r02 * O[10]
            r10, r11, r12 = r10 * O[0] + r11 * O[4] + r12 * O[8], r10 * O[1] + r11 * O[5] + r12 * O[9], \
                r10 * O[2] + r11 * O[6] + r12 * O[10]
            r20, r21, r22 = r20 * O[0] + r21 * O[4] + r22 * O[8], r20 * O[1] + r21 * O[5] + r22 * O[9], \
                r20 * O[2] + r21 * O[6] + r22 * O[10]
        kind = steps[k].motion
        if jac and kind == PLANAR:  # u e1 + w e2 in the joint frame
            col, e1, e2 = steps[k].v_start, steps[k].e1, steps[k].e2
            J[0, col] += r00 * e1[0] + r01 * e1[1] + r02 * e1[2]
            J[1, col] += r10 * e1[0] + r11 * e1[1] + r12 * e1[2]
            J[2, col] += r20 * e1[0] + r21 * e1[1] + r22 * e1[2]
            J[0, col + 1] += r00 * e2[0] + r01 * e2[1] + r02 * e2[2]
            J[1, col + 1] += r10 * e2[0] + r11 * e2[1] + r12 * e2[2]
            J[2, col + 1] += r20 * e2[0] + r21 * e2[1] + r22 * e2[2]
        elif jac and kind == FLOATING:  # the joint frame's axes
            col = steps[k].v_start
            J[0, col], J[1, col], J[2, col] = J[0, col] + r00, J[1, col] + r10, J[2, col] + r20
            J[0, col + 1], J[1, col + 1], J[2, col + 1] = J[0, col + 1] + r01, J[1, col + 1] + r11, J[2, col + 1] + r21
            J[0, col + 2], J[1, col + 2], J[2, col + 2] = J[0, col + 2] + r02, J[1, col + 2] + r12, J[2, col + 2] + r22
        if kind != FIXED:
            start, mult, off = steps[k].q_start, steps[k].multiplier, steps[k].offset
            v = mult * q[start] + off
            ax = steps[k].axis_index
            if kind == REV_ALIGNED:
                v *= steps[k].axis_sign
                s, c = _sincos(v) if abs(v) <= BIG else (math.sin(v), math.cos(v))
                if ax == 0:
                    r01, r02 = c * r01 + s * r02, c * r02 - s * r01
                    r11, r12 = c * r11 + s * r12, c * r12 - s * r11
                    r21, r22 = c * r21 + s * r22, c * r22 - s * r21
                elif ax == 1:
                    r02, r00 = c * r02 + s * r00, c * r00 - s * r02
                    r12, r10 = c * r12 + s * r10, c * r10 - s * r12
                    r22, r20 = c * r22 + s * r20, c * r20 - s * r22
                else:
                    r00, r01 = c * r00 + s * r01, c * r01 - s * r00
                    r10, r11 = c * r10 + s * r11, c * r11 - s * r10
                    r20, r21 = c * r20 + s * r21, c * r21 - s * r20
            elif kind == PRISM_ALIGNED:
                v *= steps[k].axis_sign
                if ax == 0:
                    t0, t1, t2 = t0 + v * r00, t1 + v * r10, t2 + v * r20
                elif ax == 1:
                    t0, t1, t2 = t0 + v * r01, t1 + v * r11, t2 + v * r21
                else:
                    t0, t1, t2 = t0 + v * r02, t1 + v * r12, t2 + v * r22
            else:  # the motion as a 3×4 (m0 m1 m2 | m9 / m3 m4 m5 | m10 / m6 m7 m8 | m11)
                m0, m1, m2, m3, m4, m5, m6, m7, m8 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
                m9, m10, m11 = 0.0, 0.0, 0.0
                nx, ny, nz = steps[k].axis[0], steps[k].axis[1], steps[k].axis[2]
                if kind == PRISM_GENERAL:
                    m9, m10, m11 = v * nx, v * ny, v * nz
                elif kind == FLOATING:
                    qx, qy = mult * q[start + 3] + off, mult * q[start + 4] + off
                    qz, qw = mult * q[start + 5] + off, mult * q[start + 6] + off
                    nn = qx * qx + qy * qy + qz * qz + qw * qw
                    if not (nn >= 1e-290 and nn <= 1e290):  # zero, or 2 / nn would lose range: the caller
                        return 2  # takes the reference (its result, or its error)
                    f = 2.0 / nn
                    m0, m1, m2 = 1.0 - f * (qy * qy + qz * qz), f * (qx * qy - qz * qw), f * (qx * qz + qy * qw)
                    m3, m4, m5 = f * (qx * qy + qz * qw), 1.0 - f * (qx * qx + qz * qz), f * (qy * qz - qx * qw)
                    m6, m7, m8 = f * (qx * qz - qy * qw), f * (qy * qz + qx * qw), 1.0 - f * (qx * qx + qy * qy)
                    m9, m10, m11 = v, mult * q[start + 1] + off, mult * q[start + 2] + off
                else:  # general revolute, or planar (the rotation about its normal, then u e1 + w e2)
                    th = mult * q[start + 2] + off if kind == PLANAR else v
                    s, c = math.sin(th), math.cos(th)  # libm, as the batched kernels for these
                    t = 1.0 - c
                    m0, m1, m2 = c + t * nx * nx, t * nx * ny - s * nz, t * nx * nz + s * ny
                    m3, m4, m5 = t * nx * ny + s * nz, c + t * ny * ny, t * ny * nz - s * nx
                    m6, m7, m8 = t * nx * nz - s * ny, t * ny * nz + s * nx, c + t * nz * nz
                    if kind == PLANAR:
                        u, w = v, mult * q[start + 1] + off
                        m9 = u * steps[k].e1[0] + w * steps[k].e2[0]
                        m10 = u * steps[k].e1[1] + w * steps[k].e2[1]
                        m11 = u * steps[k].e1[2] + w * steps[k].e2[2]
                t0 += r00 * m9 + r01 * m10 + r02 * m11
                t1 += r10 * m9 + r11 * m10 + r12 * m11
                t2 += r20 * m9 + r21 * m10 + r22 * m11
                r00, r01, r02 = r00 * m0 + r01 * m3 + r02 * m6, r00 * m1 + r01 * m4 + r02 * m7, \
                    r00 * m2 + r01 * m5 + r02 * m8
                r10, r11, r12 = r10 * m0 + r11 * m3 + r12 * m6, r10 * m1 + r11 * m4 + r12 * m7, \
                    r10 * m2 + r11 * m5 + r12 * m8
                r20, r21, r22 = r20 * m0 + r21 * m3 + r22 * m6, r20 * m1 + r21 * m4 + r22 * m7, \
                    r20 * m2 + r21 * m5 + r22 * m8
        if jac and kind != FIXED:  # the joint's twists at the child frame
            col, m = steps[k].v_start, steps[k].multiplier
            if kind == FLOATING:  # rotations about the child frame's axes
                add_rotation(J, col + 3, 1.0, t0, t1, t2, r00, r10, r20)
                add_rotation(J, col + 4, 1.0, t0, t1, t2, r01, r11, r21)
                add_rotation(J, col + 5, 1.0, t0, t1, t2, r02, r12, r22)
            else:
                if kind == PLANAR:
                    col += 2
                nx, ny, nz = steps[k].axis[0], steps[k].axis[1], steps[k].axis[2]
                wx, wy, wz = r00 * nx + r01 * ny + r02 * nz, r10 * nx + r11 * ny + r12 * nz, r20 * nx + r21 * ny + r22 * nz
                if kind == PRISM_ALIGNED or kind == PRISM_GENERAL:
                    J[0, col] += m * wx
                    J[1, col] += m * wy
                    J[2, col] += m * wz
                else:
                    add_rotation(J, col, m, t0, t1, t2, wx, wy, wz)
        cur = steps[k].child
        lo = steps[k].out_index
        if lo >= 0 and (keep or not jac):
            A = out[lo]
            A[0, 0], A[0, 1], A[0, 2], A[0, 3] = r00, r01, r02, t0
            A[1, 0], A[1, 1], A[1, 2], A[1, 3] = r10, r11, r12, t1
            A[2, 0], A[2, 1], A[2, 2], A[2, 3] = r20, r21, r22, t2
            A[3, 0], A[3, 1], A[3, 2], A[3, 3] = 0.0, 0.0, 0.0, 1.0
    if jac and frame != 0:
        to_frame(J, (r00, r01, r02, t0, r10, r11, r12, t1, r20, r21, r22, t2), frame, point)
    return 0


@nb.njit(cache=True, inline="always", nogil=True, error_model="numpy", boundscheck=False, fastmath=_FM)
def add_rotation(J, col, m, px, py, pz, wx, wy, wz):  # noqa: ANN001, ANN201
    """``m ×`` the twist of a rotation ω about a line through p, ``(p × ω, ω)``, into column ``col``."""
    J[0, col] += m * (py * wz - pz * wy)
    J[1, col] += m * (pz * wx - px * wz)
    J[2, col] += m * (px * wy - py * wx)
    J[3, col] += m * wx
    J[4, col] += m * wy
    J[5, col] += m * wz


@nb.njit(cache=True, inline="always", nogil=True, error_model="numpy", boundscheck=False, fastmath=_FM)
def to_frame(J, L, frame, point):  # noqa: ANN001, ANN201
    """World twist columns ``J (6, nv)`` to frame 1 (the velocity of ``point``, given in the link frame,
    with base axes) or 2 (the link's body twist at ``point``), ``L`` the link's pose (12 scalars, rows
    of the rotation with the translation last)."""
    qx, qy, qz = point[0], point[1], point[2]
    Px = L[3] + L[0] * qx + L[1] * qy + L[2] * qz
    Py = L[7] + L[4] * qx + L[5] * qy + L[6] * qz
    Pz = L[11] + L[8] * qx + L[9] * qy + L[10] * qz
    for c in range(J.shape[1]):
        wx, wy, wz = J[3, c], J[4, c], J[5, c]
        vx = J[0, c] + wy * Pz - wz * Py  # v_point = v + ω × P
        vy = J[1, c] + wz * Px - wx * Pz
        vz = J[2, c] + wx * Py - wy * Px
        if frame == 2:  # the link's axes
            vx, vy, vz = (L[0] * vx + L[4] * vy + L[8] * vz, L[1] * vx + L[5] * vy + L[9] * vz,
                          L[2] * vx + L[6] * vy + L[10] * vz)
            wx, wy, wz = (L[0] * wx + L[4] * wy + L[8] * wz, L[1] * wx + L[5] * wy + L[9] * wz,
                          L[2] * wx + L[6] * wy + L[10] * wz)
            J[3, c], J[4, c], J[5, c] = wx, wy, wz
        J[0, c], J[1, c], J[2, c] = vx, vy, vz


@nb.njit(nb.int64(nb.float64[:], _STEPS, nb.float64[:, :, :], nb.int64), cache=True,
         error_model="numpy", boundscheck=False, fastmath=_FM)
def fk_one_all(q, steps, out, nq):  # noqa: ANN001, ANN201
    """Every link of one configuration ``q (nq,)`` into ``out (n_links, 4, 4)`` by the plan's
    ``steps_all`` (slot = link index); 0, an error code of ``_walk``, or 3: ``q`` or ``out`` of another
    shape, or ``out`` not C-contiguous (nothing written)."""
    n = steps.shape[0] + 1
    if (q.shape[0] != nq or out.shape[0] != n or out.shape[1] != 4 or out.shape[2] != 4
            or out.strides[2] != 8 or out.strides[1] != 32 or (n > 1 and out.strides[0] != 128)):
        return 3  # (numpy calls an array C-contiguous whatever the stride of a dimension of length 1)
    q = _own(q, out)
    for r in range(4):
        for c in range(4):
            out[0, r, c] = 1.0 if r == c else 0.0
    return _walk(q, steps, out, False, out[0], 0, q)


@nb.njit(nb.int64(nb.float64[:], _STEPS, nb.float64[:, :], nb.int64), cache=True,
         error_model="numpy", boundscheck=False, fastmath=_FM)
def fk_one_link(q, steps, out, nq):  # noqa: ANN001, ANN201
    """One link of one configuration into ``out (4, 4)`` by the plan's ``steps_to(link)`` (a chain:
    the scalars carry the pose, only the last step is written); error codes as :func:`fk_one_all`."""
    if (q.shape[0] != nq or out.shape[0] != 4 or out.shape[1] != 4 or out.strides[1] != 8
            or out.strides[0] != 32):
        return 3
    return _walk(_own(q, out), steps, out[None, :, :], False, out, 0, q)
