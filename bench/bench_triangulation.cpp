// Delaunay construction (geometry/triangulation.hpp): the 68-sample library-shaped control space, 1e3 .. 1e6 random
// points in the unit cube and the 10x10x10 integer grid (cospherical everywhere: exercises the exact stages and the
// symbolic perturbation). items_per_second = points per second; ns_per_point = build time / points.
// CGAL 5.5 Delaunay_triangulation_3 (exact predicates) on this machine class: 82 us (68), 3.2 ms (1e3),
// 0.40 s (1e5), 4.2 s (1e6), 4.6 ms (grid).
#include "bench_point_sets.hpp"

#include <loco/geometry/triangulation.hpp>

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace {

using point = loco_bench::point3;
using loco_bench::grid10;
using loco_bench::library_shaped;

std::vector<point> random_cube(std::size_t n) { return loco_bench::random_cube(n, 12345); }

void run(benchmark::State& state, const std::vector<point>& pts) {
    std::size_t cells = 0;
    for (auto _ : state) {
        auto t = loco::geometry::triangulation<double>::build(loco::span<const point>(pts.data(), pts.size()));
        cells = t->cell_count();
        benchmark::DoNotOptimize(cells);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(pts.size()));
    state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(pts.size()) * 1e-9,
                                                        benchmark::Counter::kIsIterationInvariantRate |
                                                            benchmark::Counter::kInvert);
    state.counters["cells"] = static_cast<double>(cells);
}

void BM_build_library68(benchmark::State& state) {
    static const auto pts = library_shaped();
    run(state, pts);
}
void BM_build_random(benchmark::State& state) {
    const auto pts = random_cube(static_cast<std::size_t>(state.range(0)));
    run(state, pts);
}
void BM_build_grid10x10x10(benchmark::State& state) {
    static const auto pts = grid10();
    run(state, pts);
}

}  // namespace

BENCHMARK(BM_build_library68)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_build_random)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_build_random)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_build_grid10x10x10)->Unit(benchmark::kMillisecond);
