"""Forward kinematics: poses of every link for one configuration or for a batch, and the spatial Jacobian.

``robot.fk(q)`` is the one-line entry point; ``kinetree.compile(robot, link)`` the compiled engine a loop
holds (:mod:`kinetree.engine`).
"""

from kinetree.engine import Engine, FKMethod, compile
from kinetree.fk._jacobian import spatial_jacobian, velocity_columns
from kinetree.fk._reference import forward_kinematics, relative_pose

__all__ = [
    "Engine",
    "FKMethod",
    "compile",
    "forward_kinematics",
    "relative_pose",
    "spatial_jacobian",
    "velocity_columns",
]
