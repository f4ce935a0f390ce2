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
//   * Spatial sorting: BRIO rounds (Amenta, Choi, Rote 2003; each point joins a round at random, SplitMix64), each
//     round in Hilbert order (keys just fine enough to separate the points; fewer than 256 points: one round in
//     random order); each point is located by a walk from the previous insertion and inserted by a conflict-region
//     search (per-cell marks, no sets; semi-static in-sphere filter first) whose new cells are linked through a small
//     table of directed cavity-boundary edges (3D; lower dimensions and huge cavities: by turning around their
//     ridges through the dead conflict cells).
//
// Locate (per frame: noexcept, no allocation, deterministic): a visibility walk from `hint` (the cell of the previous
// location, or -1 for "none": then a start cell is taken from a uniform jump grid built with the triangulation, whose
// buckets hold the cell of their centre; a hint cell that a query is outside of and more than about one cell away
// from is replaced by the grid's cell too). In 3D the four orientations of a cell are evaluated at once (shared 2x2 minors, a
// semi-static filter, then Shewchuk's per-orientation bounds when needed) and reused as the barycentric weights; the
// facet the walk came through is not tested again, and among the facets the query certainly lies beyond one is chosen
// by a SplitMix64 stream (lower dimensions: faces tried from a SplitMix64-chosen start). Undecided signs are settled
// exactly. A step cap (options::max_walk_steps) falls back to a brute-force scan of all cells, which still returns
// the right answer.
//   * Inside the hull: status inside, the cell, barycentric weights (each in [0, 1], sum 1), point = the query.
//   * Outside the hull: status clamped, point = the nearest point of the hull (Euclidean, in the triangulation's
//     coordinates), found by a descent over hull facets (facets visible from the query, moving to a strictly closer
//     facet through the edge or vertex that holds the current closest point) with a brute-force fallback; the cell
//     is the finite cell behind that hull facet and the weights of its vertex off the facet is 0.
//   * Dimension < 3: the query is projected orthogonally onto the affine hull first; it is `inside` only when it
//     lies in the hull of the points and on their affine hull (exactly for axis-aligned subspaces, within
//     64 eps * (|q| + extent) otherwise), else clamped.
//   * Dimension 0: the one vertex with weight 1, status inside if the query equals it exactly, else clamped.
//   * Non-finite query: status rejected, nothing else set.
//
// Cell ids: cells 0 .. cell_count()-1 are the finite cells (cell_vertices(i)), larger ids are internal infinite cells;
// location::cell is always a finite cell id (-1 when rejected), to be passed back as the next hint.
// Threading: a built triangulation is immutable; locate may be called from any number of threads.
#ifndef LOCO_GEOMETRY_TRIANGULATION_HPP
#define LOCO_GEOMETRY_TRIANGULATION_HPP

#include <loco/core/result.hpp>
#include <loco/core/rng.hpp>
#include <loco/core/span.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/geometry/predicates.hpp>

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

enum class locate_status : std::uint8_t { inside, clamped, rejected };  // rejected = non-finite query, nothing changed

inline const char* to_string(locate_status s) noexcept {
    return s == locate_status::inside ? "inside" : (s == locate_status::clamped ? "clamped" : "rejected");
}

enum class duplicate_policy : std::uint8_t {
    merge,   // keep the smallest input index of each group of equal points; the others are listed by merged()
    reject,  // build fails (invalid_argument) naming the first duplicate pair
};

template <class Scalar>
struct location {
    int cell = -1;                                 // finite cell id: pass back as the next query's hint; -1 = none
    std::array<int, 4> vertices{{-1, -1, -1, -1}};  // INPUT point indices of the cell (dimension()+1 used, rest -1)
    std::array<Scalar, 4> weights{};               // barycentric weights, each in [0,1], sum 1 (0 for unused slots)
    std::array<Scalar, 3> point{};                 // the point the weights reconstruct: the query if inside, else
                                                   // the nearest hull point
    locate_status status = locate_status::rejected;
    int steps = 0;                                 // walk steps taken (diagnostics)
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
    std::size_t vertex_count() const noexcept { return m_input_of_vertex.size(); }  // distinct points
    std::size_t cell_count() const noexcept { return m_dim == 0 ? (m_point_count ? 1u : 0u) : m_finite; }
    // Input indices of a finite cell, positively oriented (in the subspace frame for dimension < 3).
    std::array<int, 4> cell_vertices(std::size_t finite_cell) const noexcept {
        std::array<int, 4> r{{-1, -1, -1, -1}};
        if (m_dim == 0) {
            if (finite_cell == 0 && !m_input_of_vertex.empty()) r[0] = m_input_of_vertex[0];
            return r;
        }
        if (finite_cell >= m_finite) return r;
        const cell& c = m_cells[finite_cell];
        for (int i = 0; i <= m_dim; ++i) r[static_cast<std::size_t>(i)] = m_input_of_vertex[idx(c.v[i])];
        return r;
    }
    // (duplicate input index, representative input index) for every merged point, by duplicate index.
    const std::vector<std::pair<int, int>>& merged() const noexcept { return m_merged; }
    // Representative input index of input point i (i itself unless merged).
    int representative(std::size_t input_index) const noexcept {
        return input_index < m_vertex_of_input.size()
                   ? m_input_of_vertex[idx(m_vertex_of_input[input_index])]
                   : -1;
    }
    // Number of hull facets (infinite cells); 2 in dimension 1, 0 in dimension 0.
    std::size_t hull_facet_count() const noexcept { return m_dim == 0 ? 0u : m_cells.size() - m_finite; }

    // Orientation of every finite cell, neighbour symmetry, convexity of the hull and the empty-circumsphere property
    // (exact predicates, no perturbation: no vertex strictly inside; by Delaunay's lemma checked across every
    // interior facet), every distinct point being a vertex.
    status_result verify() const {
        if (m_dim == 0) return m_point_count ? status_result{} : fail("empty triangulation");
        switch (m_dim) {
            case 1: return verify_d<1>();
            case 2: return verify_d<2>();
            default: return verify_d<3>();
        }
    }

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
            loc.vertices[0] = m_input_of_vertex[0];
            loc.weights[0] = Scalar(1);
            const auto& p = m_pts3[0];
            loc.status = (p == q) ? locate_status::inside : locate_status::clamped;
            for (std::size_t k = 0; k < 3; ++k) loc.point[k] = static_cast<Scalar>(p[k]);
            return loc;
        }
        if (m_dim == 3) return locate_d<3>(q.data(), q, hint, true);
        double sub[3] = {0, 0, 0};
        const bool on_subspace = project(q, sub);
        return m_dim == 2 ? locate_d<2>(sub, q, hint, on_subspace) : locate_d<1>(sub, q, hint, on_subspace);
    }

private:
    struct cell {
        int v[4];  // vertex ids (internal, -1 = infinite vertex); positively oriented
        int n[4];  // n[i]: neighbour cell across the facet opposite v[i]
    };
    static constexpr int k_inf = -1;
    static std::size_t idx(int i) noexcept { return static_cast<std::size_t>(i); }
    static void sort_small(int* a, int n) noexcept {  // n <= 3
        for (int i = 1; i < n; ++i)
            for (int j = i; j > 0 && a[j] < a[j - 1]; --j) std::swap(a[j], a[j - 1]);
    }
    static status_result fail(const std::string& what) { return make_error(error_code::degenerate, "triangulation: " + what); }

    // ---- state ----
    options m_options{};
    int m_dim = 0;
    std::size_t m_point_count = 0;
    std::vector<std::array<double, 3>> m_pts;   // vertex coordinates in the subspace frame (m_dim used)
    std::vector<std::array<double, 3>> m_pts3;  // vertex coordinates in the input space
    std::vector<int> m_input_of_vertex;         // representative input index of each vertex
    std::vector<int> m_vertex_of_input;         // vertex of each input point
    std::vector<std::pair<int, int>> m_merged;
    std::vector<cell> m_cells;  // [0, m_finite) finite, then infinite
    std::size_t m_finite = 0;
    int m_max_steps = 0;
    // subspace frame (m_dim 1, 2)
    bool m_axis_aligned = true;
    int m_axis[2] = {0, 1};                       // axis-aligned: input axes giving the subspace coordinates
    std::array<double, 3> m_origin{{0, 0, 0}};   // general frame: origin and orthonormal directions
    std::array<double, 3> m_dir[2]{{{1, 0, 0}}, {{0, 1, 0}}};
    double m_extent = 0;                          // largest bounding-box side (input space)
    // jump grid over the subspace bounding box (cold queries)
    int m_grid_n = 1;
    double m_grid_lo[3] = {0, 0, 0};
    double m_grid_inv[3] = {0, 0, 0};
    double m_far_inv[3] = {0, 0, 0};  // 1 / (extent per vertex^(1/D)): a hint farther than 1.5 of these jumps
    int m_far_n = 1;
    std::vector<int> m_grid;

    // ---- helpers ----
    const double* P(int v) const noexcept { return m_pts[idx(v)].data(); }
    template <int D>
    static int inf_pos(const cell& c) noexcept {
        for (int i = 0; i <= D; ++i)
            if (c.v[i] == k_inf) return i;
        return -1;
    }
    // Orientation of cell c with its vertex i replaced by point q (exact sign).
    template <int D>
    int orient_with(const cell& c, int i, const double* q) const noexcept {
        const double* pts[D + 1];
        for (int k = 0; k <= D; ++k) pts[k] = (k == i) ? q : P(c.v[k]);
        return orient_d<D>(pts);
    }
    // Filtered floating-point value of the same orientation; `certain` false when the sign needs the exact test.
    template <int D>
    double orient_value(const cell& c, int i, const double* q, bool& certain, double* bound = nullptr) const noexcept {
        const double* pts[D + 1];
        for (int k = 0; k <= D; ++k) pts[k] = (k == i) ? q : P(c.v[k]);
        double det = 0;
        if constexpr (D == 1) {
            det = pts[1][0] - pts[0][0];
            certain = true;
            if (bound) *bound = std::numeric_limits<double>::epsilon() * std::fabs(det);
        } else if constexpr (D == 2) {
            certain = detail::orient2d_filter(pts[0], pts[1], pts[2], det, bound);
        } else {
            certain = detail::orient3d_filter_shewchuk(pts[1], pts[0], pts[2], pts[3], det, bound);
        }
        return det;
    }
    // All four orientations of a tetrahedron with each vertex in turn replaced by q (D = 3), sharing the 2x2
    // minors: Shewchuk's orient3d evaluation relative to q (so his bound A applies to each value unchanged).
    void orient_all3(const cell& c, const double* q, double* o, double* bnd) const noexcept {
        double X[4], Y[4], Z[4];
        for (int i = 0; i < 4; ++i) {
            const double* p = P(c.v[i]);
            X[i] = p[0] - q[0];
            Y[i] = p[1] - q[1];
            Z[i] = p[2] - q[2];
        }
        // minors m(i,j) = X_i Y_j - X_j Y_i and their permanents
        const double ab1 = X[0] * Y[1], ab2 = X[1] * Y[0], ac1 = X[0] * Y[2], ac2 = X[2] * Y[0];
        const double ad1 = X[0] * Y[3], ad2 = X[3] * Y[0], bc1 = X[1] * Y[2], bc2 = X[2] * Y[1];
        const double bd1 = X[1] * Y[3], bd2 = X[3] * Y[1], cd1 = X[2] * Y[3], cd2 = X[3] * Y[2];
        const double mab = ab1 - ab2, mac = ac1 - ac2, mad = ad1 - ad2, mbc = bc1 - bc2, mbd = bd1 - bd2, mcd = cd1 - cd2;
        const double pab = std::fabs(ab1) + std::fabs(ab2), pac = std::fabs(ac1) + std::fabs(ac2);
        const double pad = std::fabs(ad1) + std::fabs(ad2), pbc = std::fabs(bc1) + std::fabs(bc2);
        const double pbd = std::fabs(bd1) + std::fabs(bd2), pcd = std::fabs(cd1) + std::fabs(cd2);
        const double za = std::fabs(Z[0]), zb = std::fabs(Z[1]), zc = std::fabs(Z[2]), zd = std::fabs(Z[3]);
        o[0] = Z[1] * mcd - Z[2] * mbd + Z[3] * mbc;
        o[1] = -(Z[0] * mcd - Z[2] * mad + Z[3] * mac);
        o[2] = Z[0] * mbd - Z[1] * mad + Z[3] * mab;
        o[3] = -(Z[0] * mbc - Z[1] * mac + Z[2] * mab);
        constexpr double k = detail::k_o3d_bound_a;
        bnd[0] = k * (zb * pcd + zc * pbd + zd * pbc);
        bnd[1] = k * (za * pcd + zc * pad + zd * pac);
        bnd[2] = k * (za * pbd + zb * pad + zd * pab);
        bnd[3] = k * (za * pbc + zb * pac + zc * pab);
    }

    // The same four orientations with one semi-static error bound for all of them (returned): every permanent of
    // orient_all3 is at most 6 MX MY MZ (MX = max |X_i| etc.; rounding is monotone), so bound = K fl(MX MY MZ) with
    // K = 6 A (1 + 1e-9) is at least each of Shewchuk's bounds A * permanent. Cheaper; looser.
    double orient_all3_semi(const cell& c, const double* q, double* o) const noexcept {
        double X[4], Y[4], Z[4];
        for (int i = 0; i < 4; ++i) {
            const double* p = P(c.v[i]);
            X[i] = p[0] - q[0];
            Y[i] = p[1] - q[1];
            Z[i] = p[2] - q[2];
        }
        const double mab = X[0] * Y[1] - X[1] * Y[0], mac = X[0] * Y[2] - X[2] * Y[0];
        const double mad = X[0] * Y[3] - X[3] * Y[0], mbc = X[1] * Y[2] - X[2] * Y[1];
        const double mbd = X[1] * Y[3] - X[3] * Y[1], mcd = X[2] * Y[3] - X[3] * Y[2];
        o[0] = Z[1] * mcd - Z[2] * mbd + Z[3] * mbc;
        o[1] = -(Z[0] * mcd - Z[2] * mad + Z[3] * mac);
        o[2] = Z[0] * mbd - Z[1] * mad + Z[3] * mab;
        o[3] = -(Z[0] * mbc - Z[1] * mac + Z[2] * mab);
        auto max_abs = [](const double* v) noexcept {
            return std::max(std::max(std::fabs(v[0]), std::fabs(v[1])), std::max(std::fabs(v[2]), std::fabs(v[3])));
        };
        const double mx = max_abs(X), my = max_abs(Y), mz = max_abs(Z);
        constexpr double k = 6.0 * detail::k_o3d_bound_a * (1.0 + 1e-9);
        return k * (mx * my * mz);
    }

    // The same orientation computed exactly and rounded (for the weights of badly conditioned cells).
    template <int D>
    double orient_accurate(const cell& c, int i, const double* q) const noexcept {
        const double* pts[D + 1];
        for (int k = 0; k <= D; ++k) pts[k] = (k == i) ? q : P(c.v[k]);
        if constexpr (D == 1) return pts[1][0] - pts[0][0];
        else if constexpr (D == 2) return detail::orient2d_exact_value(pts[0], pts[1], pts[2]);
        else return detail::orient3d_exact_value_shewchuk(pts[1], pts[0], pts[2], pts[3]);
    }

    // Projects a query onto the subspace frame; returns true when the query lies on the affine hull.
    bool project(const std::array<double, 3>& q, double* sub) const noexcept {
        if (m_axis_aligned) {
            bool on = true;
            if (m_dim == 2) {
                sub[0] = q[idx(m_axis[0])];
                sub[1] = q[idx(m_axis[1])];
                const int k = 3 - m_axis[0] - m_axis[1];
                on = q[idx(k)] == m_pts3[0][idx(k)];
            } else {
                sub[0] = q[idx(m_axis[0])];
                for (int k = 0; k < 3; ++k)
                    if (k != m_axis[0] && q[idx(k)] != m_pts3[0][idx(k)]) on = false;
            }
            return on;
        }
        double d[3], rec[3];
        for (int k = 0; k < 3; ++k) d[k] = q[idx(k)] - m_origin[idx(k)];
        if (m_dim == 1) {  // vertices use the dominant-axis coordinate: project, then take that coordinate
            const double t = d[0] * m_dir[0][0] + d[1] * m_dir[0][1] + d[2] * m_dir[0][2];
            double off = 0, mag = 0;
            for (int k = 0; k < 3; ++k) {
                const double pk = m_origin[idx(k)] + t * m_dir[0][idx(k)];
                if (k == m_axis[0]) sub[0] = pk;
                off = std::max(off, std::fabs(pk - q[idx(k)]));
                mag = std::max(mag, std::fabs(q[idx(k)]));
            }
            return off <= 64.0 * std::numeric_limits<double>::epsilon() * (mag + m_extent);
        }
        for (int a = 0; a < m_dim; ++a)
            sub[a] = d[0] * m_dir[a][0] + d[1] * m_dir[a][1] + d[2] * m_dir[a][2];
        double off = 0, mag = 0;
        for (int k = 0; k < 3; ++k) {
            rec[k] = 0;
            for (int a = 0; a < m_dim; ++a) rec[k] += sub[a] * m_dir[a][idx(k)];
            off = std::max(off, std::fabs(rec[k] - d[k]));
            mag = std::max(mag, std::fabs(q[idx(k)]));
        }
        return off <= 64.0 * std::numeric_limits<double>::epsilon() * (mag + m_extent);
    }

    // ======================================== build ========================================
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
        if (n < k_radix_min) {
            for (std::size_t i = 0; i < n; ++i) order[i] = {coord_hash(in[i]), static_cast<int>(i)};
            std::sort(order.begin(), order.end(), by_point);
        } else {
            // Large sets: a stable radix sort on the top 33 bits of the hash (index order within equal keys), then
            // each run of equal keys (equal points, rare collisions) sorted by point and index.
            for (std::size_t i = 0; i < n; ++i) order[i] = {coord_hash(in[i]) >> 31, static_cast<int>(i)};
            radix_sort(order, 33);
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
        m_input_of_vertex.reserve(n);
        m_pts3.reserve(n);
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
            m_vertex_of_input[i] = static_cast<int>(m_input_of_vertex.size());
            m_input_of_vertex.push_back(static_cast<int>(i));
            m_pts3.push_back(in[i]);
        }
        double lo[3], hi[3];
        for (int k = 0; k < 3; ++k) lo[k] = hi[k] = m_pts3[0][idx(k)];
        for (const auto& p : m_pts3)
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], p[idx(k)]);
                hi[k] = std::max(hi[k], p[idx(k)]);
            }
        m_extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
        detect_dimension();
        if (m_dim == 0) {
            m_pts = m_pts3;
            return {};
        }
        make_subspace_coordinates();
        if (m_dim == 1) return build_d<1>();
        if (m_dim == 2) return build_d<2>();
        return build_d<3>();
    }

    static bool collinear_exact(const double* a, const double* b, const double* c) noexcept {
        const double axy[2] = {a[0], a[1]}, bxy[2] = {b[0], b[1]}, cxy[2] = {c[0], c[1]};
        const double ayz[2] = {a[1], a[2]}, byz[2] = {b[1], b[2]}, cyz[2] = {c[1], c[2]};
        const double azx[2] = {a[2], a[0]}, bzx[2] = {b[2], b[0]}, czx[2] = {c[2], c[0]};
        return orient2d(axy, bxy, cxy) == 0 && orient2d(ayz, byz, cyz) == 0 && orient2d(azx, bzx, czx) == 0;
    }

    int m_simplex3[4] = {0, 0, 0, 0};  // affinely independent vertices found by detect_dimension

    void detect_dimension() {
        const std::size_t nv = m_pts3.size();
        if (nv == 1) {
            m_dim = 0;
            return;
        }
        const double* p0 = m_pts3[0].data();
        auto dist2 = [&](const double* a, const double* b) {
            double s = 0;
            for (int k = 0; k < 3; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
            return s;
        };
        std::size_t i1 = 1;
        for (std::size_t i = 1; i < nv; ++i)
            if (dist2(m_pts3[i].data(), p0) > dist2(m_pts3[i1].data(), p0)) i1 = i;
        const double* p1 = m_pts3[i1].data();
        // Third point: largest floating-point cross product, confirmed exactly; else any exact non-collinear one.
        auto cross2 = [&](const double* p) {
            const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
            const double w[3] = {p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
            const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
            return c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        };
        std::size_t i2 = 0;
        double best = -1;
        for (std::size_t i = 1; i < nv; ++i) {
            const double c = cross2(m_pts3[i].data());
            if (c > best) best = c, i2 = i;
        }
        if (collinear_exact(p0, p1, m_pts3[i2].data())) {
            i2 = 0;
            for (std::size_t i = 1; i < nv && i2 == 0; ++i)
                if (!collinear_exact(p0, p1, m_pts3[i].data())) i2 = i;
        }
        m_simplex3[0] = 0;
        m_simplex3[1] = static_cast<int>(i1);
        if (i2 == 0) {
            m_dim = 1;
            return;
        }
        m_simplex3[2] = static_cast<int>(i2);
        const double* p2 = m_pts3[i2].data();
        std::size_t i3 = 0;
        best = -1;
        for (std::size_t i = 1; i < nv; ++i) {
            const double* p = m_pts3[i].data();
            double det = 0;
            detail::orient3d_filter_shewchuk(p1, p0, p2, p, det);
            if (std::fabs(det) > best) best = std::fabs(det), i3 = i;
        }
        if (orient3d(p0, p1, p2, m_pts3[i3].data()) == 0) {
            i3 = 0;
            for (std::size_t i = 1; i < nv && i3 == 0; ++i)
                if (orient3d(p0, p1, p2, m_pts3[i].data()) != 0) i3 = i;
        }
        if (i3 == 0) {
            m_dim = 2;
            return;
        }
        m_simplex3[3] = static_cast<int>(i3);
        m_dim = 3;
    }

    void make_subspace_coordinates() {
        const std::size_t nv = m_pts3.size();
        m_pts.assign(nv, std::array<double, 3>{{0, 0, 0}});
        if (m_dim == 3) {
            m_pts = m_pts3;
            return;
        }
        // Which input coordinates are constant over all points?
        bool constant[3] = {true, true, true};
        for (const auto& p : m_pts3)
            for (int k = 0; k < 3; ++k)
                if (p[idx(k)] != m_pts3[0][idx(k)]) constant[k] = false;
        const double* p0 = m_pts3[0].data();
        const double* p1 = m_pts3[idx(m_simplex3[1])].data();
        if (m_dim == 1) {
            int ax = 0;
            for (int k = 1; k < 3; ++k)
                if (std::fabs(p1[k] - p0[k]) > std::fabs(p1[ax] - p0[ax])) ax = k;
            m_axis[0] = ax;  // ordering along the dominant axis is exact for collinear points
            int nconst = 0;
            for (int k = 0; k < 3; ++k) nconst += constant[k] ? 1 : 0;
            m_axis_aligned = nconst == 2;
            m_origin = m_pts3[0];
            double len = 0;
            for (int k = 0; k < 3; ++k) len += (p1[k] - p0[k]) * (p1[k] - p0[k]);
            len = std::sqrt(len);
            for (int k = 0; k < 3; ++k) m_dir[0][idx(k)] = (p1[k] - p0[k]) / len;
            for (std::size_t i = 0; i < nv; ++i) m_pts[i][0] = m_pts3[i][idx(ax)];
            return;
        }
        for (int k = 0; k < 3; ++k)
            if (constant[k]) {  // axis-aligned plane: the two other coordinates, cyclic order
                m_axis_aligned = true;
                m_axis[0] = (k + 1) % 3;
                m_axis[1] = (k + 2) % 3;
                for (std::size_t i = 0; i < nv; ++i) {
                    m_pts[i][0] = m_pts3[i][idx(m_axis[0])];
                    m_pts[i][1] = m_pts3[i][idx(m_axis[1])];
                }
                return;
            }
        m_axis_aligned = false;
        const double* p2 = m_pts3[idx(m_simplex3[2])].data();
        double u[3], w[3];
        for (int k = 0; k < 3; ++k) u[k] = p1[k] - p0[k], w[k] = p2[k] - p0[k];
        const double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        double e2[3] = {nrm[1] * u[2] - nrm[2] * u[1], nrm[2] * u[0] - nrm[0] * u[2], nrm[0] * u[1] - nrm[1] * u[0]};
        const double lu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        const double l2 = std::sqrt(e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]);
        m_origin = m_pts3[0];
        for (int k = 0; k < 3; ++k) {
            m_dir[0][idx(k)] = u[k] / lu;
            m_dir[1][idx(k)] = e2[k] / l2;
        }
        for (std::size_t i = 0; i < nv; ++i) {
            double d[3];
            for (int k = 0; k < 3; ++k) d[k] = m_pts3[i][idx(k)] - m_origin[idx(k)];
            for (int a = 0; a < 2; ++a)
                m_pts[i][idx(a)] = d[0] * m_dir[a][0] + d[1] * m_dir[a][1] + d[2] * m_dir[a][2];
        }
    }

    // Merges vertices whose subspace coordinates coincide (only possible after rounding in a general 2D frame).
    void merge_subspace_duplicates() {
        const std::size_t nv = m_pts.size();
        std::vector<int> ord(nv);
        for (std::size_t i = 0; i < nv; ++i) ord[i] = static_cast<int>(i);
        std::sort(ord.begin(), ord.end(), [&](int a, int b) {
            if (m_pts[idx(a)] != m_pts[idx(b)]) return m_pts[idx(a)] < m_pts[idx(b)];
            return a < b;
        });
        std::vector<int> remap(nv, -1);
        bool any = false;
        for (std::size_t s = 1; s < nv; ++s)
            if (m_pts[idx(ord[s])] == m_pts[idx(ord[s - 1])]) {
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
                pts.push_back(m_pts[v]);
                pts3.push_back(m_pts3[v]);
                inp.push_back(m_input_of_vertex[v]);
            }
        for (std::size_t v = 0; v < nv; ++v)
            if (remap[v] >= 0) {
                newid[v] = newid[idx(remap[v])];
                m_merged.emplace_back(m_input_of_vertex[v], m_input_of_vertex[idx(remap[v])]);
            }
        for (auto& vi : m_vertex_of_input) vi = newid[idx(vi)];
        std::sort(m_merged.begin(), m_merged.end());
        m_pts.swap(pts);
        m_pts3.swap(pts3);
        m_input_of_vertex.swap(inp);
    }

    // First D+1 affinely independent vertices in subspace coordinates (exact), or false.
    template <int D>
    bool find_simplex(int* s) const {
        const std::size_t nv = m_pts.size();
        s[0] = 0;
        int found = 1;
        std::size_t i = 1;
        if constexpr (D >= 1) {
            for (; i < nv && found < 2; ++i)
                if (m_pts[i] != m_pts[0]) s[found++] = static_cast<int>(i);
        }
        if constexpr (D >= 2) {
            for (; i < nv && found < 3; ++i)
                if (D == 2 ? orient2d(P(s[0]), P(s[1]), m_pts[i].data()) != 0
                           : !collinear_exact(P(s[0]), P(s[1]), m_pts[i].data()))
                    s[found++] = static_cast<int>(i);
        }
        if constexpr (D >= 3) {
            for (; i < nv && found < 4; ++i)
                if (orient3d(P(s[0]), P(s[1]), P(s[2]), m_pts[i].data()) != 0) s[found++] = static_cast<int>(i);
        }
        return found == D + 1;
    }

    // Stable LSD radix sort of (key, value) pairs by the low key_bits bits of the key (11-bit digits; a digit that
    // is the same for every key is skipped).
    static constexpr std::size_t k_radix_min = 2048;
    static void radix_sort(std::vector<std::pair<std::uint64_t, int>>& a, int key_bits) {
        constexpr int r = 11;
        constexpr std::uint64_t mask = (std::uint64_t{1} << r) - 1;
        std::vector<std::pair<std::uint64_t, int>> tmp(a.size());
        std::vector<std::size_t> count(std::size_t{1} << r);
        for (int shift = 0; shift < key_bits; shift += r) {
            std::fill(count.begin(), count.end(), std::size_t{0});
            for (const auto& e : a) ++count[idx(static_cast<int>((e.first >> shift) & mask))];
            if (std::find(count.begin(), count.end(), a.size()) != count.end()) continue;
            std::size_t sum = 0;
            for (auto& c : count) {
                const std::size_t t = c;
                c = sum;
                sum += t;
            }
            for (const auto& e : a) tmp[count[idx(static_cast<int>((e.first >> shift) & mask))]++] = e;
            a.swap(tmp);
        }
    }

    // Hilbert index of a point quantized to `bits` <= 16 bits per axis (Skilling, "Programming the Hilbert curve",
    // 2004), the inverse-undo loop written without branches.
    template <int D>
    static std::uint64_t hilbert_key(std::uint32_t (&x)[D], int bits) noexcept {
        const std::uint32_t m = 1u << (bits - 1);
        for (std::uint32_t q = m; q > 1; q >>= 1) {
            const std::uint32_t p = q - 1;
            for (int i = 0; i < D; ++i) {
                // x[i] & q: x[0] ^= p; else swap the low bits of x[0] and x[i] (t = 0 when i == 0)
                const std::uint32_t set = 0u - ((x[i] & q) != 0 ? 1u : 0u);
                const std::uint32_t t = (x[0] ^ x[i]) & p & ~set;
                x[0] ^= (p & set) | t;
                x[i] ^= t;
            }
        }
        for (int i = 1; i < D; ++i) x[i] ^= x[i - 1];
        std::uint32_t t = 0;
        for (std::uint32_t q = m; q > 1; q >>= 1)
            if (x[D - 1] & q) t ^= q - 1;
        for (int i = 0; i < D; ++i) x[i] ^= t;
        std::uint64_t key = 0;
        for (int b = bits - 1; b >= 0; --b)
            for (int i = 0; i < D; ++i) key = (key << 1) | ((x[i] >> b) & 1u);
        return key;
    }

    static constexpr int k_brio_log = 2;  // BRIO rounds grow by 2^k_brio_log (4x: measured faster than 2x and 8x)
    template <int D>
    std::vector<int> insertion_order(const int* simplex) const {
        const std::size_t nv = m_pts.size();
        std::vector<int> ord;
        ord.reserve(nv);
        for (std::size_t v = 0; v < nv; ++v) {
            bool in_simplex = false;
            for (int k = 0; k <= D; ++k) in_simplex = in_simplex || simplex[k] == static_cast<int>(v);
            if (!in_simplex) ord.push_back(static_cast<int>(v));
        }
        if (!m_options.spatial_sort || ord.size() < 2) return ord;
        if (ord.size() < 256) {  // one BRIO round: a random order (cheaper here than a curve order, smaller cavities)
            splitmix64 rng0(m_options.seed);
            for (std::size_t i = ord.size() - 1; i > 0; --i) std::swap(ord[i], ord[rng0.below(i + 1)]);
            return ord;
        }
        // Quantization: 2^(D bits) >= 16 * points (at least 4, at most 16 bits per axis): finer keys would only order
        // points that share a cell of that lattice, which are rare and near each other anyway.
        int bits = 4;
        while (bits < 16 && (std::size_t{1} << (D * bits)) < 16 * ord.size()) ++bits;
        const double top = static_cast<double>((1u << bits) - 1);
        double lo[3], sc[3];
        for (int k = 0; k < D; ++k) {
            lo[k] = m_pts[0][idx(k)];
            double hi = lo[k];
            for (const auto& p : m_pts) lo[k] = std::min(lo[k], p[idx(k)]), hi = std::max(hi, p[idx(k)]);
            sc[k] = hi > lo[k] ? top / (hi - lo[k]) : 0.0;
        }
        // BRIO: each point joins round `level` = floor(ctz(r) / 2) of a SplitMix64 word r, i.e. with probability
        // (3/4) 4^-level, the last round (level 0) holding about 3/4 of the points, each earlier one 3/4 of the rest,
        // the first (level R, ctz capped at 2R) the rest, where R makes the first round 64 to 256 points (rounds
        // growing by 4x rather than 2x: fewer, longer Hilbert runs; the 1e5 and 1e6 builds were 15-20 % faster);
        // rounds are inserted from level R down to 0, each in Hilbert order. One sort of
        // (round << 48 | Hilbert key, vertex) pairs (Hilbert keys have 16 D <= 48 bits), keys computed in vertex order.
        int levels = 0;
        while ((ord.size() >> (k_brio_log * levels)) >= 256) ++levels;
        splitmix64 rng(m_options.seed);
        std::vector<std::pair<std::uint64_t, int>> keyed(ord.size());
        for (std::size_t i = 0; i < ord.size(); ++i) {
            const auto& p = m_pts[idx(ord[i])];
            std::uint32_t x[D];
            for (int k = 0; k < D; ++k) {
                const double t = (p[idx(k)] - lo[k]) * sc[k];
                x[k] = static_cast<std::uint32_t>(std::min(top, std::max(0.0, t)));
            }
            int level = 0;
            if (levels > 0) {
                const std::uint64_t r = rng.next() | (std::uint64_t{1} << (k_brio_log * levels));
                int tz = 0;
                while (!((r >> tz) & 1u)) ++tz;
                level = tz / k_brio_log;
            }
            keyed[i] = {(static_cast<std::uint64_t>(levels - level) << 48) | hilbert_key<D>(x, bits), ord[i]};
        }
        if (keyed.size() < k_radix_min) std::sort(keyed.begin(), keyed.end());
        else radix_sort(keyed, 48 + 6);  // ties stay in vertex order, as std::sort of the pairs would leave them
        for (std::size_t i = 0; i < keyed.size(); ++i) ord[i] = keyed[i].second;
        return ord;
    }

    struct edge_slot {
        int u, w, c, j;  // directed edge u -> w (vertex ids, -1 = infinite vertex; u = k_empty_slot: free) of new
                         // cell c, facet j; w = k_empty_slot once matched
    };
    static constexpr int k_empty_slot = -2;
    // Build-time workspace.
    struct workspace {
        // Per cell: 0 untested, 1 in conflict, 2 tested and not in conflict. Reset as the insertion ends
        // (out cells in pass 1, conflict cells when their slot is reused), so no epoch is needed.
        std::vector<std::uint8_t> mark;
        std::vector<int> stack, conflict, free_cells;
        std::vector<std::pair<int, int>> boundary;  // (conflict cell, facet index): the first nbf entries
        std::size_t nbf = 0;
        std::vector<int> created;                   // new cell of each boundary facet, same order
        // D = 3 star linking (link_star3): open-addressing table of directed cavity-boundary edges and the slots
        // written during the current insertion.
        std::vector<edge_slot> edge;
        std::vector<int> edge_used;
        // Small vertex sets (at most k_pair_max vertices): the directed edges indexed directly by their vertex pair
        // instead (entry (u + 1) * pair_stride + w + 1: the new cell owning u -> w, -1 = none; no hashing, no
        // probing); empty when the hash table is used.
        std::vector<int> pair;
        std::size_t pair_stride = 0;
        splitmix64 rng;
    };

    // Links the new cells of one D = 3 insertion to each other (their facets through the new vertex). The cavity
    // boundary is a triangulated sphere: new cell N (built on boundary facet (c, i), N.v[i] = the new vertex) meets,
    // across its facet j != i, the new cell on the other boundary triangle holding the edge of N's two remaining
    // vertices. Oriented: with (j, i, a, b) an even permutation, N owns the directed edge N.v[a] -> N.v[b] and its
    // neighbour the reverse one (adjacent cells induce opposite orientations on their common facet), so a small
    // open-addressing table of directed edges finds every neighbour: each edge first looks for its reverse (found:
    // both cells are linked; else the edge is stored until its reverse comes), and the stored slots are emptied
    // again at the end. Returns false when the cavity has more than k_star_max boundary facets or (never for a
    // valid cavity) an edge is left without its reverse: the caller then turns around ridges for the facets still
    // unlinked (links set here are correct).
    static constexpr std::size_t k_star_max = 160, k_star_slots = 1024;
    static std::uint32_t edge_hash(int u, int w) noexcept {
        return (static_cast<std::uint32_t>(u) * 0x9E3779B1u + static_cast<std::uint32_t>(w) * 0x85EBCA77u) >> 22;
    }
    static constexpr std::size_t k_pair_max = 128;  // (128 + 1)^2 ints: 66 KB at most
    bool link_star3(workspace& ws) {
        // For the t-th facet j != i of a new cell (j = k_j[i][t]): (a, b) = k_ab[i][t] with {a, b} = {0..3} \ {i, j}
        // and (j, i, a, b) even (fixed trip counts: a branch on j == i mispredicts, the new vertex's slot i varies).
        static constexpr int k_j[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
        static constexpr int k_ab[4][3][2] = {{{3, 2}, {1, 3}, {2, 1}},
                                              {{2, 3}, {3, 0}, {0, 2}},
                                              {{3, 1}, {0, 3}, {1, 0}},
                                              {{1, 2}, {2, 0}, {0, 1}}};
        const std::size_t nb = ws.nbf;
        if (nb > k_star_max) return false;
        if (!ws.pair.empty()) {  // direct pair table: same two passes
            int* tab = ws.pair.data();
            int* used = ws.edge_used.data();
            const std::size_t st = ws.pair_stride;
            auto slot = [st](int u, int w) noexcept {
                return static_cast<std::size_t>(u + 1) * st + static_cast<std::size_t>(w + 1);
            };
            int nu = 0;
            for (std::size_t b = 0; b < nb; ++b) {
                const int nc = ws.created[b], i = ws.boundary[b].second;
                const cell& N = m_cells[idx(nc)];
                for (int t = 0; t < 3; ++t) {
                    const std::size_t h = slot(N.v[k_ab[i][t][0]], N.v[k_ab[i][t][1]]);
                    tab[h] = nc;
                    used[nu++] = static_cast<int>(h);
                }
            }
            bool ok = true;
            for (std::size_t b = 0; b < nb && ok; ++b) {
                const int nc = ws.created[b], i = ws.boundary[b].second;
                cell& N = m_cells[idx(nc)];
                for (int t = 0; t < 3; ++t) {
                    const int m = tab[slot(N.v[k_ab[i][t][1]], N.v[k_ab[i][t][0]])];
                    if (m < 0) {
                        ok = false;
                        break;
                    }
                    N.n[k_j[i][t]] = m;
                }
            }
            for (int k = 0; k < nu; ++k) tab[used[k]] = -1;
            return ok;
        }
        constexpr std::uint32_t mask = k_star_slots - 1;
        edge_slot* tab = ws.edge.data();
        int* used = ws.edge_used.data();
        int nu = 0;
        for (std::size_t b = 0; b < nb; ++b) {  // every directed edge in
            const int nc = ws.created[b], i = ws.boundary[b].second;
            const cell& N = m_cells[idx(nc)];
            for (int t = 0; t < 3; ++t) {
                const int u = N.v[k_ab[i][t][0]], w = N.v[k_ab[i][t][1]];
                std::uint32_t h = edge_hash(u, w);
                while (tab[h].u != k_empty_slot) h = (h + 1) & mask;
                tab[h] = edge_slot{u, w, nc, k_j[i][t]};
                used[nu++] = static_cast<int>(h);
            }
        }
        bool ok = true;
        for (std::size_t b = 0; b < nb && ok; ++b) {  // each cell finds its neighbours through the reverse edges
            const int nc = ws.created[b], i = ws.boundary[b].second;
            cell& N = m_cells[idx(nc)];
            for (int t = 0; t < 3; ++t) {
                const int u = N.v[k_ab[i][t][0]], w = N.v[k_ab[i][t][1]];
                std::uint32_t h = edge_hash(w, u);
                while (!(tab[h].u == w && tab[h].w == u) && tab[h].u != k_empty_slot) h = (h + 1) & mask;
                if (tab[h].u == k_empty_slot) {
                    ok = false;
                    break;
                }
                N.n[k_j[i][t]] = tab[h].c;
            }
        }
        for (int k = 0; k < nu; ++k) tab[used[k]].u = k_empty_slot;
        return ok;
    }

    template <int D>
    bool in_conflict(int c, int p) const {
        const cell& C = m_cells[idx(c)];
        if constexpr (D == 3) {  // finite cell (no vertex id < 0): the semi-static filter inline (insphere, called by
                                 // in_sphere_sos below, starts with Shewchuk's filter)
            if ((C.v[0] | C.v[1] | C.v[2] | C.v[3]) >= 0) {
                double det;
                if (detail::insphere_filter_semi(P(C.v[0]), P(C.v[1]), P(C.v[2]), P(C.v[3]), P(p), det)) return det < 0;
            }
        }
        const int k = inf_pos<D>(C);
        if (k < 0) {
            const double* pts[D + 2];
            int ids[D + 2];
            for (int i = 0; i <= D; ++i) pts[i] = P(C.v[i]), ids[i] = C.v[i];
            pts[D + 1] = P(p);
            ids[D + 1] = p;
            return in_sphere_sos<D>(pts, ids);
        }
        const int o = orient_with<D>(C, k, P(p));
        if (o != 0) return o > 0;
        return in_conflict<D>(C.n[k], p);  // on the hull facet's plane: same verdict as the finite cell behind it
    }

    int new_cell(workspace& ws) {
        if (!ws.free_cells.empty()) {
            const int c = ws.free_cells.back();
            ws.free_cells.pop_back();
            return c;
        }
        m_cells.push_back(cell{});
        ws.mark.push_back(0);
        return static_cast<int>(m_cells.size() - 1);
    }

    // Visibility walk with exact predicates (build time); ends in a finite cell containing q or an infinite cell
    // whose hull facet q sees.
    template <int D>
    int walk_exact(const double* q, int c, splitmix64& rng) const {
        {
            const int k = inf_pos<D>(m_cells[idx(c)]);
            if (k >= 0) {
                if (orient_with<D>(m_cells[idx(c)], k, q) > 0) return c;
                c = m_cells[idx(c)].n[k];
            }
        }
        int prev = -1;
        if constexpr (D == 3) {
            // All four orientations at once with the semi-static bound; among the facets q is certainly beyond, one
            // at random; when there is none, the undecided facets are settled exactly.
            double o[4];
            for (;;) {
                const cell& C = m_cells[idx(c)];
                if ((C.v[0] | C.v[1] | C.v[2] | C.v[3]) < 0) return c;
                const double b = orient_all3_semi(C, q, o);
                int cand[4], nc = 0, und[4], nu = 0;
                for (int i = 0; i < 4; ++i) {
                    if (C.n[i] == prev) continue;
                    if (o[i] < -b) cand[nc++] = i;
                    else if (!(o[i] > b)) und[nu++] = i;
                }
                int next = -1;
                if (nc > 0) {
                    next = C.n[cand[nc > 1 ? rng.below(static_cast<std::uint64_t>(nc)) : 0]];
                } else {
                    for (int u = 0; u < nu && next < 0; ++u)
                        if (orient_with<D>(C, und[u], q) < 0) next = C.n[und[u]];
                }
                if (next < 0) return c;
                prev = c;
                c = next;
            }
        }
        for (;;) {
            const cell& C = m_cells[idx(c)];
            if (C.v[0] == k_inf || C.v[1] == k_inf || (D >= 2 && C.v[2] == k_inf) || (D >= 3 && C.v[3] == k_inf))
                return c;
            const int off = static_cast<int>(rng.below(D + 1));
            int next = -1;
            for (int t = 0; t <= D; ++t) {
                const int i = (off + t) % (D + 1);
                if (C.n[i] == prev) continue;
                if (orient_with<D>(C, i, q) < 0) {
                    next = C.n[i];
                    break;
                }
            }
            if (next < 0) return c;
            prev = c;
            c = next;
        }
    }

    template <int D>
    void insert(int p, int start, workspace& ws, int& last) {
        const int c0 = walk_exact<D>(P(p), start, ws.rng);
        constexpr std::uint8_t s_in = 1, s_out = 2;
        ws.stack.clear();
        ws.conflict.clear();
        ws.nbf = 0;
        ws.stack.push_back(c0);
        ws.conflict.push_back(c0);
        ws.mark[idx(c0)] = s_in;
        while (!ws.stack.empty()) {
            const int c = ws.stack.back();
            ws.stack.pop_back();
            if (ws.boundary.size() < ws.nbf + 4) ws.boundary.resize(2 * ws.boundary.size() + 64);
            // The untested neighbours first, then their tests (independent of each other: their loads overlap),
            // then the verdicts.
            int cand[D + 1], cand_i[D + 1], nc = 0;
            for (int i = 0; i <= D; ++i) {
                const int nb = m_cells[idx(c)].n[i];
                const std::uint8_t m = ws.mark[idx(nb)];
                if (m == s_in) continue;
                if (m == s_out) {
                    ws.boundary[ws.nbf++] = {c, i};
                    continue;
                }
                cand[nc] = nb;
                cand_i[nc++] = i;
            }
            bool hit[D + 1];
            for (int k = 0; k < nc; ++k) hit[k] = in_conflict<D>(cand[k], p);
            for (int k = 0; k < nc; ++k) {
                const int nb = cand[k];
                if (hit[k]) {
                    ws.mark[idx(nb)] = s_in;
                    ws.stack.push_back(nb);
                    ws.conflict.push_back(nb);
                } else {
                    ws.mark[idx(nb)] = s_out;
                    ws.boundary[ws.nbf++] = {c, cand_i[k]};
                }
            }
        }
        // Pass 1: one new cell per boundary facet (c, i): c's vertices with v[i] = p, linked to the outside cell;
        // the dead conflict cell c keeps the new cell's id, encoded as -2 - id, in n[i] (CGAL's "create_star" in
        // two passes; the encoding tells a boundary facet from a conflict neighbour without the marks).
        ws.created.clear();
        for (std::size_t b = 0; b < ws.nbf; ++b) {
            const auto& bf = ws.boundary[b];
            const int c = bf.first, i = bf.second;
            const int nc = new_cell(ws);
            ws.mark[idx(nc)] = 0;
            cell& N = m_cells[idx(nc)];
            cell& C = m_cells[idx(c)];
            const int out = C.n[i];
            ws.mark[idx(out)] = 0;
            for (int k = 0; k < 4; ++k) N.v[k] = C.v[k], N.n[k] = -1;
            N.v[i] = p;
            N.n[i] = out;
            cell& O = m_cells[idx(out)];
            for (int k = 0; k <= D; ++k) O.n[k] = O.n[k] == c ? nc : O.n[k];
            C.n[i] = -2 - nc;
            ws.created.push_back(nc);
        }
        // Pass 2: the neighbour of new cell N (from boundary facet (c, i)) across its facet j != i is the new cell
        // on the other boundary facet holding the ridge r = c's vertices other than v[i], v[j]: found by turning
        // around r through the conflict region. At each step the walk crosses the facet of `cur` opposite
        // cur.v[k], which holds r and the vertex x. A cell entered around r holds r, x and one more vertex z: the
        // xor of its vertices with r and x (branch-free).
        auto index_of = [](const cell& U, int v) noexcept {
            int r = 0;
            for (int t = 1; t <= D; ++t) r += (U.v[t] == v) ? t : 0;
            return r;
        };
        bool linked = false;
        if constexpr (D == 3) linked = link_star3(ws);
        if (linked) last = ws.created.back();
        for (std::size_t b = 0; !linked && b < ws.nbf; ++b) {
            const int c = ws.boundary[b].first, i = ws.boundary[b].second, nc = ws.created[b];
            for (int j = 0; j <= D; ++j) {
                if (j == i || m_cells[idx(nc)].n[j] >= 0) continue;
                const cell& C = m_cells[idx(c)];
                int rx = 0;  // xor of the ridge vertices
                for (int t = 0; t <= D; ++t) rx ^= (t != i && t != j) ? C.v[t] : 0;
                int cur = c, k = j, x = C.v[i];
                for (;;) {
                    const cell& U = m_cells[idx(cur)];
                    const int nb = U.n[k];
                    if (nb < 0) {  // boundary facet (cur, k): -2 - nb is the new cell built on it
                        const int m = -2 - nb;
                        m_cells[idx(nc)].n[j] = m;
                        m_cells[idx(m)].n[index_of(U, x)] = nc;
                        break;
                    }
                    const cell& B = m_cells[idx(nb)];
                    int z = rx ^ x;
                    for (int t = 0; t <= D; ++t) z ^= B.v[t];
                    k = index_of(B, x);
                    cur = nb;
                    x = z;
                }
            }
            last = nc;
        }
        for (int c : ws.conflict) {
            m_cells[idx(c)].v[0] = -2;  // dead
            ws.free_cells.push_back(c);
        }
    }

    template <int D>
    status_result build_d() {
        if (m_dim == 2 && !m_axis_aligned) merge_subspace_duplicates();
        int s[4] = {0, 0, 0, 0};
        if (!find_simplex<D>(s))
            return make_error(error_code::degenerate,
                              "triangulation: the points are (nearly) lower-dimensional after projection onto their "
                              "plane; scale the coordinates or remove near-duplicates");
        m_cells.clear();
        // Initial simplex and its D+1 infinite cells.
        cell f{};
        for (int k = 0; k < 4; ++k) f.v[k] = -1, f.n[k] = -1;
        for (int k = 0; k <= D; ++k) f.v[k] = s[k];
        if (orient_with<D>(f, 0, P(f.v[0])) < 0) std::swap(f.v[0], f.v[1]);
        m_cells.push_back(f);
        for (int i = 0; i <= D; ++i) {
            cell g = f;
            g.v[i] = k_inf;
            std::swap(g.v[0], g.v[1]);
            m_cells.push_back(g);
        }
        // Link by matching facets.
        for (std::size_t a = 0; a < m_cells.size(); ++a)
            for (int i = 0; i <= D; ++i) {
                if (m_cells[a].n[i] >= 0) continue;
                int fa[3], na = 0;
                for (int k = 0; k <= D; ++k)
                    if (k != i) fa[na++] = m_cells[a].v[k];
                sort_small(fa, na);
                for (std::size_t b = a + 1; b < m_cells.size() && m_cells[a].n[i] < 0; ++b)
                    for (int j = 0; j <= D; ++j) {
                        int fb[3], nb = 0;
                        for (int k = 0; k <= D; ++k)
                            if (k != j) fb[nb++] = m_cells[b].v[k];
                        sort_small(fb, nb);
                        if (std::equal(fa, fa + na, fb)) {
                            m_cells[a].n[i] = static_cast<int>(b);
                            m_cells[b].n[j] = static_cast<int>(a);
                            break;
                        }
                    }
            }
        workspace ws;
        ws.rng = splitmix64(m_options.seed ^ 0x5bd1e995ull);
        ws.stack.reserve(256);  // small builds: no regrowth of the per-insertion buffers (about 5 % at 68 points)
        ws.conflict.reserve(256);
        ws.free_cells.reserve(256);
        ws.created.reserve(256);
        ws.boundary.resize(256);
        ws.mark.assign(m_cells.size(), std::uint8_t{0});
        if constexpr (D == 3) {
            if (m_pts.size() <= k_pair_max) {
                ws.pair_stride = m_pts.size() + 1;
                ws.pair.assign(ws.pair_stride * ws.pair_stride, -1);
            } else {
                ws.edge.assign(k_star_slots, edge_slot{k_empty_slot, k_empty_slot, 0, 0});
            }
            ws.edge_used.assign(3 * k_star_max, 0);
        }
        std::vector<int> ord = insertion_order<D>(s);
        renumber<D>(s, ord);  // vertex ids in insertion order: coordinates of consecutive insertions are adjacent
        m_cells.reserve(m_pts.size() * (D == 3 ? 7 : D == 2 ? 2 : 1) + 16);
        ws.mark.reserve(m_cells.capacity());
        int last = 0;
        for (int p : ord) insert<D>(p, last, ws, last);
        compact<D>();
        m_max_steps = m_options.max_walk_steps > 0 ? m_options.max_walk_steps
                                                   : static_cast<int>(std::min<std::size_t>(
                                                         4 * m_cells.size() + 64,
                                                         static_cast<std::size_t>(std::numeric_limits<int>::max())));
        build_grid<D>();
        return {};
    }

    template <int D>
    void renumber(int* s, std::vector<int>& ord) {
        const std::size_t nv = m_pts.size();
        std::vector<int> newid(nv, -1), oldid;
        oldid.reserve(nv);
        for (int k = 0; k <= D; ++k) oldid.push_back(s[k]);
        for (int v : ord) oldid.push_back(v);
        for (std::size_t i = 0; i < nv; ++i) newid[idx(oldid[i])] = static_cast<int>(i);
        std::vector<std::array<double, 3>> pts(nv), pts3(nv);
        std::vector<int> inp(nv);
        for (std::size_t i = 0; i < nv; ++i) {
            pts[i] = m_pts[idx(oldid[i])];
            pts3[i] = m_pts3[idx(oldid[i])];
            inp[i] = m_input_of_vertex[idx(oldid[i])];
        }
        m_pts.swap(pts);
        m_pts3.swap(pts3);
        m_input_of_vertex.swap(inp);
        for (auto& vi : m_vertex_of_input) vi = newid[idx(vi)];
        for (auto& c : m_cells)
            for (int k = 0; k <= D; ++k)
                if (c.v[k] >= 0) c.v[k] = newid[idx(c.v[k])];
        for (int k = 0; k <= D; ++k) s[k] = k;
        for (std::size_t i = 0; i < ord.size(); ++i) ord[i] = static_cast<int>(i) + D + 1;
    }

    template <int D>
    void compact() {
        if constexpr (D == 3) {
            compact3();
            return;
        }
        std::vector<int> remap(m_cells.size(), -1);
        int next = 0;
        for (std::size_t c = 0; c < m_cells.size(); ++c)
            if (m_cells[c].v[0] != -2 && inf_pos<D>(m_cells[c]) < 0) remap[c] = next++;
        m_finite = static_cast<std::size_t>(next);
        for (std::size_t c = 0; c < m_cells.size(); ++c)
            if (m_cells[c].v[0] != -2 && inf_pos<D>(m_cells[c]) >= 0) remap[c] = next++;
        std::vector<cell> out(static_cast<std::size_t>(next));
        for (std::size_t c = 0; c < m_cells.size(); ++c) {
            if (remap[c] < 0) continue;
            cell x = m_cells[c];
            for (int k = 0; k <= D; ++k) x.n[k] = remap[idx(x.n[k])];
            for (int k = D + 1; k < 4; ++k) x.v[k] = -1, x.n[k] = -1;
            out[idx(remap[c])] = x;
        }
        m_cells.swap(out);
    }

    // compact() for D = 3 in place, touching only the cells that move: finite cells keep their slots except those
    // beyond the final finite count, which fill the holes (dead or infinite slots) below it; infinite cells follow
    // in slot order. Every link to a moved cell is found through the moved cell's own neighbours (links are
    // symmetric) and rewritten before anything moves, so all ids read are old ones.
    void compact3() {
        const std::size_t total = m_cells.size();
        auto dead = [&](std::size_t c) noexcept { return m_cells[c].v[0] == -2; };
        auto finite = [&](std::size_t c) noexcept {
            const cell& C = m_cells[c];
            return (C.v[0] | C.v[1] | C.v[2] | C.v[3]) >= 0;
        };
        std::size_t nf = 0;
        for (std::size_t c = 0; c < total; ++c) nf += finite(c) ? 1u : 0u;
        std::vector<int> holes, movers, infinite_cells;
        for (std::size_t c = 0; c < total; ++c) {
            if (dead(c)) {
                if (c < nf) holes.push_back(static_cast<int>(c));
            } else if (!finite(c)) {
                infinite_cells.push_back(static_cast<int>(c));
                if (c < nf) holes.push_back(static_cast<int>(c));
            } else if (c >= nf) {
                movers.push_back(static_cast<int>(c));
            }
        }
        // old id -> new id of every moved cell (movers into holes in order, infinite cells after the finite ones)
        std::vector<std::pair<int, int>> moved;
        moved.reserve(movers.size() + infinite_cells.size());
        for (std::size_t k = 0; k < movers.size(); ++k) moved.emplace_back(movers[k], holes[k]);
        for (std::size_t k = 0; k < infinite_cells.size(); ++k)
            moved.emplace_back(infinite_cells[k], static_cast<int>(nf + k));
        struct fix {
            int cell, slot, value;
        };
        std::vector<fix> fixes;
        fixes.reserve(4 * moved.size());
        for (const auto& mv : moved) {
            const cell& X = m_cells[idx(mv.first)];
            for (int k = 0; k < 4; ++k) {
                const cell& Y = m_cells[idx(X.n[k])];
                int j = 0;
                while (j < 3 && Y.n[j] != mv.first) ++j;  // always found: links are symmetric
                fixes.push_back(fix{X.n[k], j, mv.second});
            }
        }
        for (const auto& f : fixes) m_cells[idx(f.cell)].n[f.slot] = f.value;
        std::vector<cell> inf_copy;
        inf_copy.reserve(infinite_cells.size());
        for (int c : infinite_cells) inf_copy.push_back(m_cells[idx(c)]);
        for (std::size_t k = 0; k < movers.size(); ++k) m_cells[idx(holes[k])] = m_cells[idx(movers[k])];
        m_cells.resize(nf + inf_copy.size());
        for (std::size_t k = 0; k < inf_copy.size(); ++k) m_cells[nf + k] = inf_copy[k];
        m_finite = nf;
    }

    // Start cell for a cold query near q (grid construction): the visibility walk of locate with the semi-static
    // filter only (D = 3; undecided facets count as not crossed, so it may stop one cell short: a start cell need
    // not contain q), or
    // the exact walk (D < 3). Returns a finite cell.
    template <int D>
    int walk_near(const double* q, int c, splitmix64& rng) const noexcept {
        if constexpr (D == 3) {
            double o[4];
            int prev = -1;
            for (int steps = 0; steps <= m_max_steps; ++steps) {
                const cell& C = m_cells[idx(c)];
                const double b = orient_all3_semi(C, q, o);
                int cand[4], nc = 0;
                for (int i = 0; i < 4; ++i)
                    if (C.n[i] != prev && o[i] < -b) cand[nc++] = i;
                if (nc == 0) return c;
                const int next = C.n[cand[nc > 1 ? rng.below(static_cast<std::uint64_t>(nc)) : 0]];
                if (static_cast<std::size_t>(next) >= m_finite) return c;
                prev = c;
                c = next;
            }
            return c;
        } else {
            c = walk_exact<D>(q, c, rng);
            const int k = inf_pos<D>(m_cells[idx(c)]);
            return k >= 0 ? m_cells[idx(c)].n[k] : c;
        }
    }

    template <int D>
    void build_grid() {
        const std::size_t nv = m_pts.size();
        double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k) {
            lo[k] = hi[k] = m_pts[0][idx(k)];
            for (const auto& p : m_pts) lo[k] = std::min(lo[k], p[idx(k)]), hi[k] = std::max(hi[k], p[idx(k)]);
        }
        // The far-hint scale: about one vertex per cell of a g^D lattice over the bounding box.
        const double per_vertex = std::max(1.0, static_cast<double>(nv));
        int g = static_cast<int>(std::floor(std::pow(per_vertex, 1.0 / D)));
        g = std::max(1, std::min(g, D == 3 ? 64 : D == 2 ? 512 : 65536));
        m_far_n = g;
        for (int k = 0; k < D; ++k) m_far_inv[k] = hi[k] > lo[k] ? g / (hi[k] - lo[k]) : 0.0;
        // Jump-grid buckets: about one per vertex, at least 6 per axis in 3D, 8 in 2D (small sets: a cold query then
        // starts within about a bucket of its cell; 6^3 rather than 8^3 buckets: the 68-point build is about 9 %
        // faster, a cold 68-point query about 20 ns slower).
        g = std::max(D == 1 ? 1 : D == 3 ? 6 : 8, g);
        m_grid_n = g;
        std::size_t total = 1;
        for (int k = 0; k < D; ++k) total *= static_cast<std::size_t>(g);
        m_grid.assign(total, 0);
        double w[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k) {
            m_grid_lo[k] = lo[k];
            m_grid_inv[k] = hi[k] > lo[k] ? g / (hi[k] - lo[k]) : 0.0;
            w[k] = m_grid_inv[k] > 0 ? 1.0 / m_grid_inv[k] : 0.0;
        }
        splitmix64 rng(m_options.seed ^ 0x2545f4914f6cdd1dull);
        const std::size_t gs = static_cast<std::size_t>(g);
        const std::size_t nz = D == 3 ? gs : 1, ny = D >= 2 ? gs : 1;
        // The cell holding each bucket's centre (filtered walk), buckets in boustrophedon order (consecutive buckets
        // are adjacent: each walk is short).
        int c = 0;
        for (std::size_t z = 0; z < nz; ++z)
            for (std::size_t yy = 0; yy < ny; ++yy) {
                const std::size_t y = (z & 1) ? ny - 1 - yy : yy;
                for (std::size_t xx = 0; xx < gs; ++xx) {
                    const std::size_t x = ((z * ny + yy) & 1) ? gs - 1 - xx : xx;
                    const std::size_t ijk[3] = {x, y, z};
                    double q[3] = {0, 0, 0};
                    for (int k = 0; k < D; ++k) q[k] = lo[k] + (static_cast<double>(ijk[k]) + 0.5) * w[k];
                    c = walk_near<D>(q, c, rng);
                    m_grid[x + gs * (y + gs * z)] = c;
                }
            }
    }

    template <int D>
    int grid_cell(const double* q) const noexcept {
        std::size_t b = 0, mul = 1;
        for (int k = 0; k < D; ++k) {
            double t = (q[k] - m_grid_lo[k]) * m_grid_inv[k];
            int ik = t > 0 ? (t < m_grid_n ? static_cast<int>(t) : m_grid_n - 1) : 0;
            b += static_cast<std::size_t>(ik) * mul;
            mul *= static_cast<std::size_t>(m_grid_n);
        }
        return m_grid[b];
    }

    // ======================================== locate ========================================
    // A 3D hint cell is far from a query outside it when the query lies beyond the cell's bounding box enlarged by
    // half its width on some axis (more than about one cell away): a walk from there would cost more than a cold
    // start from the jump grid.
    bool hint_far3(const cell& C, const double* q) const noexcept {
        bool far = false;
        for (int k = 0; k < 3; ++k) {
            const double a = P(C.v[0])[k], b = P(C.v[1])[k], c = P(C.v[2])[k], d = P(C.v[3])[k];
            const double lo = std::min(std::min(a, b), std::min(c, d)), hi = std::max(std::max(a, b), std::max(c, d));
            far = far || std::fabs(2 * q[k] - (lo + hi)) > 2 * (hi - lo);
        }
        return far;
    }
    // Out of line (rare paths of the 3D walk; keeps the hot loop's registers free).
    [[gnu::noinline]] int orient_exact3(const cell& C, int i, const double* q) const noexcept {
        return orient_with<3>(C, i, q);
    }
    [[gnu::noinline]] void finish_accurate3(location<Scalar>& loc, int c, const double* q,
                                            const std::array<double, 3>& q3) const noexcept {
        double o[4];
        for (int i = 0; i < 4; ++i) o[i] = orient_accurate<3>(m_cells[idx(c)], i, q);
        finish_inside<3>(loc, c, o, q3, true);
    }

    template <int D>
    location<Scalar> locate_d(const double* q, const std::array<double, 3>& q3, int hint, bool on_subspace) const noexcept {
        location<Scalar> loc;
        const int ncells = static_cast<int>(m_cells.size());
        int c = (hint >= 0 && hint < ncells) ? hint : grid_cell<D>(q);
        // A hint far from the query: start from the jump grid instead. In 1D / 2D: about a vertex spacing away. In
        // 3D: checked only when q is not in the hint cell itself, by hint_far3.
        auto hint_far = [&](int h) noexcept {
            const cell& H = m_cells[idx(h)];
            const double* pv = P(H.v[0] != k_inf ? H.v[0] : H.v[1]);
            bool far = false;
            for (int k = 0; k < D; ++k) far = far || std::fabs(q[k] - pv[k]) * m_far_inv[k] > 1.5;
            return far;
        };
        bool check_far = c == hint && (D == 3 || m_far_n > 2);
        if (D != 3 && check_far && hint_far(c)) c = grid_cell<D>(q);
        if (static_cast<std::size_t>(c) >= m_finite) c = m_cells[idx(c)].n[inf_pos<D>(m_cells[idx(c)])];
        int prev = -1, steps = 0;
        double o[4] = {0, 0, 0, 0}, bnd[4] = {0, 0, 0, 0};
        if constexpr (D == 3) {
            // All four orientations of each visited cell at once (shared minors). The facet the walk came through
            // is not tested (q is strictly on its inner side). Among the facets q certainly lies beyond, one is
            // chosen by a SplitMix64 stream seeded by the start cell (drawn only when there are several); facets
            // the filter cannot decide are settled exactly only when no facet is certainly negative.
            std::uint64_t rs = m_options.seed + static_cast<std::uint64_t>(c);
            while (steps <= m_max_steps) {
                const cell& C = m_cells[idx(c)];
                int cand[4], nc = 0, und[4], nu = 0, came = -1;
                {  // semi-static filter first
                    const double b = orient_all3_semi(C, q, o);
                    for (int i = 0; i < 4; ++i) {
                        bnd[i] = b;
                        if (C.n[i] == prev) {
                            came = i;
                            continue;
                        }
                        if (o[i] < -b) cand[nc++] = i;
                        else if (!(o[i] > b)) und[nu++] = i;
                    }
                }
                if (nc == 0 && (nu > 0 || !(4 * bnd[0] <= 1e-13 * ((o[0] + o[1]) + (o[2] + o[3]))))) {
                    // no facet certainly crossed, and undecided ones or weights needing accuracy (slivers):
                    // Shewchuk's per-orientation bounds
                    orient_all3(C, q, o, bnd);
                    nc = nu = 0;
                    for (int i = 0; i < 4; ++i) {
                        if (i == came) continue;
                        if (o[i] < -bnd[i]) cand[nc++] = i;
                        else if (!(o[i] > bnd[i])) und[nu++] = i;
                    }
                }
                if (nc == 0)
                    for (int u = 0; u < nu; ++u) {  // filter undecided: exact sign
                        const int i = und[u];
                        const int sgn = orient_exact3(C, i, q);
                        if (sgn < 0) cand[nc++] = i;
                        else if (sgn == 0 || o[i] < 0) o[i] = 0;
                    }
                if (nc == 0) {
                    if (came >= 0 && o[came] < 0) o[came] = 0;
                    // Badly conditioned cell (flat sliver): the rounding of the float orientations could be a
                    // visible part of the weights; recompute them exactly (rounded once).
                    loc.steps = steps;
                    if (!((bnd[0] + bnd[1]) + (bnd[2] + bnd[3]) <= 1e-13 * ((o[0] + o[1]) + (o[2] + o[3])))) {
                        finish_accurate3(loc, c, q, q3);
                        return loc;
                    }
                    const double w0 = o[0] > 0 ? o[0] : 0, w1 = o[1] > 0 ? o[1] : 0, w2 = o[2] > 0 ? o[2] : 0,
                                 w3 = o[3] > 0 ? o[3] : 0;
                    const double inv = 1.0 / ((w0 + w1) + (w2 + w3));  // > 0: the cell passed the check above
                    loc.cell = c;
                    for (std::size_t i = 0; i < 4; ++i) loc.vertices[i] = m_input_of_vertex[idx(C.v[i])];
                    loc.weights[0] = static_cast<Scalar>(w0 * inv);
                    loc.weights[1] = static_cast<Scalar>(w1 * inv);
                    loc.weights[2] = static_cast<Scalar>(w2 * inv);
                    loc.weights[3] = static_cast<Scalar>(w3 * inv);
                    for (std::size_t k = 0; k < 3; ++k) loc.point[k] = static_cast<Scalar>(q3[k]);
                    loc.status = locate_status::inside;
                    return loc;
                }
                if (check_far) {
                    check_far = false;
                    if (hint_far3(C, q)) {
                        c = grid_cell<D>(q);
                        rs = m_options.seed + static_cast<std::uint64_t>(c);
                        continue;
                    }
                }
                int pick = cand[0];
                if (nc > 1) {
                    splitmix64 rng(rs);
                    pick = cand[rng.below(static_cast<std::uint64_t>(nc))];
                    rs = rng.state();
                }
                const int next = C.n[pick];
                ++steps;
                if (static_cast<std::size_t>(next) >= m_finite) {
                    loc.steps = steps;
                    clamp<D>(loc, next, q);
                    return loc;
                }
                prev = c;
                c = next;
            }
        } else {
        // Stateless deterministic face order: a SplitMix64 stream seeded by the start cell.
        splitmix64 rng(m_options.seed + static_cast<std::uint64_t>(c));
        while (steps <= m_max_steps) {
            const cell& C = m_cells[idx(c)];
            const std::uint64_t r = rng.next();
            const int off = static_cast<int>((r >> 32) % (D + 1));
            int next = -1, came = -1;
            for (int t = 0; t <= D; ++t) {
                const int fi = (off + t) % (D + 1);
                if (C.n[fi] == prev) {
                    came = fi;
                    continue;
                }
                bool certain;
                double v = orient_value<D>(C, fi, q, certain, &bnd[fi]);
                if (!certain) {
                    const int sgn = orient_with<D>(C, fi, q);
                    if (sgn < 0) v = -1;
                    else if (v < 0 || sgn == 0) v = 0;
                }
                if (v < 0) {
                    next = C.n[fi];
                    came = fi;
                    break;
                }
                o[fi] = v;
            }
            if (next < 0) {
                if (came >= 0) {  // the facet we came through: q is on its inner side
                    bool certain;
                    const double v = orient_value<D>(C, came, q, certain, &bnd[came]);
                    o[came] = v > 0 ? v : 0;
                }
                // Badly conditioned cell (flat sliver): the rounding of the float orientations could be a visible
                // part of the weights; recompute them exactly (rounded once).
                double bsum = 0, osum = 0;
                for (int i = 0; i <= D; ++i) bsum += bnd[i], osum += o[i];
                if (!(bsum <= 1e-13 * osum))
                    for (int i = 0; i <= D; ++i) {
                        const double v = orient_accurate<D>(C, i, q);
                        o[i] = v > 0 ? v : 0;
                    }
                loc.steps = steps;
                finish_inside<D>(loc, c, o, q3, on_subspace);
                return loc;
            }
            ++steps;
            if (static_cast<std::size_t>(next) >= m_finite) {
                loc.steps = steps;
                clamp<D>(loc, next, q);
                return loc;
            }
            prev = c;
            c = next;
        }
        }
        // Step cap reached: brute force.
        loc.steps = steps;
        for (std::size_t fc = 0; fc < m_finite; ++fc) {
            const cell& C = m_cells[fc];
            bool in = true;
            for (int i = 0; i <= D && in; ++i) in = orient_with<D>(C, i, q) >= 0;
            if (!in) continue;
            for (int i = 0; i <= D; ++i) {
                const double v = orient_accurate<D>(C, i, q);
                o[i] = v > 0 ? v : 0;
            }
            finish_inside<D>(loc, static_cast<int>(fc), o, q3, on_subspace);
            return loc;
        }
        clamp<D>(loc, -1, q);
        return loc;
    }

    template <int D>
    void finish_inside(location<Scalar>& loc, int c, const double* o, const std::array<double, 3>& q3,
                       bool on_subspace) const noexcept {
        const cell& C = m_cells[idx(c)];
        double w[4] = {0, 0, 0, 0}, sum = 0;
        for (int i = 0; i <= D; ++i) {
            w[i] = o[i] > 0 ? o[i] : 0;
            sum += w[i];
        }
        if (!(sum > 0)) {  // cannot happen for a non-flat cell; keep the contract anyway
            for (int i = 0; i <= D; ++i) w[i] = 1.0;
            sum = D + 1;
        }
        loc.cell = c;
        const double inv = 1.0 / sum;
        for (int i = 0; i <= D; ++i) {
            loc.vertices[idx(i)] = m_input_of_vertex[idx(C.v[i])];
            loc.weights[idx(i)] = static_cast<Scalar>(w[i] * inv);
        }
        if (on_subspace) {
            loc.status = locate_status::inside;
            for (std::size_t k = 0; k < 3; ++k) loc.point[k] = static_cast<Scalar>(q3[k]);
        } else {
            loc.status = locate_status::clamped;
            reconstruct<D>(loc, C, w, sum);
        }
    }

    template <int D>
    void reconstruct(location<Scalar>& loc, const cell& C, const double* w, double sum) const noexcept {
        for (std::size_t k = 0; k < 3; ++k) {
            double s = 0;
            for (int i = 0; i <= D; ++i)
                if (C.v[i] >= 0) s += w[i] / sum * m_pts3[idx(C.v[i])][k];
            loc.point[k] = static_cast<Scalar>(s);
        }
    }

    // Closest point of hull facet (the finite vertices of infinite cell h) to q, in subspace coordinates.
    // bary[i] is the weight of cell vertex i (0 for the infinite slot); returns the squared distance.
    template <int D>
    double facet_closest(const cell& h, const double* q, double* bary) const noexcept {
        int f[3], fi[3], m = 0;
        for (int i = 0; i <= D; ++i) {
            bary[i] = 0;
            if (h.v[i] != k_inf) f[m] = h.v[i], fi[m++] = i;
        }
        if constexpr (D == 1) {
            bary[fi[0]] = 1;
            const double d = q[0] - P(f[0])[0];
            return d * d;
        } else if constexpr (D == 2) {
            const double* a = P(f[0]);
            const double* b = P(f[1]);
            const double ab[2] = {b[0] - a[0], b[1] - a[1]}, aq[2] = {q[0] - a[0], q[1] - a[1]};
            const double den = ab[0] * ab[0] + ab[1] * ab[1];
            double t = (aq[0] * ab[0] + aq[1] * ab[1]) / den;
            t = t <= 0 ? 0 : (t >= 1 ? 1 : t);
            bary[fi[0]] = 1 - t;
            bary[fi[1]] = t;
            const double dx = a[0] + t * ab[0] - q[0], dy = a[1] + t * ab[1] - q[1];
            return dx * dx + dy * dy;
        } else {
            // Ericson, Real-Time Collision Detection, 5.1.5 (closest point on triangle, Voronoi regions).
            const double* a = P(f[0]);
            const double* b = P(f[1]);
            const double* c = P(f[2]);
            double ab[3], ac[3], ap[3], bp[3], cp[3];
            for (int k = 0; k < 3; ++k) {
                ab[k] = b[k] - a[k];
                ac[k] = c[k] - a[k];
                ap[k] = q[k] - a[k];
                bp[k] = q[k] - b[k];
                cp[k] = q[k] - c[k];
            }
            auto dot = [](const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
            double u = 1, v = 0, w = 0;  // weights of a, b, c
            const double d1 = dot(ab, ap), d2 = dot(ac, ap);
            const double d3 = dot(ab, bp), d4 = dot(ac, bp);
            const double d5 = dot(ab, cp), d6 = dot(ac, cp);
            const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
            if (d1 <= 0 && d2 <= 0) {
                u = 1, v = 0, w = 0;
            } else if (d3 >= 0 && d4 <= d3) {
                u = 0, v = 1, w = 0;
            } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
                v = d1 / (d1 - d3);
                u = 1 - v, w = 0;
            } else if (d6 >= 0 && d5 <= d6) {
                u = 0, v = 0, w = 1;
            } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
                w = d2 / (d2 - d6);
                u = 1 - w, v = 0;
            } else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
                w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
                u = 0, v = 1 - w;
            } else {
                const double den = 1 / (va + vb + vc);
                v = vb * den;
                w = vc * den;
                u = 1 - v - w;
                if (u < 0) u = 0;
            }
            bary[fi[0]] = u;
            bary[fi[1]] = v;
            bary[fi[2]] = w;
            double d2s = 0;
            for (int k = 0; k < 3; ++k) {
                const double x = u * a[k] + v * b[k] + w * c[k] - q[k];
                d2s += x * x;
            }
            return d2s;
        }
    }

    // Is hull facet h visible from q (q on or beyond its plane)?
    template <int D>
    bool facet_visible(const cell& h, const double* q) const noexcept {
        return orient_with<D>(h, inf_pos<D>(h), q) >= 0;
    }

    template <int D>
    void clamp(location<Scalar>& loc, int h, const double* q) const noexcept {
        double bary[4] = {0, 0, 0, 0}, best_bary[4] = {0, 0, 0, 0};
        int cur = h;
        double d = 0;
        if (cur >= 0) {
            d = facet_closest<D>(m_cells[idx(cur)], q, bary);
            const int cap = static_cast<int>(m_cells.size() - m_finite) * 2 + 16;
            for (int it = 0; it < cap && cur >= 0; ++it) {
                const cell& H = m_cells[idx(cur)];
                int nz = 0, zi[4], nzi[4], nzn = 0;
                int zc = 0;
                for (int i = 0; i <= D; ++i) {
                    if (H.v[i] == k_inf) continue;
                    if (bary[i] > 0) nzi[nzn++] = i, ++nz;
                    else zi[zc++] = i;
                }
                if (nz == D) break;  // interior of a visible facet: the global nearest point
                int best = -1;
                double bd = d;
                double tb[4];
                auto consider = [&](int g) {
                    if (g < 0 || g == cur) return;
                    const cell& G = m_cells[idx(g)];
                    if (!facet_visible<D>(G, q)) return;
                    const double dg = facet_closest<D>(G, q, tb);
                    if (dg < bd) {
                        bd = dg;
                        best = g;
                        for (int k = 0; k < 4; ++k) best_bary[k] = tb[k];
                    }
                };
                if (nz == D - 1 || D == 1) {
                    // closest point on the ridge spanned by the non-zero vertices: the facets across each zero vertex
                    for (int k = 0; k < zc; ++k) consider(H.n[zi[k]]);
                } else {
                    // a vertex (D == 3): every hull facet around it
                    const int v = H.v[nzi[0]];
                    int g = cur, from = -1;
                    for (int guard = 0; guard < 4096; ++guard) {
                        const cell& G = m_cells[idx(g)];
                        // the two finite vertices of G other than v
                        int other[2], oc = 0;
                        for (int i = 0; i <= D; ++i)
                            if (G.v[i] != k_inf && G.v[i] != v && oc < 2) other[oc++] = i;
                        // step across the edge (v, G.v[other[0]]) unless that leads back
                        int nxt = G.n[other[1]];
                        if (nxt == from) nxt = G.n[other[0]];
                        from = g;
                        g = nxt;
                        if (g == cur) break;
                        consider(g);
                    }
                }
                if (best < 0) break;
                cur = best;
                d = bd;
                for (int k = 0; k < 4; ++k) bary[k] = best_bary[k];
            }
        }
        if (cur < 0) {  // brute force over all hull facets
            double bd = std::numeric_limits<double>::infinity();
            for (std::size_t g = m_finite; g < m_cells.size(); ++g) {
                double tb[4];
                const double dg = facet_closest<D>(m_cells[g], q, tb);
                if (dg < bd) {
                    bd = dg;
                    cur = static_cast<int>(g);
                    for (int k = 0; k < 4; ++k) bary[k] = tb[k];
                }
            }
        }
        const cell& H = m_cells[idx(cur)];
        const int k = inf_pos<D>(H);
        const int fc = H.n[k];
        const cell& F = m_cells[idx(fc)];
        double w[4] = {0, 0, 0, 0};
        for (int i = 0; i <= D; ++i) {
            if (i == k) continue;
            for (int j = 0; j <= D; ++j)
                if (F.v[j] == H.v[i]) w[j] = bary[i] > 0 ? bary[i] : 0;
        }
        double sum = 0;
        for (int j = 0; j <= D; ++j) sum += w[j];
        loc.cell = fc;
        loc.status = locate_status::clamped;
        for (int j = 0; j <= D; ++j) {
            loc.vertices[idx(j)] = m_input_of_vertex[idx(F.v[j])];
            loc.weights[idx(j)] = static_cast<Scalar>(w[j] / sum);
        }
        reconstruct<D>(loc, F, w, sum);
    }

    // ======================================== verify ========================================
    template <int D>
    status_result verify_d() const {
        std::vector<char> used(m_pts.size(), 0);
        const int nc = static_cast<int>(m_cells.size());
        for (int c = 0; c < nc; ++c) {
            const cell& C = m_cells[idx(c)];
            const int k = inf_pos<D>(C);
            if ((k < 0) != (static_cast<std::size_t>(c) < m_finite)) return fail("cell order (finite first) broken");
            if (k < 0 && orient_with<D>(C, 0, P(C.v[0])) <= 0)
                return fail("cell " + std::to_string(c) + " is not positively oriented");
            for (int i = 0; i <= D; ++i) {
                if (C.v[i] >= 0) used[idx(C.v[i])] = 1;
                const int nb = C.n[i];
                if (nb < 0 || nb >= nc) return fail("cell " + std::to_string(c) + " has an invalid neighbour");
                const cell& N = m_cells[idx(nb)];
                int j = -1;
                for (int t = 0; t <= D; ++t)
                    if (N.n[t] == c) j = t;
                if (j < 0) return fail("neighbours " + std::to_string(c) + " and " + std::to_string(nb) + " are not symmetric");
                int fa[3], fb[3], na = 0, nbn = 0;
                for (int t = 0; t <= D; ++t) {
                    if (t != i) fa[na++] = C.v[t];
                    if (t != j) fb[nbn++] = N.v[t];
                }
                sort_small(fa, na);
                sort_small(fb, nbn);
                if (!std::equal(fa, fa + na, fb)) return fail("cells " + std::to_string(c) + " and " + std::to_string(nb) + " do not share their facet");
                const int w = N.v[j];
                if (k < 0 && w >= 0) {  // local Delaunay (exact, no perturbation)
                    const double* pts[D + 2];
                    for (int t = 0; t <= D; ++t) pts[t] = P(C.v[t]);
                    pts[D + 1] = P(w);
                    int r;
                    if constexpr (D == 1) r = 0;
                    else if constexpr (D == 2) r = incircle(pts[0], pts[1], pts[2], pts[3]);
                    else r = insphere(pts[0], pts[1], pts[2], pts[3], pts[4]);
                    if (r > 0) return fail("vertex " + std::to_string(m_input_of_vertex[idx(w)]) +
                                           " is strictly inside the circumsphere of cell " + std::to_string(c));
                }
                if (k >= 0 && i != k && w >= 0 && orient_with<D>(C, k, P(w)) > 0)
                    return fail("hull is not convex at infinite cell " + std::to_string(c));
                if (k >= 0 && i == k && w < 0) return fail("infinite cell " + std::to_string(c) + " faces another infinite cell");
            }
        }
        for (std::size_t v = 0; v < used.size(); ++v)
            if (!used[v]) return fail("point " + std::to_string(m_input_of_vertex[v]) + " is not a vertex");
        return {};
    }
};

}  // namespace loco::geometry

#endif
