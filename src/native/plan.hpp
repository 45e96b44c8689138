// The FK plan as the native core holds it: the steps of kinetree.engine._plan (one record per step,
// T_root_child = T_root_parent · O · M(v)), copied once into a Plan object that the Python Engine owns.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "constants.hpp"

namespace kt {

// One plan record; the layout of kinetree.engine._plan.STEP (numpy, align=True), checked at construction.
struct Step {
    int64_t parent;      // slot of the parent pose; −1: the root (identity)
    int64_t child;       // slot this step's pose goes to (never the parent's)
    int64_t out_index;   // output position of the pose; −1: not an output
    int64_t motion;      // Motion
    int64_t axis_index;  // k of an axis along ±e_k (aligned motions)
    int64_t q_start;     // first coordinate the motion reads
    int64_t v_start;     // first Jacobian column the motion adds to (its leader's); −1: fixed
    int64_t perm;        // 1: the origin's rotation is a signed permutation
    int64_t src[3];      // … column j of the result is col_sign[j] × column src[j] of the parent
    double origin[12];   // the origin, 3×4 row-major
    double col_sign[3];
    double axis_sign;    // sign of an aligned axis
    double axis[3];      // the unit axis (a planar joint's normal)
    double multiplier;
    double offset;
    double e1[3];        // a planar joint's in-plane basis
    double e2[3];
};
static_assert(sizeof(Step) == 304, "Step must match kinetree.engine._plan.STEP");

inline int64_t motion_columns(int64_t motion) {
    return motion == FIXED ? 0 : motion == PLANAR ? 3 : motion == FLOATING ? 6 : 1;
}

inline int64_t motion_values(int64_t motion) {
    return motion == FIXED ? 0 : motion == PLANAR ? 3 : motion == FLOATING ? 7 : 1;
}

struct Plan {
    std::vector<Step> steps;
    int64_t n_slots = 0;   // poses kept at once
    int64_t root_pos = -1; // output position of the root's identity; −1: none
    int64_t n_out = 0;     // poses written per configuration
    int64_t nq = 0, nv = 0;
    bool chain = false;    // every step continues the previous one (a one-link plan): Jacobians need this
    std::vector<int64_t> columns;  // the Jacobian columns the steps touch, ascending (a link's path)
    std::vector<int64_t> column_of;  // (nv,) index into `columns`, or −1
    std::vector<char> keep;  // (n_steps,) 1: a later step other than the next one reads this step's pose

    Plan() = default;
    Plan(const Step* data, int64_t n_steps, int64_t n_slots_, int64_t root_pos_, int64_t n_out_, int64_t nq_,
         int64_t nv_)
        : steps(data, data + n_steps), n_slots(n_slots_), root_pos(root_pos_), n_out(n_out_), nq(nq_), nv(nv_) {
        if (n_slots < 1 || n_out < 0 || nq < 0 || nv < 0 || root_pos < -1 || root_pos >= n_out)
            throw std::invalid_argument("plan: sizes out of range");
        chain = true;
        column_of.assign(static_cast<size_t>(nv), -1);
        std::vector<char> used(static_cast<size_t>(nv), 0);
        for (size_t k = 0; k < steps.size(); ++k) {
            const Step& s = steps[k];
            // every index a kernel follows is checked here, once: the kernels trust the plan
            if (s.child < 0 || s.child >= n_slots || s.parent < -1 || s.parent >= n_slots || s.parent == s.child ||
                s.out_index < -1 || s.out_index >= n_out || s.motion < FIXED || s.motion > FLOATING ||
                ((s.motion == REV_ALIGNED || s.motion == PRISM_ALIGNED) && (s.axis_index < 0 || s.axis_index > 2)))
                throw std::invalid_argument("plan: step " + std::to_string(k) + " is out of range");
            if (s.perm)
                for (int j = 0; j < 3; ++j)
                    if (s.src[j] < 0 || s.src[j] > 2) throw std::invalid_argument("plan: permutation out of range");
            int64_t nvals = motion_values(s.motion), ncols = motion_columns(s.motion);
            if (nvals && (s.q_start < 0 || s.q_start + nvals > nq))
                throw std::invalid_argument("plan: step " + std::to_string(k) + " reads beyond q");
            if (ncols) {
                if (s.v_start < 0 || s.v_start + ncols > nv)
                    throw std::invalid_argument("plan: step " + std::to_string(k) + " writes beyond the Jacobian");
                for (int64_t c = 0; c < ncols; ++c) used[static_cast<size_t>(s.v_start + c)] = 1;
            }
            if (k > 0 && s.parent != steps[k - 1].child) chain = false;
            if (k == 0 && s.parent != -1) chain = false;
        }
        keep.assign(steps.size(), 0);
        for (size_t k = 0; k < steps.size(); ++k)
            for (size_t j = k + 1; j < steps.size(); ++j) {  // until a later step rewrites the slot
                if (j > k + 1 && steps[j].parent == steps[k].child) {
                    keep[k] = 1;
                    break;
                }
                if (steps[j].child == steps[k].child) break;
            }
        for (int64_t c = 0; c < nv; ++c)
            if (used[static_cast<size_t>(c)]) {
                column_of[static_cast<size_t>(c)] = static_cast<int64_t>(columns.size());
                columns.push_back(c);
            }
    }
};

}  // namespace kt
