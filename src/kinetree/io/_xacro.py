"""Expanding ``.xacro`` files with the ``xacro`` package (the ``xacro`` extra), without ROS.

``$(find pkg)`` resolves only against the package roots the caller gives (then ``$ROS_PACKAGE_PATH``);
every xacro failure becomes a :class:`XacroError` naming the file.
"""

from __future__ import annotations

import contextlib
import io
import os
from pathlib import Path
from typing import Iterator, Mapping, Sequence

from kinetree._errors import Diagnostic, KinetreeError, MissingDependencyError
from kinetree.io.urdf._resolve import find_package

__all__ = ["XacroError", "expand_xacro"]


class XacroError(KinetreeError, ValueError):
    """A xacro file that does not expand: bad macro, missing argument, unknown package, XML error."""

    def __init__(self, file: str, message: str) -> None:
        self.file = file
        super().__init__(f"{file}: xacro: {message}")


@contextlib.contextmanager
def _package_roots(roots: Sequence[str | os.PathLike[str]]) -> Iterator[None]:
    """Make xacro's ``$(find pkg)`` look only in ``roots`` (it would ask a ROS installation)."""
    from xacro import substitution_args

    def find(pkg: str) -> str:
        found = find_package(pkg, roots)
        if found is None:
            listed = ", ".join(str(r) for r in roots) or "none given"
            raise KinetreeError(f"$(find {pkg}): package {pkg!r} is in none of the package roots ({listed}); "
                                "give the folder containing it (--package-root DIR, or package_roots=[...] "
                                "from Python) or set ROS_PACKAGE_PATH")
        return str(found)

    saved = substitution_args._eval_find
    substitution_args._eval_find = find
    try:
        yield
    finally:
        substitution_args._eval_find = saved


def expand_xacro(path: str | os.PathLike[str], *, args: Mapping[str, object] | None = None,
                 package_roots: Sequence[str | os.PathLike[str]] = ()) -> tuple[str, tuple[Diagnostic, ...]]:
    """The URDF text that ``path`` expands to with xacro ``args``, and xacro's warnings as diagnostics."""
    try:
        import xacro
    except ImportError:
        raise MissingDependencyError(f"{os.fspath(path)}: reading .xacro files", "xacro", extra="xacro") from None
    file = os.fspath(path)
    mappings = {str(k): str(v) for k, v in (args or {}).items()}
    captured = io.StringIO()
    try:
        with _package_roots(package_roots), contextlib.redirect_stderr(captured), \
                contextlib.redirect_stdout(captured):
            doc = xacro.process_file(str(Path(file)), mappings=mappings)
    except Exception as e:  # noqa: BLE001 - xacro raises XacroException, expat errors, NameError, … from macros
        raise XacroError(file, _message(e)) from None
    warnings = tuple(Diagnostic(file, 0, "warning", f"xacro: {line.strip()}")
                     for line in captured.getvalue().splitlines() if line.strip())
    return doc.toprettyxml(indent="  "), warnings


def _message(error: BaseException) -> str:
    """The innermost cause xacro wrapped, with the macros it was raised in."""
    macros = [m.body.getAttribute("name") for m in getattr(error, "macros", []) if hasattr(m, "body")]
    while getattr(error, "exc", None) is not None:
        error = error.exc  # type: ignore[attr-defined]
    if type(error).__name__ == "ArgException":
        text = f"undefined substitution argument {error}; pass it with args={{{str(error)!r}: …}}"
    else:
        text = str(error) or type(error).__name__
    return text + (f" (in macro {', '.join(macros)})" if macros else "")
