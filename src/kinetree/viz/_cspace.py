"""The configuration space of a 2-DoF robot as an image coloured by a task-space quantity.

The image spans the sampling ranges of both coordinates (joint limits; a continuous joint one full turn
[−π, π)) on a ``points × points`` grid of cell centres; pixel (i, j) is q = (q1_j, q2_i). Quantities of the
link's position p (root frame): ``reach`` |p| (m), ``x``, ``y``, ``z`` (m); ``phi`` (rad, planar robots
only) the link's angle in the motion plane, atan2(e2·R e1, e1·R e1) ∈ [−π, π].
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from kinetree._errors import ConfigurationError, ModelError
from kinetree.joints import JointType
from kinetree.model import Robot, default_end_link
from kinetree.spaces import motion_plane
from kinetree.spaces._sampling import sampling_ranges
from kinetree.viz._robot import new_figure

__all__ = ["QUANTITIES", "ConfigurationGrid", "configuration_grid", "plot_cspace"]

#: name -> (description, unit)
QUANTITIES: dict[str, tuple[str, str]] = {
    "reach": ("distance from the base", "m"), "x": ("x", "m"), "y": ("y", "m"), "z": ("z", "m"),
    "phi": ("angle φ in the plane", "rad"),
}


class ConfigurationGrid(NamedTuple):
    """``q1 (k,)``, ``q2 (k,)`` grid coordinates (rad or m) and ``values (k, k)`` with ``values[i, j]`` at
    ``(q1[j], q2[i])`` (rows follow q2: an image with q1 horizontal)."""

    q1: np.ndarray
    q2: np.ndarray
    values: np.ndarray


def configuration_grid(robot: Robot, link: str | None = None, quantity: str = "reach",
                       points: int = 200) -> ConfigurationGrid:
    """``quantity`` of ``link`` (default: :func:`~kinetree.model.default_end_link`) over the 2-D
    configuration space of ``robot``."""
    if robot.nq != 2:
        raise ModelError(f"a configuration-space picture needs a robot with nq = 2; {robot.name} has "
                         f"nq = {robot.nq} ({', '.join(robot.joint_names) or 'no actuated joints'})")
    if quantity not in QUANTITIES:
        raise ConfigurationError(f"unknown quantity {quantity!r}; quantities are: "
                                 + ", ".join(repr(k) for k in QUANTITIES))
    if points < 2:
        raise ConfigurationError(f"a configuration grid needs at least 2 points per axis, got {points}")
    link = default_end_link(robot) if link is None else link
    lo, hi = sampling_ranges(robot)
    t = (np.arange(points) + 0.5) / points
    q1, q2 = lo[0] * (1 - t) + hi[0] * t, lo[1] * (1 - t) + hi[1] * t
    Q2, Q1 = np.meshgrid(q2, q1, indexing="ij")
    T = robot.fk(np.stack([Q1, Q2], axis=-1), link)
    p = T[..., :3, 3]
    if quantity == "reach":
        values = np.linalg.norm(p, axis=-1)
    elif quantity == "phi":
        plane = motion_plane(robot, link)
        if plane is None:
            raise ConfigurationError(f"quantity 'phi' is the angle in the plane of a planar robot; {robot.name} "
                                     "is spatial; use 'reach', 'x', 'y' or 'z'")
        x_root = T[..., :3, :3] @ plane.e1
        values = np.arctan2(x_root @ plane.e2, x_root @ plane.e1)
    else:
        values = p[..., "xyz".index(quantity)]
    return ConfigurationGrid(q1, q2, values)


def _unit(robot: Robot, k: int) -> str:
    joint = robot.joint(robot.joint_names[k])
    return "m" if joint.type is JointType.PRISMATIC else "rad"


def plot_cspace(robot: Robot, link: str | None = None, quantity: str = "reach", points: int = 200) -> Any:
    """The image of :func:`configuration_grid`, axes the two joint coordinates; returns the Figure."""
    grid = configuration_grid(robot, link, quantity, points)
    link = default_end_link(robot) if link is None else link
    fig, ax = new_figure((6.4, 5.2))
    dq1, dq2 = grid.q1[1] - grid.q1[0], grid.q2[1] - grid.q2[0]
    extent = [grid.q1[0] - dq1 / 2, grid.q1[-1] + dq1 / 2, grid.q2[0] - dq2 / 2, grid.q2[-1] + dq2 / 2]
    cmap = "twilight" if quantity == "phi" else "viridis"
    shown = ax.imshow(grid.values, origin="lower", extent=extent, aspect="auto", cmap=cmap, interpolation="nearest")
    description, unit = QUANTITIES[quantity]
    fig.colorbar(shown, ax=ax, label=f"{quantity}: {description} of {link} [{unit}]")
    ax.set_xlabel(f"{robot.joint_names[0]} [{_unit(robot, 0)}]")
    ax.set_ylabel(f"{robot.joint_names[1]} [{_unit(robot, 1)}]")
    ax.set_title(f"{robot.name}: configuration space coloured by {quantity} of {link}")
    return fig
