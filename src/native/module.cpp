// kinetree._native: the compiled core (FK, Jacobians, IK) as nanobind bindings. Every array is checked
// here, against the plan, before native code reads it: dtype, dimensions, layout and writeability by
// nanobind's casters (a mismatch is a TypeError; every array argument is noconvert, so an output is
// never a silent temporary copy), shapes by the checks below (a mismatch returns BAD_SHAPE or raises,
// and nothing is read or written). The long-running entry points release the GIL.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/vector.h>

// numpy's C API, for the two one-configuration entry points only (see one_vec): headers of numpy ≥ 2 at
// build time, any numpy ≥ 1.19 at run time.
#define NPY_NO_DEPRECATED_API NPY_1_19_API_VERSION
#define NPY_TARGET_VERSION NPY_1_19_API_VERSION
#include <numpy/arrayobject.h>

#include <algorithm>
#include <cstring>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "chunk.hpp"
#include "constants.hpp"
#include "ik.hpp"
#include "kernels.hpp"
#include "plan.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using Bytes = nb::ndarray<const uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Vec = nb::ndarray<const double, nb::ndim<1>, nb::device::cpu>;  // any stride
using CVec = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using IVec = nb::ndarray<const int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using U8Vec = nb::ndarray<const uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Rows = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using Out = nb::ndarray<double, nb::c_contig, nb::device::cpu>;
using State = nb::ndarray<int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Errors = nb::ndarray<int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Targets = nb::ndarray<const double, nb::ndim<3>, nb::c_contig, nb::device::cpu>;
using OutVec = nb::ndarray<double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using OutRows = nb::ndarray<double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using OutU8 = nb::ndarray<uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

bool overlaps(const void* a, size_t na, const void* b, size_t nb_) {
    auto pa = reinterpret_cast<uintptr_t>(a), pb = reinterpret_cast<uintptr_t>(b);
    return pa < pb + nb_ && pb < pa + na;
}

template <class A, class B>
bool overlap(const A& a, const B& b) {
    return overlaps(a.data(), a.size() * sizeof(*a.data()), b.data(), b.size() * sizeof(*b.data()));
}

// q (B, nq) as a pointer one thread may read while `out` is written: q itself, or a copy when they overlap.
// (Threads that claim chunks get arrays apart, or BAD_SHAPE: each one copying q would copy it at another
// moment of the writes.)
const double* apart(const Rows& q, const void* out, size_t out_bytes, std::vector<double>& copy) {
    const size_t bytes = q.size() * sizeof(double);
    if (!overlaps(q.data(), bytes, out, out_bytes)) return q.data();
    copy.assign(q.data(), q.data() + q.size());
    return copy.data();
}

bool state_ok(const State& s) { return s.shape(0) >= kt::STATE_SIZE; }


struct PyPlan {
    kt::Plan plan;
};

std::unique_ptr<kt::Plan> make_plan(const Bytes& steps, int64_t n_slots, int64_t root_pos, int64_t n_out, int64_t nq,
                                    int64_t nv) {
    const size_t bytes = steps.shape(0);
    if (bytes % sizeof(kt::Step) != 0)
        throw std::invalid_argument("plan: the steps are not records of kinetree.engine._plan.STEP");
    std::vector<kt::Step> records(bytes / sizeof(kt::Step));
    if (bytes) std::memcpy(records.data(), steps.data(), bytes);
    if (records.empty()) throw std::invalid_argument("plan: no steps");
    return std::make_unique<kt::Plan>(records.data(), static_cast<int64_t>(records.size()), n_slots, root_pos, n_out,
                                      nq, nv);
}

// The arrays of a one-configuration call: q (n,) of any stride, and a C-contiguous writeable output. A
// control loop makes such calls millions of times, so a numpy float64 array (aligned, native byte order)
// is read straight from numpy's object (numpy float64 arrays of another shape or layout: BAD_SHAPE, for
// the caller's general path); anything else goes through nanobind's casters (noconvert: another dtype, a
// list or a read-only output is the same TypeError as for every other entry point).
struct OneArgs {
    const double* q;
    int64_t nq, stride;
    double* out;
    size_t size;
    int64_t ndim;
    int64_t shape[2];  // the output's last two dimensions (or its only one)
    bool ok;           // false: not such arrays (the call returns BAD_SHAPE)
    Vec q_held;        // the casters' views, held for the call (other array types than numpy's)
    Out out_held;
};

bool np_double(PyObject* o) {
    if (!PyArray_CheckExact(o)) return false;
    auto* a = reinterpret_cast<PyArrayObject*>(o);
    return PyArray_TYPE(a) == NPY_DOUBLE && PyArray_ISALIGNED(a) && PyArray_ISNOTSWAPPED(a);
}

OneArgs one_args(nb::handle q, nb::handle out) {
    OneArgs r{};
    r.ok = true;
    if (np_double(q.ptr()) && np_double(out.ptr())) {
        auto* a = reinterpret_cast<PyArrayObject*>(q.ptr());
        auto* o = reinterpret_cast<PyArrayObject*>(out.ptr());
        if (PyArray_NDIM(a) == 1 && PyArray_STRIDE(a, 0) % static_cast<npy_intp>(sizeof(double)) == 0 &&
            PyArray_IS_C_CONTIGUOUS(o) && PyArray_ISWRITEABLE(o) && PyArray_NDIM(o) >= 1) {
            r.q = static_cast<const double*>(PyArray_DATA(a));
            r.nq = PyArray_DIM(a, 0), r.stride = PyArray_STRIDE(a, 0) / static_cast<npy_intp>(sizeof(double));
            r.out = static_cast<double*>(PyArray_DATA(o));
            r.size = static_cast<size_t>(PyArray_SIZE(o)), r.ndim = PyArray_NDIM(o);
            r.shape[0] = r.ndim >= 2 ? PyArray_DIM(o, r.ndim - 2) : 0, r.shape[1] = PyArray_DIM(o, r.ndim - 1);
            return r;
        }
        r.ok = false;  // numpy arrays, but not one configuration and its output (a batch, say): no exception
        return r;
    }
    if (PyArray_Check(q.ptr()) || PyArray_Check(out.ptr())) {  // a subclass (masked, say), misaligned, another
        r.ok = false;                                           // dtype or byte order: numpy's own rules
        return r;
    }
    Vec& qv = r.q_held;
    Out& ov = r.out_held;
    if (!nb::try_cast<Vec>(q, qv, false) || !nb::try_cast<Out>(out, ov, false))
        throw nb::type_error("q must be a float64 array (nq,) and out a writeable, C-contiguous float64 array");
    r.q = qv.data(), r.nq = static_cast<int64_t>(qv.shape(0)), r.stride = qv.stride(0);
    r.out = ov.data(), r.size = ov.size(), r.ndim = static_cast<int64_t>(ov.ndim());
    r.shape[0] = r.ndim >= 2 ? static_cast<int64_t>(ov.shape(ov.ndim() - 2)) : 0;
    r.shape[1] = r.ndim >= 1 ? static_cast<int64_t>(ov.shape(ov.ndim() - 1)) : 0;
    return r;
}

// q of any stride into a contiguous buffer (also apart from any output).
void gather(const OneArgs& a, double* dst) {
    for (int64_t i = 0; i < a.nq; ++i) dst[i] = a.q[i * a.stride];
}

int64_t fk_one(const kt::Plan& p, nb::handle q_, nb::handle out_, int64_t ndim) {
    const OneArgs a = one_args(q_, out_);
    if (!a.ok || a.nq != p.nq || static_cast<int64_t>(a.size) != p.n_out * 16 || a.ndim != ndim || ndim < 2 ||
        a.shape[0] != 4 || a.shape[1] != 4)
        return kt::BAD_SHAPE;
    kt::Scratch& s = kt::thread_scratch();
    const size_t need = kt::scratch_size(p, false);
    double* base = s.get(need + static_cast<size_t>(p.nq));
    double* qc = base + need;
    gather(a, qc);
    return kt::fk_row(p, qc, a.out, base);
}

bool fk_batch_ok(const kt::Plan& p, const Rows& q, const Out& out) {
    return static_cast<int64_t>(q.shape(1)) == p.nq &&
           out.size() == q.shape(0) * static_cast<size_t>(p.n_out) * 16;
}

int64_t fk_range(const kt::Plan& p, const Rows& q, Out& out, int64_t c0, int64_t c1) {
    if (!fk_batch_ok(p, q, out)) return kt::BAD_SHAPE;
    std::vector<double> copy;
    kt::Batch b;
    b.q = apart(q, out.data(), out.size() * sizeof(double), copy), b.B = static_cast<int64_t>(q.shape(0));
    b.out = out.data();
    return kt::fk_chunks(p, b, c0, c1);
}

int64_t fk_claim(const kt::Plan& p, const Rows& q, Out& out, State& state) {
    if (!fk_batch_ok(p, q, out) || !state_ok(state) || overlap(q, out)) return kt::BAD_SHAPE;
    kt::Batch b;
    b.q = q.data(), b.B = static_cast<int64_t>(q.shape(0));
    b.out = out.data();
    return kt::claim_chunks(state.data(), [&](int64_t c0, int64_t c1) { return kt::fk_chunks(p, b, c0, c1); });
}

bool frame_ok(int64_t frame) { return frame == kt::WORLD || frame == kt::LOCAL_WORLD_ALIGNED || frame == kt::LOCAL; }

int64_t jacobian_one(const kt::Plan& p, nb::handle q_, nb::handle J_, int64_t frame, nb::object point) {
    const OneArgs a = one_args(q_, J_);
    if (!a.ok || !p.chain || !frame_ok(frame) || a.nq != p.nq || a.ndim != 2 || a.shape[0] != 6 || a.shape[1] != p.nv)
        return kt::BAD_SHAPE;
    double pt[3] = {0.0, 0.0, 0.0};
    const double* ppt = nullptr;
    if (!point.is_none()) {
        CVec v = nb::cast<CVec>(point);
        if (v.shape(0) != 3) return kt::BAD_SHAPE;
        std::memcpy(pt, v.data(), sizeof pt);
        ppt = pt;
    }
    kt::Scratch& s = kt::thread_scratch();
    const size_t nc = p.columns.size();
    const size_t need = kt::scratch_size(p, true);
    double* base = s.get(need + static_cast<size_t>(p.nq) + 12 + 6 * nc);
    double* qc = base + need;
    double* pose = qc + p.nq;
    double* jac = pose + 12;
    gather(a, qc);
    const int64_t err = kt::jacobian_row(p, qc, frame, ppt, pose, jac, base);
    double* out = a.out;
    std::memset(out, 0, sizeof(double) * static_cast<size_t>(6 * p.nv));
    for (int r = 0; r < 6; ++r)
        for (size_t c = 0; c < nc; ++c) out[r * p.nv + p.columns[c]] = jac[r * nc + c];
    return err;
}

struct JacArgs {
    kt::Batch b;
    std::vector<double> copy;
};

bool jacobian_args(const kt::Plan& p, const Rows& q, Out& J, int64_t frame, const Rows& points, Errors& errs,
                   JacArgs& a) {
    const size_t B = q.shape(0);
    if (!p.chain || !frame_ok(frame) || static_cast<int64_t>(q.shape(1)) != p.nq ||
        J.size() != B * 6 * static_cast<size_t>(p.nv) || errs.shape(0) != B || points.shape(1) != 3 ||
        !(points.shape(0) == 1 || points.shape(0) == B) || overlap(points, J) || overlap(errs, J) ||
        overlap(errs, q) || overlap(errs, points))
        return false;
    a.b.q = apart(q, J.data(), J.size() * sizeof(double), a.copy), a.b.B = static_cast<int64_t>(B);
    a.b.out = J.data(), a.b.frame = frame, a.b.points = points.data();
    a.b.point_rows = static_cast<int64_t>(points.shape(0)), a.b.errors = errs.data();
    return true;
}

int64_t jacobian_range(const kt::Plan& p, const Rows& q, Out& J, int64_t frame, const Rows& points, Errors& errs,
                       int64_t c0, int64_t c1) {
    JacArgs a;
    if (!jacobian_args(p, q, J, frame, points, errs, a)) return kt::BAD_SHAPE;
    return kt::jacobian_chunks(p, a.b, c0, c1);
}

int64_t jacobian_claim(const kt::Plan& p, const Rows& q, Out& J, int64_t frame, const Rows& points, Errors& errs,
                       State& state) {
    JacArgs a;
    if (!state_ok(state) || overlap(q, J) || !jacobian_args(p, q, J, frame, points, errs, a)) return kt::BAD_SHAPE;
    return kt::claim_chunks(state.data(), [&](int64_t c0, int64_t c1) { return kt::jacobian_chunks(p, a.b, c0, c1); });
}

template <class T, class A>
std::vector<T> to_vector(const A& a) {
    return std::vector<T>(a.data(), a.data() + a.shape(0));
}

// The arrays of one IK call, kept alive by this record while native code runs on them.
struct PyIKBatch {
    Targets targets;
    Rows base;
    OutRows q;
    OutU8 converged;
    OutVec position_error, rotation_error;
    Errors iterations, seed;
    bool first;
    uint64_t key;

    PyIKBatch(Targets t, Rows b, OutRows q_, OutU8 c, OutVec pe, OutVec re, Errors it, Errors s, bool f, uint64_t k)
        : targets(t), base(b), q(q_), converged(c), position_error(pe), rotation_error(re), iterations(it), seed(s),
          first(f), key(k) {}

    bool fits(const kt::IKProblem& p) const {
        const size_t B = targets.shape(0);
        return targets.shape(1) == 4 && targets.shape(2) == 4 && static_cast<int64_t>(base.shape(1)) == p.plan.nq &&
               (base.shape(0) == 1 || base.shape(0) == B) && q.shape(0) == B &&
               static_cast<int64_t>(q.shape(1)) == p.plan.nq && converged.shape(0) == B &&
               position_error.shape(0) == B && rotation_error.shape(0) == B && iterations.shape(0) == B &&
               seed.shape(0) == B && apart();
    }

    // every output apart from the inputs and from one another (targets read while others are written)
    bool apart() const {
        const auto spans = [](const auto& a) {
            return std::pair<const void*, size_t>(a.data(), a.size() * sizeof(*a.data()));
        };
        const std::pair<const void*, size_t> in[] = {spans(targets), spans(base)};
        const std::pair<const void*, size_t> out[] = {spans(q), spans(converged), spans(position_error),
                                                      spans(rotation_error), spans(iterations), spans(seed)};
        for (size_t i = 0; i < std::size(out); ++i) {
            for (const auto& r : in)
                if (overlaps(out[i].first, out[i].second, r.first, r.second)) return false;
            for (size_t k = i + 1; k < std::size(out); ++k)
                if (overlaps(out[i].first, out[i].second, out[k].first, out[k].second)) return false;
        }
        return true;
    }

    kt::IKBatch raw() {
        kt::IKBatch b;
        b.targets = targets.data(), b.B = static_cast<int64_t>(targets.shape(0));
        b.base = base.data(), b.base_rows = static_cast<int64_t>(base.shape(0)), b.first = first, b.key = key;
        b.q = q.data(), b.converged = converged.data(), b.position_error = position_error.data();
        b.rotation_error = rotation_error.data(), b.iterations = iterations.data(), b.seed = seed.data();
        return b;
    }
};

}  // namespace

NB_MODULE(_native, m) {
    if (_import_array() < 0) throw nb::python_error();  // numpy's C API (one_args)
    m.doc() = "kinetree's compiled core: FK, Jacobians and IK over a plan (see kinetree.engine._native).";

    m.attr("STEP_SIZE") = sizeof(kt::Step);
    m.attr("OK") = static_cast<int64_t>(kt::OK);
    m.attr("NON_FINITE") = static_cast<int64_t>(kt::NON_FINITE);
    m.attr("EXTREME_QUATERNION") = static_cast<int64_t>(kt::EXTREME_QUATERNION);
    m.attr("BAD_SHAPE") = static_cast<int64_t>(kt::BAD_SHAPE);
    m.attr("WORLD") = static_cast<int64_t>(kt::WORLD);
    m.attr("LOCAL_WORLD_ALIGNED") = static_cast<int64_t>(kt::LOCAL_WORLD_ALIGNED);
    m.attr("LOCAL") = static_cast<int64_t>(kt::LOCAL);
    for (auto [name, value] : {std::pair{"FIXED", kt::FIXED}, {"REV_ALIGNED", kt::REV_ALIGNED},
                               {"REV_GENERAL", kt::REV_GENERAL}, {"PRISM_ALIGNED", kt::PRISM_ALIGNED},
                               {"PRISM_GENERAL", kt::PRISM_GENERAL}, {"PLANAR", kt::PLANAR}, {"FLOATING", kt::FLOATING}})
        m.attr(name) = static_cast<int64_t>(value);
    m.attr("NEXT") = static_cast<int64_t>(kt::NEXT);
    m.attr("DONE") = static_cast<int64_t>(kt::DONE);
    m.attr("N_CHUNKS") = static_cast<int64_t>(kt::N_CHUNKS);
    m.attr("ERRORS") = static_cast<int64_t>(kt::ERRORS);
    m.attr("STATE_SIZE") = static_cast<int64_t>(kt::STATE_SIZE);
    m.attr("FK_CHUNK") = kt::FK_CHUNK;
    m.attr("JACOBIAN_CHUNK") = kt::JACOBIAN_CHUNK;
    m.attr("IK_CHUNK") = kt::IK_CHUNK;
    m.attr("BIG_ANGLE") = kt::BIG_ANGLE;
    m.attr("QUAT_MIN") = kt::QUAT_MIN;
    m.attr("QUAT_MAX") = kt::QUAT_MAX;

    nb::class_<kt::Plan>(m, "Plan", "A plan's steps held by the native core (kinetree.engine._plan builds them).")
        .def("__init__",
             [](kt::Plan* self, const Bytes& steps, int64_t n_slots, int64_t root_pos, int64_t n_out, int64_t nq,
                int64_t nv) { new (self) kt::Plan(*make_plan(steps, n_slots, root_pos, n_out, nq, nv)); },
             "steps"_a.noconvert(), "n_slots"_a, "root_pos"_a, "n_out"_a, "nq"_a, "nv"_a)
        .def_prop_ro("n_steps", [](const kt::Plan& p) { return p.steps.size(); })
        .def_prop_ro("n_out", [](const kt::Plan& p) { return p.n_out; })
        .def_prop_ro("chain", [](const kt::Plan& p) { return p.chain; })
        .def_prop_ro("columns", [](const kt::Plan& p) { return p.columns; })
        .def("fk_one", &fk_one, "q"_a, "out"_a, "ndim"_a,
             "One configuration q (nq,) into out (n_out, 4, 4) (ndim 3) or (4, 4) (ndim 2, one pose).")
        .def("fk_range", &fk_range, "q"_a.noconvert(), "out"_a.noconvert(), "c0"_a, "c1"_a, nb::call_guard<nb::gil_scoped_release>(),
             "Chunks c0 … c1 − 1 of q (B, nq) into out (B, n_out, 4, 4); the OR of their error bits.")
        .def("fk_claim", &fk_claim, "q"_a.noconvert(), "out"_a.noconvert(), "state"_a.noconvert(), nb::call_guard<nb::gil_scoped_release>(),
             "Chunks of q claimed from the shared state until none is left.")
        .def("jacobian_one", &jacobian_one, "q"_a, "J"_a, "frame"_a, "point"_a.none().noconvert(),
             "The Jacobian (6, nv) of one configuration in `frame` at `point` (link frame; None: its origin).")
        .def("jacobian_range", &jacobian_range, "q"_a.noconvert(), "J"_a.noconvert(), "frame"_a, "points"_a.noconvert(), "errors"_a.noconvert(), "c0"_a, "c1"_a,
             nb::call_guard<nb::gil_scoped_release>())
        .def("jacobian_claim", &jacobian_claim, "q"_a.noconvert(), "J"_a.noconvert(), "frame"_a, "points"_a.noconvert(), "errors"_a.noconvert(), "state"_a.noconvert(),
             nb::call_guard<nb::gil_scoped_release>());

    m.def("atomic_load", [](State& state, int64_t i) -> int64_t {
        if (i < 0 || i >= static_cast<int64_t>(state.shape(0))) throw nb::index_error("state slot out of range");
        return kt::atomic_load(state.data() + i);
    }, "state"_a.noconvert(), "i"_a);
    m.def("sincos", [](const CVec& x, OutVec& s, OutVec& c) {
        if (s.shape(0) != x.shape(0) || c.shape(0) != x.shape(0)) throw std::invalid_argument("sincos: shapes differ");
        kt::sincos_chunk(x.data(), static_cast<int64_t>(x.shape(0)), s.data(), c.data());
    }, "x"_a.noconvert(), "s"_a.noconvert(), "c"_a.noconvert(), "s, c = sin(x), cos(x) by the kernels' polynomial (libm beyond BIG_ANGLE).");
    m.def("first_not_rigid", [](const Targets& T, double tol, bool rotation) -> int64_t {
        if (T.shape(1) != 4 || T.shape(2) != 4) throw std::invalid_argument("first_not_rigid: T must be (B, 4, 4)");
        return kt::first_not_rigid(T.data(), static_cast<int64_t>(T.shape(0)), tol, rotation);
    }, "T"_a.noconvert(), "tol"_a, "rotation"_a);

    nb::class_<kt::IKProblem>(m, "IKProblem", "What every IK call of one Solver shares (immutable).")
        .def("__init__",
             [](kt::IKProblem* self, const kt::Plan& plan, const IVec& qidx, const IVec& rot_axis, const CVec& lo,
                const CVec& hi, const IVec& wrap, const CVec& weights, double tol_position, double tol_rotation,
                int64_t max_iterations, int64_t seeds, const CVec& sample_lo, const CVec& sample_hi,
                const U8Vec& narrow, const U8Vec& moving, const IVec& quaternions) {
                 const size_t nq = static_cast<size_t>(plan.nq), m_ = plan.columns.size();
                 if (!plan.chain || qidx.shape(0) != m_ || rot_axis.shape(0) != m_ || lo.shape(0) != nq ||
                     hi.shape(0) != nq || wrap.shape(0) != nq || weights.shape(0) != 6 || sample_lo.shape(0) != nq ||
                     sample_hi.shape(0) != nq || narrow.shape(0) != nq || moving.shape(0) != nq || seeds < 1 ||
                     max_iterations < 0)
                     throw std::invalid_argument("IKProblem: arrays of other shapes than the plan's");
                 for (size_t a = 0; a < m_; ++a) {
                     const int64_t j = qidx.data()[a], r = rot_axis.data()[a];
                     // a rotation's three columns come together, as 0, 1, 2
                     const int64_t before = a ? rot_axis.data()[a - 1] : -1;
                     if (j < 0 || j >= plan.nq || r < -1 || r > 2 || (r >= 0 && j + 4 > plan.nq) ||
                         (r == 0 && a + 3 > m_) || (r > 0 && before != r - 1) || (r <= 0 && (before == 0 || before == 1)))
                         throw std::invalid_argument("IKProblem: a column's coordinate is out of range");
                 }
                 for (size_t k = 0; k < quaternions.shape(0); ++k) {
                     const int64_t j = quaternions.data()[k];
                     if (j < 0 || j + 4 > plan.nq) throw std::invalid_argument("IKProblem: quaternion out of range");
                 }
                 auto* p = new (self) kt::IKProblem();
                 p->plan = plan;
                 p->qidx = to_vector<int64_t>(qidx), p->rot_axis = to_vector<int64_t>(rot_axis);
                 p->lo = to_vector<double>(lo), p->hi = to_vector<double>(hi), p->wrap = to_vector<int64_t>(wrap);
                 for (int r = 0; r < 6; ++r) p->weights[r] = weights.data()[r];
                 p->tol_position = tol_position, p->tol_rotation = tol_rotation;
                 p->max_iterations = max_iterations, p->seeds = seeds;
                 p->sample_lo = to_vector<double>(sample_lo), p->sample_hi = to_vector<double>(sample_hi);
                 p->narrow = to_vector<uint8_t>(narrow), p->moving = to_vector<uint8_t>(moving);
                 p->quaternions = to_vector<int64_t>(quaternions);
             },
             "plan"_a, "qidx"_a, "rot_axis"_a, "lo"_a, "hi"_a, "wrap"_a, "weights"_a, "tol_position"_a,
             "tol_rotation"_a, "max_iterations"_a, "seeds"_a, "sample_lo"_a, "sample_hi"_a, "narrow"_a, "moving"_a,
             "quaternions"_a)
        .def("solve_range",
             [](const kt::IKProblem& p, PyIKBatch& b, int64_t c0, int64_t c1) {
                 if (!b.fits(p))
                     throw std::invalid_argument("IKBatch: arrays of other shapes than the problem's, or overlapping");
                 kt::IKBatch raw = b.raw();
                 nb::gil_scoped_release release;
                 const int64_t n = (raw.B + kt::IK_CHUNK - 1) / kt::IK_CHUNK;  // (chunks outside: none)
                 c0 = std::clamp<int64_t>(c0, 0, n), c1 = std::clamp<int64_t>(c1, 0, n);
                 kt::ik_targets(p, raw, c0 * kt::IK_CHUNK, c1 * kt::IK_CHUNK);
             },
             "batch"_a.noconvert(), "c0"_a, "c1"_a, "Targets of chunks c0 … c1 − 1 (IK_CHUNK each).")
        .def("solve_claim",
             [](const kt::IKProblem& p, PyIKBatch& b, State& state) -> int64_t {
                 if (!b.fits(p) || !state_ok(state))
                     throw std::invalid_argument("IKBatch: arrays of other shapes than the problem's, or overlapping");
                 kt::IKBatch raw = b.raw();
                 nb::gil_scoped_release release;
                 return kt::ik_claim(p, raw, state.data());
             },
             "batch"_a.noconvert(), "state"_a.noconvert(), "Chunks of targets claimed from the shared state until none is left.");

    nb::class_<PyIKBatch>(m, "IKBatch", "The arrays of one IK call: the targets, the base, the key, the results.")
        .def(nb::init<Targets, Rows, OutRows, OutU8, OutVec, OutVec, Errors, Errors, bool, uint64_t>(), "targets"_a.noconvert(),
             "base"_a.noconvert(), "q"_a.noconvert(), "converged"_a.noconvert(), "position_error"_a.noconvert(), "rotation_error"_a.noconvert(), "iterations"_a.noconvert(), "seed"_a.noconvert(),
             "first"_a, "key"_a);
}
