"""Batches through an engine's native plan, so that every configuration's result depends on it alone.

Each chunk of a batch runs the same native code whichever thread claims it (:mod:`kinetree.engine._threads`).
Rows a kernel cannot take go elsewhere *by row*, never by batch: a non-finite q is the reference's error;
a row with an extreme floating quaternion (|q|² outside [QUAT_MIN, QUAT_MAX]) takes the numpy reference
(its result, or the error of a zero quaternion). The other rows keep the bits they would have alone.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from kinetree.engine._choices import FRAME_CODES
from kinetree.engine._constants import FK_CHUNK, JACOBIAN_CHUNK, QUAT_MAX, QUAT_MIN, ErrorBit, Motion
from kinetree.engine._threads import run_claimed
from kinetree.engine._twists import reference_jacobian

__all__ = ["jacobian_rows", "run_fk_batch"]


def _run(run: Callable[[int, int], int], claim: Callable[[np.ndarray], int], B: int, chunk: int,
         threads: int) -> int:
    """``run(0, n_chunks)`` on this thread, or ``claim(state)`` on up to ``threads`` threads claiming
    chunks from a shared state; the OR of the error bits."""
    n_chunks = (B + chunk - 1) // chunk
    if threads <= 1 or n_chunks <= 1:
        return run(0, n_chunks)
    return run_claimed(claim, n_chunks, threads)


def _internal(err: int) -> None:
    if err & ErrorBit.BAD_SHAPE:  # the engine passed arrays its plan does not fit (or overlapping): a bug
        raise AssertionError("kinetree: the native core refused arrays of another shape than the plan's")


def extreme_quaternion_rows(plan: Any, q2: np.ndarray) -> np.ndarray:
    """``(B,)`` bool: rows whose floating joint's |quaternion|² leaves [QUAT_MIN, QUAT_MAX] for some step."""
    bad = np.zeros(len(q2), dtype=bool)
    for s in plan.steps[plan.steps["motion"] == Motion.FLOATING]:
        start, mult, off = int(s["q_start"]), float(s["multiplier"]), float(s["offset"])
        x = mult * q2[:, start + 3:start + 7] + off if (mult != 1.0 or off != 0.0) else q2[:, start + 3:start + 7]
        with np.errstate(over="ignore", under="ignore"):  # (extreme values: the point of the test)
            nn = x[:, 0] * x[:, 0] + x[:, 1] * x[:, 1] + x[:, 2] * x[:, 2] + x[:, 3] * x[:, 3]  # the core's order
        bad |= ~((nn >= QUAT_MIN) & (nn <= QUAT_MAX))
    return bad


def run_fk_batch(engine: Any, q: np.ndarray, q2: np.ndarray, out4: np.ndarray) -> None:
    """Every row of ``q2 (B, nq)`` into ``out4 (B, n_out, 4, 4)`` (``q``: the caller's array, for the
    reference's exact error)."""
    native = engine.plan.native
    if np.may_share_memory(q2, out4):  # q inside out: read whole before any row is written (else refused)
        q = q2 = q2.copy()
    B = len(q2)
    threads = engine.threads_for(B * (len(engine.plan.steps) + 4 * out4.shape[1]))
    err = _run(lambda c0, c1: native.fk_range(q2, out4, c0, c1), lambda state: native.fk_claim(q2, out4, state),
               B, FK_CHUNK, threads)
    _internal(err)
    if err & ErrorBit.NON_FINITE:
        engine._reference(q)  # raises the reference's error
    if err & ErrorBit.EXTREME_QUATERNION:  # those rows by the reference (the error of a zero one)
        rows = extreme_quaternion_rows(engine.plan, q2)
        out4[rows] = engine._reference(q2[rows]).reshape((-1,) + out4.shape[1:])


def jacobian_rows(engine: Any, q2: np.ndarray, J3: np.ndarray, frame: Any, points: np.ndarray) -> None:
    """Every row of ``q2 (B, nq)`` into ``J3 (B, 6, nv)`` in ``frame`` at ``points`` (``(1, 3)`` for every
    row or ``(B, 3)``, link frame); rows the kernel flags by the reference (its result, or its error)."""
    native = engine.plan.native
    if np.may_share_memory(q2, J3):  # q inside J: read whole before any row is written (else refused)
        q2 = q2.copy()
    B = len(q2)
    code = int(FRAME_CODES[frame.value])
    errors = np.zeros(B, dtype=np.int64)
    threads = engine.threads_for(B * (len(engine.plan.steps) + 4))
    err = _run(lambda c0, c1: native.jacobian_range(q2, J3, code, points, errors, c0, c1),
               lambda state: native.jacobian_claim(q2, J3, code, points, errors, state), B, JACOBIAN_CHUNK, threads)
    _internal(err)
    if err:
        rows = errors != 0
        point = None if not points.any() and len(points) == 1 else points[rows] if len(points) > 1 else points[0]
        J3[rows] = reference_jacobian(engine.arrays, q2[rows], engine.target, frame, point)
