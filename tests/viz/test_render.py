"""`render` and `kinetree render`: a picture without a browser (matplotlib, Agg)."""

from __future__ import annotations

import numpy as np
from click.testing import CliRunner
from PIL import Image

import kinetree
from kinetree.cli._viewer import render as render_command
from kinetree.viz import render


def _image(path) -> np.ndarray:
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


def _two_placeholders(tmp_path):
    """A robot whose link 'base' names a missing mesh and whose link 'other' an unreadable one."""
    from tests.viewer._robots import two_placeholder_urdf

    return kinetree.load(two_placeholder_urdf(tmp_path))


def test_placeholders_are_labelled_in_the_picture_and_listed(tmp_path, capsys):
    from kinetree.viz._render import _picture

    robot = _two_placeholders(tmp_path)
    fig = _picture(robot, None, "visual", (), (400, 300), 25.0, -60.0, None)
    labels = [t.get_text() for t in fig.axes[0].texts]  # the two links are at one point: one label
    assert labels == ["missing: gone.stl (link base)\nunreadable: junk.stl (link other)"]
    (caption,) = [t.get_text() for t in fig.texts]
    assert caption == ("magenta: 2 mesh(es) that did not load: missing: gone.stl (link base), "
                       "unreadable: junk.stl (link other)")
    capsys.readouterr()
    render(robot, tmp_path / "r.png", size=(400, 300))
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 3 and "link 'base' visual 0: mesh 'nowhere/gone.stl' not found" in err[0]
    assert "link 'other' visual 0" in err[1] and "could not be read" in err[1]
    assert err[2] == "kinetree render: 2 mesh(es) drawn as labelled magenta placeholders"


def test_no_caption_without_placeholders():
    from kinetree.viz._render import _picture

    fig = _picture(kinetree.load("urdf_exercise"), None, "visual", (), (300, 300), 25.0, -60.0, None)
    assert len(fig.texts) == 0 and len(fig.axes[0].texts) == 0


def test_placeholder_caption_names_the_first_few():
    from kinetree.viz._render import placeholder_caption

    text = placeholder_caption([f"missing: m{i}.stl (link l{i})" for i in range(6)])
    assert text.startswith("magenta: 6 mesh(es) that did not load: missing: m0.stl (link l0), ")
    assert "m3.stl" in text and "m4.stl" not in text and text.endswith(", and 2 more (see the warnings)")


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
