"""`render` and `kinetree render`: a picture without a browser (matplotlib, Agg)."""

from __future__ import annotations

import numpy as np
from click.testing import CliRunner
from PIL import Image

import kinetree
from kinetree.cli._viewer import render as render_command
from kinetree.viz import render


def _image(path) -> np.ndarray:  # noqa: ANN001
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"), dtype=int)


def test_render_draws_the_robot_in_its_colours(tmp_path):
    out = render(kinetree.load("urdf_exercise"), tmp_path / "r.png", [0.3, 0.8, 0.6], size=(400, 300))
    pixels = _image(out)
    assert pixels.shape == (300, 400, 3)
    red = (pixels[..., 0] > 120) & (pixels[..., 1] < 90) & (pixels[..., 2] < 90)
    assert red.sum() > 200  # the red cylinders


def test_render_configuration_changes_the_picture(tmp_path):
    robot = kinetree.load("urdf_exercise")
    a = _image(render(robot, tmp_path / "a.png", [0, 0, 0], size=(300, 300)))
    b = _image(render(robot, tmp_path / "b.png", [0, 0, 1.2], size=(300, 300)))
    assert (np.abs(a - b).sum(axis=-1) > 60).mean() > 0.005


def test_robot_without_geometry_is_drawn_as_a_skeleton(tmp_path):
    from kinetree.io._expression import robot_from_expression

    robot = robot_from_expression("Rz(q1) Tx(0.5) Rz(q2) Tx(0.3)", {})
    pixels = _image(render(robot, tmp_path / "s.svg.png", [0.3, 0.5], size=(300, 300)))
    assert (pixels.sum(axis=-1) < 300).sum() > 100


def test_cli_render(tmp_path):
    out = tmp_path / "robot.png"
    result = CliRunner().invoke(render_command, ["urdf_exercise", "--q", "tilt_x=0.5", "-o", str(out),
                                                 "--size", "320x240"])
    assert result.exit_code == 0, result.output
    assert _image(out).shape == (240, 320, 3)
    bad = CliRunner().invoke(render_command, ["urdf_exercise", "-o", str(out), "--size", "big"])
    assert bad.exit_code != 0 and "WIDTHxHEIGHT" in str(bad.exception)


def test_render_lives_in_viz_only():
    import kinetree.viewer
    import kinetree.viz

    assert "render" in kinetree.viz.__all__ and "render" not in kinetree.viewer.__all__
    assert not hasattr(kinetree.viewer, "render")
