"""The kinematic model: an immutable tree of links and joints in topological order."""

from kinetree.engine import KinematicArrays
from kinetree.model._robot import JointCoordinates, Robot, structure_problems
from kinetree.model._topology import Topology, TreeProblem, TreeProblemKind, mimic_problems, tree_topology

__all__ = [
    "JointCoordinates",
    "KinematicArrays",
    "Robot",
    "Topology",
    "TreeProblem",
    "TreeProblemKind",
    "mimic_problems",
    "structure_problems",
    "tree_topology",
]
