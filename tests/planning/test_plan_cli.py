"""``kinetree plan``: a MoveIt request, --start/--goal, --json and -o (which ``kinetree view --path`` plays);
exit 1 unsolved with the reason, no traceback for bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tests.cli._helpers import run
from tests.collision._oracle import ROBOTS, SHARE

MOVEIT = Path(__file__).resolve().parents[1] / "data" / "moveit"
PANDA = ROBOTS / "panda_description" if ROBOTS is not None else None


def test_plan_a_request_to_json_and_a_file(capsys, tmp_path):
    out = tmp_path / "path.json"
    code, stdout, err = run(capsys, "plan", str(PANDA / "urdf/panda.urdf"), "--request",
                            str(MOVEIT / "cage_panda_request.yaml"), "--scene", str(MOVEIT / "cage_panda_scene.yaml"),
                            "--srdf", str(PANDA / "srdf/panda.srdf"), "--package-root", str(SHARE), "--json", "-o",
                            str(out), "--time-limit", "30")
    assert code == 0, err
    record = json.loads(stdout)
    assert record["solved"] and record["reason"] == "" and record["joints"][0] == "panda_joint1"
    path = np.array(record["path"])
    assert path.shape[1] == 8 and path[0, 1] == -0.785 and json.loads(out.read_text())["path"] == record["path"]


def test_plan_start_and_goal_text_and_what_unsolved_says(capsys, tmp_path):
    urdf = str(PANDA / "urdf/panda.urdf")
    srdf = str(PANDA / "srdf/panda.srdf")
    code, stdout, _ = run(capsys, "plan", urdf, "--srdf", srdf, "--package-root", str(SHARE), "--goal",
                          "panda_joint1=1.0 panda_joint4=-1.5", "--max-step", "0.1")
    assert code == 0 and stdout.startswith("solved in ") and "waypoints" in stdout
    code, stdout, err = run(capsys, "plan", urdf, "--package-root", str(SHARE), "--goal", "panda_joint1=1.0")
    assert code == 1 and "not solved: the start is in collision: panda_link" in stdout and "no --srdf" in err
    code, _, err = run(capsys, "plan", urdf, "--package-root", str(SHARE))
    assert code == 2 and "give --goal" in err and "Traceback" not in err


@pytest.mark.parametrize("bad", ["panda_jiont5"])
def test_a_request_naming_an_unknown_joint_is_an_error_at_its_line(capsys, tmp_path, bad):
    text = (MOVEIT / "cage_panda_request.yaml").read_text().replace("joint_name: panda_joint5", f"joint_name: {bad}")
    request = tmp_path / "request.yaml"
    request.write_text(text)
    code, _, err = run(capsys, "plan", str(PANDA / "urdf/panda.urdf"), "--request", str(request), "--package-root",
                       str(SHARE))
    assert code == 2 and "request.yaml:" in err and "did you mean 'panda_joint5'" in err and "Traceback" not in err
