"""A workspace its samples cannot support says so: a constraint that accepts nothing, or too few accepted
samples per occupied cell for the resolution, is a WorkspaceWarning with the counts and the remedies; the
CLI prints it as one ``warning:`` line on stderr."""

from __future__ import annotations

import dataclasses
import json
import math
import re
import warnings

import numpy as np
import pytest

import kinetree
from kinetree.model import Robot
from kinetree.spaces import OrientationConstraint, WorkspaceWarning, workspace
from kinetree.spaces._workspace import MIN_SAMPLES_PER_CELL, sampling_problem
from tests.cli._helpers import run

#: planar_3r's gripper x axis stays in the plane z = 0: it never points along +z
UP = OrientationConstraint(direction=(0, 0, 1), tolerance=math.radians(5), tool_axis=(1, 0, 0))
#: along +x within 1°: about 1/180 of the samples
NARROW = OrientationConstraint(direction=(1, 0, 0), tolerance=math.radians(1), tool_axis=(1, 0, 0))


def test_a_constraint_that_accepts_nothing_says_so_and_what_to_change():
    with pytest.warns(WorkspaceWarning) as record:
        ws = workspace(kinetree.load("planar_3r"), samples=2_000, resolution=0.1, orientation=UP)
    assert ws.accepted == 0 and len(ws.cells) == 0
    [w] = record
    message = str(w.message)
    assert message.startswith("dexterous workspace of planar_3r:gripper: the orientation constraint accepted none "
                              "of the 2000 samples (tool axis (1, 0, 0) within 5° of (0, 0, 1))")
    assert "widen the tolerance (tolerance=, --within)" in message and "more samples (samples=, --samples)" in message
    assert "--pointing" in message and w.filename == __file__  # the caller's line, not kinetree's


def test_too_few_accepted_samples_per_cell_say_so_with_a_coarser_resolution():
    robot = kinetree.load("planar_3r")
    with pytest.warns(WorkspaceWarning) as record:
        ws = workspace(robot, samples=20_000, resolution=0.05, orientation=NARROW)
    per_cell = ws.accepted / len(ws.cells)
    assert 0 < ws.accepted < 1_000 and per_cell < MIN_SAMPLES_PER_CELL
    [w] = record
    message = str(w.message)
    assert f": {ws.accepted} of 20000 samples accepted by the orientation constraint, {per_cell:.3g} per occupied " \
           "pixel at resolution 0.05 m (fewer than 4): pixels are missed and the area is underestimated" in message
    assert "widen the tolerance (tolerance=, --within)" in message and "more samples (samples=, --samples)" in message
    coarser = float(re.search(r"--resolution: ([0-9.]+) m is enough", message).group(1))
    assert coarser > 0.05
    with warnings.catch_warnings():  # enough by construction: even the bounding box has 4 per pixel there
        warnings.simplefilter("error", WorkspaceWarning)
        better = workspace(robot, samples=20_000, resolution=coarser, orientation=NARROW)
    assert better.accepted == ws.accepted and better.accepted / len(better.cells) >= MIN_SAMPLES_PER_CELL


def test_an_unconstrained_workspace_too_fine_for_its_samples_says_so_without_the_tolerance():
    with pytest.warns(WorkspaceWarning, match=r"workspace of 2R:flange: 500 samples, [0-9.]+ per occupied pixel "
                                              r"at resolution 0\.01 m") as record:
        workspace(Robot.from_planar("RR", [1.0, 0.5], name="2R"), samples=500, resolution=0.01)
    assert "--within" not in str(record[0].message)


def test_the_threshold_is_the_mean_per_occupied_cell():
    """Exactly MIN_SAMPLES_PER_CELL per cell is enough; one sample fewer is not; well sampled warns nothing."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", WorkspaceWarning)
        ws = workspace(kinetree.load("planar_3r"), samples=100_000, resolution=0.1)
    cells = np.zeros((10, 2), dtype=np.int64)
    assert sampling_problem(dataclasses.replace(ws, accepted=40, samples=40, cells=cells)) is None
    assert "3.9 per occupied pixel" in sampling_problem(dataclasses.replace(ws, accepted=39, samples=39, cells=cells))
    spatial = dataclasses.replace(ws, plane=None, accepted=1, samples=1, cells=np.zeros((1, 3), dtype=np.int64))
    message = sampling_problem(spatial)
    assert "1 per occupied voxel" in message and "volume is underestimated" in message
    assert "--resolution" not in message  # fewer than 4 samples: no resolution is enough


def test_the_cli_prints_the_hint_on_stderr_after_the_result(capsys):
    code, out, err = run(capsys, "workspace", "planar_3r", "--samples", "2000", "--pointing", "z", "--tool-axis", "x",
                         "--within", "5", "--resolution", "0.1", "--quiet", "--json")
    assert code == 0 and json.loads(out)["accepted"] == 0
    assert err.splitlines()[-1].startswith("warning: dexterous workspace of planar_3r:gripper: the orientation "
                                           "constraint accepted none of the 2000 samples")
    code, out, err = run(capsys, "workspace", "planar_3r", "--samples", "20000", "--pointing", "x", "--within", "1",
                         "--resolution", "0.05", "--quiet", "--link", "gripper")
    assert code == 0 and "dexterous workspace of gripper" in out
    [line] = [x for x in err.splitlines() if x.startswith("warning:")]
    assert "per occupied pixel" in line and "widen the tolerance (tolerance=, --within)" in line and "Traceback" not in err
    code, _, err = run(capsys, "workspace", "planar_3r", "--samples", "100000", "--quiet", "--link", "gripper")
    assert code == 0 and err == ""
