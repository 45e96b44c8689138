"""The kinematic model: an immutable tree of links and joints in topological order; its default end link."""

from kinetree.engine import KinematicArrays
from kinetree.model._coordinates import JointCoordinates
from kinetree.model._end_link import EndLinkChoice, default_end_link, end_link_choice
from kinetree.model._robot import Robot
from kinetree.model._structure import structure_problems
from kinetree.model._topology import TreeProblem, TreeProblemKind

__all__ = [
    "EndLinkChoice",
    "JointCoordinates",
    "KinematicArrays",
    "Robot",
    "TreeProblem",
    "TreeProblemKind",
    "default_end_link",
    "end_link_choice",
    "structure_problems",
]
