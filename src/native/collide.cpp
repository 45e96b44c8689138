// kinetree._collide: batched collision checks over poses, coal's exact narrow phase behind a bounding-sphere
// test, without Python in between (built when coal's C++ library, the libcoal wheel, is found at build time).
//
// A model holds the shapes (coal geometries, each on a link — or fixed in the root frame, an obstacle — at a
// pose in that link's frame, with a bounding sphere about a local centre), the pairs to check and a padding.
// `check_range` / `check_claim` answer, for each configuration b, whether any pair collides when the links
// are at Ts[b] (B, n_links, 4, 4), row-major, in the robot's root frame: a pair whose bounding spheres are
// farther apart than the padding is free, and so is one whose bounding boxes (each shape's box in its own
// frame, grown by the padding) are apart by the separating-axis test; the others go to coal::collide, and the
// first collision ends that configuration. Each configuration's answer depends on its poses alone.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <coal/BVH/BVH_model.h>
#include <coal/BV/OBBRSS.h>
#include <coal/collision.h>
#include <coal/shape/geometric_shapes.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "constants.hpp"
#include "kernels.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

constexpr int64_t CHUNK = 16;  // configurations per claimed chunk

using Poses = nb::ndarray<const double, nb::ndim<4>, nb::c_contig, nb::device::cpu>;
using Flags = nb::ndarray<uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Rows3 = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using Faces = nb::ndarray<const int64_t, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using Pairs = nb::ndarray<const int64_t, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using State = nb::ndarray<int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Hits = nb::ndarray<uint8_t, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

struct Model {
    std::vector<std::shared_ptr<coal::CollisionGeometry>> shapes;
    std::vector<int64_t> link;   // (n,) the link each shape is on; −1: fixed in the root frame
    std::vector<double> local;   // (n, 12): T_link_shape, rotation row-major then translation
    std::vector<double> center;  // (n, 3): each bounding sphere's centre in its shape's frame
    std::vector<double> radius;  // (n,)
    std::vector<double> box;     // (n, 6): a box holding the shape, in its frame: centre, half extents
    std::vector<int> kind;       // (n,): 0 box, 1 sphere, 2 cylinder, 3 capsule, 4 mesh
    std::vector<double> dims;    // (n, 3): a box's half sides; a sphere's radius; a cylinder's, a capsule's radius, half length
    std::vector<int64_t> cover_start{0};  // (n + 1,): shape k's cover spheres are cover[cover_start[k] … cover_start[k+1])
    std::vector<double> cover;   // (total, 4): x, y, z, r in the shape's frame
    std::vector<int64_t> pair_a, pair_b;
    int64_t n_links = 0;
    double padding = 0.0;
    bool spheres = false;        // method "spheres": a pair collides when the robot's covers touch (never coal)

    // Per-thread scratch: shape poses W (n, 12), sphere centres c (2n, 3), covers placed in the root frame S
    // (total, 4), placed for configuration `stamp[k] == gen`.
    struct Scratch {
        std::vector<double> W, c, S;
        std::vector<int64_t> stamp, near_a, near_b;  // near_*: indices of one cover's spheres (covers_touch)
        int64_t gen = 0;
        explicit Scratch(const Model& m)
            : W(12 * m.shapes.size()), c(6 * m.shapes.size()), S(m.cover.size()), stamp(m.shapes.size(), -1),
              near_a(m.largest_cover()), near_b(m.largest_cover()) {}
    };

    void add(std::shared_ptr<coal::CollisionGeometry> g, int64_t on, const Rows3& T, const Rows3& c, double r,
             const double bx[6], int shape_kind, const double d[3]) {
        if (T.shape(0) != 4 || T.shape(1) != 4 || c.shape(0) != 1 || c.shape(1) != 3)
            throw std::invalid_argument("collision model: a pose (4, 4) and a centre (1, 3)");
        for (int e = 0; e < 6; ++e)
            if (!std::isfinite(bx[e]) || (e >= 3 && bx[e] < 0))
                throw std::invalid_argument("collision model: a bounding box must be finite");
        box.insert(box.end(), bx, bx + 6);
        if (!(r >= 0.0) || !std::isfinite(r) || on < -1)
            throw std::invalid_argument("collision model: a radius ≥ 0 and a link ≥ −1");
        shapes.push_back(std::move(g));
        link.push_back(on);
        n_links = std::max(n_links, on + 1);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) local.push_back(T(i, j));
        for (int i = 0; i < 3; ++i) local.push_back(T(i, 3));
        center.insert(center.end(), {c(0, 0), c(0, 1), c(0, 2)});
        radius.push_back(r);
        kind.push_back(shape_kind);
        dims.insert(dims.end(), d, d + 3);
        cover_start.push_back(cover_start.back());
    }

    size_t largest_cover() const {
        int64_t most = 0;
        for (size_t k = 0; k + 1 < cover_start.size(); ++k) most = std::max(most, cover_start[k + 1] - cover_start[k]);
        return static_cast<size_t>(most);
    }

    // Shape k's cover: rows (m, 4) of x, y, z, r in its frame (replacing any it had).
    void set_cover(int64_t k, const double* rows, int64_t m) {
        const int64_t a = cover_start[k], b = cover_start[k + 1];
        cover.erase(cover.begin() + 4 * a, cover.begin() + 4 * b);
        cover.insert(cover.begin() + 4 * a, rows, rows + 4 * m);
        for (size_t j = static_cast<size_t>(k) + 1; j < cover_start.size(); ++j) cover_start[j] += m - (b - a);
    }

    int64_t n() const { return static_cast<int64_t>(shapes.size()); }

    // Whether one configuration collides: Ts (n_links_given, 4, 4) its link poses; W scratch (12 n), c (6 n).
    // `hot`: the pair that collided last on this thread, tested first (most configurations of a robot that
    // collides at all collide by the same few pairs); the answer is the same in any order, only found sooner.
    bool collides(const double* Ts, Scratch& sc, int64_t& hot) const {
        place(Ts, sc);
        if (hot >= 0 && pair_collides(static_cast<size_t>(hot), sc)) return true;
        for (size_t p = 0; p < pair_a.size(); ++p) {
            if (static_cast<int64_t>(p) != hot && pair_collides(p, sc)) {
                hot = static_cast<int64_t>(p);
                return true;
            }
        }
        return false;
    }

    // Every pair's answer for one configuration into hit (n_pairs,).
    void hits(const double* Ts, Scratch& sc, uint8_t* hit) const {
        place(Ts, sc);
        for (size_t p = 0; p < pair_a.size(); ++p) hit[p] = pair_collides(p, sc) ? 1 : 0;
    }

    // The shapes' poses W (n, 12), bounding spheres' centres c (n, 3) and boxes' centres c + 3 n (n, 3) in the
    // root frame, for link poses Ts.
    void place(const double* Ts, Scratch& sc) const {
        ++sc.gen;
        double* W = sc.W.data();
        double* c = sc.c.data();
        const int64_t n_ = n();
        for (int64_t k = 0; k < n_; ++k) {  // T_root_shape = T_root_link T_link_shape, and the sphere's centre
            const double* L = local.data() + 12 * k;
            double* w = W + 12 * k;
            if (link[k] < 0) {
                for (int e = 0; e < 12; ++e) w[e] = L[e];
            } else {
                const double* M = Ts + 16 * link[k];
                for (int i = 0; i < 3; ++i) {
                    for (int j = 0; j < 3; ++j)
                        w[3 * i + j] = M[4 * i] * L[j] + M[4 * i + 1] * L[3 + j] + M[4 * i + 2] * L[6 + j];
                    w[9 + i] = M[4 * i] * L[9] + M[4 * i + 1] * L[10] + M[4 * i + 2] * L[11] + M[4 * i + 3];
                }
            }
            const double* l = center.data() + 3 * k;
            for (int i = 0; i < 3; ++i) c[3 * k + i] = w[3 * i] * l[0] + w[3 * i + 1] * l[1] + w[3 * i + 2] * l[2] + w[9 + i];
        }
        double* bc = c + 3 * n_;  // the boxes' centres in the root frame
        for (int64_t k = 0; k < n_; ++k) {
            const double* w = W + 12 * k;
            const double* l = box.data() + 6 * k;
            for (int i = 0; i < 3; ++i) bc[3 * k + i] = w[3 * i] * l[0] + w[3 * i + 1] * l[1] + w[3 * i + 2] * l[2] + w[9 + i];
        }
    }

    // Pair p at the scratch's poses: bounding spheres, then the covers (method "spheres") or boxes and coal.
    bool pair_collides(size_t p, Scratch& sc) const {
        const double* W = sc.W.data();
        const double* c = sc.c.data();
        const double* bc = c + 3 * n();
        const int64_t i = pair_a[p], j = pair_b[p];
        const double dx = c[3 * i] - c[3 * j], dy = c[3 * i + 1] - c[3 * j + 1], dz = c[3 * i + 2] - c[3 * j + 2];
        const double reach = radius[i] + radius[j] + padding;
        if (dx * dx + dy * dy + dz * dz > reach * reach) return false;  // the spheres apart: so are the shapes
        if (boxes_apart(W + 12 * i, bc + 3 * i, box.data() + 6 * i + 3, W + 12 * j, bc + 3 * j, box.data() + 6 * j + 3,
                        padding))
            return false;
        if (spheres) return covers_touch(i, j, sc);
        coal::CollisionRequest request;
        request.security_margin = padding;
        coal::CollisionResult result;
        return coal::collide(shapes[i].get(), transform(W + 12 * i), shapes[j].get(), transform(W + 12 * j), request,
                             result) > 0;
    }

    // Shape k's cover spheres in the root frame (placed once per configuration).
    const double* placed(int64_t k, Scratch& sc) const {
        double* S = sc.S.data() + 4 * cover_start[k];
        if (sc.stamp[k] == sc.gen) return S;
        sc.stamp[k] = sc.gen;
        const double* w = sc.W.data() + 12 * k;
        const double* C = cover.data() + 4 * cover_start[k];
        for (int64_t s = 0; s < cover_start[k + 1] - cover_start[k]; ++s) {
            const double* l = C + 4 * s;
            for (int i = 0; i < 3; ++i) S[4 * s + i] = w[3 * i] * l[0] + w[3 * i + 1] * l[1] + w[3 * i + 2] * l[2] + w[9 + i];
            S[4 * s + 3] = l[3];
        }
        return S;
    }

    // How far a point p (root frame) is from solid primitive k (0 inside).
    double primitive_gap(int64_t k, const double* p, const double* W) const {
        const double* w = W + 12 * k;
        const double d0 = p[0] - w[9], d1 = p[1] - w[10], d2 = p[2] - w[11];
        double x[3];
        for (int e = 0; e < 3; ++e) x[e] = w[e] * d0 + w[3 + e] * d1 + w[6 + e] * d2;  // Rᵀ (p − t)
        const double* h = dims.data() + 3 * k;
        switch (kind[k]) {
            case 0: {
                const double a = std::max(std::fabs(x[0]) - h[0], 0.0), b = std::max(std::fabs(x[1]) - h[1], 0.0),
                             c = std::max(std::fabs(x[2]) - h[2], 0.0);
                return std::sqrt(a * a + b * b + c * c);
            }
            case 1: return std::max(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - h[0], 0.0);
            case 2: {
                const double a = std::max(std::sqrt(x[0] * x[0] + x[1] * x[1]) - h[0], 0.0),
                             b = std::max(std::fabs(x[2]) - h[1], 0.0);
                return std::sqrt(a * a + b * b);  // (not std::hypot: its care for overflow costs a call)
            }
            default: {
                const double z = x[2] - std::clamp(x[2], -h[1], h[1]);
                return std::max(std::sqrt(x[0] * x[0] + x[1] * x[1] + z * z) - h[0], 0.0);
            }
        }
    }

    // Whether shape i's cover touches shape j's (or j itself, an obstacle primitive, solid), within the padding.
    // Only the spheres of each cover that reach the other shape's bounding sphere are paired.
    bool covers_touch(int64_t i, int64_t j, Scratch& sc) const {
        const double* Si = placed(i, sc);
        const int64_t n_i = near(Si, cover_start[i + 1] - cover_start[i], j, sc, sc.near_a.data());
        if (n_i == 0) return false;
        if (link[j] < 0 && kind[j] < 4) {  // an obstacle primitive: against its solid, exactly
            for (int64_t a = 0; a < n_i; ++a) {
                const double* s = Si + 4 * sc.near_a[a];
                if (primitive_gap(j, s, sc.W.data()) <= s[3] + padding) return true;
            }
            return false;
        }
        const double* Sj = placed(j, sc);
        const int64_t n_j = near(Sj, cover_start[j + 1] - cover_start[j], i, sc, sc.near_b.data());
        for (int64_t a = 0; a < n_i; ++a) {
            const double* s = Si + 4 * sc.near_a[a];
            for (int64_t b = 0; b < n_j; ++b) {
                const double* t = Sj + 4 * sc.near_b[b];
                const double dx = s[0] - t[0], dy = s[1] - t[1], dz = s[2] - t[2], r = s[3] + t[3] + padding;
                if (dx * dx + dy * dy + dz * dz <= r * r) return true;
            }
        }
        return false;
    }

    // How many of the m placed spheres S reach shape k's bounding sphere (padded); their indices into out.
    int64_t near(const double* S, int64_t m, int64_t k, const Scratch& sc, int64_t* out) const {
        const double* ck = sc.c.data() + 3 * k;
        const double Rk = radius[k] + padding;
        int64_t count = 0;
        for (int64_t a = 0; a < m; ++a) {
            const double* s = S + 4 * a;
            const double ex = s[0] - ck[0], ey = s[1] - ck[1], ez = s[2] - ck[2], er = s[3] + Rk;
            if (ex * ex + ey * ey + ez * ez <= er * er) out[count++] = a;
        }
        return count;
    }

    // Whether two oriented boxes (rotations Ra, Rb row-major, world centres ca, cb, half extents ha, hb; box
    // a grown by pad) are apart along one of the 15 axes of the separating-axis test. The |R| terms are
    // padded by a relative epsilon, so that near-parallel edges never separate what touches: only an
    // answer of "apart" skips the exact test.
    static bool boxes_apart(const double* Ra, const double* ca, const double* ha0, const double* Rb,
                            const double* cb, const double* hb, double pad) {
        const double ha[3] = {ha0[0] + pad, ha0[1] + pad, ha0[2] + pad};
        double R[3][3], A[3][3], t[3];
        const double d[3] = {cb[0] - ca[0], cb[1] - ca[1], cb[2] - ca[2]};
        for (int i = 0; i < 3; ++i) {  // R = Raᵀ Rb (columns of a rotation matrix are its axes)
            for (int j = 0; j < 3; ++j) {
                R[i][j] = Ra[i] * Rb[j] + Ra[3 + i] * Rb[3 + j] + Ra[6 + i] * Rb[6 + j];
                A[i][j] = std::fabs(R[i][j]) + 1e-9;
            }
            t[i] = Ra[i] * d[0] + Ra[3 + i] * d[1] + Ra[6 + i] * d[2];
        }
        const double slack = 1e-9 * (1.0 + std::fabs(t[0]) + std::fabs(t[1]) + std::fabs(t[2]));
        for (int i = 0; i < 3; ++i)
            if (std::fabs(t[i]) > ha[i] + hb[0] * A[i][0] + hb[1] * A[i][1] + hb[2] * A[i][2] + slack) return true;
        for (int j = 0; j < 3; ++j)
            if (std::fabs(t[0] * R[0][j] + t[1] * R[1][j] + t[2] * R[2][j]) >
                ha[0] * A[0][j] + ha[1] * A[1][j] + ha[2] * A[2][j] + hb[j] + slack)
                return true;
        for (int i = 0; i < 3; ++i) {
            const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
            for (int j = 0; j < 3; ++j) {
                const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
                const double lhs = std::fabs(t[i2] * R[i1][j] - t[i1] * R[i2][j]);
                const double rhs = ha[i1] * A[i2][j] + ha[i2] * A[i1][j] + hb[j1] * A[i][j2] + hb[j2] * A[i][j1];
                if (lhs > rhs + slack) return true;
            }
        }
        return false;
    }

    static coal::Transform3s transform(const double* w) {
        coal::Matrix3s R;
        R << w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7], w[8];
        return coal::Transform3s(R, coal::Vec3s(w[9], w[10], w[11]));
    }

    void chunks(const double* Ts, int64_t links_given, uint8_t* out, int64_t B, int64_t c0, int64_t c1) const {
        Scratch sc(*this);
        int64_t hot = -1;
        c1 = std::min(c1, (B + CHUNK - 1) / CHUNK);
        for (int64_t k = std::max<int64_t>(c0, 0); k < c1; ++k)
            for (int64_t b = k * CHUNK; b < std::min(B, (k + 1) * CHUNK); ++b)
                out[b] = collides(Ts + b * 16 * links_given, sc, hot) ? 1 : 0;
    }

    void hit_chunks(const double* Ts, int64_t links_given, uint8_t* hit, int64_t B, int64_t c0, int64_t c1) const {
        Scratch sc(*this);
        const int64_t P = static_cast<int64_t>(pair_a.size());
        c1 = std::min(c1, (B + CHUNK - 1) / CHUNK);
        for (int64_t k = std::max<int64_t>(c0, 0); k < c1; ++k)
            for (int64_t b = k * CHUNK; b < std::min(B, (k + 1) * CHUNK); ++b)
                hits(Ts + b * 16 * links_given, sc, hit + b * P);
    }
};

bool fits_links(const Model& m, const Poses& Ts) {
    return static_cast<int64_t>(Ts.shape(1)) >= m.n_links && Ts.shape(2) == 4 && Ts.shape(3) == 4;
}

bool fits(const Model& m, const Poses& Ts, const Flags& out) { return fits_links(m, Ts) && out.shape(0) == Ts.shape(0); }

// Chunks of the batch Ts claimed from `state` (GIL released) until none is left: run(Ts, n_links, B, c0, c1).
template <class Run>
int64_t claimed(const Poses& Ts, State& state, Run run) {
    if (state.shape(0) < kt::STATE_SIZE) return kt::BAD_SHAPE;
    const double* Tp = Ts.data();
    const int64_t B = static_cast<int64_t>(Ts.shape(0)), L = static_cast<int64_t>(Ts.shape(1));
    int64_t* st = state.data();
    nb::gil_scoped_release release;
    return kt::claim_chunks(st, [&](int64_t c0, int64_t c1) {
        run(Tp, L, B, c0, c1);
        return static_cast<int64_t>(0);
    });
}

}  // namespace

NB_MODULE(_collide, m) {
    m.doc() = "kinetree's batched collision checks: coal's narrow phase behind bounding spheres (kinetree.collision).";
    m.attr("CHUNK") = CHUNK;
    nb::class_<Model>(m, "Model")
        .def(nb::init<>())
        .def("add_primitive",
             [](Model& s, int64_t kind, double a, double b, double c, int64_t on, const Rows3& T, const Rows3& center,
                double r) {
                 std::shared_ptr<coal::CollisionGeometry> g;
                 double bx[6] = {0, 0, 0, 0, 0, 0};
                 if (!(a > 0) || (kind != 1 && !(b > 0)) || (kind == 0 && !(c > 0)))
                     throw std::invalid_argument("add_primitive: sizes must be positive");
                 switch (kind) {
                     case 0: g = std::make_shared<coal::Box>(a, b, c), bx[3] = a / 2, bx[4] = b / 2, bx[5] = c / 2; break;
                     case 1: g = std::make_shared<coal::Sphere>(a), bx[3] = bx[4] = bx[5] = a; break;
                     case 2: g = std::make_shared<coal::Cylinder>(a, b), bx[3] = bx[4] = a, bx[5] = b / 2; break;
                     case 3: g = std::make_shared<coal::Capsule>(a, b), bx[3] = bx[4] = a, bx[5] = b / 2 + a; break;
                     default: throw std::invalid_argument("add_primitive: kind 0 box, 1 sphere, 2 cylinder, 3 capsule");
                 }
                 const double d[3] = {kind == 0 ? a / 2 : a, kind == 0 ? b / 2 : b / 2, kind == 0 ? c / 2 : 0.0};
                 s.add(g, on, T, center, r, bx, static_cast<int>(kind), d);
             },
             "kind"_a, "a"_a, "b"_a, "c"_a, "link"_a, "T"_a.noconvert(), "center"_a.noconvert(), "radius"_a,
             "A box (a, b, c sides), sphere (a radius), cylinder or capsule (a radius, b length) on link (−1: the "
             "root frame) at T (4, 4) in it, its bounding sphere at center (1, 3) in its frame, of radius.")
        .def("add_mesh",
             [](Model& s, const Rows3& vertices, const Faces& faces, int64_t on, const Rows3& T, const Rows3& center,
                double r) {
                 const size_t nv = vertices.shape(0), nf = faces.shape(0);
                 if (vertices.shape(1) != 3 || faces.shape(1) != 3 || center.shape(0) != 1 || center.shape(1) != 3)
                     throw std::invalid_argument("add_mesh: vertices (n, 3), faces (m, 3), center (1, 3)");
                 std::vector<coal::Vec3s> pts(nv);
                 double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
                 for (size_t k = 0; k < nv; ++k) {
                     pts[k] = coal::Vec3s(vertices(k, 0), vertices(k, 1), vertices(k, 2));
                     for (int e = 0; e < 3; ++e) lo[e] = std::min(lo[e], vertices(k, e)), hi[e] = std::max(hi[e], vertices(k, e));
                 }
                 if (nv == 0) throw std::invalid_argument("add_mesh: a mesh without vertices");
                 double bx[6];
                 for (int e = 0; e < 3; ++e) bx[e] = (lo[e] + hi[e]) / 2, bx[3 + e] = (hi[e] - lo[e]) / 2;
                 std::vector<coal::Triangle> tris(nf);
                 for (size_t k = 0; k < nf; ++k) {
                     for (int e = 0; e < 3; ++e)
                         if (faces(k, e) < 0 || static_cast<size_t>(faces(k, e)) >= nv)
                             throw std::invalid_argument("add_mesh: a face indexes no vertex");
                     tris[k].set(static_cast<coal::Triangle::index_type>(faces(k, 0)),
                                 static_cast<coal::Triangle::index_type>(faces(k, 1)),
                                 static_cast<coal::Triangle::index_type>(faces(k, 2)));
                 }
                 auto model = std::make_shared<coal::BVHModel<coal::OBBRSS>>();
                 model->beginModel(static_cast<unsigned int>(nf), static_cast<unsigned int>(nv));
                 model->addSubModel(pts, tris);
                 model->endModel();
                 const double d[3] = {0.0, 0.0, 0.0};
                 s.add(model, on, T, center, r, bx, 4, d);
             },
             "vertices"_a.noconvert(), "faces"_a.noconvert(), "link"_a, "T"_a.noconvert(), "center"_a.noconvert(),
             "radius"_a)
        .def("set_pairs",
             [](Model& s, const Pairs& pairs, double padding) {
                 if (pairs.shape(1) != 2 || !(padding >= 0.0) || !std::isfinite(padding))
                     throw std::invalid_argument("set_pairs: pairs (P, 2) and a finite padding ≥ 0");
                 s.pair_a.clear(), s.pair_b.clear();
                 for (size_t p = 0; p < pairs.shape(0); ++p) {
                     const int64_t i = pairs(p, 0), j = pairs(p, 1);
                     if (i < 0 || j < 0 || i >= s.n() || j >= s.n() || i == j)
                         throw std::invalid_argument("set_pairs: a pair names no shape");
                     s.pair_a.push_back(i), s.pair_b.push_back(j);
                 }
                 s.padding = padding;
             },
             "pairs"_a.noconvert(), "padding"_a)
        .def("set_cover",
             [](Model& s, int64_t k, const Rows3& rows) {
                 if (k < 0 || k >= s.n() || rows.shape(1) != 4)
                     throw std::invalid_argument("set_cover: a shape index and rows (m, 4) of x, y, z, r");
                 for (size_t a = 0; a < rows.shape(0); ++a)
                     for (int e = 0; e < 4; ++e)
                         if (!std::isfinite(rows(a, e)) || (e == 3 && !(rows(a, e) >= 0)))
                             throw std::invalid_argument("set_cover: finite centres and radii ≥ 0");
                 s.set_cover(k, rows.data(), static_cast<int64_t>(rows.shape(0)));
             },
             "k"_a, "rows"_a.noconvert(), "Shape k's sphere cover, rows (m, 4): x, y, z, r in its frame.")
        .def_prop_rw("spheres", [](const Model& s) { return s.spheres; }, [](Model& s, bool v) { s.spheres = v; },
                     "Method \"spheres\": a pair collides when the covers touch (obstacle primitives exactly).")
        .def_prop_ro("n_shapes", &Model::n)
        .def("check_range",
             [](const Model& s, const Poses& Ts, Flags& out, int64_t c0, int64_t c1) {
                 if (!fits(s, Ts, out)) return static_cast<int64_t>(kt::BAD_SHAPE);
                 const double* Tp = Ts.data();
                 uint8_t* o = out.data();
                 const int64_t B = static_cast<int64_t>(Ts.shape(0)), L = static_cast<int64_t>(Ts.shape(1));
                 nb::gil_scoped_release release;
                 s.chunks(Tp, L, o, B, c0, c1);
                 return static_cast<int64_t>(kt::OK);
             },
             "Ts"_a.noconvert(), "out"_a.noconvert(), "c0"_a, "c1"_a,
             "Configurations of chunks c0 … c1 − 1 (CHUNK each): out[b] = 1 when the links at Ts[b] collide.")
        .def("check_claim",
             [](const Model& s, const Poses& Ts, Flags& out, State& state) {
                 if (!fits(s, Ts, out)) return static_cast<int64_t>(kt::BAD_SHAPE);
                 uint8_t* o = out.data();
                 return claimed(Ts, state, [&](const double* Tp, int64_t L, int64_t B, int64_t c0, int64_t c1) {
                     s.chunks(Tp, L, o, B, c0, c1);
                 });
             },
             "Ts"_a.noconvert(), "out"_a.noconvert(), "state"_a.noconvert(),
             "Chunks claimed from the shared state until none is left.")
        .def("hits_claim",
             [](const Model& s, const Poses& Ts, Hits& hit, State& state) {
                 if (!fits_links(s, Ts) || hit.shape(0) != Ts.shape(0) || hit.shape(1) != s.pair_a.size())
                     return static_cast<int64_t>(kt::BAD_SHAPE);
                 uint8_t* h = hit.data();
                 return claimed(Ts, state, [&](const double* Tp, int64_t L, int64_t B, int64_t c0, int64_t c1) {
                     s.hit_chunks(Tp, L, h, B, c0, c1);
                 });
             },
             "Ts"_a.noconvert(), "hit"_a.noconvert(), "state"_a.noconvert(),
             "Every pair's answer, hit (B, n_pairs): 1 where the pair collides; chunks claimed as check_claim's.");
}
