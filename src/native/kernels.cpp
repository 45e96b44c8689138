#include "kernels.hpp"

#include <cstdint>
#include <cstring>

namespace kt {

namespace {

KT_CLONES int64_t fk_rows(const Plan& p, const ChunkIO& io) { return run_rows<false>(p, io); }

KT_CLONES int64_t jacobian_rows(const Plan& p, const ChunkIO& io) { return run_rows<true>(p, io); }

}  // namespace

int64_t fk_chunks(const Plan& p, const Batch& b, int64_t c0, int64_t c1) {
    ChunkIO io;
    io.q = b.q, io.out = b.out;
    // several poses a row and more bytes than the caches hold: around the caches (one pose a row: the plain
    // stores measured faster)
    io.stream = p.n_out >= STREAM_MIN_POSES && static_cast<double>(b.B) * static_cast<double>(p.n_out) * 128.0 >= STREAM_BYTES &&
                reinterpret_cast<uintptr_t>(b.out) % 16 == 0;
    io.scratch = thread_scratch().get(scratch_size(p, false));
    int64_t err = OK;
    c1 = std::min(c1, (b.B + FK_CHUNK - 1) / FK_CHUNK);  // (chunks outside the batch: none)
    for (int64_t c = std::max<int64_t>(c0, 0); c < c1; ++c) {
        io.b0 = c * FK_CHUNK;
        io.n = std::min<int64_t>(FK_CHUNK, b.B - io.b0);
        if (io.n <= 0) break;
        err |= fk_rows(p, io);
    }
    if (io.stream) stream_fence();
    return err;
}

int64_t jacobian_chunks(const Plan& p, const Batch& b, int64_t c0, int64_t c1) {
    ChunkIO io;
    io.q = b.q, io.J = b.out, io.frame = b.frame, io.points = b.points, io.point_rows = b.point_rows;
    io.scratch = thread_scratch().get(scratch_size(p, true));
    int64_t err = OK;
    c1 = std::min(c1, (b.B + JACOBIAN_CHUNK - 1) / JACOBIAN_CHUNK);  // (chunks outside the batch: none)
    for (int64_t c = std::max<int64_t>(c0, 0); c < c1; ++c) {
        io.b0 = c * JACOBIAN_CHUNK;
        io.n = std::min<int64_t>(JACOBIAN_CHUNK, b.B - io.b0);
        if (io.n <= 0) break;
        const int64_t e = jacobian_rows(p, io);
        if (b.errors) {
            if (e) {  // which rows: the same tests, row by row (the other lanes of its block repeat the row)
                for (int64_t i = 0; i < io.n; ++i) {
                    ChunkIO one = io;
                    one.b0 = io.b0 + i, one.n = 1, one.J = nullptr;
                    b.errors[io.b0 + i] = jacobian_rows(p, one);
                }
            } else {
                for (int64_t i = 0; i < io.n; ++i) b.errors[io.b0 + i] = OK;
            }
        }
        err |= e;
    }
    return err;
}

int64_t jacobian_lanes(const Plan& p, const double* q, int64_t frame, Pose* pose, vd* jac, int64_t* lane_err,
                       double* scratch) {
    ChunkIO io;
    io.q = q, io.b0 = 0, io.n = V, io.frame = frame, io.pose_lanes = pose, io.jac_lanes = jac, io.scratch = scratch;
    const int64_t err = jacobian_rows(p, io);
    for (int l = 0; l < V; ++l) {
        lane_err[l] = OK;
        if (err) {  // which lanes: each alone (the same tests)
            ChunkIO one;
            one.q = q, one.b0 = l, one.n = 1, one.frame = frame, one.scratch = scratch;
            lane_err[l] = jacobian_rows(p, one);
        }
    }
    return err;
}

int64_t fk_row(const Plan& p, const double* q, double* out, double* scratch) {
    ChunkIO io;
    io.q = q, io.b0 = 0, io.n = 1, io.out = out, io.scratch = scratch;
    return fk_rows(p, io);
}

int64_t jacobian_row(const Plan& p, const double* q, int64_t frame, const double* point, double* pose1, double* jac1,
                     double* scratch) {
    ChunkIO io;
    io.q = q, io.b0 = 0, io.n = 1, io.frame = frame, io.points = point, io.point_rows = 1;
    io.pose1 = pose1, io.jac1 = jac1, io.scratch = scratch;
    return jacobian_rows(p, io);
}

}  // namespace kt
