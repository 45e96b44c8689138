"""The command line: list, info, check, fk; bad input is one line and a non-zero exit, never a traceback."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import kinetree
from kinetree.robots import BUNDLED
from tests.cli._helpers import run


def test_list(capsys):
    code, out, _ = run(capsys, "list")
    assert code == 0
    for name in BUNDLED:
        assert name in out


@pytest.mark.parametrize("name", list(BUNDLED))
def test_info_every_bundled_robot(capsys, name):
    code, out, _ = run(capsys, "info", name)
    assert code == 0
    robot = kinetree.load(name)
    assert f"nq = {robot.nq}" in out
    for link in robot.link_names:
        assert link in out
    assert "└── " in out


def test_info_shows_types_axes_limits(capsys):
    _, out, _ = run(capsys, "info", "urdf_exercise")
    line = next(x for x in out.splitlines() if x.startswith("slide_y"))
    assert "prismatic" in line and " y " in line and "[-1, 1] m" in line
    line = next(x for x in out.splitlines() if x.startswith("tilt_x"))
    assert "revolute" in line and " x " in line and "[-3.14, 3.14] rad" in line


def test_fk_table(capsys):
    code, out, _ = run(capsys, "fk", "planar_3r", "--q", "0.3 -0.5 0.8")
    assert code == 0
    assert "planar_3r" in out
    grip = next(x for x in out.splitlines() if x.startswith("gripper"))
    T = kinetree.load("planar_3r").fk([0.3, -0.5, 0.8], "gripper")
    assert f"{T[0, 3]: .6f}" in grip and f"{T[1, 3]: .6f}" in grip


def test_fk_json_by_name(capsys):
    code, out, _ = run(capsys, "fk", "scara", "--q", "theta1=0.5 theta4=0.1", "--link", "tool", "--json")
    assert code == 0
    doc = json.loads(out)
    assert doc["robot"] == "scara"
    assert doc["q"] == {"theta1": 0.5, "theta2": 0.0, "theta3": 0.0, "theta4": 0.1}
    robot = kinetree.load("scara")
    np.testing.assert_allclose(doc["poses"]["tool"], robot.fk([0.5, 0, 0, 0.1], "tool"), atol=1e-15)
    assert list(doc["poses"]) == ["tool"]


def test_fk_json_all_links(capsys):
    _, out, _ = run(capsys, "fk", "lecture_chain", "--json")
    doc = json.loads(out)
    assert list(doc["poses"]) == list(kinetree.load("lecture_chain").link_names)
    assert np.asarray(doc["poses"]["flange"]).shape == (4, 4)


@pytest.mark.parametrize("argv, words", [
    (["fk", "planar_3r", "--q", "1 2"], ["nq = 3", "theta1"]),
    (["fk", "planar_3r", "--q", "a b c"], ["not", "number"]),
    (["fk", "planar_3r", "--q", "thetaX=1"], ["thetaX", "theta1"]),
    (["fk", "planar_3r", "--link", "hand"], ["hand", "gripper"]),
    (["fk", "no_such_robot"], ["no such file", "planar_3r"]),
    (["info", "/"], ["not a file"]),
])
def test_bad_input_is_one_line(capsys, argv, words):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.startswith("kinetree: error: ") and err.count("\n") == 1
    assert "Traceback" not in err + out
    for w in words:
        assert w in err


def test_check_clean_and_broken(capsys, tmp_path):
    code, out, err = run(capsys, "check", "urdf_exercise")
    assert code == 0 and "0 error(s)" in err
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="r">\n  <link name="a"/>\n  <link name="b"/>\n'
                   '  <joint name="j" type="hinge">\n    <parent link="a"/><child link="b"/>\n  </joint>\n'
                   '  <joint name="k" type="revolute">\n    <parent link="a"/><child link="c"/>\n'
                   '  </joint>\n</robot>\n')
    code, out, err = run(capsys, "check", str(bad))
    assert code == 1
    lines = out.strip().splitlines()
    assert any(x.startswith(f"{bad}:4: error:") and "hinge" in x for x in lines)
    assert any(x.startswith(f"{bad}:7: error:") for x in lines)
    assert "Traceback" not in out + err


def test_console_script_runs_as_a_process():
    proc = subprocess.run([sys.executable, "-m", "kinetree", "fk", "planar_3r", "--q", "1 2"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.startswith("kinetree: error:") and "Traceback" not in proc.stderr


def test_load_errors_print_every_diagnostic(capsys, tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="r">\n<link name="a"/>\n<link name="a"/>\n<link name="b"/>\n'
                   '<joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint>\n</robot>\n')
    code, out, err = run(capsys, "info", str(bad))
    assert code == 2
    assert f"{bad}:3: error: duplicate link name 'a'" in err
    assert f"{bad}:5: error:" in err and "hinge" in err
    assert err.rstrip().endswith("error(s) in the robot description")


def test_lenient_load_prints_its_warnings(capsys, tmp_path):
    path = tmp_path / "nolimit.urdf"
    path.write_text('<robot name="r"><link name="a"/><link name="b"/>\n<joint name="j" type="revolute">'
                    '<parent link="a"/><child link="b"/></joint></robot>')
    code, out, err = run(capsys, "info", str(path), "--lenient")
    assert code == 0 and f"{path}:2: warning:" in err and "no <limit>" in err
    code, out, err = run(capsys, "check", str(path), "--lenient")
    assert code == 0 and "warning" in out


def test_duplicate_q_name(capsys):
    code, _, err = run(capsys, "fk", "planar_3r", "--q", "theta1=1 theta1=2")
    assert code == 2 and "given twice" in err


def test_huge_axis_loads_and_checks_alike(capsys, tmp_path):
    path = tmp_path / "huge.urdf"
    path.write_text('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute">'
                    '<parent link="a"/><child link="b"/><axis xyz="1e308 1e308 0"/>'
                    '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    assert run(capsys, "check", str(path))[0] == 0
    code, out, err = run(capsys, "info", str(path))
    assert code == 0 and "Warning" not in err


@pytest.mark.parametrize("argv, words", [
    (["view", "scara", "--port", "-5"], ["0<=x<=65535"]),
    (["render", "scara", "-o", "s.xyz"], ["valid suffixes", ".png"]),
    (["render", "scara", "-o", "s.png", "--size", "0x0"], ["16 to 8192"]),
    (["dof", "planar_3r", "--tol", "nan"], ["--tol"]),
    (["fk", "--expr", "Rz(q1) Tx(L)", "--param", "L=1", "--param", "L=2"], ["given twice"]),
    (["fk", "planar_3r", "--q", "gripper_joint=1"], ["actuated joint 'gripper_joint'", "theta1"]),
    (["workspace", "planar_3r", "--samples", "100", "--plot", "w.xyz"], ["valid suffixes"]),
])
def test_more_bad_input_is_one_message(capsys, argv, words, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert code == 2 and "Traceback" not in err + out
    for w in words:
        assert w in err
    assert not list(tmp_path.iterdir())  # nothing written


def test_non_utf8_dh_table(capsys, tmp_path):
    bad = tmp_path / "bin.toml"
    bad.write_bytes(b"\xff\xfe\x00garbage")
    code, _, err = run(capsys, "info", str(bad))
    assert code == 2 and "UTF-8" in err


def test_values_outside_the_limits_and_degrees_warn(capsys):
    """A value outside its joint's limits, or an angle of more than a turn, is a warning naming the joint
    (issue "Reliability", item 11); --deg reads the angles in degrees."""
    import numpy as np

    from tests.cli._helpers import run

    code, out, err = run(capsys, "fk", "scara", "--q", "0 0 0 1.5")
    assert code == 0 and "warning: joint 'theta4' = 1.5 m is outside its limits [0, 0.3] m" in err
    code, out, err = run(capsys, "fk", "planar_3r", "--q", "90 0 0")
    assert code == 0 and "'theta1' = 90" in err and "--deg" in err
    code, deg_out, err = run(capsys, "fk", "planar_3r", "--q", "90 0 -45", "--deg", "--json")
    assert code == 0 and err == ""
    _, rad_out, _ = run(capsys, "fk", "planar_3r", "--q", f"{np.pi / 2} 0 {-np.pi / 4}", "--json")
    assert deg_out == rad_out
    code, out, err = run(capsys, "jacobian", "planar_3r", "--q", "theta1=45", "--deg", "--link", "gripper")
    assert code == 0 and err == ""


def _commands(group, prefix=()):
    for name, command in group.commands.items():
        if hasattr(command, "commands"):
            yield from _commands(command, (*prefix, name))
        else:
            yield " ".join((*prefix, name)), command


def test_no_short_alias_reads_as_another_options_name():
    """``-q`` once meant ``--quiet`` in `workspace` while ``--q`` is the configuration: a short alias ``-x``
    of one option may not spell another option's long name ``--x``."""
    from kinetree.cli import cli

    for name, command in _commands(cli):
        for p in command.params:
            for short in (o for o in p.opts + p.secondary_opts if not o.startswith("--")):
                others = {o for other in command.params if other is not p for o in other.opts + other.secondary_opts}
                assert f"-{short}" not in others, f"kinetree {name}: {short} ({p.name}) reads as -{short}"


def test_dash_q_is_not_quiet_and_says_what_was_meant(capsys):
    code, out, err = run(capsys, "workspace", "planar_3r", "--samples", "100", "-q")
    assert code == 2 and out == ""
    assert "No such option '-q'" in err and "'--q'" in err and "'--quiet'" in err
    code, _, err = run(capsys, "fk", "planar_3r", "-q", "0.3 -0.5 0.8")
    assert code == 2 and "No such option '-q'" in err and "Did you mean '--q'?" in err
    code, _, err = run(capsys, "workspace", "planar_3r", "--samples", "100", "--quiet", "--json")
    assert code == 0
