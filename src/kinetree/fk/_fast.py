"""The compiled FK path: per-robot plan + numba kernels, chosen by size from ``forward_kinematics``.

numba is imported here lazily (on the first fast call), never at ``import kinetree``; without numba
every call takes the numpy reference path. Results agree with the reference to ~1e-15 (tested at
1e-12), not bit for bit: the kernels use their own sin/cos and fold constant transforms.
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError, KinetreeError
from kinetree.fk._fast_plan import plan_for
from kinetree.model import Robot

__all__ = ["PARALLEL_MIN_BATCH", "fast_forward_kinematics", "numba_available", "single_call", "use_fast",
           "warm_up"]

#: Batches at least this large run on all of numba's threads; smaller ones on one (no thread start-up).
PARALLEL_MIN_BATCH = 2048
#: ``method="auto"`` uses the compiled kernels for a batch this large, or for any batch once numba is
#: loaded: single configurations and small batches never pay numba's import (e.g. the CLI).
AUTO_MIN_BATCH = 64

#: Batches at least this large use the robot's generated kernel for their link (or all links) when
#: it is built: by ``warm_up``, or already in the disk cache (then it loads in ≈ 0.05 s). Calls never
#: compile one themselves unless ``GENERATED_BUILD_ON_USE``: a compilation takes seconds to minutes
#: (here ≈ 20 s for a Panda's all-links kernel of 12 steps; one link: ≈ 2-5 s), and the generic
#: kernels are within ≈ 1.5× of it (Panda: 268 vs 190 ns all links, 55 vs 36 ns one link).
GENERATED_MIN_BATCH = 2048
GENERATED_BUILD_ON_USE = False
#: Plans of more steps (joints on the path to the link, or in the whole tree) keep the generic kernels:
#: numba's compile time grows faster than the code (≈ 3 min for the 59 steps of Talos' all links, for
#: a 1.3× faster kernel).
GENERATED_MAX_STEPS = 32
#: ``method="auto"`` also switches a robot to the compiled path once it has computed this many
#: configurations on the numpy reference in this process (≈ 0.2 ms each for a 7-DoF arm: the loop
#: of single calls has then paid numba's one-off import and kernel load, ≈ 0.3-0.7 s, several times).
AUTO_AFTER_CONFIGS = 2000

_available: bool | None = None
_kernels: Any = None


def numba_available() -> bool:
    """Whether numba can be imported (checked once, without importing it)."""
    global _available
    if _available is None:
        from importlib.util import find_spec

        _available = find_spec("numba") is not None
    return _available


def _load_kernels() -> Any:
    global _kernels
    if _kernels is None:
        from kinetree.fk import _fast_kernels

        _kernels = _fast_kernels
    return _kernels


def use_fast(robot: Robot, n_configs: int) -> bool:
    """``method="auto"``: whether this call takes the compiled path."""
    if not numba_available():
        return False
    # below the threshold numba is worth using only once loaded (≈ 2 µs vs ≈ 200 µs for the numpy
    # reference on one Panda configuration here) or once the robot's calls add up: a one-off call
    # (the CLI) never pays its import
    if n_configs >= AUTO_MIN_BATCH or "numba" in sys.modules:
        return True
    done = robot.__dict__.get("_fk_reference_configs", 0) + n_configs
    robot.__dict__["_fk_reference_configs"] = done  # a derived counter, like the cached properties
    return done > AUTO_AFTER_CONFIGS


def fast_forward_kinematics(robot: Robot, q: Any, link: str | None = None,
                            out: np.ndarray | None = None, *, always_generated: bool = False) -> np.ndarray:
    """As :func:`kinetree.fk.forward_kinematics`, with the compiled kernels (numba required).

    ``always_generated``: build the robot's generated kernel even for a small batch, so that every
    configuration is computed by the same code whatever the batch size (the workspace's bit-identical
    results under any chunking rely on it; robots with planar/floating joints use the generic kernel).
    """
    if not numba_available():
        raise KinetreeError("method='fast' needs numba: pip install 'kinetree[fast]'")
    kernels = _load_kernels()
    plan = plan_for(robot)
    if not (type(q) is np.ndarray and q.dtype == np.float64 and q.ndim >= 1 and q.shape[-1] == plan.nq):
        q = robot.check_configuration(q)
    if q.ndim == 1 and not always_generated:
        T = single_call(robot, link)(q, out)
        if T is not None:
            return T
    batch = q.shape[:-1]
    si, sf, n_slots, root_out = plan.target(link)
    n_out = plan.n_links if root_out else 1
    tail = (n_out, 4, 4) if root_out else (4, 4)
    if out is None:
        out = np.empty(batch + tail)
    elif not (isinstance(out, np.ndarray) and out.shape == batch + tail and out.dtype == np.float64
              and out.flags.c_contiguous and out.flags.writeable):
        raise ConfigurationError(f"out must be a writeable C-contiguous float64 array of shape {batch + tail}, "
                                 f"got {_describe(out)}")
    B = math.prod(batch)
    if B == 0:
        return out
    if q.ndim == 2 and q.flags.c_contiguous and q.flags.writeable:
        q2 = q
    else:  # a copy: a read-only q would be another numba type, so another compilation
        q2 = np.array(q, dtype=np.float64, order="C").reshape(B, plan.nq)
    out4 = out.reshape(B, n_out, 4, 4)
    gen = _generated(plan, link, si, sf, root_out, GENERATED_MIN_BATCH if always_generated else B,
                     wait=always_generated)
    if gen is not None:
        if B >= PARALLEL_MIN_BATCH:
            err = gen.par(q2, out4, min((B + gen.CHUNK - 1) // gen.CHUNK, 4 * kernels.nb.get_num_threads()))
        else:
            err = gen.run(q2, out4, 0, (B + gen.CHUNK - 1) // gen.CHUNK)
        if err == 2:  # an angle beyond the polynomial's range: the generic kernels (libm for those)
            gen = None
    if gen is None and B >= PARALLEL_MIN_BATCH:
        n_tasks = min((B + kernels.CHUNK - 1) // kernels.CHUNK, 4 * kernels.nb.get_num_threads())
        err = kernels.fk_parallel(q2, si, sf, n_slots, out4, root_out, n_tasks)
    elif gen is None:
        err = kernels.fk_serial(q2, si, sf, n_slots, out4, root_out)
    if err:  # non-finite q, a zero or extreme quaternion: the reference's result, or its exact error
        from kinetree.fk._reference import forward_kinematics

        out[...] = forward_kinematics(robot, q, link, method="reference")
    return out


_F64 = np.dtype(np.float64)


def single_call(robot: Robot, link: str | None) -> Any:
    """The robot's compiled one-configuration FK for ``link`` (None: all links), built on first use
    and kept in ``robot.__dict__["_fk_single"]`` (looked up there first by ``forward_kinematics`` and
    ``Robot.fk``): ``one(q, out=None) -> T`` for a float64 ``(nq,)`` array and a valid ``out``
    (anything else: None, the caller's general path). The kernels are generic over robots
    (:mod:`kinetree.fk._fast_single`): nothing is compiled per robot."""
    singles = robot.__dict__.setdefault("_fk_single", {})
    if link not in singles:
        from kinetree.fk import _fast_single

        plan = plan_for(robot)
        si, sf, _, root_out = plan.target(link)
        if root_out:
            shape, kernel = (plan.n_links, 4, 4), _fast_single.fk_one_all
        else:
            shape, kernel = (4, 4), _fast_single.fk_one_link
        singles[link] = _single_wrapper(robot, link, _entry_point(kernel), si, sf, shape)
    return singles[link]


def _entry_point(kernel: Any) -> Any:
    """The compiled entry point of an eagerly compiled kernel, without the dispatcher's type
    resolution (≈ 0.3 µs a call): callers must pass exactly its signature's types."""
    try:
        return kernel.overloads[kernel.signatures[0]].entry_point
    except (AttributeError, IndexError, KeyError):  # another numba: the dispatcher itself
        return kernel


def _single_wrapper(robot: Robot, link: str | None, kernel: Any, si: np.ndarray, sf: np.ndarray,
                    shape: tuple) -> Any:
    empty, ndarray, f64, shape_q = np.empty, np.ndarray, _F64, (robot.nq,)

    def one(q: Any, out: np.ndarray | None = None) -> np.ndarray | None:
        # exactly the kernel's types (its entry point does not check them): else the general path
        if type(q) is not ndarray or q.dtype is not f64 or q.shape != shape_q:
            return None
        if out is None:
            out = empty(shape)
        elif type(out) is not ndarray or out.dtype is not f64 or out.shape != shape:
            return None  # the general path names what is wrong with it
        else:
            flags = out.flags
            if not (flags.c_contiguous and flags.writeable):
                return None
        if kernel(q, si, sf, out):  # non-finite q, a zero or extreme quaternion: the reference's
            from kinetree.fk._reference import forward_kinematics  # result, or its exact error

            out[...] = forward_kinematics(robot, q, link, method="reference")
        return out

    return one


def _generated(plan, link, si, sf, root_out, B, wait):  # noqa: ANN001, ANN202
    """The plan's generated kernel module for this link, or None: the generic kernels (planar/floating
    joints, a plan of more than ``GENERATED_MAX_STEPS`` steps, a small batch, or a kernel neither built
    nor in the disk cache; ``wait``: build it now)."""
    gens = plan.__dict__.setdefault("_generated", {})
    if link in gens or B < GENERATED_MIN_BATCH:
        return gens.get(link)
    if len(si) > GENERATED_MAX_STEPS or not plan.nq:
        gens[link] = None
        return None
    build = wait or GENERATED_BUILD_ON_USE
    looked = plan.__dict__.setdefault("_looked_in_cache", set())
    if build or link not in looked:  # the disk cache looked in once: writing the source takes ms
        looked.add(link)
        mod = _build(plan, si, sf, root_out, only_cached=not build)
        if mod is not None or build:  # built, or none to build (planar/floating); not yet: warm_up may
            gens[link] = mod
    return gens.get(link)


def _build(plan, si, sf, root_out, only_cached):  # noqa: ANN001, ANN202
    """The generated module, compiled (or loaded from the disk cache) for the types of the calls; None
    when ``only_cached`` and it is not in the disk cache."""
    from kinetree.fk._fast_codegen import kernel_module

    mod = kernel_module(si, sf, plan.nq, root_out, only_cached)
    if mod is not None:  # compiled for the call's types (C-contiguous, writeable), not run
        nb = _load_kernels().nb
        q, out = nb.typeof(np.zeros((1, plan.nq))), nb.typeof(np.empty((1, plan.n_links if root_out else 1, 4, 4)))
        mod.run.compile((q, out, nb.int64, nb.int64))
        mod.par.compile((q, out, nb.int64))
    return mod


def warm_up(robot: Robot, link: str | None = None) -> None:
    """Build now (or load from the disk cache) every compiled kernel FK of ``robot`` for ``link``
    (None: all links) uses, the generated one included: before a timing or control loop, so that no
    call pays a compilation and big batches take the fastest kernel; later processes load it from the
    disk cache. Needs numba."""
    if not numba_available():
        raise KinetreeError("warm_up needs numba: pip install 'kinetree[fast]'")
    plan = plan_for(robot)
    si, sf, n_slots, root_out = plan.target(link)
    kernels = _load_kernels()
    q, out = np.zeros((1, plan.nq)), np.empty((1, plan.n_links if root_out else 1, 4, 4))
    kernels.fk_serial(q, si, sf, n_slots, out, root_out)
    kernels.fk_parallel(q, si, sf, n_slots, out, root_out, 1)
    single_call(robot, link)
    _generated(plan, link, si, sf, root_out, GENERATED_MIN_BATCH, wait=True)


def _describe(a: Any) -> str:
    if isinstance(a, np.ndarray):
        return f"shape {a.shape}, dtype {a.dtype}, C-contiguous={a.flags.c_contiguous}"
    return type(a).__name__
