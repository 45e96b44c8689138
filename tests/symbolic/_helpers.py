"""Evaluating symbolic results at numbers, to compare them with the numeric kinematics."""

from __future__ import annotations

from typing import Any

import numpy as np
import sympy

from kinetree import symbolic
from kinetree.model._robot import assemble


def evaluate(expr: Any, robot: Any, q: np.ndarray) -> np.ndarray:
    """``expr`` (a sympy matrix in ``robot``'s joint symbols and named constants) at ``q (nq,)``."""
    expr = sympy.Matrix(expr)
    if not hasattr(robot, "structure"):  # a PlanarChain has no named constants
        expr = expr.subs(symbolic.parameters(robot))
    symbols = symbolic.joint_symbols(robot)
    extra = expr.free_symbols - set(symbols)
    assert not extra, f"symbols other than the joints' and the named constants: {extra}"
    return np.array(sympy.lambdify(symbols, expr, "numpy")(*np.asarray(q, dtype=float)), dtype=float)


def _origin(xyz, rpy) -> np.ndarray:
    from kinetree.spatial import rpy_to_matrix

    M = np.eye(4)
    M[:3, :3], M[:3, 3] = rpy_to_matrix(np.array(rpy, dtype=float)), xyz
    return M


def every_joint_type() -> list[Any]:
    """Small trees that together have every joint type (each kept short: a chain of general joints makes a
    formula that grows fast): a floating base under a tilted origin; planar joints of a tilted normal and of
    −z; revolute and prismatic joints about general axes, continuous about −y, prismatic along −x, a fixed
    general origin, and mimic joints with multipliers and offsets."""
    from kinetree.joints import Joint
    from kinetree.joints import JointType as J
    from tests.engine._robots import robot_general_axes_and_mimic

    floating = assemble("floating", ["world", "base", "arm"], [
        Joint("float", J.FLOATING, "world", "base", _origin((0.1, 0, 0.2), (0.3, 0.2, 0.1))),
        Joint("shoulder", J.REVOLUTE, "base", "arm", _origin((0, 0, 0.3), (0, 0, 0)), axis=(0, 1, 0))])
    planar = assemble("planar", ["base", "cart", "cart2", "l1"], [
        Joint("plane", J.PLANAR, "base", "cart", _origin((0, 0.1, 0), (0, 0, 0)), axis=(0.2, 0.3, 1.0)),
        Joint("plane_z", J.PLANAR, "cart", "cart2", axis=(0, 0, -1)),
        Joint("r_z", J.REVOLUTE, "cart2", "l1", _origin((0.1, 0.2, 0), (0, 0, 0.4)), axis=(0, 0, 1))])
    # the engine tests' tree without its last mimic (a general axis four joints down: 10 s more of sympy)
    engine_tree = robot_general_axes_and_mimic()
    general = assemble("general", [link for link in engine_tree.link_names if link != "l8"],
                                [j for j in engine_tree.joints if j.name != "mim3"])
    return [floating, planar, general]


#: the lecture's spatial chains, with their constants named (docs/conventions.md, "Expressions")
LECTURE_CHAIN = "Rz(θ1) Tz(−L) Rx(θ2) Ty(L) Ty(θ3) Tz(L + θ4) Ty(L) Ry(θ5) Rz(−θ6) Tz(L) Rz(π/2) Rx(π)"
SCARA = "Tz(l0) Rz(θ1) Ty(l1) Rz(θ2) Ty(l2) Rz(θ3) Tz(−θ4)"
PLANAR_3R = "Rz(θ1) Tx(L1) Rz(θ2) Tx(L2) Rz(θ3) Tx(L3)"


def rpr_chain() -> Any:
    """A planar RPR chain with a moved base and a gripper offset (the SE(2) pose and Jacobian tests)."""
    from kinetree.planar import PlanarChain

    return PlanarChain.from_structure("RPR", [1.0, 0.4, 0.3], base=(0.1, -0.2, 0.3), gripper=0.25)
