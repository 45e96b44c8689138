// Blocks of V = 4 lanes: the kernels compute four configurations at once with these types, so that each
// lane's pose stays in registers through a chain's steps. GCC and Clang: their vector extensions (AVX2
// registers in the AVX2 clones, pairs of SSE2 registers otherwise); other compilers: plain arrays with the
// same element-wise operations. Either way each lane computes the same IEEE operations in the same order
// (the build forbids contraction into FMA), so a value's bits do not depend on its lane, chunk or thread.
// (Across machines the arithmetic is the same too; libm's sin, cos and atan2 — big angles, the IK — may
// differ in the last bit between libm builds.)
#pragma once
#include <cstdint>
#include <cstring>
#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif

namespace kt {

constexpr int V = 4;

// Vector clones of the hot loops where the toolchain can select them at load time (GCC, x86-64 Linux):
// the AVX2 and x86-64-v4 (AVX-512: 32 vector registers, fewer spills; GCC 12 and later) clones compute
// the same bits as the baseline one (no FMA: the build turns contraction off).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && __GNUC__ >= 12
#define KT_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#elif defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define KT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define KT_CLONES
#endif

#if defined(__GNUC__) || defined(__clang__)
typedef double vd __attribute__((vector_size(32)));
typedef uint64_t vu __attribute__((vector_size(32)));
typedef int64_t vi __attribute__((vector_size(32)));

#define KT_VINLINE inline __attribute__((always_inline))

KT_VINLINE vd splat(double x) { return vd{x, x, x, x}; }
KT_VINLINE vu splat_u(uint64_t x) { return vu{x, x, x, x}; }
KT_VINLINE vd load(const double* p) {
    vd r;
    __builtin_memcpy(&r, p, sizeof r);
    return r;
}
KT_VINLINE void store(double* p, vd x) { __builtin_memcpy(p, &x, sizeof x); }
KT_VINLINE vu as_bits(vd x) { return (vu)x; }
KT_VINLINE vd as_double(vu x) { return (vd)x; }
// all ones where a ≤ b (false for a NaN), else zero
KT_VINLINE vu le_mask(vd a, vd b) { return (vu)(a <= b); }
#if defined(__clang__)
#define KT_SHUFFLE(a, b, i, j, k, l) __builtin_shufflevector(a, b, i, j, k, l)
#else
#define KT_SHUFFLE(a, b, i, j, k, l) __builtin_shuffle(a, b, vi{i, j, k, l})
#endif
// out[l] = (a[l], b[l], c[l], d[l]): four lanes' rows from four columns (a 4×4 transpose).
KT_VINLINE void transpose(vd a, vd b, vd c, vd d, vd out[V]) {
    const vd t0 = KT_SHUFFLE(a, b, 0, 4, 2, 6), t1 = KT_SHUFFLE(a, b, 1, 5, 3, 7);
    const vd t2 = KT_SHUFFLE(c, d, 0, 4, 2, 6), t3 = KT_SHUFFLE(c, d, 1, 5, 3, 7);
    out[0] = KT_SHUFFLE(t0, t2, 0, 1, 4, 5), out[1] = KT_SHUFFLE(t1, t3, 0, 1, 4, 5);
    out[2] = KT_SHUFFLE(t0, t2, 2, 3, 6, 7), out[3] = KT_SHUFFLE(t1, t3, 2, 3, 6, 7);
}
#undef KT_SHUFFLE
#else
#define KT_VINLINE inline

template <class T>
struct Lanes {
    T v[V];
    T& operator[](int i) { return v[i]; }
    T operator[](int i) const { return v[i]; }
};

#define KT_LANES_OP(T, op)                                                     \
    inline Lanes<T> operator op(Lanes<T> a, Lanes<T> b) {                      \
        Lanes<T> r;                                                            \
        for (int i = 0; i < V; ++i) r.v[i] = a.v[i] op b.v[i];                 \
        return r;                                                              \
    }                                                                          \
    inline Lanes<T>& operator op##=(Lanes<T>& a, Lanes<T> b) { return a = a op b; }
KT_LANES_OP(double, +)
KT_LANES_OP(double, -)
KT_LANES_OP(double, *)
KT_LANES_OP(double, /)
KT_LANES_OP(uint64_t, &)
KT_LANES_OP(uint64_t, |)
KT_LANES_OP(uint64_t, ^)
KT_LANES_OP(uint64_t, +)
KT_LANES_OP(uint64_t, -)
#undef KT_LANES_OP
inline Lanes<double> operator-(Lanes<double> a) {
    for (int i = 0; i < V; ++i) a.v[i] = -a.v[i];
    return a;
}
inline Lanes<uint64_t> operator~(Lanes<uint64_t> a) {
    for (int i = 0; i < V; ++i) a.v[i] = ~a.v[i];
    return a;
}
inline Lanes<uint64_t> operator>>(Lanes<uint64_t> a, int k) {
    for (int i = 0; i < V; ++i) a.v[i] >>= k;
    return a;
}
inline Lanes<uint64_t> operator<<(Lanes<uint64_t> a, int k) {
    for (int i = 0; i < V; ++i) a.v[i] <<= k;
    return a;
}
typedef Lanes<double> vd;
typedef Lanes<uint64_t> vu;

inline vd splat(double x) { return vd{{x, x, x, x}}; }
inline vu splat_u(uint64_t x) { return vu{{x, x, x, x}}; }
inline vd load(const double* p) {
    vd r;
    std::memcpy(r.v, p, sizeof r.v);
    return r;
}
inline void store(double* p, vd x) { std::memcpy(p, x.v, sizeof x.v); }
inline vu as_bits(vd x) {
    vu r;
    std::memcpy(r.v, x.v, sizeof r.v);
    return r;
}
inline vd as_double(vu x) {
    vd r;
    std::memcpy(r.v, x.v, sizeof r.v);
    return r;
}
inline vu le_mask(vd a, vd b) {
    vu r;
    for (int i = 0; i < V; ++i) r.v[i] = a.v[i] <= b.v[i] ? ~uint64_t(0) : 0;
    return r;
}
inline void transpose(vd a, vd b, vd c, vd d, vd out[V]) {
    for (int l = 0; l < V; ++l) out[l] = vd{{a.v[l], b.v[l], c.v[l], d.v[l]}};
}
#endif

// x at p (16-byte aligned) by non-temporal stores where the target has them (x86-64: SSE2), around the
// caches: for outputs bigger than the caches, no read of the lines before they are written. Elsewhere a
// plain store. The same values either way; `stream_fence` orders them before the call returns.
#if defined(__SSE2__) || defined(_M_X64)
KT_VINLINE void store_stream(double* p, vd x) {
    __m128d lo, hi;
    std::memcpy(&lo, &x, sizeof lo);
    std::memcpy(&hi, reinterpret_cast<const char*>(&x) + sizeof lo, sizeof hi);
    _mm_stream_pd(p, lo);
    _mm_stream_pd(p + 2, hi);
}
inline void stream_fence() { _mm_sfence(); }
#else
KT_VINLINE void store_stream(double* p, vd x) { store(p, x); }
inline void stream_fence() {}
#endif

// Whether any lane of a mask is set.
KT_VINLINE bool any(vu m) {
    uint64_t a = 0;
    for (int i = 0; i < V; ++i) a |= m[i];
    return a != 0;
}

}  // namespace kt
