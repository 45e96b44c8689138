"""The per-robot FK plan for the compiled kernels: the tree as flat arrays, specialised once.

A plan (built from the robot's array form) is a list of steps ``T_root_child = T_root_parent @ O @ M(v)`` with ``O`` the joint origin
(3×4 affine) and ``M`` the joint motion, ``v = multiplier · q[start] + offset`` (mimic resolved).
Specialised at build time: an origin whose rotation is a signed permutation (within 1e-14 of one,
e.g. URDF rpy ±π/2) is applied by moving columns; an axis along ±x, ±y, ±z touches two columns
(revolute) or one (prismatic); for a single link, fixed joints are folded into the next origin.
numpy only: building a plan never imports numba.
"""

from __future__ import annotations

import numpy as np

from kinetree.engine._arrays import KinematicArrays
from kinetree.joints import MotionKind

__all__ = ["plan_steps"]

# motion kinds (column I_MOTION of a step)
FIXED, REV_ALIGNED, REV_GENERAL, PRISM_ALIGNED, PRISM_GENERAL, PLANAR, FLOATING = range(7)
# integer step layout
I_PARENT, I_CHILD, I_PERM, I_MOTION, I_AXIS, I_START, I_SRC0, I_SRC1, I_SRC2, I_OUT = range(10)
N_INT = 10
# float step layout: 0..11 origin (3×4 row-major), 12..14 column signs, 15 axis sign,
# 16..18 axis, 19 multiplier, 20 offset, 21..23 planar e1, 24..26 planar e2
F_SIGN, F_AXSIGN, F_AXIS, F_MULT, F_OFF, F_E1, F_E2 = 12, 15, 16, 19, 20, 21, 24
N_FLOAT = 27
SNAP = 1e-14

_MOTION = {MotionKind.FIXED: FIXED, MotionKind.PLANAR: PLANAR, MotionKind.FLOATING: FLOATING}


def plan_steps(arrays: KinematicArrays, target: int | tuple[int, ...] | None
               ) -> tuple[np.ndarray, np.ndarray, int, int]:
    """``(si, sf, n_slots, root_out)``: the steps computing ``target`` and the output position of the
    root's identity (−1: none). ``target`` None: every link (slot and output = link index); a link
    index: its root path, fixed joints folded, slots ping-ponging 0/1, output 0; a tuple of link
    indices: the joints on their root paths (slot = link index), output k for ``target[k]``."""
    if target is None:
        ints, floats = [], []
        for i in range(arrays.n_joints):
            ri, rf = _joint_row(arrays, i)
            parent = int(arrays.parent_indices[i])
            ri[I_PARENT], ri[I_CHILD], ri[I_OUT] = (parent if parent > 0 else -1), i + 1, i + 1
            ints.append(ri)
            floats.append(rf)
        return (*_pack(ints, floats), arrays.n_links, 0)
    if isinstance(target, tuple):
        wanted = {link: k for k, link in enumerate(target)}
        needed = sorted({j for link in target for j in arrays.path_to(link)})
        ints, floats = [], []
        for i in needed:
            ri, rf = _joint_row(arrays, i)
            parent = int(arrays.parent_indices[i])
            ri[I_PARENT], ri[I_CHILD], ri[I_OUT] = (parent if parent > 0 else -1), i + 1, wanted.get(i + 1, -1)
            ints.append(ri)
            floats.append(rf)
        if not ints:  # only the root
            ri, rf = _fixed_row(np.eye(4))
            ri[I_PARENT], ri[I_CHILD], ri[I_OUT] = -1, 0, -1
            ints.append(ri)
            floats.append(rf)
        return (*_pack(ints, floats), arrays.n_links, wanted.get(0, -1))
    ints, floats, pending = [], [], None  # pending: accumulated fixed origin (4×4)
    for j in arrays.path_to(target):
        T = arrays.T_parent_joint[j]
        if arrays.kind[j] == MotionKind.FIXED:
            pending = T if pending is None else pending @ T
            continue
        origin = T if pending is None else pending @ T
        pending = None
        ri, rf = _joint_row(arrays, j, origin)
        ints.append(ri.copy())
        floats.append(rf)
    if pending is not None or not ints:
        ri, rf = _fixed_row(np.eye(4) if pending is None else pending)
        ints.append(ri)
        floats.append(rf)
    for n, ri in enumerate(ints):
        ri[I_PARENT] = -1 if n == 0 else (n - 1) % 2
        ri[I_CHILD], ri[I_OUT] = n % 2, (0 if n == len(ints) - 1 else -1)
    return (*_pack(ints, floats), 2, -1)


def _pack(ints: list[np.ndarray], floats: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    si = np.ascontiguousarray(np.array(ints, dtype=np.int64).reshape(-1, N_INT))
    sf = np.ascontiguousarray(np.array(floats, dtype=np.float64).reshape(-1, N_FLOAT))
    return si, sf


def _origin_fields(origin: np.ndarray, ri: np.ndarray, rf: np.ndarray) -> None:
    R = origin[:3, :3]
    rf[0:12] = origin[:3, :4].reshape(-1)
    snapped = np.where(np.abs(R) < SNAP, 0.0, np.where(np.abs(np.abs(R) - 1.0) < SNAP, np.sign(R), R))
    is_perm = (np.all(np.isin(snapped, (-1.0, 0.0, 1.0)))
               and np.all(np.count_nonzero(snapped, axis=0) == 1)
               and np.all(np.count_nonzero(snapped, axis=1) == 1))
    ri[I_PERM] = int(is_perm)
    if is_perm:  # column j of P @ O is sign_j · column src_j of P
        src = np.argmax(np.abs(snapped), axis=0)
        ri[I_SRC0:I_SRC2 + 1] = src
        rf[F_SIGN:F_SIGN + 3] = snapped[src, np.arange(3)]


def _fixed_row(origin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ri, rf = np.zeros(N_INT, dtype=np.int64), np.zeros(N_FLOAT)
    ri[I_MOTION] = FIXED
    _origin_fields(np.asarray(origin, dtype=float), ri, rf)
    return ri, rf


def _joint_row(arrays: KinematicArrays, i: int, origin: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    ri, rf = _fixed_row(arrays.T_parent_joint[i] if origin is None else origin)
    kind = int(arrays.kind[i])
    if kind in (MotionKind.REVOLUTE, MotionKind.PRISMATIC):
        prism = kind == MotionKind.PRISMATIC
        if arrays.axis_index[i] >= 0:
            ri[I_MOTION] = PRISM_ALIGNED if prism else REV_ALIGNED
            ri[I_AXIS], rf[F_AXSIGN] = arrays.axis_index[i], arrays.axis_sign[i]
        else:
            ri[I_MOTION] = PRISM_GENERAL if prism else REV_GENERAL
    else:
        ri[I_MOTION] = _MOTION[MotionKind(kind)]
    rf[F_AXIS:F_AXIS + 3] = arrays.axis[i]
    ri[I_START] = arrays.q_start[i]
    rf[F_MULT], rf[F_OFF] = arrays.multiplier[i], arrays.offset[i]
    if kind == MotionKind.PLANAR:
        rf[F_E1:F_E1 + 3], rf[F_E2:F_E2 + 3] = arrays.planar_e1[i], arrays.planar_e2[i]
    return ri, rf
