"""The record of one plan step (:mod:`kinetree.engine._plan`), as the native core reads it (``kt::Step`` in
src/native/plan.hpp; the core checks its size at load)."""

from __future__ import annotations

import numpy as np

__all__ = ["STEP"]

#: one step of a plan
STEP = np.dtype([
    ("parent", np.int64),      # slot of the parent pose; −1: the root (identity)
    ("child", np.int64),       # slot this step's pose goes to
    ("out_index", np.int64),   # output position of the pose; −1: not an output
    ("motion", np.int64),      # a kinetree.engine._constants.Motion
    ("axis_index", np.int64),  # k of an axis along ±e_k (aligned motions)
    ("q_start", np.int64),     # first coordinate the motion reads
    ("v_start", np.int64),     # first Jacobian column the motion adds to (its leader's); −1: fixed
    ("perm", np.int64),        # 1: the origin's rotation is a signed permutation
    ("src", np.int64, (3,)),   # … column j of the result is col_sign[j] × column src[j] of the parent
    ("origin", np.float64, (12,)),  # the origin, 3×4 row-major
    ("col_sign", np.float64, (3,)),
    ("axis_sign", np.float64),      # sign of an aligned axis
    ("axis", np.float64, (3,)),     # the unit axis (a planar joint's normal)
    ("multiplier", np.float64),
    ("offset", np.float64),
    ("e1", np.float64, (3,)),       # a planar joint's in-plane basis
    ("e2", np.float64, (3,)),
], align=True)
