"""Deprecated: every name here has one home elsewhere, and each use warns with a ``DeprecationWarning`` that
names it.

- ``Engine``, ``FKMethod``, ``JacobianFrame``, ``JacobianMetrics``, ``jacobian``, ``jacobian_derivative``,
  ``jacobian_metrics``, ``singular``, ``spatial_jacobian``, ``velocity_columns`` → ``kinetree.engine``;
- ``compile`` → ``kinetree.compile``;
- ``forward_kinematics(robot, q, …)`` → ``robot.fk(q, …)``; ``relative_pose(robot, q, frame, of)`` →
  ``robot.relative_pose(q, frame, of)``.
"""

from __future__ import annotations

from typing import Any

from kinetree._lazy import deprecated, lazy_exports

_ENGINE = ("Engine", "FKMethod", "JacobianFrame", "JacobianMetrics", "jacobian", "jacobian_derivative",
           "jacobian_metrics", "singular", "spatial_jacobian", "velocity_columns")
#: the old names, so that ``from kinetree.fk import *`` still binds them (each with its warning)
__all__ = [*_ENGINE, "compile", "forward_kinematics", "relative_pose"]
_engine_getattr, __dir__ = lazy_exports(__name__, {}, {
    **{name: ("kinetree.engine", f"kinetree.engine.{name}") for name in _ENGINE},
    "compile": ("kinetree", "kinetree.compile"),
})


def _forward_kinematics(robot: Any, q: Any, link: str | None = None, **options: Any) -> Any:
    return robot.fk(q, link, **options)


def _relative_pose(robot: Any, q: Any, frame: str, of: str) -> Any:
    return robot.relative_pose(q, frame, of)


def __getattr__(name: str) -> Any:
    if name == "forward_kinematics":
        deprecated("kinetree.fk.forward_kinematics(robot, q, …)", "robot.fk(q, …)")
        return _forward_kinematics
    if name == "relative_pose":
        deprecated("kinetree.fk.relative_pose(robot, q, frame, of)", "robot.relative_pose(q, frame, of)")
        return _relative_pose
    return _engine_getattr(name)
