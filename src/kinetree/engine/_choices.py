"""The engine's choices as enums: which FK code runs (:class:`FKMethod`) and the frame of a Jacobian
(:class:`JacobianFrame`), each parsed from its member or its value with an error naming the valid ones."""

from __future__ import annotations

import enum
from typing import Any

from kinetree._errors import ConfigurationError
from kinetree.engine._constants import FrameCode

__all__ = ["FRAME_CODES", "FKMethod", "JacobianFrame", "parse_choice"]


def parse_choice(cls: type, value: Any, what: str, where: str) -> Any:
    """``value`` (a member of the string-valued enum ``cls``, or its value) as a member; else a
    ConfigurationError naming ``what`` it is, the valid names, and the enum (``where``)."""
    if isinstance(value, cls):
        return value
    try:
        return cls(value)
    except ValueError:
        valid = ", ".join(repr(m.value) for m in cls)  # type: ignore[attr-defined]  # cls is an Enum
        raise ConfigurationError(f"{what} must be one of {valid} (or {where}), got {value!r}") from None


class FKMethod(enum.Enum):
    """Which FK code runs: ``AUTO`` (the native core when it is built, else the reference),
    ``REFERENCE`` (the exact numpy pass) or ``FAST`` (the native core; an error without it)."""

    AUTO = "auto"
    REFERENCE = "reference"
    FAST = "fast"

    @classmethod
    def parse(cls, method: FKMethod | str) -> FKMethod:
        """``method`` as a member; the error lists the valid names."""
        return parse_choice(cls, method, "method", "kinetree.engine.FKMethod")


class JacobianFrame(enum.Enum):
    """The frame of a Jacobian's twists (docs/conventions.md, "Jacobians")."""

    WORLD = "world"
    LOCAL = "local"
    LOCAL_WORLD_ALIGNED = "local_world_aligned"

    @classmethod
    def parse(cls, frame: JacobianFrame | str) -> JacobianFrame:
        """``frame`` as a member; the error lists the valid names."""
        return parse_choice(cls, frame, "frame", "kinetree.engine.JacobianFrame")


#: the native core's code of each Jacobian frame, by its value
FRAME_CODES = {"world": FrameCode.WORLD, "local_world_aligned": FrameCode.LOCAL_WORLD_ALIGNED, "local": FrameCode.LOCAL}
