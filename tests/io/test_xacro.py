"""xacro files: expanded with the xacro package, $(find) only against the caller's roots, errors as kinetree errors."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree import KinetreeError
from kinetree.io import XacroError

pytest.importorskip("xacro")

MAIN = """<?xml version="1.0"?>
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="length" default="0.5"/>
  <xacro:property name="L" value="$(arg length)"/>
  <xacro:include filename="$(find my_pkg)/urdf/macros.xacro"/>
  <link name="base"/>
  <xacro:segment name="a" parent="base" z="${L}"/>
  <xacro:segment name="b" parent="a" z="${2*L}"/>
</robot>
"""
MACROS = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="segment" params="name parent z">
    <link name="${name}"/>
    <joint name="${name}_joint" type="revolute">
      <parent link="${parent}"/><child link="${name}"/><origin xyz="0 0 ${z}"/>
      <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
    </joint>
  </xacro:macro>
</robot>
"""


@pytest.fixture
def package(tmp_path):
    urdf = tmp_path / "ws" / "my_pkg" / "urdf"
    urdf.mkdir(parents=True)
    (urdf / "arm.urdf.xacro").write_text(MAIN)
    (urdf / "macros.xacro").write_text(MACROS)
    return tmp_path / "ws", urdf / "arm.urdf.xacro"


def _expected_tip(L: float, q: np.ndarray) -> np.ndarray:
    from kinetree.spatial import Ry, Tz

    return (Tz(L) @ Ry(q[0]) @ Tz(2 * L) @ Ry(q[1])).as_matrix()


def test_load_with_args_and_package_roots(package):
    root, path = package
    robot = kinetree.load(path, args={"length": 0.3}, package_roots=[root])
    assert robot.joint_names == ("a_joint", "b_joint")
    q = np.array([0.4, -0.7])
    np.testing.assert_allclose(robot.fk(q, "b"), _expected_tip(0.3, q), atol=1e-15)
    default = kinetree.load(path, package_roots=[root])
    np.testing.assert_allclose(default.fk(q, "b"), _expected_tip(0.5, q), atol=1e-15)


def test_ros_package_path(package, monkeypatch):
    root, path = package
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(root))
    assert kinetree.load(path).nq == 2


def test_unknown_package_says_where_it_looked(package, monkeypatch):
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    _, path = package
    with pytest.raises(XacroError) as info:
        kinetree.load(path)
    assert str(path) in str(info.value) and "my_pkg" in str(info.value) and "package_roots" in str(info.value)


def test_undefined_argument(tmp_path):
    path = tmp_path / "r.xacro"
    path.write_text('<robot name="$(arg nm)" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="a"/></robot>')
    with pytest.raises(XacroError, match=r"undefined substitution argument nm"):
        kinetree.load(path)
    assert kinetree.load(path, args={"nm": "named"}).name == "named"


def test_macro_error_and_xml_error(tmp_path):
    bad = tmp_path / "bad.xacro"
    bad.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:macro name="m" params="a">'
                   '<link name="${a*zz}"/></xacro:macro><xacro:m a="1"/></robot>')
    with pytest.raises(XacroError, match=r"bad.xacro: xacro: name 'zz' is not defined"):
        kinetree.load(bad)
    broken = tmp_path / "broken.xacro"
    broken.write_text('<robot name="r"><link name="a"></robot>')
    with pytest.raises(XacroError, match="mismatched tag"):
        kinetree.load(broken)


def test_expanded_urdf_is_checked_strictly(tmp_path):
    path = tmp_path / "r.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="a"/><link name="b"/>'
                    '<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>')
    with pytest.raises(kinetree.URDFError) as info:
        kinetree.load(path)
    assert "as expanded by xacro" in str(info.value) and "no <limit>" in str(info.value)
    assert kinetree.load(path, strict=False).nq == 1


def test_args_on_a_plain_urdf_are_an_error():
    with pytest.raises(KinetreeError, match="apply to .xacro files only"):
        kinetree.load("planar_3r", args={"x": 1})


def test_cli_check_and_info_on_xacro(package, monkeypatch, capsys):
    from kinetree.cli import main

    root, path = package
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(root))
    with pytest.raises(SystemExit) as info:
        main(["check", str(path)])
    assert info.value.code == 0
    capsys.readouterr()
    main(["fk", str(path), "--q", "0 0", "--link", "b", "--json"])  # returns normally on success
    assert '"b"' in capsys.readouterr().out


def test_package_roots_expand_the_home_folder(package, monkeypatch, capsys):
    """``package_roots=["~/ws"]`` and ``--package-root "~/ws"`` (quoted: no shell expansion) as a shell would."""
    from kinetree.cli import main

    root, path = package
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.setenv("HOME", str(root.parent))
    assert kinetree.load(path, package_roots=["~/ws"]).nq == 2
    monkeypatch.setenv("ROS_PACKAGE_PATH", "~/ws")
    assert kinetree.load(path).nq == 2
    monkeypatch.delenv("ROS_PACKAGE_PATH")
    with pytest.raises(SystemExit) as info:
        main(["check", str(path), "--package-root", "~/ws"])
    assert info.value.code == 0, capsys.readouterr()


def test_cli_arg_that_is_not_utf8(tmp_path, capsys):
    from kinetree.cli import main

    path = tmp_path / "r.urdf.xacro"
    path.write_text('<?xml version="1.0"?>\n<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
                    '<xacro:arg name="prefix" default=""/><link name="$(arg prefix)base"/></robot>\n')
    with pytest.raises(SystemExit) as info:
        main(["check", str(path), "--arg", "prefix=\udcff"])  # what Python makes of the byte 0xff in argv
    out = capsys.readouterr()
    assert info.value.code == 2 and "not valid UTF-8" in out.err and "Traceback" not in out.err
