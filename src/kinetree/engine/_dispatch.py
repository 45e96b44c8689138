"""``Robot.fk``'s one rule: with numba installed, ``method="auto"`` runs the compiled kernels for every
call; without it, the numpy reference. Nothing else (batch size, earlier calls, import order, the disk
cache) decides which code runs, so the same arguments give the same bits in any process state.

The engines ``Robot.fk`` uses are kept here, per robot and link, for as long as the robot lives: an
engine is a pure function of the robot's array form, so keeping it changes no result, only the time a
call takes. A loop that wants to hold its own engine calls ``kinetree.compile``.
"""

from __future__ import annotations

import enum
import warnings
import weakref
from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError, MissingDependencyError
from kinetree.engine._engine import Engine, _require_numba, compiled_kernels, numba_available
from kinetree.engine._reference import check_out, reference_fk

__all__ = ["FKMethod", "default_engine", "forward_kinematics", "use_compiled"]


class FKMethod(enum.Enum):
    """Which FK code runs: ``AUTO`` (compiled when numba is installed, else the reference),
    ``REFERENCE`` (the exact numpy pass) or ``FAST`` (the compiled kernels; needs numba)."""

    AUTO = "auto"
    REFERENCE = "reference"
    FAST = "fast"

    @classmethod
    def parse(cls, method: "FKMethod | str") -> "FKMethod":
        """``method`` as a member; the error lists the valid names."""
        return parse_choice(cls, method, "method", "kinetree.engine.FKMethod")


def parse_choice(cls: type, value: Any, what: str, where: str) -> Any:
    """``value`` (a member of the string-valued enum ``cls``, or its value) as a member; else a
    ConfigurationError naming ``what`` it is, the valid names, and the enum (``where``)."""
    if isinstance(value, cls):
        return value
    try:
        return cls(value)
    except ValueError:
        valid = ", ".join(repr(m.value) for m in cls)
        raise ConfigurationError(f"{what} must be one of {valid} (or {where}), got {value!r}") from None


_AUTO, _FAST, _REFERENCE = FKMethod.AUTO, FKMethod.FAST, FKMethod.REFERENCE
#: id(robot) -> {link: its engine's fk}. An entry is removed when its robot is freed (a weakref callback,
#: which runs before the id can be reused), so an entry under id(robot) is always this robot's.
_ENGINES: dict[int, dict] = {}


def default_engine(robot: Any, link: str | None) -> Engine:
    """The engine ``Robot.fk`` uses for ``robot`` and ``link`` (generic kernels, every core)."""
    _engine_fk(robot, link)
    return _DEFAULTS[id(robot), link]


_DEFAULTS: dict[tuple[int, Any], Engine] = {}


def _engine_fk(robot: Any, link: str | None) -> Any:
    if link is not None and not isinstance(link, str):
        raise ConfigurationError(f"link must be a link name or None (every link), got {link!r}")
    engines = _ENGINES.get(id(robot))
    if engines is None:
        engines = _ENGINES[id(robot)] = {}
        weakref.finalize(robot, _forget, id(robot))
    fk = engines.get(link)
    if fk is None:
        engine = Engine(robot.arrays, link)
        _DEFAULTS[id(robot), link] = engine
        fk = engines[link] = engine.fk
    return fk


def _forget(key: int) -> None:
    for link in _ENGINES.pop(key, ()):
        _DEFAULTS.pop((key, link), None)


def forward_kinematics(robot: Any, q: Any, link: str | None = None, *, out: np.ndarray | None = None,
                       method: FKMethod | str = _AUTO) -> np.ndarray:
    """Base-frame poses: ``q (*batch, nq) -> (*batch, n_links, 4, 4)`` in ``link_names`` order, or
    ``(*batch, 4, 4)`` for one ``link``; ``out=`` (a writeable, C-contiguous float64 array of the result's
    shape) is filled and returned. ``method`` (:class:`FKMethod` or its name): "auto" runs the compiled
    kernels when numba is installed, else the numpy reference; "reference"; "fast" (compiled, needs numba).
    The rule and the paths: docs/conventions.md, "FK paths and the compiled engine". This function is
    ``Robot.fk``."""
    if (_COMPILED if method is _AUTO and _COMPILED is not None else use_compiled(method)):
        try:  # the common case first: an engine made by an earlier call
            fk = _ENGINES[id(robot)][link]
        except (KeyError, TypeError):  # none yet (or an unhashable link: _engine_fk names the error)
            fk = _engine_fk(robot, link)
        return fk(q, out)
    arrays = robot.arrays
    result = reference_fk(arrays, q, None if link is None else arrays.link_index(link))
    if out is None:
        return result
    check_out(out, result.shape)[...] = result
    return out


_COMPILED: bool | None = None  # "auto" runs compiled code: numba is installed (decided on first use)


def use_compiled(method: FKMethod | str) -> bool:
    """Whether ``method`` runs the compiled kernels (the same rule as ``Robot.fk``); "fast" without numba
    is the error naming the extra."""
    if method is not _AUTO:
        method = FKMethod.parse(method)
    if method is _AUTO:
        return bool(_COMPILED or (_COMPILED is None and _decide()))
    if method is _FAST:
        _require_numba("method='fast'")
        return True
    return False


def _decide() -> bool:
    """numba installed, and importable: a numba that cannot be imported (e.g. one older than the
    installed numpy) leaves ``auto`` on the reference, with a warning saying why."""
    global _COMPILED
    compiled = numba_available()
    if compiled:
        try:
            compiled_kernels()
        except MissingDependencyError as e:
            warnings.warn(f"{e}; robot.fk runs the numpy reference", RuntimeWarning, stacklevel=3)
            compiled = False
    _COMPILED = compiled
    return compiled
