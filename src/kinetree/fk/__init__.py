"""Forward kinematics: poses of every link for one configuration or for a batch, and Jacobians.

``robot.fk(q)`` is the one-line entry point; ``kinetree.compile(robot, link)`` the compiled engine a loop
holds (:mod:`kinetree.engine`).
"""

from kinetree.engine import (Engine, FKMethod, JacobianFrame, JacobianMetrics, compile, jacobian, jacobian_derivative,
                             jacobian_metrics, singular, spatial_jacobian, velocity_columns)
from kinetree.fk._reference import forward_kinematics, relative_pose

__all__ = [
    "Engine",
    "FKMethod",
    "JacobianFrame",
    "JacobianMetrics",
    "compile",
    "forward_kinematics",
    "jacobian",
    "jacobian_derivative",
    "jacobian_metrics",
    "relative_pose",
    "singular",
    "spatial_jacobian",
    "velocity_columns",
]
