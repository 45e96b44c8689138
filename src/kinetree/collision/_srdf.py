"""Reading an SRDF's collision rules: which link pairs a checker leaves out.

Of the SRDF (MoveIt's Semantic Robot Description Format) only the collision elements matter here:

- ``<disable_collisions link1= link2= reason=/>``: the pair is never checked;
- ``<disable_default_collisions link=/>``: no pair with that link is checked, except those an
  ``<enable_collisions link1= link2=/>`` names again.

Groups, group states, end effectors, virtual and passive joints, sphere approximations and other tools'
extensions (Pinocchio's ``<rotor_params>``, ``<specificities>``) are skipped; a misspelt collision rule
is an error. Every link named must be one of the robot's (a :class:`SRDFError` at ``file:line`` with a
did-you-mean); a missing attribute is an error too, and nothing is silently dropped. The XML is parsed
safely: no entity expansion, no DTD, no network.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Iterable, Sequence

from kinetree._errors import Diagnostic, KinetreeError, did_you_mean

__all__ = ["DisabledPair", "SRDFError", "Srdf", "parse_srdf_string", "read_srdf"]

_RULES = ("disable_collisions", "disable_default_collisions", "enable_collisions")
#: element names close to a rule's: an error (did-you-mean), never skipped as another tool's extension
_COLLISION_LIKE = frozenset({"disable_collision", "disabled_collisions", "disable_collisons", "disable_colisions",
                             "enable_collision", "disable_default_collision", "enabled_collisions"})


class SRDFError(KinetreeError, ValueError):
    """An SRDF that cannot be used with the robot: ``file:line: error: …`` of the first problem (all of them
    in ``diagnostics``)."""

    def __init__(self, diagnostics: Sequence[Diagnostic]) -> None:
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        text = str(self.diagnostics[0]) if self.diagnostics else "invalid SRDF"
        if len(self.diagnostics) > 1:
            text += f" (and {len(self.diagnostics) - 1} more)"
        super().__init__(text)

    def __reduce__(self):  # noqa: ANN204 - rebuilt from its diagnostics (pickled back from a worker)
        return type(self), (self.diagnostics,)


@dataclass(frozen=True)
class DisabledPair:
    """A pair of links never checked against each other, as the SRDF line ``line`` says (``reason``:
    MoveIt's ``Adjacent``, ``Never``, ``Always``, ``Default``, … or None)."""

    link1: str
    link2: str
    reason: str | None
    line: int

    @property
    def key(self) -> frozenset[str]:
        return frozenset((self.link1, self.link2))


@dataclass(frozen=True)
class Srdf:
    """The collision rules of one SRDF file: ``disabled`` pairs (each as written), ``default_off`` links
    (no pair checked unless ``enabled`` names it)."""

    file: str
    robot_name: str | None
    disabled: tuple[DisabledPair, ...] = ()
    default_off: tuple[str, ...] = ()
    enabled: tuple[tuple[str, str], ...] = ()

    def allows(self, link1: str, link2: str) -> bool:
        """Whether the SRDF leaves the pair to be checked."""
        key = frozenset((link1, link2))
        if key in self._enabled_keys:
            return True
        if link1 in self.default_off or link2 in self.default_off:
            return False
        return key not in self._disabled_keys

    @cached_property
    def _disabled_keys(self) -> frozenset[frozenset[str]]:
        return frozenset(p.key for p in self.disabled)

    @cached_property
    def _enabled_keys(self) -> frozenset[frozenset[str]]:
        return frozenset(frozenset(p) for p in self.enabled)


def read_srdf(path: str | os.PathLike[str], link_names: Iterable[str]) -> Srdf:
    """The collision rules of the SRDF file ``path`` for a robot with links ``link_names``; raises
    :class:`SRDFError` (``file:line``) for a file that is not such an SRDF or names an unknown link."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise SRDFError([Diagnostic(str(path), 0, "error", f"cannot read the SRDF: {e.strerror or e}")]) from None
    return parse_srdf_string(data, link_names, file=str(path))


def parse_srdf_string(data: str | bytes, link_names: Iterable[str], *, file: str = "<string>") -> Srdf:
    """As :func:`read_srdf`, from the text of an SRDF."""
    from lxml import etree

    if isinstance(data, str):
        data = data.encode()
    links = tuple(link_names)
    known = frozenset(links)
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
                             huge_tree=False)
    errors: list[Diagnostic] = []
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as e:
        raise SRDFError([Diagnostic(file, e.lineno or 0, "error", f"XML syntax error: {e.msg}")]) from None
    if root is None or root.tag != "robot":
        tag = None if root is None else root.tag
        raise SRDFError([Diagnostic(file, getattr(root, "sourceline", 0) or 0, "error",
                                    f"an SRDF's root element is <robot>, got <{tag}>")])
    dtd = root.getroottree().docinfo.internalDTD
    if dtd is not None and any(True for _ in dtd.iterentities()):
        raise SRDFError([Diagnostic(file, 1, "error", "entity declarations are not allowed (<!DOCTYPE> with <!ENTITY>)")])

    def link(elem, attribute: str) -> str | None:  # noqa: ANN001 - an lxml element
        name = elem.get(attribute)
        line = elem.sourceline or 0
        if name is None:
            errors.append(Diagnostic(file, line, "error", f"<{elem.tag}> has no {attribute}= attribute"))
            return None
        if name not in known:
            errors.append(Diagnostic(file, line, "error", f"<{elem.tag}> {attribute}={name!r}: the robot has no "
                                     f"such link" + did_you_mean(name, links)))
            return None
        return name

    disabled: list[DisabledPair] = []
    default_off: list[str] = []
    enabled: list[tuple[str, str]] = []
    for elem in root:
        if not isinstance(elem.tag, str):  # comments, processing instructions
            continue
        if elem.tag == "disable_collisions":
            a, b = link(elem, "link1"), link(elem, "link2")
            if a is not None and b is not None:
                disabled.append(DisabledPair(a, b, elem.get("reason"), elem.sourceline or 0))
        elif elem.tag == "disable_default_collisions":
            a = link(elem, "link")
            if a is not None:
                default_off.append(a)
        elif elem.tag == "enable_collisions":
            a, b = link(elem, "link1"), link(elem, "link2")
            if a is not None and b is not None:
                enabled.append((a, b))
        elif elem.tag in _COLLISION_LIKE:  # a misspelt collision rule would silently change the pairs
            errors.append(Diagnostic(file, elem.sourceline or 0, "error", f"unknown SRDF element <{elem.tag}>"
                                     + did_you_mean(elem.tag, _RULES)))
    if errors:
        raise SRDFError(errors)
    return Srdf(file, root.get("name"), tuple(disabled), tuple(default_off), tuple(enabled))
