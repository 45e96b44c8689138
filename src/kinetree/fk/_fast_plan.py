"""The per-robot FK plan for the compiled kernels: the tree as flat arrays, specialised once.

A plan is a list of steps ``T_root_child = T_root_parent @ O @ M(v)`` with ``O`` the joint origin
(3×4 affine) and ``M`` the joint motion, ``v = multiplier · q[start] + offset`` (mimic resolved).
Specialised at build time: an origin whose rotation is a signed permutation (within 1e-14 of one,
e.g. URDF rpy ±π/2) is applied by moving columns; an axis along ±x, ±y, ±z touches two columns
(revolute) or one (prismatic); for a single link, fixed joints are folded into the next origin.
numpy only: building a plan never imports numba.
"""

from __future__ import annotations

import weakref

import numpy as np

from kinetree.joints import JointType
from kinetree.model import Robot

__all__ = ["FKPlan", "plan_for"]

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

_MOTION = {JointType.FIXED: FIXED, JointType.PLANAR: PLANAR, JointType.FLOATING: FLOATING}


class FKPlan:
    """Steps of the full tree (``steps_all``) and, per link on demand, of its root path."""

    def __init__(self, robot: Robot) -> None:
        self.nq = robot.nq
        self.n_links = len(robot.link_names)
        self._robot = weakref.ref(robot)  # not a strong reference: the plan is the robot's weak-keyed value
        ints, floats = [], []
        for i in range(len(robot.joints)):
            ri, rf = _joint_row(robot, i)
            parent = robot.parent_indices[i]
            ri[I_PARENT], ri[I_CHILD], ri[I_OUT] = (parent if parent > 0 else -1), i + 1, i + 1
            ints.append(ri)
            floats.append(rf)
        self.steps_all = _pack(ints, floats)
        self._paths: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def target(self, link: str | None) -> tuple[np.ndarray, np.ndarray, int, bool]:
        """``(si, sf, n_slots, root_out)`` of the steps computing ``link`` (None: every link, the root's
        identity included; a link: its root path, slots ping-ponging 0/1)."""
        if link is None:
            return (*self.steps_all, self.n_links, True)
        return (*self.steps_to(self._robot().link_index(link)), 2, False)

    def steps_to(self, link_index: int) -> tuple[np.ndarray, np.ndarray]:
        """Steps from the root to ``link_index``, fixed joints folded, slots ping-ponging 0/1."""
        if link_index not in self._paths:
            robot = self._robot()
            ints, floats, pending = [], [], None  # pending: accumulated fixed origin (4×4)
            for j in robot.path_to(robot.link_names[link_index]):
                joint = robot.joints[j]
                if joint.type is JointType.FIXED:
                    pending = joint.T_parent_joint if pending is None else pending @ joint.T_parent_joint
                    continue
                origin = joint.T_parent_joint if pending is None else pending @ joint.T_parent_joint
                pending = None
                ri, rf = _joint_row(robot, j, origin)
                ints.append(ri.copy())
                floats.append(rf)
            if pending is not None or not ints:
                ri, rf = _fixed_row(np.eye(4) if pending is None else pending)
                ints.append(ri)
                floats.append(rf)
            for n, ri in enumerate(ints):
                ri[I_PARENT] = -1 if n == 0 else (n - 1) % 2
                ri[I_CHILD], ri[I_OUT] = n % 2, (0 if n == len(ints) - 1 else -1)
            self._paths[link_index] = _pack(ints, floats)
        return self._paths[link_index]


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


def _joint_row(robot: Robot, i: int, origin: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    joint, c = robot.joints[i], robot.coordinates[i]
    ri, rf = _fixed_row(joint.T_parent_joint if origin is None else origin)
    t = joint.type
    if t in (JointType.REVOLUTE, JointType.CONTINUOUS, JointType.PRISMATIC):
        prism = t is JointType.PRISMATIC
        if joint._aligned is not None:
            ri[I_MOTION] = PRISM_ALIGNED if prism else REV_ALIGNED
            ri[I_AXIS], rf[F_AXSIGN] = joint._aligned
        else:
            ri[I_MOTION] = PRISM_GENERAL if prism else REV_GENERAL
    else:
        ri[I_MOTION] = _MOTION[t]
    rf[F_AXIS:F_AXIS + 3] = joint._n
    ri[I_START] = c.start
    rf[F_MULT], rf[F_OFF] = c.multiplier, c.offset
    if t is JointType.PLANAR:
        e1, e2 = joint._basis
        rf[F_E1:F_E1 + 3], rf[F_E2:F_E2 + 3] = e1, e2
    return ri, rf


_PLANS: "weakref.WeakKeyDictionary[Robot, FKPlan]" = weakref.WeakKeyDictionary()


def plan_for(robot: Robot) -> FKPlan:
    """The robot's plan, built on first use and kept as long as the robot lives."""
    plan = _PLANS.get(robot)
    if plan is None:
        plan = _PLANS[robot] = FKPlan(robot)
    return plan
