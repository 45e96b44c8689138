"""Symbolic kinematics: poses and Jacobians as formulas in the robot's joint symbols (sympy, the extra
``pip install "kinetree[symbolic]"``).

``fk(robot, link)`` is ``T_root_link(q)`` as a sympy 4×4 (SE(2) 3×3 for a
:class:`~kinetree.planar.PlanarChain`), ``jacobian(robot, link, frame=…)`` the Jacobian in the frames of
``robot.jacobian``, ``planar_pose(robot, link)`` the lecture's ``(x, y, φ)`` of a chain turning about z.
Symbols are named after the joints (``joint_symbols``: ``theta1`` shown θ₁ for a joint named θ1/theta1,
``theta_<name>``, ``d_<name>``, …) and, for a robot read from an expression, its named constants (``L``,
``l0``; their values: ``parameters``); numbers otherwise. Results are in the compact trigonometric form
(``cos(θ1 + θ2)``, not expanded products); an entry too large to simplify is left expanded with a
:class:`SimplificationSkipped` warning. Conventions: docs/conventions.md, "Symbolic kinematics".
Importing this package is light; sympy is imported on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from kinetree._lazy import lazy_exports

__all__ = ["PlanarPose", "SimplificationSkipped", "fk", "jacobian", "joint_symbols", "parameters", "planar_pose"]

_LAZY = {
    "PlanarPose": "kinetree.symbolic._fk",
    "SimplificationSkipped": "kinetree.symbolic._simplify",
    "fk": "kinetree.symbolic._fk",
    "jacobian": "kinetree.symbolic._jacobian",
    "joint_symbols": "kinetree.symbolic._fk",
    "parameters": "kinetree.symbolic._fk",
    "planar_pose": "kinetree.symbolic._fk",
}

if TYPE_CHECKING:
    from kinetree.symbolic._fk import PlanarPose, fk, joint_symbols, parameters, planar_pose
    from kinetree.symbolic._jacobian import jacobian
    from kinetree.symbolic._simplify import SimplificationSkipped

__getattr__, __dir__ = lazy_exports(__name__, _LAZY)
