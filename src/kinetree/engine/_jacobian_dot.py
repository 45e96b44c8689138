"""The time derivative of a Jacobian, ``J̇(q, v) = d/dt J(q(t))`` along a motion with velocity ``v``
(acceleration-level control: ``a = J v̇ + J̇ v``).

Every column of the world Jacobian is a unit twist S fixed in some frame F (the joint frame for a planar
or floating joint's translations, the child frame otherwise); as F moves with world twist V_F, the
column changes as ``Ṡ = ad(V_F) S = (ω × s_v + v × s_ω, ω × s_ω)`` (linear part first), V_F the sum of the
twists of the joints before it (and of the joint's own freedoms for the child frame). The two local frames
follow from ``J_lwa = [[I, −[p]×], [0, I]] J_world`` and ``J_local = diag(Rᵀ, Rᵀ) J_lwa``:
``J̇_lwa = [[I, −[p]×], [0, I]] J̇_world − [[0, [ṗ]×], [0, 0]] J_world`` and
``J̇_local = diag(Rᵀ, Rᵀ) (J̇_lwa − diag([ω]×, [ω]×) J_lwa)``, with ṗ the point's velocity, ω the link's.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._arrays import RobotLike
from kinetree.engine._choices import JacobianFrame
from kinetree.engine._reference import reference_fk
from kinetree.engine._twists import check_point, joint_twists, skew
from kinetree.engine._validate import check_configuration, check_out
from kinetree.joints import MotionKind

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["jacobian_derivative"]


def _ad(V: np.ndarray, S: np.ndarray) -> np.ndarray:
    """``ad(V) S`` for twists ``V (*batch, 6)`` and columns ``S (*batch, 6, k)``."""
    v, w = V[..., None, :3], V[..., None, 3:]
    sv, sw = np.swapaxes(S[..., :3, :], -1, -2), np.swapaxes(S[..., 3:, :], -1, -2)
    return np.swapaxes(np.concatenate([np.cross(w, sv) + np.cross(v, sw), np.cross(w, sw)], axis=-1), -1, -2)


def jacobian_derivative(robot: RobotLike, q: ArrayLike, v: Any, link: str, *,
                        frame: JacobianFrame | str = JacobianFrame.LOCAL_WORLD_ALIGNED, point: Any = None,
                        out: np.ndarray | None = None) -> np.ndarray:
    """``J̇ (*batch, 6, dof)`` of ``link`` at ``q (*batch, nq)`` moving with velocity ``v (*batch, dof)``, in
    ``frame`` (as :func:`kinetree.engine.jacobian`; ``point`` in the link frame); numpy."""
    frame = JacobianFrame.parse(frame)
    arrays = robot.arrays
    q = check_configuration(arrays, q)
    try:
        v = np.asarray(v, dtype=float)
    except (TypeError, ValueError) as e:
        raise ConfigurationError(f"v must be an array of numbers of shape (*batch, dof) with dof = {arrays.nv}: "
                                 f"{e}") from None
    if v.ndim == 0 or v.shape[-1] != arrays.nv or not np.all(np.isfinite(v)):
        raise ConfigurationError(f"v must be a finite array of shape (dof,) or (*batch, dof) with dof = "
                                 f"{arrays.nv}, got shape {v.shape}")
    try:
        batch = np.broadcast_shapes(q.shape[:-1], v.shape[:-1])
    except ValueError:
        raise ConfigurationError(f"v of shape {v.shape} does not broadcast with q of shape {q.shape}") from None
    point = check_point(point, frame, batch)
    q = np.broadcast_to(q, batch + q.shape[-1:])
    v = np.broadcast_to(v, batch + v.shape[-1:])
    link_index = arrays.link_index(link)
    Ts = reference_fk(arrays, q)
    J = np.zeros(batch + (6, arrays.nv))
    Jd = np.zeros(batch + (6, arrays.nv))
    V = np.zeros(batch + (6,))  # the world twist of the frame reached so far along the path
    for i in arrays.path_to(link_index):
        kind = arrays.kind[i]
        if kind == MotionKind.FIXED:
            continue
        T_root_joint = Ts[..., arrays.parent_indices[i], :, :] @ arrays.T_parent_joint[i]
        S = np.stack(joint_twists(arrays, i, T_root_joint, Ts[..., i + 1, :, :]), axis=-1)  # (…, 6, k)
        k, v0, m = S.shape[-1], int(arrays.v_start[i]), float(arrays.multiplier[i])
        rates = m * v[..., v0:v0 + k]
        V_child = V + np.einsum("...ik,...k->...i", S, rates)
        n_joint = 2 if kind == MotionKind.PLANAR else 3 if kind == MotionKind.FLOATING else 0
        dS = np.concatenate([_ad(V, S[..., :n_joint]), _ad(V_child, S[..., n_joint:])], axis=-1)
        J[..., v0:v0 + k] += m * S
        Jd[..., v0:v0 + k] += m * dS
        V = V_child
    if frame is JacobianFrame.WORLD:
        result = Jd
    else:
        R, p = Ts[..., link_index, :3, :3], Ts[..., link_index, :3, 3]
        if point is not None:
            p = p + np.einsum("...ij,...j->...i", R, point)
        A = skew(p)
        J_lwa = J.copy()
        J_lwa[..., :3, :] -= A @ J[..., 3:, :]
        pdot = np.einsum("...ik,...k->...i", J_lwa[..., :3, :], v)
        result = Jd.copy()
        result[..., :3, :] -= A @ Jd[..., 3:, :] + skew(pdot) @ J[..., 3:, :]
        if frame is JacobianFrame.LOCAL:
            W = skew(np.einsum("...ik,...k->...i", J[..., 3:, :], v))  # the link's ω, world axes
            Rt = np.swapaxes(R, -1, -2)
            result[..., :3, :] = Rt @ (result[..., :3, :] - W @ J_lwa[..., :3, :])
            result[..., 3:, :] = Rt @ (result[..., 3:, :] - W @ J_lwa[..., 3:, :])
    if out is None:
        return result
    check_out(out, result.shape)[...] = result
    return out
