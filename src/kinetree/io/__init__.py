"""Reading robot descriptions: ``kinetree.io.urdf`` (typed URDF data) and its conversion to a ``Robot``.

A thin, lazy re-export: importing ``kinetree.io`` loads neither lxml nor numpy until a name is used.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from kinetree._lazy import lazy_exports

__all__ = [
    "box",
    "check_urdf",
    "check_urdf_string",
    "cylinder",
    "DHError",
    "DHRow",
    "expand_xacro",
    "expression_of",
    "ExpressionError",
    "load_dh",
    "mesh",
    "parse_urdf_string",
    "read_urdf",
    "resolve_mesh_path",
    "robot_from_dh",
    "robot_from_expression",
    "robot_from_urdf",
    "RobotBuilder",
    "Shape",
    "sphere",
    "urdf_to_string",
    "write_urdf",
    "XacroError",
]

_LAZY = {
    "ExpressionError": "kinetree.io._expression",
    "expression_of": "kinetree.io._expression",
    "robot_from_expression": "kinetree.io._expression",
    "DHError": "kinetree.io._dh",
    "DHRow": "kinetree.io._dh",
    "load_dh": "kinetree.io._dh",
    "robot_from_dh": "kinetree.io._dh",
    "RobotBuilder": "kinetree.io._builder",
    "XacroError": "kinetree.io._xacro",
    "expand_xacro": "kinetree.io._xacro",
    "Shape": "kinetree.io._builder",
    "box": "kinetree.io._builder",
    "cylinder": "kinetree.io._builder",
    "mesh": "kinetree.io._builder",
    "sphere": "kinetree.io._builder",
    "check_urdf": "kinetree.io.urdf",
    "check_urdf_string": "kinetree.io.urdf",
    "parse_urdf_string": "kinetree.io.urdf",
    "read_urdf": "kinetree.io.urdf",
    "resolve_mesh_path": "kinetree.io.urdf",
    "robot_from_urdf": "kinetree.io._robot_from_urdf",
    "urdf_to_string": "kinetree.io.urdf",
    "write_urdf": "kinetree.io.urdf",
}

if TYPE_CHECKING:
    from kinetree.io._expression import ExpressionError, expression_of, robot_from_expression
    from kinetree.io._dh import DHError, DHRow, load_dh, robot_from_dh
    from kinetree.io._xacro import XacroError, expand_xacro
    from kinetree.io._builder import RobotBuilder, Shape, box, cylinder, mesh, sphere
    from kinetree.io._robot_from_urdf import robot_from_urdf
    from kinetree.io.urdf import check_urdf, check_urdf_string, parse_urdf_string, read_urdf, resolve_mesh_path
    from kinetree.io.urdf import urdf_to_string, write_urdf


__getattr__, __dir__ = lazy_exports(__name__, _LAZY)
