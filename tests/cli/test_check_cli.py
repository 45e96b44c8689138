"""``kinetree check`` (meshes, --json), ``info --json``, ``list --json``, and a mechanism given where a robot is
expected: each tested by parsing what the command prints."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

import kinetree
from kinetree import ModelError
from kinetree.io import ExpressionError, expression_of
from kinetree.joints import JointType
from kinetree.robots import BUNDLED
from tests.cli._helpers import run

EXAMPLES = Path(__file__).parent.parent.parent / "examples" / "mechanisms"
DATA = Path(__file__).parent.parent / "data"
FOUR_BAR = EXAMPLES / "lecture_4_four_bar.toml"


@pytest.fixture
def meshy(tmp_path, monkeypatch):
    """``r.urdf``: a package:// mesh of no known package (line 3), a missing relative one (line 4), a found one
    (line 5); ``ws/pkg/x.stl`` makes the first one found with ``--package-root ws``."""
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    (tmp_path / "here.stl").write_text("solid")
    (tmp_path / "ws" / "nonexistent_pkg").mkdir(parents=True)
    (tmp_path / "ws" / "nonexistent_pkg" / "x.stl").write_text("solid")
    path = tmp_path / "r.urdf"
    path.write_text('<robot name="r">\n<link name="a">\n'
                    '<visual><geometry><mesh filename="package://nonexistent_pkg/x.stl"/></geometry></visual>\n'
                    '<collision><geometry><mesh filename="meshes/missing.stl"/></geometry></collision>\n'
                    '<visual><geometry><mesh filename="here.stl"/></geometry></visual>\n'
                    "</link>\n</robot>\n")
    return path


# -- unresolved meshes ------------------------------------------------------------------------------------


def test_check_warns_about_each_missing_mesh_at_its_line(capsys, meshy):
    code, out, err = run(capsys, "check", str(meshy))
    assert code == 0 and "0 error(s), 2 warning(s)" in err
    first, second = out.strip().splitlines()
    assert first.startswith(f"{meshy}:3: warning: mesh 'package://nonexistent_pkg/x.stl' not found (searched: ")
    assert first.endswith("hint: --package-root DIR (Python: package_roots=[DIR]) with DIR the folder holding "
                          "package 'nonexistent_pkg'")
    assert second == (f"{meshy}:4: warning: mesh 'meshes/missing.stl' not found "
                      f"(searched: {meshy.parent.resolve() / 'meshes' / 'missing.stl'})")


def test_check_meshes_error_fails_and_ignore_is_silent(capsys, meshy):
    code, out, err = run(capsys, "check", str(meshy), "--meshes", "error")
    assert code == 1 and "2 error(s), 0 warning(s)" in err
    assert [line.split(": ")[1] for line in out.strip().splitlines()] == ["error", "error"]
    code, out, err = run(capsys, "check", str(meshy), "--meshes", "ignore")
    assert code == 0 and out == "" and "0 error(s), 0 warning(s)" in err
    code, _, err = run(capsys, "check", str(meshy), "--meshes", "errors")
    assert code == 2 and "'warning', 'error', 'ignore'" in err


def test_check_package_root_finds_the_package(capsys, meshy):
    code, out, _ = run(capsys, "check", str(meshy), "--package-root", str(meshy.parent / "ws"))
    assert code == 0 and [line.split(":")[1] for line in out.strip().splitlines()] == ["4"]


def test_check_xacro_looks_for_relative_meshes_in_its_folder(capsys, tmp_path, monkeypatch):
    pytest.importorskip("xacro")
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    (tmp_path / "here.stl").write_text("solid")
    path = tmp_path / "r.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n<link name="a">\n'
                    '<visual><geometry><mesh filename="here.stl"/></geometry></visual>\n'
                    '<visual><geometry><mesh filename="gone.stl"/></geometry></visual>\n</link>\n</robot>\n')
    code, out, _ = run(capsys, "check", str(path))
    assert code == 0
    (line,) = out.strip().splitlines()
    assert "(as expanded by xacro)" in line and "warning: mesh 'gone.stl' not found" in line


# -- --json ----------------------------------------------------------------------------------------------


def test_check_json_lists_every_diagnostic(capsys, meshy):
    meshy.write_text(meshy.read_text().replace("</robot>", '<link name="b"/>\n<joint name="j" type="hinge">'
                                               '<parent link="a"/><child link="bb"/></joint>\n</robot>'))
    code, out, err = run(capsys, "check", str(meshy), "--json")
    assert code == 1 and err == ""
    doc = json.loads(out)
    assert set(doc) == {"model", "errors", "warnings", "diagnostics"}
    assert (doc["model"], doc["errors"], doc["warnings"]) == (str(meshy), 2, 2)
    for d in doc["diagnostics"]:
        assert set(d) == {"file", "line", "column", "severity", "message"}
        assert d["file"] == str(meshy) and d["column"] is None
    assert [(d["line"], d["severity"]) for d in doc["diagnostics"]] == [(8, "error"), (8, "error"), (3, "warning"),
                                                                        (4, "warning")]
    assert doc["diagnostics"][1]["message"].endswith("did you mean 'b'?")


def test_check_json_has_the_column_of_an_xml_syntax_error(capsys, tmp_path):
    path = tmp_path / "broken.urdf"
    path.write_text('<robot name="r">\n  <link name="a"</robot>\n')
    code, out, _ = run(capsys, "check", str(path), "--json")
    (d,) = json.loads(out)["diagnostics"]
    assert code == 1 and (d["line"], d["column"], d["severity"]) == (2, 17, "error")
    assert d["message"].startswith("XML syntax error")


def test_check_json_clean(capsys):
    code, out, _ = run(capsys, "check", "urdf_exercise", "--json")
    assert code == 0 and json.loads(out) == {"model": "urdf_exercise", "errors": 0, "warnings": 0, "diagnostics": []}


def test_list_json(capsys):
    code, out, _ = run(capsys, "list", "--json")
    assert code == 0
    assert json.loads(out) == {"robots": [{"name": n, "description": d} for n, d in BUNDLED.items()]}


@pytest.mark.parametrize("name", list(BUNDLED) + [str(DATA / "puma560_dh.toml")])
def test_info_json_is_the_robot(capsys, name):
    code, out, _ = run(capsys, "info", name, "--json")
    assert code == 0
    doc = json.loads(out)
    robot = kinetree.load(name)
    assert set(doc) == {"name", "root", "nq", "dof", "links", "q", "joints", "expression"}
    assert (doc["name"], doc["root"], doc["nq"], doc["dof"]) == (robot.name, robot.root_link, robot.nq, robot.dof)
    assert doc["links"] == list(robot.link_names) and doc["q"] == list(robot.joint_names)
    assert [j["name"] for j in doc["joints"]] == list(robot.all_joint_names)
    for j, joint in zip(doc["joints"], robot.joints):
        assert set(j) == {"name", "type", "parent", "child", "axis", "origin", "limits", "mimic", "q"}
        assert (j["type"], j["parent"], j["child"]) == (joint.type.value, joint.parent, joint.child)
        T = robot.relative_pose(robot.neutral_configuration(), joint.parent, joint.child) if joint.nq == 0 else None
        if T is not None:  # a fixed joint: its origin is the pose of the child in the parent
            assert j["origin"]["xyz"] == pytest.approx(T[:3, 3].tolist(), abs=1e-12)
        if joint.type in (JointType.REVOLUTE, JointType.PRISMATIC):
            s = robot.q_slice(joint.name) if joint.nq else None
            lower, upper = j["limits"]["lower"], j["limits"]["upper"]
            assert (lower, upper) == (joint.limits.lower, joint.limits.upper)
            if s is not None:
                assert j["q"] == {"start": s.start, "count": 1}
                assert (robot.lower_limits[s.start], robot.upper_limits[s.start]) == (lower, upper)
        else:
            assert j["limits"] is None
    try:
        expression = expression_of(robot)
    except (ExpressionError, ModelError):
        expression = None
    assert doc["expression"] == expression


def test_info_json_of_mimic_and_unbounded_joints(capsys, tmp_path):
    path = tmp_path / "m.urdf"
    path.write_text('<robot name="m"><link name="a"/><link name="b"/><link name="c"/>'
                    '<joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 2"/></joint>'
                    '<joint name="j2" type="revolute"><parent link="b"/><child link="c"/>'
                    '<origin xyz="1 0 0" rpy="0 0 0.5"/><limit lower="-1" upper="1" effort="3" velocity="4"/>'
                    '<mimic joint="j1" multiplier="2" offset="0.1"/></joint></robot>')
    _, out, _ = run(capsys, "info", str(path), "--json")
    j1, j2 = json.loads(out)["joints"]
    assert j1["axis"] == [0.0, 0.0, 1.0] and j1["limits"] is None and j1["q"] == {"start": 0, "count": 1}
    assert j2["mimic"] == {"joint": "j1", "multiplier": 2.0, "offset": 0.1} and j2["q"] is None
    assert j2["limits"] == {"lower": -1.0, "upper": 1.0, "effort": 3.0, "velocity": 4.0, "unit": "rad"}
    assert j2["origin"] == {"xyz": [1.0, 0.0, 0.0], "rpy": [0.0, 0.0, pytest.approx(0.5, abs=1e-15)]}
    assert not any(isinstance(v, float) and math.isinf(v) for v in j1.values())


# -- a mechanism where a robot is expected --------------------------------------------------------------------


@pytest.mark.parametrize("command", ["fk", "info", "jacobian", "convert", "ik", "view", "render"])
def test_a_mechanism_toml_points_to_dof(capsys, tmp_path, command):
    extra = {"ik": ["--xyz", "0 0 0"], "render": ["-o", str(tmp_path / "x.png")]}.get(command, [])
    code, out, err = run(capsys, command, str(FOUR_BAR), *extra)
    if command == "render" and "matplotlib" in err:
        pytest.skip("render needs matplotlib")
    assert code == 2 and out == "" and "Traceback" not in err
    assert err == (f"kinetree: error: {FOUR_BAR} is a mechanism description, not a robot (`kinetree {command}` "
                   f"takes a URDF, xacro or DH-table file or a bundled robot); use `kinetree dof {FOUR_BAR}`\n")


def test_a_dh_table_is_no_mechanism(capsys, tmp_path):
    assert run(capsys, "fk", str(DATA / "puma560_dh.toml"))[0] == 0
    broken = tmp_path / "broken_dh.toml"  # a DH table missing its convention: the DH reader's error
    broken.write_text('[[joint]]\ntype = "R"\na = 0.1\nalpha = 0.0\nd = 0.2\n')
    code, _, err = run(capsys, "fk", str(broken))
    assert code == 2 and "convention" in err and "kinetree dof" not in err


def test_check_reads_a_mechanism(capsys, tmp_path):
    code, out, err = run(capsys, "check", str(FOUR_BAR))
    assert code == 0 and out == "" and "0 error(s), 0 warning(s)" in err
    bad = tmp_path / "bad.toml"
    bad.write_text(FOUR_BAR.read_text().replace('ground = "ground"', 'ground = "grund"'))
    code, out, _ = run(capsys, "check", str(bad), "--json")
    (d,) = json.loads(out)["diagnostics"]
    assert code == 1 and d["severity"] == "error" and d["message"].endswith("did you mean 'ground'?")


def test_unknown_bundled_robot_suggests_the_close_one(capsys):
    code, _, err = run(capsys, "info", "scra")
    assert code == 2 and err.rstrip().endswith("did you mean 'scara'?")
    code, _, err = run(capsys, "fk", "scara", "--link", "tol")
    assert code == 2 and err.rstrip().endswith("did you mean 'tool'?")
    code, _, err = run(capsys, "fk", "scara", "--q", "theta11=0.2")
    assert code == 2 and err.rstrip().endswith("did you mean 'theta1'?")


def test_check_json_of_a_file_that_cannot_be_read_is_still_json(capsys, tmp_path):
    for model in (str(tmp_path / "missing.urdf"), str(tmp_path)):
        code, out, err = run(capsys, "check", model, "--json")
        doc = json.loads(out)
        assert code == 2 and err == "" and doc["errors"] == 1 and doc["model"] == model
        (d,) = doc["diagnostics"]
        assert d["severity"] == "error" and d["line"] is None and d["message"]
    code, out, err = run(capsys, "check", str(tmp_path / "missing.urdf"))  # without --json: the one line
    assert code == 2 and out == "" and err.startswith("kinetree: error:")
