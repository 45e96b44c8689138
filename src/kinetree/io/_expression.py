"""Lecture-style transform expressions: ``Rz(θ1) Tz(−L) Rx(θ2) …`` ⇄ serial robots.

Reading: :mod:`kinetree.io._expression_parse`; writing: :mod:`kinetree.io._expression_write`. The
factors and their folding into a robot: :mod:`kinetree.io._factors` (docs/conventions.md).
"""

from __future__ import annotations

from kinetree.io._expression_parse import ExpressionError, SourceExpression, parse_expression, robot_from_expression
from kinetree.io._expression_write import expression_of, format_expression

__all__ = ["ExpressionError", "SourceExpression", "expression_of", "format_expression", "parse_expression",
           "robot_from_expression"]
