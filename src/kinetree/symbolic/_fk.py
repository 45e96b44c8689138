"""Symbolic forward kinematics: ``T_root_link(q)`` as a sympy matrix, and the planar read-out (x, y, φ)."""

from __future__ import annotations

from typing import Any, NamedTuple

from kinetree._errors import ConfigurationError, ModelError, require
from kinetree.joints import JointType
from kinetree.model import Robot
from kinetree.planar import PlanarChain
from kinetree.symbolic._chain import joint_symbols as robot_symbols
from kinetree.symbolic._chain import joint_values, origins, path_poses
from kinetree.symbolic._numbers import EXACT_TOLERANCE
from kinetree.symbolic._planar import chain_pose, chain_symbols
from kinetree.symbolic._simplify import DEFAULT_BUDGET, Simplifier

sympy = require("symbolic kinematics", "sympy", extra="symbolic")

__all__ = ["PlanarPose", "check_link", "fk", "joint_symbols", "parameters", "planar_pose"]


class PlanarPose(NamedTuple):
    """A pose in the plane as the lecture reads it from ``T`` (SE(2), or SE(3) moving in z = 0):
    ``x = T13``, ``y = T23``, and ``phi`` the sum of the joint angles and constant turns (the lecture's
    φ = θ1 + θ2 + θ3), equal to ``atan2(T21, T22)`` modulo 2π."""

    x: Any
    y: Any
    phi: Any


def check_link(robot: Robot, link: Any) -> str:
    """``link`` as a link name of ``robot``; the error names the links."""
    if link is None:
        raise ConfigurationError(f"name the link: {robot.name} has links {', '.join(map(repr, robot.link_names))}")
    return robot.link_names[robot.link_index(link)]


def fk(robot: Robot | PlanarChain, link: str | int | None = None, *, simplify: bool = True,
       budget: int = DEFAULT_BUDGET) -> Any:
    """``T_root_link(q)``: a sympy 4×4 of a :class:`~kinetree.Robot`'s ``link``, or the SE(2) 3×3 of a
    :class:`~kinetree.planar.PlanarChain`'s flange (``link=None``) or frame ``link`` (0 … n).

    In the robot's joint symbols (:func:`kinetree.symbolic.joint_symbols`) and, for a robot read from an
    expression, its named constants (``L``; values: :func:`parameters`), numbers otherwise. Compact
    trigonometric form: products expanded, sums of angles collected (``cos(θ1 + θ2)``); an entry of more
    than ``budget`` terms is left expanded with a :class:`SimplificationSkipped` warning
    (``simplify=False``: expanded only). Agrees with ``robot.fk(q, link)`` (tested at random q).
    A Panda's ``panda_hand_tcp`` pose has 1,621 operations (``sympy.count_ops``); its time: README, "Symbolic
    kinematics"."""
    simplifier = Simplifier(simplify, budget)
    if isinstance(robot, PlanarChain):
        T = chain_pose(robot, link, simplifier).T  # type: ignore[arg-type]  # a chain's frame: an int or None
    else:
        link = check_link(robot, link)
        T = path_poses(robot, link, simplifier).T_root_link
    simplifier.warn(f"the pose of {link!r}" if link is not None else "the flange pose")
    return T


def joint_symbols(robot: Robot | PlanarChain) -> tuple[Any, ...]:
    """The symbols of q, in q order (real): ``robot.nq`` of them, named after the joints (docs/conventions.md,
    "Symbolic kinematics"), or ``q1 … qn`` of a :class:`~kinetree.planar.PlanarChain`; e.g.
    ``sympy.lambdify(joint_symbols(robot), fk(robot, link))`` evaluates the pose at a q."""
    return chain_symbols(robot) if isinstance(robot, PlanarChain) else robot_symbols(robot)


def parameters(robot: Robot) -> dict[Any, Any]:
    """``{symbol: value}`` of the named constants the symbolic results of ``robot`` use (``{L: 0.5}``; sympy
    numbers, 1 for 1.0), empty when its constants are numbers. ``fk(robot, link).subs(parameters(robot))`` has
    numbers only."""
    return dict(origins(robot).values)


def planar_pose(robot: Robot | PlanarChain, link: str | int | None = None, *, simplify: bool = True,
                budget: int = DEFAULT_BUDGET) -> PlanarPose:
    """``(x, y, φ)`` of ``link`` (:class:`PlanarPose`), for a :class:`~kinetree.planar.PlanarChain` or a
    robot whose path to ``link`` turns about the base's z axis only (constant origins turning about z,
    revolute axes and planar normals ±z; prismatic joints slide any way, the SCARA's included); the error
    names the joint that turns otherwise."""
    simplifier = Simplifier(simplify, budget)
    if isinstance(robot, PlanarChain):
        pose = chain_pose(robot, link, simplifier)  # type: ignore[arg-type]  # a chain's frame: an int or None
        simplifier.warn("the flange pose" if link is None else f"the pose of frame {link}")
        return PlanarPose(pose.T[0, 2], pose.T[1, 2], pose.phi)
    link = check_link(robot, link)
    origin = origins(robot)
    values = joint_values(robot)
    phi = sympy.Integer(0)
    for i in robot.path_to(link):
        j, turn = robot.joints[i], origin.turns[i]
        if turn is None or turn[0] not in (-1, 2):
            raise ModelError(f"{robot.name}: the origin of joint {j.name!r} turns about another axis than z; "
                             "planar_pose needs every rotation of the path about the base's z axis")
        phi += turn[1]
        if j.type in (JointType.REVOLUTE, JointType.CONTINUOUS, JointType.PLANAR):
            if abs(abs(j.axis[2]) - 1.0) > EXACT_TOLERANCE:
                raise ModelError(f"{robot.name}: joint {j.name!r} turns about {j.axis}, not ±z; planar_pose needs "
                                 "every rotation of the path about the base's z axis")
            phi += (1 if j.axis[2] > 0 else -1) * values[i][-1]
        elif j.type is JointType.FLOATING:
            raise ModelError(f"{robot.name}: joint {j.name!r} is floating; planar_pose needs a path that turns "
                             "about z only (fixed, revolute/continuous about ±z, prismatic, planar of normal ±z)")
    T = path_poses(robot, link, simplifier, origin).T_root_link  # after the checks: a spatial path fails fast
    simplifier.warn(f"the pose of {link!r}")
    return PlanarPose(T[0, 3], T[1, 3], phi)
