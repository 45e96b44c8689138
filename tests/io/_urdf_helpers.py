"""Small URDF documents written line by line, so that each test states the line it expects."""

from __future__ import annotations

import dataclasses

from kinetree import Diagnostic
from kinetree.io.urdf import check_urdf_string

ROBOT = '<robot name="r">'
ROBOT11 = '<robot name="r" version="1.1">'  # <origin quat_xyzw> exists from 1.1
END = "</robot>"


def doc(*lines: str) -> str:
    """``lines`` joined by newlines: ``lines[k]`` is on line ``k + 1``."""
    return "\n".join(lines)


def errors(text: str, *, strict: bool = True) -> list[Diagnostic]:
    return [d for d in check_urdf_string(text, strict=strict) if d.severity == "error"]


def one_error(text: str) -> Diagnostic:
    """The only error of ``text`` (the test fails if there are none or several)."""
    found = errors(text)
    assert len(found) == 1, "\n".join(map(str, found)) or "no error"
    return found[0]


def revolute(name: str, parent: str, child: str, extra: str = "") -> str:
    """A one-line valid revolute joint."""
    return (f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
            f'<limit effort="1" velocity="1" lower="-1" upper="1"/>{extra}</joint>')


def fixed(name: str, parent: str, child: str, extra: str = "") -> str:
    return f'<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/>{extra}</joint>'


def bits(value):
    """``value`` as nested tuples of its compared fields, floats by their bits (``-0.0 != 0.0``)."""
    if dataclasses.is_dataclass(value):
        return (type(value).__name__,) + tuple(
            bits(getattr(value, f.name)) for f in dataclasses.fields(value) if f.compare)
    if isinstance(value, (tuple, list)):
        return tuple(bits(v) for v in value)
    if isinstance(value, float):
        return float.hex(value)
    return value
