// Point location plus barycentric weights (geometry/triangulation.hpp locate) at 68 (library-shaped), 1e3 and 1e5
// points (random in the unit cube). Query streams of 4096 points, generated once:
//   drift   a joystick: a low-pass random walk whose mean step is 0.5 % of the bounding-box diagonal, reflected at
//           the hull (every query inside), located with the previous cell as hint;
//   drift_bbox  the same walk reflected at the bounding box only (queries outside the hull are clamped to the
//           nearest hull point: the cost of clamping is included);
//   random  uniform inside the hull, previous cell as hint;   cold  the same queries, no hint (hint = -1).
// ns_per_query = time / queries. CGAL 5.5 (Delaunay_triangulation_3::locate, exact predicates): previous-cell hint
// 56 ns (68), 69 ns (1e3), 372 ns (1e5); cold random 225 ns (68), 660 ns (1e3).
#include "bench_point_sets.hpp"

#include <loco/core/rng.hpp>
#include <loco/geometry/triangulation.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace {

using point = loco_bench::point3;
using tri_type = loco::geometry::triangulation<double>;
constexpr std::size_t k_queries = 4096;

struct fixture {
    std::vector<point> pts;
    std::unique_ptr<tri_type> tri;
    point lo{}, hi{};
    std::vector<point> drift, drift_bbox, random;
};

bool inside(const tri_type& t, const point& q) { return t.locate(q).status == loco::geometry::locate_status::inside; }

std::vector<point> make_drift(const fixture& f, bool reflect_at_hull, std::uint64_t seed) {
    loco::splitmix64 rng(seed);
    double diag = 0;
    for (std::size_t k = 0; k < 3; ++k) diag += (f.hi[k] - f.lo[k]) * (f.hi[k] - f.lo[k]);
    diag = std::sqrt(diag);
    const double step = 0.005 * diag;
    point x{}, v{{0, 0, 0}};
    // start near the centroid of a cell
    const auto c = f.tri->cell_vertices(0);
    for (std::size_t k = 0; k < 3; ++k) {
        x[k] = 0;
        for (int i = 0; i < 4; ++i) x[k] += 0.25 * f.pts[static_cast<std::size_t>(c[static_cast<std::size_t>(i)])][k];
    }
    std::vector<point> out;
    out.reserve(k_queries);
    while (out.size() < k_queries) {
        for (std::size_t k = 0; k < 3; ++k) v[k] = 0.9 * v[k] + 0.1 * (2 * rng.uniform01() - 1) * step * 2.6;
        point y = x;
        for (std::size_t k = 0; k < 3; ++k) y[k] += v[k];
        bool ok = true;
        for (std::size_t k = 0; k < 3; ++k) ok = ok && y[k] >= f.lo[k] && y[k] <= f.hi[k];
        if (reflect_at_hull) ok = ok && inside(*f.tri, y);
        if (!ok) {
            for (auto& c2 : v) c2 = -c2;
            continue;
        }
        x = y;
        out.push_back(x);
    }
    return out;
}

fixture make(std::size_t n) {
    fixture f;
    f.pts = n == 68 ? loco_bench::library_shaped() : loco_bench::random_cube(n, 777);
    f.tri = std::make_unique<tri_type>(std::move(tri_type::build(loco::span<const point>(f.pts.data(), f.pts.size()))).value());
    f.lo = f.hi = f.pts[0];
    for (const auto& p : f.pts)
        for (std::size_t k = 0; k < 3; ++k) f.lo[k] = std::min(f.lo[k], p[k]), f.hi[k] = std::max(f.hi[k], p[k]);
    f.drift = make_drift(f, true, 1);
    f.drift_bbox = make_drift(f, false, 2);
    loco::splitmix64 rng(3);
    while (f.random.size() < k_queries) {
        point q;
        for (std::size_t k = 0; k < 3; ++k) q[k] = f.lo[k] + (f.hi[k] - f.lo[k]) * rng.uniform01();
        if (inside(*f.tri, q)) f.random.push_back(q);
    }
    return f;
}

const fixture& get(std::size_t n) {
    static std::unique_ptr<fixture> f68, f1k, f100k;
    std::unique_ptr<fixture>& slot = n == 68 ? f68 : n == 1000 ? f1k : f100k;
    if (!slot) slot = std::make_unique<fixture>(make(n));
    return *slot;
}

void run(benchmark::State& state, const fixture& f, const std::vector<point>& qs, bool use_hint) {
    const tri_type& t = *f.tri;
    int hint = -1;
    long steps = 0;
    for (auto _ : state) {
        for (const auto& q : qs) {
            const auto loc = t.locate(q, use_hint ? hint : -1);
            hint = loc.cell;
            steps += loc.steps;
            benchmark::DoNotOptimize(loc.weights);
        }
    }
    const double nq = static_cast<double>(qs.size());
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(qs.size()));
    state.counters["ns_per_query"] =
        benchmark::Counter(nq * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["steps"] = static_cast<double>(steps) / (nq * static_cast<double>(state.iterations()));
}

void BM_locate_drift(benchmark::State& s) {
    const auto& f = get(static_cast<std::size_t>(s.range(0)));
    run(s, f, f.drift, true);
}
void BM_locate_drift_bbox(benchmark::State& s) {
    const auto& f = get(static_cast<std::size_t>(s.range(0)));
    run(s, f, f.drift_bbox, true);
}
void BM_locate_random(benchmark::State& s) {
    const auto& f = get(static_cast<std::size_t>(s.range(0)));
    run(s, f, f.random, true);
}
void BM_locate_cold(benchmark::State& s) {
    const auto& f = get(static_cast<std::size_t>(s.range(0)));
    run(s, f, f.random, false);
}

}  // namespace

BENCHMARK(BM_locate_drift)->Arg(68)->Arg(1000)->Arg(100000);
BENCHMARK(BM_locate_drift_bbox)->Arg(68)->Arg(1000)->Arg(100000);
BENCHMARK(BM_locate_random)->Arg(68)->Arg(1000)->Arg(100000);
BENCHMARK(BM_locate_cold)->Arg(68)->Arg(1000)->Arg(100000);
