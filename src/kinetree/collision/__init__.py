"""Collision checking: ``Checker(robot, srdf=..., scene=...)`` says whether the robot hits itself or the
scene at ``q`` (one configuration or a batch), which pairs, and how far it is from contact; exact
against the URDF's ``<collision>`` geometry (coal's narrow phase behind a bounding-sphere test).
``Scene`` holds the obstacles (``Scene.from_moveit`` reads a MoveIt planning scene), ``read_srdf`` an
SRDF's disabled pairs and ``write_srdf`` one for any robot; ``PlanarChecker`` a planar chain among
polygons. Needs coal (shapely for planar chains): ``pip install "kinetree[collision]"``."""

from typing import TYPE_CHECKING

from kinetree._lazy import lazy_exports

__all__ = ["Checker", "DisabledPair", "MeshError", "PlanarChecker", "SRDFError", "Scene", "SceneError", "Shape",
           "Srdf", "parse_srdf_string", "read_srdf", "robot_shapes", "write_srdf"]

_LAZY = {
    "Checker": "kinetree.collision._checker",
    "PlanarChecker": "kinetree.collision._planar",
    "write_srdf": "kinetree.collision._srdf_write",
    "Scene": "kinetree.collision._scene",
    "SceneError": "kinetree.collision._scene",
    "Shape": "kinetree.collision._shapes",
    "MeshError": "kinetree.collision._shapes",
    "robot_shapes": "kinetree.collision._shapes",
    "Srdf": "kinetree.collision._srdf",
    "SRDFError": "kinetree.collision._srdf",
    "DisabledPair": "kinetree.collision._srdf",
    "read_srdf": "kinetree.collision._srdf",
    "parse_srdf_string": "kinetree.collision._srdf",
}

if TYPE_CHECKING:
    from kinetree.collision._checker import Checker
    from kinetree.collision._planar import PlanarChecker
    from kinetree.collision._scene import Scene, SceneError
    from kinetree.collision._shapes import MeshError, Shape, robot_shapes
    from kinetree.collision._srdf import DisabledPair, Srdf, SRDFError, parse_srdf_string, read_srdf
    from kinetree.collision._srdf_write import write_srdf

__getattr__, __dir__ = lazy_exports(__name__, _LAZY)
