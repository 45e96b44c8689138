"""From configuration space to task space: the chosen link's pose, the plane a planar robot moves in.

**Planar rule.** The motion of ``link`` is planar when every moving joint on its path from the root
(revolute, continuous, prismatic, planar; mimic joints included) keeps it in one plane: in the root frame
(evaluated at the neutral configuration) all revolute/continuous axes and planar-joint normals are parallel
to one unit normal n, and all prismatic directions are perpendicular to it. Rotations about n keep n and
translations keep every direction, so this holds in every configuration. A chain of prismatic joints only is
planar when their directions span at most a plane. A floating joint makes the motion spatial. Then every
position p of the link satisfies ``n·p = offset``; in-plane coordinates are ``(e1·p, e2·p)`` with
``(e1, e2) = planar_basis(n)`` and n signed so that its largest component is positive (a robot turning about
−z is drawn in the x–y plane like one turning about +z). The bundled ``planar_3r`` and every
``PlanarChain.robot()`` move in the plane z = 0 with (e1, e2) = (x, y).
"""

from __future__ import annotations

import math

from typing import Any, Iterator, NamedTuple

import numpy as np

from kinetree.joints import JointType, planar_basis
from kinetree.model import Robot, default_end_link
from kinetree.spaces._metric import WorkspaceMetric, sample_metric
from kinetree.spaces._sampling import BLOCK, ConfigurationSampler

__all__ = ["Plane", "TaskSamples", "default_link", "motion_plane", "reach_bound", "sample_task_space",
           "task_space"]

_TOL = 1e-9


class Plane(NamedTuple):
    """The plane ``{p : normal·p = offset}`` (root frame, metres) with in-plane unit axes ``e1 × e2 = normal``."""

    normal: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    offset: float

    def coordinates(self, p: Any) -> np.ndarray:
        """In-plane coordinates ``(e1·p, e2·p)``: ``(*batch, 3) -> (*batch, 2)``, metres."""
        p = np.asarray(p, dtype=float)
        return np.stack([p @ self.e1, p @ self.e2], axis=-1)

    def axis_names(self) -> tuple[str, str]:
        """Names of (e1, e2) for axis labels: ``("x", "y")`` for the x–y plane, else ``("e1", "e2")``."""
        names = {0: "x", 1: "y", 2: "z"}
        out = []
        for e in (self.e1, self.e2):
            k = int(np.argmax(np.abs(e)))
            out.append(("−" if e[k] < 0 else "") + names[k] if abs(abs(e[k]) - 1.0) < 1e-12 else None)
        return (out[0], out[1]) if None not in out else ("e1", "e2")  # type: ignore[return-value]


class TaskSamples(NamedTuple):
    """A chunk of samples mapped to task space: ``q (n, nq)``; ``p_root_link (n, 3)`` positions (m) of the
    link in the root frame; ``R_root_link (n, 3, 3)`` its orientation, or None when not asked for;
    ``metric (n,)`` the Jacobian metric of each configuration (:class:`WorkspaceMetric`), or None."""

    q: np.ndarray
    p_root_link: np.ndarray
    R_root_link: np.ndarray | None
    metric: np.ndarray | None = None


#: The default link of every function here: :func:`kinetree.model.default_end_link` itself (the end of the
#: longest actuated chain, or the hand it stops at, then its tool frame; docs/conventions.md).
default_link = default_end_link


def motion_plane(robot: Robot, link: str | None = None) -> Plane | None:
    """The plane ``link`` (default :func:`~kinetree.model.default_end_link`) moves in, or None when its
    motion is spatial."""
    link = default_end_link(robot) if link is None else link
    path = robot.path_to(link)
    Ts_root_link = robot.fk(robot.neutral_configuration())
    normals, directions = [], []
    for i in path:
        joint = robot.joints[i]
        if joint.type is JointType.FIXED:
            continue
        if joint.type is JointType.FLOATING:
            return None
        R_root_joint = (Ts_root_link[robot.parent_indices[i]] @ joint.T_parent_joint)[:3, :3]
        axis = R_root_joint @ np.asarray(joint.axis)
        (directions if joint.type is JointType.PRISMATIC else normals).append(axis / np.linalg.norm(axis))
    if normals:
        n = normals[0]
        if any(np.linalg.norm(np.cross(n, m)) > _TOL for m in normals) or any(abs(d @ n) > _TOL for d in directions):
            return None
    else:
        n = _normal_of_directions(directions)
        if n is None:
            return None
    k = int(np.argmax(np.abs(n)))
    n = n if n[k] > 0 else -n
    e1, e2 = planar_basis(n)
    p0 = Ts_root_link[robot.link_index(link)][:3, 3]
    return Plane(n, np.asarray(e1, dtype=float), np.asarray(e2, dtype=float), float(n @ p0))


def _normal_of_directions(directions: list[np.ndarray]) -> np.ndarray | None:
    if not directions:
        return np.array([0.0, 0.0, 1.0])
    _, s, vt = np.linalg.svd(np.array(directions))
    rank = int(np.sum(s > _TOL))
    if rank >= 3:
        return None
    if rank == 2:
        return vt[2]
    d = vt[0]  # one direction: any normal perpendicular to it, the one nearest to z, x or y
    for e in np.eye(3)[[2, 0, 1]]:
        n = e - (e @ d) * d
        if np.linalg.norm(n) > 1e-6:
            return n / np.linalg.norm(n)
    return None  # unreachable


def reach_bound(robot: Robot, link: str | None = None) -> float:
    """An upper bound (m) of the link's distance from the root: Σ of the joint origins' offsets on its path
    plus the largest |limit| of each prismatic joint (1 m per translation of a planar/floating joint)."""
    link = default_end_link(robot) if link is None else link
    total = 0.0
    for i in robot.path_to(link):
        joint = robot.joints[i]
        total += float(np.linalg.norm(joint.T_parent_joint[:3, 3]))
        if joint.type is JointType.PRISMATIC:
            lim = joint.limits
            total += max(abs(lim.lower), abs(lim.upper)) if lim is not None and np.isfinite(
                [lim.lower, lim.upper]).all() else 1.0
        elif joint.type in (JointType.PLANAR, JointType.FLOATING):
            total += 2.0 if joint.type is JointType.PLANAR else 3.0
    return total


def task_space(robot: Robot, q: Any, link: str | None = None, orientation: bool = False,
               metric: WorkspaceMetric | str | None = None) -> TaskSamples:
    """Map configurations ``q: (n, nq)`` to the link's position ``(n, 3)`` (and orientation ``(n, 3, 3)``;
    with ``metric``, the link's Jacobian metric ``(n,)`` at each configuration, ``_metric``).

    Every configuration is computed by the same FK code whatever ``n`` (``robot.fk``'s batched path: the
    native core when it is built, else the numpy reference), so that a sample stream gives bit-identical poses
    under any chunking or number of workers; the Jacobian follows the same rule (``robot.jacobian``).
    """
    link = default_end_link(robot) if link is None else link
    Ts_root_link = _fk_same_for_any_batch(robot, q, link)
    R = np.ascontiguousarray(Ts_root_link[..., :3, :3]) if orientation else None
    values = None if metric is None else sample_metric(robot, np.asarray(q).reshape(-1, robot.nq), link, metric
                                                         ).reshape(np.shape(q)[:-1])
    return TaskSamples(np.asarray(q), np.ascontiguousarray(Ts_root_link[..., :3, 3]), R, values)


def sample_task_space(robot: Robot, samples: int, link: str | None = None, *, method: str = "uniform",
                      seed: int = 0, grid_points: int | None = None, orientation: bool = False,
                      metric: WorkspaceMetric | str | None = None, chunk_size: int = BLOCK) -> Iterator[TaskSamples]:
    """Stream ``samples`` configurations of the sampler ``(method, seed)`` mapped to task space (with
    ``metric``, each configuration's Jacobian metric too), in chunks of at most ``chunk_size``: memory stays
    flat whatever ``samples`` is."""
    sampler = ConfigurationSampler(robot, method, seed, grid_points)
    link = default_end_link(robot) if link is None else link
    robot.link_index(link)
    metric = None if metric is None else WorkspaceMetric.parse(metric)
    for _, q in sampler.chunks(samples, chunk_size):
        yield task_space(robot, q, link, orientation, metric)


def _fk_same_for_any_batch(robot: Robot, q: Any, link: str) -> np.ndarray:
    q = robot.check_configuration(q)  # as a batch: one configuration runs the batched code too
    batch = math.prod(q.shape[:-1])  # not -1: a robot without coordinates (nq = 0) has q of size 0
    return robot.fk(q.reshape(batch, robot.nq), link).reshape(q.shape[:-1] + (4, 4))
