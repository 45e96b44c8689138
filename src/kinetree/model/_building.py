"""Whether kinetree itself is making a ``Robot`` value: a user's direct ``Robot(...)`` is deprecated (the
named constructors are the one way), kinetree's own constructions are not."""

from __future__ import annotations

import contextlib
import contextvars
from typing import Iterator

__all__ = ["CONSTRUCTORS", "building"]

#: set while kinetree itself makes a Robot value (its constructors, dataclasses.replace): no warning then
_BUILDING = contextvars.ContextVar("kinetree_building_robot", default=False)

#: the one documented way to make a robot from each kind of source (what a deprecated way warns with)
CONSTRUCTORS = ("kinetree.load(path or bundled name), Robot.from_urdf(text), Robot.from_expression, "
                "Robot.from_dh(rows), Robot.from_planar, or kinetree.io.RobotBuilder in a script")


@contextlib.contextmanager
def building() -> Iterator[None]:
    """Within it, kinetree makes ``Robot`` values itself (``Robot(...)`` and ``dataclasses.replace``) without
    the deprecation warning a user's direct ``Robot(...)`` gets."""
    token = _BUILDING.set(True)
    try:
        yield
    finally:
        _BUILDING.reset(token)
