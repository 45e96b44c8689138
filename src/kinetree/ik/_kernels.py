"""numba kernels of the numeric IK: Levenberg–Marquardt on the pose error, every target of a batch and
its seeds in compiled code, targets claimed in chunks by every thread (as the FK batches).

One step at ``q``: the link's pose and its local_world_aligned Jacobian in one walk of the FK plan
(:func:`kinetree.engine._single._walk`); the error ``e = (p_t − p, log(R_t Rᵀ))`` (base axes), weighted
by ``w``; the columns of the joints on the link's path only; ``(JᵀWJ + λI) δ = JᵀWe`` by Cholesky, λ
adapted by the gain ratio (Nielsen); coordinates at a limit that the step would push further are held for
that step, and the step is scaled back (never clamped) so that every bounded coordinate stays inside;
continuous joints wrapped to (−π, π], revolute joints whose limits are a turn or more apart turned by
a turn back inside instead of stopped at a limit (the same angle); a floating joint's rotation turned by ``quat ⊗ exp(ω/2)``. A target
runs its seeds in order until one converges (position error ≤ tol_p and, unless ``w`` ignores rotation,
rotation error ≤ tol_r, both measured at the returned q); otherwise it keeps the seed of least cost.
Imported only by :mod:`kinetree.ik._solve`.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from kinetree.engine._kernels import DONE, ERRORS, N_CHUNKS, NEXT, fetch_add, fetch_or
from kinetree.engine._single import _walk

__all__ = ["CHUNK", "first_not_rigid", "ik_claim", "ik_range"]

CHUNK = 4  # targets per claimed chunk (their cost varies: small chunks balance the threads)
_FM = {"contract"}
_jit = nb.njit(cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath=_FM)
_inline = nb.njit(cache=True, inline="always", nogil=True, error_model="numpy", boundscheck=False, fastmath=_FM)
_TWO_PI = 2.0 * math.pi
#: λ: LAMBDA0 × the largest diagonal entry of JᵀWJ at the start; × at least LAMBDA_DOWN after a good step
LAMBDA0, LAMBDA_DOWN = 1e-1, 1.0 / 3.0
#: a seed is given up when its cost fell by less than STALL (relative) over STALL_ITERATIONS iterations
STALL, STALL_ITERATIONS = 1e-2, 10
#: seeds 0, 2, 4, … draw a joint whose limits are less than a turn apart from the middle NARROW_WIDTH of its
#: range (a start near a limit is often trapped there), the others from all of it (targets near a limit)
NARROW_WIDTH = 0.35


@_inline
def _m(A, P, r, c):  # noqa: ANN001, ANN202
    return A[r, 0] * P[c, 0] + A[r, 1] * P[c, 1] + A[r, 2] * P[c, 2]


@_inline
def _log3(A, P):  # noqa: ANN001, ANN202
    """The rotation vector of ``M = A Pᵀ`` (the rotation parts of two poses; any angle, π included)."""
    m00, m01, m02 = _m(A, P, 0, 0), _m(A, P, 0, 1), _m(A, P, 0, 2)
    m10, m11, m12 = _m(A, P, 1, 0), _m(A, P, 1, 1), _m(A, P, 1, 2)
    m20, m21, m22 = _m(A, P, 2, 0), _m(A, P, 2, 1), _m(A, P, 2, 2)
    vx, vy, vz = m21 - m12, m02 - m20, m10 - m01  # 2 sin θ · axis
    s = 0.5 * math.sqrt(vx * vx + vy * vy + vz * vz)
    c = 0.5 * (m00 + m11 + m22 - 1.0)
    theta = math.atan2(s, c)
    if theta < 1e-6:
        f = 0.5 * (1.0 + theta * theta / 6.0)
        return f * vx, f * vy, f * vz
    if theta < math.pi - 1e-6:
        f = theta / (2.0 * math.sin(theta))
        return f * vx, f * vy, f * vz
    d = 1.0 - c  # near π: the axis from the symmetric part, (S − cos θ I) / (1 − cos θ) = a aᵀ, its largest column
    if m00 >= m11 and m00 >= m22:
        a0, a1, a2 = (m00 - c) / d, 0.5 * (m10 + m01) / d, 0.5 * (m20 + m02) / d
    elif m11 >= m22:
        a0, a1, a2 = 0.5 * (m01 + m10) / d, (m11 - c) / d, 0.5 * (m21 + m12) / d
    else:
        a0, a1, a2 = 0.5 * (m02 + m20) / d, 0.5 * (m12 + m21) / d, (m22 - c) / d
    n = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    a0, a1, a2 = a0 / n, a1 / n, a2 / n
    if a0 * vx + a1 * vy + a2 * vz < 0.0:
        a0, a1, a2 = -a0, -a1, -a2
    return theta * a0, theta * a1, theta * a2


@_inline
def _evaluate(q, steps, tgt, w, T, J, e, origin):  # noqa: ANN001, ANN202
    """Pose into ``T (1, 4, 4)``, Jacobian (local_world_aligned) into ``J``, error into ``e (6,)``; returns
    the weighted cost ½ Σ w e², or −1 for a configuration the walk cannot take."""
    for r in range(6):
        for c in range(J.shape[1]):
            J[r, c] = 0.0
    if _walk(q, steps, T, True, J, 1, origin, True):
        return -1.0
    P = T[0]
    for r in range(3):
        e[r] = tgt[r, 3] - P[r, 3]
    e[3], e[4], e[5] = _log3(tgt, P)
    F = 0.0
    for r in range(6):
        F += 0.5 * w[r] * e[r] * e[r]
    return F


@_inline
def _cholesky_solve(A, b, x):  # noqa: ANN001, ANN202
    """``x = A⁻¹ b`` for a symmetric positive definite ``A (m, m)`` (overwritten by its factor)."""
    m = A.shape[0]
    for j in range(m):
        s = A[j, j]
        for k in range(j):
            s -= A[j, k] * A[j, k]
        if not s > 0.0:
            return False
        d = math.sqrt(s)
        A[j, j] = d
        for i in range(j + 1, m):
            s = A[i, j]
            for k in range(j):
                s -= A[i, k] * A[j, k]
            A[i, j] = s / d
    for i in range(m):
        s = b[i]
        for k in range(i):
            s -= A[i, k] * x[k]
        x[i] = s / A[i, i]
    for i in range(m - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, m):
            s -= A[k, i] * x[k]
        x[i] = s / A[i, i]
    return True


@_inline
def _step(q, qn, dq, alpha, qidx, rot_axis, lo, hi, wrap):  # noqa: ANN001, ANN202
    """``qn`` = q moved by ``alpha · dq`` (coordinates ``qidx``; floating rotations as quaternion turns)."""
    for j in range(q.shape[0]):
        qn[j] = q[j]
    m = dq.shape[0]
    i = 0
    while i < m:
        j = qidx[i]
        if rot_axis[i] < 0:
            x = q[j] + alpha * dq[i]
            if wrap[j] == 1:  # continuous: into (−π, π]
                x -= _TWO_PI * math.floor((x + math.pi) / _TWO_PI)
                if x == -math.pi:
                    x = math.pi
            elif wrap[j] == 2:  # limits a turn or more apart: the same angle, a turn back inside
                if x > hi[j]:
                    x -= _TWO_PI * math.ceil((x - hi[j]) / _TWO_PI)
                elif x < lo[j]:
                    x += _TWO_PI * math.ceil((lo[j] - x) / _TWO_PI)
            qn[j] = min(max(x, lo[j]), hi[j])  # (inside already: rounding only)
            i += 1
            continue
        wx, wy, wz = 0.5 * alpha * dq[i], 0.5 * alpha * dq[i + 1], 0.5 * alpha * dq[i + 2]  # quat ⊗ exp(ω/2)
        th = math.sqrt(wx * wx + wy * wy + wz * wz)
        sc = 1.0 - th * th / 6.0 if th < 1e-8 else math.sin(th) / th
        ex, ey, ez, ew = sc * wx, sc * wy, sc * wz, math.cos(th)
        x, y, z, s = q[j], q[j + 1], q[j + 2], q[j + 3]
        nx = s * ex + x * ew + y * ez - z * ey
        ny = s * ey - x * ez + y * ew + z * ex
        nz = s * ez + x * ey - y * ex + z * ew
        nw = s * ew - x * ex - y * ey - z * ez
        n = math.sqrt(nx * nx + ny * ny + nz * nz + nw * nw)
        qn[j], qn[j + 1], qn[j + 2], qn[j + 3] = nx / n, ny / n, nz / n, nw / n
        i += 3


@_inline
def _scratch(nq, nv, m):  # noqa: ANN001, ANN202
    """The work arrays of :func:`_lm`, allocated once per chunk of targets (every value is written before
    it is read): poses, Jacobians, errors of the current and the tried q; normal equations; the tried q."""
    return (np.empty((1, 4, 4)), np.empty((1, 4, 4)), np.empty((6, nv)), np.empty((6, nv)), np.empty(6),
            np.empty(6), np.empty((m, m)), np.empty((m, m)), np.empty(m), np.empty(m), np.empty(m),
            np.zeros(m, dtype=np.bool_), np.empty(nq), np.zeros(3))


@_inline
def _lm(q, steps, tgt, w, lo, hi, wrap, cols, qidx, rot_axis, tol_p, tol_r, max_it, work):  # noqa: ANN001, ANN202, C901, PLR0913
    """Levenberg–Marquardt from ``q`` (updated in place) with the arrays of :func:`_scratch`; ``(converged,
    cost, position error, rotation error, iterations)``; cost −1: the walk could not take a configuration."""
    nq, m = q.shape[0], cols.shape[0]
    T, Tn, J, Jn, e, en, A, L, g, dq, rhs, held, qn, origin = work
    rotation = w[3] > 0.0 or w[4] > 0.0 or w[5] > 0.0
    F = _evaluate(q, steps, tgt, w, T, J, e, origin)
    if F < 0.0:
        return False, -1.0, np.inf, np.inf, 0
    lam, nu = -1.0, 2.0
    it = 0
    F_ref, it_ref = F, 0  # stalled: less than STALL relative decrease over STALL_ITERATIONS iterations
    while True:
        pe = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
        re = math.sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5])
        if pe <= tol_p and (re <= tol_r or not rotation):
            return True, F, pe, re, it
        if it >= max_it or lam > 1e16:
            return False, F, pe, re, it
        if it - it_ref >= STALL_ITERATIONS:
            if F > (1.0 - STALL) * F_ref:
                return False, F, pe, re, it
            F_ref, it_ref = F, it
        it += 1
        dmax = 0.0
        for a in range(m):  # A = Jᵀ W J, g = Jᵀ W e over the path's columns
            ca = cols[a]
            s = 0.0
            for r in range(6):
                s += J[r, ca] * w[r] * e[r]
            g[a] = s
            for b in range(a + 1):
                cb = cols[b]
                s = 0.0
                for r in range(6):
                    s += J[r, ca] * w[r] * J[r, cb]
                A[a, b] = s
                A[b, a] = s
            dmax = max(dmax, A[a, a])
        if lam < 0.0:
            lam = LAMBDA0 * dmax if dmax > 0.0 else LAMBDA0
        for a in range(m):
            held[a] = False
        for _ in range(2):  # solve; hold coordinates at a bound that the step pushes out; solve again
            for a in range(m):
                rhs[a] = 0.0 if held[a] else g[a]
                for b in range(m):
                    L[a, b] = 0.0 if (held[a] or held[b]) else A[a, b]
                L[a, a] += lam if not held[a] else 1.0
            if not _cholesky_solve(L, rhs, dq):
                return False, F, pe, re, it
            more = False
            for a in range(m):
                j = qidx[a]
                if rot_axis[a] < 0 and not held[a] and wrap[j] == 0 and (
                        (dq[a] > 0.0 and q[j] >= hi[j]) or (dq[a] < 0.0 and q[j] <= lo[j])):
                    held[a] = True
                    more = True
            if not more:
                break
        alpha = 1.0  # scaled back so that every bounded coordinate stays inside
        for a in range(m):
            j = qidx[a]
            if rot_axis[a] < 0 and not held[a] and wrap[j] == 0:
                if dq[a] > 0.0 and q[j] + dq[a] > hi[j]:
                    alpha = min(alpha, (hi[j] - q[j]) / dq[a])
                elif dq[a] < 0.0 and q[j] + dq[a] < lo[j]:
                    alpha = min(alpha, (lo[j] - q[j]) / dq[a])
            elif held[a]:
                dq[a] = 0.0
        alpha = max(alpha, 0.0)
        pred = 0.0  # the model's decrease g·δ − ½ δᵀAδ
        for a in range(m):
            s = 0.0
            for b in range(m):
                s += A[a, b] * dq[b]
            pred += alpha * g[a] * dq[a] - 0.5 * alpha * alpha * dq[a] * s
        _step(q, qn, dq, alpha, qidx, rot_axis, lo, hi, wrap)
        Fn = _evaluate(qn, steps, tgt, w, Tn, Jn, en, origin)
        rho = (F - Fn) / pred if (Fn >= 0.0 and pred > 0.0) else -1.0
        if rho > 0.0:
            for j in range(nq):
                q[j] = qn[j]
            T, Tn = Tn, T
            J, Jn = Jn, J
            e, en = en, e
            F = Fn
            t = 2.0 * rho - 1.0
            lam *= max(LAMBDA_DOWN, 1.0 - t * t * t)
            nu = 2.0
        else:
            lam *= nu
            nu *= 2.0


@_inline
def _mix(x):  # noqa: ANN001, ANN202
    """splitmix64's finaliser (uint64 arithmetic wraps)."""
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


@_inline
def _uniform(state):  # noqa: ANN001, ANN202
    """(a double in [0, 1), the next state) of a splitmix64 stream."""
    state = state + np.uint64(0x9E3779B97F4A7C15)
    return float(_mix(state) >> np.uint64(11)) * (1.0 / 9007199254740992.0), state


@_inline
def _draw(q, b, s, tbits, seeding):  # noqa: ANN001, ANN202
    """Seed ``s`` of target b into ``q``: q0 for s = 0 when given; else uniform within the sampling ranges
    (``narrow`` coordinates: the middle part of the range for the first seeds, see NARROW; quaternions
    uniform on SO(3)), from a stream keyed by the target's own bits, the seed index and the
    user's key: a target gets the same seeds whatever batch it is in. Coordinates that do not move the
    link keep the base (q0 or the neutral configuration)."""
    base, lo_s, hi_s, narrow, moving, quats, first, key = seeding
    row = base[b if base.shape[0] > 1 else 0]
    for j in range(q.shape[0]):
        q[j] = row[j]
    if s == 0 and first:
        return
    h = key
    for k in range(16):
        h = _mix(h ^ tbits[b, k])
    state = _mix(h ^ np.uint64(s + 1))
    width = NARROW_WIDTH if s % 2 == 0 else 1.0  # every other seed near the middle
    for j in range(q.shape[0]):
        if moving[j]:
            u, state = _uniform(state)
            if narrow[j]:
                u = 0.5 + (u - 0.5) * width
            q[j] = lo_s[j] * (1.0 - u) + hi_s[j] * u
    for k in range(quats.shape[0]):  # Shoemake's uniform quaternion
        j = quats[k]
        u1, state = _uniform(state)
        u2, state = _uniform(state)
        u3, state = _uniform(state)
        a, c = math.sqrt(1.0 - u1), math.sqrt(u1)
        q[j], q[j + 1] = a * math.sin(_TWO_PI * u2), a * math.cos(_TWO_PI * u2)
        q[j + 2], q[j + 3] = c * math.sin(_TWO_PI * u3), c * math.cos(_TWO_PI * u3)


@_inline
def _target(b, q_out, n_seeds, tbits, seeding, steps, tgts, w, lo, hi, wrap, cols, qidx, rot_axis, tol_p,
            tol_r, max_it, info, work, q):  # noqa: ANN001, ANN202, PLR0913
    """Target b: its seeds in order (each into ``q``) until one converges, else the one of least cost.
    ``info[b]`` = (converged, position error, rotation error, iterations, seed)."""
    best, total = np.inf, 0
    for s in range(n_seeds):
        _draw(q, b, s, tbits, seeding)
        ok, F, pe, re, it = _lm(q, steps, tgts[b], w, lo, hi, wrap, cols, qidx, rot_axis, tol_p, tol_r, max_it,
                                work)
        total += it
        if ok or (F >= 0.0 and F < best) or s == 0:
            best = F if F >= 0.0 else np.inf
            for j in range(q.shape[0]):
                q_out[b, j] = q[j]
            info[b, 0], info[b, 1], info[b, 2], info[b, 4] = 1.0 if ok else 0.0, pe, re, s
        if ok:
            break
    info[b, 3] = total


@_jit
def ik_range(q_out, n_seeds, tbits, seeding, steps, nv, tgts, w, lo, hi, wrap, cols, qidx, rot_axis, tol_p, tol_r, max_it, info,
             c0, c1):  # noqa: ANN001, ANN201, PLR0913
    """Targets of chunks ``c0 … c1 − 1`` (``CHUNK`` each)."""
    work, q = _scratch(q_out.shape[1], nv, cols.shape[0]), np.empty(q_out.shape[1])
    B = tgts.shape[0]
    for b in range(min(c0 * CHUNK, B), min(c1 * CHUNK, B)):
        _target(b, q_out, n_seeds, tbits, seeding, steps, tgts, w, lo, hi, wrap, cols, qidx, rot_axis, tol_p, tol_r,
                max_it, info, work, q)
    return 0


@_jit
def ik_claim(q_out, n_seeds, tbits, seeding, steps, nv, tgts, w, lo, hi, wrap, cols, qidx, rot_axis, tol_p, tol_r, max_it, info,
             state):  # noqa: ANN001, ANN201, PLR0913
    """As :func:`ik_range`, chunks claimed from a shared state (:func:`kinetree.engine._kernels.fk_claim`)."""
    n_chunks = state[N_CHUNKS]
    while True:
        c = fetch_add(state, NEXT, 1)
        if c >= n_chunks:
            return 0
        err = ik_range(q_out, n_seeds, tbits, seeding, steps, nv, tgts, w, lo, hi, wrap, cols, qidx, rot_axis, tol_p, tol_r, max_it,
                       info, c, c + 1)
        if err:
            fetch_or(state, ERRORS, err)
        fetch_add(state, DONE, 1)


@_jit
def first_not_rigid(T, tol, rotation):  # noqa: ANN001, ANN201
    """The index of the first of ``T (B, 4, 4)`` that is not finite, or (``rotation``) not a rigid transform
    within ``tol`` (|RᵀR − I|, the last row (0 0 0 1), det R > 0); −1 when all are."""
    for b in range(T.shape[0]):
        A = T[b]
        for r in range(4):
            for c in range(4):
                if not math.isfinite(A[r, c]):
                    return b
        if not rotation:
            continue
        if abs(A[3, 0]) > tol or abs(A[3, 1]) > tol or abs(A[3, 2]) > tol or abs(A[3, 3] - 1.0) > tol:
            return b
        for i in range(3):
            for j in range(3):
                s = A[0, i] * A[0, j] + A[1, i] * A[1, j] + A[2, i] * A[2, j]
                if abs(s - (1.0 if i == j else 0.0)) > tol:
                    return b
        det = (A[0, 0] * (A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]) - A[0, 1] * (A[1, 0] * A[2, 2] - A[1, 2] * A[2, 0])
               + A[0, 2] * (A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]))
        if det <= 0.0:
            return b
    return -1
