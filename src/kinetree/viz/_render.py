"""A picture file of the robot's geometry at q, as the browser viewer shows it, without a browser.

The triangles of every visual (or collision) geometry are placed with ``robot.fk(q)`` and drawn as one
depth-sorted 3D polygon collection in their colours, shaded by a fixed light; axes in metres, equal
scale. A robot without geometry is drawn as :func:`~kinetree.viz.draw_spatial_robot` draws it.
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING, Any, Literal, Sequence

import numpy as np

from kinetree.viz._meshes import MeshLoader
from kinetree.viz._robot import draw_spatial_robot, equal_3d_axes, new_figure, one_configuration
from kinetree.viz._scene import base_dir_of, build_scene, link_poses

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from kinetree.model import Robot

__all__ = ["render"]

#: Faces kept per mesh in a picture: matplotlib sorts and draws every polygon in Python.
RENDER_MAX_FACES = 3000
_LIGHT = np.array([0.4, -0.3, 0.85]) / np.linalg.norm([0.4, -0.3, 0.85])
_DPI = 100
_LABEL = "#a0009a"  # a darker magenta than the placeholders, readable on white


def _shade(rgba: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Face colours lit by a fixed light: ambient 0.45 plus diffuse 0.55 (two-sided)."""
    intensity = 0.45 + 0.55 * np.abs(normals @ _LIGHT)
    out = rgba.copy()
    out[:, :3] = np.clip(rgba[:, :3] * intensity[:, None], 0.0, 1.0)
    return out


def render(robot: Robot, output: str | os.PathLike[str], q: ArrayLike | None = None, *,
           kind: Literal["visual", "collision"] = "visual", package_roots: Sequence[str | os.PathLike[str]] = (),
           size: tuple[int, int] = (800, 800),
           elevation: float = 25.0, azimuth: float = -60.0, title: str | None = None, obstacles: Any = None,
           highlight: Sequence[str] = ()) -> str:
    """Draw ``robot``'s visual (or collision) geometry at ``q`` (default: neutral) to the picture file
    ``output`` (format from its suffix: png, svg, pdf); ``size`` in pixels; the view from
    ``elevation``/``azimuth`` degrees. ``obstacles``: a :class:`kinetree.collision.Scene` drawn beside the
    robot (translucent blue); ``highlight``: link names drawn red (say, the colliding ones). Returns the path
    written. Meshes that do not load are drawn as magenta placeholders labelled with the file and link,
    listed in a caption and, with the reason, on stderr. ``kinetree render`` on the command line."""
    fig = _picture(robot, q, kind, package_roots, size, elevation, azimuth, title, obstacles, tuple(highlight))
    path = os.fspath(output)
    fig.savefig(path, dpi=_DPI)
    return path


def _picture(robot: Robot, q: ArrayLike | None, kind: Literal["visual", "collision"],
             package_roots: Sequence[str | os.PathLike[str]], size: tuple[int, int],
             elevation: float, azimuth: float, title: str | None, obstacles: Any = None,
             highlight: tuple[str, ...] = ()) -> Any:
    """The matplotlib Figure :func:`render` saves."""
    fig, ax = new_figure((size[0] / _DPI, size[1] / _DPI), projection="3d")
    fig.set_layout_engine("none")  # constrained layout crops a 3-D axes' labels in small pictures
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    q = one_configuration(robot, q)
    if title is None:
        title = robot.name + (f" ({kind})" if kind != "visual" else "")
    loader = MeshLoader(package_roots, base_dir_of(robot), RENDER_MAX_FACES)
    scene = build_scene(robot, kinds=(kind,), loader=loader)
    for w in scene.warnings:
        print(f"kinetree render: warning: {w}", file=sys.stderr)
    Ts_root_link = link_poses(robot, q)
    triangles, colors, placeholders = [], [], []
    at: dict[tuple[float, ...], list[str]] = {}  # placeholders drawn at one point share one label
    for g, mesh in scene.world_meshes(Ts_root_link, kind):
        if g.is_placeholder:
            placeholders.append(f"{g.label} (link {g.link})")
            at.setdefault(tuple(np.round(mesh.vertices.mean(axis=0), 6)), []).append(placeholders[-1])
        tri = mesh.vertices[mesh.faces]
        triangles.append(tri)
        rgba = HIGHLIGHT_RGBA if g.link in highlight else g.rgba
        colors.append(np.broadcast_to(np.asarray(rgba, dtype=float), (len(tri), 4)))
    for mesh in obstacle_meshes(obstacles):
        tri = mesh.vertices[mesh.faces]
        triangles.append(tri)
        colors.append(np.broadcast_to(np.asarray(OBSTACLE_RGBA), (len(tri), 4)))
    if triangles:
        tri = np.concatenate(triangles)
        normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        norms = np.linalg.norm(normals, axis=-1, keepdims=True)
        normals = np.divide(normals, norms, out=np.zeros_like(normals), where=norms > 0)
        ax.add_collection3d(Poly3DCollection(tri, facecolors=_shade(np.concatenate(colors), normals),
                                             edgecolors="none", linewidths=0.0))
        p = np.concatenate([Ts_root_link[:, :3, 3], tri.reshape(-1, 3)])
        lo, hi = p.min(axis=0), p.max(axis=0)
        extent = float((hi - lo).max())
        margin = (1.05 * max(extent, 0.1) - extent) / 2  # 5% around it, at least 10 cm across
        equal_3d_axes(ax, lo - margin, hi + margin)
        ax.set_title(title)
    else:  # nothing to draw: the skeleton
        draw_spatial_robot(robot, q, ax=ax, title=title)
    ax.view_init(elev=elevation, azim=azimuth)
    for p_root, labels in at.items():
        ax.text(*p_root, "\n".join(labels), color=_LABEL, fontsize=7, zorder=10, va="top")
    if placeholders:
        fig.text(0.01, 0.01, placeholder_caption(placeholders), color=_LABEL, fontsize=7, ha="left", va="bottom",
                 wrap=True)
        print(f"kinetree render: {len(placeholders)} mesh(es) drawn as labelled magenta placeholders",
              file=sys.stderr)
    return fig


#: a highlighted (colliding) link, and an obstacle
HIGHLIGHT_RGBA = (0.9, 0.1, 0.1, 1.0)
OBSTACLE_RGBA = (0.35, 0.55, 0.85, 0.35)


def obstacle_meshes(scene: Any) -> list[Any]:
    """Each obstacle of a :class:`kinetree.collision.Scene` as one triangle mesh in the root frame, in the
    scene's order (a point cloud: a small sphere per point, merged into one mesh)."""
    from kinetree.viz._shapes import TriangleMesh, box_mesh, capsule_mesh, cylinder_mesh, sphere_mesh

    out = []
    for o in () if scene is None else scene.obstacles:
        if o.kind == "box":
            mesh = box_mesh(o.size)
        elif o.kind == "sphere":
            mesh = sphere_mesh(o.size[0])
        elif o.kind == "cylinder":
            mesh = cylinder_mesh(o.size[0], o.size[1])
        elif o.kind == "capsule":
            mesh = capsule_mesh(o.size[0], o.size[1])
        elif o.kind == "mesh":
            mesh = TriangleMesh(np.asarray(o.vertices), np.asarray(o.faces))
        else:  # points
            ball = sphere_mesh(o.size[0], segments=8)
            n = len(o.vertices)
            out.append(TriangleMesh((ball.vertices[None] + np.asarray(o.vertices)[:, None]).reshape(-1, 3),
                                    (ball.faces[None] + len(ball.vertices) * np.arange(n)[:, None, None]).reshape(-1, 3)))
            continue
        out.append(mesh.transformed(o.T_parent_shape))
    return out


def placeholder_caption(labels: Sequence[str], shown: int = 4) -> str:
    """The picture's caption line for the placeholders: the first ``shown`` labels, then how many more."""
    more = f", and {len(labels) - shown} more (see the warnings)" if len(labels) > shown else ""
    return f"magenta: {len(labels)} mesh(es) that did not load: " + ", ".join(labels[:shown]) + more
