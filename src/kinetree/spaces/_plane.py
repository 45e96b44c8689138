"""The plane a link moves in: :class:`Plane` and :func:`motion_plane`.

**Planar rule.** The motion of ``link`` is planar when every moving joint on its path from the root
(revolute, continuous, prismatic, planar; mimic joints included) keeps it in one plane: in the root frame
(evaluated at the neutral configuration) all revolute/continuous axes and planar-joint normals are parallel
to one unit normal n, and all prismatic directions are perpendicular to it. Rotations about n keep n and
translations keep every direction, so this holds in every configuration. A chain of prismatic joints only is
planar when their directions span at most a plane. A floating joint makes the motion spatial. Then every
position p of the link satisfies ``n·p = offset``; in-plane coordinates are ``(e1·p, e2·p)`` with
``(e1, e2) = planar_basis(n)`` and n signed so that its largest component is positive (a robot turning about
−z is drawn in the x–y plane like one turning about +z). The bundled ``planar_3r`` and every
``Robot.from_planar`` robot move in the plane z = 0 with (e1, e2) = (x, y).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from kinetree.joints import JointType, planar_basis
from kinetree.model import Robot, default_end_link

__all__ = ["Plane", "motion_plane"]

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


def motion_plane(robot: Robot, link: str | None = None) -> Plane | None:
    """The plane ``link`` (default :func:`~kinetree.model.default_end_link`) moves in, or None when its
    motion is spatial."""
    link = default_end_link(robot) if link is None else link
    path = robot.path_to(link)
    Ts_root_link = robot.fk(robot.neutral_configuration())
    normals: list[np.ndarray] = []
    directions: list[np.ndarray] = []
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
        found = _normal_of_directions(directions)
        if found is None:
            return None
        n = found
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
