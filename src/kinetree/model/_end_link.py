"""The default end link: the link a command or function works on when it is not told (docs/conventions.md).

**The rule**, in three steps (joints are *actuated* when they own coordinates: not fixed, not mimic; *moving*
when they are not fixed, mimic joints included):

1. *The longest actuated chain.* Its end is the first link, in ``robot.link_names`` order (depth first, file
   order among siblings), with the most actuated joints on its path from the root, ties going to the most
   moving joints. The first such link is the one the last of those joints moves: the frames fixed to it
   come after it. A robot without actuated joints: its root.
2. *A hand.* Walking down to that end from the root, the first link with two or more moving branches (child
   subtrees holding a moving joint), each carrying fewer actuated joints than the path to the link, is a
   hand: the branches are its fingers and the chain stops there. A Panda's hand carries its two prismatic
   fingers (1 and 0 actuated, one mimicking the other) below a path of 7; arms on a torso are not fingers,
   each carries at least as many joints as the path to the torso.
3. *The tool frame.* Below that link, through fixed joints only: the deepest frame with a tool word in its
   name (a word between non-letters), equally deep ones ranked by their best word in the order of
   :data:`TOOL_WORDS` — ``tcp``, ``tool``, ``flange``, ``grasp``, ``grasping``, ``eef``, ``effector``,
   ``ee``: a tool centre point before a tool flange before an end-effector frame — then the first; when
   there is none, the fixed joints are followed down while there is exactly one (a foot fixed to a shank);
   several untitled frames stop the descent.

UR5: ``wrist_3_link`` ends the chain, then ``tool0`` (z out of the flange, beside the equally deep
``ee_link``); Panda: the hand ``panda_hand``, then ``panda_hand_tcp``; a quadruped: the first leg's foot; a
humanoid with hands: the first arm's palm.
"""

from __future__ import annotations

import re
from typing import NamedTuple

from kinetree.joints import JointType
from kinetree.model._robot import Robot

__all__ = ["TOOL_WORDS", "EndLinkChoice", "default_end_link", "end_link_choice"]

#: Words that name a tool frame (step 3 of the rule), matched against the words of a link's name; between
#: equally deep frames, an earlier word wins.
TOOL_WORDS = ("tcp", "tool", "flange", "grasp", "grasping", "eef", "effector", "ee")


class EndLinkChoice(NamedTuple):
    """How :func:`default_end_link` chose: ``link`` the answer; ``chain_end`` the end of the longest
    actuated chain (step 1); ``hand`` the hand the chain stopped at (step 2), or None; ``actuated`` the
    actuated joints on ``link``'s path."""

    link: str
    chain_end: str
    hand: str | None
    actuated: int

    def reason(self) -> str:
        """Why, in a few words: ``"fixed to panda_hand, the hand on the longest actuated chain"``,
        ``"the end of the longest actuated chain"``, ``"the root (no joint is actuated)"``."""
        if self.actuated == 0:
            what, start = "the root (no joint is actuated)", self.chain_end
        elif self.hand is not None:
            what, start = "the hand on the longest actuated chain", self.hand
        else:
            what, start = "the end of the longest actuated chain", self.chain_end
        return what if self.link == start else f"fixed to {start}, {what}"


def _tool_rank(name: str) -> int | None:
    """The position in :data:`TOOL_WORDS` of the best tool word of ``name``, or None without one."""
    ranks = [TOOL_WORDS.index(w) for w in re.split(r"[^a-z]+", name.lower()) if w in TOOL_WORDS]
    return min(ranks) if ranks else None


def end_link_choice(robot: Robot) -> EndLinkChoice:
    """The default end link of ``robot`` and the steps that chose it (module docstring: the rule)."""
    n = len(robot.link_names)
    actuated, moving = [0] * n, [0] * n  # on the path from the root to each link
    for i, joint in enumerate(robot.joints):
        parent = robot.parent_indices[i]
        actuated[i + 1] = actuated[parent] + (joint.nq > 0)
        moving[i + 1] = moving[parent] + (joint.type is not JointType.FIXED)
    below = [0] * n  # the most actuated joints on a path down from each link
    moves = [False] * n  # whether a moving joint lies below each link
    for i in range(n - 2, -1, -1):  # children after parents: walk back
        joint, parent = robot.joints[i], robot.parent_indices[i]
        below[parent] = max(below[parent], below[i + 1] + (joint.nq > 0))
        moves[parent] = moves[parent] or moves[i + 1] or joint.type is not JointType.FIXED
    end = max(range(n), key=lambda k: (actuated[k], moving[k], -k))  # max keeps the first of equals anyway

    hand = None
    for k in [robot.parent_indices[i] for i in robot.path_to(robot.link_names[end])] + [end]:
        branches = [(robot.link_index(j.child), j) for j in robot.children(robot.link_names[k])]
        fingers = [below[c] + (j.nq > 0) for c, j in branches if moves[c] or j.type is not JointType.FIXED]
        if len(fingers) >= 2 and max(fingers) < actuated[k]:
            hand = k
            break

    start = end if hand is None else hand
    link = _tool_frame(robot, start)
    return EndLinkChoice(robot.link_names[link], robot.link_names[end],
                         None if hand is None else robot.link_names[hand], actuated[link])


def _tool_frame(robot: Robot, start: int) -> int:
    """Step 3 from link index ``start``: a tool-named fixed descendant, or the only fixed child, repeatedly."""
    best, best_key = None, (-1, 0)
    stack = [(start, 0)]
    while stack:  # depth first in link order: the first of equal rank is kept
        k, depth = stack.pop()
        rank = _tool_rank(robot.link_names[k])
        if rank is not None and (depth, -rank) > best_key:
            best, best_key = k, (depth, -rank)
        fixed = [robot.link_index(j.child) for j in robot.children(robot.link_names[k]) if j.type is JointType.FIXED]
        stack.extend((c, depth + 1) for c in reversed(fixed))
    if best is not None:
        return best
    link = start
    while len(joints := [j for j in robot.children(robot.link_names[link]) if j.type is JointType.FIXED]) == 1:
        link = robot.link_index(joints[0].child)
    return link


def default_end_link(robot: Robot) -> str:
    """The link a command or function uses when none is given: the end of the longest actuated chain, or the
    hand it stops at, then its tool frame (module docstring; docs/conventions.md, "The default end link").

    UR5 → ``tool0``; Panda → ``panda_hand_tcp``; ``planar_3r`` → ``gripper``.
    """
    return end_link_choice(robot).link
