// The triangulation verifier (geometry/verify.hpp) on cell complexes built from the detail stages (simplex,
// insertion order, insertion): it accepts what they build and reports each kind of corruption, by name.
#include <loco/core/rng.hpp>
#include <loco/geometry/detail/insertion.hpp>
#include <loco/geometry/detail/spatial_sort.hpp>
#include <loco/geometry/triangulation.hpp>
#include <loco/geometry/verify.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {

namespace lg = loco::geometry;
namespace gd = loco::geometry::detail;

gd::cell_complex verify_test_complex(std::size_t n, std::uint64_t seed) {
    loco::splitmix64 rng(seed);
    gd::cell_complex cx;
    for (std::size_t i = 0; i < n; ++i) {
        cx.pts.push_back({{rng.uniform01(), rng.uniform01(), rng.uniform01()}});
        cx.input_of_vertex.push_back(static_cast<int>(i));
    }
    cx.pts3 = cx.pts;
    int s[4] = {0, 0, 0, 0};
    REQUIRE(gd::find_simplex<3>(cx, s));
    gd::make_initial_cells<3>(cx, s);
    gd::insert_all<3>(cx, gd::brio_order<3>(cx.pts, s, true, seed), seed);
    return cx;
}

bool verify_fails_with(const gd::cell_complex& cx, const std::string& what) {
    const auto r = gd::verify_cells<3>(cx);
    if (r.ok()) return false;
    INFO(r.err().message);
    return r.err().message.find(what) != std::string::npos;
}

}  // namespace

TEST_CASE("verify: accepts the detail stages' triangulation and names each corruption") {
    const gd::cell_complex built = verify_test_complex(300, 17);
    REQUIRE(built.finite > 0);
    const auto ok = gd::verify_cells<3>(built);
    INFO(ok.err().message);
    REQUIRE(ok.ok());

    auto cx = built;  // two vertices of a finite cell swapped: negative orientation
    std::swap(cx.cells[0].v[0], cx.cells[0].v[1]);
    CHECK(verify_fails_with(cx, "is not positively oriented"));

    cx = built;  // a neighbour id out of range
    cx.cells[0].n[0] = static_cast<int>(cx.cells.size());
    CHECK(verify_fails_with(cx, "invalid neighbour"));

    cx = built;  // a link to a real neighbour, but across the wrong facet
    cx.cells[0].n[0] = cx.cells[0].n[1];
    CHECK(verify_fails_with(cx, "do not share their facet"));

    cx = built;  // one-sided link: cell 0's neighbour across facet 0 no longer points back
    {
        const int nb = cx.cells[0].n[0];
        for (int& back : cx.cells[static_cast<std::size_t>(nb)].n)
            if (back == 0) back = cx.cells[0].n[1];
    }
    CHECK(verify_fails_with(cx, "are not symmetric"));

    cx = built;  // an infinite cell among the finite ones
    cx.finite += 1;
    CHECK(verify_fails_with(cx, "cell order"));

    cx = built;  // coordinates stretched along x: orientations, adjacency and hull convexity are kept (an affine
                 // map), empty circumspheres are not
    for (auto& p : cx.pts) p[0] *= 16.0;
    CHECK(verify_fails_with(cx, "is strictly inside the circumsphere of cell"));
}

TEST_CASE("verify: the free function is what triangulation::verify reports") {
    std::vector<std::array<double, 3>> pts;
    loco::splitmix64 rng(5);
    for (int i = 0; i < 100; ++i) pts.push_back({{rng.uniform01(), rng.uniform01(), 0.25}});  // a plane: dimension 2
    const auto t = lg::triangulation<double>::build(loco::span<const std::array<double, 3>>(pts.data(), pts.size()));
    REQUIRE(t.ok());
    REQUIRE(t->dimension() == 2);
    CHECK(lg::verify(*t).ok());
    CHECK(t->verify().ok());
    const lg::triangulation<double> empty;
    CHECK_FALSE(lg::verify(empty).ok());
    CHECK(lg::verify(empty).err().message.find("empty triangulation") != std::string::npos);
}
