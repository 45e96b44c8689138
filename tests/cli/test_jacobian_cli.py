"""``kinetree jacobian``: the labelled matrix and metrics, JSON for tools, errors without tracebacks."""

from __future__ import annotations

import json

import numpy as np

import kinetree
from tests.cli._helpers import run


def test_table_rows_columns_and_metrics(capsys):
    code, out, _ = run(capsys, "jacobian", "planar_3r", "--q", "0.3 -0.5 0.8")
    assert code == 0
    lines = out.splitlines()
    assert "Jacobian of 'gripper' (local_world_aligned)" in lines[0]
    assert lines[1].split() == ["theta1", "theta2", "theta3"]
    assert [line.split()[0] for line in lines[2:8]] == ["vx", "vy", "vz", "wx", "wy", "wz"]
    assert "manipulability" in out and "condition number" in out and "singular" not in out.split("value:")[-1]


def test_json_matches_the_library(capsys):
    robot = kinetree.load("scara")
    code, out, _ = run(capsys, "jacobian", "scara", "--q", "theta1=0.5 theta4=0.1", "--link", "tool",
                       "--frame", "local", "--json")
    assert code == 0
    doc = json.loads(out)
    q = robot.configuration({"theta1": 0.5, "theta4": 0.1})
    np.testing.assert_allclose(doc["jacobian"], robot.jacobian(q, "tool", frame="local"), atol=1e-12)
    assert doc["columns"] == list(robot.joint_names) and doc["rows"][0] == "vx" and doc["frame"] == "local"
    assert set(doc["metrics"]) >= {"manipulability", "condition", "sigma_min", "singular"}


def test_singular_configuration_in_json_has_no_infinity(capsys):
    code, out, _ = run(capsys, "jacobian", "planar_3r", "--q", "0 0 0", "--json")
    assert code == 0 and "Infinity" not in out
    assert json.loads(out)["metrics"]["singular"] is True


def test_errors_are_one_line(capsys):
    code, _, err = run(capsys, "jacobian", "scara", "--link", "nosuch")
    assert code == 2 and "links are" in err and "Traceback" not in err
    code, _, err = run(capsys, "jacobian", "scara", "--frame", "body")
    assert code == 2 and "local_world_aligned" in err
