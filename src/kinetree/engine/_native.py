"""The runtime tier: the native core (``kinetree._native``, compiled by ``pip install``), loaded once.

Where it cannot be loaded (a source tree that was never built, a broken install), ``native()`` warns once,
saying why, and returns None: ``Robot.fk`` and ``Robot.jacobian`` then run the numpy reference (the same
results, slower) while ``kinetree.compile`` and ``kinetree.ik`` raise :class:`NativeCoreMissing`.
"""

from __future__ import annotations

import warnings
from types import ModuleType

import kinetree.engine._constants as c
from kinetree._errors import KinetreeError
from kinetree.engine._step import STEP

__all__ = ["NativeCoreMissing", "native", "require_native"]

_LOADED: list[ModuleType | None] = []
_WHY: list[str] = []
_WARNED: list[bool] = []
_HOW = ("reinstall kinetree from its source with `pip install .` (needs a C++17 compiler: Debian/Ubuntu "
        "`apt install g++`) or from a published wheel")


class NativeCoreMissing(KinetreeError, ImportError):
    """kinetree's compiled core is not available; the message says why and how to get it."""

    def __init__(self, feature: str, why: str) -> None:
        self.feature, self.why = feature, why
        super().__init__(f"{feature} needs kinetree's native core, which is not available ({why}): {_HOW}")

    def __reduce__(self):  # noqa: ANN204 - rebuilt from its arguments (a Dask worker sends it back pickled)
        return type(self), (self.feature, self.why)


def _check(mod: ModuleType) -> None:
    """The extension's constants are this package's (a stale build from another version is refused)."""
    expected = {"STEP_SIZE": STEP.itemsize, "FK_CHUNK": c.FK_CHUNK, "JACOBIAN_CHUNK": c.JACOBIAN_CHUNK,
                "IK_CHUNK": c.IK_CHUNK, "BIG_ANGLE": c.BIG_ANGLE, "QUAT_MIN": c.QUAT_MIN, "QUAT_MAX": c.QUAT_MAX}
    for enum_type in (c.ErrorBit, c.FrameCode, c.Motion):
        expected.update({str(m.name): int(m) for m in enum_type})
    expected.update({m.name if m is not c.StateSlot.SIZE else "STATE_SIZE": int(m) for m in c.StateSlot})
    wrong = [f"{k} = {getattr(mod, k, None)!r}, expected {v!r}" for k, v in expected.items()
             if getattr(mod, k, None) != v]
    if wrong:
        raise ImportError(f"kinetree._native was built from other sources ({'; '.join(wrong)})")


def _load() -> ModuleType | None:
    if not _LOADED:
        try:
            from kinetree import _native as mod

            _check(mod)
        except ImportError as e:
            _WHY.append(str(e) or type(e).__name__)
            mod = None
        _LOADED.append(mod)
    return _LOADED[0]


def native() -> ModuleType | None:
    """The native core's module, or None (after one RuntimeWarning per process saying why) when it cannot
    be loaded."""
    mod = _load()
    if mod is None and not _WARNED:
        _WARNED.append(True)
        warnings.warn(f"kinetree's native core is not available ({_WHY[0]}); robot.fk and robot.jacobian run "
                      f"the numpy reference (same results, slower), kinetree.compile and kinetree.ik need it: "
                      f"{_HOW}", RuntimeWarning, stacklevel=3)
    return mod


def require_native(feature: str) -> ModuleType:
    """The native core's module, or :class:`NativeCoreMissing` naming ``feature``, why, and how to get it
    (the error says it all: no warning besides)."""
    mod = _load()
    if mod is None:
        raise NativeCoreMissing(feature, _WHY[0])
    return mod
