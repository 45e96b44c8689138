"""Collecting diagnostics while reading, and reading numeric attributes with a message for each bad value."""

from __future__ import annotations

import math
from typing import Literal, overload

from lxml.etree import _Element as Element

from kinetree._errors import Diagnostic, shorten

__all__ = ["Report"]


def _finite_floats(text: str) -> tuple[float, ...] | None:
    """The numbers of ``text`` (whitespace-separated), or None unless every one is a finite decimal number.

    Python's float() also takes "nan", "inf", "1_0" and non-ASCII digits: ASCII, no "_" and a finite
    result leave exactly the decimal numbers of XML Schema (an overflowing "1e999" is not finite).
    """
    if not text.isascii() or "_" in text:
        return None
    if " " not in text:  # mostly one number: float() alone (it ignores surrounding whitespace, as split())
        try:
            value = float(text)
        except ValueError:
            pass
        else:
            return (value,) if math.isfinite(value) else None
    parts = text.split()
    try:
        if len(parts) == 3:  # mostly a vector
            x, y, z = parts
            values: tuple[float, ...] = (float(x), float(y), float(z))
        else:
            values = tuple(map(float, parts))
    except ValueError:
        return None
    total = sum(values)  # finite only if every value is (inf - inf is nan); else look at each one
    return values if total - total == 0.0 or all(map(math.isfinite, values)) else None


def _what(n: int, sign: str) -> str:
    what = "a finite number" if n == 1 else f"{n} finite numbers"
    return what + (" >= 0" if sign == "nonneg" else "")


class Report:
    """Every finding of one read. ``repair`` findings are errors in strict mode and warnings otherwise."""

    def __init__(self, file: str, strict: bool) -> None:
        self.file = file
        self.strict = strict
        self.items: list[Diagnostic] = []
        self.version = (1, 0)  # the document's <robot version>, once read (what quat_xyzw needs)
        self._parsed: dict[str, tuple[float, ...] | None] = {}  # attribute text -> _finite_floats(text)

    def error(self, line: int | None, message: str, column: int = 0) -> None:
        self.items.append(Diagnostic(self.file, line or 0, "error", message, column))

    def warn(self, line: int | None, message: str) -> None:
        """A finding that does not change the kinematics: a warning in both modes."""
        self.items.append(Diagnostic(self.file, line or 0, "warning", message))

    def repair(self, line: int | None, message: str, repaired: str) -> None:
        """A problem lenient mode can repair; ``repaired`` says how (appended to the warning)."""
        if self.strict:
            self.items.append(Diagnostic(self.file, line or 0, "error", message))
        else:
            self.items.append(Diagnostic(self.file, line or 0, "warning", f"{message}; {repaired}"))

    @property
    def has_errors(self) -> bool:
        return any(d.severity == "error" for d in self.items)

    def sorted(self) -> tuple[Diagnostic, ...]:
        """Errors first, then warnings, each in line order (stable for equal lines)."""
        return tuple(sorted(self.items, key=lambda d: (d.severity != "error", d.line)))

    # -- attributes -------------------------------------------------------------------------------------
    # The valid case is the fast one: each distinct attribute text is parsed once per read (real files
    # repeat "0 0 0", "1 1 1", "0.0" ... hundreds of times; ``_parsed`` maps it to its numbers, or None)
    # and nothing else is computed. An absent attribute with a default costs one test; anything else
    # (a missing required attribute, a bad value) goes to ``_floats_slow``, which writes the diagnostic.

    @overload
    def floats(self, elem: Element, attr: str, n: int, default: tuple[float, ...],
               sign: Literal["any", "nonneg"] = "any") -> tuple[float, ...]: ...
    @overload
    def floats(self, elem: Element, attr: str, n: int, default: None,
               sign: Literal["any", "nonneg"] = "any") -> tuple[float, ...] | None: ...
    def floats(self, elem: Element, attr: str, n: int, default: tuple[float, ...] | None,
               sign: Literal["any", "nonneg"] = "any") -> tuple[float, ...] | None:
        """Attribute ``attr`` of ``elem`` as ``n`` finite floats; ``default`` when absent or bad.

        ``default=None`` makes the attribute required (a missing one is an error, returns None).
        """
        text = elem.get(attr)
        values = self._parsed.get(text)  # (None for text None too)
        if values is None and text is not None and text not in self._parsed:
            values = self._parsed[text] = _finite_floats(text)
        if values is not None and len(values) == n and (sign == "any" or min(values) >= 0.0):
            return values
        if text is None and default is not None:
            return default
        return self._floats_slow(elem, attr, text, n, default, sign)

    @overload
    def number(self, elem: Element, attr: str, default: float, sign: Literal["any", "nonneg"] = "any") -> float: ...
    @overload
    def number(self, elem: Element, attr: str, default: None, sign: Literal["any", "nonneg"] = "any"
               ) -> float | None: ...
    def number(self, elem: Element, attr: str, default: float | None,
               sign: Literal["any", "nonneg"] = "any") -> float | None:
        """Attribute ``attr`` of ``elem`` as one finite float (see ``floats``)."""
        text = elem.get(attr)
        values = self._parsed.get(text)
        if values is None and text is not None and text not in self._parsed:
            values = self._parsed[text] = _finite_floats(text)
        if values is not None and len(values) == 1 and (sign == "any" or values[0] >= 0.0):
            return values[0]
        if text is None and default is not None:
            return default
        values = self._floats_slow(elem, attr, text, 1, None if default is None else (default,), sign)
        return None if values is None else values[0]

    def numbers(self, elem: Element, attrs: tuple[str, ...]) -> list[float] | None:
        """The attributes ``attrs`` of ``elem``, each one finite float, when all are present and valid;
        else None, with nothing reported (the caller then reads them one by one, for the diagnostics)."""
        get, parsed = elem.get, self._parsed
        out = []
        for attr in attrs:
            text = get(attr)
            values = parsed.get(text)
            if values is None:
                if text is None or text in parsed:
                    return None
                values = parsed[text] = _finite_floats(text)
                if values is None:
                    return None
            if len(values) != 1:
                return None
            out.append(values[0])
        return out

    def _floats_slow(self, elem: Element, attr: str, text: str | None, n: int, default: tuple[float, ...] | None,
                     sign: str) -> tuple[float, ...] | None:
        """``floats`` for a missing or bad attribute: the default, with the diagnostic."""
        if text is None:
            if default is None:
                self.error(elem.sourceline, f"<{elem.tag}> is missing the required attribute {attr!r}")
            return default
        if text in self._parsed:
            values = self._parsed[text]
        else:
            values = self._parsed[text] = _finite_floats(text)
        if values is not None and len(values) == n:
            if sign == "any" or min(values) >= 0.0:
                return values
            self.error(elem.sourceline, f'{elem.tag} {attr}="{shorten(text)}": expected {_what(n, sign)} '
                       "(negative value)")
            return default
        count = len(text.split())
        got = f", got {count}" if count != n else ""
        self.error(elem.sourceline, f'{elem.tag} {attr}="{shorten(text)}": expected {_what(n, sign)}{got}')
        return default

    def optional_number(self, elem: Element, attr: str) -> float | None:
        """A numeric attribute whose absence means "not given" (None)."""
        if elem.get(attr) is None:
            return None
        return self.number(elem, attr, 0.0)

    def name(self, elem: Element, attr: str, what: str) -> str | None:
        """A required, non-empty name attribute; reports ``what`` when missing."""
        value = elem.get(attr)
        if value is None or not value.strip():
            self.error(elem.sourceline, f"{what} has no {attr!r} attribute" if value is None
                       else f"{what} has an empty {attr!r} attribute")
            return None
        return value
