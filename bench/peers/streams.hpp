// The one generator of the peer benchmark's inputs: point sets (bench/bench_point_sets.hpp, shared with the loco-only
// benchmarks) and query streams inside the convex hull. `inside(q)` decides hull membership; main.cpp passes "both
// peers locate q inside", so neither peer is handed a query on which the two would do different work (outside the
// hull, loco clamps to the nearest hull point and CGAL reports an infinite cell).
#ifndef LOCO_BENCH_PEERS_STREAMS_HPP
#define LOCO_BENCH_PEERS_STREAMS_HPP

#include "bench_point_sets.hpp"
#include "peer.hpp"

#include <loco/core/rng.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace loco_peers {

using loco_bench::grid10;
using loco_bench::library_shaped;
using loco_bench::random_cube;

constexpr std::size_t k_stream_length = 4096;

struct box {
    point3 lo, hi;
};

inline box bounds(const std::vector<point3>& pts) {
    box b{pts.front(), pts.front()};
    for (const point3& p : pts)
        for (std::size_t k = 0; k < 3; ++k) b.lo[k] = std::min(b.lo[k], p[k]), b.hi[k] = std::max(b.hi[k], p[k]);
    return b;
}

// Uniform in the bounding box, kept when inside(q).
template <class Inside>
std::vector<point3> random_stream(const std::vector<point3>& pts, Inside&& inside, std::uint64_t seed) {
    const box b = bounds(pts);
    loco::splitmix64 rng(seed);
    std::vector<point3> out;
    while (out.size() < k_stream_length) {
        point3 q;
        for (std::size_t k = 0; k < 3; ++k) q[k] = b.lo[k] + (b.hi[k] - b.lo[k]) * rng.uniform01();
        if (inside(q)) out.push_back(q);
    }
    return out;
}

// A low-pass random walk from a random inside point: velocity v <- 0.9 v + 0.1 u per query, u uniform in
// +-2.6 s per axis with s = 0.5 % of the bounding-box diagonal (stationary mean |v| about s); the velocity is
// reversed whenever the next point would leave the hull.
template <class Inside>
std::vector<point3> drift_stream(const std::vector<point3>& pts, Inside&& inside, std::uint64_t seed) {
    const box b = bounds(pts);
    double diag = 0;
    for (std::size_t k = 0; k < 3; ++k) diag += (b.hi[k] - b.lo[k]) * (b.hi[k] - b.lo[k]);
    const double step = 0.005 * std::sqrt(diag);
    loco::splitmix64 rng(seed);
    point3 x = random_stream(pts, inside, seed + 1000).front(), v{{0, 0, 0}};
    std::vector<point3> out;
    out.reserve(k_stream_length);
    int stuck = 0;
    while (out.size() < k_stream_length) {
        for (std::size_t k = 0; k < 3; ++k) v[k] = 0.9 * v[k] + 0.1 * (2 * rng.uniform01() - 1) * 2.6 * step;
        point3 y;
        for (std::size_t k = 0; k < 3; ++k) y[k] = x[k] + v[k];
        if (!inside(y)) {
            for (double& c : v) c = -c;
            if (++stuck > 64) v = {{0, 0, 0}}, stuck = 0;  // a corner: restart the walk's velocity
            continue;
        }
        stuck = 0;
        x = y;
        out.push_back(x);
    }
    return out;
}

}  // namespace loco_peers

#endif
