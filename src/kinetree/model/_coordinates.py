"""Where each joint reads its value in a configuration ``q``."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["JointCoordinates"]


@dataclass(frozen=True)
class JointCoordinates:
    """Where joint ``name`` reads its value: ``multiplier * q[start:start + nq] + offset``.

    An actuated joint has multiplier 1 and offset 0; a mimic joint reads its resolved leader's
    coordinate (a chain of mimics composes); a fixed joint has nq = 0. ``leader`` is the joint whose
    coordinates these are (``name`` itself unless mimic).
    """

    name: str
    start: int
    nq: int
    multiplier: float = 1.0
    offset: float = 0.0
    leader: str = ""
