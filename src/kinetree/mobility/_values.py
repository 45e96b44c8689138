"""Checking and normalising one joint's values (type, links, geometry) for a planar or spatial mechanism.

Geometry conventions (docs/conventions.md: metres, radians): ``at`` is a point ``[x, y]`` in the plane or
``[x, y, z]`` in space. ``axis`` is the R/H/C axis or the P direction, normalised here once; a planar R turns
about the plane normal (no axis, or ``[0, 0, ±1]``); U takes its two axes ``[[…], […]]`` (not parallel);
S and fixed joints take no axis; ``pitch`` (metres per radian) belongs to H only.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

from kinetree._errors import ModelError
from kinetree.joints import PairType, Space, pair_freedom

from ._errors import MechanismError

__all__ = ["JOINT_TYPES", "check_between", "check_geometry", "check_name", "check_type", "missing_geometry"]

#: The pairs a mechanism may use, in the lecture's order.
JOINT_TYPES = (PairType.R, PairType.P, PairType.H, PairType.C, PairType.U, PairType.S, PairType.FIXED)
_VALID = ", ".join(repr(p.value) for p in JOINT_TYPES)
_AXIS_TYPES = {PairType.R, PairType.P, PairType.H, PairType.C, PairType.U}


def check_type(value: Any, space: Space) -> PairType:
    """The pair named ``value`` ('R', 'P', 'H', 'C', 'U', 'S', 'fixed'; case-insensitive), valid in ``space``."""
    pair = value if isinstance(value, PairType) else None
    if isinstance(value, str):
        pair = next((p for p in JOINT_TYPES if p.value.lower() == value.lower()), None)
    if pair not in JOINT_TYPES:
        shown = repr(value.value) if isinstance(value, PairType) else _show(value)
        raise MechanismError(f"unknown joint type {shown}; valid types are: {_VALID}")
    try:
        pair_freedom(pair, space)
    except ModelError:
        planar = ", ".join(repr(p.value) for p in JOINT_TYPES if p in {PairType.R, PairType.P, PairType.FIXED})
        raise MechanismError(f"joint type {pair.value!r} is spatial only (use space = \"spatial\"); "
                             f"planar mechanisms allow {planar}") from None
    return pair


def check_name(value: Any) -> str:
    """A joint name: a non-empty string."""
    if not isinstance(value, str) or not value:
        raise MechanismError(f"'name' must be a non-empty string, got {_show(value)}")
    return value


def check_between(value: Any) -> tuple[str, str]:
    """The two distinct link names a joint joins; the joint's motion is that of the second relative to the first."""
    if isinstance(value, str) or not isinstance(value, (list, tuple)) or len(value) != 2 or not all(
            isinstance(v, str) and v for v in value):
        raise MechanismError(f"'between' must be two link names [\"a\", \"b\"], got {_show(value)}")
    if value[0] == value[1]:
        raise MechanismError(f"'between' joins link {value[0]!r} to itself; a joint joins two different links")
    return (value[0], value[1])


def check_geometry(pair: PairType, space: Space, at: Any, axis: Any, pitch: Any
                   ) -> tuple[tuple[float, ...] | None, Any, float | None]:
    """``(at, axis, pitch)`` checked for ``pair`` in ``space``: tuples of floats, axes of unit length.

    Returns ``at``: ``(dim,)`` tuple or None; ``axis``: ``(dim,)`` tuple, for U a pair of ``(3,)`` tuples, or
    None; ``pitch``: float or None. Raises :class:`MechanismError` naming the bad value and the valid shape.
    """
    dim = 2 if space is Space.PLANAR else 3
    shape = "[x, y]" if dim == 2 else "[x, y, z]"
    point = None if at is None else _vector(at, dim, f"'at' must be a point {shape} in a {space.value} mechanism")
    if pitch is not None:
        if pair is not PairType.H:
            raise MechanismError(f"'pitch' belongs to H (helical) joints only; this joint is {pair.value!r}")
        if not _is_number(pitch) or not math.isfinite(pitch):
            raise MechanismError(f"'pitch' must be a finite number (metres per radian), got {_show(pitch)}")
        pitch = float(pitch)
    return point, _axis(pair, space, axis), pitch


def missing_geometry(pair: PairType, space: Space, at: Any, axis: Any, pitch: Any) -> list[str]:
    """What the mobility analysis still needs for this joint: a subset of ``["at", "axis", "pitch"]``."""
    if pair is PairType.FIXED:
        return []
    needs_axis = pair in _AXIS_TYPES and not (space is Space.PLANAR and pair is PairType.R)
    missing = [] if at is not None else ["at"]
    missing += ["axis"] if needs_axis and axis is None else []
    return missing + (["pitch"] if pair is PairType.H and pitch is None else [])


def _axis(pair: PairType, space: Space, axis: Any) -> Any:  # (dim,) floats, a U joint's pair of them, or None
    if axis is None:
        return None
    if pair in {PairType.S, PairType.FIXED}:
        raise MechanismError(f"a {pair.value!r} joint takes no 'axis', got {_show(axis)}")
    if space is Space.PLANAR and pair is PairType.R:
        unit = _unit(_vector(axis, 3, "a planar R joint turns about the plane normal: 'axis' must be "
                                      "[0.0, 0.0, 1.0] or [0.0, 0.0, -1.0]"), "'axis'")
        if abs(abs(unit[2]) - 1.0) > 1e-12:
            raise MechanismError(f"a planar R joint turns about the plane normal: 'axis' must be [0.0, 0.0, 1.0] "
                                 f"or [0.0, 0.0, -1.0], got {_show(axis)}")
        return (0.0, 0.0, math.copysign(1.0, unit[2]))
    if pair is PairType.U:
        text = "a U joint takes its two axes as [[x1, y1, z1], [x2, y2, z2]]"
        if hasattr(axis, "tolist") and not isinstance(axis, (list, tuple)):
            axis = axis.tolist()
        if not isinstance(axis, (list, tuple)) or len(axis) != 2:
            raise MechanismError(f"{text}, got {_show(axis)}")
        u1, u2 = (_unit(_vector(a, 3, text), f"U axis {k}") for k, a in enumerate(axis, 1))
        cross = (u1[1] * u2[2] - u1[2] * u2[1], u1[2] * u2[0] - u1[0] * u2[2], u1[0] * u2[1] - u1[1] * u2[0])
        if math.hypot(*cross) < 1e-9:
            raise MechanismError(f"the two axes of a U joint must not be parallel, got {_show(axis)}")
        return (u1, u2)
    dim = 2 if space is Space.PLANAR else 3
    what = "the P direction" if pair is PairType.P else f"the {pair.value} axis"
    shape = "[dx, dy]" if dim == 2 else "[x, y, z]"
    return _unit(_vector(axis, dim, f"'axis' ({what}) must be {shape} in a {space.value} mechanism"), "'axis'")


def _vector(value: Any, n: int, text: str) -> tuple[float, ...]:
    """``value`` (a list, tuple or 1-D array) as ``n`` finite floats."""
    if hasattr(value, "tolist") and not isinstance(value, (list, tuple)):
        value = value.tolist()  # a numpy array (or scalar, rejected below)
    ok = (isinstance(value, (list, tuple)) and len(value) == n
          and all(_is_number(v) and math.isfinite(v) for v in value))
    if not ok:
        raise MechanismError(f"{text} ({n} finite numbers), got {_show(value)}")
    return tuple(float(v) for v in value)


def _is_number(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _unit(v: tuple[float, ...], what: str) -> tuple[float, ...]:
    scale = max(abs(c) for c in v)
    if scale == 0.0:
        raise MechanismError(f"{what} must not be zero, got {list(v)}")
    w = [c / scale for c in v]  # no overflow for huge components
    norm = math.sqrt(sum(c * c for c in w))
    return tuple(c / norm for c in w)


def _show(value: Any) -> str:
    text = repr(list(value) if isinstance(value, tuple) else value)
    return text if len(text) <= 80 else text[:77] + "..."
