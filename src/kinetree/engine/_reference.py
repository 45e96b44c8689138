"""The exact reference FK over the array form: one vectorised numpy pass over the joints.

``T_root_child = T_root_parent @ T_parent_joint @ M(v)`` for each joint in topological order, with
``v = multiplier · q[q_start:q_start + q_count] + offset``; no loop over configurations. Every compiled
path is tested against this one (docs/conventions.md, "FK paths").
"""

from __future__ import annotations

from typing import Any

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._arrays import KinematicArrays
from kinetree.joints import MotionKind
from kinetree.joints._types import motion_matrix

__all__ = ["check_configuration", "check_out", "reference_fk"]


def check_configuration(arrays: KinematicArrays, q: Any) -> np.ndarray:
    """``q`` as a float array of shape ``(*batch, nq)``; raises naming the expected layout (and a masked,
    complex, date or time value, which a float conversion would silently change)."""
    if isinstance(q, np.ma.MaskedArray):
        if np.ma.getmaskarray(q).any():
            raise ConfigurationError(f"{arrays.name}: q has masked values; give every coordinate (q.filled(...))")
        q = np.ma.getdata(q)
    try:
        raw = q if isinstance(q, np.ndarray) else np.asarray(q)
    except (TypeError, ValueError):  # (ragged: the float conversion below says so)
        raw = None
    if raw is not None:
        kind = raw.dtype.kind
        if kind in "mM":
            raise ConfigurationError(f"{arrays.name}: q must be numbers (radians, metres), got {raw.dtype} values")
        if kind == "c":
            if np.any(raw.imag != 0):
                raise ConfigurationError(f"{arrays.name}: q is complex with a nonzero imaginary part "
                                         f"(e.g. {raw.flat[int(np.argmax(raw.imag.ravel() != 0))]}); give real numbers")
            raw = raw.real
    try:
        arr = np.asarray(q if raw is None else raw, dtype=float)  # (a list converted once)
    except (TypeError, ValueError) as e:
        raise ConfigurationError(f"{arrays.name}: q must be an array of numbers of shape (*batch, nq) with "
                                 f"nq = {arrays.nq}: {e}") from None
    if arr.ndim == 0 or arr.shape[-1] != arrays.nq:
        raise ConfigurationError(
            f"{arrays.name}: q must have shape (nq,) or (*batch, nq) with nq = {arrays.nq} "
            f"({', '.join(arrays.actuated_joint_names) or 'no actuated joints'}), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ConfigurationError(f"{arrays.name}: q contains non-finite values (nan or inf)")
    return arr


def check_out(out: Any, shape: tuple[int, ...]) -> np.ndarray:
    """``out`` itself when it is a writeable, C-contiguous float64 array of ``shape``; else the error."""
    if (isinstance(out, np.ndarray) and out.shape == shape and out.dtype == np.float64
            and out.flags.writeable and out.flags.c_contiguous):
        return out
    got = (f"a {'read-only ' if not out.flags.writeable else ''}"
           f"{'' if out.flags.c_contiguous else 'non-contiguous '}{out.dtype} array of shape {out.shape}"
           if isinstance(out, np.ndarray) else type(out).__name__)
    raise ConfigurationError(f"out must be a writeable, C-contiguous float64 array of shape {shape}, got {got}")


def joint_values(arrays: KinematicArrays, q: np.ndarray, i: int) -> np.ndarray:
    """``(*batch, q_count[i])`` the values joint i's motion takes (mimic relations applied)."""
    start = int(arrays.q_start[i])
    values = q[..., start:start + int(arrays.q_count[i])]
    m, o = float(arrays.multiplier[i]), float(arrays.offset[i])
    if m != 1.0 or o != 0.0:
        values = m * values + o
    return values


def _step(arrays: KinematicArrays, q: np.ndarray, i: int, T_root_parent: np.ndarray) -> np.ndarray:
    T_root_joint = T_root_parent @ arrays.T_parent_joint[i]
    kind = int(arrays.kind[i])
    if kind == MotionKind.FIXED:
        return T_root_joint
    M = motion_matrix(MotionKind(kind), arrays.axis[i], arrays.aligned(i), arrays.basis(i),
                      joint_values(arrays, q, i), arrays.joint_names[i])
    return T_root_joint @ M


def reference_fk(arrays: KinematicArrays, q: Any, link_index: int | None = None) -> np.ndarray:
    """``(*batch, nq) -> (*batch, n_links, 4, 4)`` base-frame poses, or ``(*batch, 4, 4)`` of one link."""
    q = check_configuration(arrays, q)
    batch = q.shape[:-1]
    if link_index is not None:
        T_root_link = np.broadcast_to(np.eye(4), batch + (4, 4)).copy()
        for i in arrays.path_to(link_index):
            T_root_link = _step(arrays, q, i, T_root_link)
        return T_root_link
    Ts_root_link = np.empty(batch + (arrays.n_links, 4, 4))
    Ts_root_link[..., 0, :, :] = np.eye(4)
    for i, parent in enumerate(arrays.parent_indices.tolist()):
        Ts_root_link[..., i + 1, :, :] = _step(arrays, q, i, Ts_root_link[..., parent, :, :])
    return Ts_root_link
