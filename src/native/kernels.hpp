// The batched and one-configuration entry points over run_rows (chunk.hpp): FK into (B, n_out, 4, 4), Jacobians
// into (B, 6, nv), chunks of a batch either as a range or claimed one at a time from a shared state by
// every thread that works on the batch (an atomic add; nobody spins, see kinetree.engine._threads).
#pragma once
#include <algorithm>
#include <cstdint>
#if defined(_MSC_VER)
#include <intrin.h>
#endif

#include "chunk.hpp"
#include "constants.hpp"
#include "plan.hpp"

namespace kt {

inline int64_t atomic_fetch_add(int64_t* p, int64_t v) {
#if defined(_MSC_VER)
    return _InterlockedExchangeAdd64(reinterpret_cast<volatile long long*>(p), v);
#else
    return __atomic_fetch_add(p, v, __ATOMIC_SEQ_CST);
#endif
}

inline int64_t atomic_fetch_or(int64_t* p, int64_t v) {
#if defined(_MSC_VER)
    return _InterlockedOr64(reinterpret_cast<volatile long long*>(p), v);
#else
    return __atomic_fetch_or(p, v, __ATOMIC_SEQ_CST);
#endif
}

inline int64_t atomic_load(int64_t* p) { return atomic_fetch_add(p, 0); }

// The arguments of a batched call, checked by the bindings against the plan before any is read.
struct Batch {
    const double* q = nullptr;  // (B, nq)
    int64_t B = 0;
    double* out = nullptr;      // FK: (B, n_out, 4, 4); Jacobian: (B, 6, nv)
    int64_t frame = WORLD;      // Jacobian only
    const double* points = nullptr;
    int64_t point_rows = 0;
    int64_t* errors = nullptr;  // Jacobian only: (B,) each row's error bits
};

int64_t fk_chunks(const Plan& p, const Batch& b, int64_t c0, int64_t c1);
int64_t jacobian_chunks(const Plan& p, const Batch& b, int64_t c0, int64_t c1);

// Chunks claimed from `state` until none is left; each one's error bits OR-ed into state[ERRORS] before
// it counts as done.
template <class Run>
int64_t claim_chunks(int64_t* state, Run run) {
    const int64_t n_chunks = state[N_CHUNKS];
    for (;;) {
        const int64_t c = atomic_fetch_add(state + NEXT, 1);
        if (c >= n_chunks) return 0;
        const int64_t err = run(c, c + 1);
        if (err) atomic_fetch_or(state + ERRORS, err);
        atomic_fetch_add(state + DONE, 1);
    }
}

// One configuration `q (nq,)` (contiguous) into out (n_out, 4, 4); `scratch`: scratch_size(p, false) doubles.
int64_t fk_row(const Plan& p, const double* q, double* out, double* scratch);

// The Jacobian of one configuration: the link pose into pose1 (12: rotation row-major, translation), J
// (6, n_columns) of the path's columns (Plan::columns) into jac1; `scratch`: scratch_size(p, true) doubles.
// Four configurations q (V, nq) at once, lane l row l: the link's poses into pose, its Jacobians (path
// columns, 6 × n_columns) into jac, each lane's error bits into lane_err; the OR of them.
int64_t jacobian_lanes(const Plan& p, const double* q, int64_t frame, Pose* pose, vd* jac, int64_t* lane_err,
                       double* scratch);

int64_t jacobian_row(const Plan& p, const double* q, int64_t frame, const double* point, double* pose1, double* jac1,
                     double* scratch);

}  // namespace kt
