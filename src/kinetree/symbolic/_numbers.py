"""Numbers and constants as sympy values: URDF floats, exact rotation entries, expression formulas.

A float becomes an ``Integer`` when it is one, else a ``Float`` of its shortest decimal (0.333 stays 0.333,
never a nearby fraction). Entries of constant rotations and unit axes within ``EXACT_TOLERANCE`` of
0, ±1/2, ±√2/2, ±√3/2 or ±1 become those exact values (a URDF's rpy of π/2 written to 12 digits gives
cos = 5e-12: exactly 0 here); translations within it of 0 become 0. An expression's constants keep their
names (``L``) and π (docs/conventions.md, "Symbolic kinematics").
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from kinetree._errors import ModelError, require

sympy = require("symbolic kinematics", "sympy", extra="symbolic")

__all__ = ["EXACT_TOLERANCE", "angle", "exact", "from_formula", "number", "parameter_symbol", "transform"]

#: how close a rotation entry or axis component must be to an exact value to become it (dimensionless),
#: and a translation to 0 to become 0 (metres)
EXACT_TOLERANCE = 1e-11

_HALF_SQRT2, _HALF_SQRT3 = sympy.sqrt(2) / 2, sympy.sqrt(3) / 2
_EXACT = [(0.0, sympy.Integer(0)), (1.0, sympy.Integer(1)), (-1.0, sympy.Integer(-1)),
          (0.5, sympy.Rational(1, 2)), (-0.5, sympy.Rational(-1, 2)),
          (math.sqrt(2) / 2, _HALF_SQRT2), (-math.sqrt(2) / 2, -_HALF_SQRT2),
          (math.sqrt(3) / 2, _HALF_SQRT3), (-math.sqrt(3) / 2, -_HALF_SQRT3)]


def number(value: float) -> Any:
    """``value`` as an ``Integer`` when it is a whole number, else a ``Float`` of its shortest decimal."""
    value = float(value)
    if value.is_integer() and abs(value) < 2.0 ** 53:
        return sympy.Integer(int(value))
    return sympy.Float(repr(value))


def exact(value: float) -> Any:
    """A rotation entry or unit-axis component: the exact value within ``EXACT_TOLERANCE``, else :func:`number`."""
    for near, exact_value in _EXACT:
        if abs(value - near) <= EXACT_TOLERANCE:
            return exact_value
    return number(value)


def angle(value: float) -> Any:
    """An angle (rad): a multiple of π/12 exactly when within ``EXACT_TOLERANCE`` of one, else :func:`number`."""
    k = round(value * 12 / math.pi)
    if abs(value - k * math.pi / 12) <= EXACT_TOLERANCE:
        return sympy.pi * sympy.Rational(k, 12)
    return number(value)


def transform(T: np.ndarray) -> Any:
    """A constant 4×4 homogeneous transform (``(4, 4)`` floats) as a sympy matrix: exact rotation entries
    where they are within ``EXACT_TOLERANCE``, translations of at most that size 0."""
    T = np.asarray(T, dtype=float)
    rows = [[exact(v) for v in T[i, :3].tolist()]
            + [sympy.Integer(0) if abs(T[i, 3]) <= EXACT_TOLERANCE else number(T[i, 3])] for i in range(3)]
    return sympy.Matrix(rows + [[0, 0, 0, 1]])


def parameter_symbol(name: str) -> Any:
    """The symbol of an expression's named constant (real)."""
    return sympy.Symbol(name, real=True)


def from_formula(formula: Sequence[Any], symbols: Mapping[str, Any]) -> Any:
    """A constant as written (:data:`kinetree.io._factors.Formula`) as a sympy expression: numbers as
    :func:`number` (of the decimal as written), ``symbols[name]`` for a named constant, ``π`` exact."""
    tag = formula[0]
    if tag == "num":
        return number(float(formula[1])) if float(formula[1]).is_integer() else sympy.Float(formula[1])
    if tag == "name":
        return symbols[formula[1]]
    if tag == "pi":
        return sympy.pi
    if tag == "neg":
        return -from_formula(formula[1], symbols)
    a, b = from_formula(formula[1], symbols), from_formula(formula[2], symbols)
    if tag == "+":
        return a + b
    if tag == "-":
        return a - b
    if tag == "*":
        return a * b
    if tag == "/":
        return a / b
    raise ModelError(f"not a constant formula: {formula!r}")  # the parser writes only the tags above
