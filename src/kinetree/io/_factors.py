"""A serial chain as a product of elementary transforms — the lecture's ``Rz(θ1) Tz(−L) Rx(θ2) …``.

One representation shared by expressions, DH tables and planar chains. A factor is ``Rx|Ry|Rz|Tx|Ty|Tz``
of ``sign·variable + constant``. Folding a product into a robot: constant factors accumulate into the
next joint's origin; a factor with a variable becomes a joint (revolute for R, prismatic for T) whose axis
is ``sign·e_axis`` and whose constant part goes into its origin (it commutes with the motion: same axis);
a variable seen again becomes a mimic joint of its first joint; trailing constants become a fixed frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Mapping, Sequence, Union

import numpy as np

from kinetree._errors import ModelError, URDFError
from kinetree.model import Robot
from kinetree.spatial import rot_x, rot_y, rot_z

__all__ = ["Factor", "Formula", "factor_matrix", "robot_from_factors"]

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
_ROT = {"x": rot_x, "y": rot_y, "z": rot_z}

#: A constant as it was written, unevaluated: ``("num", "0.5")`` (the number's text), ``("name", "L")`` (a
#: parameter), ``("pi",)``, ``("neg", f)``, or ``(op, f, g)`` with ``op`` one of ``+ - * /``.
Formula = tuple[Union[str, "Formula"], ...]


@dataclass(frozen=True)
class Factor:
    """``R<axis>(sign·variable + constant)`` (radians) or ``T<axis>(…)`` (metres); no variable: a constant.

    ``formula`` is the constant as written (:data:`Formula`), when the factor was read from text; it takes
    no part in equality (``Tz(L)`` with L = 0.5 equals ``Tz(0.5)``).
    """

    kind: Literal["R", "T"]
    axis: Literal["x", "y", "z"]
    constant: float = 0.0
    variable: str | None = None
    sign: float = 1.0
    formula: Formula | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.kind not in ("R", "T") or self.axis not in _AXES:
            raise ModelError(f"unknown elementary transform {self.kind}{self.axis}; valid: Rx, Ry, Rz, Tx, Ty, Tz")
        if self.sign not in (1.0, -1.0):
            raise ModelError(f"{self}: a joint variable may carry a sign only (+1 or -1), got {self.sign}")
        if not math.isfinite(self.constant):
            raise ModelError(f"{self.kind}{self.axis}: the constant {self.constant} is not finite")

    def __str__(self) -> str:
        parts = []
        if self.constant or self.variable is None:
            parts.append(f"{self.constant:g}")
        if self.variable is not None:
            parts.append(("-" if self.sign < 0 else ("+" if parts else "")) + self.variable)
        return f"{self.kind}{self.axis}({' '.join(parts)})"


def factor_matrix(kind: str, axis: str, value: float) -> np.ndarray:
    """The 4×4 elementary transform ``R<axis>(value)`` or ``T<axis>(value)``."""
    T = np.eye(4)
    if kind == "R":
        T[:3, :3] = _ROT[axis](np.float64(value))
    else:
        T[:3, 3] = np.array(_AXES[axis]) * value
    return T


def robot_from_factors(name: str, factors: Sequence[Factor], *,
                       limits: Mapping[str, tuple[float, float]] | None = None,
                       link_names: Sequence[str] | None = None, base: str = "base", end: str = "flange",
                       ) -> Robot:
    """Fold a product of elementary transforms into a serial robot (see the module docstring).

    Joints are named after their variables; links are ``link1 … linkN`` (or ``link_names``), then a fixed
    ``end`` frame when constants trail the last joint. ``limits[variable]`` defaults to [−π, π] for
    rotations and [−1, 1] m for translations.
    """
    from kinetree.io._builder import RobotBuilder

    limits = dict(limits or {})
    n_joints = sum(f.variable is not None for f in factors)
    names = list(link_names) if link_names is not None else [f"link{i + 1}" for i in range(n_joints)]
    if len(names) != n_joints:
        raise ModelError(f"{name}: {n_joints} joint variables need {n_joints} link names, got {len(names)}")
    builder = RobotBuilder(name).link(base)
    pending = np.eye(4)
    parent = base
    seen: set[str] = set()
    for f in factors:
        pending = pending @ factor_matrix(f.kind, f.axis, f.constant)
        if f.variable is None:
            continue
        child = names.pop(0)
        default = (-math.pi, math.pi) if f.kind == "R" else (-1.0, 1.0)
        joint_name, mimic = f.variable, None
        if f.variable in seen:  # the same variable again: a mimic joint with the same value
            joint_name, mimic = f"{f.variable}_{child}", f.variable
        seen.add(f.variable)
        builder.link(child)
        builder.joint(joint_name, "revolute" if f.kind == "R" else "prismatic", parent, child, origin=pending,
                      axis=tuple(f.sign * a for a in _AXES[f.axis]), limits=limits.get(f.variable, default),
                      mimic=mimic)
        pending, parent = np.eye(4), child
    if not np.array_equal(pending, np.eye(4)):
        builder.link(end).joint(f"{end}_joint", "fixed", parent, end, origin=pending)
    try:
        return builder.build()
    except URDFError as e:  # the URDF is built here: a file:line would be the caller's (click's, in the CLI)
        errors = [d.message for d in e.diagnostics if d.severity == "error"] or [str(e)]
        raise ModelError(f"{name}: " + "; ".join(errors)) from None
