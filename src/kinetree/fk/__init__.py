"""Forward kinematics: poses of every link for one configuration or for a batch, and Jacobians.

``robot.fk(q)`` is the one-line entry point; ``kinetree.compile(robot, link)`` the compiled engine a loop
holds (:mod:`kinetree.engine`).
"""

from kinetree.engine import Engine, FKMethod, JacobianFrame, compile, jacobian, spatial_jacobian, velocity_columns
from kinetree.fk._reference import forward_kinematics, relative_pose

__all__ = [
    "Engine",
    "FKMethod",
    "JacobianFrame",
    "compile",
    "forward_kinematics",
    "jacobian",
    "relative_pose",
    "spatial_jacobian",
    "velocity_columns",
]
