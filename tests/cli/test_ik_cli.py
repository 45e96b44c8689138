"""``kinetree ik``: q by joint name, the errors, exit 1 when not converged, errors without tracebacks."""

from __future__ import annotations

import json

import numpy as np
import pytest

import kinetree
from kinetree.spatial import rpy_to_matrix
from tests.cli._helpers import run


def test_json_pose_reached(capsys):
    code, out, _ = run(capsys, "ik", "planar_3r", "--xyz", "1.5 0.8 0", "--rpy", "0 0 0.7", "--json")
    assert code == 0
    doc = json.loads(out)
    assert doc["converged"] and doc["link"] == "gripper" and set(doc["q"]) == {"theta1", "theta2", "theta3"}
    robot = kinetree.load("planar_3r")
    T = robot.fk(robot.configuration(doc["q"]), "gripper")
    np.testing.assert_allclose(T[:3, 3], [1.5, 0.8, 0.0], atol=1.01e-6)
    assert np.abs(T[:3, :3] - rpy_to_matrix(np.array([0.0, 0.0, 0.7]))).max() <= 2e-6


def test_table_position_only_and_quaternion(capsys):
    code, out, _ = run(capsys, "ik", "lecture_chain", "--xyz", "0.3 0.2 0.1", "--position-only")
    assert code == 0 and "converged" in out and "theta1" in out and "position error" in out
    code, out, _ = run(capsys, "ik", "planar_3r", "--xyz", "1.5 0.8 0", "--quat-xyzw", "0 0 0.3428978 0.9393727")
    assert code == 0


def test_unreachable_exits_1_with_the_best_found(capsys):
    code, out, _ = run(capsys, "ik", "planar_3r", "--xyz", "9 0 0", "--position-only", "--seeds", "2")
    assert code == 1 and "NOT converged" in out and "position error 6.7" in out


@pytest.mark.parametrize(("args", "message"), [
    (["--xyz", "1 2"], "expected 3 finite numbers"),
    (["--xyz", "1 0 0", "--link", "grip"], "gripper"),
    (["--xyz", "1 0 0", "--rpy", "0 0 0", "--quat-xyzw", "0 0 0 1"], "not both"),
    (["--xyz", "1 0 0", "--quat-xyzw", "0 0 0 0"], "zero quaternion"),
    (["--xyz", "1 0 0", "--link", "base"], "no actuated joint"),
])
def test_errors_name_the_problem(capsys, args, message):
    code, out, err = run(capsys, "ik", "planar_3r", *args)
    assert code == 2 and message in out + err and "Traceback" not in out + err


def test_the_cli_tries_as_many_seeds_as_the_library_by_default():
    from kinetree.cli._ik import ik as command
    from kinetree.ik._solve import DEFAULT_SEEDS, Solver

    (seeds,) = [p for p in command.params if p.name == "seeds"]
    assert seeds.default == DEFAULT_SEEDS == Solver(kinetree.load("planar_3r"), "gripper").seeds
