// Delaunay triangulation of 1..3-dimensional point sets (incremental Bowyer-Watson with an infinite vertex) and
// walking point location with nearest-hull-point clamping: the control space of loco's runtime (DESIGN.md 6).
//
// Build (offline, allocates, returns loco::result):
//   * Input: span of 3D points (float or double; float coordinates are promoted to double, exactly). All
//     coordinates must be finite (else error invalid_argument naming the index). The triangulation works on the
//     coordinates it is given: callers scale axes of different units before building.
//   * Duplicate policy (options::duplicates): `merge` (default) keeps the first occurrence (smallest input index) of
//     each exactly equal point as the representative and records every other index in merged(); a location names
//     representatives only. `reject` returns error invalid_argument naming the first duplicate pair.
//   * Affine dimension 0..3 is detected exactly (exact orientation predicates). Dimension 3: Delaunay in the input
//     coordinates. Dimension 2: Delaunay in the plane; when the plane is axis-aligned (one coordinate constant) the
//     two other coordinates are used exactly (x,y / y,z / z,x in that cyclic order), else an orthonormal frame of
//     the plane is used and the in-plane coordinates are rounded once (the triangulation is exactly Delaunay for
//     those coordinates; points that coincide after that rounding are merged as duplicates). Dimension 1: segments
//     in order along the line (exact). Dimension 0 (one distinct point): one cell with that vertex.
//   * Cospherical / cocircular ties are broken by a symbolic perturbation (predicates.hpp), so every cell has
//     non-zero volume and the result is a Delaunay triangulation (no vertex strictly inside any circumsphere).
//   * Insertion order: BRIO rounds (Amenta, Choi, Rote 2003; each point joins a round at random, SplitMix64), each
//     round in Hilbert order (detail/spatial_sort.hpp); each point is located by a walk from the previous insertion
//     and inserted by Bowyer-Watson (detail/insertion.hpp).
//
// Locate (per frame: noexcept, no allocation, deterministic): a visibility walk (detail/walk.hpp) from `hint` (the
// cell of the previous location, or -1 for "none": then a start cell is taken from a uniform jump grid built with the
// triangulation, detail/jump_grid.hpp, whose buckets hold a cell near their centre; a hint cell that a query is
// outside of and more than about one cell away from is replaced by the grid's cell too), with exact signs where the
// floating-point filters cannot decide. A step cap (options::max_walk_steps) falls back to a brute-force scan of all
// cells, which still returns the right answer. In 3D a hinted query is first tried against the hint cell's
// precomputed barycentric frame (detail/cell_frame.hpp, options::cell_frames): when that certifies the query strictly
// inside, its weights are the answer (the walk would stop there at once; weights within 1e-13 of the exact ones).
//   * Inside the hull: status inside, the cell, barycentric weights (each in [0, 1], sum 1), point = the query.
//   * Outside the hull: status clamped, point = the nearest point of the hull (Euclidean, in the triangulation's
//     coordinates), found by a descent over hull facets (detail/hull_projection.hpp); the cell is the finite cell
//     behind that hull facet and the weight of its vertex off the facet is 0.
//   * Dimension < 3: the query is projected orthogonally onto the affine hull first; it is `inside` only when it
//     lies in the hull of the points and on their affine hull (exactly for axis-aligned subspaces, within
//     64 eps * (|q| + extent) otherwise), else clamped.
//   * Dimension 0: the one vertex with weight 1, status inside if the query equals it exactly, else clamped.
//   * Non-finite query: status rejected, nothing else set.
//
// Cell ids: cells 0 .. cell_count()-1 are the finite cells (cell_vertices(i)), larger ids are internal infinite cells;
// location::cell is always a finite cell id (-1 when rejected), to be passed back as the next hint.
// Threading: a built triangulation is immutable; locate may be called from any number of threads.
// verify() (verify.hpp) checks the invariants above with exact predicates.
#ifndef LOCO_GEOMETRY_TRIANGULATION_HPP
#define LOCO_GEOMETRY_TRIANGULATION_HPP

#include <loco/core/result.hpp>
#include <loco/core/rng.hpp>
#include <loco/core/span.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/geometry/detail/cell_complex.hpp>
#include <loco/geometry/detail/cell_frame.hpp>
#include <loco/geometry/detail/insertion.hpp>
#include <loco/geometry/detail/jump_grid.hpp>
#include <loco/geometry/detail/spatial_sort.hpp>
#include <loco/geometry/detail/subspace.hpp>
#include <loco/geometry/detail/walk.hpp>
#include <loco/geometry/location.hpp>
#include <loco/geometry/predicates.hpp>
#include <loco/geometry/verify.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace loco::geometry {

enum class duplicate_policy : std::uint8_t {
    merge,   // keep the smallest input index of each group of equal points; the others are listed by merged()
    reject,  // build fails (invalid_argument) naming the first duplicate pair
};

template <class Scalar>
class triangulation {
    static_assert(std::is_same<Scalar, float>::value || std::is_same<Scalar, double>::value,
                  "loco::geometry::triangulation: Scalar is float or double");

public:
    using point_type = std::array<Scalar, 3>;

    struct options {
        duplicate_policy duplicates = duplicate_policy::merge;
        std::uint64_t seed = 0x6c6f636f2d67656full;  // BRIO shuffle and walk face order (deterministic)
        int max_walk_steps = 0;                     // locate's step cap before the brute-force fallback; 0 = auto
        bool spatial_sort = true;                   // BRIO + Hilbert insertion order (false: input order)
        bool cell_frames = true;  // 3D, at most 2^17 cells: per-cell barycentric frames (88 bytes each) that answer
                                  // a hinted query inside its hint cell without the walk (same status, cell,
                                  // vertices, steps and point; weights within 1e-13 of the exact ones, the walk's
                                  // within 1.25e-13)
    };

    triangulation() = default;

    // Offline: allocates; detects the affine dimension 0..3 of the points and triangulates in that subspace.
    static result<triangulation> build(span<const point_type> points, const options& opt = {}) {
        triangulation t;
        t.m_options = opt;
        if (auto s = t.build_impl(points); !s) return s.err();
        return t;
    }

    int dimension() const noexcept { return m_dim; }
    std::size_t point_count() const noexcept { return m_point_count; }
    std::size_t vertex_count() const noexcept { return m_cx.input_of_vertex.size(); }  // distinct points
    std::size_t cell_count() const noexcept { return m_dim == 0 ? (m_point_count ? 1u : 0u) : m_cx.finite; }
    // Input indices of a finite cell, positively oriented (in the subspace frame for dimension < 3).
    std::array<int, 4> cell_vertices(std::size_t finite_cell) const noexcept {
        std::array<int, 4> r{{-1, -1, -1, -1}};
        if (m_dim == 0) {
            if (finite_cell == 0 && !m_cx.input_of_vertex.empty()) r[0] = m_cx.input_of_vertex[0];
            return r;
        }
        if (finite_cell >= m_cx.finite) return r;
        const detail::cell& c = m_cx.cells[finite_cell];
        for (int i = 0; i <= m_dim; ++i) r[static_cast<std::size_t>(i)] = m_cx.input_of_vertex[idx(c.v[i])];
        return r;
    }
    // (duplicate input index, representative input index) for every merged point, by duplicate index.
    const std::vector<std::pair<int, int>>& merged() const noexcept { return m_merged; }
    // Representative input index of input point i (i itself unless merged).
    int representative(std::size_t input_index) const noexcept {
        return input_index < m_vertex_of_input.size()
                   ? m_cx.input_of_vertex[idx(m_vertex_of_input[input_index])]
                   : -1;
    }
    // Number of hull facets (infinite cells); 2 in dimension 1, 0 in dimension 0.
    std::size_t hull_facet_count() const noexcept { return m_dim == 0 ? 0u : m_cx.cells.size() - m_cx.finite; }

    // Orientation of every finite cell, neighbour symmetry, convexity of the hull and the empty-circumsphere property
    // (exact predicates, no perturbation: no vertex strictly inside; by Delaunay's lemma checked across every
    // interior facet), every distinct point being a vertex: geometry::verify (verify.hpp).
    status_result verify() const { return geometry::verify(*this); }

    // Per frame: noexcept, no allocation. Walk from `hint` (previous location.cell, or -1). Outside the hull →
    // nearest hull point, status clamped. Off the affine hull in lower dimension → projected onto it first (clamped).
    location<Scalar> locate(const std::array<Scalar, 3>& query, int hint = -1) const noexcept {
        location<Scalar> loc;
        if (!(std::isfinite(query[0]) && std::isfinite(query[1]) && std::isfinite(query[2]))) return loc;
        if (m_point_count == 0) return loc;
        const std::array<double, 3> q{{static_cast<double>(query[0]), static_cast<double>(query[1]),
                                       static_cast<double>(query[2])}};
        if (m_dim == 0) {
            loc.cell = 0;
            loc.vertices[0] = m_cx.input_of_vertex[0];
            loc.weights[0] = Scalar(1);
            const auto& p = m_cx.pts3[0];
            loc.status = (p == q) ? locate_status::inside : locate_status::clamped;
            for (std::size_t k = 0; k < 3; ++k) loc.point[k] = static_cast<Scalar>(p[k]);
            return loc;
        }
        if (m_dim == 3) return locate_d<3>(q.data(), q, hint, true);
        double sub[3] = {0, 0, 0};
        const bool on_subspace = m_frame.project(q, sub);
        return m_dim == 2 ? locate_d<2>(sub, q, hint, on_subspace) : locate_d<1>(sub, q, hint, on_subspace);
    }

private:
    template <class S>
    friend status_result verify(const triangulation<S>& t);

    static std::size_t idx(int i) noexcept { return static_cast<std::size_t>(i); }

    options m_options{};
    int m_dim = 0;
    std::size_t m_point_count = 0;
    detail::cell_complex m_cx;          // vertices (subspace and input coordinates) and cells
    std::vector<int> m_vertex_of_input;  // vertex of each input point
    std::vector<std::pair<int, int>> m_merged;
    int m_max_steps = 0;
    detail::subspace_frame m_frame;  // coordinates of the affine hull (dimension 1, 2)
    detail::jump_grid m_grid;        // start cells of cold queries
    std::vector<detail::cell_frame> m_frames;  // D = 3: frame of each finite cell, or empty (cell_frame.hpp)

    template <int D>
    location<Scalar> locate_d(const double* q, const std::array<double, 3>& q3, int hint,
                              bool on_subspace) const noexcept {
        return detail::locate_walk<D, Scalar>(m_cx, m_grid, m_frames, m_options.seed, m_max_steps, q, q3, hint,
                                              on_subspace);
    }

    // Input checks, duplicate merging, affine dimension and subspace coordinates; then build_d.
    status_result build_impl(span<const point_type> points) {
        m_point_count = points.size();
        if (points.empty()) return make_error(error_code::invalid_argument, "triangulation: no points");
        if (points.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / 8))
            return make_error(error_code::invalid_argument, "triangulation: too many points");
        const std::size_t n = points.size();
        std::vector<std::array<double, 3>> in(n);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t k = 0; k < 3; ++k) {
                in[i][k] = static_cast<double>(points[i][k]);
                if (!std::isfinite(in[i][k]))
                    return make_error(error_code::invalid_argument,
                                      "triangulation: point " + std::to_string(i) + " has a non-finite coordinate");
            }
        // Duplicates: sort by a hash of the coordinates (equal points, -0 and +0 included, hash equally), then by
        // the coordinates and the index; equal points are then adjacent and merge to the smallest index.
        auto coord_hash = [](const std::array<double, 3>& p) noexcept {
            std::uint64_t h = 0x9e3779b97f4a7c15ull;
            for (std::size_t k = 0; k < 3; ++k) {
                const double x = p[k] + 0.0;  // -0 -> +0
                std::uint64_t b;
                std::memcpy(&b, &x, sizeof b);
                h = (h ^ b) * 0xbf58476d1ce4e5b9ull;
                h ^= h >> 31;
            }
            return h;
        };
        std::vector<std::pair<std::uint64_t, int>> order(n);
        auto by_point = [&](const std::pair<std::uint64_t, int>& a, const std::pair<std::uint64_t, int>& b) {
            if (a.first != b.first) return a.first < b.first;
            const auto& pa = in[idx(a.second)];
            const auto& pb = in[idx(b.second)];
            if (pa != pb) return pa < pb;
            return a.second < b.second;
        };
        if (n < detail::k_radix_min) {
            for (std::size_t i = 0; i < n; ++i) order[i] = {coord_hash(in[i]), static_cast<int>(i)};
            std::sort(order.begin(), order.end(), by_point);
        } else {
            // Large sets: a stable radix sort on the top 33 bits of the hash (index order within equal keys), then
            // each run of equal keys (equal points, rare collisions) sorted by point and index.
            for (std::size_t i = 0; i < n; ++i) order[i] = {coord_hash(in[i]) >> 31, static_cast<int>(i)};
            detail::radix_sort(order, 33);
            for (std::size_t s0 = 0, s1 = 0; s0 < n; s0 = s1) {
                for (s1 = s0 + 1; s1 < n && order[s1].first == order[s0].first; ++s1) {
                }
                if (s1 - s0 > 1)
                    std::sort(order.begin() + static_cast<std::ptrdiff_t>(s0),
                              order.begin() + static_cast<std::ptrdiff_t>(s1), by_point);
            }
        }
        std::vector<int> rep(n);
        for (std::size_t s = 0; s < n; ++s) {
            const int i = order[s].second;
            const int prev = s > 0 ? order[s - 1].second : -1;
            rep[idx(i)] = (prev >= 0 && in[idx(prev)] == in[idx(i)]) ? rep[idx(prev)] : i;
        }
        m_vertex_of_input.assign(n, -1);
        m_cx.input_of_vertex.reserve(n);
        m_cx.pts3.reserve(n);
        for (std::size_t i = 0; i < n; ++i) {
            if (rep[i] != static_cast<int>(i)) {
                if (m_options.duplicates == duplicate_policy::reject)
                    return make_error(error_code::invalid_argument,
                                      "triangulation: points " + std::to_string(rep[i]) + " and " + std::to_string(i) +
                                          " are equal (duplicate_policy::reject)");
                m_merged.emplace_back(static_cast<int>(i), rep[i]);
                m_vertex_of_input[i] = m_vertex_of_input[idx(rep[i])];
                continue;
            }
            m_vertex_of_input[i] = static_cast<int>(m_cx.input_of_vertex.size());
            m_cx.input_of_vertex.push_back(static_cast<int>(i));
            m_cx.pts3.push_back(in[i]);
        }
        double lo[3], hi[3];
        for (int k = 0; k < 3; ++k) lo[k] = hi[k] = m_cx.pts3[0][idx(k)];
        for (const auto& p : m_cx.pts3)
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], p[idx(k)]);
                hi[k] = std::max(hi[k], p[idx(k)]);
            }
        m_frame.extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
        const detail::affine_dimension affine = detail::detect_dimension(m_cx.pts3);
        m_dim = affine.dim;
        if (m_dim == 0) {
            m_cx.pts = m_cx.pts3;
            return {};
        }
        m_frame.make(m_cx.pts3, affine, m_cx.pts);
        if (m_dim == 1) return build_d<1>();
        if (m_dim == 2) return build_d<2>();
        return build_d<3>();
    }

    // Merges vertices whose subspace coordinates coincide (only possible after rounding in a general 2D frame).
    void merge_subspace_duplicates() {
        const std::size_t nv = m_cx.pts.size();
        std::vector<int> ord(nv);
        for (std::size_t i = 0; i < nv; ++i) ord[i] = static_cast<int>(i);
        std::sort(ord.begin(), ord.end(), [&](int a, int b) {
            if (m_cx.pts[idx(a)] != m_cx.pts[idx(b)]) return m_cx.pts[idx(a)] < m_cx.pts[idx(b)];
            return a < b;
        });
        std::vector<int> remap(nv, -1);
        bool any = false;
        for (std::size_t s = 1; s < nv; ++s)
            if (m_cx.pts[idx(ord[s])] == m_cx.pts[idx(ord[s - 1])]) {
                const int r = remap[idx(ord[s - 1])] >= 0 ? remap[idx(ord[s - 1])] : ord[s - 1];
                remap[idx(ord[s])] = r;
                any = true;
            }
        if (!any) return;
        std::vector<int> newid(nv, -1);
        std::vector<std::array<double, 3>> pts, pts3;
        std::vector<int> inp;
        for (std::size_t v = 0; v < nv; ++v)
            if (remap[v] < 0) {
                newid[v] = static_cast<int>(pts.size());
                pts.push_back(m_cx.pts[v]);
                pts3.push_back(m_cx.pts3[v]);
                inp.push_back(m_cx.input_of_vertex[v]);
            }
        for (std::size_t v = 0; v < nv; ++v)
            if (remap[v] >= 0) {
                newid[v] = newid[idx(remap[v])];
                m_merged.emplace_back(m_cx.input_of_vertex[v], m_cx.input_of_vertex[idx(remap[v])]);
            }
        for (auto& vi : m_vertex_of_input) vi = newid[idx(vi)];
        std::sort(m_merged.begin(), m_merged.end());
        m_cx.pts.swap(pts);
        m_cx.pts3.swap(pts3);
        m_cx.input_of_vertex.swap(inp);
    }

    // Delaunay triangulation of the subspace coordinates (D = dimension), its step cap and jump grid.
    template <int D>
    status_result build_d() {
        if (m_dim == 2 && !m_frame.axis_aligned) merge_subspace_duplicates();
        int s[4] = {0, 0, 0, 0};
        if (!detail::find_simplex<D>(m_cx, s))
            return make_error(error_code::degenerate,
                              "triangulation: the points are (nearly) lower-dimensional after projection onto their "
                              "plane; scale the coordinates or remove near-duplicates");
        detail::make_initial_cells<D>(m_cx, s);
        std::vector<int> ord = detail::brio_order<D>(m_cx.pts, s, m_options.spatial_sort, m_options.seed);
        renumber<D>(s, ord);  // vertex ids in insertion order: coordinates of consecutive insertions are adjacent
        detail::insert_all<D>(m_cx, ord, m_options.seed);
        m_max_steps = m_options.max_walk_steps > 0 ? m_options.max_walk_steps
                                                   : static_cast<int>(std::min<std::size_t>(
                                                         4 * m_cx.cells.size() + 64,
                                                         static_cast<std::size_t>(std::numeric_limits<int>::max())));
        m_grid.build<D>(m_cx);
        if constexpr (D == 3)
            if (m_options.cell_frames) m_frames = detail::make_frames(m_cx);
        return {};
    }

    // Renumbers the vertices as simplex s then `ord` (their insertion order), and s and ord to match.
    template <int D>
    void renumber(int* s, std::vector<int>& ord) {
        const std::size_t nv = m_cx.pts.size();
        std::vector<int> newid(nv, -1), oldid;
        oldid.reserve(nv);
        for (int k = 0; k <= D; ++k) oldid.push_back(s[k]);
        for (int v : ord) oldid.push_back(v);
        for (std::size_t i = 0; i < nv; ++i) newid[idx(oldid[i])] = static_cast<int>(i);
        std::vector<std::array<double, 3>> pts(nv), pts3(nv);
        std::vector<int> inp(nv);
        for (std::size_t i = 0; i < nv; ++i) {
            pts[i] = m_cx.pts[idx(oldid[i])];
            pts3[i] = m_cx.pts3[idx(oldid[i])];
            inp[i] = m_cx.input_of_vertex[idx(oldid[i])];
        }
        m_cx.pts.swap(pts);
        m_cx.pts3.swap(pts3);
        m_cx.input_of_vertex.swap(inp);
        for (auto& vi : m_vertex_of_input) vi = newid[idx(vi)];
        for (auto& c : m_cx.cells)
            for (int k = 0; k <= D; ++k)
                if (c.v[k] >= 0) c.v[k] = newid[idx(c.v[k])];
        for (int k = 0; k <= D; ++k) s[k] = k;
        for (std::size_t i = 0; i < ord.size(); ++i) ord[i] = static_cast<int>(i) + D + 1;
    }
};

}  // namespace loco::geometry

#endif
