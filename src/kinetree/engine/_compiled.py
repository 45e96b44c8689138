"""The compiled tier: ``kinetree.compile(robot, link)``, an :class:`Engine` the caller holds.

An engine owns what compiled FK and Jacobians of one robot and one target (a link, a list of links, or
every link) need: the plan built from the robot's array form, held by the native core
(``kinetree._native``, compiled when the package is installed). Nothing is compiled at run time. Its
results depend only on the engine and the call's arguments: a configuration gets the same bits alone or
in a batch, in any row, on any number of threads, in any process state.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._arrays import KinematicArrays, RobotLike
from kinetree.engine._choices import FRAME_CODES, JacobianFrame
from kinetree.engine._compiled_batch import jacobian_rows, run_fk_batch
from kinetree.engine._plan import Plan, build_plan
from kinetree.engine._reference import reference_fk
from kinetree.engine._threads import available_cores, idle_cores
from kinetree.engine._twists import check_point
from kinetree.engine._validate import check_configuration, check_out

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["PARALLEL_MIN_WORK", "Engine", "compile"]

#: Batches run on several threads when ``B × (steps + 4 × outputs)`` reaches this (a Panda: 4096
#: configurations for every link, ~20,000 for one): below it, handing work to another thread costs more
#: than it saves. Threads never change a result.
PARALLEL_MIN_WORK = 4096 * 64

_ndarray, _empty = np.ndarray, np.empty


@dataclass(frozen=True, eq=False)
class Engine:
    """Compiled FK (and, for one link, Jacobians) of ``arrays`` for one target; make it with :func:`compile`.

    ``engine.fk(q, out=None)``: ``q (nq,)`` or ``(*batch, nq)`` → ``(*batch, 4, 4)`` for one link,
    ``(*batch, len(links), 4, 4)`` for a list of links, ``(*batch, n_links, 4, 4)`` for every link;
    poses ``T_root_link`` as ``Robot.fk``. Immutable and picklable; ``engine.plan`` is what it runs.
    """

    arrays: KinematicArrays
    link: str | None = None
    links: tuple[str, ...] | None = None
    #: big batches run on this many threads (None: every core this process may use)
    threads: int | None = None

    def __post_init__(self) -> None:
        link, links, threads = self.link, self.links, self.threads
        if link is not None and not isinstance(link, str):
            raise ConfigurationError(f"link must be a link name or None (every link), got {link!r}")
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
            object.__setattr__(self, "links", links)  # (a frozen dataclass normalising its own field)
        _ = self.target, self.plan.native  # the link names checked, the native core required, now

    def __reduce__(self) -> tuple:
        return (Engine, (self.arrays, self.link, self.links, self.threads))

    def __repr__(self) -> str:
        target = (f"link={self.link!r}" if self.link is not None else
                  f"links={list(self.links)!r}" if self.links is not None else "all links")
        return f"Engine({self.arrays.name!r}, {target}, threads={self.n_threads}, steps={len(self.plan.steps)})"

    # ----- what the engine is -------------------------------------------------------------------
    @cached_property
    def target(self) -> int | tuple[int, ...] | None:
        """The link index, the tuple of link indices, or None (every link)."""
        if self.links is not None:
            return tuple(self.arrays.link_index(name) for name in self.links)
        return None if self.link is None else self.arrays.link_index(self.link)

    @cached_property
    def plan(self) -> Plan:
        """The steps the native core runs for the target (:mod:`kinetree.engine._plan`)."""
        return build_plan(self.arrays, self.target)

    @cached_property
    def tail(self) -> tuple[int, ...]:
        """The shape of one configuration's result: ``(4, 4)`` or ``(n_out, 4, 4)``."""
        return (4, 4) if isinstance(self.target, int) else (self.plan.n_out, 4, 4)

    @cached_property
    def n_threads(self) -> int:
        """The threads big batches may use: ``threads``, or every core this process may use."""
        return self.threads or available_cores()

    def threads_for(self, work: int) -> int:
        """The threads a batch of ``work`` (``B ×`` the steps and outputs of a row) runs on now."""
        return idle_cores(self.n_threads) if self.n_threads > 1 and work >= PARALLEL_MIN_WORK else 1

    def warm_up(self) -> Engine:
        """Kept for loops written for the JIT-compiled engine: the native core needs no warm-up; returns the engine."""
        return self

    # ----- FK ------------------------------------------------------------------------------------
    @cached_property
    def fk(self) -> Callable[..., np.ndarray]:
        """``fk(q, out=None)``: base-frame poses of the engine's target for ``q (*batch, nq)``; ``out`` (a
        writeable, C-contiguous float64 array of the result's shape) is filled and returned."""
        fk_one, tail, general = self.plan.native.fk_one, self.tail, self._fk_general
        ndim = len(tail)
        ndarray, empty = _ndarray, _empty

        def fk(q: ArrayLike, out: np.ndarray | None = None) -> np.ndarray:
            if out is None:
                if type(q) is not ndarray or q.ndim != 1:
                    return general(q, None)
                out = empty(tail)
            try:  # one configuration: fk_one checks q's dtype and length, out's dtype, layout, shape and
                if not fk_one(q, out, ndim):  # writeability (else TypeError or an error code: the general way)
                    return out
            except TypeError:
                pass
            return general(q, out)

        fk.__doc__ = Engine.fk.__doc__
        return fk

    def _reference(self, q: np.ndarray) -> np.ndarray:
        target = self.target
        T = reference_fk(self.arrays, q, None if isinstance(target, tuple) else target)
        return T[..., list(target), :, :] if isinstance(target, tuple) else T

    def _fk_general(self, q: ArrayLike, out: np.ndarray | None) -> np.ndarray:
        q = check_configuration(self.arrays, q, finite=False)  # (non-finite rows: flagged)
        batch = q.shape[:-1]
        shape = batch + self.tail
        out = np.empty(shape) if out is None else check_out(out, shape)
        B = math.prod(batch)
        if B == 0:
            return out
        q2 = np.require(q, np.float64, ["C", "A"]).reshape(B, self.arrays.nq)
        out4 = out.reshape((B, self.plan.n_out, 4, 4))
        run_fk_batch(self, q, q2, out4)
        return out

    # ----- Jacobians -----------------------------------------------------------------------------
    @cached_property
    def jacobian(self) -> Callable[..., np.ndarray]:
        """``jacobian(q, frame="local_world_aligned", point=None, out=None)``: the ``(*batch, 6, nv)``
        Jacobian of the engine's link at ``q (*batch, nq)`` in ``frame``, as :meth:`Robot.jacobian`
        (docs/conventions.md, "Jacobians"); an engine of one link only. ``out`` is filled and returned."""
        if not isinstance(self.target, int):
            what = f"links={list(self.links)!r}" if self.links is not None else "every link"
            raise ConfigurationError(f"a Jacobian is of one link: kinetree.compile(robot, link), not of {what}")
        one, general = self.plan.native.jacobian_one, self._jacobian_general
        codes = dict(FRAME_CODES) | {JacobianFrame(name): code for name, code in FRAME_CODES.items()}
        shape, ndarray, empty = (6, self.arrays.nv), _ndarray, _empty

        def jacobian(q: ArrayLike, frame: Any = "local_world_aligned", point: Any = None,
                     out: np.ndarray | None = None) -> np.ndarray:
            if point is None:
                try:
                    code = codes[frame]
                except (KeyError, TypeError):  # another frame: the general way (and its error)
                    return general(q, frame, point, out)
                if out is None:
                    if type(q) is not ndarray or q.ndim != 1:
                        return general(q, frame, point, out)
                    out = empty(shape)
                try:  # one configuration: the binding checks the arrays (else TypeError or an error code)
                    if not one(q, out, code, None):
                        return out
                except TypeError:
                    pass
            return general(q, frame, point, out)

        jacobian.__doc__ = Engine.jacobian.__doc__
        return jacobian

    def _jacobian_general(self, q: ArrayLike, frame: Any, point: Any, out: np.ndarray | None) -> np.ndarray:
        arrays = self.arrays
        frame = JacobianFrame.parse(frame)
        q = check_configuration(arrays, q, finite=False)  # (non-finite rows: flagged)
        batch = q.shape[:-1]
        point = check_point(point, frame, batch)
        shape = batch + (6, arrays.nv)
        out = np.empty(shape) if out is None else check_out(out, shape)
        B = math.prod(batch)
        if B:
            q2 = np.require(q, np.float64, ["C", "A"]).reshape(B, arrays.nq)
            points = (np.zeros((1, 3)) if point is None else np.array(  # (a copy: apart from out)
                np.broadcast_to(point, batch + (3,)) if point.ndim > 1 else point[None], dtype=np.float64
            ).reshape(-1, 3))
            jacobian_rows(self, q2, out.reshape(B, 6, arrays.nv), frame, points)
        return out


def compile(robot: RobotLike, link: str | None = None, *, links: Sequence[str] | None = None,  # noqa: A001 - kinetree.compile is the public name
            threads: int | None = None, generated: bool | None = None) -> Engine:
    """The compiled FK engine of ``robot``: the state a control or optimisation loop holds (``engine.fk(q, out)``).

    Args:
        link: one link (None: every link).
        links: several links instead, in this order.
        threads: the most threads a big batch (``PARALLEL_MIN_WORK``) runs on; None: every core this process may
            use (a batch takes only the idle ones).
        generated: accepted and ignored, with a ``DeprecationWarning`` (the per-robot kernels are gone).

    Returns:
        An :class:`~kinetree.engine.Engine`: ``fk``, and ``jacobian`` for one link; native code compiled when
        kinetree was installed, nothing at run time.

    Raises:
        NativeCoreMissing: the native core is not built (it says why and how to get it).
        NameNotFoundError: an unknown link.
    """
    if generated is not None:
        warnings.warn("kinetree.compile(generated=...) has no effect and will be removed: the native kernels "
                      "need no per-robot generated code; drop the argument", DeprecationWarning, stacklevel=2)
    chosen = None if links is None else tuple(links) if not isinstance(links, str) else links  # a str: Engine refuses it
    return Engine(robot.arrays, link, chosen, threads)  # type: ignore[arg-type]
