// Per-cell barycentric frames (geometry/detail/cell_frame.hpp), the shortcut of hinted 3D locate, against the walk
// they stand in for: a frame accepts a query only when exact orientations put it strictly inside the cell, with
// weights within k_frame_accuracy of the exact ones; and a triangulation with frames answers every query as the same
// triangulation without them (options::cell_frames = false: always the walk).
#include <loco/core/rng.hpp>
#include <loco/geometry/detail/cell_frame.hpp>
#include <loco/geometry/predicates.hpp>
#include <loco/geometry/triangulation.hpp>

#include "geometry/cell_frame_fixture.hpp"
#include <support/test_support.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace {

using loco::geometry::triangulation;
namespace gd = loco::geometry::detail;
using P3 = std::array<double, 3>;

// Exact inside test and weights from exact orientations rounded once (independent of the frame's arithmetic).
struct exact_answer {
    bool strictly_inside;
    double w[4];
};
exact_answer exact_weights(const gd::cell_complex& cx, const double* q) {
    exact_answer r{true, {0, 0, 0, 0}};
    double sum = 0;
    for (int i = 0; i < 4; ++i) {
        r.strictly_inside = r.strictly_inside && cx.orient_with<3>(cx.cells[0], i, q) > 0;
        r.w[i] = cx.orient_accurate<3>(cx.cells[0], i, q);
        sum += r.w[i];
    }
    for (double& x : r.w) x /= sum;
    return r;
}

// Queries at and around a tetrahedron: random interior points, the vertices, edge and facet points (convex
// combinations, often rounded off the exact edge or facet), points just outside and far away.
std::vector<P3> frame_queries(const gd::cell_complex& cx, loco::splitmix64& rng) {
    std::vector<P3> out;
    auto comb = [&](const double* w) {  // the point of weights w / sum(w)
        const double s = (w[0] + w[1]) + (w[2] + w[3]);
        P3 q{{0, 0, 0}};
        for (std::size_t k = 0; k < 3; ++k)
            for (int i = 0; i < 4; ++i) q[k] += w[i] / s * cx.pts[static_cast<std::size_t>(i)][k];
        return q;
    };
    for (int t = 0; t < 400; ++t) {
        double w[4];
        for (double& x : w) x = rng.uniform01();
        out.push_back(comb(w));
        const int zero = static_cast<int>(rng.below(4));  // on a facet
        w[zero] = 0;
        out.push_back(comb(w));
        w[(zero + 1) % 4] = 0;  // on an edge
        out.push_back(comb(w));
        w[zero] = -1e-10 * (1 + rng.uniform01());  // just outside
        out.push_back(comb(w));
        w[zero] = -3 * rng.uniform01();  // far outside
        out.push_back(comb(w));
    }
    for (const P3& p : cx.pts) out.push_back(p);
    return out;
}

// Checks every query of frame_queries against the exact answer. Counts: accepted, clearly inside (every exact
// weight > 1e-12), clearly inside and not accepted.
struct frame_counts {
    int accepted = 0, clearly_inside = 0, clearly_inside_rejected = 0;
};
frame_counts check_frame(const gd::cell_complex& cx, loco::splitmix64& rng) {
    const gd::cell_frame f = gd::make_frame(cx, cx.cells[0]);
    frame_counts n;
    int& accepted = n.accepted;
    for (const P3& q : frame_queries(cx, rng)) {
        loco::geometry::location<double> loc;
        const bool ok = gd::locate_in_frame(cx, f, 0, q.data(), loc);
        const exact_answer ex = exact_weights(cx, q.data());
        const bool clear = ex.strictly_inside && std::min(std::min(ex.w[0], ex.w[1]), std::min(ex.w[2], ex.w[3])) > 1e-12;
        n.clearly_inside += clear ? 1 : 0;
        n.clearly_inside_rejected += clear && !ok ? 1 : 0;
        if (!ok) continue;
        ++accepted;
        REQUIRE(ex.strictly_inside);
        CHECK(loc.cell == 0);
        CHECK(loc.steps == 0);
        CHECK(loc.status == loco::geometry::locate_status::inside);
        for (std::size_t i = 0; i < 4; ++i) {
            CHECK(loc.vertices[i] == static_cast<int>(i));
            CHECK(std::fabs(loc.weights[i] - ex.w[i]) <= gd::k_frame_accuracy);
            CHECK(loc.weights[i] > 0);
        }
    }
    return n;
}

}  // namespace

TEST_CASE("cell frames: accepted queries are strictly inside, weights within the accuracy bound") {
    loco::splitmix64 rng(77);
    SUBCASE("well-shaped tetrahedra at several scales and offsets: interior points are accepted") {
        for (double scale : {1.0, 1e-6, 1e6})
            for (double offset : {0.0, 1.0, 1e6}) {
                const auto cx = loco_test::frame_tetra({{offset, offset, offset}}, {{offset + scale, offset, offset}},
                                            {{offset, offset + scale, offset}}, {{offset, offset, offset + scale}});
                const frame_counts n = check_frame(cx, rng);
                INFO("scale " << scale << " offset " << offset);
                CHECK(n.clearly_inside >= 390);  // of the 400 random interior points (the others: rounding)
                CHECK(n.clearly_inside_rejected == 0);
                CHECK(n.accepted >= n.clearly_inside);
            }
    }
    SUBCASE("random tetrahedra") {
        for (int t = 0; t < 200; ++t) {
            P3 p[4];
            for (auto& v : p)
                for (double& c : v) c = rng.uniform01();
            if (loco::geometry::orient3d(p[0], p[1], p[2], p[3]) == 0) continue;
            check_frame(loco_test::frame_tetra(p[0], p[1], p[2], p[3]), rng);
        }
    }
    SUBCASE("slivers and flat cells have no frame (every query left to the walk)") {
        const auto sliver = loco_test::frame_tetra({{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}}, {{0.5, 0.5, 1e-9}});
        CHECK(std::isinf(gd::make_frame(sliver, sliver.cells[0]).tau0));
        CHECK(check_frame(sliver, rng).accepted == 0);
        const auto needle = loco_test::frame_tetra({{0, 0, 0}}, {{1, 0, 0}}, {{0, 1e-8, 0}}, {{0, 0, 1e-8}});
        check_frame(needle, rng);  // may keep a frame: whatever it accepts is checked exactly
        auto flat = loco_test::frame_tetra({{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}}, {{1, 1, 0}});
        CHECK(std::isinf(gd::make_frame(flat, flat.cells[0]).tau0));
    }
    SUBCASE("overflowing products (coordinates 1e-250 .. 1e200): no frame, nothing accepted") {
        // det = 1e150 is finite, but rows of M overflow to inf and their residuals to NaN
        const auto wide = loco_test::frame_tetra({{0, 0, 0}}, {{1e200, 0, 0}}, {{0, 1e-250, 0}}, {{0, 0, 1e200}});
        const gd::cell_frame f = gd::make_frame(wide, wide.cells[0]);
        CHECK(std::isinf(f.tau0));
        // every coordinate near 1e154 .. 1e200: the edge products and det overflow
        const auto huge = loco_test::frame_tetra({{1e200, 1e154, 3e154}}, {{-1e200, 2e154, 1e160}}, {{1e154, 1e200, -1e170}},
                                      {{5e154, -3e180, 1e200}});
        const gd::cell_frame fh = gd::make_frame(huge, huge.cells[0]);
        CHECK(std::isinf(fh.tau0));
        for (const auto* cx : {&wide, &huge}) {
            const gd::cell_frame fc = gd::make_frame(*cx, cx->cells[0]);
            for (double a : {0.1, 0.25, 0.4}) {
                P3 q{{0, 0, 0}};
                for (std::size_t k = 0; k < 3; ++k)
                    for (std::size_t i = 0; i < 4; ++i) q[k] += (i == 0 ? 1 - 3 * a : a) * cx->pts[i][k];
                loco::geometry::location<double> loc;
                CHECK_FALSE(gd::locate_in_frame(*cx, fc, 0, q.data(), loc));
                CHECK(loc.cell == -1);  // untouched
            }
        }
        // the triangulation of the wide tetrahedron answers by the walk: inside, the one cell, weights as the point's
        const std::vector<P3> wpts = {{{0, 0, 0}}, {{1e200, 0, 0}}, {{0, 1e-250, 0}}, {{0, 0, 1e200}}};
        const auto wt = triangulation<double>::build(loco::span<const P3>(wpts.data(), wpts.size()));
        REQUIRE(wt.ok());
        REQUIRE(wt->cell_count() == 1);
        const P3 wq{{0.25e200, 0.25e-250, 0.25e200}};
        const auto wl = wt->locate(wq, 0);
        CHECK(wl.status == loco::geometry::locate_status::inside);
        CHECK(wl.cell == 0);
        for (std::size_t i = 0; i < 4; ++i) CHECK(wl.weights[i] == doctest::Approx(0.25).epsilon(1e-12));
        // a frame with a NaN in M or tau rejects, whichever weight carries it
        const auto unit = loco_test::frame_tetra({{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}});
        for (std::size_t row = 0; row < 3; ++row) {
            gd::cell_frame g = gd::make_frame(unit, unit.cells[0]);
            g.m[row][row] = std::numeric_limits<double>::quiet_NaN();
            const P3 q{{0.2, 0.2, 0.2}};
            loco::geometry::location<double> loc;
            CHECK_FALSE(gd::locate_in_frame(unit, g, 0, q.data(), loc));
        }
        gd::cell_frame t = gd::make_frame(unit, unit.cells[0]);
        const P3 q{{0.2, 0.2, 0.2}};
        loco::geometry::location<double> loc;
        REQUIRE(gd::locate_in_frame(unit, t, 0, q.data(), loc));
        t.tau0 = std::numeric_limits<double>::quiet_NaN();
        CHECK_FALSE(gd::locate_in_frame(unit, t, 0, q.data(), loc));
    }
}

namespace {

std::vector<P3> frames_cube(std::size_t n, std::uint64_t seed) {
    loco::splitmix64 rng(seed);
    std::vector<P3> p(n);
    for (auto& x : p) x = {{rng.uniform01(), rng.uniform01(), rng.uniform01()}};
    return p;
}

// Every query answered identically (status, cell, vertices, steps, point; weights within the two bounds) by `a`
// (frames) and `b` (walk only), each hinted by b's previous cell, or by a random cell every 7th query. A query
// strictly inside its hint cell is also checked against that cell's frame rebuilt independently from the input
// points (frame_tetra + make_frames, the kernel the triangulation uses, + locate_in_frame): when that frame accepts,
// a's weights must be its weights bit for bit. Returns how many of the queries that frame answered, and how many of
// a's weights differ from b's bits.
struct frame_use {
    int framed = 0, differs = 0;
};
frame_use same_answers(const triangulation<double>& a, const triangulation<double>& b, const std::vector<P3>& pts,
                       const std::vector<P3>& qs, loco::splitmix64& rng) {
    frame_use use;
    int hint = -1;
    for (std::size_t t = 0; t < qs.size(); ++t) {
        if (t % 7 == 3) hint = static_cast<int>(rng.below(a.cell_count()));
        const auto la = a.locate(qs[t], hint), lb = b.locate(qs[t], hint);
        REQUIRE(la.status == lb.status);
        REQUIRE(la.cell == lb.cell);
        CHECK(la.vertices == lb.vertices);
        CHECK(la.steps == lb.steps);
        CHECK(la.point == lb.point);
        // frame weights within 1e-13 of the exact ones, the walk's within 1.25e-13 (cell_frame.hpp)
        for (std::size_t i = 0; i < 4; ++i) CHECK(std::fabs(la.weights[i] - lb.weights[i]) <= 2.5e-13);
        use.differs += la.weights != lb.weights ? 1 : 0;
        if (hint >= 0) {
            const auto v = a.cell_vertices(static_cast<std::size_t>(hint));
            const auto& P = [&](std::size_t i) -> const P3& { return pts[static_cast<std::size_t>(v[i])]; };
            const auto cx = loco_test::frame_tetra(P(0), P(1), P(2), P(3));
            REQUIRE(cx.pts[0] == P(0));  // positively oriented already: p0 is the cell's first vertex
            const exact_answer ex = exact_weights(cx, qs[t].data());
            loco::geometry::location<double> lf;
            if (ex.strictly_inside && gd::locate_in_frame(cx, gd::make_frames(cx)[0], 0, qs[t].data(), lf)) {
                ++use.framed;
                REQUIRE(la.cell == hint);
                CHECK(la.steps == 0);
                for (std::size_t i = 0; i < 4; ++i) CHECK(la.weights[i] == lf.weights[i]);  // bit for bit
            }
        }
        hint = lb.cell;
    }
    return use;
}

}  // namespace

TEST_CASE("cell frames: a triangulation with frames answers as the walk alone, on drifting and random streams") {
    triangulation<double>::options walk_only;
    walk_only.cell_frames = false;
    std::vector<std::vector<P3>> sets;
    sets.push_back(frames_cube(300, 5));
    sets.push_back(frames_cube(3000, 6));
    std::vector<P3> grid;  // cospherical everywhere: many queries on shared facets, edges and vertices
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 6; ++k) grid.push_back({{double(i), double(j), double(k)}});
    sets.push_back(grid);
    std::vector<P3> offset = frames_cube(500, 7);  // huge offset: large |q|, small cells
    for (auto& p : offset)
        for (double& c : p) c = 1e6 + 1e-3 * c;
    sets.push_back(offset);
    loco::splitmix64 rng(99);
    for (const auto& pts : sets) {
        const loco::span<const P3> in(pts.data(), pts.size());
        const auto a = triangulation<double>::build(in), b = triangulation<double>::build(in, walk_only);
        REQUIRE(a.ok());
        REQUIRE(b.ok());
        REQUIRE(a->cell_count() == b->cell_count());
        for (std::size_t c = 0; c < a->cell_count(); ++c) REQUIRE(a->cell_vertices(c) == b->cell_vertices(c));
        P3 lo = pts[0], hi = pts[0];
        for (const auto& p : pts)
            for (std::size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
        std::vector<P3> qs;
        P3 x = pts[pts.size() / 2], v{{0, 0, 0}};
        for (int t = 0; t < 6000; ++t) {  // drift, reflected at the bounding box (queries outside the hull included)
            for (std::size_t k = 0; k < 3; ++k) {
                v[k] = 0.9 * v[k] + 0.1 * (2 * rng.uniform01() - 1) * 0.01 * (hi[k] - lo[k]);
                if (x[k] + v[k] < lo[k] || x[k] + v[k] > hi[k]) v[k] = -v[k];
                x[k] += v[k];
            }
            qs.push_back(x);
        }
        for (int t = 0; t < 2000; ++t) {  // random in the box enlarged by 10 %, and input points exactly
            P3 q;
            for (std::size_t k = 0; k < 3; ++k) q[k] = lo[k] + (hi[k] - lo[k]) * (1.2 * rng.uniform01() - 0.1);
            qs.push_back(q);
            qs.push_back(pts[rng.below(pts.size())]);
        }
        const frame_use use = same_answers(*a, *b, pts, qs, rng);
        INFO(pts.size() << " points: " << use.framed << " of " << qs.size() << " queries by the frame, "
                        << use.differs << " with weights other than the walk's");
        // the drift (6000 of the 10000 queries) mostly stays in its hint cell: more than half of it is framed
        CHECK(use.framed >= 3500);
        CHECK(use.differs > 0);  // the frames are used: bits differ from the walk's somewhere
    }
}

TEST_CASE("cell frames: built for at most k_frame_max_cells cells, and not at all with cell_frames = false") {
    gd::cell_complex cx = loco_test::frame_tetra({{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}});
    cx.cells.assign(gd::k_frame_max_cells, cx.cells[0]);  // every cell the same tetrahedron
    cx.finite = gd::k_frame_max_cells;
    const auto at_cut = gd::make_frames(cx);
    REQUIRE(at_cut.size() == gd::k_frame_max_cells);
    CHECK(std::isfinite(at_cut.back().tau0));
    cx.cells.push_back(cx.cells[0]);
    cx.finite = gd::k_frame_max_cells + 1;
    CHECK(gd::make_frames(cx).empty());
    CHECK(gd::k_frame_max_cells == std::size_t{1} << 17);

    // cell_frames = false: a query strictly inside its hint cell gets the walk's weights (the frame's differ in the
    // last bits for some of these), so no frame answered
    const std::vector<P3> pts = frames_cube(400, 8);
    const loco::span<const P3> in(pts.data(), pts.size());
    triangulation<double>::options walk_only;
    walk_only.cell_frames = false;
    const auto b = triangulation<double>::build(in, walk_only);
    REQUIRE(b.ok());
    loco::splitmix64 rng(12);
    int framed = 0, framed_bits_differ = 0;
    for (int t = 0; t < 4000; ++t) {
        const int hint = static_cast<int>(rng.below(b->cell_count()));
        const auto v = b->cell_vertices(static_cast<std::size_t>(hint));
        const auto cx1 = loco_test::frame_tetra(pts[static_cast<std::size_t>(v[0])], pts[static_cast<std::size_t>(v[1])],
                                     pts[static_cast<std::size_t>(v[2])], pts[static_cast<std::size_t>(v[3])]);
        double w[4], s = 0;
        for (double& x : w) s += (x = 0.05 + rng.uniform01());
        P3 q{{0, 0, 0}};
        for (std::size_t k = 0; k < 3; ++k)
            for (std::size_t i = 0; i < 4; ++i) q[k] += w[i] / s * cx1.pts[i][k];
        loco::geometry::location<double> lf;
        if (!gd::locate_in_frame(cx1, gd::make_frame(cx1, cx1.cells[0]), 0, q.data(), lf)) continue;
        ++framed;
        const auto lb = b->locate(q, hint);
        REQUIRE(lb.cell == hint);
        framed_bits_differ += lb.weights != lf.weights ? 1 : 0;
        for (std::size_t i = 0; i < 4; ++i) CHECK(std::fabs(lb.weights[i] - lf.weights[i]) <= 2.5e-13);
    }
    CHECK(framed >= 3500);  // of the 4000 interior queries (weights >= 0.05 / 4.05)
    CHECK(framed_bits_differ > 0);
}

namespace {

// The same bits, or both NaN.
[[maybe_unused]] bool same_double(double a, double b) {
    if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
    std::uint64_t x = 0, y = 0;
    std::memcpy(&x, &a, sizeof x);
    std::memcpy(&y, &b, sizeof y);
    return x == y;
}

}  // namespace

TEST_CASE("cell frames: the block kernel (make_frames) agrees with make_frame (bit for bit without FMA)") {
    // A complex whose cells are random vertex quadruples of a point set with every kind of cell make_frame tells
    // apart: well-shaped, slivers, flat and repeated-vertex cells (det = 0), cells whose products overflow (no frame
    // from a non-finite g or r), NaN and infinite coordinates, at scales 1e-250 .. 1e200; 3 blocks and a partial one.
    gd::cell_complex cx;
    loco::splitmix64 rng(loco_test::logged_seed(0xb10c, "cell frames: block kernel"));
    for (int i = 0; i < 40; ++i) cx.pts.push_back({{rng.uniform01(), rng.uniform01(), rng.uniform01()}});
    for (int i = 0; i < 8; ++i) cx.pts.push_back({{1e6 + rng.uniform01(), 1e6, 1e6 + 1e-9 * rng.uniform01()}});
    cx.pts.push_back({{0.5, 0.5, 0}});  // coplanar with the next three
    cx.pts.push_back({{0, 0, 0}});
    cx.pts.push_back({{1, 0, 0}});
    cx.pts.push_back({{0, 1, 0}});
    cx.pts.push_back({{0.5, 0.5, 1e-9}});
    for (double big : {1e154, 1e200, -3e180}) cx.pts.push_back({{big, 1e-250, big * 0.5}});
    cx.pts.push_back({{std::numeric_limits<double>::quiet_NaN(), 0, 0}});
    cx.pts.push_back({{0, std::numeric_limits<double>::infinity(), 0}});
    const int nv = static_cast<int>(cx.pts.size());
    cx.pts3 = cx.pts;
    for (int i = 0; i < nv; ++i) cx.input_of_vertex.push_back(i);
    const std::size_t count = 3 * gd::k_frame_block + 37;
    for (std::size_t c = 0; c < count; ++c) {
        gd::cell C{{0, 0, 0, 0}, {-1, -1, -1, -1}};
        for (int& v : C.v) v = static_cast<int>(rng.below(static_cast<std::uint64_t>(nv)));
        if (c % 5 == 0) C.v[3] = C.v[1];  // a repeated vertex
        if (c % 7 == 0) C.v[0] = nv - 1 - static_cast<int>(c % 8);  // one of the special points
        cx.cells.push_back(C);
    }
    cx.finite = count;
    const std::vector<gd::cell_frame> block = gd::make_frames(cx);
    REQUIRE(block.size() == count);
    int framed = 0, unframed = 0, mismatches = 0, threshold_flips = 0;
    for (std::size_t c = 0; c < count; ++c) {
        const gd::cell_frame f = gd::make_frame(cx, cx.cells[c]), &b = block[c];
        (std::isfinite(f.tau0) ? framed : unframed) += 1;
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA) || defined(__FP_FAST_FMA)
        // With FMA the compiler may fuse different products in the two loops (it does, at -O2 -mfma), so the frames
        // agree as any two certified frames of the cell do: |M_k A - I| <= g_k entrywise gives
        // |M_1 - M_2| = |(G_1 - G_2) A^-1| <= (g_1 + g_2) * 3 max |A^-1| <= 3.3 (g_1 + g_2) max(r_1, r_2) (r_k: M_k's
        // largest row sum, within 3 g_k of A^-1's), with g_k and r_k read back from tau0 and tau1.
        // Which cells near the thresholds (g <= 1/64, tau <= k_frame_accuracy) get a frame is then a rounding choice
        // of each loop: counted, and bounded below (rare: a cell must sit within rounding of a threshold).
        if (std::isfinite(f.tau0) != std::isfinite(b.tau0)) {
            ++threshold_flips;
            continue;
        }
        if (!std::isfinite(f.tau0)) continue;
        const double u = gd::k_eps;
        const double g1 = f.tau0 / 4.25 / (1 + 1e-6) - u, g2 = b.tau0 / 4.25 / (1 + 1e-6) - u;
        const double r = std::max(f.tau1, b.tau1) / (16.5 * u * (1 + 1e-6));
        for (std::size_t i = 0; i < 3; ++i)
            for (std::size_t k = 0; k < 3; ++k)
                mismatches += std::fabs(f.m[i][k] - b.m[i][k]) <= 3.3 * (g1 + g2) * r ? 0 : 1;
#else
        bool same = same_double(f.tau0, b.tau0) && same_double(f.tau1, b.tau1);
        for (std::size_t i = 0; i < 3; ++i)
            for (std::size_t k = 0; k < 3; ++k) same = same && same_double(f.m[i][k], b.m[i][k]);
        mismatches += same ? 0 : 1;
#endif
    }
    CHECK(mismatches == 0);
    CHECK(threshold_flips <= framed / 50);  // stays 0 without FMA: a flip there is a mismatch
    MESSAGE(framed << " cells with a frame, " << unframed << " without");
    CHECK(framed > 30);  // both kinds occur
    CHECK(unframed > 60);
}
