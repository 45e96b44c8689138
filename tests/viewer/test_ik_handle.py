"""The viewer's IK handle (in-process, no browser): the gizmo sits on the selected link; moving it moves the
sliders to the IK solution, which puts the link there; unreachable targets say so."""

from __future__ import annotations

import numpy as np
import pytest

import kinetree
from kinetree.spatial import matrix_to_quat_wxyz
from kinetree.viewer import Viewer
from tests.viewer.test_server import _port

pytest.importorskip("viser")


def test_dragging_the_gizmo_moves_the_sliders_to_the_solution():
    robot = kinetree.load("lecture_chain")
    link = robot.link_names[-1]
    with Viewer(robot, port=_port(), watch=False) as viewer:
        viewer._select(link)
        viewer._ik_checkbox.value = True
        viewer._toggle_ik()
        control = viewer.ik_handle.control
        assert control is not None
        np.testing.assert_allclose(control.position, robot.fk(viewer.q, link)[:3, 3], atol=1e-9)
        T = robot.fk(robot.random_configuration(np.random.default_rng(3)), link)
        seen = []
        solve = viewer.ik_handle.move_to
        viewer.ik_handle.move_to = seen.append  # the gizmo's update asks for its own pose
        control.position = tuple(T[:3, 3])
        control.wxyz = tuple(matrix_to_quat_wxyz(T[:3, :3]))
        viewer.ik_handle._moved()
        viewer.ik_handle.move_to = solve
        np.testing.assert_allclose(seen[-1], T, atol=1e-9)
        assert solve(T).converged
        T_now = robot.fk(viewer.q, link)
        assert np.abs(T_now[:3, 3] - T[:3, 3]).max() <= 1e-5  # (the sliders' step rounds q)
        assert "reached" in viewer.ik_handle.status and "not" not in viewer.ik_handle.status
        far = T.copy()
        far[:3, 3] = [30.0, 0.0, 0.0]
        result = viewer.ik_handle.move_to(far)
        assert not result.converged and "not reached" in viewer._ik_status.content
        viewer._ik_checkbox.value = False
        viewer._toggle_ik()
        assert viewer.ik_handle.control is None and viewer._ik_status.content == ""
