"""RRT-Connect (Kuffner & LaValle 2000) and RRT with goal bias, over a :class:`Space` with a :class:`Validity`.

A tree is its states ``(k, n)`` and each state's parent; a new state is the nearest one moved towards a sample
by at most ``range`` (Euclidean over the planned coordinates, continuous joints the short way round), kept when
it and the edge to it are valid. RRT-Connect grows the two trees in turn, each extension followed by the other
tree greedily connecting to the new state; RRT grows one tree from the start and tries the goal directly when
it is within ``range``. The search stops at a path, after ``max_iterations`` extensions, or at ``deadline``.
"""

from __future__ import annotations

import time

import numpy as np

from kinetree.planning._validity import Validity

__all__ = ["Tree", "rrt", "rrt_connect"]

TRAPPED, ADVANCED, REACHED = 0, 1, 2


class Tree:
    """States and parents; ``r`` the radius known free about the root (the start's or goal's clearance)."""

    def __init__(self, root: np.ndarray, r: float) -> None:
        self.states = np.empty((64, len(root)))
        self.states[0] = root
        self.parent = np.full(64, -1, dtype=np.int64)
        self.size, self.r = 1, r
        self.root_is_start = True

    def add(self, x: np.ndarray, parent: int) -> int:
        if self.size == len(self.states):
            self.states = np.concatenate([self.states, np.empty_like(self.states)])
            self.parent = np.concatenate([self.parent, np.full(len(self.parent), -1, dtype=np.int64)])
        self.states[self.size], self.parent[self.size] = x, parent
        self.size += 1
        return self.size - 1

    def nearest(self, validity: Validity, x: np.ndarray) -> int:
        d = validity.space.delta(self.states[: self.size], x)
        return int(np.argmin(np.einsum("ij,ij->i", d, d)))

    def path_to(self, i: int) -> np.ndarray:
        """``(k, n)`` the states from the root to state ``i``."""
        out = []
        while i >= 0:
            out.append(self.states[i])
            i = int(self.parent[i])
        return np.array(out[::-1])


def _radius(tree: Tree, i: int) -> float:
    return tree.r if i == 0 else 0.0


def _towards(tree: Tree, x: np.ndarray, validity: Validity) -> tuple[int, np.ndarray, np.ndarray, float]:
    """The state of ``tree`` nearest ``x``: ``(its index, it, the step to x, the step's length)``."""
    near = tree.nearest(validity, x)
    a = tree.states[near]
    d = validity.space.delta(a, x)
    return near, a, d, float(np.linalg.norm(d))


def extend(tree: Tree, x: np.ndarray, validity: Validity, range_: float) -> tuple[int, int]:
    """Move ``tree`` towards ``x`` by one step: ``(TRAPPED | ADVANCED | REACHED, the new state's index)``."""
    near, a, d, length = _towards(tree, x, validity)
    if length == 0.0:
        return REACHED, near
    if length <= range_:
        new, status = a + d, REACHED
    else:
        new, status = a + d * (range_ / length), ADVANCED
    if not validity.edge(a, new, _radius(tree, near), 0.0):
        return TRAPPED, -1
    return status, tree.add(new, near)


def connect(tree: Tree, x: np.ndarray, validity: Validity, range_: float, r_x: float) -> tuple[int, int]:
    """Extend ``tree`` towards ``x`` (a state of the other tree, free within ``r_x``) until it reaches it or
    is trapped."""
    while True:
        near, a, d, length = _towards(tree, x, validity)
        if length == 0.0:
            return REACHED, near
        if length <= range_:
            if not validity.edge(a, a + d, _radius(tree, near), r_x):
                return TRAPPED, -1
            return REACHED, tree.add(a + d, near)
        status, i = extend(tree, x, validity, range_)
        if status != ADVANCED:
            return status, i


def rrt_connect(validity: Validity, start: np.ndarray, goal: np.ndarray, rng: np.random.Generator, range_: float,
                max_iterations: int, deadline: float, r_start: float, r_goal: float) -> tuple[np.ndarray | None, int]:
    """``(path (k, n) from start to goal or None, iterations)``."""
    a, b = Tree(start, r_start), Tree(goal, r_goal)
    a.root_is_start, b.root_is_start = True, False
    if np.linalg.norm(validity.space.delta(start, goal)) <= range_ and validity.edge(start, goal, r_start, r_goal):
        return np.array([start, goal]), 0
    for it in range(1, max_iterations + 1):
        if time.perf_counter() > deadline:
            return None, it - 1
        x = validity.space.sample(rng, 1)[0]
        status, i = extend(a, x, validity, range_)
        if status != TRAPPED:
            new = a.states[i]  # checked free already (a root: within its radius)
            status_b, j = connect(b, new, validity, range_, _radius(a, i))
            if status_b == REACHED:  # b's state j is a's state i: root of a … i, then j … root of b
                path = np.concatenate([a.path_to(i), b.path_to(j)[::-1][1:]])
                return (path if a.root_is_start else path[::-1]), it
        a, b = b, a
    return None, max_iterations


def rrt(validity: Validity, start: np.ndarray, goal: np.ndarray, rng: np.random.Generator, range_: float,
        max_iterations: int, deadline: float, r_start: float, r_goal: float, goal_bias: float) -> tuple[np.ndarray | None, int]:
    """``(path (k, n) from start to goal or None, iterations)``: one tree, a sample is the goal with
    probability ``goal_bias``."""
    tree = Tree(start, r_start)
    for it in range(1, max_iterations + 1):
        if time.perf_counter() > deadline:
            return None, it - 1
        x = goal if rng.random() < goal_bias else validity.space.sample(rng, 1)[0]
        status, i = extend(tree, x, validity, range_)
        if status == TRAPPED:
            continue
        new = tree.states[i]
        if float(np.linalg.norm(validity.space.delta(new, goal))) <= range_ and validity.edge(new, goal, 0.0, r_goal):
            return np.concatenate([tree.path_to(i), goal[None]]) if not np.array_equal(new, goal) else tree.path_to(i), it
    return None, max_iterations
