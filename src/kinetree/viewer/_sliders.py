"""One slider per joint coordinate, within its limits, and the configuration q the sliders give.

Revolute and prismatic joints slide within ``<limit>`` (radians, metres); continuous joints over ±π;
planar joints get three sliders (u, v in metres over ±1, θ over ±π); floating joints six (x, y, z over
±1 m, then roll, pitch, yaw, turned into the joint's quaternion xyzw). Mimic and fixed joints have no
slider: they follow (docs/conventions.md, "Mimic").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Mapping

import numpy as np

from kinetree.joints import JointType
from kinetree.spatial import matrix_to_quat_xyzw, matrix_to_rpy, quat_xyzw_to_matrix, rpy_to_matrix

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from kinetree.model import Robot

__all__ = ["SliderSpec", "carry_over_values", "configuration_from_sliders", "slider_specs", "sliders_from_configuration"]

#: Range of a coordinate with no limits: translations (metres) and angles (radians).
FREE_TRANSLATION = 1.0
FREE_ANGLE = math.pi


@dataclass(frozen=True)
class SliderSpec:
    """A slider: ``label`` (unique; the joint name, or ``joint.u``, ``joint.roll``, … for several
    coordinates), the ``joint`` it moves and which of its slider coordinates (``part``), its range
    ``[min, max]``, ``step``, ``initial`` (neutral) value and ``unit`` (``"rad"`` or ``"m"``).
    ``fixed`` is True when min == max (a joint whose limits pin it)."""

    label: str
    joint: str
    part: int
    min: float
    max: float
    step: float
    initial: float
    unit: str

    @property
    def fixed(self) -> bool:
        """True when the range is a single value and the slider cannot move."""
        return self.max <= self.min

    def clip(self, value: float) -> float:
        """``value`` moved into ``[min, max]``."""
        return float(min(max(value, self.min), self.max))


def _step(lo: float, hi: float) -> float:
    """A round step of about 1/500 of the range: 10^k, at least 1e-4."""
    span = hi - lo
    if not math.isfinite(span) or span <= 0:
        return 1e-3
    return max(1e-4, 10.0 ** math.floor(math.log10(span / 500.0)))


def _spec(label: str, joint: str, part: int, lo: float, hi: float, initial: float, unit: str) -> SliderSpec:
    return SliderSpec(label, joint, part, float(lo), float(hi), _step(lo, hi), float(min(max(initial, lo), hi)), unit)


def slider_specs(robot) -> tuple[SliderSpec, ...]:  # noqa: ANN001 - a Robot
    """The sliders of ``robot``, in q order (``robot.joint_names``)."""
    neutral = robot.neutral_configuration()
    out: list[SliderSpec] = []
    for name in robot.joint_names:
        joint = robot.joint(name)
        s = robot.q_slice(name)
        t = joint.type
        if t in (JointType.REVOLUTE, JointType.PRISMATIC):
            lo, hi = float(robot.lower_limits[s.start]), float(robot.upper_limits[s.start])
            free = FREE_ANGLE if t is JointType.REVOLUTE else FREE_TRANSLATION
            lo = lo if math.isfinite(lo) else -free
            hi = hi if math.isfinite(hi) else free
            out.append(_spec(name, name, 0, lo, hi, neutral[s.start], "rad" if t is JointType.REVOLUTE else "m"))
        elif t is JointType.CONTINUOUS:
            out.append(_spec(name, name, 0, -FREE_ANGLE, FREE_ANGLE, neutral[s.start], "rad"))
        elif t is JointType.PLANAR:
            for part, (suffix, free, unit) in enumerate((("u", FREE_TRANSLATION, "m"), ("v", FREE_TRANSLATION, "m"),
                                                         ("theta", FREE_ANGLE, "rad"))):
                out.append(_spec(f"{name}.{suffix}", name, part, -free, free, neutral[s.start + part], unit))
        elif t is JointType.FLOATING:
            for part, axis in enumerate("xyz"):
                out.append(_spec(f"{name}.{axis}", name, part, -FREE_TRANSLATION, FREE_TRANSLATION,
                                 neutral[s.start + part], "m"))
            for part, angle in enumerate(("roll", "pitch", "yaw")):
                lo, hi = (-math.pi / 2, math.pi / 2) if angle == "pitch" else (-math.pi, math.pi)
                out.append(_spec(f"{name}.{angle}", name, 3 + part, lo, hi, 0.0, "rad"))
    return tuple(out)


def configuration_from_sliders(robot, specs: tuple[SliderSpec, ...],  # noqa: ANN001 - a Robot
                               values: Mapping[str, float]) -> np.ndarray:
    """``(nq,)`` from slider ``values`` by label (missing labels: the slider's initial value); a floating
    joint's roll, pitch, yaw become its quaternion xyzw (``R = Rz(yaw) Ry(pitch) Rx(roll)``)."""
    q = robot.neutral_configuration()
    rpy: dict[str, list[float]] = {}
    for spec in specs:
        value = spec.clip(float(values.get(spec.label, spec.initial)))
        start = robot.q_slice(spec.joint).start
        if robot.joint(spec.joint).type is JointType.FLOATING and spec.part >= 3:
            rpy.setdefault(spec.joint, [0.0, 0.0, 0.0])[spec.part - 3] = value
        else:
            q[start + spec.part] = value
    for joint, angles in rpy.items():
        start = robot.q_slice(joint).start
        q[start + 3:start + 7] = matrix_to_quat_xyzw(rpy_to_matrix(np.asarray(angles)))
    return q


def sliders_from_configuration(robot: Robot, specs: tuple[SliderSpec, ...], q: ArrayLike) -> dict[str, float]:
    """The slider values that show configuration ``q`` (clipped to each slider's range)."""
    q = np.asarray(q, dtype=float)
    out: dict[str, float] = {}
    for spec in specs:
        start = robot.q_slice(spec.joint).start
        if robot.joint(spec.joint).type is JointType.FLOATING and spec.part >= 3:
            rpy = matrix_to_rpy(quat_xyzw_to_matrix(q[start + 3:start + 7]))
            out[spec.label] = spec.clip(float(rpy[spec.part - 3]))
        else:
            out[spec.label] = spec.clip(float(q[start + spec.part]))
    return out


def carry_over_values(old_values: Mapping[str, float], new_specs: tuple[SliderSpec, ...]) -> dict[str, float]:
    """Slider values for a reloaded robot: each slider whose label existed before keeps its value
    (clipped into its new range); new sliders start at their initial value."""
    return {spec.label: spec.clip(old_values[spec.label]) if spec.label in old_values else spec.initial
            for spec in new_specs}
