"""The FK plan the compiled kernels run: the robot's array form turned into steps, specialised once.

A plan is a structured array of :data:`STEP` records, one per step ``T_root_child = T_root_parent @ O @
M(v)``, with ``O`` the joint origin (3×4 affine) and ``M`` the joint motion, ``v = multiplier · q[q_start]
+ offset`` (mimic resolved). Specialised at build time: an origin whose rotation is a signed permutation
(within 1e-14 of one, e.g. URDF rpy ±π/2) is applied by moving columns; an axis along ±x, ±y, ±z touches
two columns (revolute) or one (prismatic); for a single link, fixed joints are folded into the next
origin. A pose is kept in a slot only while a later step still reads it (a chain needs two, a tree
about as many as it branches). Built from :class:`~kinetree.engine.KinematicArrays` only; the native
core receives the records as they are (``src/native/plan.hpp`` has the same layout, checked on load).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from kinetree.engine._arrays import KinematicArrays
from kinetree.engine._constants import Motion
from kinetree.engine._step import STEP
from kinetree.joints import MotionKind

__all__ = ["STEP", "Plan", "build_plan"]

FIXED, REV_ALIGNED, REV_GENERAL = Motion.FIXED, Motion.REV_ALIGNED, Motion.REV_GENERAL
PRISM_ALIGNED, PRISM_GENERAL, PLANAR, FLOATING = Motion.PRISM_ALIGNED, Motion.PRISM_GENERAL, Motion.PLANAR, Motion.FLOATING

SNAP = 1e-14

_MOTION = {MotionKind.FIXED: FIXED, MotionKind.PLANAR: PLANAR, MotionKind.FLOATING: FLOATING}


@dataclass(frozen=True, eq=False)
class Plan:
    """The steps that compute one target of a robot, and how their poses are kept and written."""

    #: ``(n_steps,)`` :data:`STEP` records, read-only
    steps: np.ndarray
    #: poses kept at once (slots)
    n_slots: int
    #: output position of the root's identity (−1: none)
    root_pos: int
    #: poses written per configuration (1 for one link)
    n_out: int
    nq: int
    nv: int

    def __post_init__(self) -> None:
        self.steps.setflags(write=False)

    def __reduce__(self) -> tuple:
        return (Plan, (self.steps, self.n_slots, self.root_pos, self.n_out, self.nq, self.nv))

    @cached_property
    def native(self) -> Any:
        """The plan as the native core holds it (built on first use; ``NativeCoreMissing`` without it)."""
        from kinetree.engine._native import require_native

        return require_native("compiled kinematics (kinetree.compile)").Plan(
            self.steps.view(np.uint8), self.n_slots, self.root_pos, self.n_out, self.nq, self.nv)


def build_plan(arrays: KinematicArrays, target: int | tuple[int, ...] | None) -> Plan:
    """The plan of ``target``: None, every link (output = link index, the root's identity at 0); a link
    index, its root path with fixed joints folded (slots ping-ponging 0/1, output 0); a tuple of link
    indices, the joints on their root paths (output k for ``target[k]``)."""
    steps, n_slots, root_pos = _steps(arrays, target)
    n_out = arrays.n_links if target is None else len(target) if isinstance(target, tuple) else 1
    return Plan(steps, n_slots, root_pos, n_out, arrays.nq, arrays.nv)


def _assign_slots(rows: list[np.ndarray], parents: list[int], children: list[int]) -> int:
    """Slots for the rows' poses (link ``children[k]`` from link ``parents[k]``, 0: the root): a pose's
    slot is freed after the last step that reads it, and a step never writes its parent's slot."""
    last_read = {p: k for k, p in enumerate(parents) if p > 0}
    slot_of: dict[int, int] = {}
    free: list[int] = []
    n_slots = 0
    for k, (p, c) in enumerate(zip(parents, children)):
        if free:
            slot = free.pop()
        else:
            slot, n_slots = n_slots, n_slots + 1
        rows[k]["parent"] = slot_of[p] if p > 0 else -1
        rows[k]["child"] = slot_of[c] = slot
        if p > 0 and last_read[p] == k:
            free.append(slot_of.pop(p))
        if c not in last_read:  # nothing reads it: only its output
            free.append(slot_of.pop(c))
    return max(n_slots, 1)


def _steps(arrays: KinematicArrays, target: int | tuple[int, ...] | None) -> tuple[np.ndarray, int, int]:
    if target is None or isinstance(target, tuple):
        wanted = ({i: i for i in range(arrays.n_links)} if target is None else
                  {link: k for k, link in enumerate(target)})
        joints = (range(arrays.n_joints) if target is None else
                  sorted({j for link in target for j in arrays.path_to(link)}))
        rows, parents, children = [], [], []
        for i in joints:
            r = _joint_row(arrays, i)
            r["out_index"] = wanted.get(i + 1, -1)
            rows.append(r)
            parents.append(int(arrays.parent_indices[i]))
            children.append(i + 1)
        if not rows:  # only the root
            r = _fixed_row(np.eye(4))
            r["parent"], r["child"], r["out_index"] = -1, 0, -1
            return _pack([r]), 1, wanted.get(0, -1)
        n_slots = _assign_slots(rows, parents, children)
        return _pack(rows), n_slots, wanted.get(0, -1)
    rows, pending = [], None  # pending: accumulated fixed origin (4×4)
    for j in arrays.path_to(target):
        T = arrays.T_parent_joint[j]
        if arrays.kind[j] == MotionKind.FIXED:
            pending = T if pending is None else pending @ T
            continue
        rows.append(_joint_row(arrays, j, T if pending is None else pending @ T))
        pending = None
    if pending is not None or not rows:
        rows.append(_fixed_row(np.eye(4) if pending is None else pending))
    for n, r in enumerate(rows):
        r["parent"] = -1 if n == 0 else (n - 1) % 2
        r["child"], r["out_index"] = n % 2, (0 if n == len(rows) - 1 else -1)
    return _pack(rows), 2, -1


def _pack(rows: list[np.ndarray]) -> np.ndarray:
    return np.ascontiguousarray(np.array(rows, dtype=STEP).reshape(-1))


def _fixed_row(origin: np.ndarray) -> np.ndarray:
    r = np.zeros((), dtype=STEP)
    r["motion"] = FIXED
    O = np.asarray(origin, dtype=float)
    R = O[:3, :3]
    r["origin"] = O[:3, :4].reshape(-1)
    snapped = np.where(np.abs(R) < SNAP, 0.0, np.where(np.abs(np.abs(R) - 1.0) < SNAP, np.sign(R), R))
    is_perm = (np.all(np.isin(snapped, (-1.0, 0.0, 1.0)))
               and np.all(np.count_nonzero(snapped, axis=0) == 1)
               and np.all(np.count_nonzero(snapped, axis=1) == 1))
    r["perm"] = int(is_perm)
    if is_perm:  # column j of P @ O is sign_j · column src_j of P
        src = np.argmax(np.abs(snapped), axis=0)
        r["src"] = src
        r["col_sign"] = snapped[src, np.arange(3)]
    return r


def _joint_row(arrays: KinematicArrays, i: int, origin: np.ndarray | None = None) -> np.ndarray:
    r = _fixed_row(arrays.T_parent_joint[i] if origin is None else origin)
    kind = int(arrays.kind[i])
    if kind in (MotionKind.REVOLUTE, MotionKind.PRISMATIC):
        prism = kind == MotionKind.PRISMATIC
        if arrays.axis_index[i] >= 0:
            r["motion"] = PRISM_ALIGNED if prism else REV_ALIGNED
            r["axis_index"], r["axis_sign"] = arrays.axis_index[i], arrays.axis_sign[i]
        else:
            r["motion"] = PRISM_GENERAL if prism else REV_GENERAL
    else:
        r["motion"] = _MOTION[MotionKind(kind)]
    r["axis"] = arrays.axis[i]
    r["q_start"], r["v_start"] = arrays.q_start[i], arrays.v_start[i]
    r["multiplier"], r["offset"] = arrays.multiplier[i], arrays.offset[i]
    if kind == MotionKind.PLANAR:
        r["e1"], r["e2"] = arrays.planar_e1[i], arrays.planar_e2[i]
    return r
