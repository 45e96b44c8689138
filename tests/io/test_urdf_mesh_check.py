"""``check_urdf`` reports each mesh file ``view``/``render`` would not find, at its line; reading never looks."""

from __future__ import annotations

import pytest

from kinetree import ConfigurationError
from kinetree.io.urdf import check_urdf, check_urdf_string, read_urdf, resolve_mesh_path
from tests.io._urdf_helpers import END, ROBOT, doc


def _visual(uri: str) -> str:
    return f'<visual><geometry><mesh filename="{uri}"/></geometry></visual>'


@pytest.fixture
def files(tmp_path, monkeypatch):
    """``robot/r.urdf`` with six meshes (lines 3–8), ``robot/meshes/here.stl``, ``ws/pkg/m.stl``, ``far.stl``."""
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    (tmp_path / "robot" / "meshes").mkdir(parents=True)
    (tmp_path / "robot" / "meshes" / "here.stl").write_text("solid")
    (tmp_path / "ws" / "pkg").mkdir(parents=True)
    (tmp_path / "ws" / "pkg" / "m.stl").write_text("solid")
    (tmp_path / "far.stl").write_text("solid")
    path = tmp_path / "robot" / "r.urdf"
    path.write_text(doc(ROBOT, '<link name="a">',
                        _visual("package://nonexistent_pkg/x.stl"),     # 3: no such package
                        _visual("meshes/missing.stl"),                  # 4: not in the URDF's folder
                        _visual("meshes/here.stl"),                     # 5: found
                        _visual("package://pkg/m.stl"),                 # 6: found with the root ws
                        _visual("package://pkg/gone.stl"),              # 7: the package has no such file
                        f'<collision><geometry><mesh filename="{tmp_path / "far.stl"}"/></geometry></collision>',  # 8
                        "</link>", END))
    return tmp_path, path


def test_each_missing_mesh_is_a_warning_at_its_line(files):
    tmp, path = files
    found = check_urdf(path, package_roots=[tmp / "ws"])
    assert all(d.severity == "warning" and d.file == str(path) for d in found)
    by_line = {d.line: d.message for d in found}
    assert sorted(by_line) == [3, 4, 7, 8]
    assert by_line[3] == ("mesh 'package://nonexistent_pkg/x.stl' not found (searched: " + str(tmp / "ws")
                          + "); hint: --package-root DIR (Python: package_roots=[DIR]) with DIR the folder "
                          "holding package 'nonexistent_pkg'")
    assert by_line[4] == f"mesh 'meshes/missing.stl' not found (searched: {(tmp / 'robot').resolve() / 'meshes/missing.stl'})"
    assert by_line[7] == (f"mesh 'package://pkg/gone.stl' not found: package 'pkg' has no 'gone.stl' "
                          f"(searched: {tmp / 'ws' / 'pkg'})")
    assert "outside the package roots" in by_line[8] and "--package-root" in by_line[8]


def test_exactly_the_meshes_view_would_not_find(files):
    tmp, path = files
    robot = read_urdf(path)
    uris = {v.geometry.line: v.geometry.filename for v in (*robot.links[0].visuals, *robot.links[0].collisions)}
    roots = [tmp / "ws"]
    missing = {line for line, uri in uris.items()
               if resolve_mesh_path(uri, package_roots=roots, base_dir=path.parent.resolve()) is None}
    assert {d.line for d in check_urdf(path, package_roots=roots)} == missing


def test_no_package_roots_says_so(files):
    _, path = files
    (d, *_) = check_urdf(path)
    assert d.line == 3 and "(searched: no package roots given, $ROS_PACKAGE_PATH not set)" in d.message
    assert 6 in {x.line for x in check_urdf(path)}  # without the root, pkg is not found either


def test_ros_package_path_is_searched(files, monkeypatch):
    tmp, path = files
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp / "ws"))
    assert 6 not in {d.line for d in check_urdf(path)}


@pytest.mark.parametrize("meshes, severities", [("warning", {"warning"}), ("error", {"error"}), ("ignore", set())])
def test_meshes_option_sets_the_severity(files, meshes, severities):
    tmp, path = files
    found = check_urdf(path, package_roots=[tmp / "ws"], meshes=meshes)
    assert {d.severity for d in found} == severities
    assert len(found) == (0 if meshes == "ignore" else 4)


def test_a_bad_meshes_value_names_the_valid_ones(files):
    _, path = files
    with pytest.raises(ConfigurationError, match=r"meshes='errors' is not valid; valid values are: 'warning', "
                                                 r"'error', 'ignore'"):
        check_urdf(path, meshes="errors")


def test_reading_never_looks_at_meshes(files):
    _, path = files
    assert read_urdf(path).diagnostics == ()


def test_text_without_a_folder_checks_only_what_it_can():
    text = doc(ROBOT, '<link name="a">', _visual("meshes/m.stl"), _visual("package://nonexistent_pkg/m.stl"),
               _visual("https://example.com/m.stl"), "</link>", END)
    found = {d.line: d.message for d in check_urdf_string(text)}
    assert sorted(found) == [4, 5]  # the relative path has no folder to be looked for in
    assert "kinetree never uses the network" in found[5]


def test_text_with_a_folder_checks_relative_paths(tmp_path, monkeypatch):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    (tmp_path / "m.stl").write_text("solid")
    text = doc(ROBOT, '<link name="a">', _visual("m.stl"), _visual("n.stl"), "</link>", END)
    (d,) = check_urdf_string(text, base_dir=tmp_path)
    assert d.line == 4 and d.message == f"mesh 'n.stl' not found (searched: {tmp_path / 'n.stl'})"


def test_mesh_warnings_come_after_the_errors(files):
    tmp, path = files
    path.write_text(path.read_text().replace("</robot>", '<link name="b"/><joint name="j" type="hinge">'
                                                     '<parent link="a"/><child link="b"/></joint></robot>'))
    found = check_urdf(path, package_roots=[tmp / "ws"])
    assert found[0].severity == "error" and "hinge" in found[0].message and found[0].line == 10
    assert [d.line for d in found[1:]] == [3, 4, 7, 8]
