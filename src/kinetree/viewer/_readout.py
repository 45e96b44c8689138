"""The pose readout of the selected link: position, RPY and quaternions, as text.

Conventions (docs/conventions.md): ``T_root_link`` is the pose of the link in the base (root link)
frame; RPY is URDF's ``R = Rz(yaw) Ry(pitch) Rx(roll)``; quaternions are given in both orders, named.
"""

from __future__ import annotations

import math
from typing import Iterable

import numpy as np

from kinetree.spatial import matrix_to_quat_wxyz, matrix_to_quat_xyzw, matrix_to_rpy

__all__ = ["format_pose", "pose_markdown"]


def _vec(values: Iterable[float], digits: int) -> str:
    return "(" + ", ".join(f"{0.0 if abs(v) < 0.5 * 10 ** -digits else v:.{digits}f}" for v in values) + ")"


def format_pose(T_root_link: np.ndarray, digits: int = 4) -> dict[str, str]:
    """``{"xyz": "(x, y, z) m", "rpy": "(r, p, y) rad", "rpy_deg": "(…) °", "quat_xyzw": "(…)",
    "quat_wxyz": "(…)"}`` for a ``(4, 4)`` pose, rounded to ``digits`` decimals (−0 shown as 0)."""
    T = np.asarray(T_root_link, dtype=float)
    R = T[:3, :3]
    rpy = matrix_to_rpy(R)
    return {
        "xyz": _vec(T[:3, 3], digits) + " m",
        "rpy": _vec(rpy, digits) + " rad",
        "rpy_deg": _vec([math.degrees(a) for a in rpy], max(1, digits - 2)) + " °",
        "quat_xyzw": _vec(matrix_to_quat_xyzw(R), digits),
        "quat_wxyz": _vec(matrix_to_quat_wxyz(R), digits),
    }


def pose_markdown(link: str, root: str, T_root_link: np.ndarray, digits: int = 4) -> str:
    """The readout as Markdown: the pose of ``link`` in the frame of ``root``."""
    f = format_pose(T_root_link, digits)
    return (f"**T_{root}_{link}**\n\n"
            f"```text\nxyz        {f['xyz']}\nrpy        {f['rpy']}\n           {f['rpy_deg']}\n"
            f"quat xyzw  {f['quat_xyzw']}\nquat wxyz  {f['quat_wxyz']}\n```")
