"""The exception hierarchy: one root, each subclass builds its own message.

Every message names the offending value, where it came from (``file:line`` when known) and the valid
choices, so that a user never has to read a traceback to find out what to change. An optional package
that is missing is always reported the same way: :class:`MissingDependencyError` (``require`` imports and
raises it), naming the extra to install.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from importlib import import_module
from types import ModuleType
from typing import Iterable, Literal, Sequence

__all__ = [
    "ConfigurationError",
    "Diagnostic",
    "KinetreeError",
    "MissingDependencyError",
    "ModelError",
    "NameNotFoundError",
    "URDFError",
    "close_names",
    "did_you_mean",
    "require",
    "shorten",
]

#: the most characters of an input value a message echoes (a 2-million-number attribute is not echoed whole)
ECHO_LIMIT = 120
#: the longest message a diagnostic keeps
MESSAGE_LIMIT = 2000


def shorten(text: str, limit: int = ECHO_LIMIT) -> str:
    """``text`` as a message echoes it: whole when short, else its start and end around how much was left out."""
    if len(text) <= limit:
        return text
    keep = max((limit - 24) // 2, 8)  # the marker takes at most 24 characters
    return f"{text[:keep]}…[{len(text) - 2 * keep} characters]…{text[-keep:]}"


class KinetreeError(Exception):
    """Root of every error kinetree raises on purpose."""


def close_names(name: str, valid: Iterable[str], n: int = 3) -> tuple[str, ...]:
    """The names of ``valid`` that ``name`` is probably a misspelling of, best first (at most ``n``).

    Names differing only in case; else those of ``difflib`` similarity ≥ 0.6 (as ``get_close_matches``)
    within 0.1 of the best one (``'lnk2'``: ``'link2'``, not ``'link3'``), equally close ones in the order given.
    """
    names = [v for v in dict.fromkeys(valid) if isinstance(v, str) and v != name]
    if not isinstance(name, str) or not names:
        return ()
    same_case = [v for v in names if v.casefold() == name.casefold()]
    if same_case:
        return tuple(same_case[:n])
    matcher = difflib.SequenceMatcher(b=name)
    scored = []
    for index, candidate in enumerate(names):
        matcher.set_seq1(candidate)
        if matcher.real_quick_ratio() >= 0.6 and matcher.quick_ratio() >= 0.6 and matcher.ratio() >= 0.6:
            scored.append((-matcher.ratio(), index, candidate))
    scored.sort()  # the closest first; equally close ones in the order given (file order)
    return tuple(c for r, _, c in scored[:n] if -r >= -scored[0][0] - 0.1)


def did_you_mean(name: str, valid: Iterable[str]) -> str:
    """``"; did you mean 'base'?"`` (or ``"…'a' or 'b'?"``) for a misspelled ``name``; ``""`` when no name
    of ``valid`` is close. Appended at the end of a message, as Python's own ``NameError`` does."""
    close = close_names(name, valid)
    if not close:
        return ""
    quoted = [repr(c) for c in close]
    return "; did you mean " + (quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " or " + quoted[-1]) + "?"


@dataclass(frozen=True)
class Diagnostic:
    """One finding about an input file: ``file:line: severity: message``.

    ``line`` is 1-based; 0 means the finding is about the whole file. ``column`` is 1-based where the
    finding has one (XML syntax errors), else 0 (the XML parser gives elements a line only).
    """

    file: str
    line: int
    severity: Literal["error", "warning"]
    message: str
    column: int = 0

    def __post_init__(self) -> None:  # a message never grows with the input (ECHO_LIMIT bounds each value)
        if len(self.message) > MESSAGE_LIMIT:
            object.__setattr__(self, "message", shorten(self.message, MESSAGE_LIMIT))

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        return f"{where}: {self.severity}: {self.message}"


class URDFError(KinetreeError, ValueError):
    """A robot description that cannot be read; carries every diagnostic found, errors first."""

    def __init__(self, diagnostics: Sequence[Diagnostic]) -> None:
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        errors = [d for d in self.diagnostics if d.severity == "error"]
        shown = errors or list(self.diagnostics)
        text = str(shown[0]) if shown else "invalid robot description"
        if len(shown) > 1:
            text += f" (and {len(shown) - 1} more)"
        super().__init__(text)


class ModelError(KinetreeError, ValueError):
    """A kinematic model that is not a valid tree (no file position known)."""


class ConfigurationError(KinetreeError, ValueError):
    """A joint configuration ``q`` of the wrong shape or with invalid values."""


class NameNotFoundError(KinetreeError, LookupError):
    """A link or joint name that does not exist; the message lists those that do and ends with the close
    ones (``suggestions``, see :func:`close_names`): ``link 'hnd' not found; links are: …; did you mean 'hand'?``."""

    def __init__(self, kind: str, name: str, valid: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.valid: tuple[str, ...] = tuple(valid)
        self.suggestions: tuple[str, ...] = close_names(name, self.valid)
        listed = ", ".join(repr(v) for v in self.valid[:40])
        if len(self.valid) > 40:
            listed += f", … ({len(self.valid) - 40} more)"
        super().__init__(f"{kind} {name!r} not found; {kind}s are: {listed or '(none)'}"
                         + did_you_mean(name, self.valid))

    def __str__(self) -> str:  # LookupError would repr() the message
        return str(self.args[0])

    def __reduce__(self):  # noqa: ANN204 - rebuilt from its arguments (a Dask worker sends it back pickled)
        return type(self), (self.kind, self.name, self.valid)


class MissingDependencyError(KinetreeError, ImportError):
    """An optional package that ``feature`` needs is not installed; the message says how to install it.

    ``MissingDependencyError("kinetree render", "matplotlib", extra="plot")`` reads
    ``kinetree render needs matplotlib: pip install "kinetree[plot]"`` (double quotes: it pastes into any
    shell). ``extra=None`` names the package itself (``pip install tomli``: a core dependency on Python 3.10).
    ``package`` is the text the message names, ``packages`` the package names one by one.
    """

    def __init__(self, feature: str, package: str | Sequence[str], extra: str | None) -> None:
        self.feature = feature
        self.packages: tuple[str, ...] = (package,) if isinstance(package, str) else tuple(package)
        self.package = " and ".join(self.packages)
        self.extra = extra
        command = f'pip install "kinetree[{extra}]"' if extra else "pip install " + " ".join(self.packages)
        super().__init__(f"{feature} needs {self.package}: {command}", name=self.packages[0])

    def __reduce__(self):  # noqa: ANN204 - rebuilt from its arguments (a Dask worker sends it back pickled)
        return type(self), (self.feature, self.packages, self.extra)


def require(feature: str, module: str, *, extra: str | None) -> ModuleType:
    """Import ``module`` (e.g. ``"scipy.stats.qmc"``) or raise :class:`MissingDependencyError` naming its
    package (the module's top-level name) and ``extra``."""
    try:
        return import_module(module)
    except ImportError:
        raise MissingDependencyError(feature, module.split(".")[0], extra=extra) from None
