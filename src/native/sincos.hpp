// sin and cos of a block of angles: a branchless polynomial (Cody–Waite reduction by π/2 in three parts,
// the musl/fdlibm kernel coefficients, the quadrant from the rounded multiple), |error| ≤ ~2e-16 for
// |x| ≤ BIG_ANGLE; larger angles (and NaN) from libm, lane by lane. Every lane computes the same operations
// in the same order (the build forbids contraction into FMA), so a value's bits do not depend on its lane.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

#include "constants.hpp"
#include "vec.hpp"

namespace kt {

namespace poly {
constexpr double INVPIO2 = 6.36619772367581382433e-01;
constexpr double PIO2_1 = 1.57079632673412561417e+00;
constexpr double PIO2_2 = 6.07710050630396597660e-11;
constexpr double PIO2_3 = 2.02226624879595063154e-21;
constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03, S3 = -1.98412698298579493134e-04;
constexpr double S4 = 2.75573137070700676789e-06, S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03, C3 = 2.48015872894767294178e-05;
constexpr double C4 = -2.75573143513906633035e-07, C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
constexpr double ROUND = 6755399441055744.0;  // 1.5 · 2^52: x + ROUND − ROUND rounds x to an integer
}  // namespace poly

// The bits of |x|: for x not a NaN, their order as integers is the order of the values.
constexpr uint64_t ABS_BITS = 0x7fffffffffffffffULL;

// BIG_ANGLE's bits (folded to a constant by the compiler).
inline uint64_t bits_limit() {
    const double x = BIG_ANGLE;
    uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

// s, c = sin(x), cos(x) lane by lane. The quadrant's swap and signs are bit operations: exactly the values
// a select and a multiplication by ±1 would give.
KT_VINLINE void sincos_v(vd x, vd& s_out, vd& c_out) {
    using namespace poly;
    const vd t = x * splat(INVPIO2) + splat(ROUND);
    const vd fn = t - splat(ROUND);  // the nearest multiple of π/2 (|x| ≤ BIG_ANGLE: exact)
    const vu n4 = as_bits(t) & splat_u(3);  // the quadrant (ROUND is a multiple of 4)
    const vd r = ((x - fn * splat(PIO2_1)) - fn * splat(PIO2_2)) - fn * splat(PIO2_3);
    const vd z = r * r;
    const vd w = z * z;
    const vd sr = splat(S2) + z * (splat(S3) + z * splat(S4)) + z * w * (splat(S5) + z * splat(S6));
    const vd s = r + z * r * (splat(S1) + z * sr);
    const vd cr = z * (splat(C1) + z * (splat(C2) + z * splat(C3))) +
                  w * w * (splat(C4) + z * (splat(C5) + z * splat(C6)));
    const vd hz = splat(0.5) * z;
    const vd ww = splat(1.0) - hz;
    const vd c = ww + (((splat(1.0) - ww) - hz) + z * cr);
    const vu one = splat_u(1), two = splat_u(2);
    const vu odd = splat_u(0) - (n4 & one);      // all ones in quadrants 1 and 3
    const vu neg_s = (n4 & two) << 62;            // the sign bit in quadrants 2 and 3
    const vu neg_c = ((n4 + one) & two) << 62;    // … in quadrants 1 and 2
    const vu sb = as_bits(s), cb = as_bits(c);
    s_out = as_double(((cb & odd) | (sb & ~odd)) ^ neg_s);
    c_out = as_double(((sb & odd) | (cb & ~odd)) ^ neg_c);
    // lanes beyond BIG_ANGLE (or NaN): |x|'s bits above BIG_ANGLE's, found by a subtraction that wraps
    const vu big = (splat_u(bits_limit()) - (as_bits(x) & splat_u(ABS_BITS))) >> 63;
    if (any(big)) {
        for (int i = 0; i < V; ++i)
            if (big[i]) {
                s_out[i] = std::sin(x[i]);
                c_out[i] = std::cos(x[i]);
            }
    }
}

// s[i], c[i] = sin(v[i]), cos(v[i]) for i < n, by blocks (the last one padded): what every kernel computes.
inline void sincos_chunk(const double* v, int64_t n, double* s, double* c) {
    for (int64_t i0 = 0; i0 < n; i0 += V) {
        double x[V] = {0.0, 0.0, 0.0, 0.0}, so[V], co[V];
        const int64_t m = n - i0 < V ? n - i0 : V;
        for (int64_t k = 0; k < m; ++k) x[k] = v[i0 + k];
        vd sv, cv;
        sincos_v(load(x), sv, cv);
        store(so, sv), store(co, cv);
        for (int64_t k = 0; k < m; ++k) s[i0 + k] = so[k], c[i0 + k] = co[k];
    }
}

}  // namespace kt
