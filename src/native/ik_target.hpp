// The per-target pieces of the IK (ik.cpp): the rotation error, a step within the box, the seeds' draws.
// Each works on one lane's values in plain doubles, the same operations whichever lane it serves.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "ik.hpp"

namespace kt {
namespace ik_detail {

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
inline void log3(const double* A, const double* P, double out[3]) {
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

// qn = q moved by alpha · dq (floating rotations as quaternion turns, angles wrapped as `wrap` says).
inline void step(const IKProblem& p, const double* q, double* qn, const double* dq, double alpha) {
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
inline void draw(const IKProblem& p, const IKBatch& batch, int64_t b, int64_t s, double* q) {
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

}  // namespace ik_detail
}  // namespace kt
