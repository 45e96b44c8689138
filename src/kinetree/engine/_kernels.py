"""numba kernels of the compiled batched FK (imported only by :mod:`kinetree.engine._engine`, on first use).

Configurations are processed in chunks of ``CHUNK``, the pose of every slot kept structure-of-arrays
``(12, CHUNK)`` (3×3 rotation row-major, then translation) so that each step is a loop over the
chunk that LLVM vectorises. sin/cos: a branchless polynomial (Cody–Waite reduction by π/2 in three
parts, musl/fdlibm kernel coefficients, quadrant by arithmetic), |error| ≤ ~2e-16 for |x| ≤ 1e5;
a chunk holding a larger angle uses libm for that step. Compiled lazily, cached on disk.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from kinetree.engine._plan import FIXED, FLOATING, PLANAR, PRISM_ALIGNED, PRISM_GENERAL, REV_ALIGNED

__all__ = ["CHUNK", "NEXT", "DONE", "N_CHUNKS", "ERRORS", "atomic_load", "fetch_add", "fetch_or", "fk_claim", "fk_range",
           "fk_serial", "sincos_array"]

CHUNK = 128
_EXP = 0x7FF0000000000000
BIG = 1e5
_INVPIO2 = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e+00
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_3 = 2.02226624879595063154e-21
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11

# contract: FMA fusion only (every other IEEE rule kept: the reduction and the NaN checks rely on them)
_FM = {"contract"}
_jit = nb.njit(cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath=_FM)


def _atomic(op: str):  # noqa: ANN202
    """An intrinsic ``f(arr, i, v) -> old arr[i]`` doing ``arr[i] = arr[i] <op> v`` atomically (int64 arrays)."""

    @intrinsic
    def fetch(typingctx, arr, idx, val):  # noqa: ANN001, ANN202
        if not (isinstance(arr, types.Array) and arr.dtype == types.int64):
            return None

        def codegen(context, builder, signature, args):  # noqa: ANN001, ANN202
            a, i, v = args
            aryty = signature.args[0]
            ary = context.make_array(aryty)(context, builder, a)
            ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [i])
            return builder.atomic_rmw(op, ptr, v, "seq_cst")

        return types.int64(arr, types.intp, types.int64), codegen

    return fetch


fetch_add, fetch_or = _atomic("add"), _atomic("or")
#: the fields of a shared batch state (int64 array): next chunk to claim, chunks done, chunks, error bits
NEXT, DONE, N_CHUNKS, ERRORS = range(4)


@nb.njit(cache=True, nogil=True)
def atomic_load(state, i):  # noqa: ANN001, ANN201
    """``state[i]`` read atomically (with the ordering of the writes before it)."""
    return fetch_add(state, i, 0)


@nb.njit(cache=True, inline="always", error_model="numpy", fastmath=_FM)
def _sincos(x):  # noqa: ANN001, ANN202
    fn = np.floor(x * _INVPIO2 + 0.5)
    r = ((x - fn * _PIO2_1) - fn * _PIO2_2) - fn * _PIO2_3
    z = r * r
    w = z * z
    sr = _S2 + z * (_S3 + z * _S4) + z * w * (_S5 + z * _S6)
    s = r + z * r * (_S1 + z * sr)
    cr = z * (_C1 + z * (_C2 + z * _C3)) + w * w * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    ww = 1.0 - hz
    c = ww + (((1.0 - ww) - hz) + z * cr)
    n4 = fn - 4.0 * np.floor(fn * 0.25)  # quadrant 0..3 as a float (no int conversion: vectorises)
    odd = n4 == 1.0 or n4 == 3.0
    sign_s = -1.0 if n4 >= 2.0 else 1.0
    sign_c = -1.0 if (n4 == 1.0 or n4 == 2.0) else 1.0
    return (c if odd else s) * sign_s, (s if odd else c) * sign_c


@_jit
def sincos_array(x, s_out, c_out):  # noqa: ANN001, ANN201
    """``s_out[:] = sin(x)``, ``c_out[:] = cos(x)`` with the kernels' polynomial (tests compare it)."""
    for i in range(x.shape[0]):
        s_out[i], c_out[i] = _sincos(x[i])
    for i in range(x.shape[0]):
        if abs(x[i]) > BIG:
            s_out[i], c_out[i] = math.sin(x[i]), math.cos(x[i])


@_jit
def _values(q, b0, n, start, mult, off, v):  # noqa: ANN001, ANN202
    if mult == 1.0 and off == 0.0:
        for i in range(n):
            v[i] = q[b0 + i, start]
    else:
        for i in range(n):
            v[i] = mult * q[b0 + i, start] + off


@_jit
def _cs(v, n, cs):  # noqa: ANN001, ANN202
    big = False
    for i in range(n):
        s, c = _sincos(v[i])
        cs[0, i] = s
        cs[1, i] = c
        big |= abs(v[i]) > BIG
    if big:
        for i in range(n):
            if abs(v[i]) > BIG:
                cs[0, i], cs[1, i] = math.sin(v[i]), math.cos(v[i])


@_jit
def _origin(steps, k, st, n):  # noqa: ANN001, ANN202
    """Child slot = parent slot @ origin of step k."""
    A = st[steps[k].child]
    par = steps[k].parent
    O = steps[k].origin
    if par < 0:
        for rr in range(3):
            for cc in range(4):
                a = A[3 * rr + cc] if cc < 3 else A[9 + rr]
                for i in range(n):
                    a[i] = O[4 * rr + cc]
        return
    P = st[par]
    if steps[k].perm:
        c0, c1, c2 = steps[k].src[0], steps[k].src[1], steps[k].src[2]
        s0, s1, s2 = steps[k].col_sign[0], steps[k].col_sign[1], steps[k].col_sign[2]
        ox, oy, oz = O[3], O[7], O[11]
        for rr in range(3):
            pa, pb, pc, pt = P[3 * rr], P[3 * rr + 1], P[3 * rr + 2], P[9 + rr]
            x0, x1, x2 = P[3 * rr + c0], P[3 * rr + c1], P[3 * rr + c2]
            a0, a1, a2, at = A[3 * rr], A[3 * rr + 1], A[3 * rr + 2], A[9 + rr]
            for i in range(n):
                at[i] = pa[i] * ox + pb[i] * oy + pc[i] * oz + pt[i]
                a0[i] = s0 * x0[i]
                a1[i] = s1 * x1[i]
                a2[i] = s2 * x2[i]
        return
    for rr in range(3):
        pa, pb, pc, pt = P[3 * rr], P[3 * rr + 1], P[3 * rr + 2], P[9 + rr]
        for cc in range(4):
            o0, o1, o2 = O[cc], O[4 + cc], O[8 + cc]
            a = A[3 * rr + cc] if cc < 3 else A[9 + rr]
            if cc < 3:
                for i in range(n):
                    a[i] = pa[i] * o0 + pb[i] * o1 + pc[i] * o2
            else:
                for i in range(n):
                    a[i] = pa[i] * o0 + pb[i] * o1 + pc[i] * o2 + pt[i]


@_jit
def _general_motion(kind, steps, k, v3, n, m, bad):  # noqa: ANN001, ANN202
    """m (12, n): the motion M as 3×4 per configuration (general axis, planar, floating)."""
    ax, ay, az = steps[k].axis[0], steps[k].axis[1], steps[k].axis[2]
    for i in range(n):
        for r in range(12):
            m[r, i] = 0.0
        m[0, i] = m[4, i] = m[8, i] = 1.0
        if kind == PRISM_GENERAL:
            d = v3[0, i]
            m[9, i], m[10, i], m[11, i] = d * ax, d * ay, d * az
            continue
        if kind == FLOATING:
            x, y, z, w = v3[3, i], v3[4, i], v3[5, i], v3[6, i]
            nn = x * x + y * y + z * z + w * w
            if not (nn >= 1e-290 and nn <= 1e290):  # zero, or 2 / nn would lose range: the reference
                bad[0] = 2
                continue
            f = 2.0 / nn
            m[0, i], m[1, i], m[2, i] = 1.0 - f * (y * y + z * z), f * (x * y - z * w), f * (x * z + y * w)
            m[3, i], m[4, i], m[5, i] = f * (x * y + z * w), 1.0 - f * (x * x + z * z), f * (y * z - x * w)
            m[6, i], m[7, i], m[8, i] = f * (x * z - y * w), f * (y * z + x * w), 1.0 - f * (x * x + y * y)
            m[9, i], m[10, i], m[11, i] = v3[0, i], v3[1, i], v3[2, i]
            continue
        th = v3[2, i] if kind == PLANAR else v3[0, i]
        s, c = math.sin(th), math.cos(th)
        t = 1.0 - c
        m[0, i], m[1, i], m[2, i] = c + t * ax * ax, t * ax * ay - s * az, t * ax * az + s * ay
        m[3, i], m[4, i], m[5, i] = t * ax * ay + s * az, c + t * ay * ay, t * ay * az - s * ax
        m[6, i], m[7, i], m[8, i] = t * ax * az - s * ay, t * ay * az + s * ax, c + t * az * az
        if kind == PLANAR:
            u, vv = v3[0, i], v3[1, i]
            for r in range(3):
                m[9 + r, i] = u * steps[k].e1[r] + vv * steps[k].e2[r]


@_jit
def _apply_general(A, m, n):  # noqa: ANN001, ANN202
    for i in range(n):
        for rr in range(3):
            a0, a1, a2 = A[3 * rr, i], A[3 * rr + 1, i], A[3 * rr + 2, i]
            for cc in range(3):
                A[3 * rr + cc, i] = a0 * m[cc, i] + a1 * m[3 + cc, i] + a2 * m[6 + cc, i]
            A[9 + rr, i] += a0 * m[9, i] + a1 * m[10, i] + a2 * m[11, i]


@_jit
def _chunk(q, qbits, b0, n, steps, st, cs, v3, m, out, root_pos, bad):  # noqa: ANN001, ANN202
    nq = q.shape[1]
    top = 0  # the largest exponent field: all ones only for inf and nan (integer max vectorises)
    for j in range(b0 * nq, (b0 + n) * nq):
        top = max(top, qbits[j] & _EXP)
    if top == _EXP:
        return 1
    bad[0] = 0
    for k in range(steps.shape[0]):
        _origin(steps, k, st, n)
        kind = steps[k].motion
        if kind == FIXED:
            pass
        elif kind == REV_ALIGNED or kind == PRISM_ALIGNED:
            _values(q, b0, n, steps[k].q_start, steps[k].multiplier, steps[k].offset, v3[0])
            A = st[steps[k].child]
            ax = steps[k].axis_index
            sg = steps[k].axis_sign
            if kind == PRISM_ALIGNED:
                for rr in range(3):
                    col, pt, v = A[3 * rr + ax], A[9 + rr], v3[0]
                    for i in range(n):
                        pt[i] += (sg * v[i]) * col[i]
            else:
                v = v3[0]
                if sg < 0:
                    for i in range(n):
                        v[i] = -v[i]
                _cs(v, n, cs)
                a, b = (ax + 1) % 3, (ax + 2) % 3
                sn, cn = cs[0], cs[1]
                for rr in range(3):
                    xa, xb = A[3 * rr + a], A[3 * rr + b]
                    for i in range(n):
                        ta, tb = xa[i], xb[i]
                        xa[i] = cn[i] * ta + sn[i] * tb
                        xb[i] = cn[i] * tb - sn[i] * ta
        else:
            nv = 7 if kind == FLOATING else (3 if kind == PLANAR else 1)
            for j in range(nv):
                _values(q, b0, n, steps[k].q_start + j, steps[k].multiplier, steps[k].offset, v3[j])
            _general_motion(kind, steps, k, v3, n, m, bad)
            if bad[0]:
                return bad[0]
            _apply_general(st[steps[k].child], m, n)
        lo = steps[k].out_index
        if lo >= 0:
            A = st[steps[k].child]
            for i in range(n):
                b = b0 + i
                out[b, lo, 0, 0], out[b, lo, 0, 1], out[b, lo, 0, 2], out[b, lo, 0, 3] = A[0, i], A[1, i], A[2, i], A[9, i]
                out[b, lo, 1, 0], out[b, lo, 1, 1], out[b, lo, 1, 2], out[b, lo, 1, 3] = A[3, i], A[4, i], A[5, i], A[10, i]
                out[b, lo, 2, 0], out[b, lo, 2, 1], out[b, lo, 2, 2], out[b, lo, 2, 3] = A[6, i], A[7, i], A[8, i], A[11, i]
                out[b, lo, 3, 0] = out[b, lo, 3, 1] = out[b, lo, 3, 2] = 0.0
                out[b, lo, 3, 3] = 1.0
    if root_pos >= 0:
        for i in range(n):
            o = out[b0 + i, root_pos]
            for rr in range(4):
                for cc in range(4):
                    o[rr, cc] = 1.0 if rr == cc else 0.0
    return 0


@_jit
def fk_range(q, steps, n_slots, out, root_pos, c0, c1):  # noqa: ANN001, ANN201
    """FK of the configurations of chunks ``c0 … c1 − 1`` of ``q (B, nq)`` into ``out (B, L, 4, 4)``
    (``root_pos`` ≥ 0: the root's identity goes to that output); 0 or an error code. Releases the GIL:
    :mod:`kinetree.engine._threads` runs ranges of one batch on several threads."""
    B = q.shape[0]
    qbits = q.reshape(-1).view(np.int64)
    bad = np.zeros(1, dtype=np.int64)
    w = min(CHUNK, B)  # small batches: small scratch (no mmap'd buffers per call)
    st = np.empty((n_slots, 12, w))
    cs = np.empty((2, w))
    v3 = np.empty((7, w))
    m = np.empty((12, w))
    err = 0
    for c in range(c0, c1):
        b0 = c * CHUNK
        err |= _chunk(q, qbits, b0, min(CHUNK, B - b0), steps, st, cs, v3, m, out, root_pos, bad)
    return err


@_jit
def fk_claim(q, steps, n_slots, out, root_pos, state):  # noqa: ANN001, ANN201
    """Chunks of ``q`` claimed one at a time from the shared ``state`` (see ``NEXT`` …) until none is
    left, each one's error bits OR-ed into ``state[ERRORS]`` before it counts as done. GIL-free: every
    thread working on one batch runs this on the same ``state``; returns when nothing is left to claim."""
    B = q.shape[0]
    qbits = q.reshape(-1).view(np.int64)
    bad = np.zeros(1, dtype=np.int64)
    w = min(CHUNK, B)
    st = np.empty((n_slots, 12, w))
    cs = np.empty((2, w))
    v3 = np.empty((7, w))
    m = np.empty((12, w))
    n_chunks = state[N_CHUNKS]
    while True:
        c = fetch_add(state, NEXT, 1)
        if c >= n_chunks:
            return 0
        b0 = c * CHUNK
        err = _chunk(q, qbits, b0, min(CHUNK, B - b0), steps, st, cs, v3, m, out, root_pos, bad)
        if err:
            fetch_or(state, ERRORS, err)
        fetch_add(state, DONE, 1)


@_jit
def fk_serial(q, steps, n_slots, out, root_pos):  # noqa: ANN001, ANN201
    """FK of every configuration in ``q (B, nq)`` into ``out (B, L, 4, 4)``, one thread; 0 or an error code."""
    return fk_range(q, steps, n_slots, out, root_pos, 0, (q.shape[0] + CHUNK - 1) // CHUNK)
