// Configurations through a plan, four at a time: a block of V lanes (vec.hpp) walks every step with its
// poses in registers — T_child = T_parent · O · M(v) — keeping a pose in the scratch only when a later
// step other than the next one reads it (a tree's branch points). The same code runs one configuration
// (a block whose other lanes repeat it) and every block of a batch, so a configuration's result does not
// depend on its batch, its lane, the thread or the machine. With `Jac`, the plan is a chain and each
// joint's world twist columns are added as the walk passes it (docs/conventions.md, "Jacobians"), then
// turned into the asked frame.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "constants.hpp"
#include "plan.hpp"
#include "sincos.hpp"
#include "vec.hpp"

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

// A pose of V lanes: rotation r (row-major) and translation t.
struct Pose {
    vd r[9];
    vd t[3];
};

// What a run reads and writes: pointers into the caller's checked arrays and a scratch.
struct ChunkIO {
    const double* q = nullptr;  // (B, nq) row-major
    int64_t b0 = 0, n = 0;      // the rows [b0, b0 + n)
    double* out = nullptr;      // FK: (B, n_out, 4, 4); null: poses not written
    bool stream = false;        // poses to out by non-temporal stores (out 16-byte aligned, bigger than the caches)
    double* J = nullptr;        // Jacobians: (B, 6, nv); null: not written
    double* pose1 = nullptr;    // row b0's last pose (12: rotation row-major, translation); null: not written
    double* jac1 = nullptr;     // row b0's Jacobian, path columns (6, n_columns); null: not written
    int64_t frame = WORLD;
    const double* points = nullptr;  // (rows, 3) in the link frame; null: the link origin
    int64_t point_rows = 0;          // 1: one point for every configuration, else B
    double* scratch = nullptr;       // scratch_size(p, Jac) doubles
    Pose* pose_lanes = nullptr;      // the block's last pose, every lane; null: not written
    vd* jac_lanes = nullptr;         // … its Jacobian, path columns (6 × n_columns), every lane; null: not written
};

inline size_t scratch_size(const Plan& p, bool jac) {
    return static_cast<size_t>(V) * (static_cast<size_t>(p.n_slots) * 12 + static_cast<size_t>(p.nq) +
                                     16 * static_cast<size_t>(p.n_out) + (jac ? 6 * p.columns.size() : 0) + 8);
    // (+ alignment)
}

// The scratch as blocks of lanes: slots (n_slots × 12), q (nq), the staged poses (16 n_out), Jacobian
// columns (6 × n_columns).
struct BlockScratch {
    vd* slot;
    vd* q;
    vd* jac;
    double* stage;  // a block's poses (V, n_out, 4, 4) before they are streamed out
    BlockScratch(const Plan& p, double* base) {
        auto a = (reinterpret_cast<uintptr_t>(base) + 63) & ~static_cast<uintptr_t>(63);
        slot = reinterpret_cast<vd*>(a);
        q = slot + p.n_slots * 12;
        stage = reinterpret_cast<double*>(q + p.nq);  // V · n_out · 16 doubles
        jac = q + p.nq + 16 * p.n_out;
    }
};

// Whether every x[i] is finite: |x|'s bits below infinity's (adding 2^52 carries into the top bit from
// 0x7ff0… up), OR-ed over the values so that the loop vectorises.
inline bool all_finite(const double* __restrict x, int64_t n) {
    uint64_t bad = 0;
    for (int64_t i = 0; i < n; ++i) {
        uint64_t b;
        std::memcpy(&b, x + i, sizeof b);
        bad |= ((b & ABS_BITS) + (1ULL << 52)) >> 63;
    }
    return bad == 0;
}

// T's translation += T's rotation · o (o: the origin's translation).
KT_VINLINE void add_origin_translation(Pose& T, const double* O) {
    for (int rr = 0; rr < 3; ++rr)
        T.t[rr] = T.r[3 * rr] * splat(O[3]) + T.r[3 * rr + 1] * splat(O[7]) + T.r[3 * rr + 2] * splat(O[11]) + T.t[rr];
}

// T's rotation · a signed permutation: column j becomes column Sj with the sign bit of col_sign[j] (what a
// multiplication by ±1 gives), so only the signs cost an operation.
template <int S0, int S1, int S2>
KT_VINLINE void permute_columns(Pose& T, const Step& s) {
    const vu g0 = as_bits(splat(s.col_sign[0])) & splat_u(~ABS_BITS);
    const vu g1 = as_bits(splat(s.col_sign[1])) & splat_u(~ABS_BITS);
    const vu g2 = as_bits(splat(s.col_sign[2])) & splat_u(~ABS_BITS);
    for (int rr = 0; rr < 3; ++rr) {
        const vd c[3] = {T.r[3 * rr], T.r[3 * rr + 1], T.r[3 * rr + 2]};
        T.r[3 * rr] = as_double(as_bits(c[S0]) ^ g0);
        T.r[3 * rr + 1] = as_double(as_bits(c[S1]) ^ g1);
        T.r[3 * rr + 2] = as_double(as_bits(c[S2]) ^ g2);
    }
}

// T = T · O, row by row (row rr of the product reads row rr of T only).
KT_VINLINE void apply_origin(Pose& T, const Step& s) {
    const double* O = s.origin;
    add_origin_translation(T, O);
    if (s.perm) {
        switch (s.src[0] * 3 + s.src[1]) {
            case 1: permute_columns<0, 1, 2>(T, s); return;
            case 2: permute_columns<0, 2, 1>(T, s); return;
            case 3: permute_columns<1, 0, 2>(T, s); return;
            case 5: permute_columns<1, 2, 0>(T, s); return;
            case 6: permute_columns<2, 0, 1>(T, s); return;
            default: permute_columns<2, 1, 0>(T, s); return;
        }
    }
    for (int rr = 0; rr < 3; ++rr) {
        const vd x = T.r[3 * rr], y = T.r[3 * rr + 1], z = T.r[3 * rr + 2];
        for (int j = 0; j < 3; ++j) T.r[3 * rr + j] = x * splat(O[j]) + y * splat(O[4 + j]) + z * splat(O[8 + j]);
    }
}

// A pose to or from a slot of the scratch (element by element: the compiler keeps them in registers).
KT_VINLINE void load_pose(Pose& T, const vd* slot) {
    for (int k = 0; k < 9; ++k) T.r[k] = slot[k];
    for (int k = 0; k < 3; ++k) T.t[k] = slot[9 + k];
}

KT_VINLINE void store_pose(vd* slot, const Pose& T) {
    for (int k = 0; k < 9; ++k) slot[k] = T.r[k];
    for (int k = 0; k < 3; ++k) slot[9 + k] = T.t[k];
}

KT_VINLINE void origin_pose(const Step& s, Pose& T) {
    for (int rr = 0; rr < 3; ++rr) {
        for (int j = 0; j < 3; ++j) T.r[3 * rr + j] = splat(s.origin[4 * rr + j]);
        T.t[rr] = splat(s.origin[4 * rr + 3]);
    }
}

// A rotation by (s, c) about axis k: columns a = k+1, b = k+2 (mod 3) of every row.
template <int A, int B>
KT_VINLINE void rotate_columns(Pose& T, vd sn, vd cn) {
    for (int rr = 0; rr < 3; ++rr) {
        const vd ta = T.r[3 * rr + A], tb = T.r[3 * rr + B];
        T.r[3 * rr + A] = cn * ta + sn * tb;
        T.r[3 * rr + B] = cn * tb - sn * ta;
    }
}

// T = T · M with M a general motion (rotation m[0..8] row-major, translation m[9..11]).
KT_VINLINE void apply_general(Pose& T, const vd* m) {
    for (int rr = 0; rr < 3; ++rr) {
        const vd a0 = T.r[3 * rr], a1 = T.r[3 * rr + 1], a2 = T.r[3 * rr + 2];
        T.t[rr] += a0 * m[9] + a1 * m[10] + a2 * m[11];
        T.r[3 * rr] = a0 * m[0] + a1 * m[3] + a2 * m[6];
        T.r[3 * rr + 1] = a0 * m[1] + a1 * m[4] + a2 * m[7];
        T.r[3 * rr + 2] = a0 * m[2] + a1 * m[5] + a2 * m[8];
    }
}

// The rotation about the unit axis a by (sn, c) (Rodrigues), into m[0..8].
KT_VINLINE void axis_rotation(const double* a, vd sn, vd c, vd* m) {
    const vd ax = splat(a[0]), ay = splat(a[1]), az = splat(a[2]), t = splat(1.0) - c;
    m[0] = c + t * ax * ax;
    m[1] = t * ax * ay - sn * az;
    m[2] = t * ax * az + sn * ay;
    m[3] = t * ax * ay + sn * az;
    m[4] = c + t * ay * ay;
    m[5] = t * ay * az - sn * ax;
    m[6] = t * ax * az - sn * ay;
    m[7] = t * ay * az + sn * ax;
    m[8] = c + t * az * az;
}

// The joint's motion on T (v: the block's q); false when some lane's quaternion is extreme (its pose is
// then meaningless: the caller takes that row elsewhere).
KT_VINLINE bool apply_motion(Pose& T, const Step& s, const vd* q) {
    if (s.motion == FIXED) return true;
    const bool plain = s.multiplier == 1.0 && s.offset == 0.0;
    const vd mult = splat(s.multiplier), off = splat(s.offset);
    auto value = [&](int j) { return plain ? q[s.q_start + j] : mult * q[s.q_start + j] + off; };
    if (s.motion == PRISM_ALIGNED) {
        const vd d = splat(s.axis_sign) * value(0);
        const int ax = static_cast<int>(s.axis_index);
        for (int rr = 0; rr < 3; ++rr) T.t[rr] += d * T.r[3 * rr + ax];
        return true;
    }
    if (s.motion == REV_ALIGNED) {
        vd th = value(0);
        if (s.axis_sign < 0) th = -th;
        vd sn, cn;
        sincos_v(th, sn, cn);
        switch (s.axis_index) {
            case 0: rotate_columns<1, 2>(T, sn, cn); break;
            case 1: rotate_columns<2, 0>(T, sn, cn); break;
            default: rotate_columns<0, 1>(T, sn, cn); break;
        }
        return true;
    }
    vd m[12];
    for (int k = 9; k < 12; ++k) m[k] = splat(0.0);
    bool ok = true;
    if (s.motion == PRISM_GENERAL) {
        const vd d = value(0);
        for (int k = 0; k < 9; ++k) m[k] = splat(k % 4 == 0 ? 1.0 : 0.0);
        for (int k = 0; k < 3; ++k) m[9 + k] = d * splat(s.axis[k]);
    } else if (s.motion == FLOATING) {
        const vd x = value(3), y = value(4), z = value(5), qw = value(6);
        const vd nn = x * x + y * y + z * z + qw * qw;
        ok = !any(~(le_mask(splat(QUAT_MIN), nn) & le_mask(nn, splat(QUAT_MAX))));
        const vd f = splat(2.0) / nn, one = splat(1.0);
        m[0] = one - f * (y * y + z * z);
        m[1] = f * (x * y - z * qw);
        m[2] = f * (x * z + y * qw);
        m[3] = f * (x * y + z * qw);
        m[4] = one - f * (x * x + z * z);
        m[5] = f * (y * z - x * qw);
        m[6] = f * (x * z - y * qw);
        m[7] = f * (y * z + x * qw);
        m[8] = one - f * (x * x + y * y);
        m[9] = value(0), m[10] = value(1), m[11] = value(2);
    } else {  // a general revolute axis, or a planar joint (its rotation about the normal)
        vd sn, cn;
        sincos_v(value(s.motion == PLANAR ? 2 : 0), sn, cn);
        axis_rotation(s.axis, sn, cn, m);
        if (s.motion == PLANAR) {
            const vd u = value(0), w = value(1);
            for (int k = 0; k < 3; ++k) m[9 + k] = u * splat(s.e1[k]) + w * splat(s.e2[k]);
        }
    }
    apply_general(T, m);
    return ok;
}

// Jacobian column ci += (R · d, 0) · m with R the rotation of T (a translation along d in T's axes).
KT_VINLINE void add_translation(vd* jac, size_t nc, int64_t ci, const Pose& T, double m, const double* d) {
    const vd d0 = splat(d[0]), d1 = splat(d[1]), d2 = splat(d[2]), mm = splat(m);
    for (int r = 0; r < 3; ++r)
        jac[r * nc + ci] += mm * (T.r[3 * r] * d0 + T.r[3 * r + 1] * d1 + T.r[3 * r + 2] * d2);
}

// Column ci += m · (p × ω, ω) with ω = R · d and p the translation of T (a rotation about d through T's origin).
KT_VINLINE void add_rotation(vd* jac, size_t nc, int64_t ci, const Pose& T, double m, const double* d) {
    const vd d0 = splat(d[0]), d1 = splat(d[1]), d2 = splat(d[2]), mm = splat(m);
    const vd wx = T.r[0] * d0 + T.r[1] * d1 + T.r[2] * d2;
    const vd wy = T.r[3] * d0 + T.r[4] * d1 + T.r[5] * d2;
    const vd wz = T.r[6] * d0 + T.r[7] * d1 + T.r[8] * d2;
    const vd px = T.t[0], py = T.t[1], pz = T.t[2];
    jac[0 * nc + ci] += mm * (py * wz - pz * wy);
    jac[1 * nc + ci] += mm * (pz * wx - px * wz);
    jac[2 * nc + ci] += mm * (px * wy - py * wx);
    jac[3 * nc + ci] += mm * wx;
    jac[4 * nc + ci] += mm * wy;
    jac[5 * nc + ci] += mm * wz;
}

constexpr double E[3][3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};

// World twists (at the base origin) → io.frame at the point (link frame, lanes from row r0; null: the
// origin), L the link's pose.
KT_VINLINE void to_frame(const ChunkIO& io, vd* jac, size_t nc, const Pose& L, int64_t r0, int64_t nl) {
    if (io.frame == WORLD) return;
    vd qx = splat(0.0), qy = splat(0.0), qz = splat(0.0);
    if (io.points) {
        for (int l = 0; l < V; ++l) {
            const double* pt = io.points + (io.point_rows > 1 ? (r0 + (l < nl ? l : 0)) * 3 : 0);
            qx[l] = pt[0], qy[l] = pt[1], qz[l] = pt[2];
        }
    }
    const vd Px = L.t[0] + L.r[0] * qx + L.r[1] * qy + L.r[2] * qz;
    const vd Py = L.t[1] + L.r[3] * qx + L.r[4] * qy + L.r[5] * qz;
    const vd Pz = L.t[2] + L.r[6] * qx + L.r[7] * qy + L.r[8] * qz;
    for (size_t c = 0; c < nc; ++c) {
        const vd wx = jac[3 * nc + c], wy = jac[4 * nc + c], wz = jac[5 * nc + c];
        vd vx = jac[0 * nc + c] + wy * Pz - wz * Py;  // v_point = v + ω × P
        vd vy = jac[1 * nc + c] + wz * Px - wx * Pz;
        vd vz = jac[2 * nc + c] + wx * Py - wy * Px;
        if (io.frame == LOCAL) {  // the link's axes
            const vd lx = L.r[0] * vx + L.r[3] * vy + L.r[6] * vz, ly = L.r[1] * vx + L.r[4] * vy + L.r[7] * vz;
            const vd lz = L.r[2] * vx + L.r[5] * vy + L.r[8] * vz;
            jac[3 * nc + c] = L.r[0] * wx + L.r[3] * wy + L.r[6] * wz;
            jac[4 * nc + c] = L.r[1] * wx + L.r[4] * wy + L.r[7] * wz;
            jac[5 * nc + c] = L.r[2] * wx + L.r[5] * wy + L.r[8] * wz;
            vx = lx, vy = ly, vz = lz;
        }
        jac[0 * nc + c] = vx, jac[1 * nc + c] = vy, jac[2 * nc + c] = vz;
    }
}

// Lanes 0..nl−1 of T as 4×4 row-major poses at o, o + stride, …
KT_VINLINE void write_poses(double* o, int64_t stride, const Pose& T, int64_t nl) {
    vd rows[3][V];
    for (int rr = 0; rr < 3; ++rr) transpose(T.r[3 * rr], T.r[3 * rr + 1], T.r[3 * rr + 2], T.t[rr], rows[rr]);
    const vd last = {0.0, 0.0, 0.0, 1.0};
    for (int64_t l = 0; l < nl; ++l) {
        double* ol = o + l * stride;
        store(ol, rows[0][l]), store(ol + 4, rows[1][l]), store(ol + 8, rows[2][l]), store(ol + 12, last);
    }
}

// The rows [r0, r0 + nl) (nl ≤ V; the other lanes repeat row r0) through every step; poses written to
// io.out where the steps say, the Jacobian to io.J / io.jac1, row r0's last pose to io.pose1. Returns
// the block's error bits (EXTREME_QUATERNION; non-finite rows are the caller's test).
template <bool Jac>
KT_VINLINE int64_t run_block(const Plan& p, const ChunkIO& io, const BlockScratch& bs, int64_t r0, int64_t nl) {
    const int64_t nq = p.nq;
    for (int64_t j = 0; j < nq; ++j)
        for (int l = 0; l < V; ++l) bs.q[j][l] = io.q[(r0 + (l < nl ? l : 0)) * nq + j];
    const size_t nc = p.columns.size();
    vd* jac = bs.jac;
    if (Jac)
        for (size_t k = 0; k < 6 * nc; ++k) jac[k] = splat(0.0);
    int64_t err = OK;
    // the poses go to io.out, or first to the scratch when they are streamed out whole
    double* out = !io.out ? nullptr : io.stream ? bs.stage : io.out + r0 * p.n_out * 16;
    Pose T;
    const size_t n_steps = p.steps.size();
    for (size_t k = 0; k < n_steps; ++k) {
        const Step& s = p.steps[k];
        if (s.parent < 0) {
            origin_pose(s, T);
        } else {
            if (k == 0 || s.parent != p.steps[k - 1].child) load_pose(T, bs.slot + s.parent * 12);
            apply_origin(T, s);  // (else: the previous step's pose, still in registers)
        }
        const int64_t ci = (Jac && s.motion != FIXED) ? p.column_of[static_cast<size_t>(s.v_start)] : -1;
        if (Jac && s.motion == PLANAR) {  // u e1 + v e2 along the joint frame
            add_translation(jac, nc, ci, T, 1.0, s.e1);
            add_translation(jac, nc, ci + 1, T, 1.0, s.e2);
        } else if (Jac && s.motion == FLOATING) {  // the joint frame's axes
            for (int a = 0; a < 3; ++a) add_translation(jac, nc, ci + a, T, 1.0, E[a]);
        }
        if (!apply_motion(T, s, bs.q)) err |= EXTREME_QUATERNION;
        if (Jac && s.motion != FIXED) {  // the joint's twists at the child frame
            if (s.motion == FLOATING) {
                for (int a = 0; a < 3; ++a) add_rotation(jac, nc, ci + 3 + a, T, 1.0, E[a]);
            } else if (s.motion == PRISM_ALIGNED || s.motion == PRISM_GENERAL) {
                add_translation(jac, nc, ci, T, s.multiplier, s.axis);
            } else {
                add_rotation(jac, nc, s.motion == PLANAR ? ci + 2 : ci, T, s.multiplier, s.axis);
            }
        }
        if (p.keep[k]) store_pose(bs.slot + s.child * 12, T);
        if (out && s.out_index >= 0) write_poses(out + s.out_index * 16, p.n_out * 16, T, nl);
    }
    if (out && p.root_pos >= 0)
        for (int64_t l = 0; l < nl; ++l) {
            double* o = out + (l * p.n_out + p.root_pos) * 16;
            for (int k = 0; k < 16; ++k) o[k] = (k % 5 == 0) ? 1.0 : 0.0;
        }
    if (out && io.stream) {  // the block's rows are contiguous in io.out: one pass of whole lines around the caches
        double* dst = io.out + r0 * p.n_out * 16;
        for (int64_t k = 0; k < nl * p.n_out * 16; k += V) store_stream(dst + k, load(out + k));
    }
    if (io.pose_lanes) *io.pose_lanes = T;
    if (io.pose1) {
        for (int k = 0; k < 9; ++k) io.pose1[k] = T.r[k][0];
        for (int k = 0; k < 3; ++k) io.pose1[9 + k] = T.t[k][0];
    }
    if (Jac) {
        to_frame(io, jac, nc, T, r0, nl);
        if (io.jac1)
            for (size_t k = 0; k < 6 * nc; ++k) io.jac1[k] = jac[k][0];
        if (io.jac_lanes)
            for (size_t k = 0; k < 6 * nc; ++k) io.jac_lanes[k] = jac[k];
        if (io.J) {
            const int64_t nv = p.nv;
            for (int64_t l = 0; l < nl; ++l) {
                double* Jr = io.J + (r0 + l) * 6 * nv;
                std::memset(Jr, 0, sizeof(double) * static_cast<size_t>(6 * nv));
                for (int r = 0; r < 6; ++r)
                    for (size_t c = 0; c < nc; ++c) Jr[r * nv + p.columns[c]] = jac[r * nc + c][l];
            }
        }
    }
    return err;
}

// The rows [io.b0, io.b0 + io.n) by blocks; the OR of their error bits (NON_FINITE when some q value is
// nan or inf: those rows are computed like the others, their results meaningless, and the caller raises).
template <bool Jac>
KT_VINLINE int64_t run_rows(const Plan& p, const ChunkIO& io) {
    int64_t err = all_finite(io.q + io.b0 * p.nq, io.n * p.nq) ? OK : NON_FINITE;
    const BlockScratch bs(p, io.scratch);
    for (int64_t i = 0; i < io.n; i += V) err |= run_block<Jac>(p, io, bs, io.b0 + i, io.n - i < V ? io.n - i : V);
    return err;
}

}  // namespace kt
