"""Live reload: a changed file is loaded again; a broken edit keeps the last good robot and says
`file:line`; xacro includes are watched too."""

from __future__ import annotations

import os
import shutil

import pytest

from kinetree._errors import Diagnostic, KinetreeError, URDFError
from kinetree.robots import bundled_path
from kinetree.viewer import ModelSource
from kinetree.viewer._reload import Reloader, diagnostics_text, watched_files


def _touch_later(path, text):
    """Write ``text`` with a modification time that certainly differs from the previous one."""
    st = path.stat()
    path.write_text(text)
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 10 ** 9))


@pytest.fixture
def urdf(tmp_path):
    path = tmp_path / "robot.urdf"
    shutil.copy(bundled_path("urdf_exercise"), path)
    return path


def test_poll_reloads_only_on_change_and_survives_a_broken_edit(urdf):
    reloader = Reloader(ModelSource(urdf))
    first = reloader.load()
    assert first.status == "loaded" and first.robot.name == "urdf_exercise"
    assert reloader.poll().status == "unchanged"

    good = urdf.read_text()
    _touch_later(urdf, good.replace('type="prismatic"', 'type="prismatc"'))
    line = next(i for i, t in enumerate(urdf.read_text().splitlines(), 1) if "prismatc" in t)
    broken = reloader.poll()
    assert broken.status == "failed" and broken.robot is first.robot  # the last good robot stays
    assert f"{urdf}:{line}: error: joint 'slide_y'" in broken.diagnostics
    assert reloader.poll().status == "unchanged"

    _touch_later(urdf, good.replace('name="urdf_exercise"', 'name="edited"'))
    fixed = reloader.poll()
    assert fixed.status == "loaded" and fixed.robot.name == "edited" and reloader.diagnostics == ""


def test_removed_file_is_a_diagnostic_not_a_crash(urdf):
    reloader = Reloader(ModelSource(urdf))
    reloader.load()
    urdf.unlink()
    event = reloader.poll()
    assert event.status == "failed" and "no such file" in event.diagnostics


def test_lenient_warnings_are_reported(urdf):
    urdf.write_text(urdf.read_text().replace('<limit lower="-1" upper="1" effort="100" velocity="0.5"/>', ""))
    assert Reloader(ModelSource(urdf)).load().status == "failed"
    event = Reloader(ModelSource(urdf, strict=False)).load()
    assert event.status == "loaded" and any("warning" in w for w in event.warnings)


def test_xacro_includes_are_watched(tmp_path):
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "arm.xacro").write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro">'
                                                  '<xacro:include filename="leaf.xacro"/></robot>')
    (tmp_path / "parts" / "leaf.xacro").write_text("<robot/>")
    main = tmp_path / "robot.urdf.xacro"
    main.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r">'
                    '<xacro:include filename="parts/arm.xacro"/>'
                    "<xacro:include filename=\"$(arg where)/x.xacro\"/><link name=\"base\"/></robot>")
    files = watched_files(main)
    assert files == (main.resolve(), (tmp_path / "parts/arm.xacro").resolve(), (tmp_path / "parts/leaf.xacro").resolve())
    assert watched_files(bundled_path("planar_3r")) == (bundled_path("planar_3r").resolve(),)


def test_diagnostics_text():
    error = URDFError([Diagnostic("r.urdf", 3, "error", "bad"), Diagnostic("r.urdf", 9, "error", "worse")])
    assert diagnostics_text(error) == "r.urdf:3: error: bad\nr.urdf:9: error: worse"
    assert diagnostics_text(KinetreeError("plain")) == "plain"
    assert diagnostics_text(FileNotFoundError(2, "No such file or directory", "x.urdf")) == \
        "x.urdf: No such file or directory"
    assert diagnostics_text(RuntimeError("boom")) == "internal error: RuntimeError: boom"
