"""The viser layer in-process (no browser): sliders drive the link frames, the buttons, the lazy
collision geometry, reload that keeps slider values, and a broken edit that keeps the last good robot."""

from __future__ import annotations

import shutil
import socket
import time

import numpy as np
import pytest
from click.testing import CliRunner

import kinetree
import kinetree.viewer
from kinetree.cli._viewer import view as view_command
from kinetree.robots import bundled_path
from kinetree.viewer import ModelSource, Viewer
from kinetree.viewer._page import status_html


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def urdf(tmp_path):
    path = tmp_path / "robot.urdf"
    shutil.copy(bundled_path("urdf_exercise"), path)
    return path


def _wait(condition, timeout=10.0):
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.05)


def test_sliders_buttons_and_toggles(urdf):
    with Viewer(ModelSource(urdf), port=_port(), watch=False) as viewer:
        assert viewer.url.startswith("http://127.0.0.1:")
        assert np.allclose(viewer.q, 0) and viewer.ready_seconds < 2
        viewer.set_sliders({"slide_y": 0.5, "tilt_x": 9.0})
        assert np.allclose(viewer.q, [0.5, 0.0, 3.14])  # clipped to the limit
        carriage = viewer._frames[viewer.robot.link_index("carriage")]
        assert np.allclose(carriage.position, (0, 0.5, 0.1))
        assert "T_base_tool" in viewer._readout.content

        viewer._button("random")
        q = viewer.q
        assert np.all(q >= viewer.robot.lower_limits) and np.all(q <= viewer.robot.upper_limits)
        viewer._button("zero")
        assert np.allclose(viewer.q, 0)

        viewer._select("column")
        assert "T_base_column" in viewer._readout.content
        assert viewer._collision_handles is None  # loaded on first use
        viewer._show_collision.value = True
        assert len(viewer._collision_handles) == 5
        viewer._show_frames.value = True
        assert all(f.show_axes for f in viewer._frames)


def test_reload_keeps_slider_values_and_survives_broken_edits(urdf):
    good = urdf.read_text()
    with Viewer(ModelSource(urdf), port=_port(), poll_interval=0.05) as viewer:
        viewer.set_sliders({"slide_y": 0.7, "turn_z": 1.0})
        urdf.write_text(good.replace('type="prismatic"', 'type="prismatc"'))
        _wait(lambda: viewer.diagnostics)
        assert f"{urdf}:" in viewer.diagnostics and "prismatc" in viewer.diagnostics
        assert viewer.robot.name == "urdf_exercise" and "does not load" in viewer._status.content
        assert viewer.slider_values()["slide_y"] == pytest.approx(0.7)

        urdf.write_text(good.replace('name="turn_z"', 'name="turn"').replace('name="urdf_exercise"', 'name="edited"'))
        _wait(lambda: viewer.robot.name == "edited" and not viewer.diagnostics and viewer._specs[1].label == "turn")
        assert viewer.diagnostics == "" and not viewer._status.visible
        values = viewer.slider_values()
        assert values["slide_y"] == pytest.approx(0.7) and values["turn"] == 0.0 and "turn_z" not in values


def _page_titles(viewer) -> list[str]:
    """The tab titles the server has queued for its pages, oldest first (what a page that connects runs)."""
    from viser._messages import RunJavascriptMessage

    buffer = viewer.server._websock_server.get_message_buffer()
    return [m.source for _, m in sorted(buffer.message_from_id.items())
            if isinstance(m, RunJavascriptMessage) and m.source.startswith("document.title")]


def test_page_title_names_the_robot(urdf):
    good = urdf.read_text()
    with Viewer(ModelSource(urdf), port=_port(), watch=False) as viewer:
        assert viewer.page_title == "kinetree — urdf_exercise"
        assert _page_titles(viewer)[-1] == 'document.title = "kinetree \\u2014 urdf_exercise";'
        urdf.write_text(good.replace('name="urdf_exercise"', 'name="edited"'))
        viewer.reload()
        assert viewer.page_title == "kinetree — edited"
        assert _page_titles(viewer)[-1] == 'document.title = "kinetree \\u2014 edited";'
    urdf.write_text(good.replace("</robot>", ""))
    with Viewer(ModelSource(urdf), port=_port(), watch=False) as viewer:  # nothing loads: the file's name
        assert viewer.page_title == "kinetree — robot.urdf"
    with Viewer(kinetree.load("planar_3r"), port=_port(), watch=False) as viewer:
        assert viewer.page_title == "kinetree — planar_3r"


def test_reload_says_what_it_did_in_the_terminal(urdf, capsys):
    good = urdf.read_text()
    with Viewer(ModelSource(urdf), port=_port(), watch=False) as viewer:
        capsys.readouterr()
        urdf.write_text(good.replace('name="urdf_exercise"', 'name="edited"'))
        assert viewer.reload() == "loaded"
        assert capsys.readouterr().err == "kinetree view: reloaded robot.urdf: 'edited', 6 links, nq = 3\n"
        urdf.write_text(good.replace('type="prismatic"', 'type="prismatc"'))
        line = next(i for i, text in enumerate(urdf.read_text().splitlines(), 1) if "prismatc" in text)
        assert viewer.reload() == "failed"
        err = capsys.readouterr().err
        assert err.startswith(f"kinetree view: reload failed: {urdf}:{line}: error: ")
        assert err.endswith("; keeping the previous model\n") and "prismatc" in err and err.count("\n") == 1


def test_an_internal_error_while_reloading_is_said_in_the_page_and_the_terminal(urdf, capsys, monkeypatch):
    with Viewer(ModelSource(urdf), port=_port(), poll_interval=0.05) as viewer:
        def boom(*args):
            raise RuntimeError("boom")

        monkeypatch.setattr(viewer, "_install", boom)
        urdf.write_text(urdf.read_text().replace('name="urdf_exercise"', 'name="edited"'))
        _wait(lambda: viewer.diagnostics)
        assert viewer.diagnostics == "internal error while reloading: RuntimeError: boom"
    assert "kinetree view: internal error while reloading: RuntimeError: boom\n" in capsys.readouterr().err


def test_reload_line_lists_every_diagnostic():
    from kinetree.viewer._page import reload_line

    text = reload_line("r.urdf", None, "r.urdf:3: error: one\nr.urdf:9: error: two", has_robot=False)
    assert text == "kinetree view: reload failed: r.urdf:3: error: one; nothing to show yet\n  r.urdf:9: error: two"


def test_missing_mesh_shows_a_warning(tmp_path):
    from tests.viewer._robots import mesh_robot

    path = tmp_path / "r.urdf"
    path.write_text(mesh_robot("gone.stl"))
    with Viewer(ModelSource(path), port=_port(), watch=False) as viewer:
        assert viewer._status.visible and "gone.stl" in viewer._status.content
        assert len(viewer.warnings) == 1


def test_first_load_broken_then_fixed(urdf):
    good = urdf.read_text()
    urdf.write_text(good.replace("</robot>", ""))
    with Viewer(ModelSource(urdf), port=_port(), poll_interval=0.05) as viewer:
        assert viewer.robot is None and viewer.diagnostics
        urdf.write_text(good)
        _wait(lambda: viewer.robot is not None)


def test_view_a_robot_object_without_blocking():
    viewer = kinetree.viewer.view(kinetree.load("planar_3r"), port=_port(), block=False)
    try:
        assert viewer.robot.name == "planar_3r"
        with pytest.raises(kinetree.KinetreeError, match="needs a file"):
            viewer.reload()
    finally:
        viewer.close()


def test_status_html_escapes_and_wraps():
    text = status_html("a.urdf:3: error: <bad> & worse", ["w1"], True)
    assert "&lt;bad&gt; &amp; worse" in text and "pre-wrap" in text and "1 warning(s)" in text
    assert status_html("", (), True) == ""


def test_cli_view_prints_the_url_and_exits(urdf):
    result = CliRunner().invoke(view_command, [str(urdf), "--port", str(_port()), "--exit-after", "0.3"])
    assert result.exit_code == 0, result.output
    assert "viewing urdf_exercise at http://127.0.0.1:" in result.output


def test_cli_view_expression():
    result = CliRunner().invoke(view_command, ["--expr", "Rz(q1) Tx(0.5)", "--port", str(_port()),
                                               "--exit-after", "0.2"])
    assert result.exit_code == 0, result.output
    assert "viewing expression at" in result.output


_ARM = """<robot name="arm">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="arm">
    <visual><origin xyz="0.5 0 0"/><geometry><box size="1 0.1 0.1"/></geometry></visual>
    <collision><origin xyz="0.5 0 0"/><geometry><box size="1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
"""


def test_obstacles_are_shown_and_colliding_links_turn_red_as_the_sliders_move(tmp_path):
    from kinetree.collision import Scene

    pytest.importorskip("coal")
    path = tmp_path / "arm.urdf"
    path.write_text(_ARM)
    T = np.eye(4)
    T[:3, 3] = (0.0, 0.7, 0.2)  # a post the arm meets at swing = π/2
    scene = Scene().with_box("post", (0.2, 0.2, 0.6), T).with_points("cloud", [[2, 2, 0], [2, 2.2, 0]], 0.05)
    with Viewer(ModelSource(path), port=_port(), watch=False, scene=scene) as viewer:
        overlay = viewer.collisions
        assert set(overlay._obstacles) == {"post", "cloud"} and viewer._check_collisions.value
        assert len(overlay._obstacles["cloud"]) == 1  # a point cloud is one mesh of balls
        arm = [h for h, _ in overlay._links["arm"]]
        assert "free" in viewer._collision_line.content and "mm" in viewer._collision_line.content
        viewer.set_sliders({"swing": 1.5708})
        assert overlay.pairs == [("arm", "post")]
        assert "in collision" in viewer._collision_line.content and "`arm`–`post`" in viewer._collision_line.content
        assert all(tuple(h.color) == (230, 26, 26) for h in arm)
        assert tuple(overlay._obstacles["post"][0].color) == (230, 26, 26)
        viewer.set_sliders({"swing": 0.0})
        assert overlay.pairs == [] and all(tuple(h.color) != (230, 26, 26) for h in arm)
        viewer._check_collisions.value = False
        viewer.set_sliders({"swing": 1.5708})
        assert overlay.pairs == [] and viewer._collision_line.content == ""
        assert all(tuple(h.color) != (230, 26, 26) for h in arm)


def test_cli_view_takes_a_scene_and_an_srdf(tmp_path, capsys):
    from tests.cli._helpers import run

    pytest.importorskip("coal")
    path = tmp_path / "arm.urdf"
    path.write_text(_ARM)
    scene = tmp_path / "scene.yaml"
    scene.write_text("world:\n  collision_objects:\n    - id: post\n      primitives:\n        - type: box\n"
                     "          dimensions: [0.2, 0.2, 0.6]\n      primitive_poses:\n"
                     "        - position: [0, 0.7, 0.2]\n          orientation: [0, 0, 0, 1]\n")
    srdf = tmp_path / "arm.srdf"
    srdf.write_text('<robot name="arm"><disable_collisions link1="base" link2="arm" reason="Adjacent"/></robot>')
    result = CliRunner().invoke(view_command, [str(path), "--scene", str(scene), "--srdf", str(srdf),
                                               "--port", str(_port()), "--exit-after", "0.5", "--no-watch"])
    assert result.exit_code == 0, result.output
    assert "viewing arm at http://127.0.0.1:" in result.output
    code, _, err = run(capsys, "view", str(path), "--scene", str(tmp_path / "none.yaml"), "--port", str(_port()),
                       "--exit-after", "0.1")
    assert code == 2 and "none.yaml: cannot read the scene" in err and "Traceback" not in err


def test_a_path_plays_on_a_time_slider(tmp_path):
    path_file = tmp_path / "arm.urdf"
    path_file.write_text(_ARM)
    path = np.array([[0.0], [1.0], [-0.5]])
    with Viewer(ModelSource(path_file), port=_port(), watch=False, path=path) as viewer:
        player = viewer.player
        player.show(1.5)
        assert np.allclose(viewer.q, [0.25])  # half-way from waypoint 1 to 2
        player.seconds = 0.2
        player.play(block=True)
        assert np.allclose(viewer.q, [-0.5]) and player.slider.value == 2
    with pytest.raises(kinetree.ConfigurationError, match=r"a path to play is \(K, 1\) configurations"):
        Viewer(ModelSource(path_file), port=_port(), watch=False, path=np.zeros((3, 2))).close()
