"""Jacobians of a link: the twists its joints give it at a configuration, in the frame the caller asks for.

``V = J(q) @ v`` with ``V = (v, ω)`` linear part first. ``frame`` (docs/conventions.md, "Jacobians"):
``"world"`` — the twist in the base frame at the base origin (a rotation ω about a line through p has
v = p × ω; Pinocchio's WORLD); ``"local_world_aligned"`` — the velocity of the link origin (or of
``point``, given in the link frame) and ω, both in base-frame axes (Pinocchio's LOCAL_WORLD_ALIGNED);
``"local"`` — the body twist, both in the link frame (Pinocchio's LOCAL). With p the point in the base
frame and R the link's rotation: ``J_lwa = [[I, −[p]×], [0, I]] J_world`` and ``J_local = diag(Rᵀ, Rᵀ) J_lwa``.
Velocity coordinates ``v``
(``robot.dof`` of them, actuated joints in q order): one per revolute/continuous/prismatic joint; a planar
joint (u̇, v̇, θ̇) with u, v along its joint frame's e1, e2; a floating joint (ẋ, ẏ, ż) along its joint
frame's axes, then ω along its child frame's axes. A mimic joint adds ``multiplier ×`` its twist to its
leader's column.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from kinetree.engine._arrays import RobotLike
from kinetree.engine._choices import FKMethod, JacobianFrame
from kinetree.engine._dispatch import default_engine, use_compiled
from kinetree.engine._twists import check_point, reference_jacobian
from kinetree.engine._validate import check_configuration, check_out
from kinetree.joints import MotionKind

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["jacobian", "spatial_jacobian", "velocity_columns"]


_DOF = {MotionKind.FIXED: 0, MotionKind.REVOLUTE: 1, MotionKind.PRISMATIC: 1, MotionKind.PLANAR: 3,
        MotionKind.FLOATING: 6}


def velocity_columns(robot: RobotLike) -> dict[str, slice]:
    """The columns of each actuated joint in a Jacobian (its velocity coordinates)."""
    arrays = robot.arrays
    index = {name: i for i, name in enumerate(arrays.joint_names)}
    out = {}
    for name in arrays.actuated_joint_names:
        i = index[name]
        v0 = int(arrays.v_start[i])
        out[name] = slice(v0, v0 + _DOF[MotionKind(int(arrays.kind[i]))])
    return out


def jacobian(robot: RobotLike, q: ArrayLike, link: str, *, frame: JacobianFrame | str = JacobianFrame.LOCAL_WORLD_ALIGNED,
             point: Any = None, out: np.ndarray | None = None, method: FKMethod | str = FKMethod.AUTO) -> np.ndarray:
    """The Jacobian of ``link``: ``V = J(q) @ v``, linear rows first: ``robot.jacobian(q, link)`` (module docstring).

    Args:
        q: ``(*batch, nq)`` configurations.
        link: the link's name.
        frame: :class:`~kinetree.engine.JacobianFrame` or its name: ``"local_world_aligned"`` (default),
            ``"local"`` or ``"world"`` (Pinocchio's LOCAL_WORLD_ALIGNED, LOCAL, WORLD).
        point: ``(3,)`` or ``(*batch, 3)`` in the link frame: the reference point of the two local frames
            (default the link origin).
        out: a float64 array of the result's shape, filled and returned.
        method: as :meth:`Robot.fk`, or ``"central_difference"`` (finite differences of the reference FK, to
            check derivations against).

    Returns:
        ``J``: ``(*batch, 6, robot.dof)``.

    Raises:
        ConfigurationError: a bad ``q``, ``frame``, ``point``, ``out`` or ``method``; ``point`` with ``"world"``.
        NameNotFoundError: an unknown ``link``.
    """
    if method == "central_difference":
        frame = JacobianFrame.parse(frame)
        arrays = robot.arrays
        q = check_configuration(arrays, q)
        from kinetree.engine._jacobian_fd import central_difference_jacobian

        J = central_difference_jacobian(arrays, q, arrays.link_index(link), frame.value,
                                        check_point(point, frame, q.shape[:-1]))
    elif use_compiled(method):
        return default_engine(robot, link).jacobian(q, frame, point, out)
    else:
        frame = JacobianFrame.parse(frame)
        arrays = robot.arrays
        q = check_configuration(arrays, q)
        J = reference_jacobian(arrays, q, arrays.link_index(link), frame, check_point(point, frame, q.shape[:-1]))
    if out is None:
        return J
    check_out(out, J.shape)[...] = J
    return out


def spatial_jacobian(robot: RobotLike, q: ArrayLike, link: str, *, method: FKMethod | str = FKMethod.AUTO) -> np.ndarray:
    """``J: (*batch, 6, robot.dof)`` with ``V_root_link = J @ v``, the twist at the base origin: the
    ``"world"`` frame of :func:`jacobian`."""
    return jacobian(robot, q, link, frame=JacobianFrame.WORLD, method=method)
