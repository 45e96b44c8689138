"""Plain-text rendering of robots and poses for the terminal."""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from kinetree._errors import Diagnostic
from kinetree.joints import Joint, JointType
from kinetree.model import Robot

__all__ = ["diagnostics_json", "format_axis", "format_limits", "joint_table", "pose_table", "robot_json", "summary",
           "tree_text"]


def _num(x: float) -> str:
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.6g}"


def format_axis(joint: Joint) -> str:
    """``x``, ``-z`` for aligned axes, else the three components."""
    if joint.type in (JointType.FIXED, JointType.FLOATING):
        return "-"
    for i, name in enumerate("xyz"):
        for sign in (1.0, -1.0):
            if joint.axis[i] == sign and sum(abs(a) for a in joint.axis) == 1.0:
                return ("" if sign > 0 else "-") + name
    return "(" + ", ".join(f"{a:.4g}" for a in joint.axis) + ")"


def format_limits(joint: Joint) -> str:
    """``[lower, upper]`` with units, or '-' where the joint has none."""
    if joint.limits is None or joint.type not in (JointType.REVOLUTE, JointType.PRISMATIC):
        return "-"
    unit = "rad" if joint.type is JointType.REVOLUTE else "m"
    return f"[{_num(joint.limits.lower)}, {_num(joint.limits.upper)}] {unit}"


def _table(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(r[i]) for r in [header] + rows) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(header, widths)).rstrip()]
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    return "\n".join(lines)


def summary(robot: Robot) -> str:
    """One line: name, counts, nq and DoF."""
    return (f"robot {robot.name!r}: {len(robot.link_names)} links, {len(robot.joints)} joints, "
            f"nq = {robot.nq}, dof = {robot.dof}, root link {robot.root_link!r}")


def joint_table(robot: Robot) -> str:
    """Every joint with type, parent → child, axis, limits and mimic relation."""
    rows = []
    q_names = set(robot.joint_names)
    for j in robot.joints:
        mimic = "-"
        if j.mimic is not None:
            mimic = f"{j.mimic.multiplier:g}·{j.mimic.joint} + {j.mimic.offset:g}"
        rows.append([j.name, j.type.value, f"{j.parent} -> {j.child}", format_axis(j), format_limits(j),
                     mimic, "q" if j.name in q_names else ""])
    return _table(["joint", "type", "parent -> child", "axis", "limits", "mimic", "in q"], rows)


#: deeper links are drawn at this depth's indentation, with their depth written out (a chain of 8000 joints
#: would otherwise print 128 MB of indentation)
TREE_DEPTH_DRAWN = 24


def tree_text(robot: Robot) -> str:
    """The tree drawn with box characters, one link per line, each under its parent (any depth: below
    ``TREE_DEPTH_DRAWN`` levels the indentation stops growing and each line says its depth)."""
    lines = [robot.root_link]
    stack: list[tuple[Joint, str, bool, int]] = []

    def push(link: str, prefix: str, depth: int) -> None:
        kids = robot.children(link)
        stack.extend((joint, prefix, k == len(kids) - 1, depth) for k, joint in reversed(list(enumerate(kids))))

    push(robot.root_link, "", 1)
    while stack:
        joint, prefix, last, depth = stack.pop()
        deep = f"(depth {depth}) " if depth > TREE_DEPTH_DRAWN else ""
        lines.append(f"{prefix}{'└── ' if last else '├── '}{deep}{joint.child}  "
                     f"[{joint.name}: {joint.type.value} {format_axis(joint)}]".replace(" -]", "]"))
        if depth < TREE_DEPTH_DRAWN:
            prefix += "    " if last else "│   "
        push(joint.child, prefix, depth + 1)
    return "\n".join(lines)


def rpy_of(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw of a rotation matrix (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    from kinetree.spatial import matrix_to_rpy

    roll, pitch, yaw = matrix_to_rpy(R)
    return float(roll), float(pitch), float(yaw)


def pose_table(names: list[str], poses: np.ndarray) -> str:
    """Position (m) and roll/pitch/yaw (rad) of each pose, ``poses: (n, 4, 4)``."""
    rows = []
    for name, T in zip(names, poses):
        r, p, y = rpy_of(T[:3, :3])
        rows.append([name] + [f"{round(v, 6) + 0.0: .6f}" for v in (*T[:3, 3], r, p, y)])  # no "-0.000000"
    return _table(["link", "x [m]", "y [m]", "z [m]", "roll [rad]", "pitch [rad]", "yaw [rad]"], rows)


def diagnostics_json(diagnostics: Sequence[Diagnostic]) -> list[dict[str, Any]]:
    """``kinetree check --json``: each diagnostic as ``{"file", "line", "column", "severity", "message"}``;
    ``line`` and ``column`` are 1-based, null when unknown (a finding about the whole file; elements have
    no column)."""
    return [{"file": d.file, "line": d.line or None, "column": d.column or None, "severity": d.severity,
             "message": d.message} for d in diagnostics]


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None  # JSON has no infinity


def _joint_json(robot: Robot, joint: Joint, coordinates) -> dict[str, Any]:  # noqa: ANN001 - JointCoordinates
    limits = None
    if joint.limits is not None and joint.type in (JointType.REVOLUTE, JointType.PRISMATIC):
        limits = {"lower": _finite(joint.limits.lower), "upper": _finite(joint.limits.upper),
                  "effort": _finite(joint.limits.effort), "velocity": _finite(joint.limits.velocity),
                  "unit": "rad" if joint.type is JointType.REVOLUTE else "m"}
    mimic = None
    if joint.mimic is not None:
        mimic = {"joint": joint.mimic.joint, "multiplier": float(joint.mimic.multiplier),
                 "offset": float(joint.mimic.offset)}
    T = joint.T_parent_joint
    owns = joint.name in robot.joint_names
    return {"name": joint.name, "type": joint.type.value, "parent": joint.parent, "child": joint.child,
            "axis": None if joint.type in (JointType.FIXED, JointType.FLOATING) else [float(a) for a in joint.axis],
            "origin": {"xyz": [float(v) for v in T[:3, 3]], "rpy": list(rpy_of(T[:3, :3]))},
            "limits": limits, "mimic": mimic,
            "q": {"start": coordinates.start, "count": coordinates.nq} if owns else None}


def robot_json(robot: Robot, expression: str | None) -> dict[str, Any]:
    """``kinetree info --json``: ``{"name", "root", "nq", "dof", "links", "q", "joints", "expression"}``.

    ``links`` in topological order (the root first); ``q`` the joints owning coordinates, in q order;
    each joint ``{"name", "type", "parent", "child", "axis" (unit, joint frame; null for fixed/floating),
    "origin" {"xyz", "rpy"}, "limits" ({"lower", "upper", "effort", "velocity", "unit"} for revolute and
    prismatic joints, else null; an infinite bound is null), "mimic" ({"joint", "multiplier", "offset"} or
    null), "q" ({"start", "count"} in q, null for fixed and mimic joints)}``; ``expression`` the product of
    elementary transforms, null when the robot has none.
    """
    return {"name": robot.name, "root": robot.root_link, "nq": robot.nq, "dof": robot.dof,
            "links": list(robot.link_names), "q": list(robot.joint_names),
            "joints": [_joint_json(robot, j, c) for j, c in zip(robot.joints, robot.coordinates)],
            "expression": expression}
