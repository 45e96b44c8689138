"""From configuration space to task space: the chosen link's pose over samples of the configuration space
(the plane a planar link moves in: :mod:`kinetree.spaces._plane`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Iterator, NamedTuple

import numpy as np

from kinetree.joints import JointType
from kinetree.model import Robot, default_end_link
from kinetree.spaces._metric import WorkspaceMetric, sample_metric
from kinetree.spaces._sampling import BLOCK, ConfigurationSampler

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["TaskSamples", "reach_bound", "sample_task_space", "task_space"]


class TaskSamples(NamedTuple):
    """A chunk of samples mapped to task space: ``q (n, nq)``; ``p_root_link (n, 3)`` positions (m) of the
    link in the root frame; ``R_root_link (n, 3, 3)`` its orientation, or None when not asked for;
    ``metric (n,)`` the Jacobian metric of each configuration (:class:`WorkspaceMetric`), or None."""

    q: np.ndarray
    p_root_link: np.ndarray
    R_root_link: np.ndarray | None
    metric: np.ndarray | None = None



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


def task_space(robot: Robot, q: ArrayLike, link: str | None = None, orientation: bool = False,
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


def _fk_same_for_any_batch(robot: Robot, q: ArrayLike, link: str) -> np.ndarray:
    q = robot.check_configuration(q)  # as a batch: one configuration runs the batched code too
    batch = math.prod(q.shape[:-1])  # not -1: a robot without coordinates (nq = 0) has q of size 0
    return robot.fk(q.reshape(batch, robot.nq), link).reshape(q.shape[:-1] + (4, 4))
