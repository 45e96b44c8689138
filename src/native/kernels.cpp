#include "kernels.hpp"

#include <cstring>

// Vector clones of the hot loops where the toolchain can select them at load time (GCC, x86-64 Linux):
// the AVX2 clone computes the same bits as the baseline one (no FMA: the build turns contraction off).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define KT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define KT_CLONES
#endif

namespace kt {

namespace {

KT_CLONES int64_t fk_chunk(const Plan& p, const ChunkIO& io) { return run_chunk<false>(p, io); }

KT_CLONES int64_t jacobian_chunk(const Plan& p, const ChunkIO& io) { return run_chunk<true>(p, io); }

// The chunk's Jacobians (path columns, structure-of-arrays) into out (B, 6, nv), other columns zero.
void emit_jacobian(const Plan& p, const ChunkIO& io, double* out) {
    const size_t nc = p.columns.size();
    const int64_t nv = p.nv, w = io.w;
    for (int64_t i = 0; i < io.n; ++i) {
        double* J = out + (io.b0 + i) * 6 * nv;
        std::memset(J, 0, sizeof(double) * static_cast<size_t>(6 * nv));
        for (int r = 0; r < 6; ++r)
            for (size_t c = 0; c < nc; ++c)
                J[r * nv + p.columns[c]] = io.jac[(r * static_cast<int64_t>(nc) + static_cast<int64_t>(c)) * w + i];
    }
}

}  // namespace

int64_t fk_chunks(const Plan& p, const Batch& b, int64_t c0, int64_t c1) {
    const int64_t w = std::min<int64_t>(FK_CHUNK, b.B);
    ChunkIO io;
    io.q = b.q, io.w = w, io.out = b.out;
    bind_scratch(p, io, thread_scratch().get(scratch_size(p, w, false)), w);
    int64_t err = OK;
    for (int64_t c = std::max<int64_t>(c0, 0); c < c1; ++c) {  // (chunks outside the batch: none)
        io.b0 = c * FK_CHUNK;
        io.n = std::min<int64_t>(FK_CHUNK, b.B - io.b0);
        if (io.n <= 0) break;
        err |= fk_chunk(p, io);
    }
    return err;
}

int64_t jacobian_chunks(const Plan& p, const Batch& b, int64_t c0, int64_t c1) {
    const int64_t w = std::min<int64_t>(JACOBIAN_CHUNK, b.B);
    ChunkIO io;
    io.q = b.q, io.w = w, io.frame = b.frame, io.points = b.points, io.point_rows = b.point_rows;
    bind_scratch(p, io, thread_scratch().get(scratch_size(p, w, true)), w);
    int64_t err = OK;
    for (int64_t c = std::max<int64_t>(c0, 0); c < c1; ++c) {
        io.b0 = c * JACOBIAN_CHUNK;
        io.n = std::min<int64_t>(JACOBIAN_CHUNK, b.B - io.b0);
        if (io.n <= 0) break;
        const int64_t e = jacobian_chunk(p, io);
        emit_jacobian(p, io, b.out);
        if (e && b.errors) {  // which rows: the same tests, row by row
            for (int64_t i = 0; i < io.n; ++i) {
                ChunkIO one = io;
                one.b0 = io.b0 + i, one.n = 1, one.w = 1;
                Scratch s1;
                bind_scratch(p, one, s1.get(scratch_size(p, 1, true)), 1);
                b.errors[io.b0 + i] = jacobian_chunk(p, one);
            }
        } else if (b.errors) {
            for (int64_t i = 0; i < io.n; ++i) b.errors[io.b0 + i] = OK;
        }
        err |= e;
    }
    return err;
}

int64_t jacobian_scratch(const Plan& p, ChunkIO& io, const double* q, int64_t frame, const double* point) {
    io.q = q, io.b0 = 0, io.n = 1, io.w = 1, io.frame = frame, io.points = point, io.point_rows = 1;
    io.out = nullptr;
    return jacobian_chunk(p, io);
}

}  // namespace kt
