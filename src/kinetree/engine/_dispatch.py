"""``Robot.fk``'s one rule: with numba installed, ``method="auto"`` runs the compiled kernels for every
call; without it, the numpy reference. Nothing else (batch size, earlier calls, import order, the disk
cache) decides which code runs, so the same arguments give the same bits in any process state.

The engines ``Robot.fk`` uses are kept here, per robot and link, for as long as the robot lives: an
engine is a pure function of the robot's array form, so keeping it changes no result, only the time a
call takes. A loop that wants to hold its own engine calls ``kinetree.compile``.
"""

from __future__ import annotations

import enum
import weakref
from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._engine import Engine, _require_numba, numba_available
from kinetree.engine._reference import check_out, reference_fk

__all__ = ["FKMethod", "default_engine", "forward_kinematics"]


class FKMethod(enum.Enum):
    """Which FK code runs: ``AUTO`` (compiled when numba is installed, else the reference),
    ``REFERENCE`` (the exact numpy pass) or ``FAST`` (the compiled kernels; needs numba)."""

    AUTO = "auto"
    REFERENCE = "reference"
    FAST = "fast"

    @classmethod
    def parse(cls, method: "FKMethod | str") -> "FKMethod":
        """``method`` as a member; the error lists the valid names."""
        if isinstance(method, cls):
            return method
        try:
            return cls(method)
        except ValueError:
            valid = ", ".join(repr(m.value) for m in cls)
            raise ConfigurationError(f"method must be one of {valid} (or kinetree.engine.FKMethod), "
                                     f"got {method!r}") from None


_AUTO, _FAST, _REFERENCE = FKMethod.AUTO, FKMethod.FAST, FKMethod.REFERENCE
_ENGINES: dict[int, tuple[Any, dict]] = {}  # id(robot) -> (weak reference to it, {link: Engine})


def default_engine(robot: Any, link: str | None) -> Engine:
    """The engine ``Robot.fk`` uses for ``robot`` and ``link`` (generic kernels, every core)."""
    entry = _ENGINES.get(id(robot))
    if entry is None or entry[0]() is not robot:
        entry = (weakref.ref(robot), {})
        _ENGINES[id(robot)] = entry
        weakref.finalize(robot, _ENGINES.pop, id(robot), None)
    engines = entry[1]
    engine = engines.get(link)
    if engine is None:
        engine = engines[link] = Engine(robot.arrays, link)
    return engine


def forward_kinematics(robot: Any, q: Any, link: str | None = None, out: np.ndarray | None = None,
                       method: FKMethod | str = _AUTO) -> np.ndarray:
    """Base-frame poses ``Ts_root_link`` of ``robot`` (see :meth:`kinetree.model.Robot.fk`)."""
    if method is _AUTO or method == "auto":
        if _COMPILED or (_COMPILED is None and _decide()):
            entry = _ENGINES.get(id(robot))  # the common case first: no function call
            engine = entry[1].get(link) if entry is not None and entry[0]() is robot else None
            return (engine or default_engine(robot, link)).fk(q, out)
    else:
        method = FKMethod.parse(method)
        if method is _FAST:
            _require_numba("method='fast'")
            return default_engine(robot, link).fk(q, out)
    arrays = robot.arrays
    result = reference_fk(arrays, q, None if link is None else arrays.link_index(link))
    if out is None:
        return result
    check_out(out, result.shape)[...] = result
    return out


_COMPILED: bool | None = None  # "auto" runs compiled code: numba is installed (decided on first use)


def _decide() -> bool:
    global _COMPILED
    _COMPILED = numba_available()
    return _COMPILED
