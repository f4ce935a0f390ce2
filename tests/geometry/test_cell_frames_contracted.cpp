// Per-cell barycentric frames (geometry/detail/cell_frame.hpp) with floating-point contraction forced on.
// tests/CMakeLists.txt compiles this file (and only this file) with -ffp-contract=fast, plus -mfma when the compiler
// takes it and the build machine has FMA (then LOCO_TEST_EXPECT_FMA is defined), so the compiler may fuse any a*b+c
// of make_frame and locate_in_frame into one FMA. Checked: contraction really happens inside locate_in_frame; and
// queries swept ulp by ulp across each facet of several tetrahedra are accepted only when the exact orientations put
// them strictly inside, with weights within k_frame_accuracy of the exact ones (orientations rounded once).
#include <loco/core/rng.hpp>
#include <loco/geometry/detail/cell_frame.hpp>
#include <loco/geometry/predicates.hpp>
#include <support/test_support.hpp>

#include "geometry/cell_frame_fixture.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace gdc = loco::geometry::detail;
using P3c = std::array<double, 3>;

// l1 of the frame with every product rounded separately (volatile: the compiler cannot fuse them).
double separate_l1(const gdc::cell_complex& cx, const gdc::cell_frame& f, const double* q) {
    const double* p0 = cx.P(cx.cells[0].v[0]);
    volatile double a = f.m[0][0] * (q[0] - p0[0]);
    volatile double b = f.m[0][1] * (q[1] - p0[1]);
    volatile double c = f.m[0][2] * (q[2] - p0[2]);
    return (a + b) + c;
}

struct sweep_counts {
    int accepted = 0, fused_differs = 0;
};

// Queries from a point of facet i (opposite vertex i) stepped ulp by ulp in coordinate k, from 300 ulps on one side
// to 300 on the other, located by frame f of cx's cell: each acceptance is checked against the exact orientations.
void sweep_facet(const gdc::cell_complex& cx, const gdc::cell_frame& f, int i, std::size_t k, const double* w3,
                 sweep_counts& n) {
    REQUIRE(std::isfinite(f.tau0));
    P3c base{{0, 0, 0}};
    std::size_t j = 0;
    for (std::size_t v = 0; v < 4; ++v) {
        if (static_cast<int>(v) == i) continue;
        for (std::size_t c = 0; c < 3; ++c) base[c] += w3[j] * cx.pts[v][c];
        ++j;
    }
    P3c q = base;
    for (int s = 0; s < 300; ++s) q[k] = std::nextafter(q[k], -1e300);
    for (int s = 0; s < 600; ++s, q[k] = std::nextafter(q[k], 1e300)) {
        loco::geometry::location<double> loc;
        const bool ok = gdc::locate_in_frame(cx, f, 0, q.data(), loc);
        bool inside = true;
        double o[4], sum = 0;
        for (int m = 0; m < 4; ++m) {
            inside = inside && cx.orient_with<3>(cx.cells[0], m, q.data()) > 0;
            o[m] = cx.orient_accurate<3>(cx.cells[0], m, q.data());
            sum += o[m];
        }
        if (!ok) continue;
        ++n.accepted;
        REQUIRE(inside);
        for (std::size_t m = 0; m < 4; ++m) CHECK(std::fabs(loc.weights[m] - o[m] / sum) <= gdc::k_frame_accuracy);
        n.fused_differs += loc.weights[1] != separate_l1(cx, f, q.data()) ? 1 : 0;
    }
}

}  // namespace

TEST_CASE("cell frames (contracted): ulp sweeps across facets, accepted only strictly inside") {
    loco::splitmix64 rng(loco_test::logged_seed(0xce11, "contracted: cell frame sweeps"));
    sweep_counts n;
    int tetras = 0;
    while (tetras < 40) {
        P3c p[4];
        const double scale = tetras % 3 == 0 ? 1.0 : (tetras % 3 == 1 ? 1e-3 : 1e3);
        const double offset = tetras % 2 == 0 ? 0.0 : 10.0;
        for (auto& v : p)
            for (double& c : v) c = offset + scale * rng.uniform01();
        const auto cx = loco_test::frame_tetra(p[0], p[1], p[2], p[3]);
        const gdc::cell_frame reference = gdc::make_frame(cx, cx.cells[0]);
        if (!std::isfinite(reference.tau0)) continue;  // slivers have no frame
        ++tetras;
        // the reference frame and the block kernel's, from the vectorized body of its loop (a block of copies of the
        // cell; the loop's remainder computes the last) and contracted its own way
        gdc::cell_complex copies = cx;
        copies.cells.assign(gdc::k_frame_block + 1, cx.cells[0]);
        copies.finite = copies.cells.size();
        const std::vector<gdc::cell_frame> block = gdc::make_frames(copies);
        REQUIRE(block.size() == copies.finite);
        for (const gdc::cell_frame* f : {&reference, &block[0], &block.back()})
            for (int i = 0; i < 4; ++i) {
                double w[3], s = 0;
                for (double& x : w) s += (x = 0.1 + rng.uniform01());
                for (double& x : w) x /= s;
                sweep_facet(cx, *f, i, rng.below(3), w, n);
            }
    }
    MESSAGE("accepted " << n.accepted << ", of them " << n.fused_differs << " with l1 other than separately rounded");
    CHECK(n.accepted > 3000);  // the side of the sweep inside the cell, beyond tau (a few ulps) from the facet
#if defined(LOCO_TEST_EXPECT_FMA)
    CHECK(n.fused_differs > 0);  // contraction really happened inside locate_in_frame
#else
    MESSAGE("built without -mfma (compiler or CPU without FMA): contraction may be a no-op here");
#endif
}
