"""A robot's joints as sympy: joint symbols, constant origins, motions ``M(q)``, and the poses along a path.

``T_parent_child(q) = T_parent_joint @ M(q)`` as in docs/conventions.md, with ``q`` the robot's joint
symbols (:func:`joint_symbols`) and the origins either the numbers of ``joint.T_parent_joint``
(:mod:`kinetree.symbolic._numbers`) or, for a robot read from a product of elementary transforms, that
product's own constants (``L``, ``π/2``), as long as they still describe the robot's joints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import reduce
from typing import Any

import numpy as np

from kinetree._errors import require
from kinetree.io._expression_parse import is_joint_variable
from kinetree.joints import Joint, JointType, planar_basis
from kinetree.joints._types import aligned_axis
from kinetree.model import Robot
from kinetree.symbolic._numbers import EXACT_TOLERANCE, angle, exact, from_formula, number, parameter_symbol, transform
from kinetree.symbolic._simplify import Simplifier

sympy = require("symbolic kinematics", "sympy", extra="symbolic")

__all__ = ["Origins", "PathPoses", "coordinate_names", "joint_symbols", "joint_values", "motion",
           "origins", "path_poses", "rotation"]

_PLANAR_NAMES = ("u", "v", "theta")
_FLOATING_NAMES = ("x", "y", "z", "qx", "qy", "qz", "qw")


def coordinate_names(joint: Joint) -> tuple[str, ...]:
    """The symbol names of ``joint``'s coordinates, in q order (docs/conventions.md, "Symbolic kinematics").

    A one-coordinate joint named like a lecture variable (``θ1``/``theta1``, ``q1``, ``d1``) is that name
    (``theta1``, shown θ₁); otherwise revolute and continuous ``theta_<name>``, prismatic ``d_<name>``,
    planar ``u_<name>, v_<name>, theta_<name>``, floating ``x_ y_ z_ qx_ qy_ qz_ qw_<name>``.
    """
    t = joint.type
    if t in (JointType.REVOLUTE, JointType.CONTINUOUS, JointType.PRISMATIC):
        if is_joint_variable(joint.name):
            return ("theta" + joint.name[1:] if joint.name.startswith("θ") else joint.name,)
        return (("d_" if t is JointType.PRISMATIC else "theta_") + joint.name,)
    if t is JointType.PLANAR:
        return tuple(f"{n}_{joint.name}" for n in _PLANAR_NAMES)
    if t is JointType.FLOATING:
        return tuple(f"{n}_{joint.name}" for n in _FLOATING_NAMES)
    return ()


def joint_symbols(robot: Robot) -> tuple[Any, ...]:
    """The ``robot.nq`` real symbols of q, in q order (:func:`coordinate_names` of each actuated joint)."""
    return tuple(sympy.Symbol(n, real=True) for j in robot.joints if j.nq for n in coordinate_names(j))


def joint_values(robot: Robot) -> list[tuple[Any, ...]]:
    """For every joint of ``robot.joints``, its coordinates as expressions of q: a mimic joint
    ``multiplier · leader + offset`` of its (resolved) leader's symbol, a fixed joint ``()``."""
    q = joint_symbols(robot)
    out: list[tuple[Any, ...]] = []
    for j, c in zip(robot.joints, robot.coordinates):
        if j.type is JointType.FIXED:
            out.append(())
        elif j.mimic is None:
            out.append(q[c.start:c.start + c.nq])
        else:
            out.append((number(c.multiplier) * q[c.start] + number(c.offset),))
    return out


def rotation(axis: tuple[float, float, float], angle: Any) -> Any:
    """The 3×3 rotation by ``angle`` about the unit ``axis`` (right-handed): about ±x, ±y, ±z the exact
    elementary rotation, about any other axis Rodrigues' formula with :func:`exact` components."""
    aligned = aligned_axis(axis)
    c, s = sympy.cos(angle), sympy.sin(angle)
    if aligned is not None:
        k, sign = aligned
        s = s if sign > 0 else -s
        i, j = (k + 1) % 3, (k + 2) % 3
        R = sympy.zeros(3, 3)
        R[k, k], R[i, i], R[j, j], R[i, j], R[j, i] = 1, c, c, -s, s
        return R
    a = sympy.Matrix([exact(v) for v in axis])
    K = sympy.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return sympy.eye(3) * c + K * s + (a * a.T) * (1 - c)


def _homogeneous(R: Any = None, p: Any = None) -> Any:
    T = sympy.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


def _quaternion_matrix(x: Any, y: Any, z: Any, w: Any) -> Any:
    """The rotation of the unit quaternion (x, y, z, w) (scalar last)."""
    return sympy.Matrix([[1 - 2 * (y**2 + z**2), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x**2 + z**2), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x**2 + y**2)]])


def motion(joint: Joint, values: tuple[Any, ...]) -> Any:
    """``M(q)`` (4×4) of ``joint`` for its coordinate expressions ``values`` (docs/conventions.md, "Joints");
    a floating joint's quaternion is taken as a unit one (the numeric fk normalises it first)."""
    t = joint.type
    if t in (JointType.REVOLUTE, JointType.CONTINUOUS):
        return _homogeneous(R=rotation(joint.axis, values[0]))
    if t is JointType.PRISMATIC:
        return _homogeneous(p=sympy.Matrix([exact(a) for a in joint.axis]) * values[0])
    if t is JointType.PLANAR:
        e1, e2 = (sympy.Matrix([exact(v) for v in e.tolist()]) for e in planar_basis(joint.axis))
        return _homogeneous(rotation(joint.axis, values[2]), e1 * values[0] + e2 * values[1])
    if t is JointType.FLOATING:
        return _homogeneous(_quaternion_matrix(*values[3:7]), sympy.Matrix(values[:3]))
    return sympy.eye(4)


def _elementary(kind: str, axis: str, value: Any) -> Any:
    e = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1)}[axis]  # ints: Tz(L) is L, not 1.0·L
    if kind == "R":
        return _homogeneous(R=rotation(e, value))
    return _homogeneous(p=sympy.Matrix(e) * value)


@dataclass(frozen=True)
class Origins:
    """The constant origins ``T_parent_joint`` of ``robot.joints`` as sympy 4×4 matrices; ``values``, the
    ``(symbol, value)`` pairs of the named constants they use (empty: all numbers); ``turns[i]``, when origin
    i turns about one coordinate axis only, ``(k, angle)``: a rotation by ``angle`` about e_k (k = 0, 1, 2;
    -1 with angle 0 when it does not turn), as written when written (``Rz(α)``: α), else None."""

    matrices: tuple[Any, ...]
    values: tuple[tuple[Any, Any], ...]
    turns: tuple[tuple[int, Any] | None, ...]


def _turn(T: np.ndarray) -> tuple[int, Any] | None:
    """``(k, angle)`` of a numeric transform that turns about e_k only (angles exact where
    :func:`~kinetree.symbolic._numbers.angle` says), ``(-1, 0)`` for no turn, None otherwise."""
    R = np.asarray(T, dtype=float)[:3, :3]
    if np.allclose(R, np.eye(3), rtol=0, atol=EXACT_TOLERANCE):
        return (-1, sympy.Integer(0))
    for k in range(3):
        i, j = (k + 1) % 3, (k + 2) % 3
        # row and column k must both be e_k: R[k, k] alone is 1 − ε²/2 for a tilt ε, within the tolerance
        # up to ε ≈ 4.5e-6 rad, which would be dropped
        if abs(R[k, k] - 1.0) <= EXACT_TOLERANCE and max(abs(R[k, i]), abs(R[k, j]), abs(R[i, k]),
                                                         abs(R[j, k])) <= EXACT_TOLERANCE:
            return (k, angle(math.atan2(R[j, i], R[i, i])))
    return None


def origins(robot: Robot) -> Origins:
    """The origins of ``robot``'s joints: its expression's constants when it was read from one, they
    still give its joints' origins (to 1e-9) and none is named as a joint symbol, else the numbers of
    ``joint.T_parent_joint``."""
    src = robot.source_expression
    if src is not None:
        found = _expression_origins(robot, src)
        if found is not None:
            return found
    return Origins(tuple(transform(j.T_parent_joint) for j in robot.joints), (),
                   tuple(_turn(j.T_parent_joint) for j in robot.joints))


def _expression_origins(robot: Robot, src: Any) -> Origins | None:
    taken = {n for j in robot.joints for n in coordinate_names(j)}
    if any(name in taken or ("theta" + name[1:] in taken and name.startswith("θ")) for name, _ in src.params):
        return None  # a constant named theta1 (or θ1, printed alike) beside the joint θ1: one symbol for two
    symbols = {name: parameter_symbol(name) for name, _ in src.params}
    values = tuple((symbols[name], number(v)) for name, v in src.params)
    groups: list[list[Any]] = [[]]
    for f in src.factors:
        constant = number(f.constant) if f.formula is None else from_formula(f.formula, symbols)
        groups[-1].append((f.kind, f.axis, constant))
        if f.variable is not None:
            groups.append([])
    if not groups[-1]:
        groups.pop()  # no trailing constants: no fixed end frame
    if len(groups) != len(robot.joints):
        return None
    matrices, turns = [], []
    for group, joint in zip(groups, robot.joints):
        T = reduce(lambda A, B: A * B, [_elementary(*f) for f in group], sympy.eye(4))
        if not np.allclose(np.array(T.subs(dict(values)).evalf(), dtype=float), joint.T_parent_joint, rtol=0,
                           atol=1e-9):
            return None
        matrices.append(T)
        axes = {axis for kind, axis, _ in group if kind == "R"}
        written = sum((value for kind, _, value in group if kind == "R"), sympy.Integer(0))
        turns.append((-1, written) if not axes else ("xyz".index(axes.pop()), written) if len(axes) == 1
                     else _turn(joint.T_parent_joint))
    return Origins(tuple(matrices), values, tuple(turns))


@dataclass(frozen=True)
class PathPoses:
    """Poses along the path to a link, base frame, one per joint of ``path`` (indices into ``robot.joints``):
    ``T_root_joint`` before the joint's motion and ``T_root_child`` after it (None where not asked for);
    ``T_root_link`` the last."""

    path: tuple[int, ...]
    T_root_joint: tuple[Any, ...]
    T_root_child: tuple[Any, ...]
    T_root_link: Any


def _turning(joint: Joint) -> tuple[int, int] | None:
    """``(k, ±1)`` when ``joint`` turns about ±e_k (revolute, continuous, planar), else None."""
    if joint.type not in (JointType.REVOLUTE, JointType.CONTINUOUS, JointType.PLANAR):
        return None
    aligned = aligned_axis(joint.axis)
    return None if aligned is None else (aligned[0], 1 if aligned[1] > 0 else -1)


def path_poses(robot: Robot, link: str, simplifier: Simplifier, origin: Origins | None = None,
               every_frame: bool = False) -> PathPoses:
    """The poses along the path from the root to ``link``, each product compacted by ``simplifier``;
    ``every_frame``: also every joint and child frame on the way (else only the link's pose).

    Turns about one coordinate axis add up before they are multiplied out: the pose is kept as
    ``T_anchor · Rot_k(φ)``, and a constant origin ``(Rot_k(c), t)`` or a joint turning about the same e_k
    only moves the anchor by ``Rot_k(φ) t`` and adds to φ (``Rz(θ1) Tx(L1) Rz(θ2)`` =
    ``Tx'(L1 cos θ1, L1 sin θ1) Rz(θ1 + θ2)``: the sums of angles of the lecture, by construction).
    """
    origin = origins(robot) if origin is None else origin
    values = joint_values(robot)
    path = robot.path_to(link)
    anchor, turn = sympy.eye(4), None  # the pose is anchor · Rot_k(φ) while turn = (k, φ)

    def pose() -> Any:
        return anchor if turn is None else simplifier.matrix(anchor * _homogeneous(R=_rot(*turn)))

    def shift(p: Any) -> None:  # the pose times a translation by p
        nonlocal anchor
        moved = p if turn is None else _rot(*turn) * p
        anchor = simplifier.matrix(anchor * _homogeneous(p=moved))

    before, after = [], []
    for n, i in enumerate(path):
        j, O, o_turn = robot.joints[i], origin.matrices[i], origin.turns[i]
        if o_turn is not None and (turn is None or o_turn[0] in (-1, turn[0])):
            shift(O[:3, 3])
            if o_turn[0] != -1:
                turn = (o_turn[0], (0 if turn is None else turn[1]) + o_turn[1])
        else:
            anchor, turn = simplifier.matrix(pose() * O), None
        before.append(pose() if every_frame else None)
        axis = _turning(j)
        if j.type is JointType.PRISMATIC:
            shift(sympy.Matrix([exact(a) for a in j.axis]) * values[i][0])
        elif axis is not None:
            if j.type is JointType.PLANAR:
                shift(motion(j, (values[i][0], values[i][1], 0))[:3, 3])
            k, sign = axis
            if turn is not None and turn[0] != k:
                anchor, turn = pose(), None
            turn = (k, (0 if turn is None else turn[1]) + sign * values[i][-1])
        elif j.type is not JointType.FIXED:
            anchor, turn = simplifier.matrix(pose() * motion(j, values[i])), None
        after.append(pose() if every_frame or n == len(path) - 1 else None)
    return PathPoses(path, tuple(before), tuple(after), after[-1] if path else sympy.eye(4))


def _rot(k: int, phi: Any) -> Any:
    return rotation(_AXES[k], phi)


_AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
