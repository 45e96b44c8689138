"""Writing an SRDF's disabled pairs for any robot, as MoveIt's setup assistant does (``kinetree srdf``).

Over every pair of links that both have collision geometry:

- ``Adjacent``: a link and the nearest link with geometry above it in the tree (links without geometry in
  between are passed through, as MoveIt does);
- ``Default``: in collision at the neutral configuration;
- ``Always``: in collision in at least ``always`` (95 %) of ``samples`` random in-limit configurations;
- ``Never``: in collision in none of them.

The samples are drawn by ``robot.random_configuration`` from ``numpy.random.default_rng(seed)``, and the file
says how many and the seed, so that it can be made again. A pair left out by ``Never`` was free in every
sample, not proven free: more samples make it more certain.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Sequence
from xml.sax.saxutils import quoteattr

import numpy as np

from kinetree.collision._checker import Checker, _rebuild
from kinetree.collision._compiled import run_hits
from kinetree.collision._shapes import robot_shapes

if TYPE_CHECKING:
    from kinetree.model import Robot

__all__ = ["DEFAULT_SAMPLES", "write_srdf"]

DEFAULT_SAMPLES = 10_000
ALWAYS = 0.95


def _adjacent(robot: Robot, with_geometry: set[str]) -> set[frozenset[str]]:
    pairs = set()
    for link in robot.link_names:
        if link not in with_geometry:
            continue
        joint = robot.parent_joint(link)
        while joint is not None and joint.parent not in with_geometry:
            joint = robot.parent_joint(joint.parent)
        if joint is not None:
            pairs.add(frozenset((joint.parent, link)))
    return pairs


def write_srdf(robot: Robot, *, samples: int = DEFAULT_SAMPLES, seed: int = 0, always: float = ALWAYS,
               package_roots: Sequence[str | os.PathLike[str]] = (), meshes: str = "error") -> str:
    """The text of an SRDF whose ``<disable_collisions>`` pairs are those of the module docstring."""
    if samples < 1:
        raise ValueError(f"samples must be ≥ 1, got {samples}")
    if not 0.0 < always <= 1.0:
        raise ValueError(f"always must be in (0, 1], got {always}")
    shapes = robot_shapes(robot, package_roots=package_roots, meshes=meshes)
    order = {name: i for i, name in enumerate(robot.link_names)}
    shape_pairs = [(i, j) for i in range(len(shapes)) for j in range(i + 1, len(shapes))
                   if shapes[i].owner != shapes[j].owner]
    checker = _rebuild(robot, shapes, (), np.array(shape_pairs, dtype=np.int64).reshape(-1, 2), 0.0, "exact", None)
    link_pair = [tuple(sorted((shapes[i].owner, shapes[j].owner), key=order.__getitem__)) for i, j in shape_pairs]
    keys = sorted(set(link_pair), key=lambda p: (order[p[0]], order[p[1]]))
    position = {key: k for k, key in enumerate(keys)}
    group = np.array([position[p] for p in link_pair], dtype=np.int64)
    members = [np.flatnonzero(group == k) for k in range(len(keys))]  # each link pair's shape pairs

    def per_link_pair(hit: np.ndarray) -> np.ndarray:  # (B, n_shape_pairs) → (B, n_link_pairs): any shape pair
        return np.stack([hit[:, m].any(axis=1) for m in members], axis=1)

    reasons: dict[tuple[str, ...], str] = {}  # (link, link), sorted
    adjacent = _adjacent(robot, {s.owner for s in shapes})
    for key in keys:
        if frozenset(key) in adjacent:
            reasons[key] = "Adjacent"
    if keys:
        default = per_link_pair(_hits(checker, robot.neutral_configuration()[None]))[0]
        Q = robot.random_configuration(np.random.default_rng(seed), (samples,))
        fraction = per_link_pair(_hits(checker, Q)).mean(axis=0)
        for k, key in enumerate(keys):
            if key in reasons:
                continue
            if default[k]:
                reasons[key] = "Default"
            elif fraction[k] >= always:
                reasons[key] = "Always"
            elif fraction[k] == 0.0:
                reasons[key] = "Never"
    counts = {r: sum(1 for v in reasons.values() if v == r) for r in ("Adjacent", "Default", "Always", "Never")}
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f"<!-- Written by kinetree srdf: {samples} random in-limit configurations, seed {seed} "
             f"(numpy.random.default_rng); Adjacent: the nearest link with geometry above; Default: in collision "
             f"at the neutral configuration; Always: in collision in ≥ {always:.0%} of the samples; Never: in "
             f"none. {len(keys)} link pairs with geometry, {len(reasons)} disabled: "
             + ", ".join(f"{n} {r}" for r, n in counts.items()) + ". -->",
             f"<robot name={quoteattr(robot.name)}>"]
    for reason in ("Adjacent", "Default", "Always", "Never"):
        for key in keys:
            if reasons.get(key) == reason:
                lines.append(f"  <disable_collisions link1={quoteattr(key[0])} link2={quoteattr(key[1])} "
                             f"reason={quoteattr(reason)}/>")
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def _hits(checker: Checker, q: np.ndarray) -> np.ndarray:
    """``(B, n_pairs)`` bool: every pair's answer at each configuration of ``q (B, nq)``."""
    model = checker._compiled()
    if model is not None:
        return run_hits(model, checker.robot.fk(q), len(checker.pairs))
    return _hits_python(checker, q)


def _hits_python(checker: Checker, q: np.ndarray) -> np.ndarray:
    """As :func:`_hits`, pair by pair through coal's Python bindings."""
    coal, objects = checker._coal()
    T, _ = checker._poses(q)
    out = np.zeros((len(q), len(checker.pairs)), dtype=bool)
    candidates = checker._candidates(T)
    for b, p in zip(*np.nonzero(candidates)):
        i, j = (int(x) for x in checker.pairs[p])
        out[b, p] = checker._collide(coal, objects, T[b], i, j)
    return out
