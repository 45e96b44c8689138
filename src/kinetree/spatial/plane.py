"""The lecture's elementary planar transforms ``R(θ)``, ``Tx(d)``, ``Ty(d)`` as SE2, batched over the argument.

A planar serial chain reads left to right, e.g. ``T_0_3 = R(θ1) @ Tx(L1) @ R(θ2) @ Tx(L2) @ R(θ3) @ Tx(L3)``.
"""

from __future__ import annotations

import numpy as np

from ._checks import as_float_array
from ._functional import homogeneous
from ._se2 import SE2
from ._so2 import rot2

__all__ = ["R", "Tx", "Ty"]


def R(theta: np.ndarray) -> SE2:
    """Pure rotation by ``theta: (*batch,)`` (counter-clockwise)."""
    return SE2(homogeneous(rot2(theta), np.zeros(2)))


def _translation(d: np.ndarray, axis: int) -> SE2:
    d = as_float_array(d, "d")
    p = np.zeros(d.shape + (2,))
    p[..., axis] = d
    return SE2(homogeneous(np.eye(2), p))


def Tx(d: np.ndarray) -> SE2:
    """Pure translation by ``d: (*batch,)`` along x."""
    return _translation(d, 0)


def Ty(d: np.ndarray) -> SE2:
    """Pure translation by ``d: (*batch,)`` along y."""
    return _translation(d, 1)
