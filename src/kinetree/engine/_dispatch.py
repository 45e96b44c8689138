"""``Robot.fk``'s one rule: ``method="auto"`` runs the native core for every call when it is built (as
``pip install`` builds it), else the numpy reference (after one warning saying why). Nothing else (batch
size, earlier calls, import order) decides which code runs, so the same arguments give the same bits in
any process state.

The engines ``Robot.fk`` uses are kept here, per robot and link, for as long as the robot lives: an
engine is a pure function of the robot's array form, so keeping it changes no result, only the time a
call takes. A loop that wants to hold its own engine calls ``kinetree.compile``.
"""

from __future__ import annotations

import weakref
from typing import TYPE_CHECKING, Any

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._arrays import RobotLike
from kinetree.engine._choices import FKMethod
from kinetree.engine._compiled import Engine
from kinetree.engine._native import native, require_native
from kinetree.engine._reference import reference_fk
from kinetree.engine._validate import check_out

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["default_engine", "forward_kinematics", "use_compiled"]


_AUTO, _FAST, _REFERENCE = FKMethod.AUTO, FKMethod.FAST, FKMethod.REFERENCE
#: id(robot) -> {link: its engine's fk}. An entry is removed when its robot is freed (a weakref callback,
#: which runs before the id can be reused), so an entry under id(robot) is always this robot's.
_ENGINES: dict[int, dict] = {}


def default_engine(robot: RobotLike, link: str | None) -> Engine:
    """The engine ``Robot.fk`` uses for ``robot`` and ``link`` (generic kernels, every core)."""
    _engine_fk(robot, link)
    return _DEFAULTS[id(robot), link]


_DEFAULTS: dict[tuple[int, Any], Engine] = {}


def _engine_fk(robot: RobotLike, link: str | None) -> Any:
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


def forward_kinematics(robot: RobotLike, q: ArrayLike, link: str | None = None, *, out: np.ndarray | None = None,
                       method: FKMethod | str = _AUTO) -> np.ndarray:
    """Base-frame poses of every link, or of one: ``robot.fk(q, link=None)`` (docs/conventions.md, "FK paths").

    Args:
        q: ``(*batch, nq)`` configurations (docs/conventions.md has each joint type's coordinates).
        link: one link's name; None: every link, in ``robot.link_names`` order.
        out: a writeable, C-contiguous float64 array of the result's shape, filled and returned.
        method: :class:`~kinetree.engine.FKMethod` or its name: ``"auto"`` (the native core; the numpy
            reference, after one warning, where it is not built), ``"reference"`` or ``"fast"`` (native).

    Returns:
        ``T_root_link``: ``(*batch, n_links, 4, 4)``, or ``(*batch, 4, 4)`` for one ``link``.

    Raises:
        ConfigurationError: ``q`` of the wrong shape or not finite, a bad ``out`` or ``method``.
        NameNotFoundError: an unknown ``link`` (with a did-you-mean).
    """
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


_COMPILED: bool | None = None  # "auto" runs compiled code: the native core loads (decided on first use)


def use_compiled(method: FKMethod | str) -> bool:
    """Whether ``method`` runs the compiled kernels (the same rule as ``Robot.fk``); "fast" without the
    native core is the error saying why it is missing."""
    if method is not _AUTO:
        method = FKMethod.parse(method)
    if method is _AUTO:
        return bool(_COMPILED or (_COMPILED is None and _decide()))
    if method is _FAST:
        require_native("method='fast'")
        return True
    return False


def _decide() -> bool:
    """The native core loads (else ``auto`` stays on the reference; :func:`native` warned once why)."""
    global _COMPILED
    _COMPILED = native() is not None
    return _COMPILED
