"""The compiled kinematics engine: ``kinetree.compile(robot, link)``, an object the caller holds.

An :class:`Engine` owns everything compiled FK of one robot and one target (a link, a list of links, or
every link) needs: the plan built from the robot's array form, the generic numba kernels (compiled once for
all robots, cached on disk) and, with ``generated=True``, the robot's generated straight-line kernel. Its
results depend only on the engine and ``q``: a configuration in a batch gets the same pose whatever the
batch size, its other rows, the number of threads, earlier calls or the state of the disk cache. numba is
imported when an engine is made, never at ``import kinetree``.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from kinetree._errors import ConfigurationError, MissingDependencyError
from kinetree.engine._arrays import KinematicArrays
from kinetree.engine._plan import plan_steps
from kinetree.engine._reference import check_configuration, check_out, reference_fk
from kinetree.engine._batch import run_batch
from kinetree.engine._jac_run import jacobian_batch, single_jacobian
from kinetree.engine._threads import available_cores, idle_cores

__all__ = ["Engine", "GENERATED_MAX_STEPS", "PARALLEL_MIN_WORK", "compile", "numba_available"]

#: Batches run on several threads when ``B × (steps + 4 × outputs)`` reaches this (a Panda: 4096
#: configurations for every link, ~20,000 for one): below it, handing work to another thread costs more
#: than it saves. Threads never change a result.
PARALLEL_MIN_WORK = 4096 * 64
#: ``generated=True`` builds a generated kernel only for plans of at most this many steps, without planar
#: or floating joints (numba's compile time grows faster than the code); others keep the generic kernels.
GENERATED_MAX_STEPS = 32

_available: list[bool] = []


def numba_available() -> bool:
    """Whether numba is installed (looked up once, without importing it)."""
    if not _available:
        from importlib.util import find_spec

        try:
            spec = find_spec("numba")
        except (ImportError, ValueError):  # e.g. sys.modules["numba"] = None: blocked on purpose
            spec = None
        _available.append(spec is not None)
    return _available[0]


def _require_numba(what: str) -> None:
    if not numba_available():
        raise MissingDependencyError(what, "numba", extra="fast")


_KERNELS: list = []


def compiled_kernels() -> tuple[Any, Any]:
    """The batched and one-configuration kernel modules (importing numba); a numba that is installed
    but cannot be imported (e.g. older than the installed numpy) is a MissingDependencyError naming why."""
    if not _KERNELS:
        _require_numba("kinetree.compile (compiled kinematics)")
        try:
            from kinetree.engine import _kernels, _single
        except ImportError as e:
            raise MissingDependencyError(f"compiled kinematics (numba is installed but cannot be imported: {e})",
                                         "a working numba", extra="fast") from None
        _KERNELS.extend((_kernels, _single))
    return _KERNELS[0], _KERNELS[1]


def _entry_point(kernel: Any) -> Any:
    """The compiled entry point of an eagerly compiled kernel, without the dispatcher's type
    resolution: callers must pass exactly its signature's types."""
    try:
        return kernel.overloads[kernel.signatures[0]].entry_point
    except (AttributeError, IndexError, KeyError):  # another numba: the dispatcher itself
        return kernel


_F64 = np.dtype(np.float64)
_ndarray, _empty = np.ndarray, np.empty


class Engine:
    """Compiled FK of ``arrays`` (a robot's array form) for one target; make it with :func:`compile`.

    ``engine.fk(q, out=None)``: ``q (nq,)`` or ``(*batch, nq)`` → ``(*batch, 4, 4)`` for one link,
    ``(*batch, len(links), 4, 4)`` for a list of links, ``(*batch, n_links, 4, 4)`` for every link;
    poses ``T_root_link`` as ``Robot.fk``. Immutable and picklable (unpickling rebuilds the kernels).
    """

    def __init__(self, arrays: KinematicArrays, link: str | None = None, links: Sequence[str] | None = None,
                 generated: bool = False, threads: int | None = None) -> None:
        _require_numba("kinetree.compile (compiled kinematics)")
        if link is not None and links is not None:
            raise ConfigurationError(f"give link={link!r} or links=[...], not both")
        if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or threads < 1):
            raise ConfigurationError(f"threads must be a positive integer or None (every core), got {threads!r}")
        if links is not None:
            if isinstance(links, str):
                raise ConfigurationError(f"links must be a sequence of link names, got the string {links!r}; "
                                         f"use link={links!r} for one link")
            links = tuple(links)
            repeated = sorted({name for name in links if links.count(name) > 1})
            if repeated:
                raise ConfigurationError(f"links names {', '.join(map(repr, repeated))} more than once; "
                                         "each link may be listed once")
            target: Any = tuple(arrays.link_index(name) for name in links)
            n_out: int | None = len(links)
        elif link is not None:
            target, n_out = arrays.link_index(link), None
        else:
            target, n_out = None, arrays.n_links
        steps, n_slots, root_pos = plan_steps(arrays, target)
        _kernels, _single = compiled_kernels()

        tail = (4, 4) if n_out is None else (n_out, 4, 4)
        single = None if isinstance(target, tuple) else _entry_point(
            _single.fk_one_all if target is None else _single.fk_one_link)
        vars(self).update(arrays=arrays, link=link, links=links, generated=bool(generated), threads=threads,
                          _threads=threads or available_cores(), _target=target, _steps=steps, _n_slots=n_slots,
                          _root_pos=root_pos, _tail=tail, _kernels=_kernels, _gen=[])
        if isinstance(target, int):
            vars(self)["_jac_gen"] = []
            if not generated:  # (a generated engine's comes with its kernel: _jac_generated)
                self._install_single_jacobian(None)
        if single is not None:  # the instance's own fk: one configuration in as few steps as possible
            vars(self)["fk"] = _single_call(self, single, steps, arrays.nq, tail)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Engine is immutable: cannot set {name!r}; compile another one")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"Engine is immutable: cannot delete {name!r}")

    def __reduce__(self) -> tuple:
        return (Engine, (self.arrays, self.link, self.links, self.generated, self.threads))

    def __repr__(self) -> str:
        target = (f"link={self.link!r}" if self.link is not None else
                  f"links={list(self.links)!r}" if self.links is not None else "all links")
        return (f"Engine({self.arrays.name!r}, {target}, generated={self.generated}, threads={self._threads}, "
                f"steps={len(self._steps)})")

    @property
    def uses_generated(self) -> bool:
        """Whether batches run a generated kernel: ``generated=True`` and a plan it can take (at most
        ``GENERATED_MAX_STEPS`` steps, no planar or floating joint)."""
        return self._generated() is not None

    def fk(self, q: Any, out: np.ndarray | None = None) -> np.ndarray:
        """Base-frame poses of the engine's target for ``q (*batch, nq)``; ``out`` (a writeable,
        C-contiguous float64 array of the result's shape) is filled and returned."""
        q = check_configuration(self.arrays, q) if type(q) is not _ndarray or q.dtype is not _F64 else q
        if q.ndim == 1 and "fk" in vars(self):
            if q.dtype is not _F64:  # float64 in another dtype object (e.g. unpickled): the canonical one
                q = q.astype(_F64)
            if out is None:
                return vars(self)["fk"](q)
            check_out(out, self._tail)
            if type(out) is not _ndarray or out.dtype is not _F64:  # a subclass, another dtype object
                out[...] = vars(self)["fk"](q)
                return out
            return vars(self)["fk"](q, out)
        return self._batch(q, out)

    def jacobian(self, q: Any, frame: Any = "local_world_aligned", point: Any = None,
                 out: np.ndarray | None = None) -> np.ndarray:
        """``(*batch, 6, nv)`` Jacobian of the engine's link at ``q (*batch, nq)`` in ``frame``, as
        :meth:`Robot.jacobian` (docs/conventions.md, "Jacobians"); an engine of one link only. ``out`` (a
        writeable, C-contiguous float64 array of the result's shape) is filled and returned."""
        return jacobian_batch(self, q, frame, point, out)

    def warm_up(self) -> "Engine":
        """Compile now (or load from the disk cache) every kernel this engine's calls use, the
        generated one included, so that no later call pays a compilation; returns the engine."""
        q = np.zeros((1, self.arrays.nq))
        self._batch(q, None)
        self.fk(q[0])
        out4 = np.empty((1,) + (self._tail if len(self._tail) == 3 else (1, 4, 4)))
        state = np.zeros(4, dtype=np.int64)  # no chunk to claim: compiles the threads' kernels, runs nothing
        k = self._kernels
        k.fk_claim(q, self._steps, self._n_slots, out4, self._root_pos, state)
        k.atomic_load(state, k.DONE)
        if self._generated() is not None:
            self._generated().claim(q, out4, state)
        if isinstance(self._target, int):  # the Jacobian's kernels too, the threads' included
            self.jacobian(q[0])
            self.jacobian(q)
            from kinetree.engine import _jac_kernels

            J = np.empty((1, 6, self.arrays.nv))
            _jac_kernels.jacobian_claim(q, self._steps, J, 1, np.zeros((1, 3)), np.zeros(1, dtype=np.int64),
                                        state)
            if self._jac_generated() is not None:
                self._jac_generated().claim(q, J, 1, np.zeros((1, 3)), state)
        return self

    # ----- batches -----------------------------------------------------------------------------
    def _reference_target(self) -> Any:
        return self._target if not isinstance(self._target, tuple) else None

    def _reference(self, q: np.ndarray) -> np.ndarray:
        T = reference_fk(self.arrays, q, self._reference_target())
        if isinstance(self._target, tuple):
            T = T[..., list(self._target), :, :]
        return T

    def _batch(self, q: Any, out: np.ndarray | None) -> np.ndarray:
        nq = self.arrays.nq
        if not (type(q) is np.ndarray and q.dtype == np.float64 and q.ndim >= 1 and q.shape[-1] == nq):
            q = check_configuration(self.arrays, q)
        batch = q.shape[:-1]
        shape = batch + self._tail
        out = np.empty(shape) if out is None else check_out(out, shape)
        B = math.prod(batch)
        if B == 0:
            return out
        if q.ndim == 2 and q.flags.c_contiguous and q.flags.writeable:
            q2 = q
        else:  # a copy: a read-only or strided q would be another numba type, so another compilation
            q2 = np.array(q, dtype=np.float64, order="C").reshape(B, nq)
        out4 = out.reshape((B,) + self._tail) if len(self._tail) == 3 else out.reshape(B, 1, 4, 4)
        run_batch(self, q, q2, out4, self._threads_for(B * (len(self._steps) + 4 * out4.shape[1])))
        return out

    def _threads_for(self, work: int) -> int:
        """The threads a batch of ``work`` (``B ×`` the steps and outputs of a row) runs on."""
        return idle_cores(self._threads) if self._threads > 1 and work >= PARALLEL_MIN_WORK else 1

    def _generated(self) -> Any:
        """The generated kernel module, built on first use (None: not asked for, or not possible)."""
        if not self.generated:
            return None
        if not self._gen:
            mod = None
            if len(self._steps) <= GENERATED_MAX_STEPS and self.arrays.nq:
                from kinetree.engine._codegen import kernel_module

                mod = kernel_module(self._steps, self.arrays.nq, self._target is None, self._root_pos)
            self._gen.append(mod)
        return self._gen[0]

    def _jac_generated(self) -> Any:
        """The generated Jacobian kernel module, built on first use (None: not asked for, or not possible)."""
        if not self.generated:
            return None
        if not self._jac_gen:
            mod = None
            if len(self._steps) <= GENERATED_MAX_STEPS and self.arrays.nq:
                from kinetree.engine._codegen_jac import jacobian_module

                mod = jacobian_module(self._steps, self.arrays.nq, self.arrays.nv)
            self._jac_gen.append(mod)
            self._install_single_jacobian(mod)
        return self._jac_gen[0]

    def _install_single_jacobian(self, mod: Any) -> None:
        """The instance's own ``jacobian``: one configuration straight into the one-configuration kernel
        (the generated module's ``one`` once it is compiled, else the generic one; the general path takes
        1-D q to the same kernel, so the result does not depend on which way a call goes)."""
        if mod is not None:
            if not mod.one.signatures:  # compiled on the first 1-D call (the general path), not for batches
                return
            kernel = _entry_point(mod.one)
        else:
            from kinetree.engine import _jac_kernels

            kernel = _entry_point(_jac_kernels.jacobian_one)
        vars(self)["jacobian"] = single_jacobian(self, kernel, mod is not None, Engine.jacobian)


def _single_call(engine: Engine, kernel: Any, steps: np.ndarray, nq: int, tail: tuple) -> Any:
    """``engine.fk`` for an engine of one link or every link: a float64 ``(nq,)`` q goes straight into
    the compiled one-configuration kernel (which checks shapes and strides itself), anything else
    through :meth:`Engine.fk`."""
    general, ndarray, f64, empty, ndim_out = Engine.fk, _ndarray, _F64, _empty, len(tail)

    def fk(q: Any, out: np.ndarray | None = None) -> np.ndarray:
        if type(q) is ndarray and q.ndim == 1 and q.dtype is f64:  # only these may enter the kernel
            if out is None:
                out = empty(tail)
            elif not (type(out) is ndarray and out.ndim == ndim_out and out.dtype is f64 and out.flags.writeable):
                return general(engine, q, out)
            err = kernel(q, steps, out, nq)
            if err:
                if err == 3:  # q or out of another shape, out not C-contiguous: the error that says which
                    check_configuration(engine.arrays, q)
                    check_out(out, tail)
                    raise ConfigurationError(f"out must be a C-contiguous float64 array of shape {tail}, "
                                             f"got strides {out.strides}")
                out[...] = reference_fk(engine.arrays, q, engine._reference_target())  # non-finite q, …
            return out
        return general(engine, q, out)

    fk.__doc__ = Engine.fk.__doc__
    return fk


def compile(robot: Any, link: str | None = None, *, links: Sequence[str] | None = None,  # noqa: A001
            generated: bool = False, threads: int | None = None) -> Engine:
    """The compiled FK engine of ``robot`` for ``link`` (None: every link) or ``links=[...]``.

    ``generated=True``: batches run the robot's generated straight-line kernel (the fastest; built on the
    first batched call or by ``engine.warm_up()``, then loaded from the disk cache by later processes;
    plans of at most ``GENERATED_MAX_STEPS`` steps without planar/floating joints, else the generic
    kernels). ``threads``: big batches (``PARALLEL_MIN_WORK``) run on this many threads (default: every
    core this process may use). Needs numba (``pip install "kinetree[fast]"``).
    """
    return Engine(robot.arrays, link, links, generated, threads)
