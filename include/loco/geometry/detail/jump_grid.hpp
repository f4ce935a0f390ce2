// Uniform jump grid over the bounding box of a triangulation's vertices (private to loco::geometry): each bucket
// holds a cell near its centre, the start of a walk for a query without a hint; and the scale at which a hint is
// too far from its query to walk from.
#ifndef LOCO_GEOMETRY_DETAIL_JUMP_GRID_HPP
#define LOCO_GEOMETRY_DETAIL_JUMP_GRID_HPP

#include <loco/core/strict_fp.hpp>
#include <loco/geometry/detail/cell_complex.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace loco::geometry::detail {

struct jump_grid {
    int n = 1;                    // buckets per axis
    double lo[3] = {0, 0, 0};     // bounding-box corner (subspace coordinates)
    double inv[3] = {0, 0, 0};    // buckets per unit length on each axis (0 on a flat axis)
    double far_inv[3] = {0, 0, 0};  // 1 / (extent per vertex^(1/D)): a hint farther than 1.5 of these jumps
    int far_n = 1;
    std::vector<int> cells;       // start cell of each bucket, x fastest

    // Buckets over the vertices of cx (subspace coordinates, D used) after a build: each bucket gets the finite cell
    // whose centroid is nearest the bucket's centre among the cells whose centroids lie in it (the lowest index on
    // a tie); a bucket with no centroid gets the cell of the nearest bucket that has one (breadth first over the
    // buckets' axis neighbours, in index order). No predicate and no walk: O(cells + buckets), deterministic.
    template <int D>
    void build(const cell_complex& cx) {
        const std::vector<std::array<double, 3>>& pts = cx.pts;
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
        // Buckets: about one per vertex, at least 8 per axis in 2D and 3D (small sets: a cold query then starts within
        // about a bucket of its cell).
        g = std::max(D == 1 ? 1 : 8, g);
        n = g;
        std::size_t total = 1;
        for (int k = 0; k < D; ++k) total *= static_cast<std::size_t>(g);
        double w[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k) {
            inv[k] = hi[k] > lo[k] ? g / (hi[k] - lo[k]) : 0.0;
            w[k] = inv[k] > 0 ? 1.0 / inv[k] : 0.0;
        }
        cells.assign(total, -1);
        std::vector<double> best(total, std::numeric_limits<double>::infinity());
        const std::size_t gs = static_cast<std::size_t>(g);
        for (std::size_t c = 0; c < cx.finite; ++c) {
            double q[3] = {0, 0, 0};
            for (int i = 0; i <= D; ++i) {
                const double* p = cx.P(cx.cells[c].v[i]);
                for (int k = 0; k < D; ++k) q[k] += p[k];
            }
            std::size_t b = 0, mul = 1;
            double d2 = 0;
            for (int k = 0; k < D; ++k) {
                q[k] *= 1.0 / (D + 1);
                const std::size_t ik = bucket_of(q[k], k);
                const double d = q[k] - (lo[k] + (static_cast<double>(ik) + 0.5) * w[k]);
                d2 += d * d;
                b += ik * mul;
                mul *= gs;
            }
            if (cells[b] < 0 || d2 < best[b]) best[b] = d2, cells[b] = static_cast<int>(c);  // d2 may be inf
        }
        struct bucket {
            std::size_t b;
            std::size_t ijk[3];
        };
        std::vector<bucket> queue;
        queue.reserve(total);
        for (std::size_t z = 0, b = 0; z < (D == 3 ? gs : 1); ++z)
            for (std::size_t y = 0; y < (D >= 2 ? gs : 1); ++y)
                for (std::size_t x = 0; x < gs; ++x, ++b)
                    if (cells[b] >= 0) queue.push_back({b, {x, y, z}});
        if (queue.empty()) {  // no finite cell: not after a successful build
            cells.assign(total, 0);
            return;
        }
        for (std::size_t head = 0; head < queue.size(); ++head) {
            const bucket e = queue[head];
            std::size_t mul = 1;
            for (int k = 0; k < D; ++k, mul *= gs) {
                const std::size_t ik = e.ijk[k];
                if (ik > 0 && cells[e.b - mul] < 0) {
                    cells[e.b - mul] = cells[e.b];
                    queue.push_back(e);
                    queue.back().b -= mul, --queue.back().ijk[k];
                }
                if (ik + 1 < gs && cells[e.b + mul] < 0) {
                    cells[e.b + mul] = cells[e.b];
                    queue.push_back(e);
                    queue.back().b += mul, ++queue.back().ijk[k];
                }
            }
        }
    }

    // Start cell of the bucket holding q (queries outside the box: the nearest bucket).
    template <int D>
    int cell_at(const double* q) const noexcept {
        std::size_t b = 0, mul = 1;
        for (int k = 0; k < D; ++k) {
            b += bucket_of(q[k], k) * mul;
            mul *= static_cast<std::size_t>(n);
        }
        return cells[b];
    }

    // Bucket index of coordinate x on axis k, clamped to [0, n).
    std::size_t bucket_of(double x, int k) const noexcept {
        const double t = (x - lo[k]) * inv[k];
        return static_cast<std::size_t>(t > 0 ? (t < n ? static_cast<int>(t) : n - 1) : 0);
    }
};

}  // namespace loco::geometry::detail

#endif
