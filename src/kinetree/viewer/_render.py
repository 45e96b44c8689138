"""Static pictures without a browser: the scene at q drawn by matplotlib (Agg, offscreen) to a PNG/SVG/PDF.

The triangles of every visual (or collision) geometry are placed with ``robot.fk(q)`` and drawn as one
depth-sorted 3D polygon collection in their colours, shaded by a fixed light; axes in metres, equal
scale. A robot without geometry is drawn as its skeleton: a line from each link's parent to it.
"""

from __future__ import annotations

import os
import sys
from typing import Any, Literal, Sequence

import numpy as np

from kinetree._errors import MissingDependencyError
from kinetree.viewer._meshes import MeshLoader
from kinetree.viewer._scene import base_dir_of, build_scene, link_poses

__all__ = ["render"]

#: Faces kept per mesh in a picture: matplotlib sorts and draws every polygon in Python.
RENDER_MAX_FACES = 3000
_LIGHT = np.array([0.4, -0.3, 0.85]) / np.linalg.norm([0.4, -0.3, 0.85])


def _shade(rgba: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Face colours lit by a fixed light: ambient 0.45 plus diffuse 0.55 (two-sided)."""
    intensity = 0.45 + 0.55 * np.abs(normals @ _LIGHT)
    out = rgba.copy()
    out[:, :3] = np.clip(rgba[:, :3] * intensity[:, None], 0.0, 1.0)
    return out


def render(robot: Any, output: str | os.PathLike[str], q: Any = None, *, kind: Literal["visual", "collision"] = "visual",
           package_roots: Sequence[str | os.PathLike[str]] = (), size: tuple[int, int] = (800, 800),
           elevation: float = 25.0, azimuth: float = -60.0, title: str | None = None) -> str:
    """Draw ``robot`` at ``q`` (default: neutral) to ``output`` (format from its suffix: png, svg, pdf);
    ``size`` in pixels; the view from ``elevation``/``azimuth`` degrees. Returns the path written.
    Missing meshes are drawn as placeholders (magenta) with a warning on stderr."""
    try:
        from matplotlib.figure import Figure  # a bare Figure draws with Agg and never opens a window
        from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
    except ImportError:
        raise MissingDependencyError("kinetree render", "matplotlib", extra="plot") from None
    q = robot.neutral_configuration() if q is None else robot.check_configuration(q)
    loader = MeshLoader(package_roots, base_dir_of(robot), RENDER_MAX_FACES)
    scene = build_scene(robot, kinds=(kind,), loader=loader)
    for w in scene.warnings:
        print(f"kinetree render: warning: {w}", file=sys.stderr)
    Ts = link_poses(robot, q)

    dpi = 100
    fig = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    triangles, colors = [], []
    for g, mesh in scene.world_meshes(Ts, kind):
        tri = mesh.vertices[mesh.faces]
        triangles.append(tri)
        colors.append(np.broadcast_to(np.asarray(g.rgba, dtype=float), (len(tri), 4)))
    points = [Ts[:, :3, 3]]
    if triangles:
        tri = np.concatenate(triangles)
        normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        norms = np.linalg.norm(normals, axis=-1, keepdims=True)
        normals = np.divide(normals, norms, out=np.zeros_like(normals), where=norms > 0)
        ax.add_collection3d(Poly3DCollection(tri, facecolors=_shade(np.concatenate(colors), normals),
                                             edgecolors="none", linewidths=0.0))
        points.append(tri.reshape(-1, 3))
    else:  # nothing to draw: the skeleton, parent origin to child origin
        segments = [(Ts[robot.parent_indices[i], :3, 3], Ts[i + 1, :3, 3]) for i in range(len(robot.joints))]
        ax.add_collection3d(Line3DCollection(segments, colors="0.3", linewidths=3))
        ax.scatter(*Ts[:, :3, 3].T, color="tab:orange", s=20, depthshade=False)
    p = np.concatenate(points)
    lo, hi = p.min(axis=0), p.max(axis=0)
    center, half = (lo + hi) / 2, max(float(np.max(hi - lo)) / 2, 0.05) * 1.05
    ax.set_xlim(center[0] - half, center[0] + half)
    ax.set_ylim(center[1] - half, center[1] + half)
    ax.set_zlim(center[2] - half, center[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=elevation, azim=azimuth)
    ax.set_title(title if title is not None else f"{robot.name}" + (f" ({kind})" if kind != "visual" else ""))
    path = os.fspath(output)
    fig.savefig(path)
    return path
