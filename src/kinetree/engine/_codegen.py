"""Per-robot generated FK kernels: the plan's steps unrolled into straight-line scalar code.

For a plan (the steps to one link, or the whole tree) this writes the Python source of numba kernels
in which every pose entry is a scalar local (constants of the origins inlined as literals, zeros
and ones folded away, aligned axes touching two columns, signed-permutation origins as sign flips),
one configuration per iteration of an inner loop over a chunk (LLVM vectorises it across
configurations); a chunk with an angle beyond 1e5 (or a non-finite q) returns an error code and the
caller reruns the batch with the generic kernels. The source is written under ``$KINETREE_CACHE_DIR/<hash>.py``
(default ``$XDG_CACHE_HOME/kinetree/kernels``, or ``~/.cache/kinetree/kernels``) and imported as a module so numba's ``cache=True`` works across processes; when
that directory is not writable the module is built in memory without a disk cache.

Plans with planar or floating joints return ``None`` (the generic kernels of
kinetree.engine._kernels handle them). numpy only here; numba is imported by the generated
module.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import threading
import types
from pathlib import Path
from typing import Any

import numpy as np

from kinetree.engine._plan import FIXED, PRISM_ALIGNED, PRISM_GENERAL, REV_ALIGNED, REV_GENERAL

__all__ = ["cache_dir", "kernel_module"]

VERSION = "4"
CHUNK = 64


class _Gen:
    """Straight-line code with symbolic folding: an entry is a float constant or a local's name."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self.n = 0

    def var(self, expr: Any) -> Any:
        if isinstance(expr, float) or expr.isidentifier():
            return expr
        self.n += 1
        name = f"t{self.n}"
        self.lines.append(f"{name} = {expr}")
        return name

    @staticmethod
    def lit(x: float) -> str:
        return f"({float(x)!r})"

    def lin(self, terms: list[tuple[Any, Any]], const: Any = 0.0) -> Any:
        """sum of a_k * b_k + const (each a float or a name), folded."""
        acc, parts = (const if isinstance(const, float) else 0.0), []
        if not isinstance(const, float):
            parts.append(const)
        for term in terms:
            a, b = term[0], term[1]
            neg = len(term) > 2
            if isinstance(a, float) and isinstance(b, float):
                acc += -a * b if neg else a * b
                continue
            if neg and isinstance(b, float):
                b = -b
            elif neg and isinstance(a, float):
                a = -a
            elif neg:
                parts.append(f"(-({a} * {b}))")
                continue
            if isinstance(a, float):
                a, b = b, a
            if b == 0.0:
                continue
            if isinstance(b, float):
                parts.append(a if b == 1.0 else (f"(-{a})" if b == -1.0 else f"{a} * {self.lit(b)}"))
            else:
                parts.append(f"{a} * {b}")
        if not parts:
            return acc
        if acc != 0.0:
            parts.append(self.lit(acc))
        return self.var(" + ".join(parts))


def _origin_matrix(steps: np.ndarray, k: int) -> np.ndarray:
    O = steps[k]["origin"].reshape(3, 4).copy()
    if steps[k]["perm"]:
        R = np.zeros((3, 3))
        for j in range(3):
            R[steps[k]["src"][j], j] = steps[k]["col_sign"][j]
        O[:, :3] = R
    return O


def _body(steps: np.ndarray, root_pos: int, nq: int, split: int = 0, poses: list | None = None
          ) -> tuple[list[str], list, list[int]]:
    """Lines computing every output pose of one configuration ``i`` (q in ``buf[j * CHUNK + i]``),
    the outputs ``(link, entries)`` and the part each output belongs to (``poses``, when given, gets
    every step's pose entries: floats or the names of locals).

    ``split`` (all links only): every ``split`` steps a ``_SPLIT`` line starts a new part, in which
    the poses of earlier parts are read back from ``buf`` where their part stored them (numba's
    compile time grows faster than linearly with a function's length, so long functions are split).
    """
    g = _Gen()
    eye = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]  # 3×4 row-major
    slots: dict[int, list] = {}
    stored: dict[int, int] = {}  # slot -> its position in outs (where buf keeps it)
    outs: list[tuple[int, list]] = []
    out_part: list[int] = []
    part = 0
    if root_pos >= 0:
        outs.append((root_pos, eye))
        out_part.append(0)
    for k in range(len(steps)):
        if split and k and k % split == 0:
            g.lines.append(_SPLIT)
            part += 1
            for sl, A in slots.items():
                slots[sl] = [x if isinstance(x, float) else f"buf[{(nq + 12 * stored[sl] + e) * CHUNK} + i]"
                             for e, x in enumerate(A)]
        par = steps[k]["parent"]
        P = eye if par < 0 else slots[par]
        O = _origin_matrix(steps, k)
        A = [0.0] * 12
        for r in range(3):
            for c in range(4):
                terms = [(P[4 * r + j], float(O[j, c])) for j in range(3)]
                A[4 * r + c] = g.lin(terms, P[4 * r + 3] if c == 3 else 0.0)
        kind = steps[k]["motion"]
        if kind != FIXED:
            mult, off, start = float(steps[k]["multiplier"]), float(steps[k]["offset"]), int(steps[k]["q_start"])
            sg = float(steps[k]["axis_sign"]) if kind in (REV_ALIGNED, PRISM_ALIGNED) else 1.0
            v = g.lin([(f"buf[{start * CHUNK} + i]", mult * sg)], off * sg)
            if kind in (REV_ALIGNED, REV_GENERAL):
                v = g.var(f"{v} + 0.0") if isinstance(v, float) else v
                s, c = f"s{k}", f"c{k}"
                g.lines.append(f"{s}, {c} = _sincos({v})")
                g.lines.append(f"big += 1 if abs({v}) > {BIG!r} else 0")
            if kind == REV_ALIGNED:
                ax = int(steps[k]["axis_index"])
                a, b = (ax + 1) % 3, (ax + 2) % 3
                for r in range(3):
                    xa, xb = A[4 * r + a], A[4 * r + b]
                    A[4 * r + a] = g.lin([(c, xa), (s, xb)])
                    A[4 * r + b] = g.lin([(c, xb), (s, xa, True)])
            elif kind == PRISM_ALIGNED:
                ax = int(steps[k]["axis_index"])
                for r in range(3):
                    A[4 * r + 3] = g.lin([(v, A[4 * r + ax])], A[4 * r + 3])
            elif kind == PRISM_GENERAL:
                n = [float(x) for x in steps[k]["axis"]]
                d = [g.lin([(v, n[j])]) for j in range(3)]
                for r in range(3):
                    A[4 * r + 3] = g.lin([(A[4 * r + j], d[j]) for j in range(3)], A[4 * r + 3])
            elif kind == REV_GENERAL:
                ax, ay, az = (float(x) for x in steps[k]["axis"])
                t = g.var(f"1.0 - {c}")
                M = [[None] * 3 for _ in range(3)]
                for p, (u, w) in enumerate(((ax, ax), (ay, ay), (az, az))):
                    M[p][p] = g.lin([(t, u * w)], c)
                for (p, q_), uw, sv in (((0, 1), ax * ay, -az), ((0, 2), ax * az, ay), ((1, 2), ay * az, -ax)):
                    M[p][q_] = g.lin([(t, uw), (s, sv)])
                    M[q_][p] = g.lin([(t, uw), (s, -sv)])
                for r in range(3):
                    row = A[4 * r:4 * r + 3]
                    for cc in range(3):
                        A[4 * r + cc] = g.lin([(row[j], M[j][cc]) for j in range(3)])
            else:
                return [], [], []  # planar / floating: the generic kernels
        slots[int(steps[k]["child"])] = A
        if poses is not None:
            poses.append(A)
        if steps[k]["out_index"] >= 0:
            stored[int(steps[k]["child"])] = len(outs)
            outs.append((int(steps[k]["out_index"]), A))
            out_part.append(part)
    return g.lines, outs, out_part


_SPLIT = "# split"
#: steps per generated function of an all-links kernel
SPLIT = 4


BIG = 1e5


def _source(steps: np.ndarray, nq: int, all_links: bool, root_pos: int, cache: bool) -> str | None:
    poly_lines, outs, out_part = _body(steps, root_pos, nq, SPLIT if all_links else 0)
    if not outs:
        return None
    nres = 12 * len(outs)
    parts: list[list[str]] = [[]]
    for x in poly_lines:
        parts.append([]) if x == _SPLIT else parts[-1].append(" " * 8 + x)
    for slot, ((_, A), part) in enumerate(zip(outs, out_part)):
        parts[part] += [f"        buf[{(nq + 12 * slot + e) * CHUNK} + i] = {A[e]}" for e in range(12)]
    jit = f"@nb.njit(cache={cache}, nogil=True, error_model='numpy', boundscheck=False, fastmath=_FM)"
    assert nq > 0
    L = ["import math", "import numba as nb", "import numpy as np",
         "from kinetree.engine._kernels import _sincos, fetch_add, fetch_or", "",
         "_FM = {'contract'}", f"CHUNK = {CHUNK}", f"LINKS = {[lo for lo, _ in outs]!r}", ""]
    for n, body in enumerate(parts):  # each part: its steps for every configuration of the chunk
        L += [jit, f"def _part{n}(buf, n):", "    big = 0", "    for i in range(n):"] + body
        L += ["    return big", "", ""]
    L += [jit,
          "def run(q, out, c0, c1):",
          "    B, nq = q.shape",
          "    qbits = q.reshape(-1).view(np.int64)",
          f"    buf = np.empty({(nq + nres) * CHUNK})  # q transposed, then the poses: one base, constant offsets",
          *CHUNK_PROLOGUE,
          "        big = 0"]
    L += [f"        big += _part{n}(buf, n)" for n in range(len(parts))]
    L += ["        if big:", "            return 2  # an angle beyond the polynomial's range: the generic kernels"]
    L += ["        for i in range(n):", "            b = b0 + i"]
    for slot, (lo, _) in enumerate(outs):
        for r in range(3):
            for c in range(4):
                L.append(f"            out[b, {lo}, {r}, {c}] = buf[{(nq + 12 * slot + 4 * r + c) * CHUNK} + i]")
        L.append(f"            out[b, {lo}, 3, 0] = 0.0")
        L.append(f"            out[b, {lo}, 3, 1] = 0.0")
        L.append(f"            out[b, {lo}, 3, 2] = 0.0")
        L.append(f"            out[b, {lo}, 3, 3] = 1.0")
    L += ["    return 0", "", "",
          jit, *claim_source("q, out")]
    return "\n".join(L)


#: generated lines of ``run(q, …, c0, c1)`` opening each chunk: its rows, a non-finite q (returns 1), q transposed
CHUNK_PROLOGUE = (
    "    for ch in range(c0, c1):",
    "        b0 = ch * CHUNK",
    "        n = min(CHUNK, B - b0)",
    "        top = 0",
    "        for j in range(b0 * nq, (b0 + n) * nq):",
    "            top = max(top, qbits[j] & 0x7FF0000000000000)",
    "        if top == 0x7FF0000000000000:",
    "            return 1",
    "        for i in range(n):",
    "            for j in range(nq):",
    "                buf[j * CHUNK + i] = q[b0 + i, j]",
)


def claim_source(args: str) -> list[str]:
    """The generated ``claim(ARGS, state)``: ``run(ARGS, c, c + 1)`` on chunks claimed from a shared state,
    as :func:`kinetree.engine._kernels.fk_claim`."""
    return [f"def claim({args}, state):  # chunks claimed from a shared state, as kinetree.engine._kernels.fk_claim",
            "    n_chunks = state[2]",
            "    while True:",
            "        c = fetch_add(state, 0, 1)",
            "        if c >= n_chunks:",
            "            return 0",
            f"        err = run({args}, c, c + 1)",
            "        if err:",
            "            fetch_or(state, 3, err)",
            "        fetch_add(state, 1, 1)", ""]


def cache_dir() -> Path | None:
    """Where generated kernels are kept: ``$KINETREE_CACHE_DIR``, else ``$XDG_CACHE_HOME/kinetree/kernels``,
    else ``~/.cache/kinetree/kernels``; None when it cannot be written."""
    explicit = os.environ.get("KINETREE_CACHE_DIR")
    if explicit:
        d = Path(explicit)
    else:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        d = Path(base) / "kinetree" / "kernels"
    try:
        d.mkdir(parents=True, exist_ok=True)
        probe = d / f".probe{os.getpid()}"
        probe.write_text("")
        probe.unlink()
        return d
    except OSError:
        return None


_MODULES: dict[str, Any] = {}


def kernel_module(steps: np.ndarray, nq: int, all_links: bool, root_pos: int) -> Any:
    """The generated module (functions ``run(q, out, c0, c1)`` and ``claim(q, out, state)``, releasing the
    GIL, and ``CHUNK``) or None (planar/floating joints), loaded from the disk cache when it is there."""
    src = _source(steps, nq, all_links, root_pos, True)
    if src is None:
        return None
    return load_module(src, lambda: _source(steps, nq, all_links, root_pos, False), "kinetree_fk_kernel")


def load_module(src: str, uncached: Any, prefix: str) -> Any:
    """The module of generated source ``src`` (numba ``cache=True``): written under :func:`cache_dir` and
    imported from there (so numba's cache works across processes), or, when that cannot be written, the
    source ``uncached()`` (``cache=False``) executed in memory."""
    key = hashlib.sha256((VERSION + src).encode()).hexdigest()[:24]
    if key in _MODULES:
        return _MODULES[key]
    d = cache_dir()
    name = f"{prefix}_{key}"
    if d is not None:
        path = d / f"k_{key}.py"
        try:
            if not path.exists() or path.read_text() != src:
                tmp = d / f".k_{key}.{os.getpid()}.{threading.get_ident()}.tmp"
                tmp.write_text(src)
                os.replace(tmp, path)
            spec = importlib.util.spec_from_file_location(name, path)
            mod = importlib.util.module_from_spec(spec)
            sys.modules[name] = mod
            spec.loader.exec_module(mod)
            _MODULES[key] = mod
            return mod
        except OSError:
            sys.modules.pop(name, None)
    mod = types.ModuleType(name)
    exec(compile(uncached(), f"<{name}>", "exec"), mod.__dict__)
    _MODULES[key] = mod
    return mod
