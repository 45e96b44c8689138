// Numeric IK: Levenberg–Marquardt on the pose error within joint limits, every target of a batch and its
// seeds in native code (docs/conventions.md, "Inverse kinematics"; kinetree.ik._solve sets it up).
#pragma once
#include <cstdint>
#include <vector>

#include "plan.hpp"

namespace kt {

// The problem: what stays the same for every target of a Solver (built once, immutable).
struct IKProblem {
    Plan plan;                       // the link's chain (its Jacobian columns are the unknowns)
    std::vector<int64_t> qidx;       // (m,) the q coordinate of each column
    std::vector<int64_t> rot_axis;   // (m,) a floating joint's rotation: its axis k (3 columns from it), else −1
    std::vector<double> lo, hi;      // (nq,) the box (±inf: none)
    std::vector<int64_t> wrap;       // (nq,) 0: bounded, 1: wraps to (−π, π], 2: limits a turn or more apart
    double weights[6] = {1, 1, 1, 1, 1, 1};
    double tol_position = 1e-6, tol_rotation = 1e-6;
    int64_t max_iterations = 100, seeds = 1;
    // seeding
    std::vector<double> sample_lo, sample_hi;   // (nq,) the sampling ranges
    std::vector<uint8_t> narrow, moving;        // (nq,) drawn from the middle part first / drawn at all
    std::vector<int64_t> quaternions;           // starts of the moving floating joints' quaternions
};

// One call's arrays (checked against the problem by the bindings): the targets, the base configuration
// (seed 0 when `first`, and every coordinate the link does not depend on), the key of the seeds'
// streams, and the result columns.
struct IKBatch {
    const double* targets = nullptr;  // (B, 4, 4)
    int64_t B = 0;
    const double* base = nullptr;     // (base_rows, nq), base_rows 1 or B
    int64_t base_rows = 1;
    bool first = false;
    uint64_t key = 0;
    double* q = nullptr;              // (B, nq)
    uint8_t* converged = nullptr;     // (B,)
    double* position_error = nullptr; // (B,)
    double* rotation_error = nullptr; // (B,)
    int64_t* iterations = nullptr;    // (B,)
    int64_t* seed = nullptr;          // (B,)
};

// Targets b0 … b1 − 1 (each alone: its result depends on nothing else in the batch).
void ik_targets(const IKProblem& p, const IKBatch& batch, int64_t b0, int64_t b1);

// Targets of the chunks (IK_CHUNK each) claimed from `state` until none is left, the claimed chunks
// counted as done at the end (the shared state of kinetree.engine._threads); 0.
int64_t ik_claim(const IKProblem& p, const IKBatch& batch, int64_t* state);

// The index of the first of T (B, 4, 4) that is not finite or (rotation) not a rigid transform within
// tol (|RᵀR − I|, the last row (0 0 0 1), det R > 0); −1 when all are.
int64_t first_not_rigid(const double* T, int64_t B, double tol, bool rotation);

}  // namespace kt
