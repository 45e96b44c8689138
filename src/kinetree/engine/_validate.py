"""The validators every tier and the model share: a configuration ``q`` and an ``out=`` array, checked
(and ``q`` converted) before any kinematics reads them, with the error that names what would be valid."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from kinetree._errors import ConfigurationError
from kinetree.engine._arrays import KinematicArrays

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["check_configuration", "check_out"]


def check_configuration(arrays: KinematicArrays, q: ArrayLike, *, finite: bool = True) -> np.ndarray:
    """``q`` as a float array of shape ``(*batch, nq)``; raises naming the expected layout (and a masked,
    complex, date or time value, which a float conversion would silently change) and, with ``finite``, a
    non-finite value (the native core flags those rows itself, and its caller raises this same error)."""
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
    if finite and not np.all(np.isfinite(arr)):
        raise ConfigurationError(f"{arrays.name}: q contains non-finite values (nan or inf)")
    return arr


def check_out(out: Any, shape: tuple[int, ...]) -> np.ndarray:
    """``out`` itself when it is a writeable, C-contiguous (and aligned) float64 array of ``shape``; else the
    error."""
    if (isinstance(out, np.ndarray) and out.shape == shape and out.dtype == np.float64
            and out.flags.writeable and out.flags.c_contiguous and out.flags.aligned):
        return out
    got = (f"a {'read-only ' if not out.flags.writeable else ''}"
           f"{'' if out.flags.c_contiguous else 'non-contiguous '}{'' if out.flags.aligned else 'misaligned '}"
           f"{out.dtype} array of shape {out.shape}"
           if isinstance(out, np.ndarray) else type(out).__name__)
    raise ConfigurationError(f"out must be a writeable, C-contiguous float64 array of shape {shape}, got {got}")
