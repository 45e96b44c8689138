"""Degrees of freedom of a robot (a tree): Σ f of its joints, and what its end effector can do.

For a tree Grübler's formula reduces to Σ f_i (N = L − 1). Mimic joints are joints for Grübler but are
coupled to their leaders, so the robot's mobility counts only the actuated coordinates (``robot.dof``).
The end effector's task-space mobility is the rank of its spatial Jacobian: "7 joints, but the hand has
6 task-space freedoms" (redundant by 1), or a planar arm whose hand has 3 of the 6.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from kinetree.engine import spatial_jacobian
from kinetree.joints import JointType, Space, pair_freedom, pair_of_joint_type
from kinetree.model import Robot, default_end_link

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["RobotDof", "robot_dof"]


@dataclass(frozen=True)
class RobotDof:
    """``grubler = 6(L − 1 − N) + Σ f = Σ f`` over every joint (mimic ones too); ``mobility`` the
    actuated freedoms (``robot.dof``); ``path_dof`` those that move ``link`` (its Jacobian's non-zero
    columns); ``task_rank`` = rank J(q) of ``link``, at most 6; ``redundancy`` = path_dof − task_rank
    (freedoms that move the chain to the link without moving the link, at q)."""

    robot: str
    links: int
    joints: int
    sum_f: int
    grubler: int
    mobility: int
    mimic_joints: int
    link: str
    path_dof: int
    task_rank: int
    singular_values: tuple[float, ...]
    q: tuple[float, ...]

    @property
    def redundancy(self) -> int:
        """Freedoms beyond what the link uses in task space, at ``q``."""
        return self.path_dof - self.task_rank

    def breakdown(self) -> str:
        """Grübler as the lecture writes it: ``6(L − 1 − N) + Σf = n``."""
        return f"6({self.links} − 1 − {self.joints}) + {self.sum_f} = {self.grubler}"

    def to_dict(self) -> dict[str, Any]:
        """JSON-able, with the keys of ``kinetree dof --json``."""
        return {"space": "spatial", "robot": self.robot, "links": self.links, "joints": self.joints,
                "grubler": self.grubler, "grubler_breakdown": self.breakdown(), "mobility": self.mobility,
                "dependent_constraints": 0, "mimic_joints": self.mimic_joints, "end_effector": self.link,
                "path_dof": self.path_dof, "task_rank": self.task_rank, "redundancy": self.redundancy, "q": list(self.q)}

    def __str__(self) -> str:
        lines = [f"{self.robot}: a tree of {self.links} links and {self.joints} joints",
                 f"  Grübler: {self.breakdown()}"]
        if self.mimic_joints:
            lines.append(f"  {self.mimic_joints} mimic joint(s) follow their leaders: mobility {self.mobility}")
        else:
            lines.append(f"  mobility: {self.mobility} (no loops: every freedom is independent)")
        lines.append(f"  end effector {self.link!r}: moved by {self.path_dof} freedom(s), "
                     f"rank {self.task_rank} of 6 in task space"
                     + (f", redundant by {self.redundancy}" if self.redundancy > 0 else ""))
        return "\n".join(lines)


def robot_dof(robot: Robot, *, link: str | None = None, q: ArrayLike | None = None, tol: float = 1e-9,
              method: str = "auto") -> RobotDof:
    """DoF of ``robot`` and the task-space rank of ``link`` (default: :func:`~kinetree.model.default_end_link`)
    at ``q``; ``method`` the FK path (``Robot.fk``; the CLI, for one answer, takes the exact reference).

    Without ``q`` the rank is the generic one: the largest over 8 seeded random configurations (a
    particular configuration may be singular, e.g. a stretched arm). Rank: singular values above
    ``tol · σ_max`` of J with lengths scaled by the robot's size (so metres and radians compare).
    """
    link = default_end_link(robot) if link is None else robot.link_names[robot.link_index(link)]
    sum_f = sum(pair_freedom(pair_of_joint_type(j.type), Space.SPATIAL).dof for j in robot.joints)
    n_joints, n_links = len(robot.joints), len(robot.link_names)
    grubler = 6 * (n_links - 1 - n_joints) + sum_f
    qs = (robot.random_configuration(np.random.default_rng(0), (8,)) if q is None
          else robot.check_configuration(q)[None])
    Ts = robot.fk(qs, method=method)
    scale = max(float(np.max(np.linalg.norm(Ts[..., :3, 3], axis=-1))), 1e-9)
    best = None
    path_dof = 0
    for qi in qs:
        J = spatial_jacobian(robot, qi, link, method=method)
        path_dof = max(path_dof, int(np.count_nonzero(np.any(J != 0.0, axis=0))))
        J[:3] /= scale  # lengths in units of the robot's size
        sv = np.linalg.svd(J, compute_uv=False) if J.size else np.zeros(0)
        rank = int(np.sum(sv > tol * sv[0])) if sv.size and sv[0] > 0 else 0
        if best is None or rank > best[0]:
            best = (rank, sv, qi)
    assert best is not None
    rank, sv, qi = best
    mimic = sum(j.mimic is not None and j.type is not JointType.FIXED for j in robot.joints)
    return RobotDof(robot.name, n_links, n_joints, sum_f, grubler, robot.dof, mimic, link, path_dof, rank,
                    tuple(float(s) for s in sv), tuple(float(x) for x in qi))
