"""Lazy re-exports for package ``__init__`` modules (a name's module is imported on first use), and the
deprecated names a module still answers, each with a ``DeprecationWarning`` naming its replacement."""

from __future__ import annotations

import sys
import warnings
from importlib import import_module
from types import FrameType
from typing import Any, Callable, Mapping

__all__ = ["deprecated", "lazy_exports"]


#: modules a deprecation warning is never blamed on: kinetree's own (a dataclass' generated ``__init__`` runs in
#: its class's module), and the machinery between kinetree and the user's line
_NOT_THE_CALLER = ("kinetree", "dataclasses", "importlib")


def deprecated(old: str, new: str) -> None:
    """Warn that ``old`` (a name as the user wrote it) is deprecated: ``new`` is the one way now. The warning
    is blamed on the first line outside kinetree (so Python's default filters show it in a user's script)."""
    frame: FrameType | None = sys._getframe(1)
    level = 2
    while frame is not None and str(frame.f_globals.get("__name__", "")).split(".")[0] in _NOT_THE_CALLER:
        # (warnings.warn itself does not count the import system's frames)
        level += "importlib" not in frame.f_code.co_filename
        frame = frame.f_back
    warnings.warn(f"{old} is deprecated and will be removed: use {new}", DeprecationWarning, stacklevel=level)


def lazy_exports(package: str, where: Mapping[str, str], moved: Mapping[str, tuple[str, str]] | None = None,
                 ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package`` exporting each ``name`` from module ``where[name]``; each
    deprecated ``name`` of ``moved`` (``name: (module, its one home as users write it)``) is still answered,
    with a ``DeprecationWarning`` naming that home, and never cached (every use warns)."""
    moved = moved or {}

    def __getattr__(name: str) -> Any:
        if name in moved:
            module, home = moved[name]
            deprecated(f"{package}.{name}", home)
            return getattr(import_module(module), home.rsplit(".", 1)[-1])
        if name in where:
            value = getattr(import_module(where[name]), name)
            setattr(sys.modules[package], name, value)  # cached: the next access is a plain attribute
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(where))

    return __getattr__, __dir__
