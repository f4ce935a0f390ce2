// Point sets shared by bench_triangulation.cpp and bench_locate.cpp: the library-shaped control space (68 samples,
// DESIGN.md 6: nonholonomic samples on v_l = 0 at radii 0, 1, 2, 3 m and infinity, holonomic samples on omega = 0,
// running and rest points), uniform random points in the unit cube and the 10x10x10 integer grid.
#ifndef LOCO_BENCH_BENCH_POINT_SETS_HPP
#define LOCO_BENCH_BENCH_POINT_SETS_HPP

#include <loco/core/rng.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace loco_bench {

using point3 = std::array<double, 3>;

// 68 samples (v, omega, v_lateral) shaped like a motion library.
inline std::vector<point3> library_shaped() {
    std::vector<point3> p;
    const double speeds[3] = {0.5, 1.0, 1.5};
    for (double w : {0.5, 1.0, 1.5}) p.push_back({{0, w, 0}}), p.push_back({{0, -w, 0}});
    for (double r : {1.0, 2.0, 3.0})
        for (double v : speeds) p.push_back({{v, v / r, 0}}), p.push_back({{v, -v / r, 0}});
    for (double v : speeds) p.push_back({{v, 0, 0}});
    for (int k = 1; k <= 11; ++k)
        for (double v : speeds) p.push_back({{v, 0, v * std::sin(k * 3.14159265358979323846 / 12)}});
    for (double v : {2.5, 3.0, 3.5}) p.push_back({{v, 0, 0}});
    p.push_back({{3.0, 1.0, 0}});
    p.push_back({{3.0, -1.0, 0}});
    p.push_back({{2.5, 0, 0.5}});
    p.push_back({{2.5, 0, -0.5}});
    p.push_back({{0, 0, 0}});
    return p;
}

// n points uniform in the unit cube (SplitMix64 with the given seed).
inline std::vector<point3> random_cube(std::size_t n, std::uint64_t seed) {
    loco::splitmix64 rng(seed);
    std::vector<point3> p(n);
    for (auto& x : p) x = {{rng.uniform01(), rng.uniform01(), rng.uniform01()}};
    return p;
}

// The 10x10x10 integer grid (cospherical everywhere).
inline std::vector<point3> grid10() {
    std::vector<point3> p;
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j)
            for (int k = 0; k < 10; ++k) p.push_back({{double(i), double(j), double(k)}});
    return p;
}

}  // namespace loco_bench

#endif
