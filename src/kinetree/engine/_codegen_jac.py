"""Per-robot generated Jacobian kernels: the link's root path unrolled into straight-line scalar code.

The poses along the path come from the FK generator (:func:`kinetree.engine._codegen._body`: origins
inlined as literals, zeros and ones folded away); each joint's world twist columns are written as scalar
expressions of them (a mimic joint's terms summed into its leader's column). Batches: one configuration
per iteration of loops over a chunk (structure-of-arrays in a buffer) that LLVM vectorises across
configurations: the world columns of the joints on the path (the others are zero), then the frame at the
reference point (``v + ω × P``, then the link's axes for ``local``, the same arithmetic as the generic
kernels), then a copy out. One configuration
(``one``, compiled on first use, for one signature): the same expressions with q read directly and the frame by
:func:`kinetree.engine._single.to_frame`. A non-finite q returns 1, an angle beyond the polynomial sin/cos
range 2 (the caller takes those rows elsewhere). Paths with planar or floating joints: None (the generic
kernels). numpy only here; numba is imported by the generated module.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from kinetree.engine._codegen import CHUNK, CHUNK_PROLOGUE, _body, _Gen, claim_source, load_module
from kinetree.engine._plan import FIXED, PRISM_ALIGNED, PRISM_GENERAL, REV_ALIGNED

__all__ = ["jacobian_module"]


def _columns(g: _Gen, steps: np.ndarray, poses: list, nv: int) -> list[list[Any]]:
    """The world twist ``J[r][c]`` (floats or names) from the poses of the path's steps."""
    terms: list[list[list]] = [[[] for _ in range(nv)] for _ in range(6)]
    for k, A in enumerate(poses):
        kind = int(steps[k]["motion"])
        if kind == FIXED:
            continue
        col, m = int(steps[k]["v_start"]), float(steps[k]["multiplier"])
        if kind in (REV_ALIGNED, PRISM_ALIGNED):  # ± a column of the child rotation
            ax, sg = int(steps[k]["axis_index"]), float(steps[k]["axis_sign"])
            w = [g.lin([(A[4 * r + ax], sg)]) for r in range(3)]
        else:
            n = [float(x) for x in steps[k]["axis"]]
            w = [g.lin([(A[4 * r + j], n[j]) for j in range(3)]) for r in range(3)]
        if kind in (PRISM_ALIGNED, PRISM_GENERAL):
            lin = w
        else:  # p × ω
            px, py, pz = A[3], A[7], A[11]
            lin = [g.lin([(py, w[2]), (pz, w[1], True)]), g.lin([(pz, w[0]), (px, w[2], True)]),
                   g.lin([(px, w[1]), (py, w[0], True)])]
            for r in range(3):
                terms[3 + r][col].append((w[r], m))
        for r in range(3):
            terms[r][col].append((lin[r], m))
    return [[g.lin(terms[r][c]) for c in range(nv)] for r in range(6)]


def _frame_lines(nl: int, local: bool, at: Any) -> list[str]:
    """Per configuration ``i``: the world columns at ``at(e)`` (entry e = r·nl + c over the ``nl`` columns of
    the path's joints, then the pose at 6·nl …, the point at 6·nl + 12 …) to the point's velocity (and,
    ``local``, the link's axes), in place."""
    L = [at(6 * nl + e) for e in range(12)]
    p = [at(6 * nl + 12 + j) for j in range(3)]
    out = [f"P{r} = {L[4 * r + 3]} + {L[4 * r]} * {p[0]} + {L[4 * r + 1]} * {p[1]} + {L[4 * r + 2]} * {p[2]}"
           for r in range(3)]
    for c in range(nl):
        v, w = [at(r * nl + c) for r in range(3)], [at((3 + r) * nl + c) for r in range(3)]
        out += [f"w0, w1, w2 = {w[0]}, {w[1]}, {w[2]}",
                f"v0 = {v[0]} + w1 * P2 - w2 * P1", f"v1 = {v[1]} + w2 * P0 - w0 * P2",
                f"v2 = {v[2]} + w0 * P1 - w1 * P0"]
        if local:
            for name, x in (("v", "v"), ("w", "w")):
                out.append(", ".join(f"{name}{j}" for j in range(3)) + " = " + ", ".join(
                    f"{L[j]} * {x}0 + {L[4 + j]} * {x}1 + {L[8 + j]} * {x}2" for j in range(3)))
            out += [f"{w[r]} = w{r}" for r in range(3)]
        out += [f"{v[r]} = v{r}" for r in range(3)]
    return out


_Q = re.compile(r"buf\[(\d+) \+ i\]")


def _source(steps: np.ndarray, nq: int, nv: int, cache: bool) -> str | None:
    poses: list = []
    lines, _, _ = _body(steps, -1, nq, 0, poses)
    if not lines and any(steps["motion"] != FIXED) or not poses:
        return None  # planar / floating: the generic kernels
    g = _Gen()
    g.n = 10 ** 6  # names apart from the poses'
    J = _columns(g, steps, poses, nv)
    live = sorted({int(c) for c in steps["v_start"][steps["motion"] != FIXED]})  # the path's columns: the rest is 0
    live = [c for c in range(nv) if c in live or any(J[r][c] != 0.0 for r in range(6))]
    nl = len(live)
    L = poses[-1]
    entries = [J[r][c] for r in range(6) for c in live] + list(L)
    base = nq  # buf: q transposed, then 6·nl path columns, the link's pose (12), the point (3)
    size = nq + 6 * nl + 15

    def at(e: int) -> str:
        return f"buf[{(base + e) * CHUNK} + i]"

    body = lines + g.lines + [f"{at(e)} = {x}" for e, x in enumerate(entries)]
    one = [_Q.sub(lambda m: f"q[{int(m.group(1)) // CHUNK}]", x) for x in lines + g.lines]
    one += [f"J[{r}, {c}] = {J[r][c]}" for r in range(6) for c in range(nv)]
    jit = f"@nb.njit(cache={cache}, nogil=True, error_model='numpy', boundscheck=False, fastmath=_FM)"
    ind = " " * 8
    src = ["import math", "import numba as nb", "import numpy as np",
           "from kinetree.engine._kernels import _sincos, fetch_add, fetch_or",
           "from kinetree.engine._single import _own, to_frame", "",
           "_FM = {'contract'}", f"CHUNK = {CHUNK}", f"LIVE = np.array({live!r}, dtype=np.int64)", "",
           jit, "def _world(buf, n):", "    big = 0", "    for i in range(n):"] + [ind + x for x in body]
    src += ["    return big", "", "", jit, "def _lwa(buf, n):", "    for i in range(n):"]
    src += [ind + x for x in _frame_lines(nl, False, at)]
    src += ["", "", jit, "def _local(buf, n):", "    for i in range(n):"]
    src += [ind + x for x in _frame_lines(nl, True, at)]
    src += ["", "", jit,
            "def run(q, J, frame, points, c0, c1):",
            "    B, nq = q.shape",
            "    qbits = q.reshape(-1).view(np.int64)",
            "    J2 = J.reshape(B, -1)",
            f"    buf = np.empty({size * CHUNK})",
            *CHUNK_PROLOGUE,
            "            pt = points[b0 + i if points.shape[0] > 1 else 0]",
            "            for j in range(3):",
            f"                buf[({base + 6 * nl + 12} + j) * CHUNK + i] = pt[j]",
            "        if _world(buf, n):",
            "            return 2  # an angle beyond the polynomial's range",
            "        if frame == 1:",
            "            _lwa(buf, n)",
            "        elif frame == 2:",
            "            _local(buf, n)",
            "        for i in range(n):",
            *(["            for e in range(%d):" % (6 * nv), "                J2[b0 + i, e] = 0.0"] if nl < nv else []),
            "            for r in range(6):",
            f"                for c in range({nl}):",
            f"                    J2[b0 + i, r * {nv} + LIVE[c]] = buf[({base} + r * {nl} + c) * CHUNK + i]",
            "    return 0", "", "",
            jit, *claim_source("q, J, frame, points"), "",
            f"@nb.njit(cache={cache}, error_model='numpy', boundscheck=False, fastmath=_FM)",
            "def one(q, J, frame, nq, nv, point):",
            "    # one configuration, as kinetree.engine._jac_kernels.jacobian_one_at",
            "    if (q.shape[0] != nq or J.shape[0] != 6 or J.shape[1] != nv or J.strides[0] != 8 * nv",
            "            or point.shape[0] != 3):",
            "        return 3",
            "    for j in range(nq):",
            "        if not math.isfinite(q[j]):",
            "            return 1",
            "    q = _own(q, J)",
            "    big = 0"] + ["    " + x for x in one]
    src += ["    if big:", "        return 2",
            "    if frame != 0:",
            "        to_frame(J, (" + ", ".join(str(x) for x in L) + "), frame, point)",
            "    return 0", ""]
    return "\n".join(src)


def jacobian_module(steps: np.ndarray, nq: int, nv: int) -> Any:
    """The generated Jacobian module of a link's path ``steps`` (``run(q, J, frame, points, c0, c1)``,
    ``claim(q, J, frame, points, state)``, releasing the GIL, ``one(q, J, frame, nq, nv, point)`` and
    ``CHUNK``),
    or None."""
    src = _source(steps, nq, nv, True)
    if src is None:
        return None
    return load_module(src, lambda: _source(steps, nq, nv, False), "kinetree_jacobian_kernel")
