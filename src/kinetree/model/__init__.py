"""The kinematic model: an immutable tree of links and joints in topological order."""

from kinetree.engine import KinematicArrays
from kinetree.model._robot import JointCoordinates, Robot, structure_problems
from kinetree.model._topology import TreeProblem, TreeProblemKind

__all__ = [
    "JointCoordinates",
    "KinematicArrays",
    "Robot",
    "TreeProblem",
    "TreeProblemKind",
    "structure_problems",
]
