"""Reading ``<joint>`` and the checks that need only the joint itself (type, axis, limits, mimic type)."""

from __future__ import annotations

from typing import NamedTuple

from lxml.etree import _Element as Element

from kinetree._errors import did_you_mean

from ._elements import read_origin, singletons
from ._report import Report
from ._types import (
    JOINT_TYPES,
    Calibration,
    Dynamics,
    Extra,
    SafetyController,
    UrdfJoint,
    UrdfLimit,
    UrdfMimic,
)

__all__ = ["JointRead", "read_joint"]

_PARTS = frozenset(("origin", "parent", "child", "axis", "calibration", "dynamics", "limit", "mimic",
                    "safety_controller"))
_HAS_AXIS = frozenset(("revolute", "continuous", "prismatic", "planar"))
_NEEDS_LIMIT = frozenset(("revolute", "prismatic"))
CAN_MIMIC = frozenset(("revolute", "continuous", "prismatic"))
_JOINT_TYPES = frozenset(JOINT_TYPES)
_X_AXIS = (1.0, 0.0, 0.0)
_ZERO3 = (0.0, 0.0, 0.0)
_DYNAMICS = ("damping", "friction")
_LIMIT = ("lower", "upper", "effort", "velocity")
_SAFETY = ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity")


class JointRead(NamedTuple):
    """A joint as read, with the lines of its ``<parent>``/``<child>`` elements (0 when absent)."""

    joint: UrdfJoint
    parent_line: int
    child_line: int
    complete: bool  # has a name and both link names


def read_joint(elem: Element, report: Report) -> JointRead:
    """One ``<joint>``; always returns a joint (placeholders where required parts are missing)."""
    line = elem.sourceline or 0
    get = elem.get
    name = get("name")
    if name is None or not name.strip():
        name = report.name(elem, "name", "<joint>")  # reports it; None
    what = f"joint {name!r}" if name is not None else "<joint>"
    extras: list[Extra] = []
    parts = singletons(elem, _PARTS, what, report, extras)
    part = parts.get

    kind = get("type")
    if kind not in _JOINT_TYPES:
        if kind is None:
            report.error(line, f"{what} has no 'type' attribute; expected one of {', '.join(JOINT_TYPES)}")
        else:
            report.error(line, f'{what} type="{kind}" is not a joint type; expected one of '
                         + ", ".join(JOINT_TYPES) + did_you_mean(kind, JOINT_TYPES))

    parent_elem = part("parent")
    child_elem = part("child")
    parent = _link_name(parent_elem, "parent", what, line, report)
    child = _link_name(child_elem, "child", what, line, report)

    origin = read_origin(part("origin"), report)
    axis = _X_AXIS
    axis_elem = part("axis")
    if axis_elem is not None:
        axis = report.floats(axis_elem, "xyz", 3, axis)  # type: ignore[assignment]
        if axis == _ZERO3 and kind in _HAS_AXIS and axis_elem.get("xyz") is not None:
            report.error(axis_elem.sourceline, f'{what}: axis xyz="{axis_elem.get("xyz")}": expected a '
                         "non-zero vector")

    calibration = dynamics = limit = mimic = safety = None
    if (e := part("calibration")) is not None:
        calibration = Calibration(report.optional_number(e, "rising"), report.optional_number(e, "falling"),
                                  report.optional_number(e, "reference_position"), e.sourceline or 0)
    if (e := part("dynamics")) is not None:
        values = report.numbers(e, _DYNAMICS)
        if values is None:  # one by one: defaults and diagnostics
            values = [report.number(e, "damping", 0.0), report.number(e, "friction", 0.0)]
        dynamics = Dynamics(*values, e.sourceline or 0)  # type: ignore[arg-type, call-arg]  # the two fields
    if (e := part("limit")) is not None:
        limit = _read_limit(e, what, kind, report)
    elif kind in _NEEDS_LIMIT:
        report.repair(line, f"{what} of type {kind} has no <limit>; a {kind} joint needs "
                      "<limit effort velocity lower upper>", "using lower=upper=effort=velocity=0 (as urdfdom)")
        limit = UrdfLimit()
    if (e := part("mimic")) is not None:
        leader = report.name(e, "joint", f"<mimic> of {what}")
        multiplier = report.number(e, "multiplier", 1.0)
        offset = report.number(e, "offset", 0.0)
        if leader is not None:
            mimic = UrdfMimic(leader, multiplier, offset, e.sourceline or 0)
            if kind in _JOINT_TYPES and kind not in CAN_MIMIC:
                # real files do this (Talos grippers made fixed): the <mimic> has no effect on a
                # joint without a coordinate, so it is kept in the data and ignored by the model
                report.warn(e.sourceline, f"{what} of type {kind} has a <mimic>, which only "
                            f"{', '.join(sorted(CAN_MIMIC))} joints can use; it has no effect")
    if (e := part("safety_controller")) is not None:
        safety = _read_safety(e, what, report)

    joint = UrdfJoint(
        name if name is not None else f"<unnamed joint at line {line}>",
        kind if kind is not None else "", parent or "", child or "",  # type: ignore[arg-type]
        origin, axis, calibration, dynamics, limit, mimic, safety, tuple(extras), line)
    return JointRead(joint, _line_of(parent_elem), _line_of(child_elem),
                     name is not None and parent is not None and child is not None)


def _link_name(elem: Element, role: str, what: str, line: int, report: Report) -> str | None:
    """The ``link`` of ``<parent>``/``<child>`` (``elem``); None, reported, when it or its name is missing."""
    if elem is None:
        report.error(line, f"{what} has no <{role}> element")
        return None
    value = elem.get("link")
    if value is None or not value.strip():
        return report.name(elem, "link", f"<{role}> of {what}")  # reports it; None
    return value


def _line_of(elem: Element) -> int:
    return 0 if elem is None else elem.sourceline or 0


def _required_or_zero(e: Element, attr: str, what: str, report: Report) -> float:
    if e.get(attr) is None:
        report.repair(e.sourceline, f"<limit> of {what} has no {attr!r} attribute (required)", f"using {attr}=0")
        return 0.0
    return report.number(e, attr, 0.0)


def _read_limit(e: Element, what: str, kind: str | None, report: Report) -> UrdfLimit:
    values = report.numbers(e, _LIMIT)
    if values is not None:
        lower, upper, effort, velocity = values
    else:  # one by one: defaults, repairs and diagnostics
        lower = report.number(e, "lower", 0.0)
        upper = report.number(e, "upper", 0.0)
        effort = _required_or_zero(e, "effort", what, report)
        velocity = _required_or_zero(e, "velocity", what, report)
    if kind in _NEEDS_LIMIT and lower > upper:
        report.error(e.sourceline, f'<limit> of {what}: lower="{e.get("lower")}" is greater than '
                     f'upper="{e.get("upper")}"; expected lower <= upper')
    return UrdfLimit(lower, upper, effort, velocity, e.sourceline or 0)


def _read_safety(e: Element, what: str, report: Report) -> SafetyController:
    values = report.numbers(e, _SAFETY)
    if values is not None:
        return SafetyController(*values, e.sourceline or 0)  # type: ignore[arg-type, call-arg]  # the four fields
    if e.get("k_velocity") is None:
        report.repair(e.sourceline, f"<safety_controller> of {what} has no 'k_velocity' attribute (required)",
                      "using k_velocity=0")
    return SafetyController(report.number(e, "soft_lower_limit", 0.0),
                            report.number(e, "soft_upper_limit", 0.0),
                            report.number(e, "k_position", 0.0),
                            report.number(e, "k_velocity", 0.0), e.sourceline or 0)
