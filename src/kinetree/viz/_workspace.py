"""Pictures of a workspace: planar — the occupied pixels coloured by sample density, the robot on top;
spatial — three orthographic projections (x–y, x–z, y–z) of the voxels and a 3-D view.

Axes are metres in the root frame (planar: the motion plane's in-plane coordinates); colours are
log10 of the samples per cell (planar) or per projected column (spatial). A workspace measured with a
``metric`` (``workspace(..., metric=...)``) is coloured by it instead, linearly from 0: the largest metric of
the samples in each pixel, in each projected column, and in each voxel of the 3-D view. Needs the ``plot``
extra.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from kinetree.model import Robot
from kinetree.spaces import Workspace
from kinetree.viz._robot import draw_planar_robot, draw_spatial_robot, new_figure

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["plot_workspace", "workspace_title"]

_UNITS = {"area": "m²", "volume": "m³"}


def workspace_title(ws: Workspace) -> str:
    """``"planar_3r: workspace of gripper — area ≈ 16.6 m² (1e+05 samples, R = 0.02 m)"``."""
    kind = "dexterous workspace" if ws.constraint is not None else "workspace"
    return (f"{ws.robot}: {kind} of {ws.link} — {ws.measure} ≈ {ws.value:.4g} {_UNITS[ws.measure]} "
            f"({ws.samples:.3g} samples, R = {ws.resolution:g} m)")


def _image(cells: np.ndarray, weights: np.ndarray, axes: tuple[int, int], largest: bool = False
           ) -> tuple[np.ndarray, list[float]]:
    """``weights`` summed (``largest``: their max) onto the grid of ``axes``: ``(rows, cols)`` image (NaN where
    empty) and its index extent."""
    ij = cells[:, list(axes)]
    lo = ij.min(axis=0)
    shape = tuple(ij.max(axis=0) - lo + 1)
    if largest:
        image = np.full(shape, -np.inf)
        np.maximum.at(image, tuple((ij - lo).T), weights)
        image[image == -np.inf] = np.nan
    else:
        image = np.zeros(shape)
        np.add.at(image, tuple((ij - lo).T), weights)
        image[image == 0] = np.nan
    return image.T, [lo[0], lo[0] + shape[0], lo[1], lo[1] + shape[1]]


class _Colouring:
    """What the cells are coloured by: log10 of the hits summed, or the metric's largest value, from 0."""

    def __init__(self, ws: Workspace) -> None:
        self.by_metric = ws.metric is not None and ws.cell_metric_max is not None
        if self.by_metric:
            self.weights = np.asarray(ws.cell_metric_max, dtype=float)
            top = float(np.max(self.weights))
            self.norm = {"vmin": 0.0, "vmax": top if top > 0 else 1.0}
        else:
            self.weights, self.norm = ws.counts.astype(float), {}
        self.metric = ws.metric.metric if ws.metric is not None else None

    def image(self, cells: np.ndarray, axes: tuple[int, int]) -> tuple[np.ndarray, list[float]]:
        image, extent = _image(cells, self.weights, axes, largest=self.by_metric)
        return (image if self.by_metric else np.log10(image)), extent

    def label(self, per: str) -> str:
        if not self.by_metric:
            return f"log10 samples per {per}"
        return f"max {self.metric.symbol} per {per}"  # type: ignore[union-attr]

    def title(self, ws: Workspace) -> str:
        """The workspace's title, with a second line saying what the colours are when it is a metric."""
        if not self.by_metric:
            return workspace_title(ws)
        cell = "pixel" if ws.plane is not None else "voxel"
        metric = self.metric
        return f"{workspace_title(ws)}\ncolour: {metric.label}, max per {cell} ({metric.units})"  # type: ignore[union-attr]


def plot_workspace(ws: Workspace, robot: Robot | None = None, q: ArrayLike | None = None) -> Any:
    """The picture of ``ws`` (a :class:`~kinetree.spaces.Workspace`), coloured by sample density or, when it
    was measured with a metric, by the largest metric per cell (module docstring); with ``robot``, the robot
    at ``q`` (default neutral) is drawn over it. Returns the Figure."""
    if len(ws.cells) == 0:
        from kinetree._errors import ConfigurationError

        raise ConfigurationError(f"{ws.robot}: no sample of {ws.link} met the constraint; nothing to plot")
    return _planar(ws, robot, q) if ws.plane is not None else _spatial(ws, robot, q)


def _planar(ws: Workspace, robot: Robot | None, q: ArrayLike | None) -> Any:
    fig, ax = new_figure((7.0, 6.0))
    colouring = _Colouring(ws)
    image, extent = colouring.image(ws.cells, (0, 1))
    shown = ax.imshow(image, origin="lower", extent=[e * ws.resolution for e in extent],
                      cmap="viridis", interpolation="nearest", zorder=1, **colouring.norm)
    fig.colorbar(shown, ax=ax, shrink=0.8, label=colouring.label("pixel"))
    if robot is not None:
        draw_planar_robot(robot, q, ax=ax, plane=ws.plane, labels=False)
    names = ws.plane.axis_names()  # type: ignore[union-attr]
    ax.set_xlabel(f"{names[0]} [m]")
    ax.set_ylabel(f"{names[1]} [m]")
    ax.set_aspect("equal", adjustable="box")
    r = ws.resolution
    ax.set_xlim(extent[0] * r - 10 * r, extent[1] * r + 10 * r)
    ax.set_ylim(extent[2] * r - 10 * r, extent[3] * r + 10 * r)
    ax.set_title(colouring.title(ws), fontsize=10 if not colouring.by_metric else 9)
    return fig


def _spatial(ws: Workspace, robot: Robot | None, q: ArrayLike | None) -> Any:
    fig, _ = new_figure((10.0, 9.0))
    fig.clear()
    r, names = ws.resolution, "xyz"
    colouring = _Colouring(ws)
    for k, (a, b) in enumerate([(0, 1), (0, 2), (1, 2)]):
        ax = fig.add_subplot(2, 2, k + 1)
        image, extent = colouring.image(ws.cells, (a, b))
        shown = ax.imshow(image, origin="lower", extent=[e * r for e in extent], cmap="viridis",
                          interpolation="nearest", **colouring.norm)
        fig.colorbar(shown, ax=ax, shrink=0.8, label=colouring.label("column"))
        if robot is not None:
            p = robot.fk(robot.neutral_configuration() if q is None else q)[:, :3, 3]
            for i in range(len(robot.joints)):
                s = p[[robot.parent_indices[i], i + 1]]
                ax.plot(s[:, a], s[:, b], "-", color="tab:orange", lw=3)
        ax.set_xlabel(f"{names[a]} [m]")
        ax.set_ylabel(f"{names[b]} [m]")
        ax.set_aspect("equal")
        ax.set_title(f"{ws.robot}: {names[a]}–{names[b]} projection", fontsize=10)
    ax3 = fig.add_subplot(2, 2, 4, projection="3d")
    centres = (ws.cells + 0.5) * r
    keep = np.random.default_rng(0).permutation(len(centres))[:20000]  # a fixed subset: the picture is reproducible
    colours = colouring.weights[keep] if colouring.by_metric else centres[keep, 2]
    ax3.scatter(*centres[keep].T, c=colours, s=2, cmap="viridis", alpha=0.15, depthshade=False, **colouring.norm)
    if robot is not None:
        draw_spatial_robot(robot, q, ax=ax3, frames=False, title=f"{ws.robot}: 3-D view")
    lo, hi = centres.min(axis=0) - r, centres.max(axis=0) + r
    for setter, a, b in zip((ax3.set_xlim, ax3.set_ylim, ax3.set_zlim), lo, hi):
        setter(a, b)
    ax3.set_box_aspect(tuple(hi - lo))
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.set_title(f"{ws.robot}: 3-D view", fontsize=10)
    fig.suptitle(colouring.title(ws), fontsize=11)
    return fig
