"""How well a link can move at a configuration: manipulability, conditioning, singularity (batched).

From the ``local_world_aligned`` Jacobian of the link (or of ``point``), linear rows first. Yoshikawa's
manipulability ``w = sqrt(det(J Jᵀ))`` of the full 6-row Jacobian and of its translation and rotation
rows; the singular values σ of J (``min(6, dof)`` of them, linear rows divided by the robot's size — the
sum of its joint offsets, the same for every configuration — so metres and radians compare): the condition number
σ_max / σ_min and σ_min. A configuration is singular
when σ_min ≤ tol · σ_max. det(J Jᵀ) does not depend on the frame (the frames are related by adjoints of
determinant 1); the translation part does, and is that of the link origin (or ``point``).
"""

from __future__ import annotations

import numbers
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._arrays import RobotLike
from kinetree.engine._choices import FKMethod
from kinetree.engine._jacobian import jacobian

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["JacobianMetrics", "jacobian_metrics", "singular"]


class JacobianMetrics(NamedTuple):
    """Each ``(*batch,)``: ``manipulability`` sqrt(det(J Jᵀ)) (6 rows; 0 with fewer than 6 freedoms),
    ``manipulability_translation`` and ``manipulability_rotation`` (3 rows each), ``condition``
    σ_max / σ_min (inf when σ_min = 0) and ``sigma_min``, of J with lengths in units of the robot's size."""

    manipulability: np.ndarray
    manipulability_translation: np.ndarray
    manipulability_rotation: np.ndarray
    condition: np.ndarray
    sigma_min: np.ndarray


def _yoshikawa(J: np.ndarray) -> np.ndarray:
    """sqrt(det(J Jᵀ)) as the product of J's singular values: exactly 0 when fewer columns than rows move
    the link (det(J Jᵀ) itself has a floor of ≈ √ε σ_max^r in floating point)."""
    r = J.shape[-2]
    moving = np.count_nonzero(np.any(J != 0.0, axis=-2), axis=-1)
    if J.shape[-1] < r:
        return np.zeros(J.shape[:-2])
    sv = np.linalg.svd(J, compute_uv=False)
    return np.where(moving >= r, np.prod(sv[..., :r], axis=-1), 0.0)


def _scaled_singular_values(robot: RobotLike, J: np.ndarray) -> np.ndarray:
    Js = J.copy()
    Js[..., :3, :] /= robot.arrays.length_scale  # metres in units of the robot's size: they compare with radians
    return np.linalg.svd(Js, compute_uv=False) if Js.shape[-1] else np.zeros(Js.shape[:-2] + (0,))


def jacobian_metrics(robot: RobotLike, q: ArrayLike, link: str, *, point: Any = None,
                     method: FKMethod | str = FKMethod.AUTO) -> JacobianMetrics:
    """The metrics of :class:`JacobianMetrics` of ``link`` at ``q (*batch, nq)``."""
    q = robot.check_configuration(q)
    J = jacobian(robot, q, link, point=point, method=method)
    sv = _scaled_singular_values(robot, J)
    smax = sv[..., 0] if sv.shape[-1] else np.zeros(q.shape[:-1])
    smin = sv[..., -1] if sv.shape[-1] else np.zeros(q.shape[:-1])
    with np.errstate(divide="ignore", invalid="ignore"):
        condition = np.where(smin > 0, smax / np.where(smin > 0, smin, 1.0), np.inf)
    return JacobianMetrics(_yoshikawa(J), _yoshikawa(J[..., :3, :]), _yoshikawa(J[..., 3:, :]), condition, smin)


def singular(robot: RobotLike, q: ArrayLike, link: str, tol: float = 1e-6, *, method: FKMethod | str = FKMethod.AUTO) -> Any:
    """``(*batch,)`` bool (a bool for one configuration): whether ``link`` is at a singularity at ``q``,
    σ_min ≤ tol · σ_max of its Jacobian (lengths in units of the robot's size; module docstring)."""
    if isinstance(tol, bool) or not isinstance(tol, numbers.Real) or not 0 <= tol < 1:
        raise ConfigurationError(f"tol must be a number in [0, 1) (relative to the largest singular value), "
                                 f"got {tol!r}")
    q = robot.check_configuration(q)
    sv = _scaled_singular_values(robot, jacobian(robot, q, link, method=method))
    if not sv.shape[-1]:
        result = np.ones(q.shape[:-1], dtype=bool)
    else:
        result = sv[..., -1] <= tol * sv[..., 0]
    return bool(result) if result.ndim == 0 else result
