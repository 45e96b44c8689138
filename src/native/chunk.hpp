// One chunk of configurations through a plan, structure-of-arrays: the pose of every live slot is kept as
// 12 rows of `w` lanes (3×3 rotation row-major, then the translation), so that each step is a loop over
// the chunk's lanes that the compiler vectorises. The same code runs one configuration (n = w = 1) and
// every chunk of a batch: a configuration's result does not depend on its batch, its lane or the thread.
// With `Jac`, the plan is a chain and each joint's world twist columns are added as the walk passes it
// (docs/conventions.md, "Jacobians"), then turned into the asked frame.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "constants.hpp"
#include "plan.hpp"
#include "sincos.hpp"

#if defined(__GNUC__)
#define KT_INLINE inline __attribute__((always_inline))
#else
#define KT_INLINE inline
#endif

namespace kt {

// Scratch of one thread, reused across calls (every value is written before it is read).
struct Scratch {
    std::vector<double> buf;
    double* get(size_t n) {
        if (buf.size() < n) buf.resize(n);
        return buf.data();
    }
};

inline Scratch& thread_scratch() {
    thread_local Scratch s;
    return s;
}

// The arrays a chunk reads and writes (pointers into the caller's checked arrays and the scratch).
struct ChunkIO {
    const double* q = nullptr;  // (B, nq) row-major
    int64_t b0 = 0, n = 0, w = 0;
    double* st = nullptr;       // (n_slots, 12, w)
    double* val = nullptr;      // (7, w) joint values
    double* sn = nullptr;       // (w,)
    double* cs = nullptr;       // (w,)
    double* m = nullptr;        // (12, w) a general motion
    double* out = nullptr;      // FK: (B, n_out, 4, 4); null: poses not written
    // Jacobians
    double* jac = nullptr;      // (6, n_columns, w) the path's columns
    int64_t frame = WORLD;
    const double* points = nullptr;  // (rows, 3) in the link frame; null: the link origin
    int64_t point_rows = 0;          // 1: one point for every configuration, else B
};

inline size_t scratch_size(const Plan& p, int64_t w, bool jac) {
    return static_cast<size_t>(w) * (static_cast<size_t>(p.n_slots) * 12 + 7 + 2 + 12 +
                                     (jac ? 6 * p.columns.size() : 0));
}

// The scratch arrays of `io` for chunks of up to w configurations, from `base` (scratch_size(p, w, …) doubles).
inline void bind_scratch(const Plan& p, ChunkIO& io, double* base, int64_t w) {
    io.w = w;
    io.st = base;
    io.val = io.st + p.n_slots * 12 * w;
    io.sn = io.val + 7 * w;
    io.cs = io.sn + w;
    io.m = io.cs + w;
    io.jac = io.m + 12 * w;
}

// Joint values v[j] = multiplier · q[start + j] + offset of the chunk's rows (q itself when 1 and 0).
KT_INLINE void load_values(const ChunkIO& io, int64_t nq, const Step& s, int64_t count) {
    const double mult = s.multiplier, off = s.offset;
    for (int64_t j = 0; j < count; ++j) {
        double* v = io.val + j * io.w;
        const double* qc = io.q + io.b0 * nq + s.q_start + j;
        if (mult == 1.0 && off == 0.0) {
            for (int64_t i = 0; i < io.n; ++i) v[i] = qc[i * nq];
        } else {
            for (int64_t i = 0; i < io.n; ++i) v[i] = mult * qc[i * nq] + off;
        }
    }
}

// Child slot = parent slot · origin.
KT_INLINE void apply_origin(const ChunkIO& io, const Step& s) {
    const int64_t w = io.w, n = io.n;
    double* A = io.st + s.child * 12 * w;
    const double* O = s.origin;
    if (s.parent < 0) {
        for (int rr = 0; rr < 3; ++rr)
            for (int cc = 0; cc < 4; ++cc) {
                double* a = A + (cc < 3 ? 3 * rr + cc : 9 + rr) * w;
                const double o = O[4 * rr + cc];
                for (int64_t i = 0; i < n; ++i) a[i] = o;
            }
        return;
    }
    const double* P = io.st + s.parent * 12 * w;
    for (int rr = 0; rr < 3; ++rr) {
        const double* pa = P + (3 * rr) * w;
        const double* pb = P + (3 * rr + 1) * w;
        const double* pc = P + (3 * rr + 2) * w;
        const double* pt = P + (9 + rr) * w;
        double* a0 = A + (3 * rr) * w;
        double* a1 = A + (3 * rr + 1) * w;
        double* a2 = A + (3 * rr + 2) * w;
        double* at = A + (9 + rr) * w;
        const double ox = O[3], oy = O[7], oz = O[11];
        for (int64_t i = 0; i < n; ++i) at[i] = pa[i] * ox + pb[i] * oy + pc[i] * oz + pt[i];
        if (s.perm) {  // column j of P · O is col_sign[j] · column src[j] of P
            const double* x0 = P + (3 * rr + s.src[0]) * w;
            const double* x1 = P + (3 * rr + s.src[1]) * w;
            const double* x2 = P + (3 * rr + s.src[2]) * w;
            const double s0 = s.col_sign[0], s1 = s.col_sign[1], s2 = s.col_sign[2];
            for (int64_t i = 0; i < n; ++i) {
                a0[i] = s0 * x0[i];
                a1[i] = s1 * x1[i];
                a2[i] = s2 * x2[i];
            }
        } else {
            const double o00 = O[0], o01 = O[1], o02 = O[2], o10 = O[4], o11 = O[5], o12 = O[6];
            const double o20 = O[8], o21 = O[9], o22 = O[10];
            for (int64_t i = 0; i < n; ++i) {
                const double x = pa[i], y = pb[i], z = pc[i];
                a0[i] = x * o00 + y * o10 + z * o20;
                a1[i] = x * o01 + y * o11 + z * o21;
                a2[i] = x * o02 + y * o12 + z * o22;
            }
        }
    }
}

// m (12, w): the motion of a general axis, a planar or a floating joint as a 3×4 per lane; false when a
// lane's quaternion is extreme (that lane's motion is then the identity).
KT_INLINE bool general_motion(const ChunkIO& io, const Step& s) {
    const int64_t w = io.w, n = io.n;
    double* m = io.m;
    const double* v = io.val;
    const double ax = s.axis[0], ay = s.axis[1], az = s.axis[2];
    bool ok = true;
    for (int r = 0; r < 12; ++r) {
        const double id = (r == 0 || r == 4 || r == 8) ? 1.0 : 0.0;
        for (int64_t i = 0; i < n; ++i) m[r * w + i] = id;
    }
    if (s.motion == PRISM_GENERAL) {
        for (int64_t i = 0; i < n; ++i) {
            const double d = v[i];
            m[9 * w + i] = d * ax;
            m[10 * w + i] = d * ay;
            m[11 * w + i] = d * az;
        }
        return true;
    }
    if (s.motion == FLOATING) {
        for (int64_t i = 0; i < n; ++i) {
            const double x = v[3 * w + i], y = v[4 * w + i], z = v[5 * w + i], qw = v[6 * w + i];
            const double nn = x * x + y * y + z * z + qw * qw;
            if (!(nn >= QUAT_MIN && nn <= QUAT_MAX)) {
                ok = false;
                continue;
            }
            const double f = 2.0 / nn;
            m[0 * w + i] = 1.0 - f * (y * y + z * z);
            m[1 * w + i] = f * (x * y - z * qw);
            m[2 * w + i] = f * (x * z + y * qw);
            m[3 * w + i] = f * (x * y + z * qw);
            m[4 * w + i] = 1.0 - f * (x * x + z * z);
            m[5 * w + i] = f * (y * z - x * qw);
            m[6 * w + i] = f * (x * z - y * qw);
            m[7 * w + i] = f * (y * z + x * qw);
            m[8 * w + i] = 1.0 - f * (x * x + y * y);
            m[9 * w + i] = v[i];
            m[10 * w + i] = v[w + i];
            m[11 * w + i] = v[2 * w + i];
        }
        return ok;
    }
    const double* th = s.motion == PLANAR ? v + 2 * w : v;  // general revolute, or planar (its rotation)
    sincos_chunk(th, n, io.sn, io.cs);
    for (int64_t i = 0; i < n; ++i) {
        const double sn = io.sn[i], c = io.cs[i], t = 1.0 - c;
        m[0 * w + i] = c + t * ax * ax;
        m[1 * w + i] = t * ax * ay - sn * az;
        m[2 * w + i] = t * ax * az + sn * ay;
        m[3 * w + i] = t * ax * ay + sn * az;
        m[4 * w + i] = c + t * ay * ay;
        m[5 * w + i] = t * ay * az - sn * ax;
        m[6 * w + i] = t * ax * az - sn * ay;
        m[7 * w + i] = t * ay * az + sn * ax;
        m[8 * w + i] = c + t * az * az;
    }
    if (s.motion == PLANAR) {
        for (int r = 0; r < 3; ++r) {
            const double a = s.e1[r], b = s.e2[r];
            for (int64_t i = 0; i < n; ++i) m[(9 + r) * w + i] = v[i] * a + v[w + i] * b;
        }
    }
    return true;
}

// A (the child slot) = A · M (m as 3×4 per lane).
KT_INLINE void apply_general(const ChunkIO& io, double* A) {
    const int64_t w = io.w, n = io.n;
    const double* m = io.m;
    for (int rr = 0; rr < 3; ++rr) {
        double* r0 = A + (3 * rr) * w;
        double* r1 = A + (3 * rr + 1) * w;
        double* r2 = A + (3 * rr + 2) * w;
        double* rt = A + (9 + rr) * w;
        for (int64_t i = 0; i < n; ++i) {
            const double a0 = r0[i], a1 = r1[i], a2 = r2[i];
            rt[i] += a0 * m[9 * w + i] + a1 * m[10 * w + i] + a2 * m[11 * w + i];
            r0[i] = a0 * m[0 * w + i] + a1 * m[3 * w + i] + a2 * m[6 * w + i];
            r1[i] = a0 * m[1 * w + i] + a1 * m[4 * w + i] + a2 * m[7 * w + i];
            r2[i] = a0 * m[2 * w + i] + a1 * m[5 * w + i] + a2 * m[8 * w + i];
        }
    }
}

// The joint's motion on the child slot; false for an extreme quaternion in some lane.
KT_INLINE bool apply_motion(const ChunkIO& io, int64_t nq, const Step& s) {
    const int64_t w = io.w, n = io.n;
    double* A = io.st + s.child * 12 * w;
    if (s.motion == FIXED) return true;
    load_values(io, nq, s, motion_values(s.motion));
    double* v = io.val;
    if (s.motion == REV_ALIGNED || s.motion == PRISM_ALIGNED) {
        const int64_t ax = s.axis_index;
        const double sg = s.axis_sign;
        if (s.motion == PRISM_ALIGNED) {
            for (int rr = 0; rr < 3; ++rr) {
                const double* col = A + (3 * rr + ax) * w;
                double* pt = A + (9 + rr) * w;
                for (int64_t i = 0; i < n; ++i) pt[i] += (sg * v[i]) * col[i];
            }
            return true;
        }
        if (sg < 0)
            for (int64_t i = 0; i < n; ++i) v[i] = -v[i];
        sincos_chunk(v, n, io.sn, io.cs);
        const int64_t a = (ax + 1) % 3, b = (ax + 2) % 3;
        const double* sn = io.sn;
        const double* cn = io.cs;
        for (int rr = 0; rr < 3; ++rr) {
            double* xa = A + (3 * rr + a) * w;
            double* xb = A + (3 * rr + b) * w;
            for (int64_t i = 0; i < n; ++i) {
                const double ta = xa[i], tb = xb[i];
                xa[i] = cn[i] * ta + sn[i] * tb;
                xb[i] = cn[i] * tb - sn[i] * ta;
            }
        }
        return true;
    }
    const bool ok = general_motion(io, s);
    apply_general(io, A);
    return ok;
}

// Jacobian rows of column index ci: jac + (r · n_columns + ci) · w.
KT_INLINE double* jac_row(const ChunkIO& io, size_t n_columns, int r, int64_t ci) {
    return io.jac + (static_cast<int64_t>(r) * static_cast<int64_t>(n_columns) + ci) * io.w;
}

// Column ci += (R · d, 0) with R the rotation of slot A (a translation along d in A's axes).
KT_INLINE void add_translation(const ChunkIO& io, size_t nc, int64_t ci, const double* A, double m, const double* d) {
    const int64_t w = io.w, n = io.n;
    for (int r = 0; r < 3; ++r) {
        double* J = jac_row(io, nc, r, ci);
        const double* x = A + (3 * r) * w;
        const double* y = A + (3 * r + 1) * w;
        const double* z = A + (3 * r + 2) * w;
        const double d0 = d[0], d1 = d[1], d2 = d[2];
        for (int64_t i = 0; i < n; ++i) J[i] += m * (x[i] * d0 + y[i] * d1 + z[i] * d2);
    }
}

// Column ci += m · (p × ω, ω) with ω = R · d and p the translation of slot A (a rotation about d through A's origin).
KT_INLINE void add_rotation(const ChunkIO& io, size_t nc, int64_t ci, const double* A, double m, const double* d) {
    const int64_t w = io.w, n = io.n;
    double* J0 = jac_row(io, nc, 0, ci);
    double* J1 = jac_row(io, nc, 1, ci);
    double* J2 = jac_row(io, nc, 2, ci);
    double* J3 = jac_row(io, nc, 3, ci);
    double* J4 = jac_row(io, nc, 4, ci);
    double* J5 = jac_row(io, nc, 5, ci);
    const double d0 = d[0], d1 = d[1], d2 = d[2];
    for (int64_t i = 0; i < n; ++i) {
        const double wx = A[0 * w + i] * d0 + A[1 * w + i] * d1 + A[2 * w + i] * d2;
        const double wy = A[3 * w + i] * d0 + A[4 * w + i] * d1 + A[5 * w + i] * d2;
        const double wz = A[6 * w + i] * d0 + A[7 * w + i] * d1 + A[8 * w + i] * d2;
        const double px = A[9 * w + i], py = A[10 * w + i], pz = A[11 * w + i];
        J0[i] += m * (py * wz - pz * wy);
        J1[i] += m * (pz * wx - px * wz);
        J2[i] += m * (px * wy - py * wx);
        J3[i] += m * wx;
        J4[i] += m * wy;
        J5[i] += m * wz;
    }
}

constexpr double E[3][3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};

// World twists (at the base origin) → `frame` at the point (link frame; null: the origin), L the link's slot.
KT_INLINE void to_frame(const ChunkIO& io, size_t nc, const double* L) {
    const int64_t w = io.w, n = io.n;
    if (io.frame == WORLD) return;
    for (size_t c = 0; c < nc; ++c) {
        double* J0 = jac_row(io, nc, 0, c);
        double* J1 = jac_row(io, nc, 1, c);
        double* J2 = jac_row(io, nc, 2, c);
        double* J3 = jac_row(io, nc, 3, c);
        double* J4 = jac_row(io, nc, 4, c);
        double* J5 = jac_row(io, nc, 5, c);
        for (int64_t i = 0; i < n; ++i) {
            double qx = 0.0, qy = 0.0, qz = 0.0;
            if (io.points) {
                const double* pt = io.points + (io.point_rows > 1 ? (io.b0 + i) * 3 : 0);
                qx = pt[0], qy = pt[1], qz = pt[2];
            }
            const double r00 = L[0 * w + i], r01 = L[1 * w + i], r02 = L[2 * w + i];
            const double r10 = L[3 * w + i], r11 = L[4 * w + i], r12 = L[5 * w + i];
            const double r20 = L[6 * w + i], r21 = L[7 * w + i], r22 = L[8 * w + i];
            const double Px = L[9 * w + i] + r00 * qx + r01 * qy + r02 * qz;
            const double Py = L[10 * w + i] + r10 * qx + r11 * qy + r12 * qz;
            const double Pz = L[11 * w + i] + r20 * qx + r21 * qy + r22 * qz;
            double wx = J3[i], wy = J4[i], wz = J5[i];
            double vx = J0[i] + wy * Pz - wz * Py;  // v_point = v + ω × P
            double vy = J1[i] + wz * Px - wx * Pz;
            double vz = J2[i] + wx * Py - wy * Px;
            if (io.frame == LOCAL) {  // the link's axes
                const double lx = r00 * vx + r10 * vy + r20 * vz, ly = r01 * vx + r11 * vy + r21 * vz;
                const double lz = r02 * vx + r12 * vy + r22 * vz;
                const double ox = r00 * wx + r10 * wy + r20 * wz, oy = r01 * wx + r11 * wy + r21 * wz;
                const double oz = r02 * wx + r12 * wy + r22 * wz;
                vx = lx, vy = ly, vz = lz;
                J3[i] = ox, J4[i] = oy, J5[i] = oz;
            }
            J0[i] = vx, J1[i] = vy, J2[i] = vz;
        }
    }
}

// Every step of the plan on the chunk; poses written to io.out where the step says (when io.out is set);
// with Jac, the link's Jacobian left in io.jac. Returns the chunk's error bits (rows with a non-finite q
// are computed like the others, their results meaningless: the caller takes those rows elsewhere).
template <bool Jac>
KT_INLINE int64_t run_chunk(const Plan& p, const ChunkIO& io) {
    const int64_t w = io.w, n = io.n, nq = p.nq;
    int64_t err = OK;
    for (int64_t i = 0; i < n * nq; ++i)
        if (!std::isfinite(io.q[io.b0 * nq + i])) err |= NON_FINITE;
    const size_t nc = p.columns.size();
    if (Jac)
        for (size_t k = 0; k < 6 * nc * static_cast<size_t>(w); ++k) io.jac[k] = 0.0;
    for (const Step& s : p.steps) {
        apply_origin(io, s);
        double* A = io.st + s.child * 12 * w;
        const int64_t ci = (Jac && s.motion != FIXED) ? p.column_of[static_cast<size_t>(s.v_start)] : -1;
        if (Jac && s.motion == PLANAR) {  // u e1 + v e2 along the joint frame
            add_translation(io, nc, ci, A, 1.0, s.e1);
            add_translation(io, nc, ci + 1, A, 1.0, s.e2);
        } else if (Jac && s.motion == FLOATING) {  // the joint frame's axes
            for (int k = 0; k < 3; ++k) add_translation(io, nc, ci + k, A, 1.0, E[k]);
        }
        if (!apply_motion(io, nq, s)) err |= EXTREME_QUATERNION;
        if (Jac && s.motion != FIXED) {  // the joint's twists at the child frame
            if (s.motion == FLOATING) {
                for (int k = 0; k < 3; ++k) add_rotation(io, nc, ci + 3 + k, A, 1.0, E[k]);
            } else if (s.motion == PRISM_ALIGNED || s.motion == PRISM_GENERAL) {
                add_translation(io, nc, ci, A, s.multiplier, s.axis);
            } else {
                add_rotation(io, nc, s.motion == PLANAR ? ci + 2 : ci, A, s.multiplier, s.axis);
            }
        }
        if (io.out && s.out_index >= 0) {
            for (int64_t i = 0; i < n; ++i) {
                double* o = io.out + ((io.b0 + i) * p.n_out + s.out_index) * 16;
                o[0] = A[0 * w + i], o[1] = A[1 * w + i], o[2] = A[2 * w + i], o[3] = A[9 * w + i];
                o[4] = A[3 * w + i], o[5] = A[4 * w + i], o[6] = A[5 * w + i], o[7] = A[10 * w + i];
                o[8] = A[6 * w + i], o[9] = A[7 * w + i], o[10] = A[8 * w + i], o[11] = A[11 * w + i];
                o[12] = 0.0, o[13] = 0.0, o[14] = 0.0, o[15] = 1.0;
            }
        }
    }
    if (io.out && p.root_pos >= 0) {
        for (int64_t i = 0; i < n; ++i) {
            double* o = io.out + ((io.b0 + i) * p.n_out + p.root_pos) * 16;
            for (int k = 0; k < 16; ++k) o[k] = (k % 5 == 0) ? 1.0 : 0.0;
        }
    }
    if (Jac) to_frame(io, nc, io.st + p.steps.back().child * 12 * w);
    return err;
}

}  // namespace kt
