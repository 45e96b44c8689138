"""Forward kinematics: poses of every link for one configuration or for a batch."""

from kinetree._lazy import lazy_exports
from kinetree.fk._jacobian import spatial_jacobian, velocity_columns
from kinetree.fk._reference import forward_kinematics, relative_pose

__all__ = [
    "forward_kinematics",
    "relative_pose",
    "spatial_jacobian",
    "velocity_columns",
    "warm_up",
]

# loaded on first use: the compiled path (plain FK, e.g. the CLI, never imports it)
__getattr__, __dir__ = lazy_exports(__name__, {"warm_up": "kinetree.fk._fast"})
