"""Tree structure checks shared by every way of building a robot (URDF, builder, expressions).

Pure Python over names only, so that a reader can attach ``file:line`` to each problem it reports.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

from kinetree._errors import close_names, did_you_mean

__all__ = ["SUGGESTED_NAMES", "Topology", "TreeProblem", "TreeProblemKind", "mimic_problems", "tree_topology"]

#: The most distinct misspelt names one check suggests close names for ("did you mean …?"): each suggestion
#: compares the name with every valid one, so a file with thousands of broken names would take quadratic time.
SUGGESTED_NAMES = 20


def _suggester(valid: Sequence[str]) -> Callable[[str, str], str]:
    """``did_you_mean(name, valid)`` without the name ``besides`` (a joint's own name is no leader for it,
    its child no parent), for the first :data:`SUGGESTED_NAMES` distinct names asked, then ``""``."""
    said: dict[str, tuple[str, ...]] = {}

    def suggest(name: str, besides: str) -> str:
        if name not in said:
            said[name] = close_names(name, valid, 4) if len(said) < SUGGESTED_NAMES else ()
        return did_you_mean(name, [c for c in said[name] if c != besides][:3])

    return suggest


class TreeProblemKind(enum.Enum):
    """What is wrong, one member per check: locate and test a problem by its kind, never by its message."""

    DUPLICATE_LINK = "duplicate_link"  # a link name given twice; ``link`` names it (once per repeat)
    DUPLICATE_JOINT = "duplicate_joint"  # a joint name given twice; ``joint`` names it (once per repeat)
    MISSING_PARENT_LINK = "missing_parent_link"  # ``joint``'s parent link does not exist
    MISSING_CHILD_LINK = "missing_child_link"  # ``joint``'s child link does not exist
    SAME_PARENT_AND_CHILD = "same_parent_and_child"  # ``joint`` joins a link to itself
    TWO_PARENTS = "two_parents"  # ``joint`` is a second joint with the same child link
    CYCLE = "cycle"  # joints form a cycle; ``joint`` is the one the message starts from
    MULTIPLE_ROOTS = "multiple_roots"  # more than one link is no joint's child; ``link`` is the second
    NO_LINKS = "no_links"  # the robot has no links (neither ``joint`` nor ``link`` is set)
    MISSING_MIMIC_LEADER = "missing_mimic_leader"  # ``joint`` mimics a joint that does not exist
    MIMIC_LOOP = "mimic_loop"  # mimic relations form a loop; ``joint`` is the one the message starts from
    UNMIMICKABLE_LEADER = "unmimickable_leader"  # ``joint`` mimics a joint of a type without one coordinate
    MIMIC_NOT_REPRESENTABLE = "mimic_not_representable"  # ``joint``'s composed mimic overflows (model/_reach.py)
    OUT_OF_REACH = "out_of_reach"  # ``joint``'s origin takes its child beyond what float64 can represent
    MOTION_OUT_OF_REACH = "motion_out_of_reach"  # the same, by the motion over its limits (more than its origin)


@dataclass(frozen=True)
class TreeProblem:
    """One structural problem: its ``kind``, a message for people, and the element to blame.

    ``joint`` or ``link`` names that element (see :class:`TreeProblemKind` for which one each kind sets).
    """

    kind: TreeProblemKind
    message: str
    joint: str | None = None
    link: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.kind, TreeProblemKind):
            raise TypeError(f"TreeProblem kind must be a TreeProblemKind, got {self.kind!r}; kinds are: "
                            + ", ".join(k.name for k in TreeProblemKind))


@dataclass(frozen=True)
class Topology:
    """A valid tree: links in depth-first order from the root, joints ordered parent before child."""

    root: str
    link_order: tuple[str, ...]
    joint_order: tuple[int, ...]  # indices into the input joints, parent joints first


def tree_topology(
    link_names: Sequence[str], joints: Sequence[tuple[str, str, str]]
) -> tuple[Topology | None, list[TreeProblem]]:
    """Check that ``joints`` (name, parent, child) join ``link_names`` into one tree.

    Returns the topology (None when there are problems) and every problem found.
    """
    problems: list[TreeProblem] = []
    links = set(link_names)
    unique = link_names
    if len(links) != len(link_names):
        seen: set[str] = set()
        for link in link_names:
            if link in seen:
                problems.append(TreeProblem(TreeProblemKind.DUPLICATE_LINK, f"duplicate link name {link!r}",
                                            link=link))
            seen.add(link)
        unique = list(dict.fromkeys(link_names))
    joint_seen: set[str] = set()
    parent_of: dict[str, int] = {}
    # a joint whose parent is misspelt still names its child: that link is no root of its own; and a joint
    # whose child is misspelt (or is its parent, or has a parent already) leaves some link without the
    # parent it was meant to have
    claimed: set[str] = set()
    unclaimed = 0
    suggest = _suggester(unique)
    child_links: dict[str, list[str]] = {}  # parent link -> its children, in joint order
    for i, (name, parent, child) in enumerate(joints):
        if name in joint_seen:
            problems.append(TreeProblem(TreeProblemKind.DUPLICATE_JOINT, f"duplicate joint name {name!r}",
                                        joint=name))
        joint_seen.add(name)
        if parent not in links or child not in links:
            for kind, role, link in ((TreeProblemKind.MISSING_PARENT_LINK, "parent", parent),
                                     (TreeProblemKind.MISSING_CHILD_LINK, "child", child)):
                if link not in links:
                    problems.append(TreeProblem(
                        kind, f"joint {name!r} names {role} link {link!r}, which does not exist"
                        + suggest(link, child if role == "parent" else parent), joint=name))
            if child in links:
                claimed.add(child)
            else:
                unclaimed += 1
            continue
        if parent == child:
            problems.append(TreeProblem(TreeProblemKind.SAME_PARENT_AND_CHILD,
                                        f"joint {name!r} joins link {parent!r} to itself", joint=name))
            unclaimed += 1
            continue
        if child in parent_of:
            first = joints[parent_of[child]][0]
            problems.append(TreeProblem(
                TreeProblemKind.TWO_PARENTS, f"link {child!r} has two parents: joint {first!r} and joint {name!r}",
                joint=name))
            unclaimed += 1  # the child it was meant to have may be a root now
            continue
        parent_of[child] = i
        if parent in child_links:
            child_links[parent].append(child)
        else:
            child_links[parent] = [child]

    roots = [link for link in unique if link not in parent_of]
    reached: set[str] = set()
    link_order: list[str] = []
    for root in roots:  # depth first, children in joint order; the order of the first root is kept
        order = link_order if root is roots[0] else []
        stack = [root]
        while stack:
            link = stack.pop()
            order.append(link)
            kids = child_links.get(link)
            if kids:
                stack.extend(reversed(kids))
        reached.update(order)
    in_cycle: set[str] = set()
    for link in (unique if len(reached) < len(links) else ()):  # every unreached link lies on or under a cycle
        if link in reached or link in in_cycle or link not in parent_of:
            continue
        path = [link]  # every unreached link has a parent; walking up must come back round
        on_path = {link}
        while (up := joints[parent_of[path[-1]]][1]) not in on_path and up not in in_cycle:
            path.append(up)
            on_path.add(up)
        in_cycle.update(path)
        if up not in on_path:
            continue  # this branch hangs off a cycle that is already reported
        loop = path[path.index(up):]
        names = [joints[parent_of[x]][0] for x in reversed(loop)]
        problems.append(TreeProblem(
            TreeProblemKind.CYCLE, "joints form a cycle: " + " -> ".join(repr(j) for j in names), joint=names[0]))
    # Only the roots no broken joint explains: with a parent typo ('bsae') the root cause is reported, not
    # "more than one root link" as well; extra roots as many as joints without a valid child may be theirs.
    true_roots = [link for link in roots if link not in claimed]
    if len(true_roots) - 1 > unclaimed:
        problems.append(TreeProblem(
            TreeProblemKind.MULTIPLE_ROOTS, f"more than one root link: {', '.join(repr(r) for r in true_roots)}; "
            "every link but one must be the child of a joint", link=true_roots[1]))
    if not link_names:
        problems.append(TreeProblem(TreeProblemKind.NO_LINKS, "the robot has no links"))
    # links but no root: every link has a parent, so walking up from any comes back round, a cycle (reported)
    if problems:
        return None, problems
    joint_order = tuple(parent_of[link] for link in link_order[1:])
    return Topology(root=roots[0], link_order=tuple(link_order), joint_order=joint_order), []


def mimic_problems(joint_names: Sequence[str], leader_of: Mapping[str, str]) -> list[TreeProblem]:
    """Check mimic relations ``follower -> leader``: leaders must exist and chains must not loop."""
    problems: list[TreeProblem] = []
    known = set(joint_names)
    suggest = _suggester(joint_names)
    for follower, leader in leader_of.items():
        if leader not in known:
            problems.append(TreeProblem(
                TreeProblemKind.MISSING_MIMIC_LEADER,
                f"joint {follower!r} mimics joint {leader!r}, which does not exist" + suggest(leader, follower),
                joint=follower))
    done: set[str] = set()
    for start in leader_of:
        path: list[str] = []
        on_path: set[str] = set()
        node = start
        while node in leader_of and leader_of[node] in known and node not in done and node not in on_path:
            path.append(node)
            on_path.add(node)
            node = leader_of[node]
        if node in on_path:  # walked back onto this walk: a loop (each loop is found once)
            loop = path[path.index(node):] + [node]
            problems.append(TreeProblem(
                TreeProblemKind.MIMIC_LOOP, "mimic joints form a loop: " + " -> ".join(repr(j) for j in loop),
                joint=loop[0]))
        done.update(path)
    return problems
