"""Lazy re-exports for package ``__init__`` modules (a name's module is imported on first use), and the
deprecated names a module still answers, each with a ``DeprecationWarning`` naming its replacement."""

from __future__ import annotations

import sys
import warnings
from importlib import import_module
from typing import Any, Callable, Mapping

__all__ = ["deprecated", "lazy_exports"]


def deprecated(old: str, new: str, stacklevel: int = 3) -> None:
    """Warn that ``old`` (a name as the user wrote it) is deprecated: ``new`` is the one way now."""
    warnings.warn(f"{old} is deprecated and will be removed: use {new}", DeprecationWarning, stacklevel=stacklevel)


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
