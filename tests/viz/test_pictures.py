"""Pictures: the Figure objects carry labelled axes (with units) and titles naming the robot; files are written."""

from __future__ import annotations

import math

import numpy as np
import pytest

import kinetree
from kinetree._errors import ConfigurationError, ModelError
from kinetree.model import Robot
from kinetree.spaces import workspace
from kinetree.viz import (
    animate_robot,
    configuration_grid,
    draw_planar_robot,
    draw_robot,
    draw_spatial_robot,
    plot_cspace,
    plot_workspace,
)

pytest.importorskip("matplotlib")
from PIL import Image


def _labelled(ax, *labels: str) -> None:
    assert (ax.get_xlabel(), ax.get_ylabel()) == labels[:2]
    if len(labels) == 3:
        assert ax.get_zlabel() == labels[2]


def _written(fig, path) -> None:
    fig.savefig(path)
    with Image.open(path) as image:
        assert image.size[0] > 100 and image.size[1] > 100
        assert len(np.unique(np.asarray(image.convert("L")))) > 10  # not a blank picture


def test_planar_robot_as_the_lecture_draws_it(tmp_path):
    robot = kinetree.load("planar_3r")
    fig = draw_planar_robot(robot, [0.3, -0.5, 0.8])
    [ax] = fig.axes
    _labelled(ax, "x [m]", "y [m]")
    assert ax.get_title().startswith("planar_3r at q = (0.3, -0.5, 0.8)")
    # one link line per joint, through the joint origins of the FK
    T = robot.fk([0.3, -0.5, 0.8])
    xs = np.concatenate([line.get_xdata() for line in ax.lines])
    for p in T[:, :3, 3]:
        assert np.any(np.isclose(xs, p[0]))
    assert len(ax.texts) >= 4  # frame labels {0}, {1}, …
    _written(fig, tmp_path / "robot.png")


def test_spatial_robot_skeleton_in_3d(tmp_path):
    fig = draw_spatial_robot(kinetree.load("lecture_chain"))
    [ax] = fig.axes
    _labelled(ax, "x [m]", "y [m]", "z [m]")
    assert "lecture_chain" in ax.get_title()
    _written(fig, tmp_path / "chain.png")


def test_draw_robot_chooses_by_planarity():
    assert draw_robot(kinetree.load("planar_3r")).axes[0].name == "rectilinear"
    assert draw_robot(kinetree.load("scara")).axes[0].name == "3d"


def test_planar_workspace_with_the_robot_overlaid(tmp_path):
    robot = kinetree.load("planar_3r")
    ws = workspace(robot, samples=50_000)
    fig = plot_workspace(ws, robot, [0.3, -0.5, 0.8])
    ax = fig.axes[0]
    _labelled(ax, "x [m]", "y [m]")
    assert "planar_3r" in ax.get_title() and "area" in ax.get_title() and "m²" in ax.get_title()
    assert ax.images and ax.lines  # density image and robot
    assert "log10" in fig.axes[1].get_ylabel()  # the colour bar
    _written(fig, tmp_path / "ws.png")


def test_spatial_workspace_three_projections_and_a_3d_view(tmp_path):
    robot = kinetree.load("lecture_chain")
    fig = plot_workspace(workspace(robot, samples=20_000, resolution=0.2), robot)
    axes = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    views = [ax for ax in axes if ax.images or ax.name == "3d"]
    assert [ax.get_xlabel() + ax.get_ylabel() for ax in views[:3]] == ["x [m]y [m]", "x [m]z [m]", "y [m]z [m]"]
    assert views[3].name == "3d" and views[3].get_zlabel() == "z [m]"
    assert all("lecture_chain" in ax.get_title() for ax in views)
    assert "lecture_chain" in fig.get_suptitle() and "volume" in fig.get_suptitle()
    _written(fig, tmp_path / "ws3.png")


def test_a_workspace_with_a_metric_is_coloured_by_its_largest_value_per_cell(tmp_path):
    robot = Robot.from_planar("RR", [1.0, 0.5])
    ws = workspace(robot, samples=40_000, resolution=0.05, metric="planar")
    fig = plot_workspace(ws, robot)
    ax = fig.axes[0]
    image = ax.images[0].get_array()
    assert np.nanmax(image) == ws.cell_metric_max.max() and np.nanmin(image) == ws.cell_metric_max.min()
    assert np.count_nonzero(~np.isnan(np.ma.filled(image, np.nan))) == len(ws.cells)
    assert ax.images[0].get_clim() == (0.0, ws.cell_metric_max.max())
    assert "√det(Jₚ Jₚᵀ)" in fig.axes[1].get_ylabel() and "per pixel" in fig.axes[1].get_ylabel()
    assert "in-plane manipulability" in ax.get_title() and "max per pixel" in ax.get_title()
    _written(fig, tmp_path / "ws_metric.png")
    spatial = kinetree.load("scara")
    fig3 = plot_workspace(workspace(spatial, samples=10_000, resolution=0.1, metric="translational"), spatial)
    bars = [ax.get_ylabel() for ax in fig3.axes if ax.get_label() == "<colorbar>"]
    assert len(bars) == 3 and all("√det(Jᵥ Jᵥᵀ) per column" in b for b in bars)
    assert "translational manipulability" in fig3.get_suptitle()
    _written(fig3, tmp_path / "ws3_metric.png")


def test_cspace_of_a_2r_is_coloured_by_reach(tmp_path):
    robot = Robot.from_planar("RR", [1.0, 0.5])
    grid = configuration_grid(robot, quantity="reach", points=50)
    Q2 = grid.q2[:, None]
    np.testing.assert_allclose(grid.values, np.broadcast_to(np.sqrt(1 + 0.25 + np.cos(Q2)), grid.values.shape))
    assert grid.q1[0] > -math.pi and grid.q1[-1] < math.pi
    x = configuration_grid(robot, quantity="x", points=20)
    np.testing.assert_allclose(x.values, np.cos(x.q1)[None, :] + 0.5 * np.cos(x.q1[None, :] + x.q2[:, None]))
    fig = plot_cspace(robot, quantity="phi", points=40)
    ax = fig.axes[0]
    _labelled(ax, "q1 [rad]", "q2 [rad]")
    assert "planar_rr" in ax.get_title()
    assert "[rad]" in fig.axes[1].get_ylabel()
    _written(fig, tmp_path / "cspace.png")


def test_cspace_needs_two_coordinates():
    with pytest.raises(ModelError, match="nq = 2; planar_3r has nq = 3"):
        plot_cspace(kinetree.load("planar_3r"))
    robot = Robot.from_planar("RR", [1.0, 0.5])
    with pytest.raises(ConfigurationError, match="'reach', 'x'"):
        configuration_grid(robot, quantity="speed")


def test_animation_to_gif(tmp_path):
    robot = kinetree.load("planar_3r")
    qs = np.linspace([0.0, 0.0, 0.0], [1.0, -1.0, 1.0], 6)
    fig = animate_robot(robot, qs, tmp_path / "move.gif", fps=10)
    assert fig.axes[0].get_xlabel() == "x [m]"
    with Image.open(tmp_path / "move.gif") as gif:
        assert gif.n_frames == 6
    with pytest.raises(ConfigurationError, match="'.gif', '.mp4'"):
        animate_robot(robot, qs, tmp_path / "move.avi")


def test_spatial_animation(tmp_path):
    robot = kinetree.load("scara")
    qs = np.linspace(robot.neutral_configuration(), robot.neutral_configuration() + 0.3, 3)
    animate_robot(robot, qs, tmp_path / "scara.gif")
    assert (tmp_path / "scara.gif").stat().st_size > 1000
