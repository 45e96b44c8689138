"""Running a batch on an engine's kernels, so that every configuration's pose depends on it alone.

A batch runs the engine's generated kernel (when it has one), else the generic kernels. Configurations a
kernel cannot take go elsewhere *by row*, never by batch: a row with a revolute angle beyond the
polynomial sin/cos range (|angle| > 1e5 rad) runs on the generic kernels (libm there), a row with an
extreme floating quaternion (|q|² outside [1e-290, 1e290]) on the numpy reference; a non-finite q or a
zero quaternion is the reference's error. Which rows those are is decided from the rows themselves (with
a margin: a row near a bound takes the safe side), so the other rows keep the bits they would have alone.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from kinetree.engine._plan import FLOATING, REV_ALIGNED, REV_GENERAL
from kinetree.engine._threads import run_claimed

__all__ = ["run_batch"]

_BIG = 1e5 * (1.0 - 1e-9)  # the kernels' polynomial bound, less a margin for their rounding
_QUAT_LO, _QUAT_HI = 1e-290 * (1.0 + 1e-9), 1e290 * (1.0 - 1e-9)


def _split(run: Callable, claim: Callable, B: int, chunk: int, threads: int, kernels: Any) -> int:
    """``run(0, n_chunks)`` on this thread, or ``claim(state)`` on up to ``threads`` threads claiming
    chunks from a shared state (:mod:`kinetree.engine._threads`); the OR of the error codes."""
    n_chunks = (B + chunk - 1) // chunk
    if threads <= 1:
        return run(0, n_chunks)
    return run_claimed(claim, n_chunks, threads, kernels)


def _generic(engine: Any, q2: np.ndarray, out4: np.ndarray, threads: int) -> int:
    k = engine._kernels
    steps, n_slots, root_pos = engine._steps, engine._n_slots, engine._root_pos
    fk_range, fk_claim = k.fk_range, k.fk_claim
    return _split(lambda c0, c1: fk_range(q2, steps, n_slots, out4, root_pos, c0, c1),
                  lambda state: fk_claim(q2, steps, n_slots, out4, root_pos, state), len(q2), k.CHUNK, threads, k)


def _generated(gen: Any, engine: Any, q2: np.ndarray, out4: np.ndarray, threads: int) -> int:
    run, claim = gen.run, gen.claim
    return _split(lambda c0, c1: run(q2, out4, c0, c1), lambda state: claim(q2, out4, state), len(q2), gen.CHUNK,
                  threads, engine._kernels)


def _rows_of_kind(engine: Any, q2: np.ndarray, kinds: tuple[int, ...], test: Callable) -> np.ndarray:
    """``(B,)`` bool: rows whose value of some step of ``kinds`` fails ``test`` (vectorised over rows)."""
    steps = engine._steps
    bad = np.zeros(len(q2), dtype=bool)
    for s in steps[np.isin(steps["motion"], kinds)]:
        bad |= test(q2, int(s["q_start"]), float(s["multiplier"]), float(s["offset"]), int(s["motion"]))
    return bad


def _big_angle(q: np.ndarray, start: int, mult: float, off: float, kind: int) -> np.ndarray:
    return ~(np.abs(mult * q[:, start] + off) <= _BIG)


def _extreme_quaternion(q: np.ndarray, start: int, mult: float, off: float, kind: int) -> np.ndarray:
    x = mult * q[:, start + 3:start + 7] + off
    nn = np.einsum("ij,ij->i", x, x)
    return ~((nn >= _QUAT_LO) & (nn <= _QUAT_HI))


def run_batch(engine: Any, q: np.ndarray, q2: np.ndarray, out4: np.ndarray, threads: int) -> None:
    """Every row of ``q2 (B, nq)`` into ``out4 (B, n_out, 4, 4)`` (``q``: the caller's array, for the
    reference's exact error)."""
    if np.may_share_memory(q2, out4):  # q read while out is written: q first, apart
        q2 = q2.copy()
    gen = engine._generated()
    if gen is not None:
        err = _generated(gen, engine, q2, out4, threads)
        if err == 2:  # some rows with an angle beyond the polynomial's range: those on the generic kernels
            big = _rows_of_kind(engine, q2, (REV_ALIGNED, REV_GENERAL), _big_angle)
            err = 0
            if big.all() or not big.any():  # (none found: rounding at the bound; the generic kernels then)
                err = _generic(engine, q2, out4, threads)
            else:
                err = _subset(engine, q2, out4, ~big, lambda q, o: _generated(gen, engine, q, o, 1))
                if err != 2:
                    err |= _subset(engine, q2, out4, big, lambda q, o: _generic(engine, q, o, 1))
                else:  # a row judged safe still went beyond (rounding at the bound): all generic
                    err = _generic(engine, q2, out4, threads)
    else:
        err = _generic(engine, q2, out4, threads)
    if err & 1:  # a non-finite q: the reference's error
        engine._reference(q)
    elif err:  # extreme or zero quaternions: those rows (the error of a zero one) by the reference
        extreme = _rows_of_kind(engine, q2, (FLOATING,), _extreme_quaternion)
        out4[extreme] = engine._reference(q2[extreme]).reshape((-1,) + out4.shape[1:])
        if _subset(engine, q2, out4, ~extreme, lambda q, o: _generic(engine, q, o, 1)):
            out4[...] = engine._reference(q2).reshape(out4.shape)  # (rounding at the bound: all by the reference)


def _subset(engine: Any, q2: np.ndarray, out4: np.ndarray, rows: np.ndarray, run: Callable) -> int:
    """``run`` on the selected rows only, their poses scattered back into ``out4``."""
    if not rows.any():
        return 0
    part = np.empty((int(rows.sum()),) + out4.shape[1:])
    err = run(np.ascontiguousarray(q2[rows]), part)
    out4[rows] = part
    return err
