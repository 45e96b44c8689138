"""Parsed URDF data → the kinematic :class:`~kinetree.model.Robot`."""

from __future__ import annotations

import math

import numpy as np

from kinetree._errors import Diagnostic, ModelError, URDFError
from kinetree.joints import Joint, JointType, Limits, Mimic
from kinetree.model import Robot
from kinetree.model._robot import assemble

__all__ = ["robot_from_urdf"]

_JOINT_TYPE = {t.value: t for t in JointType}  # JointType(value) without the enum machinery, per joint


def _origin_rows(origin) -> list[list[float]]:  # noqa: ANN001 - an io.urdf Origin
    """The rows of ``T_parent_joint = Trans(xyz) @ Rz(yaw) Ry(pitch) Rx(roll)``, the URDF origin convention
    (the entries of ``kinetree.spatial.rpy_to_matrix``, in scalars: this runs once per joint per load;
    ``Joint`` makes the one array of it)."""
    roll, pitch, yaw = origin.rpy
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    x, y, z = origin.xyz
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, x],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, y],
        [-sp, cp * sr, cp * cr, z],
        [0.0, 0.0, 0.0, 1.0],
    ]


def robot_from_urdf(urdf) -> Robot:  # noqa: ANN001 - an io.urdf UrdfRobot
    """The kinematic tree of parsed URDF data; the data is kept as ``robot.source``.

    Revolute and prismatic joints take their limits; continuous, planar and floating joints have
    none (the URDF ``<limit>`` of a continuous joint only carries effort and velocity).
    """
    joints = []
    for uj in urdf.joints:
        kind = uj.type
        jtype = _JOINT_TYPE.get(kind) if type(kind) is str else None
        if jtype is None:
            jtype = JointType(kind)  # the enum's own error for an unknown type
            kind = jtype.value
        limits = None
        limit = uj.limit
        if limit is not None:
            if kind == "revolute" or kind == "prismatic":
                limits = Limits(limit.lower, limit.upper, limit.effort, limit.velocity)
            elif kind == "continuous":
                limits = Limits(-math.inf, math.inf, limit.effort, limit.velocity)
        mimic = None
        if uj.mimic is not None and jtype.can_mimic:  # a <mimic> on a fixed joint has no effect
            mimic = Mimic(uj.mimic.joint, uj.mimic.multiplier, uj.mimic.offset)
        try:
            joints.append(Joint(uj.name, jtype, uj.parent, uj.child, np.array(_origin_rows(uj.origin)), tuple(uj.axis),
                                limits, mimic))
        except ModelError as e:  # the reader should have caught it: still say where
            raise URDFError([Diagnostic(urdf.file, uj.line, "error", str(e))]) from None
    try:
        return assemble(urdf.name, [link.name for link in urdf.links], joints, source=urdf)
    except ModelError as e:
        raise URDFError([Diagnostic(urdf.file, 0, "error", str(e))]) from None
