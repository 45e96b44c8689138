"""The engine's Jacobian calls: one configuration straight into the compiled kernel, batches on the
generated kernel (``generated=True``) or the generic one, on the idle cores, with the rows a kernel
cannot take (as :mod:`kinetree.engine._batch`) going elsewhere by row. Imported only by the engine.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._batch import _rows_of_kind, _big_angle, _split
from kinetree.engine._plan import REV_ALIGNED, REV_GENERAL
from kinetree.engine._reference import check_configuration, check_out

__all__ = ["FRAME_CODES", "jacobian_batch", "single_jacobian"]

FRAME_CODES = {"world": 0, "local_world_aligned": 1, "local": 2}  # as kinetree.engine._jac_kernels
_ORIGIN = np.zeros(3)  # the link origin (never written)
_ndarray, _empty, _F64 = np.ndarray, np.empty, np.dtype(np.float64)


def single_jacobian(engine: Any, kernel: Any, generated: bool, general: Any) -> Any:
    """``engine.jacobian`` for an engine of one link: a float64 ``(nq,)`` q with the frame named by a string
    or a member, no point and a fitting ``out`` (or none) goes straight into the compiled one-configuration
    kernel (generic: ``kernel(q, steps, J, frame, nq, nv)``; generated: ``kernel(q, J, frame, nq, nv,
    point)``); anything else (and any error) through ``general``, which takes 1-D q to the same kernel."""
    from kinetree.engine._jacobian import JacobianFrame

    steps, nq, nv = engine._steps, engine.arrays.nq, engine.arrays.nv
    codes = dict(FRAME_CODES) | {JacobianFrame(name): code for name, code in FRAME_CODES.items()}
    shape, ndarray, f64, empty, origin = (6, nv), _ndarray, _F64, _empty, _ORIGIN

    def jacobian(q: Any, frame: Any = "local_world_aligned", point: Any = None,
                 out: np.ndarray | None = None) -> np.ndarray:
        if type(q) is ndarray and q.ndim == 1 and q.dtype is f64 and point is None:  # only these may enter
            try:
                code = codes[frame]
            except (KeyError, TypeError):  # another frame: the general way (and its error)
                return general(engine, q, frame, point, out)
            if out is None:
                out = empty(shape)
            elif not (type(out) is ndarray and out.ndim == 2 and out.dtype is f64 and out.flags.writeable):
                return general(engine, q, frame, point, out)
            # (shapes and strides checked there: else 3)
            if not (kernel(q, out, code, nq, nv, origin) if generated else kernel(q, steps, out, code, nq, nv)):
                return out
        return general(engine, q, frame, point, out)

    jacobian.__doc__ = general.__doc__
    return jacobian


def _one_configuration(engine: Any, q: np.ndarray, code: int, point: np.ndarray | None, J: np.ndarray) -> int:
    """``q (nq,)`` into ``J (6, nv)`` by the kernel the engine's fast path uses; its error code."""
    nq, nv = engine.arrays.nq, engine.arrays.nv
    gen = engine._jac_generated()
    q = np.array(q, dtype=np.float64)  # (a fresh buffer: one numba type)
    if gen is not None:
        err = gen.one(q, J, code, nq, nv, _ORIGIN if point is None else np.array(point, dtype=np.float64))
        if "jacobian" not in vars(engine):  # compiled now: the fast path's from the next call on
            engine._install_single_jacobian(gen)
        return err
    from kinetree.engine import _jac_kernels as k

    if point is None:
        return k.jacobian_one(q, engine._steps, J, code, nq, nv)
    return k.jacobian_one_at(q, engine._steps, J, code, nq, nv, np.array(point, dtype=np.float64))


def jacobian_batch(engine: Any, q: Any, frame: Any, point: Any, out: np.ndarray | None) -> np.ndarray:
    """The general path of ``engine.jacobian``: any batch shape, a point, the reference for rows the
    kernels cannot take (non-finite q, zero or extreme quaternions) and its errors."""
    from kinetree.engine._jacobian import JacobianFrame, check_point, reference_jacobian

    arrays = engine.arrays
    if not isinstance(engine._target, int):
        raise ConfigurationError("a Jacobian is of one link: kinetree.compile(robot, link), not of "
                                 + (f"links={list(engine.links)!r}" if engine.links is not None else "every link"))
    frame = JacobianFrame.parse(frame)
    code = FRAME_CODES[frame.value]
    if not (type(q) is _ndarray and q.dtype == np.float64 and q.shape[-1:] == (arrays.nq,)):
        q = check_configuration(arrays, q)
    batch = q.shape[:-1]
    point = check_point(point, frame, batch)
    shape = batch + (6, arrays.nv)
    out = np.empty(shape) if out is None else check_out(out, shape)
    B = math.prod(batch)
    if B == 0:
        return out
    if q.ndim == 1:  # one configuration: the kernel of the fast path, whatever out and point are
        J = np.empty((6, arrays.nv))
        if _one_configuration(engine, q, code, point, J):
            J = reference_jacobian(arrays, q, engine._target, frame, point)  # (its result, or its error)
        out[...] = J
        return out
    q2 = q.reshape(B, arrays.nq) if q.flags.c_contiguous and q.flags.writeable else None
    if q2 is None or np.may_share_memory(q2, out):  # fresh buffers: one numba type, q apart from out
        q2 = np.array(q, dtype=np.float64, order="C").reshape(B, arrays.nq)
    points = (np.zeros((1, 3)) if point is None else
              np.array(np.broadcast_to(point, batch + (3,)), dtype=np.float64, order="C").reshape(-1, 3))
    J3 = out.reshape(B, 6, arrays.nv)
    errs = np.zeros(B, dtype=np.int64)
    err = _run(engine, q2, J3, code, points, errs, engine._threads_for(B * (len(engine._steps) + 4)))
    if err:
        rows = errs != 0  # non-finite q, zero or extreme quaternions: those rows by the reference
        J3[rows] = reference_jacobian(arrays, q2[rows], engine._target, frame,
                                      None if point is None else points[rows] if len(points) > 1 else points[0])
    return out


def _generic(engine: Any, q2: np.ndarray, J3: np.ndarray, code: int, points: np.ndarray, errs: np.ndarray,
             threads: int) -> int:
    from kinetree.engine import _jac_kernels as k

    steps = engine._steps
    return _split(lambda c0, c1: k.jacobian_batch(q2, steps, J3, code, points, errs, c0, c1),
                  lambda state: k.jacobian_claim(q2, steps, J3, code, points, errs, state),
                  len(q2), k.CHUNK, threads, engine._kernels)


def _run(engine: Any, q2: np.ndarray, J3: np.ndarray, code: int, points: np.ndarray, errs: np.ndarray,
         threads: int) -> int:
    """Every row into ``J3``; rows with an error code in ``errs`` (their OR returned)."""
    gen = engine._jac_generated()
    if gen is None:
        return _generic(engine, q2, J3, code, points, errs, threads)
    err = _split(lambda c0, c1: gen.run(q2, J3, code, points, c0, c1),
                 lambda state: gen.claim(q2, J3, code, points, state), len(q2), gen.CHUNK, threads, engine._kernels)
    if not err:
        return 0
    # a non-finite q (1) or an angle beyond the polynomial's range (2) in some chunk: the generic kernel
    # for the rows that have one, the generated one again for the others (their bits as alone)
    bad = _rows_of_kind(engine, q2, (REV_ALIGNED, REV_GENERAL), _big_angle) | ~np.isfinite(q2).all(axis=1)
    if bad.all() or not bad.any():  # (rounding at the bound: the generic kernel for all)
        return _generic(engine, q2, J3, code, points, errs, threads)
    good = ~bad
    part = np.empty((int(good.sum()),) + J3.shape[1:])
    pts = points[good] if len(points) > 1 else points
    if gen.run(np.ascontiguousarray(q2[good]), part, code, np.ascontiguousarray(pts), 0,
               (len(part) + gen.CHUNK - 1) // gen.CHUNK):
        return _generic(engine, q2, J3, code, points, errs, threads)
    J3[good] = part
    sub = np.zeros(int(bad.sum()), dtype=np.int64)
    part = np.empty((len(sub),) + J3.shape[1:])
    pts = points[bad] if len(points) > 1 else points
    err = _generic(engine, np.ascontiguousarray(q2[bad]), part, code, np.ascontiguousarray(pts), sub, 1)
    J3[bad] = part
    errs[bad] = sub
    return err
