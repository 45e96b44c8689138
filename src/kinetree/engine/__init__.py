"""The kinematics engine over a robot's array form: the reference FK and the compiled kernels.

``kinetree.compile(robot, link)`` gives an :class:`Engine`, the compiled state a control or optimisation
loop holds (``engine.fk(q, out=buf)``); ``Robot.fk`` dispatches here by the rule of docs/conventions.md
("FK paths"). Below the model: this package reads :class:`KinematicArrays` and never a ``Robot``'s
internals. numba is imported when an engine is made, never when this package is.
"""

from kinetree._lazy import lazy_exports
from kinetree.engine._arrays import KinematicArrays
from kinetree.engine._dispatch import FKMethod, forward_kinematics
from kinetree.engine._jacobian import JacobianFrame, jacobian, spatial_jacobian, velocity_columns
from kinetree.engine._jacobian_dot import jacobian_derivative
from kinetree.engine._metrics import JacobianMetrics, jacobian_metrics, singular

__all__ = ["Engine", "FKMethod", "JacobianFrame", "JacobianMetrics", "KinematicArrays", "compile", "forward_kinematics",
           "jacobian", "jacobian_derivative", "jacobian_metrics", "singular", "spatial_jacobian", "velocity_columns"]

__getattr__, __dir__ = lazy_exports(__name__, {"Engine": "kinetree.engine._engine",
                                               "compile": "kinetree.engine._engine"})
