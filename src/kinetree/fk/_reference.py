"""The exact reference FK: one vectorised pass over the joints in topological order.

``T_root_child = T_root_parent @ T_parent_joint @ M(q_joint)`` for each joint; numpy only, no loop
over configurations. Every faster path is tested against this one. ``forward_kinematics`` picks the
compiled path (:mod:`kinetree.fk._fast`, numba) by size with ``method="auto"``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.model import Robot
from kinetree.spatial import inverse_transform

__all__ = ["forward_kinematics", "relative_pose"]


def _joint_values(robot: Robot, q: np.ndarray, index: int) -> np.ndarray:
    """``(*batch, type.nq)`` values of ``robot.joints[index]`` (mimic relations applied)."""
    c = robot.coordinates[index]
    values = q[..., c.start:c.start + c.nq]
    if c.multiplier != 1.0 or c.offset != 0.0:
        values = c.multiplier * values + c.offset
    return values


_METHODS = ("auto", "reference", "fast")
_NO_SINGLES: dict = {}


def forward_kinematics(robot: Robot, q: Any, link: str | None = None, out: np.ndarray | None = None,
                       method: str = "auto") -> np.ndarray:
    """Base-frame poses ``Ts_root_link``: ``q (*batch, nq) -> (*batch, n_links, 4, 4)``.

    With ``link`` given, only that link: ``(*batch, 4, 4)``. Poses are expressed in the frame of
    ``robot.root_link`` and ordered as ``robot.link_names``. ``out``: a C-contiguous float64 array of
    the result's shape to write into (and return). ``method``: ``"reference"`` (this numpy pass),
    ``"fast"`` (compiled kernels, needs numba) or ``"auto"``: fast when numba is installed and the
    batch is large (≥ 64 configurations), numba is already loaded, or the robot has computed 2000
    configurations on the reference in this process; else the reference (see docs/conventions.md).
    """
    if method == "auto":  # a robot's compiled single-configuration call, once built
        one = robot.__dict__.get("_fk_single", _NO_SINGLES).get(link)
        if one is not None:
            T = one(q, out)
            if T is not None:
                return T
    if method != "reference":
        from kinetree.fk import _fast

        if method == "fast" or (method == "auto" and _fast.use_fast(robot, _n_configs(q))):
            return _fast.fast_forward_kinematics(robot, q, link, out)
        if method != "auto":
            raise ConfigurationError(f"method must be one of {', '.join(map(repr, _METHODS))}, got {method!r}")
    result = _reference_fk(robot, q, link)
    if out is None:
        return result
    if not (isinstance(out, np.ndarray) and out.shape == result.shape and out.dtype == np.float64
            and out.flags.writeable and out.flags.c_contiguous):  # the same rule as the compiled path
        got = (f"a {'read-only ' if not out.flags.writeable else ''}"
               f"{'' if out.flags.c_contiguous else 'non-contiguous '}{out.dtype} array of shape {out.shape}"
               if isinstance(out, np.ndarray) else type(out).__name__)
        raise ConfigurationError(f"out must be a writeable, C-contiguous float64 array of shape {result.shape}, "
                                 f"got {got}")
    out[...] = result
    return out


def _n_configs(q: Any) -> int:
    shape = getattr(q, "shape", None)
    if shape is None or len(shape) < 1:
        return 1
    return math.prod(shape[:-1])


def _reference_fk(robot: Robot, q: Any, link: str | None) -> np.ndarray:
    q = robot.check_configuration(q)
    batch = q.shape[:-1]
    if link is not None:
        T_root_link = np.broadcast_to(np.eye(4), batch + (4, 4)).copy()
        for i in robot.path_to(link):
            T_root_link = _step(robot, q, i, T_root_link)
        return T_root_link
    Ts_root_link = np.empty(batch + (len(robot.link_names), 4, 4))
    Ts_root_link[..., 0, :, :] = np.eye(4)
    for i, parent in enumerate(robot.parent_indices):
        Ts_root_link[..., i + 1, :, :] = _step(robot, q, i, Ts_root_link[..., parent, :, :])
    return Ts_root_link


def _step(robot: Robot, q: np.ndarray, i: int, T_root_parent: np.ndarray) -> np.ndarray:
    joint = robot.joints[i]
    T_root_joint = T_root_parent @ joint.T_parent_joint
    if joint.type.nq == 0:
        return T_root_joint
    return T_root_joint @ joint.motion(_joint_values(robot, q, i))


def relative_pose(robot: Robot, q: Any, frame: str, of: str) -> np.ndarray:
    """``T_frame_of = inv(T_root_frame) @ T_root_of``, shape ``(*batch, 4, 4)``."""
    T_root_frame = forward_kinematics(robot, q, frame)
    T_root_of = forward_kinematics(robot, q, of)
    return inverse_transform(T_root_frame) @ T_root_of
