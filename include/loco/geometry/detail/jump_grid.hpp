// Uniform jump grid over the bounding box of a triangulation's vertices (private to loco::geometry): each bucket
// holds a cell near its centre, the start of a walk for a query without a hint; and the scale at which a hint is
// too far from its query to walk from.
#ifndef LOCO_GEOMETRY_DETAIL_JUMP_GRID_HPP
#define LOCO_GEOMETRY_DETAIL_JUMP_GRID_HPP

#include <loco/core/rng.hpp>
#include <loco/core/strict_fp.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace loco::geometry::detail {

struct jump_grid {
    int n = 1;                    // buckets per axis
    double lo[3] = {0, 0, 0};     // bounding-box corner (subspace coordinates)
    double inv[3] = {0, 0, 0};    // buckets per unit length on each axis (0 on a flat axis)
    double far_inv[3] = {0, 0, 0};  // 1 / (extent per vertex^(1/D)): a hint farther than 1.5 of these jumps
    int far_n = 1;
    std::vector<int> cells;       // start cell of each bucket, x fastest

    // Buckets over the vertices pts (subspace coordinates, D used); start(q, c, rng) returns a finite cell near
    // point q, walking from cell c (the previous bucket's), with rng a SplitMix64 stream seeded from `seed`.
    template <int D, class StartCell>
    void build(const std::vector<std::array<double, 3>>& pts, std::uint64_t seed, StartCell&& start) {
        const std::size_t nv = pts.size();
        double hi[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k) {
            const std::size_t a = static_cast<std::size_t>(k);
            lo[k] = hi[k] = pts[0][a];
            for (const auto& p : pts) lo[k] = std::min(lo[k], p[a]), hi[k] = std::max(hi[k], p[a]);
        }
        // The far-hint scale: about one vertex per cell of a g^D lattice over the bounding box.
        const double per_vertex = std::max(1.0, static_cast<double>(nv));
        int g = static_cast<int>(std::floor(std::pow(per_vertex, 1.0 / D)));
        g = std::max(1, std::min(g, D == 3 ? 64 : D == 2 ? 512 : 65536));
        far_n = g;
        for (int k = 0; k < D; ++k) far_inv[k] = hi[k] > lo[k] ? g / (hi[k] - lo[k]) : 0.0;
        // Buckets: about one per vertex in 1D and 2D, one per 4 vertices in 3D (filling a bucket is a walk of a few
        // cells: at one per vertex, 4 % of a 3D build of 1e3 points; a cold walk from a bucket cell 1.6 times as far
        // away then costs about 1.4 times as much), at least 6 per axis in 3D, 8 in 2D (small sets: a cold query then
        // starts within about a bucket of its cell; 6^3 rather than 8^3 buckets keeps small builds cheap).
        if (D == 3) g = std::max(1, std::min(64, static_cast<int>(std::floor(std::cbrt(per_vertex / 4)))));
        g = std::max(D == 1 ? 1 : D == 3 ? 6 : 8, g);
        n = g;
        std::size_t total = 1;
        for (int k = 0; k < D; ++k) total *= static_cast<std::size_t>(g);
        cells.assign(total, 0);
        double w[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k) {
            inv[k] = hi[k] > lo[k] ? g / (hi[k] - lo[k]) : 0.0;
            w[k] = inv[k] > 0 ? 1.0 / inv[k] : 0.0;
        }
        splitmix64 rng(seed ^ 0x2545f4914f6cdd1dull);
        const std::size_t gs = static_cast<std::size_t>(g);
        const std::size_t nz = D == 3 ? gs : 1, ny = D >= 2 ? gs : 1;
        // The cell holding each bucket's centre, buckets in boustrophedon order (consecutive buckets are adjacent:
        // each walk is short).
        int c = 0;
        for (std::size_t z = 0; z < nz; ++z)
            for (std::size_t yy = 0; yy < ny; ++yy) {
                const std::size_t y = (z & 1) ? ny - 1 - yy : yy;
                for (std::size_t xx = 0; xx < gs; ++xx) {
                    const std::size_t x = ((z * ny + yy) & 1) ? gs - 1 - xx : xx;
                    const std::size_t ijk[3] = {x, y, z};
                    double q[3] = {0, 0, 0};
                    for (int k = 0; k < D; ++k) q[k] = lo[k] + (static_cast<double>(ijk[k]) + 0.5) * w[k];
                    c = start(static_cast<const double*>(q), c, rng);
                    cells[x + gs * (y + gs * z)] = c;
                }
            }
    }

    // Start cell of the bucket holding q (queries outside the box: the nearest bucket).
    template <int D>
    int cell_at(const double* q) const noexcept {
        std::size_t b = 0, mul = 1;
        for (int k = 0; k < D; ++k) {
            double t = (q[k] - lo[k]) * inv[k];
            int ik = t > 0 ? (t < n ? static_cast<int>(t) : n - 1) : 0;
            b += static_cast<std::size_t>(ik) * mul;
            mul *= static_cast<std::size_t>(n);
        }
        return cells[b];
    }
};

}  // namespace loco::geometry::detail

#endif
