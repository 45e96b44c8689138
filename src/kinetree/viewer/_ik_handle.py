"""The viewer's IK handle: a gizmo on the selected link; drag it and the sliders follow the IK solution.

The target is the gizmo's pose in the robot's base frame; each move solves from the configuration the
sliders show (``q0``, so the arm moves continuously, one seed then random restarts within the limits) with
a :class:`kinetree.ik.Solver` made once per robot and link; the sliders take the solution (converged or
the best found) and the page says which. The solver runs in the native core; where it is missing (a source tree
never built) the checkbox says so.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from kinetree._errors import KinetreeError
from kinetree.spatial import matrix_to_quat_wxyz, quat_wxyz_to_matrix
from kinetree.viewer._sliders import sliders_from_configuration

__all__ = ["IKHandle"]


class IKHandle:
    """The gizmo of one viewer (``viewer``: a :class:`kinetree.viewer.Viewer`); ``status`` is the page's
    one-line report of the last solve."""

    def __init__(self, viewer: Any) -> None:
        self.viewer = viewer
        self.control: Any = None
        self.status = ""
        self._solvers: dict[tuple[int, str], Any] = {}

    def attach(self) -> None:
        """Put the gizmo on the selected link, at its pose (moving it then solves)."""
        self.detach()
        v = self.viewer
        link, robot = v._selected, v.robot
        if link is None or robot is None:
            return
        T = robot.fk(v.q, link)
        self.control = v.server.scene.add_transform_controls(
            "/ik_target", scale=0.25 * v._size, position=tuple(T[:3, 3]),
            wxyz=tuple(matrix_to_quat_wxyz(T[:3, :3])))
        self.control.on_update(lambda _: self._moved())

    def detach(self) -> None:
        if self.control is not None:
            self.control.remove()
            self.control = None

    def _moved(self) -> None:
        c = self.control
        if c is None:
            return
        T = np.eye(4)
        T[:3, :3] = quat_wxyz_to_matrix(np.asarray(c.wxyz, dtype=float))
        T[:3, 3] = np.asarray(c.position, dtype=float)
        self.move_to(T)

    def move_to(self, T_root_link: np.ndarray) -> Any:
        """Solve for the selected link at ``T_root_link`` from the sliders' configuration and move the
        sliders there; the :class:`kinetree.ik.IKResult` (None when there is nothing to solve)."""
        from kinetree import ik

        v = self.viewer
        with v._lock:
            link, robot = v._selected, v.robot
            if link is None or robot is None:
                return None
            key = (id(robot), link)
            try:
                if key not in self._solvers:
                    self._solvers = {key: ik.Solver(robot, link)}  # (one robot at a time)
                result = self._solvers[key].solve(T_root_link, q0=v.q)
            except KinetreeError as e:
                self.status = f"IK: {e}"
                v._ik_status.content = self.status
                return None
            v.set_sliders(sliders_from_configuration(robot, v._specs, result.q))
            state = "reached" if result.converged else "not reached: the best configuration found"
            self.status = (f"IK: {state} (position error {float(result.position_error):.2g} m, rotation error "
                           f"{float(result.rotation_error):.2g} rad)")
            v._ik_status.content = self.status
            return result
