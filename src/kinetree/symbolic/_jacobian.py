"""Symbolic Jacobians: ``J(q)`` (6 × dof, linear rows first) in the frames of ``robot.jacobian``.

Each freedom of a joint on the path is a unit twist given in a frame F of that joint — the joint frame J
(before its motion) or its child frame C (after): a revolute joint turns about its axis through C's
origin, a prismatic one slides along it; a planar joint slides along e1, e2 of J and turns about its
normal through C; a floating joint slides along J's axes and turns about C's. With ``(R_F, p_F)`` the
pose of F in the base frame, ``d`` the unit direction in F, and ``(R, p)`` the link's pose:

- ``"world"``: a turn gives ``(p_F × ω, ω)`` with ``ω = R_F d``; a slide ``(R_F d, 0)``;
- ``"local_world_aligned"``: a turn ``(ω × (p − p_F), ω)``; a slide ``(R_F d, 0)``; ``point`` adds
  ``ω × (R point)``;
- ``"local"``: the same twists in the link frame, from the poses ``T_F_link`` of the link in F, so that
  nothing cancels: a turn ``(R_F_linkᵀ (d × p_F_link), R_F_linkᵀ d)``; a slide ``(R_F_linkᵀ d, 0)``;
  ``point`` adds ``ω × point``.

A mimic joint adds ``multiplier ×`` its twist to its leader's column (docs/conventions.md, "Jacobians").
"""

from __future__ import annotations

from typing import Any

from kinetree._errors import ConfigurationError, require
from kinetree.engine import JacobianFrame
from kinetree.joints import JointType, planar_basis
from kinetree.model import Robot
from kinetree.planar import PlanarChain
from kinetree.symbolic._chain import joint_values, motion, origins, path_poses
from kinetree.symbolic._fk import check_link
from kinetree.symbolic._numbers import exact, number
from kinetree.symbolic._planar import chain_jacobian
from kinetree.symbolic._simplify import DEFAULT_BUDGET, Simplifier

sympy = require("symbolic kinematics", "sympy", extra="symbolic")

__all__ = ["jacobian"]

_E = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def _vector(v: Any) -> Any:
    return sympy.Matrix([exact(float(c)) for c in v])


def _freedoms(joint: Any) -> list[tuple[str, Any, str]]:
    """``(kind, d, frame)`` per freedom, in velocity order: kind "turn"/"slide", d in frame "J" or "C"."""
    t, axis = joint.type, _vector(joint.axis)
    if t in (JointType.REVOLUTE, JointType.CONTINUOUS):
        return [("turn", axis, "C")]
    if t is JointType.PRISMATIC:
        return [("slide", axis, "C")]
    if t is JointType.PLANAR:
        e1, e2 = planar_basis(joint.axis)
        return [("slide", _vector(e1.tolist()), "J"), ("slide", _vector(e2.tolist()), "J"), ("turn", axis, "C")]
    if t is JointType.FLOATING:
        return [("slide", _vector(e), "J") for e in _E] + [("turn", _vector(e), "C") for e in _E]
    return []


def jacobian(robot: Robot | PlanarChain, link: str | None = None, *, frame: JacobianFrame | str | None = None,
             point: Any = None, simplify: bool = True, budget: int = DEFAULT_BUDGET) -> Any:
    """``J(q)``: a sympy ``(6, robot.dof)`` matrix, linear rows first, of ``link`` in ``frame``
    (``"local_world_aligned"`` by default, ``"world"``, ``"local"``: the frames of ``robot.jacobian``, which
    it equals at every q); ``point`` (3 numbers or symbols, link frame) moves the reference point of the two
    local frames. For a :class:`~kinetree.planar.PlanarChain`: ``(3, n)``, ∂(x, y, φ)/∂q of the flange, as
    ``chain.jacobian(q)`` (no ``link``, ``frame`` or ``point``). Symbols, simplification and ``budget`` as
    :func:`kinetree.symbolic.fk` (the module docstring gives each column)."""
    simplifier = Simplifier(simplify, budget)
    if isinstance(robot, PlanarChain):
        if link is not None or frame is not None or point is not None:
            raise ConfigurationError("a planar chain's Jacobian is ∂(x, y, φ)/∂q of its flange: give no link, "
                                     "frame or point")
        J = chain_jacobian(robot, simplifier)
        simplifier.warn("the flange Jacobian")
        return J
    frame = JacobianFrame.parse(JacobianFrame.LOCAL_WORLD_ALIGNED if frame is None else frame)
    link = check_link(robot, link)
    if point is not None:
        if frame is JacobianFrame.WORLD:
            raise ConfigurationError("point= moves the reference point of the 'local' and 'local_world_aligned' "
                                     "frames; the 'world' Jacobian is the twist at the base origin")
        point = sympy.Matrix([number(c) if isinstance(c, (int, float)) else sympy.sympify(c) for c in point])
        if point.shape != (3, 1):
            raise ConfigurationError(f"point must be 3 values (x, y, z in the link frame), got {point.shape[0]}")
    if frame is JacobianFrame.LOCAL:
        columns = _local_columns(robot, link, simplifier, point)
    else:
        columns = _base_columns(robot, link, simplifier, frame, point)
    J = sympy.zeros(6, robot.dof)
    arrays = robot.arrays
    for i, twists in columns:
        v0, m = int(arrays.v_start[i]), number(float(arrays.multiplier[i]))
        for k, twist in enumerate(twists):
            J[:, v0 + k] += m * twist
    J = simplifier.matrix(J)
    simplifier.warn(f"the {frame.value} Jacobian of {link!r}")
    return J


def _base_columns(robot: Robot, link: str, simplifier: Simplifier, frame: JacobianFrame, point: Any
                  ) -> list[tuple[int, list[Any]]]:
    poses = path_poses(robot, link, simplifier, every_frame=True)
    p = poses.T_root_link[:3, 3]
    if point is not None:
        p = p + poses.T_root_link[:3, :3] * point
    out = []
    for i, T_J, T_C in zip(poses.path, poses.T_root_joint, poses.T_root_child):
        twists = []
        for kind, d, where in _freedoms(robot.joints[i]):
            T_F = T_J if where == "J" else T_C
            direction = simplifier.matrix(T_F[:3, :3] * d)
            if kind == "slide":
                twists.append(direction.col_join(sympy.zeros(3, 1)))
                continue
            p_F = T_F[:3, 3]
            v = p_F.cross(direction) if frame is JacobianFrame.WORLD else direction.cross(p - p_F)
            twists.append(simplifier.matrix(v).col_join(direction))
        out.append((i, twists))
    return out


def _local_columns(robot: Robot, link: str, simplifier: Simplifier, point: Any) -> list[tuple[int, list[Any]]]:
    origin, values = origins(robot), joint_values(robot)
    path = robot.path_to(link)
    T_C_link = sympy.eye(4)  # the link in the child frame of the joint being visited, walking back
    out = []
    for i in reversed(path):
        j = robot.joints[i]
        M = motion(j, values[i])
        T_J_link = simplifier.matrix(M * T_C_link)
        twists = []
        for kind, d, where in _freedoms(j):
            T_F_link = T_J_link if where == "J" else T_C_link
            Rt = T_F_link[:3, :3].T
            if kind == "slide":
                twists.append(simplifier.matrix(Rt * d).col_join(sympy.zeros(3, 1)))
                continue
            w = simplifier.matrix(Rt * d)
            v = Rt * d.cross(T_F_link[:3, 3])
            if point is not None:
                v = v + w.cross(point)
            twists.append(simplifier.matrix(v).col_join(w))
        out.append((i, twists))
        T_C_link = simplifier.matrix(origin.matrices[i] * T_J_link)
    return out[::-1]
