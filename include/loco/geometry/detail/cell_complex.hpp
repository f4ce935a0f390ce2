// The cell complex a triangulation is made of, and the orientation tests every stage runs on it (private to
// loco::geometry).
//
// Cells are simplices of dimension D (1..3) stored in slots v[0..D] of 4-vertex records; vertex id -1 is the
// infinite vertex, so the hull facets are the finite facets of the infinite cells and every cell has D + 1
// neighbours. Each cell is positively oriented (orient_d of its vertices in slot order > 0; for an infinite cell,
// with the infinite vertex replaced by any point beyond its hull facet). After a build, cells [0, finite) are the
// finite ones and the infinite cells follow.
#ifndef LOCO_GEOMETRY_DETAIL_CELL_COMPLEX_HPP
#define LOCO_GEOMETRY_DETAIL_CELL_COMPLEX_HPP

#include <loco/core/strict_fp.hpp>
#include <loco/geometry/predicates.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace loco::geometry::detail {

struct cell {
    int v[4];  // vertex ids (internal, -1 = infinite vertex); positively oriented
    int n[4];  // n[i]: neighbour cell across the facet opposite v[i]
};
constexpr int k_inf = -1;

inline std::size_t idx(int i) noexcept { return static_cast<std::size_t>(i); }

inline void sort_small(int* a, int n) noexcept {  // n <= 3
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && a[j] < a[j - 1]; --j) std::swap(a[j], a[j - 1]);
}

// Slot of the infinite vertex in c, -1 for a finite cell.
template <int D>
inline int inf_pos(const cell& c) noexcept {
    for (int i = 0; i <= D; ++i)
        if (c.v[i] == k_inf) return i;
    return -1;
}

struct cell_complex {
    std::vector<std::array<double, 3>> pts;   // vertex coordinates in the subspace frame (D used)
    std::vector<std::array<double, 3>> pts3;  // vertex coordinates in the input space
    std::vector<int> input_of_vertex;         // representative input index of each vertex
    std::vector<cell> cells;                  // [0, finite) finite, then infinite (after a build)
    std::size_t finite = 0;

    const double* P(int v) const noexcept { return pts[idx(v)].data(); }

    // Orientation of cell c with its vertex i replaced by point q (exact sign).
    template <int D>
    int orient_with(const cell& c, int i, const double* q) const noexcept {
        const double* p[D + 1];
        for (int k = 0; k <= D; ++k) p[k] = (k == i) ? q : P(c.v[k]);
        return orient_d<D>(p);
    }

    // Filtered floating-point value of the same orientation; `certain` false when the sign needs the exact test.
    template <int D>
    double orient_value(const cell& c, int i, const double* q, bool& certain, double* bound = nullptr) const noexcept {
        const double* p[D + 1];
        for (int k = 0; k <= D; ++k) p[k] = (k == i) ? q : P(c.v[k]);
        double det = 0;
        if constexpr (D == 1) {
            det = p[1][0] - p[0][0];
            certain = true;
            if (bound) *bound = std::numeric_limits<double>::epsilon() * std::fabs(det);
        } else if constexpr (D == 2) {
            certain = orient2d_filter(p[0], p[1], p[2], det, bound);
        } else {
            certain = orient3d_filter_shewchuk(p[1], p[0], p[2], p[3], det, bound);
        }
        return det;
    }

    // The vertices of tetrahedron c relative to q (D = 3): X[i], Y[i], Z[i] = P(v[i]) - q, per axis. Written out,
    // not as a loop: g++ -O2 does not unroll one, and X, Y, Z then stay in memory instead of registers.
    void relative_to(const cell& c, const double* q, double (&X)[4], double (&Y)[4], double (&Z)[4]) const noexcept {
        const double *a = P(c.v[0]), *b = P(c.v[1]), *d = P(c.v[2]), *e = P(c.v[3]);
        X[0] = a[0] - q[0], Y[0] = a[1] - q[1], Z[0] = a[2] - q[2];
        X[1] = b[0] - q[0], Y[1] = b[1] - q[1], Z[1] = b[2] - q[2];
        X[2] = d[0] - q[0], Y[2] = d[1] - q[1], Z[2] = d[2] - q[2];
        X[3] = e[0] - q[0], Y[3] = e[1] - q[1], Z[3] = e[2] - q[2];
    }

    // All four orientations of a tetrahedron with each vertex in turn replaced by q (D = 3), sharing the 2x2
    // minors: Shewchuk's orient3d evaluation relative to q (so his bound A applies to each value unchanged).
    void orient_all3(const cell& c, const double* q, double* o, double* bnd) const noexcept {
        double X[4], Y[4], Z[4];
        relative_to(c, q, X, Y, Z);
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
        constexpr double k = k_o3d_bound_a;
        bnd[0] = k * (zb * pcd + zc * pbd + zd * pbc);
        bnd[1] = k * (za * pcd + zc * pad + zd * pac);
        bnd[2] = k * (za * pbd + zb * pad + zd * pab);
        bnd[3] = k * (za * pbc + zb * pac + zc * pab);
    }

    // The same four orientations with one semi-static error bound for all of them (returned): every permanent of
    // orient_all3 is at most 6 MX MY MZ (MX = max |X_i| etc.; rounding is monotone), so bound = K fl(MX MY MZ) with
    // K = 6 A (1 + 1e-9) is at least each of Shewchuk's bounds A * permanent. Cheaper; looser.
    [[gnu::always_inline]] double orient_all3_semi(const cell& c, const double* q, double* o) const noexcept {
        double X[4], Y[4], Z[4];
        relative_to(c, q, X, Y, Z);
        const double mab = X[0] * Y[1] - X[1] * Y[0], mac = X[0] * Y[2] - X[2] * Y[0];
        const double mad = X[0] * Y[3] - X[3] * Y[0], mbc = X[1] * Y[2] - X[2] * Y[1];
        const double mbd = X[1] * Y[3] - X[3] * Y[1], mcd = X[2] * Y[3] - X[3] * Y[2];
        o[0] = Z[1] * mcd - Z[2] * mbd + Z[3] * mbc;
        o[1] = -(Z[0] * mcd - Z[2] * mad + Z[3] * mac);
        o[2] = Z[0] * mbd - Z[1] * mad + Z[3] * mab;
        o[3] = -(Z[0] * mbc - Z[1] * mac + Z[2] * mab);
        const double mx = max_abs4(X[0], X[1], X[2], X[3]), my = max_abs4(Y[0], Y[1], Y[2], Y[3]);
        const double mz = max_abs4(Z[0], Z[1], Z[2], Z[3]);
        constexpr double k = 6.0 * k_o3d_bound_a * (1.0 + 1e-9);
        return k * (mx * my * mz);
    }

    // The same orientation computed exactly and rounded (for the weights of badly conditioned cells).
    template <int D>
    double orient_accurate(const cell& c, int i, const double* q) const noexcept {
        const double* p[D + 1];
        for (int k = 0; k <= D; ++k) p[k] = (k == i) ? q : P(c.v[k]);
        if constexpr (D == 1) return p[1][0] - p[0][0];
        else if constexpr (D == 2) return orient2d_exact_value(p[0], p[1], p[2]);
        else return orient3d_exact_value_shewchuk(p[1], p[0], p[2], p[3]);
    }
};

}  // namespace loco::geometry::detail

#endif
