"""The joint graph of a mechanism: links are vertices, joints edges (a multigraph); pure Python over names.

A spanning tree grown breadth-first from the ground gives the independent loops (a cycle basis): each joint
not in the tree closes exactly one loop, so there are N − L + 1 loops for a connected mechanism.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Mapping, Sequence

__all__ = ["JointGraph", "degree_two_chains", "joint_graph", "reachable"]


@dataclass(frozen=True)
class JointGraph:
    """A spanning tree from ``root`` and the loops it leaves.

    ``path[link]`` is the tree path from the root: ``(joint index, sign)`` pairs, sign +1 when the path runs
    from ``between[0]`` to ``between[1]`` (the joint's own direction), −1 otherwise; so the twist of the link
    is ``V_link = Σ sign · S_j q̇_j`` over its path. ``chords`` are the joints outside the tree, one per loop.
    """

    root: str
    path: dict[str, tuple[tuple[int, int], ...]]
    chords: tuple[int, ...]

    def loop(self, chord: int, between: tuple[str, str]) -> dict[int, int]:
        """Signed joints of the loop that ``chord`` (joining ``between = (a, b)``) closes: ``V_a + S_chord q̇ − V_b = 0``.

        Returns ``{joint index: ±1}``; joints on the common part of the two tree paths cancel out.
        """
        signs: dict[int, int] = {chord: 1}
        for link, side in ((between[0], 1), (between[1], -1)):
            for joint, sign in self.path[link]:
                signs[joint] = signs.get(joint, 0) + side * sign
        return {j: s for j, s in signs.items() if s}


def joint_graph(root: str, links: Sequence[str], between: Sequence[tuple[str, str]]) -> JointGraph:
    """Grow the spanning tree breadth-first from ``root``, trying joints in file order (deterministic)."""
    incident: dict[str, list[int]] = {link: [] for link in links}
    for j, (a, b) in enumerate(between):
        incident[a].append(j)
        incident[b].append(j)
    path: dict[str, tuple[tuple[int, int], ...]] = {root: ()}
    tree: set[int] = set()
    queue = deque([root])
    while queue:
        link = queue.popleft()
        for j in incident[link]:
            a, b = between[j]
            other, sign = (b, 1) if a == link else (a, -1)
            if other not in path:
                path[other] = path[link] + ((j, sign),)
                tree.add(j)
                queue.append(other)
    chords = tuple(j for j in range(len(between)) if j not in tree)
    return JointGraph(root, path, chords)


def reachable(start: Sequence[str], edges: Sequence[tuple[str, str]]) -> set[str]:
    """Every link connected to one of ``start`` through ``edges`` (undirected)."""
    neighbours: dict[str, list[str]] = {}
    for a, b in edges:
        neighbours.setdefault(a, []).append(b)
        neighbours.setdefault(b, []).append(a)
    seen = set(start)
    stack = list(start)
    while stack:
        for other in neighbours.get(stack.pop(), []):
            if other not in seen:
                seen.add(other)
                stack.append(other)
    return seen


def degree_two_chains(between: Sequence[tuple[str, str]], ground: Sequence[str]) -> list[tuple[list[str], list[int]]]:
    """Every "leg": a path of non-ground links of degree 2 (exactly two joints), with its bounding joints.

    Returns ``(links, joints)`` with ``len(joints) == len(links) + 1``: ``joints[0]`` and ``joints[-1]`` are
    the end joints, the others join consecutive links of the leg. Every contiguous sub-path of a maximal
    chain is listed, shortest first (an S–S coupler inside an R–S–S–R loop is a leg of its own).
    """
    incident: dict[str, list[int]] = {}
    for j, (a, b) in enumerate(between):
        incident.setdefault(a, []).append(j)
        incident.setdefault(b, []).append(j)
    grounded = set(ground)
    inner = {link for link, js in incident.items() if len(js) == 2 and link not in grounded}
    chains: list[tuple[list[str], list[int]]] = []
    done: set[str] = set()
    for start in sorted(inner):
        if start in done:
            continue
        links, joints = _walk(start, inner, incident, between)
        done.update(links)
        chains.append((links, joints))
    legs: list[tuple[list[str], list[int]]] = []
    for links, joints in chains:
        for size in range(1, len(links) + 1):
            for first in range(len(links) - size + 1):
                legs.append((links[first:first + size], joints[first:first + size + 1]))
    legs.sort(key=lambda leg: len(leg[0]))
    return legs


def _walk(start: str, inner: set[str], incident: Mapping[str, list[int]], between: Sequence[tuple[str, str]]
          ) -> tuple[list[str], list[int]]:
    """The maximal chain through ``start``: links in order and the len + 1 joints around them."""
    def other_end(link: str, joint: int) -> str:
        a, b = between[joint]
        return b if a == link else a

    links, joints = [start], [incident[start][0], incident[start][1]]
    for end in (0, 1):  # extend backwards from joints[0], then forwards from joints[-1]
        link = start
        while True:
            joint = joints[0] if end == 0 else joints[-1]
            nxt = other_end(link, joint)
            if nxt not in inner or nxt in links:
                break
            step = next(j for j in incident[nxt] if j != joint)
            if end == 0:
                links.insert(0, nxt)
                joints.insert(0, step)
            else:
                links.append(nxt)
                joints.append(step)
            link = nxt
    return links, joints
