// sin and cos of a chunk of angles: a branchless polynomial that vectorises (Cody–Waite reduction by π/2
// in three parts, the musl/fdlibm kernel coefficients, the quadrant from the rounded multiple), |error|
// ≤ ~2e-16 for |x| ≤ BIG_ANGLE; larger angles from libm. Every lane computes the same operations in the
// same order (the build forbids contraction into FMA), so a value's bits do not depend on its lane.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

#include "constants.hpp"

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

// One angle (inlined into the chunk loops, where it vectorises).
inline void sincos_poly(double x, double& s_out, double& c_out) {
    using namespace poly;
    double t = x * INVPIO2 + ROUND;
    double fn = t - ROUND;  // the nearest multiple of π/2 (|x| ≤ BIG_ANGLE: exact)
    int64_t bits;
    std::memcpy(&bits, &t, sizeof bits);
    int64_t n4 = bits & 3;  // the quadrant (ROUND is a multiple of 4)
    double r = ((x - fn * PIO2_1) - fn * PIO2_2) - fn * PIO2_3;
    double z = r * r;
    double w = z * z;
    double sr = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    double s = r + z * r * (S1 + z * sr);
    double cr = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    double hz = 0.5 * z;
    double ww = 1.0 - hz;
    double c = ww + (((1.0 - ww) - hz) + z * cr);
    bool odd = (n4 & 1) != 0;
    double sign_s = n4 >= 2 ? -1.0 : 1.0;
    double sign_c = (n4 == 1 || n4 == 2) ? -1.0 : 1.0;
    s_out = (odd ? c : s) * sign_s;
    c_out = (odd ? s : c) * sign_c;
}

// s[i], c[i] = sin(v[i]), cos(v[i]) for i < n.
inline void sincos_chunk(const double* v, int64_t n, double* s, double* c) {
    bool big = false;
    for (int64_t i = 0; i < n; ++i) {
        sincos_poly(v[i], s[i], c[i]);
        big |= !(std::fabs(v[i]) <= BIG_ANGLE);
    }
    if (big) {
        for (int64_t i = 0; i < n; ++i) {
            if (!(std::fabs(v[i]) <= BIG_ANGLE)) {
                s[i] = std::sin(v[i]);
                c[i] = std::cos(v[i]);
            }
        }
    }
}

}  // namespace kt
