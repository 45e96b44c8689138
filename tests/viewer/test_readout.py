"""The selected link's pose readout: xyz in metres, URDF rpy, both quaternion orders, named."""

from __future__ import annotations

import math

import numpy as np

from kinetree.spatial import homogeneous, rpy_to_matrix
from kinetree.viewer._readout import format_pose, pose_markdown


def test_identity():
    f = format_pose(np.eye(4))
    assert f == {"xyz": "(0.0000, 0.0000, 0.0000) m", "rpy": "(0.0000, 0.0000, 0.0000) rad",
                 "rpy_deg": "(0.00, 0.00, 0.00) °", "quat_xyzw": "(0.0000, 0.0000, 0.0000, 1.0000)",
                 "quat_wxyz": "(1.0000, 0.0000, 0.0000, 0.0000)"}


def test_yaw_quarter_turn_and_negative_zero():
    T = homogeneous(rpy_to_matrix(np.array([0.0, 0.0, math.pi / 2])), np.array([1.0, -2.5, -1e-12]))
    f = format_pose(T, digits=3)
    assert f["xyz"] == "(1.000, -2.500, 0.000) m"
    assert f["rpy"] == "(0.000, 0.000, 1.571) rad" and f["rpy_deg"] == "(0.0, 0.0, 90.0) °"
    s = f"{math.sqrt(0.5):.3f}"
    assert f["quat_xyzw"] == f"(0.000, 0.000, {s}, {s})" and f["quat_wxyz"] == f"({s}, 0.000, 0.000, {s})"


def test_markdown_names_the_frames():
    text = pose_markdown("tool", "base", np.eye(4))
    assert text.startswith("**T_base_tool**") and "quat xyzw" in text and "quat wxyz" in text
