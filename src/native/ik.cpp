#include "ik.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "chunk.hpp"
#include "ik_target.hpp"
#include "kernels.hpp"

namespace kt {

namespace {

using namespace ik_detail;

// Four lanes, each working through targets and their seeds on its own: every round evaluates the four
// configurations the lanes need (a seed to start, or a step to try) in one block of the Jacobian kernel,
// then runs each lane's Levenberg–Marquardt logic, its linear algebra across the lanes. A lane computes
// exactly the operations one target alone would (the same IEEE operations in the same order), so a result
// depends neither on the lane nor on the other targets.
enum Phase : int { IDLE, START, TRIAL, STEP };

struct Outcome {
    bool converged;
    double cost, position_error, rotation_error;
    int64_t iterations;
};

struct Lane {
    Phase phase = IDLE;
    int64_t b = -1, s = 0, total = 0;  // target, seed, iterations of its seeds so far
    double best = 0.0;                 // the least cost of its seeds so far
    // the seed's state
    double F = 0.0, F_ref = 0.0, lam = -1.0, nu = 2.0, pe = 0.0, re = 0.0, pred = 0.0;
    int64_t it = 0, it_ref = 0;
};

// n lanes of doubles, 64-byte aligned (a std::vector of vector types may not keep their alignment).
struct VBuf {
    std::vector<double> raw;
    vd* v = nullptr;
    size_t n = 0;
    void resize(size_t n_) {
        n = n_;
        raw.assign(n * V + 8, 0.0);
        v = reinterpret_cast<vd*>((reinterpret_cast<uintptr_t>(raw.data()) + 63) & ~static_cast<uintptr_t>(63));
    }
    vd* data() { return v; }
    size_t size() const { return n; }
    vd& operator[](size_t i) { return v[i]; }
    const vd& operator[](size_t i) const { return v[i]; }
};

struct LaneWork {
    const IKProblem& p;
    const IKBatch& batch;
    const int64_t nq, m;
    const bool rotation;
    Lane lane[V];
    std::vector<double> q, qn, qe;  // (V, nq): each lane's configuration, its trial step, what is evaluated
    std::vector<double> dql;        // (m): one lane's step
    std::vector<double> scratch;
    VBuf J, curJ, A, L, g, dq, rhs, inv, first;  // lanes of: (6, m) twice, (m, m) twice, (m) × 5
    std::vector<uint8_t> held;                        // (V, m)
    VBuf hbuf;
    vu* hmask = nullptr;                              // (m): the held coordinates' lanes, all ones
    vd cure[6];
    Pose pose;
    int64_t err[V];

    LaneWork(const IKProblem& p_, const IKBatch& b_)
        : p(p_), batch(b_), nq(p_.plan.nq), m(static_cast<int64_t>(p_.qidx.size())),
          rotation(p_.weights[3] > 0.0 || p_.weights[4] > 0.0 || p_.weights[5] > 0.0) {
        const size_t n = static_cast<size_t>(V * nq), mm = static_cast<size_t>(m);
        q.resize(n), qn.resize(n), qe.resize(n), dql.resize(mm), held.resize(V * mm);
        scratch.resize(scratch_size(p.plan, true));
        J.resize(6 * mm), curJ.resize(6 * mm), A.resize(mm * mm), L.resize(mm * mm);
        g.resize(mm), dq.resize(mm), rhs.resize(mm), inv.resize(mm), first.resize(mm);
        hmask = reinterpret_cast<vu*>(hbuf.resize(mm), hbuf.data());
    }
    double* ql(int l) { return q.data() + l * nq; }
    double* qnl(int l) { return qn.data() + l * nq; }
};

// Lane l's error (e (6): position, then rotation vector) and weighted cost ½ Σ w e² at the evaluated pose;
// −1 for a configuration the kernels cannot take.
KT_VINLINE double lane_cost(const LaneWork& w, int l, const double* tgt, double e[6]) {
    if (w.err[l]) return -1.0;
    double P[12];
    for (int k = 0; k < 9; ++k) P[k] = w.pose.r[k][l];
    for (int k = 0; k < 3; ++k) P[9 + k] = w.pose.t[k][l];
    for (int r = 0; r < 3; ++r) e[r] = tgt[4 * r + 3] - P[9 + r];
    log3(tgt, P, e + 3);
    double F = 0.0;
    for (int r = 0; r < 6; ++r) F += 0.5 * w.p.weights[r] * e[r] * e[r];
    return F;
}

// The evaluated Jacobian and error of lane l become its current ones.
KT_VINLINE void take(LaneWork& w, int l, const double e[6]) {
    for (size_t k = 0; k < w.J.size(); ++k) w.curJ[k][l] = w.J[k][l];
    for (int r = 0; r < 6; ++r) w.cure[r][l] = e[r];
}

const double* target_of(const LaneWork& w, int l) { return w.batch.targets + w.lane[l].b * 16; }

// Lane l takes its next target from `next` (−1: none left), seed 0.
template <class Next>
KT_VINLINE void next_target(LaneWork& w, int l, Next& next) {
    Lane& ln = w.lane[l];
    ln.b = next();
    if (ln.b < 0) {
        ln.phase = IDLE;
        return;
    }
    ln.s = 0, ln.total = 0, ln.best = std::numeric_limits<double>::infinity();
    draw(w.p, w.batch, ln.b, 0, w.ql(l));
    ln.phase = START;
}

// Lane l's seed ended with o: the target's result kept if it is the best so far; then its next seed, or
// (converged, or the last seed) the next target.
template <class Next>
KT_VINLINE void finish_seed(LaneWork& w, int l, const Outcome& o, Next& next) {
    Lane& ln = w.lane[l];
    const IKBatch& bt = w.batch;
    ln.total += o.iterations;
    if (o.converged || (o.cost >= 0.0 && o.cost < ln.best) || ln.s == 0) {
        ln.best = o.cost >= 0.0 ? o.cost : std::numeric_limits<double>::infinity();
        std::copy(w.ql(l), w.ql(l) + w.nq, bt.q + ln.b * w.nq);
        bt.converged[ln.b] = o.converged ? 1 : 0;
        bt.position_error[ln.b] = o.position_error;
        bt.rotation_error[ln.b] = o.rotation_error;
        bt.seed[ln.b] = ln.s;
    }
    if (o.converged || ln.s + 1 >= w.p.seeds) {
        bt.iterations[ln.b] = ln.total;
        next_target(w, l, next);
        return;
    }
    ln.s += 1;
    draw(w.p, bt, ln.b, ln.s, w.ql(l));
    ln.phase = START;
}

// The top of an iteration for lane l (its current error in cure): converged, out of iterations, stalled
// (the seed ends), or on to a step.
template <class Next>
KT_VINLINE void check(LaneWork& w, int l, Next& next) {
    Lane& ln = w.lane[l];
    double e[6];
    for (int r = 0; r < 6; ++r) e[r] = w.cure[r][l];
    ln.pe = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    ln.re = std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]);
    if (ln.pe <= w.p.tol_position && (ln.re <= w.p.tol_rotation || !w.rotation))
        return finish_seed(w, l, {true, ln.F, ln.pe, ln.re, ln.it}, next);
    if (ln.it >= w.p.max_iterations || ln.lam > 1e16) return finish_seed(w, l, {false, ln.F, ln.pe, ln.re, ln.it}, next);
    if (ln.it - ln.it_ref >= STALL_ITERATIONS) {
        if (ln.F > (1.0 - STALL) * ln.F_ref) return finish_seed(w, l, {false, ln.F, ln.pe, ln.re, ln.it}, next);
        ln.F_ref = ln.F, ln.it_ref = ln.it;
    }
    ln.it += 1;
    ln.phase = STEP;
}

// dq = L⁻¹ rhs for every lane (L symmetric positive definite, overwritten by its factor); fail[l] set
// where lane l's is not.
KT_VINLINE void cholesky_lanes(LaneWork& w, bool fail[V]) {
    const int64_t m = w.m;
    vd* L = w.L.data();
    vd* x = w.dq.data();
    for (int64_t j = 0; j < m; ++j) {
        vd s = L[j * m + j];
        for (int64_t k = 0; k < j; ++k) s -= L[j * m + k] * L[j * m + k];
        vd d;
        for (int l = 0; l < V; ++l) {
            if (!(s[l] > 0.0)) fail[l] = true;
            d[l] = std::sqrt(s[l]);
        }
        L[j * m + j] = d;
        w.inv[j] = splat(1.0) / d;
        for (int64_t i = j + 1; i < m; ++i) {
            vd t = L[i * m + j];
            for (int64_t k = 0; k < j; ++k) t -= L[i * m + k] * L[j * m + k];
            L[i * m + j] = t * w.inv[j];
        }
    }
    for (int64_t i = 0; i < m; ++i) {
        vd s = w.rhs[i];
        for (int64_t k = 0; k < i; ++k) s -= L[i * m + k] * x[k];
        x[i] = s * w.inv[i];
    }
    for (int64_t i = m - 1; i >= 0; --i) {
        vd s = x[i];
        for (int64_t k = i + 1; k < m; ++k) s -= L[k * m + i] * x[k];
        x[i] = s * w.inv[i];
    }
}

// (JᵀWJ + λ I) with the held coordinates' rows and columns replaced by the identity's, and Jᵀ W e
// zeroed there, into L and rhs.
KT_VINLINE void damped_system(LaneWork& w) {
    const int64_t m = w.m;
    vd lam;
    bool any_held = false;
    for (int l = 0; l < V; ++l) lam[l] = w.lane[l].lam;
    for (int64_t a = 0; a < m; ++a) {
        vu h;
        for (int l = 0; l < V; ++l) {
            h[l] = w.held[l * m + a] ? ~uint64_t(0) : 0;
            any_held |= w.held[l * m + a] != 0;
        }
        w.hmask[a] = h;
    }
    if (!any_held) {  // (the same values: nothing masked)
        for (int64_t k = 0; k < m * m; ++k) w.L[k] = w.A[k];
        for (int64_t a = 0; a < m; ++a) w.rhs[a] = w.g[a], w.L[a * m + a] += lam;
        return;
    }
    for (int64_t a = 0; a < m; ++a) {
        const vu ha = w.hmask[a];
        const vd add = as_double((as_bits(splat(1.0)) & ha) | (as_bits(lam) & ~ha));
        w.rhs[a] = as_double(as_bits(w.g[a]) & ~ha);
        for (int64_t b = 0; b < m; ++b) w.L[a * m + b] = as_double(as_bits(w.A[a * m + b]) & ~(ha | w.hmask[b]));
        w.L[a * m + a] += add;
    }
}

// Holds lane l's coordinates at a bound its step pushes out; whether it held any.
KT_VINLINE bool hold(LaneWork& w, int l) {
    const IKProblem& p = w.p;
    const double* ql = w.ql(l);
    bool more = false;
    for (int64_t a = 0; a < w.m; ++a) {
        const int64_t j = p.qidx[a];
        uint8_t& h = w.held[l * w.m + a];
        const double d = w.dq[a][l];
        if (p.rot_axis[a] < 0 && !h && p.wrap[j] == 0 && ((d > 0.0 && ql[j] >= p.hi[j]) || (d < 0.0 && ql[j] <= p.lo[j]))) {
            h = 1;
            more = true;
        }
    }
    return more;
}

// One Levenberg–Marquardt step for every lane in STEP: the damped system across the lanes, then each
// lane's bounds, predicted decrease and trial configuration (phase TRIAL), or the end of its seed.
template <class Next>
KT_VINLINE void steps(LaneWork& w, Next& next) {
    const IKProblem& p = w.p;
    const int64_t m = w.m;
    const double* wt = p.weights;
    for (int64_t a = 0; a < m; ++a) {  // A = Jᵀ W J, g = Jᵀ W e over the path's columns
        vd s = splat(0.0);
        for (int r = 0; r < 6; ++r) s += w.curJ[r * m + a] * splat(wt[r]) * w.cure[r];
        w.g[a] = s;
        for (int64_t b = 0; b <= a; ++b) {
            vd t = splat(0.0);
            for (int r = 0; r < 6; ++r) t += w.curJ[r * m + a] * splat(wt[r]) * w.curJ[r * m + b];
            w.A[a * m + b] = t;
            w.A[b * m + a] = t;
        }
    }
    bool active[V], fail[V], more[V];
    bool any_more = false;
    for (int l = 0; l < V; ++l) {
        active[l] = w.lane[l].phase == STEP, fail[l] = false, more[l] = false;
        if (!active[l]) continue;
        Lane& ln = w.lane[l];
        double dmax = 0.0;
        for (int64_t a = 0; a < m; ++a) dmax = std::max(dmax, w.A[a * m + a][l]);
        if (ln.lam < 0.0) ln.lam = dmax > 0.0 ? LAMBDA0 * dmax : LAMBDA0;
        std::fill(w.held.begin() + l * m, w.held.begin() + (l + 1) * m, 0);
    }
    damped_system(w);  // solve; hold coordinates at a bound the step pushes out; again
    cholesky_lanes(w, fail);
    for (int l = 0; l < V; ++l)
        if (active[l] && !fail[l]) any_more |= (more[l] = hold(w, l));
    if (any_more) {
        for (int64_t a = 0; a < m; ++a) w.first[a] = w.dq[a];
        bool fail2[V] = {false, false, false, false};
        damped_system(w);
        cholesky_lanes(w, fail2);
        for (int l = 0; l < V; ++l) {
            if (!more[l]) {  // its first solve stands
                for (int64_t a = 0; a < m; ++a) w.dq[a][l] = w.first[a][l];
                continue;
            }
            fail[l] = fail2[l];
            if (!fail[l]) hold(w, l);
        }
    }
    for (int l = 0; l < V; ++l) {
        if (!active[l]) continue;
        Lane& ln = w.lane[l];
        if (fail[l]) {
            finish_seed(w, l, {false, ln.F, ln.pe, ln.re, ln.it}, next);
            continue;
        }
        const double* ql = w.ql(l);
        const uint8_t* held = w.held.data() + l * m;
        double* dqp = w.dql.data();
        for (int64_t a = 0; a < m; ++a) dqp[a] = w.dq[a][l];
        double alpha = 1.0;  // scaled back so that every bounded coordinate stays inside
        for (int64_t a = 0; a < m; ++a) {
            const int64_t j = p.qidx[a];
            if (p.rot_axis[a] < 0 && !held[a] && p.wrap[j] == 0) {
                if (dqp[a] > 0.0 && ql[j] + dqp[a] > p.hi[j]) alpha = std::min(alpha, (p.hi[j] - ql[j]) / dqp[a]);
                else if (dqp[a] < 0.0 && ql[j] + dqp[a] < p.lo[j]) alpha = std::min(alpha, (p.lo[j] - ql[j]) / dqp[a]);
            } else if (held[a]) {
                dqp[a] = 0.0;
            }
        }
        alpha = std::max(alpha, 0.0);
        double pred = 0.0;  // the model's decrease g·δ − ½ δᵀAδ
        for (int64_t a = 0; a < m; ++a) {
            double s = 0.0;
            for (int64_t b = 0; b < m; ++b) s += w.A[a * m + b][l] * dqp[b];
            pred += alpha * w.g[a][l] * dqp[a] - 0.5 * alpha * alpha * dqp[a] * s;
        }
        ln.pred = pred;
        step(p, ql, w.qnl(l), dqp, alpha);
        ln.phase = TRIAL;
    }
}

// Every target `next` gives (its index, −1 when none is left), on four lanes.
template <class Next>
KT_VINLINE void run_lanes(const IKProblem& p, const IKBatch& batch, Next& next) {
    LaneWork w(p, batch);
    for (int l = 0; l < V; ++l) next_target(w, l, next);
    for (;;) {
        int src = -1;  // a lane whose configuration idle lanes evaluate too (their results unused)
        for (int l = 0; l < V && src < 0; ++l)
            if (w.lane[l].phase != IDLE) src = l;
        if (src < 0) return;
        for (int l = 0; l < V; ++l) {
            const Lane& ln = w.lane[l];
            const int k = ln.phase == IDLE ? src : l;
            const double* from = w.lane[k].phase == TRIAL ? w.qnl(k) : w.ql(k);
            std::copy(from, from + w.nq, w.qe.data() + l * w.nq);
        }
        jacobian_lanes(p.plan, w.qe.data(), LOCAL_WORLD_ALIGNED, &w.pose, w.J.data(), w.err, w.scratch.data());
        for (int l = 0; l < V; ++l) {
            Lane& ln = w.lane[l];
            if (ln.phase == IDLE) continue;
            double e[6];
            const double Fe = lane_cost(w, l, target_of(w, l), e);
            if (ln.phase == START) {
                if (Fe < 0.0) {
                    const double inf = std::numeric_limits<double>::infinity();
                    finish_seed(w, l, {false, -1.0, inf, inf, 0}, next);
                    continue;
                }
                take(w, l, e);
                ln.F = Fe, ln.F_ref = Fe, ln.lam = -1.0, ln.nu = 2.0, ln.it = 0, ln.it_ref = 0;
            } else {  // TRIAL
                const double rho = (Fe >= 0.0 && ln.pred > 0.0) ? (ln.F - Fe) / ln.pred : -1.0;
                if (rho > 0.0) {
                    std::copy(w.qnl(l), w.qnl(l) + w.nq, w.ql(l));
                    take(w, l, e);
                    ln.F = Fe;
                    const double t = 2.0 * rho - 1.0;
                    ln.lam *= std::max(LAMBDA_DOWN, 1.0 - t * t * t);
                    ln.nu = 2.0;
                } else {
                    ln.lam *= ln.nu;
                    ln.nu *= 2.0;
                }
            }
            check(w, l, next);
        }
        bool any_step = false;
        for (int l = 0; l < V; ++l) any_step |= w.lane[l].phase == STEP;
        if (any_step) steps(w, next);
    }
}

KT_CLONES void targets_range(const IKProblem& p, const IKBatch& batch, int64_t b0, int64_t b1) {
    int64_t b = std::max<int64_t>(b0, 0);
    const int64_t end = std::min(b1, batch.B);
    auto next = [&]() -> int64_t { return b < end ? b++ : -1; };
    run_lanes(p, batch, next);
}

KT_CLONES int64_t targets_claimed(const IKProblem& p, const IKBatch& batch, int64_t* state) {
    const int64_t n_chunks = std::min(state[N_CHUNKS], (batch.B + IK_CHUNK - 1) / IK_CHUNK);
    int64_t claimed = 0, b = 0, end = 0;
    auto next = [&]() -> int64_t {
        while (b >= end) {
            const int64_t c = atomic_fetch_add(state + NEXT, 1);
            if (c >= n_chunks) return -1;
            claimed += 1;
            b = c * IK_CHUNK, end = std::min((c + 1) * IK_CHUNK, batch.B);
        }
        return b++;
    };
    run_lanes(p, batch, next);
    atomic_fetch_add(state + DONE, claimed);  // (every target of the claimed chunks is done)
    return 0;
}

}  // namespace

void ik_targets(const IKProblem& p, const IKBatch& batch, int64_t b0, int64_t b1) { targets_range(p, batch, b0, b1); }

int64_t ik_claim(const IKProblem& p, const IKBatch& batch, int64_t* state) { return targets_claimed(p, batch, state); }

int64_t first_not_rigid(const double* T, int64_t B, double tol, bool rotation) {
    for (int64_t b = 0; b < B; ++b) {
        const double* A = T + b * 16;
        for (int k = 0; k < 16; ++k)
            if (!std::isfinite(A[k])) return b;
        if (!rotation) continue;
        if (std::fabs(A[12]) > tol || std::fabs(A[13]) > tol || std::fabs(A[14]) > tol || std::fabs(A[15] - 1.0) > tol)
            return b;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                const double s = A[i] * A[j] + A[4 + i] * A[4 + j] + A[8 + i] * A[8 + j];
                if (std::fabs(s - (i == j ? 1.0 : 0.0)) > tol) return b;
            }
        const double det = A[0] * (A[5] * A[10] - A[6] * A[9]) - A[1] * (A[4] * A[10] - A[6] * A[8]) +
                           A[2] * (A[4] * A[9] - A[5] * A[8]);
        if (det <= 0.0) return b;
    }
    return -1;
}

}  // namespace kt
