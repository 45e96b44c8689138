"""The kinematics engine over a robot's array form, in tiers: the numpy reference (``_reference``, the
oracle), the compiled tier (``_compiled``: :class:`Engine` over the native core built at install), and the
runtime (``_native``: loading the core; ``_threads``: batches on the idle cores). Shared: the array form,
the plan, the validators and the named constants (``_constants``, mirrored by ``src/native``).

``kinetree.compile(robot, link)`` gives an :class:`Engine`, the compiled state a control or optimisation
loop holds (``engine.fk(q, out=buf)``); ``Robot.fk`` dispatches here by the rule of docs/conventions.md
("FK paths"). Below the model: this package reads :class:`KinematicArrays` and never a ``Robot``'s
internals. The native core is loaded when an engine is first made, never when this package is imported.
"""

from kinetree._lazy import lazy_exports
from kinetree.engine._arrays import KinematicArrays
from kinetree.engine._choices import FKMethod, JacobianFrame
from kinetree.engine._dispatch import forward_kinematics
from kinetree.engine._jacobian import jacobian, spatial_jacobian, velocity_columns
from kinetree.engine._jacobian_dot import jacobian_derivative
from kinetree.engine._metrics import JacobianMetrics, jacobian_metrics, singular

__all__ = ["Engine", "FKMethod", "JacobianFrame", "JacobianMetrics", "KinematicArrays", "forward_kinematics",
           "jacobian", "jacobian_derivative", "jacobian_metrics", "singular", "spatial_jacobian", "velocity_columns"]

#: ``compile``'s one home is ``kinetree.compile``: here it still answers, with a DeprecationWarning
__getattr__, __dir__ = lazy_exports(__name__, {"Engine": "kinetree.engine._compiled"},
                                    {"compile": ("kinetree.engine._compiled", "kinetree.compile")})
