"""Forward kinematics as functions of a robot: the poses of every link, one link, or one in another's frame.

``forward_kinematics`` is :func:`kinetree.engine.forward_kinematics` (= ``Robot.fk``): the reference pass
and the compiled kernels on the robot's array form, chosen by the rule of docs/conventions.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from kinetree.engine import forward_kinematics
from kinetree.model import Robot

__all__ = ["forward_kinematics", "relative_pose"]


def relative_pose(robot: Robot, q: Any, frame: str, of: str) -> np.ndarray:
    """``T_frame_of = inv(T_root_frame) @ T_root_of``, shape ``(*batch, 4, 4)``."""
    return robot.relative_pose(q, frame, of)
