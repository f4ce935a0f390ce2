// Delaunay triangulation and point location against independent references: brute-force scans of every cell and
// of every hull facet (computed here from the finite cells), weights reconstructing the query, exact 128-bit
// empty-sphere checks on integer inputs, and verify() on every input.
#include <loco/core/rng.hpp>
#include <loco/geometry/triangulation.hpp>
#include <support/test_support.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <new>
#include <vector>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LOCO_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define LOCO_TEST_ASAN 1
#endif

#include "support/alloc_counter.hpp"  // counting global operator new (this file is its own executable)

namespace {

using namespace loco::geometry;
using V3 = std::array<double, 3>;

__extension__ typedef __int128 i128;

V3 sub(const V3& a, const V3& b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
    return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
double norm(const V3& a) { return std::sqrt(dot(a, a)); }

// Independent closest point on a segment / triangle (projection + edge fallback, not Voronoi regions).
double dist_segment(const V3& q, const V3& a, const V3& b) {
    const V3 ab = sub(b, a);
    double t = dot(sub(q, a), ab) / dot(ab, ab);
    t = std::min(1.0, std::max(0.0, t));
    const V3 x{{a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]}};
    return norm(sub(q, x));
}
double dist_triangle(const V3& q, const V3& a, const V3& b, const V3& c) {
    const V3 n = cross(sub(b, a), sub(c, a));
    const double nn = dot(n, n);
    const double h = dot(sub(q, a), n) / nn;
    const V3 x{{q[0] - h * n[0], q[1] - h * n[1], q[2] - h * n[2]}};
    const double s0 = dot(cross(sub(b, a), sub(x, a)), n), s1 = dot(cross(sub(c, b), sub(x, b)), n),
                 s2 = dot(cross(sub(a, c), sub(x, c)), n);
    if (s0 >= 0 && s1 >= 0 && s2 >= 0) return std::fabs(h) * std::sqrt(nn);
    return std::min({dist_segment(q, a, b), dist_segment(q, b, c), dist_segment(q, c, a)});
}

// Rounds through a volatile: GCC 12 at -O1/-O2 was seen to drop the double -> float -> double round trip of a
// vectorized pair of coordinates in this file, which made the test compare against unrounded values.
template <class Scalar>
std::array<Scalar, 3> round_to(const V3& q) {
    std::array<Scalar, 3> r{};
    for (std::size_t k = 0; k < 3; ++k) {
        volatile Scalar t = static_cast<Scalar>(q[k]);
        r[k] = t;
    }
    return r;
}

template <class Scalar>
std::vector<std::array<Scalar, 3>> to_scalar(const std::vector<V3>& p) {
    std::vector<std::array<Scalar, 3>> r(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t k = 0; k < 3; ++k) r[i][k] = static_cast<Scalar>(p[i][k]);
    return r;
}

// Points as the triangulation sees them (after promotion to double).
template <class Scalar>
std::vector<V3> as_double(const std::vector<std::array<Scalar, 3>>& p) {
    std::vector<V3> r(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t k = 0; k < 3; ++k) r[i][k] = static_cast<double>(p[i][k]);
    return r;
}

struct check_options {
    int queries = 300;
    bool brute_delaunay = false;  // O(cells * n) empty-sphere scan with the library's exact insphere
    bool brute_hull = true;       // hull facets from the finite cells, nearest-point check for clamped queries
    std::uint64_t seed = 1;
};

// Exhaustive checks of a 3D triangulation against brute force.
template <class Scalar>
void check_3d(const triangulation<Scalar>& tri, const std::vector<V3>& pts, const check_options& co) {
    REQUIRE(tri.dimension() == 3);
    const auto vr = tri.verify();
    INFO(vr.err().to_string());
    REQUIRE(vr.ok());
    const std::size_t nc = tri.cell_count();
    // Hull facets, computed independently: facets of finite cells that appear only once.
    std::map<std::array<int, 3>, int> facet_count;
    std::vector<std::array<int, 3>> oriented_facets;
    for (std::size_t c = 0; c < (co.brute_hull ? nc : 0); ++c) {
        const auto v = tri.cell_vertices(c);
        REQUIRE(orient3d(pts[std::size_t(v[0])].data(), pts[std::size_t(v[1])].data(), pts[std::size_t(v[2])].data(),
                         pts[std::size_t(v[3])].data()) > 0);
        for (int i = 0; i < 4; ++i) {
            std::array<int, 3> f{};
            for (int k = 0, m = 0; k < 4; ++k)
                if (k != i) f[std::size_t(m++)] = v[std::size_t(k)];
            std::sort(f.begin(), f.end());
            ++facet_count[f];
        }
    }
    std::vector<std::array<int, 3>> hull;
    for (const auto& fc : facet_count) {
        REQUIRE(fc.second <= 2);
        if (fc.second == 1) hull.push_back(fc.first);
    }
    if (co.brute_hull) CHECK(hull.size() == tri.hull_facet_count());
    if (co.brute_delaunay) {
        for (std::size_t c = 0; c < nc; ++c) {
            const auto v = tri.cell_vertices(c);
            for (std::size_t p = 0; p < pts.size(); ++p) {
                const int r = insphere(pts[std::size_t(v[0])].data(), pts[std::size_t(v[1])].data(),
                                       pts[std::size_t(v[2])].data(), pts[std::size_t(v[3])].data(), pts[p].data());
                if (r > 0) FAIL("point " << p << " strictly inside the circumsphere of cell " << c);
            }
        }
    }
    // Queries: random in the enlarged bounding box, plus input points, plus midpoints of input pairs.
    V3 lo = pts[0], hi = pts[0];
    for (const auto& p : pts)
        for (std::size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    const double diag = norm(sub(hi, lo));
    const double tol = std::is_same<Scalar, float>::value ? 1e-5 * (diag + norm(hi)) : 1e-12 * (diag + norm(hi));
    loco::splitmix64 rng(co.seed);
    int hint = -1, inside_count = 0, clamped_count = 0;
    for (int t = 0; t < co.queries; ++t) {
        V3 q;
        const int kind = t % 3;
        if (kind == 0) {
            for (std::size_t k = 0; k < 3; ++k) q[k] = lo[k] - 0.2 * (hi[k] - lo[k]) + 1.4 * (hi[k] - lo[k]) * rng.uniform01();
        } else if (kind == 1) {
            q = pts[rng.below(pts.size())];
        } else {
            const V3& a = pts[rng.below(pts.size())];
            const V3& b = pts[rng.below(pts.size())];
            for (std::size_t k = 0; k < 3; ++k) q[k] = 0.5 * (a[k] + b[k]);
        }
        const std::array<Scalar, 3> qs = round_to<Scalar>(q);
        for (std::size_t k = 0; k < 3; ++k) q[k] = static_cast<double>(qs[k]);
        const auto loc = tri.locate(qs, (t & 1) ? hint : -1);
        const auto cold = tri.locate(qs, -1);
        hint = loc.cell;
        REQUIRE(loc.status != locate_status::rejected);
        REQUIRE(loc.cell >= 0);
        REQUIRE(static_cast<std::size_t>(loc.cell) < nc);
        CHECK(loc.vertices == tri.cell_vertices(std::size_t(loc.cell)));
        // weights in [0, 1], sum 1, reconstruct `point`
        double wsum = 0;
        V3 rec{{0, 0, 0}};
        for (std::size_t i = 0; i < 4; ++i) {
            const double w = static_cast<double>(loc.weights[i]);
            REQUIRE(w >= 0.0);
            REQUIRE(w <= 1.0);
            wsum += w;
            for (std::size_t k = 0; k < 3; ++k) rec[k] += w * pts[std::size_t(loc.vertices[i])][k];
        }
        CHECK(std::fabs(wsum - 1.0) < (std::is_same<Scalar, float>::value ? 1e-6 : 1e-14));
        V3 point{{double(loc.point[0]), double(loc.point[1]), double(loc.point[2])}};
        INFO("status " << int(loc.status) << " q " << q[0] << " " << q[1] << " " << q[2] << " point " << point[0] << " "
                       << point[1] << " " << point[2] << " w " << loc.weights[0] << " " << loc.weights[1] << " "
                       << loc.weights[2] << " " << loc.weights[3]);
        REQUIRE(norm(sub(rec, point)) <= tol);
        // brute force: is q in some cell?
        bool in_some = false;
        for (std::size_t c = 0; c < nc && !in_some; ++c) {
            const auto v = tri.cell_vertices(c);
            const double* P[4] = {pts[std::size_t(v[0])].data(), pts[std::size_t(v[1])].data(),
                                  pts[std::size_t(v[2])].data(), pts[std::size_t(v[3])].data()};
            bool in = true;
            for (int i = 0; i < 4 && in; ++i) {
                const double* Q[4] = {P[0], P[1], P[2], P[3]};
                Q[i] = q.data();
                in = orient3d(Q[0], Q[1], Q[2], Q[3]) >= 0;
            }
            in_some = in;
        }
        if (in_some) {
            ++inside_count;
            REQUIRE(loc.status == locate_status::inside);
            if (point != q)
                MESSAGE(std::setprecision(17) << "q " << q[0] << " " << q[1] << " " << q[2] << " point " << point[0] << " " << point[1] << " "
                             << point[2] << " kind " << kind << " t " << t << " sizeof " << sizeof(Scalar) << " qs0 " << double(qs[0]));
            CHECK(point == q);
            // the located cell contains q (exactly)
            const auto v = loc.vertices;
            for (int i = 0; i < 4; ++i) {
                const double* Q[4] = {pts[std::size_t(v[0])].data(), pts[std::size_t(v[1])].data(),
                                      pts[std::size_t(v[2])].data(), pts[std::size_t(v[3])].data()};
                Q[i] = q.data();
                REQUIRE(orient3d(Q[0], Q[1], Q[2], Q[3]) >= 0);
            }
        } else {
            ++clamped_count;
            REQUIRE(loc.status == locate_status::clamped);
            if (!co.brute_hull) continue;
            double best = 1e300;
            for (const auto& f : hull)
                best = std::min(best, dist_triangle(q, pts[std::size_t(f[0])], pts[std::size_t(f[1])], pts[std::size_t(f[2])]));
            const double d = norm(sub(q, point));
            INFO("query " << q[0] << " " << q[1] << " " << q[2] << " brute " << best << " got " << d);
            REQUIRE(std::fabs(d - best) <= tol + 1e-9 * best);
        }
        // hinted and cold answers agree on status and point
        CHECK(cold.status == loc.status);
        V3 cp{{double(cold.point[0]), double(cold.point[1]), double(cold.point[2])}};
        CHECK(norm(sub(cp, point)) <= tol);
    }
    MESSAGE("queries: " << inside_count << " inside, " << clamped_count << " clamped");
}

template <class Scalar>
triangulation<Scalar> build_ok(const std::vector<V3>& p) {
    const auto ps = to_scalar<Scalar>(p);
    auto r = triangulation<Scalar>::build(loco::span<const std::array<Scalar, 3>>(ps.data(), ps.size()));
    INFO(r.err().to_string());
    REQUIRE(r.ok());
    return std::move(r).value();
}

std::vector<V3> random_cube(std::size_t n, std::uint64_t seed) {
    loco::splitmix64 rng(seed);
    std::vector<V3> p(n);
    for (auto& x : p) x = {{rng.uniform01(), rng.uniform01(), rng.uniform01()}};
    return p;
}

// A motion library's control space (v, omega, v_lateral): 68 samples.
std::vector<V3> library_shaped(double noise, std::uint64_t seed) {
    std::vector<V3> p;
    const double speeds[3] = {0.5, 1.0, 1.5};
    for (double w : {0.5, 1.0, 1.5}) p.push_back({{0, w, 0}}), p.push_back({{0, -w, 0}});  // radius 0: turn on the spot
    for (double r : {1.0, 2.0, 3.0})
        for (double v : speeds) p.push_back({{v, v / r, 0}}), p.push_back({{v, -v / r, 0}});  // curves
    for (double v : speeds) p.push_back({{v, 0, 0}});                                          // radius infinity
    for (int k = 1; k <= 11; ++k)                                                              // holonomic, omega = 0
        for (double v : speeds) p.push_back({{v, 0, v * std::sin(k * 3.14159265358979323846 / 12)}});
    for (double v : {2.5, 3.0, 3.5}) p.push_back({{v, 0, 0}});  // running
    p.push_back({{3.0, 1.0, 0}});
    p.push_back({{3.0, -1.0, 0}});
    p.push_back({{2.5, 0, 0.5}});
    p.push_back({{2.5, 0, -0.5}});
    p.push_back({{0, 0, 0}});  // rest
    if (noise > 0) {
        loco::splitmix64 rng(seed);
        for (auto& x : p)
            for (auto& c : x) c *= 1.0 + noise * (2 * rng.uniform01() - 1);
    }
    return p;
}

}  // namespace

TEST_CASE_TEMPLATE("triangulation: random points in a cube", Scalar, float, double) {
    const auto seed = loco_test::logged_seed(42, "random cube");
    for (std::size_t n : {4u, 5u, 20u, 300u}) {
        CAPTURE(n);
        const auto ps = to_scalar<Scalar>(random_cube(n, seed + n));
        const auto pts = as_double(ps);
        const auto tri = build_ok<Scalar>(pts);
        CHECK(tri.point_count() == n);
        check_options co;
        co.brute_delaunay = true;
        co.seed = seed;
        check_3d(tri, pts, co);
    }
}

// The 3D walk stops at a cell through a one-branch test when all four orientations there are certainly positive
// (walk.hpp), before the per-facet sorting. Checked against exact arithmetic: the cell contains the query (exact
// orientations), the weights are within the walk's 1.25e-13 of the exact ones; and since a cell's orientations depend
// only on the cell and the query, locating again from the answer cell (frames off, so that the walk answers) gives
// the same cell and bit-identical weights, in 0 steps, whatever path the first walk took.
TEST_CASE("triangulation: the walk's one-branch stop answers as the per-facet sorting") {
    const auto seed = loco_test::logged_seed(17, "early stop");
    const auto pts = random_cube(2000, seed);
    triangulation<double>::options opt;
    opt.cell_frames = false;
    auto r = triangulation<double>::build(loco::span<const V3>(pts.data(), pts.size()), opt);
    REQUIRE(r.ok());
    const auto& tri = *r;
    loco::splitmix64 rng(seed);
    int early = 0;
    for (int t = 0; t < 3000; ++t) {
        const V3 q{{0.05 + 0.9 * rng.uniform01(), 0.05 + 0.9 * rng.uniform01(), 0.05 + 0.9 * rng.uniform01()}};
        const auto walked = tri.locate(q, -1);
        REQUIRE(walked.status == locate_status::inside);
        const auto again = tri.locate(q, walked.cell);
        CAPTURE(t);
        CHECK(again.status == walked.status);
        CHECK(again.cell == walked.cell);
        CHECK(again.vertices == walked.vertices);
        CHECK(again.weights == walked.weights);
        CHECK(again.point == walked.point);
        CHECK(again.steps == 0);
        early += walked.steps > 0;
        // exact orientations of the cell with vertex i replaced by q (orient_accurate's argument order)
        double o[4], sum = 0;
        for (int i = 0; i < 4; ++i) {
            const double* p[4];
            for (int k = 0; k < 4; ++k)
                p[k] = k == i ? q.data() : pts[static_cast<std::size_t>(walked.vertices[static_cast<std::size_t>(k)])].data();
            o[i] = loco::geometry::detail::orient3d_exact_value_shewchuk(p[1], p[0], p[2], p[3]);
            CHECK(loco::geometry::detail::orient3d_exact_shewchuk(p[1], p[0], p[2], p[3]) >= 0);
            sum += o[i];
        }
        for (std::size_t i = 0; i < 4; ++i) CHECK(std::fabs(walked.weights[i] - o[i] / sum) <= 1.25e-13);
    }
    CHECK(early > 1000);  // most cold walks took steps: the second location really is a different path
}

TEST_CASE("triangulation: large random sets build fast and verify") {
#if defined(LOCO_TEST_ASAN)
    const std::size_t n = 10000;
    MESSAGE("sanitizer build: n reduced to 10000");
#else
    const std::size_t n = 100000;
#endif
    const auto pts = random_cube(n, loco_test::logged_seed(7, "large random"));
    const auto t0 = std::chrono::steady_clock::now();
    const auto tri = build_ok<double>(pts);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    MESSAGE("n = " << n << ": build " << secs << " s, " << tri.cell_count() << " cells");
    check_options co;
    co.queries = 12;
    co.brute_hull = false;
    check_3d(tri, pts, co);
    // expected number of tetrahedra of a random Delaunay triangulation: about 6.77 n
    CHECK(double(tri.cell_count()) > 6.0 * double(n));
    CHECK(double(tri.cell_count()) < 7.0 * double(n));
}

TEST_CASE_TEMPLATE("triangulation: 10x10x10 integer grid (cospherical everywhere), exact 128-bit empty spheres", Scalar,
                   float, double) {
    std::vector<V3> pts;
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j)
            for (int k = 0; k < 10; ++k) pts.push_back({{double(i), double(j), double(k)}});
    const auto tri = build_ok<Scalar>(pts);
    check_options co;
    check_3d(tri, pts, co);
    // exact empty-sphere check in integer arithmetic, independent of the library's predicates
    long violations = 0;
    double vol = 0;
    for (std::size_t c = 0; c < tri.cell_count(); ++c) {
        const auto v = tri.cell_vertices(c);
        i128 m[4][4];
        const V3& e0 = pts[std::size_t(v[0])];
        const V3 u = sub(pts[std::size_t(v[1])], e0), w = sub(pts[std::size_t(v[2])], e0), x = sub(pts[std::size_t(v[3])], e0);
        vol += dot(u, cross(w, x)) / 6;
        for (std::size_t p = 0; p < pts.size(); ++p) {
            for (std::size_t r = 0; r < 4; ++r) {
                const V3& a = pts[std::size_t(v[r])];
                const i128 dx = i128(a[0] - pts[p][0]), dy = i128(a[1] - pts[p][1]), dz = i128(a[2] - pts[p][2]);
                m[r][0] = dx, m[r][1] = dy, m[r][2] = dz, m[r][3] = dx * dx + dy * dy + dz * dz;
            }
            auto d3 = [&](int r0, int r1, int r2) {
                return m[r0][0] * (m[r1][1] * m[r2][2] - m[r1][2] * m[r2][1]) -
                       m[r0][1] * (m[r1][0] * m[r2][2] - m[r1][2] * m[r2][0]) +
                       m[r0][2] * (m[r1][0] * m[r2][1] - m[r1][1] * m[r2][0]);
            };
            const i128 det = -m[0][3] * d3(1, 2, 3) + m[1][3] * d3(0, 2, 3) - m[2][3] * d3(0, 1, 3) + m[3][3] * d3(0, 1, 2);
            if (det < 0) ++violations;  // det < 0: strictly inside for a positively oriented cell
        }
    }
    CHECK(violations == 0);
    CHECK(vol == doctest::Approx(729.0));  // the cells tile the 9x9x9 cube exactly
    for (std::size_t c = 0; c < tri.cell_count(); ++c) {
        const auto v = tri.cell_vertices(c);
        const V3& a = pts[std::size_t(v[0])];
        CHECK(dot(sub(pts[std::size_t(v[1])], a), cross(sub(pts[std::size_t(v[2])], a), sub(pts[std::size_t(v[3])], a))) > 0);
    }
}

TEST_CASE("triangulation: integer points exactly on a sphere, with and without the centre") {
    std::vector<V3> pts;
    const int r2 = 169;
    for (int x = -13; x <= 13; ++x)
        for (int y = -13; y <= 13; ++y)
            for (int z = -13; z <= 13; ++z)
                if (x * x + y * y + z * z == r2) pts.push_back({{double(x), double(y), double(z)}});
    MESSAGE(pts.size() << " integer points on the sphere of radius 13");
    check_options co;
    co.brute_delaunay = true;
    check_3d(build_ok<double>(pts), pts, co);
    pts.push_back({{0, 0, 0}});
    check_3d(build_ok<double>(pts), pts, co);
}

TEST_CASE_TEMPLATE("triangulation: Fibonacci points on the unit sphere", Scalar, float, double) {
    std::vector<V3> pts;
    const int n = std::is_same<Scalar, float>::value ? 400 : 150;  // double: every test needs the exact stages
    const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z);
        pts.push_back({{r * std::cos(golden * i), r * std::sin(golden * i), z}});
    }
    const auto ps = to_scalar<Scalar>(pts);
    check_options co;
    co.brute_delaunay = true;
    check_3d(build_ok<Scalar>(as_double(ps)), as_double(ps), co);
}

TEST_CASE("triangulation: huge offsets (1e6 + small jitter)") {
    loco::splitmix64 rng(loco_test::logged_seed(99, "huge offsets"));
    std::vector<V3> pts(500);
    for (auto& p : pts) p = {{1e6 + 1e-3 * rng.uniform01(), 1e6 + 1e-3 * rng.uniform01(), 1e6 + 1e-3 * rng.uniform01()}};
    check_options co;
    co.brute_delaunay = true;
    check_3d(build_ok<double>(pts), pts, co);
}

TEST_CASE_TEMPLATE("triangulation: library-shaped control space, exact and with 1% noise", Scalar, float, double) {
    for (double noise : {0.0, 0.01}) {
        CAPTURE(noise);
        const auto ps = to_scalar<Scalar>(library_shaped(noise, 5));
        const auto pts = as_double(ps);
        REQUIRE(pts.size() == 68);
        const auto tri = build_ok<Scalar>(pts);
        check_options co;
        co.brute_delaunay = true;
        co.queries = 600;
        check_3d(tri, pts, co);
    }
}

TEST_CASE_TEMPLATE("triangulation: coplanar points → 2D in the plane, off-plane queries projected", Scalar, float, double) {
    loco::splitmix64 rng(loco_test::logged_seed(3, "coplanar"));
    for (int tilted = 0; tilted < 2; ++tilted) {
        CAPTURE(tilted);
        std::vector<V3> pts;
        for (int i = 0; i < 150; ++i) {
            const double y = double(static_cast<int>(rng.below(41)) - 20), z = double(static_cast<int>(rng.below(41)) - 20);
            if (tilted) pts.push_back({{60 - 2 * y - 3 * z, y, z}});  // exactly on x + 2y + 3z = 60
            else pts.push_back({{y, z, 0.25}});                        // the plane z = 0.25
        }
        const auto tri = build_ok<Scalar>(pts);
        REQUIRE(tri.dimension() == 2);
        const auto vr = tri.verify();
        INFO(vr.err().to_string());
        REQUIRE(vr.ok());
        V3 n = tilted ? V3{{1, 2, 3}} : V3{{0, 0, 1}};
        const double nn = norm(n);
        for (auto& c : n) c /= nn;
        const double tol = std::is_same<Scalar, float>::value ? 1e-4 * 60 : 1e-11 * 60;
        for (int t = 0; t < 200; ++t) {
            // a convex combination of three input points (inside the hull), pushed off the plane for odd t
            const V3& a = pts[rng.below(pts.size())];
            const V3& b = pts[rng.below(pts.size())];
            const V3& c = pts[rng.below(pts.size())];
            double u = rng.uniform01(), v = rng.uniform01();
            if (u + v > 1) u = 1 - u, v = 1 - v;
            V3 q;
            for (std::size_t k = 0; k < 3; ++k) q[k] = a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]);
            const double off = (t & 1) ? 3.0 : 0.0;
            for (std::size_t k = 0; k < 3; ++k) q[k] += off * n[k];
            const std::array<Scalar, 3> qs = round_to<Scalar>(q);
            const auto loc = tri.locate(qs);
            REQUIRE(loc.status != locate_status::rejected);
            CHECK(loc.vertices[3] == -1);
            CHECK(loc.weights[3] == Scalar(0));
            V3 rec{{0, 0, 0}};
            double ws = 0;
            for (std::size_t i = 0; i < 3; ++i) {
                REQUIRE(loc.weights[i] >= Scalar(0));
                ws += double(loc.weights[i]);
                for (std::size_t k = 0; k < 3; ++k) rec[k] += double(loc.weights[i]) * pts[std::size_t(loc.vertices[i])][k];
            }
            CHECK(ws == doctest::Approx(1.0).epsilon(1e-6));
            V3 expect = q;
            for (std::size_t k = 0; k < 3; ++k) expect[k] -= off * n[k];  // the projection onto the plane
            CHECK(norm(sub(rec, expect)) <= tol);
            if (off > 0) CHECK(loc.status == locate_status::clamped);
            if (off == 0 && !tilted && std::is_same<Scalar, double>::value) CHECK(loc.status == locate_status::inside);
        }
        // outside the hull in the plane: nearest point of the polygon (brute force over hull edges)
        std::map<std::pair<int, int>, int> ec;
        for (std::size_t c = 0; c < tri.cell_count(); ++c) {
            const auto v = tri.cell_vertices(c);
            for (int i = 0; i < 3; ++i) {
                const int a = v[std::size_t(i)], b = v[std::size_t((i + 1) % 3)];
                ++ec[{std::min(a, b), std::max(a, b)}];
            }
        }
        for (int t = 0; t < 100; ++t) {
            V3 q = pts[rng.below(pts.size())];
            const V3 dir = tilted ? V3{{-2, 1, 0}} : V3{{1, 0, 0}};
            const double s = 200 * (rng.uniform01() - 0.5);
            for (std::size_t k = 0; k < 3; ++k) q[k] += s * dir[k];
            const std::array<Scalar, 3> qs = round_to<Scalar>(q);
            for (std::size_t k = 0; k < 3; ++k) q[k] = double(qs[k]);
            const auto loc = tri.locate(qs);
            double best = 1e300;
            for (const auto& e : ec)
                if (e.second == 1) best = std::min(best, dist_segment(q, pts[std::size_t(e.first.first)], pts[std::size_t(e.first.second)]));
            bool inside_any = false;
            for (std::size_t c = 0; c < tri.cell_count() && !inside_any; ++c) {
                const auto v = tri.cell_vertices(c);
                inside_any = dist_triangle(q, pts[std::size_t(v[0])], pts[std::size_t(v[1])], pts[std::size_t(v[2])]) <= tol;
            }
            const V3 point{{double(loc.point[0]), double(loc.point[1]), double(loc.point[2])}};
            if (!inside_any) {
                CHECK(loc.status == locate_status::clamped);
                CHECK(norm(sub(q, point)) == doctest::Approx(best).epsilon(1e-5));
            }
        }
    }
}

TEST_CASE_TEMPLATE("triangulation: collinear points → 1D segments", Scalar, float, double) {
    for (int aligned = 0; aligned < 2; ++aligned) {
        std::vector<V3> pts;
        loco::splitmix64 rng(11);
        for (int i = 0; i < 50; ++i) {
            const double t = double(static_cast<int>(rng.below(1000)));
            pts.push_back(aligned ? V3{{t, 2, -1}} : V3{{t, 2 * t, -t}});
        }
        const auto tri = build_ok<Scalar>(pts);
        REQUIRE(tri.dimension() == 1);
        REQUIRE(tri.verify().ok());
        CHECK(tri.cell_count() == tri.vertex_count() - 1);
        // cells are consecutive along the line, positively oriented (increasing t)
        double total = 0;
        for (std::size_t c = 0; c < tri.cell_count(); ++c) {
            const auto v = tri.cell_vertices(c);
            CHECK(v[2] == -1);
            const double l = pts[std::size_t(v[1])][0] - pts[std::size_t(v[0])][0];
            CHECK(l > 0);
            total += l;
        }
        double tmin = 1e9, tmax = -1e9;
        for (const auto& p : pts) tmin = std::min(tmin, p[0]), tmax = std::max(tmax, p[0]);
        CHECK(total == tmax - tmin);
        const V3 d = aligned ? V3{{1, 0, 0}} : V3{{1, 2, -1}};
        for (double t : {tmin + 0.5, (tmin + tmax) / 2 + 0.25, tmax - 0.125}) {
            const V3 q = aligned ? V3{{t, 2, -1}} : V3{{t, 2 * t, -t}};
            const auto loc = tri.locate({{Scalar(q[0]), Scalar(q[1]), Scalar(q[2])}});
            if (aligned) CHECK(loc.status == locate_status::inside);
            const double rec = double(loc.weights[0]) * pts[std::size_t(loc.vertices[0])][0] +
                               double(loc.weights[1]) * pts[std::size_t(loc.vertices[1])][0];
            CHECK(rec == doctest::Approx(double(Scalar(t))).epsilon(1e-5));
        }
        const V3 far = aligned ? V3{{tmax + 10, 2, -1}} : V3{{tmax + 10, 2 * tmax + 20, -tmax - 10}};
        (void)d;
        const auto beyond = tri.locate({{Scalar(far[0]), Scalar(far[1]), Scalar(far[2])}});
        CHECK(beyond.status == locate_status::clamped);
        CHECK(double(beyond.point[0]) == doctest::Approx(tmax));
    }
}

TEST_CASE("triangulation: dimension 0 and duplicates") {
    SUBCASE("one distinct point") {
        const std::vector<V3> pts{{{1, 2, 3}}, {{1, 2, 3}}, {{1, 2, 3}}};
        const auto tri = build_ok<double>(pts);
        CHECK(tri.dimension() == 0);
        CHECK(tri.cell_count() == 1);
        CHECK(tri.merged().size() == 2);
        CHECK(tri.verify().ok());
        auto loc = tri.locate({{1, 2, 3}});
        CHECK(loc.status == locate_status::inside);
        CHECK(loc.vertices[0] == 0);
        CHECK(loc.weights[0] == 1.0);
        loc = tri.locate({{5, 2, 3}});
        CHECK(loc.status == locate_status::clamped);
        CHECK(loc.point == std::array<double, 3>{{1, 2, 3}});
    }
    SUBCASE("merged duplicates are reported and never named by a location") {
        auto pts = random_cube(100, 17);
        loco::splitmix64 rng(18);
        std::vector<std::pair<int, int>> expect;
        for (int i = 0; i < 50; ++i) {
            const std::size_t src = rng.below(100);
            pts.push_back(pts[src]);
            expect.emplace_back(int(pts.size() - 1), int(src));
        }
        pts.push_back({{-0.0, 0.5, 0.5}});  // -0 and +0 are equal
        pts.push_back({{0.0, 0.5, 0.5}});
        expect.emplace_back(151, 150);
        const auto tri = build_ok<double>(pts);
        CHECK(tri.vertex_count() == 101);
        REQUIRE(tri.merged().size() == expect.size());
        for (std::size_t i = 0; i < expect.size(); ++i) {
            CHECK(tri.merged()[i] == expect[i]);
            CHECK(tri.representative(std::size_t(expect[i].first)) == expect[i].second);
        }
        check_options co;
        co.brute_delaunay = true;
        check_3d(tri, pts, co);
        for (int t = 0; t < 200; ++t) {
            const auto loc = tri.locate(pts[rng.below(pts.size())]);
            for (int v : loc.vertices) CHECK(((v >= 0 && v < 100) || v == 150));  // representatives only
        }
        triangulation<double>::options opt;
        opt.duplicates = duplicate_policy::reject;
        const auto r = triangulation<double>::build(loco::span<const V3>(pts.data(), pts.size()), opt);
        REQUIRE_FALSE(r.ok());
        CHECK(r.err().code == loco::error_code::invalid_argument);
        CHECK(r.err().message.find("equal") != std::string::npos);
    }
    SUBCASE("large sets (radix-sorted duplicate detection): merged pairs against a map of the points") {
        auto pts = random_cube(3000, loco_test::logged_seed(19, "large duplicates"));
        loco::splitmix64 rng(20);
        for (int i = 0; i < 1500; ++i) {
            const V3 q = pts[rng.below(pts.size())];  // a copy of an input point or of an earlier copy
            pts.push_back(q);
            if (i % 7 == 0) {  // -0 and +0 are equal points
                pts.push_back({{-0.0, q[1], q[2]}});
                pts.push_back({{0.0, q[1], q[2]}});
            }
        }
        std::map<V3, int> first;  // operator< on doubles: -0 and +0 are the same key
        std::vector<std::pair<int, int>> expect;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const auto it = first.emplace(pts[i], int(i)).first;
            if (it->second != int(i)) expect.emplace_back(int(i), it->second);
        }
        const auto tri = build_ok<double>(pts);
        CHECK(tri.vertex_count() == first.size());
        CHECK(tri.merged() == expect);
        CHECK(tri.verify().ok());
    }
    SUBCASE("bad input") {
        const std::vector<V3> none;
        CHECK_FALSE(triangulation<double>::build(loco::span<const V3>(none.data(), 0)).ok());
        const std::vector<V3> bad{{{0, 0, 0}}, {{1, std::nan(""), 0}}};
        const auto r = triangulation<double>::build(loco::span<const V3>(bad.data(), bad.size()));
        REQUIRE_FALSE(r.ok());
        CHECK(r.err().message.find("point 1") != std::string::npos);
    }
}

TEST_CASE("triangulation: non-finite queries are rejected; locate does not allocate; walks are deterministic") {
    const auto pts = random_cube(2000, 23);
    const auto tri = build_ok<double>(pts);
    const auto loc = tri.locate({{std::nan(""), 0, 0}}, 5);
    CHECK(loc.status == locate_status::rejected);
    CHECK(loc.cell == -1);
    CHECK(tri.locate({{0, HUGE_VAL, 0}}).status == locate_status::rejected);
    std::vector<V3> qs(2000);
    loco::splitmix64 rng(24);
    for (auto& q : qs) q = {{1.4 * rng.uniform01() - 0.2, 1.4 * rng.uniform01() - 0.2, 1.4 * rng.uniform01() - 0.2}};
    int hint = -1;
    double acc = 0;
    const long before = loco_test::allocation_count();
    for (const auto& q : qs) {
        const auto l = tri.locate(q, hint);
        hint = l.cell;
        acc += l.weights[0] + double(l.steps);
    }
    const long after = loco_test::allocation_count();
    CHECK(after == before);
    double acc2 = 0;
    hint = -1;
    for (const auto& q : qs) {
        const auto l = tri.locate(q, hint);
        hint = l.cell;
        acc2 += l.weights[0] + double(l.steps);
    }
    CHECK(acc == acc2);  // same inputs, same bits
    // a tiny step cap forces the brute-force fallback, which must give the same answers
    triangulation<double>::options opt;
    opt.max_walk_steps = 1;
    const auto capped = triangulation<double>::build(loco::span<const V3>(pts.data(), pts.size()), opt);
    REQUIRE(capped.ok());
    for (std::size_t i = 0; i < 300; ++i) {
        const auto a = tri.locate(qs[i]);
        const auto b = capped->locate(qs[i], 0);
        CHECK(a.status == b.status);
        for (std::size_t k = 0; k < 3; ++k) CHECK(a.point[k] == doctest::Approx(b.point[k]).epsilon(1e-12));
    }
}

namespace {

// x rounded to double: a product stored through it is never fused into a following sum (floating-point
// contraction would otherwise change the pinned inputs and queries with the compiler's flags).
double rounded(double x) {
    volatile double r = x;
    return r;
}

// FNV-1a over the bytes of 64-bit values.
struct cell_hash {
    std::uint64_t h = 0xcbf29ce484222325ull;
    void add(std::int64_t v) {
        const auto u = static_cast<std::uint64_t>(v);
        for (int b = 0; b < 64; b += 8) h = (h ^ ((u >> b) & 0xffu)) * 0x100000001b3ull;
    }
};

// Hashes of a build and of a hinted query stream's answers. `cells`: dimension, counts, the finite cells in id order
// with their vertices in slot order (so the insertion order, the cavity linking and the cell numbering all enter),
// the merged pairs, and each query's status; all decided by exact predicates, so independent of the compiler's
// flags. `walk`: each query's cell, vertices and walk steps, which also depend on tie-breaks of floating-point
// filters and distances (a query on a shared facet, a nearest hull point shared by several facets), so on whether
// the compiler fuses multiply-adds. Not the weights, whose last bits depend on that too.
struct pinned_hashes {
    std::uint64_t cells, walk;
};
template <class Scalar>
pinned_hashes pinned_hash(const std::vector<V3>& pts, const typename triangulation<Scalar>::options& opt,
                          std::uint64_t query_seed) {
    const auto ps = to_scalar<Scalar>(pts);
    auto r = triangulation<Scalar>::build(loco::span<const std::array<Scalar, 3>>(ps.data(), ps.size()), opt);
    REQUIRE(r.ok());
    const auto& tri = *r;
    REQUIRE(tri.verify().ok());
    cell_hash h, w;
    h.add(tri.dimension());
    h.add(static_cast<std::int64_t>(tri.cell_count()));
    h.add(static_cast<std::int64_t>(tri.hull_facet_count()));
    for (std::size_t c = 0; c < tri.cell_count(); ++c)
        for (int v : tri.cell_vertices(c)) h.add(v);
    for (const auto& m : tri.merged()) h.add(m.first), h.add(m.second);
    V3 lo = pts[0], hi = pts[0];
    for (const auto& p : pts)
        for (std::size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    loco::splitmix64 rng(query_seed);
    int hint = -1;
    for (int t = 0; t < 400; ++t) {
        std::array<Scalar, 3> q{};
        for (std::size_t k = 0; k < 3; ++k) {
            const double span = hi[k] - lo[k];
            q[k] = static_cast<Scalar>((lo[k] - rounded(0.2 * span)) + rounded(rounded(1.4 * span) * rng.uniform01()));
        }
        const auto loc = tri.locate(q, (t % 4) ? hint : -1);
        hint = loc.cell;
        h.add(static_cast<int>(loc.status));
        w.add(loc.cell);
        for (int v : loc.vertices) w.add(v);
        w.add(loc.steps);
    }
    return {h.h, w.h};
}

// Targets with FMA instructions, where the compiler may fuse a multiply and an add (as in predicates.hpp).
#if defined(__FMA__) || defined(__FMA4__) || defined(__AVX2__) || \
    !(defined(__x86_64__) || defined(__i386__) || defined(_M_X64) || defined(_M_IX86))
constexpr bool k_may_fuse = true;
#else
constexpr bool k_may_fuse = false;
#endif

}  // namespace

// Golden hashes of the cells and location answers for fixed seeded inputs covering every build path (random order
// and BRIO + Hilbert rounds, sorting below and above the radix-sort size, the direct pair table and the hashed edge
// table, symbolic perturbation on grids, 2D axis-aligned and tilted planes, 1D, duplicates merged, input order).
// Any change to the insertion order, cavity linking, cell numbering or the walks changes them; a deliberate change
// prints the new values with LOCO_PRINT_PINNED_HASHES=1 in the environment (from a build without FMA instructions).
TEST_CASE("triangulation: pinned cells and locations for fixed seeded inputs") {
    using opts = triangulation<double>::options;
    const bool print = std::getenv("LOCO_PRINT_PINNED_HASHES") != nullptr;
    struct pinned {
        const char* name;
        pinned_hashes hash;
        pinned_hashes expected;
        bool rounded_frame;  // tilted plane: in-plane coordinates rounded once, which fused multiply-adds change
    };
    std::vector<pinned> all;
    auto grid = [](int n) {
        std::vector<V3> p;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = 0; k < n; ++k) p.push_back({{double(i), double(j), double(k)}});
        return p;
    };
    auto plane = [](std::size_t n, bool tilted, std::uint64_t seed) {
        loco::splitmix64 rng(seed);
        std::vector<V3> p;
        for (std::size_t i = 0; i < n; ++i) {
            // dyadic coordinates: the tilted points are exactly coplanar
            const double y = double(rng.below(4096)) / 1024, z = double(rng.below(4096)) / 1024;
            p.push_back(tilted ? V3{{3 + 0.5 * y - 0.25 * z, y + 0.125 * z, z}} : V3{{y, 0.5, z}});
        }
        return p;
    };
    auto line = [](std::size_t n, std::uint64_t seed) {
        loco::splitmix64 rng(seed);
        std::vector<V3> p;
        for (std::size_t i = 0; i < n; ++i) {
            const double t = double(rng.below(1000));
            p.push_back({{1 + 2 * t, -3 + t, 5 - 4 * t}});
        }
        return p;
    };
    auto with_duplicates = [](std::vector<V3> p, std::uint64_t seed) {
        loco::splitmix64 rng(seed);
        const std::size_t n = p.size();
        for (std::size_t i = 0; i < n / 5; ++i) p.push_back(p[rng.below(n)]);
        return p;
    };
    auto noisy = [](std::vector<V3> p, double noise, std::uint64_t seed) {
        loco::splitmix64 rng(seed);
        for (auto& x : p)
            for (auto& c : x) c *= 1.0 + rounded(noise * rounded(2 * rng.uniform01() - 1));
        return p;
    };
    opts input_order;
    input_order.spatial_sort = false;
    opts seeded;
    seeded.seed = 12345;
    const triangulation<float>::options float_opts;
    all.push_back({"cube 100", pinned_hash<double>(random_cube(100, 7), opts{}, 1),
                   {0x64e89f5f1ff0e9b4ull, 0xe41bc29b98d1843aull}, false});
    all.push_back({"cube 1000", pinned_hash<double>(random_cube(1000, 8), opts{}, 2),
                   {0xdfcf5ab6eced7444ull, 0x1e7c9edc9d765277ull}, false});
    all.push_back({"cube 5000", pinned_hash<double>(random_cube(5000, 9), opts{}, 3),
                   {0xcc3e63bc869ce909ull, 0x9812d98585d0f402ull}, false});
    all.push_back({"cube 5000 seed", pinned_hash<double>(random_cube(5000, 9), seeded, 3),
                   {0xe58ded7202d30f4dull, 0xb34550347f7bd3aaull}, false});
    all.push_back({"cube 3000 float", pinned_hash<float>(random_cube(3000, 10), float_opts, 4),
                   {0x0d3c4a2172318a6bull, 0x4cd49996fc717577ull}, false});
    all.push_back({"cube 600 input order", pinned_hash<double>(random_cube(600, 11), input_order, 5),
                   {0x86a224a3e235f2cfull, 0xe8377686adb8d5e7ull}, false});
    all.push_back({"grid 5", pinned_hash<double>(grid(5), opts{}, 6),
                   {0x22292dfd1c0fc108ull, 0x3cefab95c6c2cf77ull}, false});
    all.push_back({"grid 12", pinned_hash<double>(grid(12), opts{}, 7),
                   {0x0f3a35559dac3064ull, 0x8b61d56f532dad3dull}, false});
    all.push_back({"library", pinned_hash<double>(library_shaped(0.0, 5), opts{}, 8),
                   {0x35ace72d21cb8aa4ull, 0xf994d405cea10b52ull}, false});
    all.push_back({"library noisy", pinned_hash<double>(noisy(library_shaped(0.0, 5), 0.01, 5), opts{}, 9),
                   {0x7f2ff22f9ad541d3ull, 0xa8a82dfde3207db8ull}, false});
    all.push_back({"cube 2000 duplicates", pinned_hash<double>(with_duplicates(random_cube(2000, 12), 13), opts{}, 10),
                   {0x6c72359497f101a2ull, 0x6b69566870dfc538ull}, false});
    all.push_back({"plane 500", pinned_hash<double>(plane(500, false, 14), opts{}, 11),
                   {0x5dac414dc2f13d0bull, 0xb3b2aa6bb038b62cull}, false});
    all.push_back({"tilted plane 3000", pinned_hash<double>(plane(3000, true, 15), opts{}, 12),
                   {0x295529fccb09aa7cull, 0xbc37ba98bf24c8b1ull}, true});
    all.push_back({"line 300", pinned_hash<double>(line(300, 16), opts{}, 13),
                   {0xac486c82d6736eacull, 0x842e692c576d303cull}, false});
    if (k_may_fuse)
        MESSAGE("FMA target: walk answers (query cells, steps) and the tilted plane's cells are not pinned here");
    for (const auto& p : all) {
        char text[128];
        std::snprintf(text, sizeof text, "%s: {0x%016llxull, 0x%016llxull}", p.name,
                      static_cast<unsigned long long>(p.hash.cells), static_cast<unsigned long long>(p.hash.walk));
        if (print) MESSAGE(std::string(text));
        INFO(std::string(text));
        if (!k_may_fuse || !p.rounded_frame) CHECK(p.hash.cells == p.expected.cells);
        if (!k_may_fuse) CHECK(p.hash.walk == p.expected.walk);
    }
}
