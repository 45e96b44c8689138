"""Forward kinematics as functions of a robot: the poses of every link, one link, or one in another's frame.

Thin over :mod:`kinetree.engine` (the reference pass and the compiled kernels on the robot's array form);
``method`` chooses by the rule of docs/conventions.md ("FK paths").
"""

from __future__ import annotations

from typing import Any

import numpy as np

from kinetree.engine import FKMethod
from kinetree.engine import forward_kinematics as _forward_kinematics
from kinetree.model import Robot

__all__ = ["forward_kinematics", "relative_pose"]


def forward_kinematics(robot: Robot, q: Any, link: str | None = None, out: np.ndarray | None = None,
                       method: FKMethod | str = FKMethod.AUTO) -> np.ndarray:
    """Base-frame poses ``Ts_root_link``: ``q (*batch, nq) -> (*batch, n_links, 4, 4)``, or
    ``(*batch, 4, 4)`` for one ``link``; the same as :meth:`Robot.fk`."""
    return _forward_kinematics(robot, q, link, out=out, method=method)


def relative_pose(robot: Robot, q: Any, frame: str, of: str) -> np.ndarray:
    """``T_frame_of = inv(T_root_frame) @ T_root_of``, shape ``(*batch, 4, 4)``."""
    return robot.relative_pose(q, frame, of)
