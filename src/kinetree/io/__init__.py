"""Reading and writing robot descriptions: ``kinetree.io.urdf`` (typed URDF data), the builder, expressions,
DH tables, xacro. Robots are made with ``kinetree.load`` or ``Robot.from_urdf / from_expression / from_dh``.

A thin, lazy re-export: importing ``kinetree.io`` loads neither lxml nor numpy until a name is used.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from kinetree._lazy import lazy_exports

__all__ = [
    "DHError",
    "DHRow",
    "ExpressionError",
    "RobotBuilder",
    "Shape",
    "SourceExpression",
    "XacroError",
    "box",
    "check_urdf",
    "check_urdf_string",
    "cylinder",
    "expand_xacro",
    "expression_of",
    "mesh",
    "parse_urdf_string",
    "read_urdf",
    "resolve_mesh_path",
    "sphere",
    "urdf_to_string",
    "write_urdf",
]

_LAZY = {
    "ExpressionError": "kinetree.io._expression",
    "expression_of": "kinetree.io._expression",
    "DHError": "kinetree.io._dh",
    "DHRow": "kinetree.io._dh",
    "RobotBuilder": "kinetree.io._builder",
    "XacroError": "kinetree.io._xacro",
    "expand_xacro": "kinetree.io._xacro",
    "Shape": "kinetree.io._builder",
    "SourceExpression": "kinetree.io._expression",
    "box": "kinetree.io._builder",
    "cylinder": "kinetree.io._builder",
    "mesh": "kinetree.io._builder",
    "sphere": "kinetree.io._builder",
    "check_urdf": "kinetree.io.urdf",
    "check_urdf_string": "kinetree.io.urdf",
    "parse_urdf_string": "kinetree.io.urdf",
    "read_urdf": "kinetree.io.urdf",
    "resolve_mesh_path": "kinetree.io.urdf",
    "urdf_to_string": "kinetree.io.urdf",
    "write_urdf": "kinetree.io.urdf",
}

if TYPE_CHECKING:
    from kinetree.io._builder import RobotBuilder, Shape, box, cylinder, mesh, sphere
    from kinetree.io._dh import DHError, DHRow
    from kinetree.io._expression import ExpressionError, SourceExpression, expression_of
    from kinetree.io._xacro import XacroError, expand_xacro
    from kinetree.io.urdf import (
        check_urdf,
        check_urdf_string,
        parse_urdf_string,
        read_urdf,
        resolve_mesh_path,
        urdf_to_string,
        write_urdf,
    )


__getattr__, __dir__ = lazy_exports(__name__, _LAZY)
