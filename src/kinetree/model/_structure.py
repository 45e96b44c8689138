"""Every reason a set of joints does not make a robot: the tree, the mimic relations, what float64 can represent.

Shared by every way of building a robot (``Robot`` itself, the URDF reader's checks, the builder).
"""

from __future__ import annotations

from typing import Sequence

from kinetree.joints import Joint
from kinetree.model._reach import reach_problems, spans
from kinetree.model._topology import TreeProblem, TreeProblemKind, mimic_problems, tree_topology

__all__ = ["mimic_type_problems", "structure_problems"]


def structure_problems(link_names: Sequence[str], joints: Sequence[Joint], *, reach: bool = True
                       ) -> list[TreeProblem]:
    """Every reason ``joints`` do not join ``link_names`` into one tree with well-formed mimics and, with
    ``reach``, what float64 can represent (``kinetree.model._reach``; checked once the tree and the mimics are
    sound)."""
    topology, problems = tree_topology(list(link_names), [(j.name, j.parent, j.child) for j in joints])
    problems += mimic_type_problems(joints)
    if topology is None or problems or not reach:
        return problems
    return reach_problems(spans(joints), topology.root)


def mimic_type_problems(joints: Sequence[Joint]) -> list[TreeProblem]:
    """Mimics of joints that do not exist, loops, and leaders of a type without one coordinate."""
    leaders = {j.name: j.mimic.joint for j in joints if j.mimic is not None}
    problems = mimic_problems([j.name for j in joints], leaders)
    by_name = {j.name: j for j in joints}
    for follower, leader in leaders.items():
        if leader in by_name and not by_name[leader].type.can_mimic:
            problems.append(TreeProblem(
                TreeProblemKind.UNMIMICKABLE_LEADER,
                f"joint {follower!r} mimics joint {leader!r} of type {by_name[leader].type.value!r}; "
                "a leader must be revolute, continuous or prismatic", joint=follower))
    return problems
