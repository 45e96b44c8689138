"""Pictures of a robot at a configuration: planar as the lecture draws it, spatial as a 3-D skeleton.

Every function returns a :class:`matplotlib.figure.Figure` made without pyplot (no display, no global
state; ``fig.savefig`` writes PNG/PDF/SVG). Lengths on the axes are metres in the root link's frame
(planar robots: the in-plane coordinates of ``kinetree.spaces.motion_plane``). Links are drawn from each
joint's parent-link origin to its child-link origin; revolute/continuous joints are circles, prismatic
joints squares, fixed joints dots; the base is a triangle on a hatched ground; each link frame shows its
x (red) and y (green) axes (z blue in 3-D). Needs the ``plot`` extra (matplotlib).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from kinetree._errors import ConfigurationError, require
from kinetree.joints import JointType
from kinetree.model import Robot, default_end_link
from kinetree.spaces import Plane, motion_plane
from kinetree.spaces._task import reach_bound

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["animate_robot", "draw_planar_robot", "draw_robot", "draw_spatial_robot", "equal_3d_axes",
           "format_q", "new_figure", "one_configuration"]

_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
_LINK_COLOUR = "tab:orange"


def new_figure(size: tuple[float, float] = (6.4, 5.2), projection: str | None = None) -> tuple[Any, Any]:
    """A fresh ``(Figure, Axes)`` (Agg canvas, no pyplot); ``projection="3d"`` for a 3-D axes."""
    require("drawing a picture", "matplotlib", extra="plot")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection=projection)
    return fig, ax


def format_q(q: np.ndarray) -> str:
    """``"(0.3, −0.5, 0.8)"``: a configuration for a title, 3 significant digits."""
    return "(" + ", ".join(f"{v:.3g}" for v in np.asarray(q, dtype=float)) + ")"


def one_configuration(robot: Robot, q: ArrayLike | None) -> np.ndarray:
    """``q`` checked as one configuration ``(nq,)`` of ``robot``; the neutral one when ``q`` is None."""
    q = robot.neutral_configuration() if q is None else robot.check_configuration(q)
    if q.shape != (robot.nq,):
        raise ConfigurationError(f"{robot.name}: one configuration of shape ({robot.nq},) is drawn, got {q.shape}")
    return q


def _scale(robot: Robot, positions: np.ndarray) -> float:
    extent = float(np.ptp(positions, axis=0).max()) if len(positions) > 1 else 0.0
    return 0.12 * max(extent, reach_bound(robot), 0.1)


def draw_planar_robot(robot: Robot, q: ArrayLike | None = None, *, ax: Any = None, plane: Plane | None = None,
                      frames: bool = True, labels: bool = True, title: str | None = None) -> Any:
    """Draw a planar robot at ``q`` (default neutral) in its motion plane; returns the Figure.

    ``ax``: draw into these axes (e.g. over a workspace picture) instead of a new figure; ``plane``: the
    plane to project onto (default ``motion_plane(robot)``; the x–y plane when the robot is spatial).
    """
    q = one_configuration(robot, q)
    if plane is None:
        plane = motion_plane(robot) or Plane(np.array([0.0, 0, 1]), np.array([1.0, 0, 0]), np.array([0.0, 1, 0]), 0.0)
    fig, ax = new_figure() if ax is None else (ax.figure, ax)
    Ts_root_link = robot.fk(q)
    p = plane.coordinates(Ts_root_link[:, :3, 3])
    scale = _scale(robot, p)
    for i in range(len(robot.joints)):
        a, b = p[robot.parent_indices[i]], p[i + 1]
        ax.plot([a[0], b[0]], [a[1], b[1]], "-", color=_LINK_COLOUR, lw=6, solid_capstyle="round", zorder=2)
    _base_symbol(ax, p[0], scale)
    for i, joint in enumerate(robot.joints):
        marker, size = {JointType.REVOLUTE: ("o", 11), JointType.CONTINUOUS: ("o", 11),
                        JointType.PRISMATIC: ("s", 10)}.get(joint.type, ("o", 4))
        ax.plot(*p[i + 1], marker=marker, ms=size, mfc="white", mec="black", mew=1.5, zorder=4)
    if frames:
        at: dict[tuple[float, float], list[int]] = {}  # frames sharing an origin share one label
        for k, T in enumerate(Ts_root_link):
            for axis in range(2):
                d = plane.coordinates(T[:3, axis]) * scale
                ax.annotate("", xy=p[k] + d, xytext=p[k], zorder=5,
                            arrowprops={"arrowstyle": "-|>", "color": _AXIS_COLOURS[axis], "lw": 1.5})
            at.setdefault((round(p[k][0], 9), round(p[k][1], 9)), []).append(k)
        for (x, y), ks in at.items() if labels else ():
            ax.annotate(",".join(f"{{{k}}}" for k in ks), (x, y), xytext=(5, -13), textcoords="offset points",
                        fontsize=8, zorder=6)
    names = plane.axis_names()
    ax.set_xlabel(f"{names[0]} [m]")
    ax.set_ylabel(f"{names[1]} [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.set_title(title or f"{robot.name} at q = {format_q(q)}")
    return fig


def _base_symbol(ax: Any, origin: np.ndarray, scale: float) -> None:
    """A triangle under the base origin on a hatched ground line."""
    from matplotlib.patches import Polygon, Rectangle

    h = 0.6 * scale
    ax.add_patch(Polygon([origin, origin + (-h / 2, -h), origin + (h / 2, -h)], closed=True, fc="lightgrey",
                         ec="black", zorder=3))
    ax.add_patch(Rectangle(origin + (-0.8 * h, -1.35 * h), 1.6 * h, 0.35 * h, fill=False, hatch="////",
                           ec="black", lw=0, zorder=3))
    ax.plot([origin[0] - 0.8 * h, origin[0] + 0.8 * h], [origin[1] - h] * 2, "k-", lw=1.5, zorder=3)


def draw_spatial_robot(robot: Robot, q: ArrayLike | None = None, *, ax: Any = None, frames: bool = True,
                       title: str | None = None) -> Any:
    """Draw the robot's skeleton at ``q`` (default neutral) in 3-D (root frame, metres); returns the Figure."""
    q = one_configuration(robot, q)
    fig, ax = new_figure(projection="3d") if ax is None else (ax.figure, ax)
    Ts_root_link = robot.fk(q)
    p = Ts_root_link[:, :3, 3]
    scale = _scale(robot, p)
    for i, joint in enumerate(robot.joints):
        a, b = p[robot.parent_indices[i]], p[i + 1]
        ax.plot(*np.stack([a, b]).T, "-", color=_LINK_COLOUR, lw=4)
        marker = {JointType.REVOLUTE: "o", JointType.CONTINUOUS: "o", JointType.PRISMATIC: "s"}.get(joint.type, ".")
        ax.plot(*b[:, None], marker=marker, ms=7 if marker != "." else 4, mfc="white", mec="black")
    ax.plot(*p[0][:, None], marker="^", ms=12, color="grey", mec="black")
    if frames:
        for T in Ts_root_link:
            for axis in range(3):
                ax.plot(*np.stack([T[:3, 3], T[:3, 3] + scale * T[:3, axis]]).T, color=_AXIS_COLOURS[axis], lw=1)
    equal_3d_axes(ax, p.min(axis=0) - scale, p.max(axis=0) + scale)
    ax.set_title(title or f"{robot.name} at q = {format_q(q)}")
    return fig


def equal_3d_axes(ax: Any, lo: np.ndarray, hi: np.ndarray) -> None:
    """Show the box ``[lo, hi]`` (root frame, metres) in a cube, equal scale on x, y, z, axes labelled."""
    centre, half = (lo + hi) / 2, float((hi - lo).max()) / 2
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")


def draw_robot(robot: Robot, q: ArrayLike | None = None, **options: Any) -> Any:
    """:func:`draw_planar_robot` when the robot's default end link moves in a plane (``motion_plane``), else
    :func:`draw_spatial_robot`; returns the Figure."""
    if motion_plane(robot, default_end_link(robot)) is not None:
        return draw_planar_robot(robot, q, **options)
    return draw_spatial_robot(robot, q, **options)


def animate_robot(robot: Robot, qs: Sequence[Any], path: str | Path, *, fps: int = 15) -> Any:
    """Write the trajectory ``qs: (T, nq)`` as an animation to ``path`` (``.gif`` with Pillow, ``.mp4`` with
    ffmpeg on PATH), each frame drawn as :func:`draw_robot` does, the axes fixed over the whole motion;
    returns the Figure of the last frame."""
    require("animations", "matplotlib", extra="plot")
    from matplotlib import animation

    Q = robot.check_configuration(qs)
    if Q.ndim != 2 or len(Q) < 1:
        raise ConfigurationError(f"{robot.name}: a trajectory has shape (T, {robot.nq}), got {Q.shape}")
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".gif":
        writer: Any = animation.PillowWriter(fps=fps)
    elif suffix == ".mp4":
        if not animation.FFMpegWriter.isAvailable():
            raise ConfigurationError(f"writing {path.name} needs ffmpeg on PATH; write a .gif instead")
        writer = animation.FFMpegWriter(fps=fps)
    else:
        raise ConfigurationError(f"cannot write an animation as {path.name!r}; valid suffixes are: '.gif', '.mp4'")
    planar = motion_plane(robot, default_end_link(robot)) is not None
    fig, ax = new_figure(projection=None if planar else "3d")
    limits = _trajectory_limits(robot, Q, planar)
    with writer.saving(fig, str(path), dpi=100):
        for q in Q:
            ax.clear()
            draw_robot(robot, q, ax=ax)
            if planar:
                ax.set_aspect("equal", adjustable="box")
                ax.set_xlim(*limits[0])
                ax.set_ylim(*limits[1])
            writer.grab_frame()
    return fig


def _trajectory_limits(robot: Robot, qs: np.ndarray, planar: bool) -> list[tuple[float, float]]:
    plane = motion_plane(robot) if planar else None
    p = robot.fk(qs)[..., :3, 3].reshape(-1, 3)
    if plane is not None:
        p = plane.coordinates(p)
    margin = 2 * _scale(robot, p)
    lo, hi = p.min(axis=0) - margin, p.max(axis=0) + margin
    centre, half = (lo + hi) / 2, float((hi - lo).max()) / 2
    return [(c - half, c + half) for c in centre]
