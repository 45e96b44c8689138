// The named constants shared by the native core and Python (kinetree.engine._constants mirrors them and
// a test checks that the two agree: the module exports every value below).
#pragma once
#include <cstdint>

namespace kt {

// What a kernel returns: bit flags, OR-ed over the rows of a batch.
enum Error : int64_t {
    OK = 0,
    NON_FINITE = 1,          // a q value is nan or inf: the caller raises the reference's error
    EXTREME_QUATERNION = 2,  // a floating joint's |quaternion|² outside [1e-290, 1e290]: the reference takes the row
    BAD_SHAPE = 4,           // an array of another shape or layout than the plan's: nothing was read or written
};

// The frame of a Jacobian's twists (kinetree.engine.JacobianFrame).
enum Frame : int64_t { WORLD = 0, LOCAL_WORLD_ALIGNED = 1, LOCAL = 2 };

// A step's motion (field `motion` of a plan record): the joint's kind, split by whether its axis is aligned.
enum Motion : int64_t {
    FIXED = 0, REV_ALIGNED = 1, REV_GENERAL = 2, PRISM_ALIGNED = 3, PRISM_GENERAL = 4, PLANAR = 5, FLOATING = 6
};

// The slots of a shared batch state (an int64 array of STATE_SIZE): the next chunk to claim, the chunks
// done, the number of chunks, the OR of the chunks' error bits.
enum StateSlot : int64_t { NEXT = 0, DONE = 1, N_CHUNKS = 2, ERRORS = 3, STATE_SIZE = 4 };

// Configurations per claimed chunk of a batched FK or Jacobian call (blocks of V = 4 lanes inside it),
// and targets per claimed chunk of an IK call (their cost varies: small chunks balance the threads).
constexpr int64_t FK_CHUNK = 64;
constexpr int64_t JACOBIAN_CHUNK = 32;
// An FK batch whose poses take at least this many bytes writes them around the caches (chunk.hpp).
constexpr double STREAM_BYTES = 8.0 * 1024 * 1024;
constexpr int64_t STREAM_MIN_POSES = 4;  // … and has at least this many poses a row
constexpr int64_t IK_CHUNK = 4;

// |angle| beyond which sin/cos come from libm instead of the polynomial (whose error is ≤ ~2e-16 below it).
constexpr double BIG_ANGLE = 1e5;
// A floating joint's |quaternion|² must lie in [QUAT_MIN, QUAT_MAX] (2 / |q|² keeps its range).
constexpr double QUAT_MIN = 1e-290;
constexpr double QUAT_MAX = 1e290;

}  // namespace kt
