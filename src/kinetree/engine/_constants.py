"""The named constants of the compiled core, one home for Python and the native code.

``src/native/constants.hpp`` holds the same values; the extension exports them and
:func:`kinetree.engine._native.native` refuses an extension whose values differ, so the two cannot drift.
numpy-free and import-free: every tier may import this module.
"""

from __future__ import annotations

import enum

__all__ = [
    "BIG_ANGLE",
    "FK_CHUNK",
    "IK_CHUNK",
    "JACOBIAN_CHUNK",
    "QUAT_MAX",
    "QUAT_MIN",
    "ErrorBit",
    "FrameCode",
    "Motion",
    "StateSlot",
]


class ErrorBit(enum.IntFlag):
    """What a kernel returns: bits OR-ed over the rows of a batch."""

    OK = 0
    #: a q value is nan or inf: the caller raises the reference's error
    NON_FINITE = 1
    #: a floating joint's |quaternion|² outside [QUAT_MIN, QUAT_MAX]: the reference takes the row
    EXTREME_QUATERNION = 2
    #: an array of another shape or layout than the plan's: nothing was read or written
    BAD_SHAPE = 4


class FrameCode(enum.IntEnum):
    """The native code of a :class:`kinetree.engine.JacobianFrame` (the same names, lower case there)."""

    WORLD = 0
    LOCAL_WORLD_ALIGNED = 1
    LOCAL = 2


class Motion(enum.IntEnum):
    """A plan step's motion: the joint's kind, split by whether its axis lies along ±x, ±y or ±z."""

    FIXED = 0
    REV_ALIGNED = 1
    REV_GENERAL = 2
    PRISM_ALIGNED = 3
    PRISM_GENERAL = 4
    PLANAR = 5
    FLOATING = 6


class StateSlot(enum.IntEnum):
    """The slots of a shared batch state (an int64 array of ``SIZE``), see :mod:`kinetree.engine._threads`."""

    NEXT = 0  # the next chunk to claim
    DONE = 1  # chunks done
    N_CHUNKS = 2  # chunks in the batch
    ERRORS = 3  # the OR of the chunks' error bits
    SIZE = 4


#: configurations per chunk of a batched FK call (the width of the native structure-of-arrays scratch)
FK_CHUNK = 64
#: configurations per chunk of a batched Jacobian call
JACOBIAN_CHUNK = 32
#: targets per claimed chunk of an IK call (their cost varies: small chunks balance the threads)
IK_CHUNK = 4
#: |angle| (rad) beyond which sin/cos come from libm instead of the kernels' polynomial
BIG_ANGLE = 1e5
#: a floating joint's |quaternion|² must lie in [QUAT_MIN, QUAT_MAX] for the native kernels
QUAT_MIN, QUAT_MAX = 1e-290, 1e290
