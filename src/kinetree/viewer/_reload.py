"""Live reload: notice that a robot's files changed on disk, load it again, and never fail doing so.

A :class:`Reloader` polls the modification times of the model file (and, for xacro, the files it
includes); a load that fails keeps the last good robot and turns the error into diagnostics text, one
``file:line: error: message`` per line, as ``kinetree check`` prints them.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Literal, Mapping, Sequence

from kinetree._errors import KinetreeError, URDFError

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["ModelSource", "ReloadEvent", "Reloader", "diagnostics_text", "watched_files"]


@dataclass(frozen=True)
class ModelSource:
    """How to (re)load a robot: ``path`` (a URDF, xacro or DH-table file) with the options of
    :func:`kinetree.load`."""

    path: Path
    strict: bool = True
    args: Mapping[str, object] = field(default_factory=dict)
    package_roots: tuple[str, ...] = ()

    def load(self) -> Robot:
        """The robot the file describes now; raises what :func:`kinetree.load` raises."""
        from kinetree._load import load

        return load(self.path, strict=self.strict, args=dict(self.args) or None, package_roots=self.package_roots)


def diagnostics_text(error: BaseException) -> str:
    """An error met while loading as text for the page: every diagnostic of a ``URDFError`` on its own
    line (``file:line: error: …``), otherwise the error's message."""
    if isinstance(error, URDFError):
        return "\n".join(str(d) for d in error.diagnostics) or str(error)
    if isinstance(error, KinetreeError):
        return str(error)
    if isinstance(error, OSError):
        return f"{error.filename or ''}: {error.strerror or error}".lstrip(": ")
    return f"internal error: {type(error).__name__}: {error}"


_INCLUDE = re.compile(r"<xacro:include\b[^>]*?\bfilename\s*=\s*([\"'])(.*?)\1", re.DOTALL)
_FIND = re.compile(r"\$\(find\s+([^)\s]+)\)")


def watched_files(path: str | os.PathLike[str], package_roots: Sequence[str | os.PathLike[str]] = (),
                  max_files: int = 200) -> tuple[Path, ...]:
    """``path`` and, for a ``.xacro`` file, every file it includes (recursively) whose name can be
    resolved without expanding it: relative names, absolute names and ``$(find pkg)/…``."""
    from kinetree.io.urdf._resolve import find_package

    first = Path(path).resolve()
    seen: list[Path] = [first]
    todo = [first] if first.suffix == ".xacro" else []
    while todo and len(seen) < max_files:
        current = todo.pop()
        try:
            text = current.read_text(encoding="utf-8", errors="replace")
        except OSError:
            continue
        for _, name in _INCLUDE.findall(text):
            name = _FIND.sub(lambda m: str(find_package(m.group(1), package_roots) or "\0"), name)
            if "\0" in name or "$(" in name or "${" in name:
                continue  # an argument or property: known only after expansion
            candidate = Path(name) if Path(name).is_absolute() else current.parent / name
            candidate = candidate.resolve()
            if candidate not in seen and candidate.is_file():
                seen.append(candidate)
                todo.append(candidate)
    return tuple(seen)


def _stamp(path: Path) -> tuple[int, int] | None:
    try:
        st = path.stat()
    except OSError:
        return None
    return st.st_mtime_ns, st.st_size


@dataclass(frozen=True)
class ReloadEvent:
    """What a poll found: ``"unchanged"``, ``"loaded"`` (``robot`` is new) or ``"failed"``
    (``diagnostics`` says why; the last good robot stays). ``warnings`` are a good load's diagnostics."""

    status: Literal["unchanged", "loaded", "failed"]
    robot: Robot | None = None
    diagnostics: str = ""
    warnings: tuple[str, ...] = ()


class Reloader:
    """Loads ``source`` and loads it again whenever one of its files changes (see :meth:`poll`).

    ``robot`` is the last robot that loaded (None before the first success); ``diagnostics`` the
    text of the last failure, empty after a success.
    """

    def __init__(self, source: ModelSource) -> None:
        self.source = source
        self.robot: Robot | None = None
        self.diagnostics = ""
        self.files: tuple[Path, ...] = ()
        self._stamps: dict[Path, tuple[int, int] | None] = {}

    def _snapshot(self) -> None:
        try:
            self.files = watched_files(self.source.path, self.source.package_roots)
        except OSError:
            self.files = (Path(self.source.path).resolve(),)
        self._stamps = {f: _stamp(f) for f in self.files}

    def changed(self) -> bool:
        """True when a watched file was modified, created or removed since the last load."""
        return any(_stamp(f) != s for f, s in self._stamps.items())

    def load(self) -> ReloadEvent:
        """Load now, whatever changed; never raises for a bad description."""
        self._snapshot()
        try:
            robot = self.source.load()
        except Exception as e:  # noqa: BLE001 - the viewer must survive any broken edit
            self.diagnostics = diagnostics_text(e)
            return ReloadEvent("failed", self.robot, self.diagnostics)
        self.robot, self.diagnostics = robot, ""
        warnings = tuple(str(d) for d in getattr(robot.source, "diagnostics", ()))
        return ReloadEvent("loaded", robot, "", warnings)

    def poll(self) -> ReloadEvent:
        """Load again if a watched file changed; ``"unchanged"`` otherwise."""
        if not self.changed():
            return ReloadEvent("unchanged", self.robot, self.diagnostics)
        return self.load()
