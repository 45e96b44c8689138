"""Write a serial robot, or a list of factors, as the lecture's product of elementary transforms.

The output style: factors separated by one space; by default the lecture's unicode spelling (``−`` U+2212
for minus, ``θ1`` for joint ``theta1``, ``π``, ``3π/4``), with ``ascii=True`` the plain spelling (``-``,
``theta1``, ``pi``, ``3*pi/4``). Both parse back with :func:`parse_expression`.
"""

from __future__ import annotations

import math
from collections import Counter
from typing import Mapping, Sequence

import numpy as np

from kinetree._errors import ModelError
from kinetree.io._expression_parse import ExpressionError, checked_param_names, is_joint_variable
from kinetree.io._factors import Factor
from kinetree.joints import Joint, JointType
from kinetree.model import Robot
from kinetree.spatial import matrix_to_rpy

__all__ = ["expression_of", "format_expression"]

_ZERO = 1e-14  # origin components below this (rounding noise of rpy/matrices) are not written
_PI_TOL = 1e-13  # a constant this close to k·π/12 is written as a multiple of π
_AXIS_TOL = 1e-12


def _number(value: float, digits: int) -> str:
    return f"{value:.{digits}g}"


def _pi_multiple(value: float, ascii: bool) -> str | None:
    """``|value|`` as ``π/2``, ``3π/4``, ``2π`` … when it is a multiple of π/12, else None."""
    k = round(abs(value) / (math.pi / 12))
    if k == 0 or abs(abs(value) - k * math.pi / 12) > _PI_TOL:
        return None
    g = math.gcd(k, 12)
    num, den = k // g, 12 // g
    pi = "pi" if ascii else "π"
    text = pi if num == 1 else (f"{num}*{pi}" if ascii else f"{num}{pi}")
    return text if den == 1 else f"{text}/{den}"


def _constant(value: float, kind: str, params: Mapping[str, float], digits: int, ascii: bool
              ) -> tuple[bool, str]:
    """(negative, text of the magnitude): a parameter's name, a multiple of π (rotations), or a number."""
    for name, p in params.items():
        if p != 0 and math.isclose(abs(value), abs(p), rel_tol=1e-12, abs_tol=0.0):
            return (value > 0) != (p > 0), name
    if kind == "R":
        text = _pi_multiple(value, ascii)
        if text is not None:
            return value < 0, text
    return value < 0, _number(abs(value), digits)


def _variable(name: str, ascii: bool) -> str:
    if name.startswith("θ"):
        name = "theta" + name[1:]
    return name if ascii or not name.startswith("theta") else "θ" + name[5:]


def _argument(f: Factor, params: Mapping[str, float], digits: int, ascii: bool) -> str:
    minus = "-" if ascii else "−"
    negative, text = _constant(f.constant, f.kind, params, digits, ascii) if f.constant else (False, "")
    if f.variable is None:
        return (minus if negative else "") + text if text else "0"
    var = _variable(f.variable, ascii)
    if not text:
        return (minus if f.sign < 0 else "") + var
    if f.kind == "T":  # the lecture's Tz(L + θ4): constant first
        return f"{minus if negative else ''}{text} {minus if f.sign < 0 else '+'} {var}"
    return f"{minus if f.sign < 0 else ''}{var} {minus if negative else '+'} {text}"  # Rz(θ1 + π/2)


def format_expression(factors: Sequence[Factor], *, params: Mapping[str, float] | None = None,
                      digits: int = 6, ascii: bool = False) -> str:
    """``factors`` as text, one space between factors, numbers with ``digits`` significant digits.

    Unicode style (``Rz(−θ6) Tz(L + θ4) Rz(π/2)``) unless ``ascii=True`` (``Rz(-theta6) … Rz(pi/2)``);
    rotation constants within 1e-13 of a multiple of π/12 are written as such; a constant equal to a
    value of ``params`` (or its negative), within a relative 1e-12, is written by name. The identity
    (no factors) is ``Tx(0)``.
    """
    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= 17:
        raise ExpressionError(f"digits must be an integer in 1 … 17, got {digits!r}")
    params = _checked_params(params)
    if not factors:
        return "Tx(0)"
    return " ".join(f"{f.kind}{f.axis}({_argument(f, params, digits, ascii)})" for f in factors)


def _checked_params(params: Mapping[str, float] | None) -> dict[str, float]:
    out = checked_param_names(params)
    for name, value in out.items():
        try:
            out[name] = float(value)
        except (TypeError, ValueError):
            raise ExpressionError(f"parameter {name!r} = {value!r} is not a number") from None
        if not math.isfinite(out[name]):
            raise ExpressionError(f"parameter {name!r} = {value!r} is not finite")
    return out


def _aligned_axis(joint: Joint) -> tuple[str, float]:
    """(``"x"|"y"|"z"``, ±1) for an axis along ±x/±y/±z; raises naming the joint otherwise."""
    a = np.asarray(joint.axis)
    k = int(np.argmax(np.abs(a)))
    if np.any(np.abs(np.delete(a, k)) > _AXIS_TOL):
        shown = ", ".join(f"{v:.6g}" for v in joint.axis)
        raise ModelError(f"joint {joint.name!r} ({joint.type.value}) has axis ({shown}), not along "
                         "±x, ±y or ±z; it cannot be written as an elementary transform Rx … Tz")
    return "xyz"[k], 1.0 if a[k] > 0 else -1.0


def _variables(robot: Robot) -> dict[str, str]:
    """Actuated joint → variable: the joint names when all are spelled as variables, else q1 … qN."""
    names = robot.joint_names
    if all(is_joint_variable(n) for n in names):
        return {n: "theta" + n[1:] if n.startswith("θ") else n for n in names}
    return {n: f"q{i + 1}" for i, n in enumerate(names)}


def _leader(joint: Joint, leader: str) -> str:
    """``leader`` (``robot.coordinates``: chains resolved once, in linear time), the actuated joint whose
    variable ``joint`` repeats; each mimic joint of a chain is checked when its own turn comes."""
    m = joint.mimic
    if m is not None and (m.multiplier != 1.0 or m.offset != 0.0):
        raise ModelError(f"joint {joint.name!r} mimics {m.joint!r} with multiplier {m.multiplier:g} and "
                         f"offset {m.offset:g}; an expression can only repeat a variable (multiplier 1, "
                         "offset 0)")
    return leader


def _origin_factors(T: np.ndarray) -> list[Factor]:
    """``Trans(p) R`` as ``Tx Ty Tz`` then ``Rz(yaw) Ry(pitch) Rx(roll)``, non-zero components only."""
    roll, pitch, yaw = (float(v) for v in matrix_to_rpy(T[:3, :3]))
    pairs = [("T", "x", T[0, 3]), ("T", "y", T[1, 3]), ("T", "z", T[2, 3]),
             ("R", "z", yaw), ("R", "y", pitch), ("R", "x", roll)]
    return [Factor(kind, axis, float(v)) for kind, axis, v in pairs if abs(v) > _ZERO]  # type: ignore[arg-type]


def factors_of(robot: Robot) -> tuple[Factor, ...]:
    """The factors of a serial chain, root to tip (see :func:`expression_of`)."""
    children = Counter(j.parent for j in robot.joints)
    for link, n in children.items():
        if n > 1:
            joints = ", ".join(repr(j.name) for j in robot.children(link))
            raise ModelError(f"{robot.name}: link {link!r} has {n} child joints ({joints}); an expression "
                             "describes a serial chain only")
    variables = _variables(robot)
    out: list[Factor] = []
    for joint, coordinates in zip(robot.joints, robot.coordinates):
        out += _origin_factors(np.asarray(joint.T_parent_joint))
        if joint.type is JointType.FIXED:
            continue
        if joint.type in (JointType.PLANAR, JointType.FLOATING):
            raise ModelError(f"joint {joint.name!r} is {joint.type.value}; only fixed, revolute, continuous and "
                             "prismatic joints can be written as elementary transforms")
        kind = "T" if joint.type is JointType.PRISMATIC else "R"
        axis, sign = _aligned_axis(joint)
        constant = 0.0
        if out and out[-1].variable is None and (out[-1].kind, out[-1].axis) == (kind, axis):
            constant = out.pop().constant  # Tz(0.5) Tz(θ4) → Tz(0.5 + θ4): they commute, same axis
        variable = variables[_leader(joint, coordinates.leader)]
        out.append(Factor(kind, axis, constant, variable, sign))  # type: ignore[arg-type]
    return tuple(out)


def expression_of(robot: Robot, *, params: Mapping[str, float] | None = None, digits: int = 6,
                  ascii: bool = False) -> str:
    """A serial robot as a product of elementary transforms, root link to last link.

    Per joint: its origin as ``Tx Ty Tz`` then ``Rz(yaw) Ry(pitch) Rx(roll)`` (URDF rpy; components
    below 1e-14 omitted), then its motion ``R<axis>(±θ)`` (revolute, continuous) or ``T<axis>(±d)``
    (prismatic), a constant on the same axis directly before it merged in (``Tz(0.5 + θ4)``,
    ``Rz(θ1 + π/2)``). Fixed joints give their origin only; a mimic joint (multiplier 1, offset 0)
    repeats its leader's variable. Variables are the joint names if all are spelled ``theta<n>``,
    ``θ<n>``, ``q<n>``, ``d<n>``, else ``q1 … qN`` in q order. Formatting: :func:`format_expression`.
    ``robot_from_expression(expression_of(r, ascii=True, digits=17))`` has r's poses of the last link
    (to ~1e-15); at the default 6 significant digits constants are rounded (e.g. 2.4e-7 for 0.123456789).
    Raises ``ModelError`` for a branching tree, an axis off ±x/±y/±z, planar/floating joints.
    """
    factors = factors_of(robot)
    clash = set(_checked_params(params)) & {f.variable for f in factors}
    if clash:
        raise ExpressionError(f"params {sorted(clash)} have the names of joint variables of {robot.name!r}")
    return format_expression(factors, params=params, digits=digits, ascii=ascii)
