"""A :class:`~kinetree.planar.PlanarChain` in closed form: SE(2) poses and the 3 × n Jacobian of (x, y, φ).

The course convention (docs/conventions.md, "Planar chains"): joint i contributes ``R(q_i) Tx(l_i)`` (R) or
``R(l_i) Tx(q_i)`` (P) after the base pose ``Tx(x) Ty(y) R(φ)``, and the gripper ``Tx(g)`` closes the chain.
Multiplied out, the angles add up: ``φ_i = φ_0 + Σ_{k ≤ i} angle_k`` and ``p_i = p_{i−1} + shift_i (cos φ_i,
sin φ_i)`` with ``(angle, shift) = (q_i, l_i)`` for R and ``(l_i, q_i)`` for P, the lecture's
``x = L1 cos θ1 + L2 cos(θ1 + θ2) + …``. Joint symbols ``q1 … qn``, as ``Robot.from_planar(chain)`` names its joints.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from kinetree._errors import ConfigurationError, require
from kinetree.planar import PlanarChain
from kinetree.symbolic._numbers import number
from kinetree.symbolic._simplify import Simplifier

sympy = require("symbolic kinematics", "sympy", extra="symbolic")

__all__ = ["ChainPose", "chain_jacobian", "chain_pose", "chain_symbols"]


class ChainPose(NamedTuple):
    """``T`` the SE(2) 3×3 pose, ``phi`` its angle as the sum of the turns before it."""

    T: Any
    phi: Any


def chain_symbols(chain: PlanarChain) -> tuple[Any, ...]:
    """``q1 … qn`` (real), the chain's coordinates in order."""
    return tuple(sympy.Symbol(f"q{i + 1}", real=True) for i in range(chain.n))


def chain_pose(chain: PlanarChain, frame: int | None, simplifier: Simplifier) -> ChainPose:
    """The pose of frame ``frame`` (0: the base pose … n) or, for None, of the flange (after the gripper)."""
    if frame is not None and (isinstance(frame, bool) or not isinstance(frame, int) or not 0 <= frame <= chain.n):
        raise ConfigurationError(f"{chain.name}: a planar chain's frames are 0 … {chain.n} (or None for the "
                                 f"flange), got {frame!r}")
    q = chain_symbols(chain)
    x0, y0, phi0 = (number(v) for v in chain.base)
    x, y, phi = x0, y0, phi0
    last = chain.n if frame is None else frame
    for i, (letter, length) in enumerate(zip(chain.structure[:last], chain.lengths[:last])):
        angle, shift = (q[i], number(length)) if letter == "R" else (number(length), q[i])
        phi = phi + angle
        x, y = x + shift * sympy.cos(phi), y + shift * sympy.sin(phi)
    if frame is None and chain.gripper:
        g = number(chain.gripper)
        x, y = x + g * sympy.cos(phi), y + g * sympy.sin(phi)
    c, s = sympy.cos(phi), sympy.sin(phi)
    T = sympy.Matrix([[c, -s, simplifier(x)], [s, c, simplifier(y)], [0, 0, 1]])
    return ChainPose(T, phi)


def chain_jacobian(chain: PlanarChain, simplifier: Simplifier) -> Any:
    """``(3, n)``: ∂(x, y, φ)/∂q of the flange, as ``chain.jacobian(q)``."""
    pose = chain_pose(chain, None, simplifier)
    return simplifier.matrix(sympy.Matrix([pose.T[0, 2], pose.T[1, 2], pose.phi]).jacobian(chain_symbols(chain)))
