#include "ik.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "chunk.hpp"
#include "kernels.hpp"

namespace kt {

namespace {

constexpr double PI = 3.14159265358979323846;
constexpr double TWO_PI = 2.0 * PI;
// λ: LAMBDA0 × the largest diagonal entry of JᵀWJ at the start; × at least LAMBDA_DOWN after a good step
constexpr double LAMBDA0 = 1e-1, LAMBDA_DOWN = 1.0 / 3.0;
// a seed is given up when its cost fell by less than STALL (relative) over STALL_ITERATIONS iterations
constexpr double STALL = 1e-2;
constexpr int64_t STALL_ITERATIONS = 10;
// seeds 0, 2, 4, … draw a joint whose limits are less than a turn apart from the middle NARROW_WIDTH of
// its range (a start near a limit is often trapped there), the others from all of it
constexpr double NARROW_WIDTH = 0.35;

// The rotation vector of M = A Pᵀ (A the target's rotation, 4×4 row-major; P a pose slot, 12 values).
void log3(const double* A, const double* P, double out[3]) {
    auto mm = [&](int r, int c) { return A[4 * r] * P[3 * c] + A[4 * r + 1] * P[3 * c + 1] + A[4 * r + 2] * P[3 * c + 2]; };
    const double m00 = mm(0, 0), m01 = mm(0, 1), m02 = mm(0, 2);
    const double m10 = mm(1, 0), m11 = mm(1, 1), m12 = mm(1, 2);
    const double m20 = mm(2, 0), m21 = mm(2, 1), m22 = mm(2, 2);
    const double vx = m21 - m12, vy = m02 - m20, vz = m10 - m01;  // 2 sin θ · axis
    const double s = 0.5 * std::sqrt(vx * vx + vy * vy + vz * vz);
    const double c = 0.5 * (m00 + m11 + m22 - 1.0);
    const double theta = std::atan2(s, c);
    if (theta < 1e-6) {
        const double f = 0.5 * (1.0 + theta * theta / 6.0);
        out[0] = f * vx, out[1] = f * vy, out[2] = f * vz;
        return;
    }
    if (theta < PI - 1e-6) {
        const double f = theta / (2.0 * std::sin(theta));
        out[0] = f * vx, out[1] = f * vy, out[2] = f * vz;
        return;
    }
    const double d = 1.0 - c;  // near π: the axis from the symmetric part, its largest column
    double a0, a1, a2;
    if (m00 >= m11 && m00 >= m22) {
        a0 = (m00 - c) / d, a1 = 0.5 * (m10 + m01) / d, a2 = 0.5 * (m20 + m02) / d;
    } else if (m11 >= m22) {
        a0 = 0.5 * (m01 + m10) / d, a1 = (m11 - c) / d, a2 = 0.5 * (m21 + m12) / d;
    } else {
        a0 = 0.5 * (m02 + m20) / d, a1 = 0.5 * (m12 + m21) / d, a2 = (m22 - c) / d;
    }
    const double n = std::sqrt(a0 * a0 + a1 * a1 + a2 * a2);
    a0 /= n, a1 /= n, a2 /= n;
    if (a0 * vx + a1 * vy + a2 * vz < 0.0) a0 = -a0, a1 = -a1, a2 = -a2;
    out[0] = theta * a0, out[1] = theta * a1, out[2] = theta * a2;
}

// One evaluation: the pose and the local_world_aligned Jacobian (path columns) in `ev`, the
// error in e; the weighted cost ½ Σ w e², or −1 for a configuration the kernels cannot take.
struct Eval {
    std::vector<double> scratch;
    double e[6];
    double pose[12];
    std::vector<double> J;  // (6, m)
};

double evaluate(const IKProblem& p, const double* q, const double* tgt, Eval& ev) {
    if (jacobian_row(p.plan, q, LOCAL_WORLD_ALIGNED, nullptr, ev.pose, ev.J.data(), ev.scratch.data())) return -1.0;
    const double* P = ev.pose;
    for (int r = 0; r < 3; ++r) ev.e[r] = tgt[4 * r + 3] - P[9 + r];
    log3(tgt, P, ev.e + 3);
    double F = 0.0;
    for (int r = 0; r < 6; ++r) F += 0.5 * p.weights[r] * ev.e[r] * ev.e[r];
    return F;
}

// x = A⁻¹ b for a symmetric positive definite A (m, m), overwritten by its factor.
bool cholesky_solve(double* A, const double* b, double* x, int64_t m) {
    for (int64_t j = 0; j < m; ++j) {
        double s = A[j * m + j];
        for (int64_t k = 0; k < j; ++k) s -= A[j * m + k] * A[j * m + k];
        if (!(s > 0.0)) return false;
        const double d = std::sqrt(s);
        A[j * m + j] = d;
        for (int64_t i = j + 1; i < m; ++i) {
            double t = A[i * m + j];
            for (int64_t k = 0; k < j; ++k) t -= A[i * m + k] * A[j * m + k];
            A[i * m + j] = t / d;
        }
    }
    for (int64_t i = 0; i < m; ++i) {
        double s = b[i];
        for (int64_t k = 0; k < i; ++k) s -= A[i * m + k] * x[k];
        x[i] = s / A[i * m + i];
    }
    for (int64_t i = m - 1; i >= 0; --i) {
        double s = x[i];
        for (int64_t k = i + 1; k < m; ++k) s -= A[k * m + i] * x[k];
        x[i] = s / A[i * m + i];
    }
    return true;
}

// qn = q moved by alpha · dq (floating rotations as quaternion turns, angles wrapped as `wrap` says).
void step(const IKProblem& p, const double* q, double* qn, const double* dq, double alpha) {
    const int64_t nq = p.plan.nq, m = static_cast<int64_t>(p.qidx.size());
    std::copy(q, q + nq, qn);
    int64_t i = 0;
    while (i < m) {
        const int64_t j = p.qidx[i];
        if (p.rot_axis[i] < 0) {
            double x = q[j] + alpha * dq[i];
            if (p.wrap[j] == 1) {  // continuous: into (−π, π]
                x -= TWO_PI * std::floor((x + PI) / TWO_PI);
                if (x == -PI) x = PI;
            } else if (p.wrap[j] == 2) {  // limits a turn or more apart: the same angle, a turn back inside
                if (x > p.hi[j]) x -= TWO_PI * std::ceil((x - p.hi[j]) / TWO_PI);
                else if (x < p.lo[j]) x += TWO_PI * std::ceil((p.lo[j] - x) / TWO_PI);
            }
            qn[j] = std::min(std::max(x, p.lo[j]), p.hi[j]);  // (inside already: rounding only)
            i += 1;
            continue;
        }
        const double wx = 0.5 * alpha * dq[i], wy = 0.5 * alpha * dq[i + 1], wz = 0.5 * alpha * dq[i + 2];
        const double th = std::sqrt(wx * wx + wy * wy + wz * wz);  // quat ⊗ exp(ω/2)
        const double sc = th < 1e-8 ? 1.0 - th * th / 6.0 : std::sin(th) / th;
        const double ex = sc * wx, ey = sc * wy, ez = sc * wz, ew = std::cos(th);
        const double x = q[j], y = q[j + 1], z = q[j + 2], s = q[j + 3];
        const double nx = s * ex + x * ew + y * ez - z * ey;
        const double ny = s * ey - x * ez + y * ew + z * ex;
        const double nz = s * ez + x * ey - y * ex + z * ew;
        const double nw = s * ew - x * ex - y * ey - z * ez;
        const double n = std::sqrt(nx * nx + ny * ny + nz * nz + nw * nw);
        qn[j] = nx / n, qn[j + 1] = ny / n, qn[j + 2] = nz / n, qn[j + 3] = nw / n;
        i += 3;
    }
}

struct Work {
    Eval a, b;
    std::vector<double> A, L, g, dq, rhs, qn;
    std::vector<uint8_t> held;
    explicit Work(const IKProblem& p) {
        const size_t m = p.qidx.size(), nq = static_cast<size_t>(p.plan.nq);
        for (Eval* ev : {&a, &b}) {
            ev->scratch.resize(scratch_size(p.plan, true));
            ev->J.resize(6 * p.plan.columns.size());
        }
        A.resize(m * m), L.resize(m * m), g.resize(m), dq.resize(m), rhs.resize(m), qn.resize(nq), held.resize(m);
    }
};

struct Outcome {
    bool converged;
    double cost, position_error, rotation_error;
    int64_t iterations;
};

// Levenberg–Marquardt from q (updated in place).
Outcome lm(const IKProblem& p, double* q, const double* tgt, Work& wk) {
    const int64_t nq = p.plan.nq, m = static_cast<int64_t>(p.qidx.size());
    const double* w = p.weights;
    const bool rotation = w[3] > 0.0 || w[4] > 0.0 || w[5] > 0.0;
    Eval* cur = &wk.a;
    Eval* nxt = &wk.b;
    double F = evaluate(p, q, tgt, *cur);
    const double inf = std::numeric_limits<double>::infinity();
    if (F < 0.0) return {false, -1.0, inf, inf, 0};
    double lam = -1.0, nu = 2.0;
    int64_t it = 0, it_ref = 0;
    double F_ref = F;  // stalled: less than STALL relative decrease over STALL_ITERATIONS iterations
    double* A = wk.A.data();
    double* L = wk.L.data();
    double* g = wk.g.data();
    double* dq = wk.dq.data();
    double* rhs = wk.rhs.data();
    uint8_t* held = wk.held.data();
    for (;;) {
        const double* e = cur->e;
        const double pe = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        const double re = std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]);
        if (pe <= p.tol_position && (re <= p.tol_rotation || !rotation)) return {true, F, pe, re, it};
        if (it >= p.max_iterations || lam > 1e16) return {false, F, pe, re, it};
        if (it - it_ref >= STALL_ITERATIONS) {
            if (F > (1.0 - STALL) * F_ref) return {false, F, pe, re, it};
            F_ref = F, it_ref = it;
        }
        ++it;
        const double* J = cur->J.data();
        double dmax = 0.0;
        for (int64_t a = 0; a < m; ++a) {  // A = Jᵀ W J, g = Jᵀ W e over the path's columns
            double s = 0.0;
            for (int r = 0; r < 6; ++r) s += J[r * m + a] * w[r] * e[r];
            g[a] = s;
            for (int64_t b = 0; b <= a; ++b) {
                double t = 0.0;
                for (int r = 0; r < 6; ++r) t += J[r * m + a] * w[r] * J[r * m + b];
                A[a * m + b] = t;
                A[b * m + a] = t;
            }
            dmax = std::max(dmax, A[a * m + a]);
        }
        if (lam < 0.0) lam = dmax > 0.0 ? LAMBDA0 * dmax : LAMBDA0;
        std::fill(held, held + m, 0);
        for (int pass = 0; pass < 2; ++pass) {  // solve; hold coordinates at a bound the step pushes out; again
            for (int64_t a = 0; a < m; ++a) {
                rhs[a] = held[a] ? 0.0 : g[a];
                for (int64_t b = 0; b < m; ++b) L[a * m + b] = (held[a] || held[b]) ? 0.0 : A[a * m + b];
                L[a * m + a] += held[a] ? 1.0 : lam;
            }
            if (!cholesky_solve(L, rhs, dq, m)) return {false, F, pe, re, it};
            bool more = false;
            for (int64_t a = 0; a < m; ++a) {
                const int64_t j = p.qidx[a];
                if (p.rot_axis[a] < 0 && !held[a] && p.wrap[j] == 0 &&
                    ((dq[a] > 0.0 && q[j] >= p.hi[j]) || (dq[a] < 0.0 && q[j] <= p.lo[j]))) {
                    held[a] = 1;
                    more = true;
                }
            }
            if (!more) break;
        }
        double alpha = 1.0;  // scaled back so that every bounded coordinate stays inside
        for (int64_t a = 0; a < m; ++a) {
            const int64_t j = p.qidx[a];
            if (p.rot_axis[a] < 0 && !held[a] && p.wrap[j] == 0) {
                if (dq[a] > 0.0 && q[j] + dq[a] > p.hi[j]) alpha = std::min(alpha, (p.hi[j] - q[j]) / dq[a]);
                else if (dq[a] < 0.0 && q[j] + dq[a] < p.lo[j]) alpha = std::min(alpha, (p.lo[j] - q[j]) / dq[a]);
            } else if (held[a]) {
                dq[a] = 0.0;
            }
        }
        alpha = std::max(alpha, 0.0);
        double pred = 0.0;  // the model's decrease g·δ − ½ δᵀAδ
        for (int64_t a = 0; a < m; ++a) {
            double s = 0.0;
            for (int64_t b = 0; b < m; ++b) s += A[a * m + b] * dq[b];
            pred += alpha * g[a] * dq[a] - 0.5 * alpha * alpha * dq[a] * s;
        }
        double* qn = wk.qn.data();
        step(p, q, qn, dq, alpha);
        const double Fn = evaluate(p, qn, tgt, *nxt);
        const double rho = (Fn >= 0.0 && pred > 0.0) ? (F - Fn) / pred : -1.0;
        if (rho > 0.0) {
            std::copy(qn, qn + nq, q);
            std::swap(cur, nxt);
            F = Fn;
            const double t = 2.0 * rho - 1.0;
            lam *= std::max(LAMBDA_DOWN, 1.0 - t * t * t);
            nu = 2.0;
        } else {
            lam *= nu;
            nu *= 2.0;
        }
    }
}

// splitmix64's finaliser
inline uint64_t mix(uint64_t x) {
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
}

inline double uniform(uint64_t& state) {
    state += 0x9E3779B97F4A7C15ULL;
    return static_cast<double>(mix(state) >> 11) * (1.0 / 9007199254740992.0);
}

// Seed s of target b into q: the base for s = 0 when `first`; else uniform within the sampling ranges from
// a stream keyed by the target's own bits, the seed index and the key (the same seeds in any batch).
void draw(const IKProblem& p, const IKBatch& batch, int64_t b, int64_t s, double* q) {
    const int64_t nq = p.plan.nq;
    const double* row = batch.base + (batch.base_rows > 1 ? b * nq : 0);
    std::copy(row, row + nq, q);
    if (s == 0 && batch.first) return;
    uint64_t h = batch.key;
    const double* t = batch.targets + b * 16;
    for (int k = 0; k < 16; ++k) {
        uint64_t bits;
        std::memcpy(&bits, t + k, sizeof bits);
        h = mix(h ^ bits);
    }
    uint64_t state = mix(h ^ static_cast<uint64_t>(s + 1));
    const double width = s % 2 == 0 ? NARROW_WIDTH : 1.0;  // every other seed near the middle
    for (int64_t j = 0; j < nq; ++j) {
        if (!p.moving[j]) continue;
        double u = uniform(state);
        if (p.narrow[j]) u = 0.5 + (u - 0.5) * width;
        q[j] = p.sample_lo[j] * (1.0 - u) + p.sample_hi[j] * u;
    }
    for (int64_t j : p.quaternions) {  // Shoemake's uniform quaternion
        const double u1 = uniform(state), u2 = uniform(state), u3 = uniform(state);
        const double a = std::sqrt(1.0 - u1), c = std::sqrt(u1);
        q[j] = a * std::sin(TWO_PI * u2), q[j + 1] = a * std::cos(TWO_PI * u2);
        q[j + 2] = c * std::sin(TWO_PI * u3), q[j + 3] = c * std::cos(TWO_PI * u3);
    }
}

}  // namespace

void ik_targets(const IKProblem& p, const IKBatch& batch, int64_t b0, int64_t b1) {
    Work wk(p);
    const int64_t nq = p.plan.nq;
    std::vector<double> q(static_cast<size_t>(nq));
    for (int64_t b = std::max<int64_t>(b0, 0); b < std::min(b1, batch.B); ++b) {
        const double* tgt = batch.targets + b * 16;
        double best = std::numeric_limits<double>::infinity();
        int64_t total = 0;
        for (int64_t s = 0; s < p.seeds; ++s) {
            draw(p, batch, b, s, q.data());
            const Outcome o = lm(p, q.data(), tgt, wk);
            total += o.iterations;
            if (o.converged || (o.cost >= 0.0 && o.cost < best) || s == 0) {
                best = o.cost >= 0.0 ? o.cost : std::numeric_limits<double>::infinity();
                std::copy(q.begin(), q.end(), batch.q + b * nq);
                batch.converged[b] = o.converged ? 1 : 0;
                batch.position_error[b] = o.position_error;
                batch.rotation_error[b] = o.rotation_error;
                batch.seed[b] = s;
            }
            if (o.converged) break;
        }
        batch.iterations[b] = total;
    }
}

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
