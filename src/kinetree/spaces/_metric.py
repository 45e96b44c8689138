"""How well the link moves at each sampled configuration: the Jacobian metric a workspace is coloured by.

Every metric is of the ``local_world_aligned`` Jacobian J of the link (``robot.jacobian``: the native
core when it is built) at the sample's own configuration, is ≥ 0, larger is better and 0 at a
singularity (docs/conventions.md, "Jacobians and velocity coordinates", "Workspace metrics"):

- ``manipulability``: Yoshikawa's ``sqrt(det(J Jᵀ))`` of all six rows (exactly 0 when fewer than six joints
  move the link), :attr:`JacobianMetrics.manipulability`;
- ``translational`` / ``rotational``: the same of the three linear / angular rows,
  :attr:`JacobianMetrics.manipulability_translation` / ``manipulability_rotation``;
- ``planar``: of the two in-plane linear rows ``(e1ᵀ; e2ᵀ) J_v`` of a link moving in a plane
  (:func:`~kinetree.spaces.motion_plane`): ``l1 l2 |sin θ2|`` for a 2R arm (the 3-row ``translational`` of a
  planar arm is 0: nothing moves it out of its plane);
- ``inverse_condition``: ``σ_min / σ_max`` in [0, 1] of J with its linear rows divided by the robot's size,
  ``1 / JacobianMetrics.condition``.

Manipulabilities carry J's units (metres per radian for a revolute joint's linear rows, 1 for its angular
rows and for a prismatic joint's linear rows): compare them within one robot, not across robots.
"""

from __future__ import annotations

import enum
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._choices import parse_choice
from kinetree.engine._metrics import _scaled_singular_values, _yoshikawa
from kinetree.model import Robot
from kinetree.spaces._plane import Plane, motion_plane

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["MetricSummary", "WorkspaceMetric", "check_metric", "sample_metric"]


class WorkspaceMetric(enum.Enum):
    """The Jacobian metric a workspace is coloured by (module docstring): each ≥ 0, larger is better."""

    MANIPULABILITY = "manipulability"
    TRANSLATIONAL = "translational"
    ROTATIONAL = "rotational"
    PLANAR = "planar"
    INVERSE_CONDITION = "inverse_condition"

    @classmethod
    def parse(cls, metric: WorkspaceMetric | str) -> WorkspaceMetric:
        """``metric`` as a member; the error lists the valid names."""
        return parse_choice(cls, metric, "metric", "kinetree.spaces.WorkspaceMetric")

    @property
    def label(self) -> str:
        """The metric's name and formula: ``"translational manipulability √det(Jᵥ Jᵥᵀ)"``."""
        name, symbol, _ = _DESCRIPTIONS[self]
        return f"{name} {symbol}"

    @property
    def symbol(self) -> str:
        """The formula alone, for a colour bar: ``"√det(Jᵥ Jᵥᵀ)"``."""
        return _DESCRIPTIONS[self][1]

    @property
    def units(self) -> str:
        """A note on the units: ``"unit-free"``, or J's (a value to compare within one robot, not across)."""
        return _DESCRIPTIONS[self][2]


_J_UNITS = "units of J: m/rad, m/m"
_DESCRIPTIONS = {
    WorkspaceMetric.MANIPULABILITY: ("manipulability", "√det(J Jᵀ)", _J_UNITS),
    WorkspaceMetric.TRANSLATIONAL: ("translational manipulability", "√det(Jᵥ Jᵥᵀ)", _J_UNITS),
    WorkspaceMetric.ROTATIONAL: ("rotational manipulability", "√det(Jω Jωᵀ)", "unit-free"),
    WorkspaceMetric.PLANAR: ("in-plane manipulability", "√det(Jₚ Jₚᵀ)", _J_UNITS),
    WorkspaceMetric.INVERSE_CONDITION: ("inverse condition number", "σ_min/σ_max",
                                        "unit-free; lengths / robot size"),
}


class MetricSummary(NamedTuple):
    """A metric over the ``samples`` accepted samples of a workspace: exact ``min`` and ``max``, and the lower
    ``median`` (the ⌈n/2⌉-th smallest) within a relative 2⁻¹⁷; NaN when no sample was accepted."""

    metric: WorkspaceMetric
    samples: int
    min: float
    median: float
    max: float

    def as_dict(self) -> dict[str, Any]:
        """``{"name", "samples", "min", "median", "max"}``, None for NaN (JSON has no NaN)."""
        def number(x: float) -> float | None:
            return None if np.isnan(x) else float(x)

        return {"name": self.metric.value, "samples": self.samples, "min": number(self.min),
                "median": number(self.median), "max": number(self.max)}


def check_metric(robot: Robot, link: str, metric: WorkspaceMetric | str, plane: Plane | None = None
                 ) -> tuple[WorkspaceMetric, Plane | None]:
    """``metric`` as a member and, for ``planar``, the link's motion plane (``plane``, else
    :func:`~kinetree.spaces.motion_plane`); an error naming the valid metrics for an unknown one, or for
    ``planar`` when the link moves in space."""
    metric = WorkspaceMetric.parse(metric)
    if metric is WorkspaceMetric.PLANAR and plane is None:
        plane = motion_plane(robot, link)
        if plane is None:
            raise ConfigurationError(
                f"metric 'planar' is the in-plane manipulability of a link moving in a plane; {link!r} of "
                f"{robot.name} moves in space: choose one of "
                + ", ".join(repr(m.value) for m in WorkspaceMetric if m is not WorkspaceMetric.PLANAR))
    return metric, plane


def sample_metric(robot: Robot, q: ArrayLike, link: str, metric: WorkspaceMetric | str,
                  plane: Plane | None = None) -> np.ndarray:
    """The ``metric`` of ``link`` at each configuration of ``q: (n, nq)``, ``(n,)``: the very numbers of
    :func:`kinetree.engine.jacobian_metrics` (``inverse_condition``: σ_min / σ_max, 0 when σ_max = 0).
    ``planar`` needs the link's motion ``plane`` (default: :func:`~kinetree.spaces.motion_plane`)."""
    metric, plane = check_metric(robot, link, metric, plane)
    q = robot.check_configuration(q)
    J = robot.jacobian(q, link)
    if metric is WorkspaceMetric.MANIPULABILITY:
        return _yoshikawa(J)
    if metric is WorkspaceMetric.TRANSLATIONAL:
        return _yoshikawa(J[..., :3, :])
    if metric is WorkspaceMetric.ROTATIONAL:
        return _yoshikawa(J[..., 3:, :])
    if metric is WorkspaceMetric.PLANAR:
        E_root_plane = np.stack([plane.e1, plane.e2])  # type: ignore[union-attr]  # (2, 3): in-plane axes as rows
        return _yoshikawa(E_root_plane @ J[..., :3, :])
    sv = _scaled_singular_values(robot, J)
    if not sv.shape[-1]:
        return np.zeros(q.shape[:-1])
    smax, smin = sv[..., 0], sv[..., -1]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(smax > 0, smin / np.where(smax > 0, smax, 1.0), 0.0)
