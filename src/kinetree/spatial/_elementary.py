"""The lecture's elementary spatial transforms ``Rx, Ry, Rz, Tx, Ty, Tz`` as SE3, batched over the argument."""

from __future__ import annotations

import numpy as np

from ._checks import as_float_array
from ._functional import homogeneous, rot_x, rot_y, rot_z
from ._se3 import SE3

__all__ = ["Rx", "Ry", "Rz", "Tx", "Ty", "Tz"]


def _translation(d: np.ndarray, axis: int) -> SE3:
    d = as_float_array(d, "d")
    p = np.zeros(d.shape + (3,))
    p[..., axis] = d
    return SE3(homogeneous(np.eye(3), p))


def Rx(theta: np.ndarray) -> SE3:
    """Pure rotation about x by ``theta: (*batch,)``."""
    return SE3(homogeneous(rot_x(theta), np.zeros(3)))


def Ry(theta: np.ndarray) -> SE3:
    """Pure rotation about y by ``theta: (*batch,)``."""
    return SE3(homogeneous(rot_y(theta), np.zeros(3)))


def Rz(theta: np.ndarray) -> SE3:
    """Pure rotation about z by ``theta: (*batch,)``."""
    return SE3(homogeneous(rot_z(theta), np.zeros(3)))


def Tx(d: np.ndarray) -> SE3:
    """Pure translation by ``d: (*batch,)`` along x."""
    return _translation(d, 0)


def Ty(d: np.ndarray) -> SE3:
    """Pure translation by ``d: (*batch,)`` along y."""
    return _translation(d, 1)


def Tz(d: np.ndarray) -> SE3:
    """Pure translation by ``d: (*batch,)`` along z."""
    return _translation(d, 2)
