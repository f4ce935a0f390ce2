// Per-cell barycentric frames of a 3D triangulation (private to loco::geometry): a shortcut for hinted locate when
// the query is still inside the hint cell, as on a drifting stream. The walk (walk.hpp) stays the reference; the
// shortcut answers only when it can certify what the walk would answer (the hint cell, no step, weights within
// k_frame_accuracy of the exact ones), and otherwise leaves the query to the walk.
//
// Frame of cell (p0, p1, p2, p3): M ~ A^-1 with A = [p1 - p0, p2 - p0, p3 - p0] (columns), so the barycentric
// weights of q are l' = (l1, l2, l3) = M (q - p0) and l0 = 1 - (l1 + l2 + l3), evaluated in double with rounding.
// Certificate (u = 2^-53, for any double matrix M): let G = M A - I (g >= max |G_ij|, bounded at build time from the
// computed residual), r = max_i sum_k |M_ik|, delta = max_k |fl(q_k - p0_k)|, and lambda the exact weights. Since
// q - p0 = A lambda', M (q - p0) = lambda' + G lambda', so each computed weight is off by at most
// g S + 4.1 u r delta (i >= 1; S = sum_{j>=1} |lambda_j|) and l0 by at most 3 g S + 12.3 u r delta + 3.3 u once every
// computed weight is positive (then sum l' < 1 + 3u, l0 < 1); with g <= 1/64 that gives S <= 1.1 + 14 u r delta and
// every error below tau = 4.25 (g + u) + 16.5 u r delta. So all four computed weights > tau (computed with rounding,
// covered by the margins above) means all exact weights > 0: q is strictly inside, where the walk stops at once
// with this cell. Cells whose tau could exceed k_frame_accuracy for a point inside them (slivers: large r times the
// cell's extent, or a large residual) get no frame (tau = +inf) and are always walked; so do cells whose g or r is not
// finite (products that overflow: a NaN must not be dropped by max_of).
// FMA contraction (-march=native, -ffp-contract=fast) keeps the bound: contracting a*b+c only removes roundings from
// the error terms above, and each weight is computed once and used both for the test and as the answer. Underflow and
// flush-to-zero add absolute errors of about 1e-308 per operation, far below the tau term 4.25 u that absorbs them.
#ifndef LOCO_GEOMETRY_DETAIL_CELL_FRAME_HPP
#define LOCO_GEOMETRY_DETAIL_CELL_FRAME_HPP

#include <loco/core/strict_fp.hpp>
#include <loco/geometry/detail/cell_complex.hpp>
#include <loco/geometry/location.hpp>
#include <loco/geometry/predicates.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace loco::geometry::detail {

struct cell_frame {
    double m[3][3];  // rows: the gradients of l1, l2, l3 (p0 = the cell's vertex v[0])
    double tau0;     // tau = tau0 + tau1 * delta (+inf: no frame)
    double tau1;
};

// Weights accepted from a frame are within this of the exact ones (the walk's own float weights are within about
// 1.25e-13: at most 4 bounds of 1e-13 / 4 relative to the orientation sum, walk.hpp).
constexpr double k_frame_accuracy = 1e-13;
// Frames are built for triangulations of at most this many finite cells (88 bytes each: 11.5 MB at most).
constexpr std::size_t k_frame_max_cells = std::size_t{1} << 17;

// |row . e - diag| plus a bound on its rounding and on that of e (e = an edge rounded once): 4 operations on terms
// whose magnitudes sum to at most P + 1 (P = sum_k |row_k| |e_k|), and u P for the edge, so 8 u (P + 1) covers both.
inline double frame_residual(const double* row, double ex, double ey, double ez, double diag) noexcept {
    const double s = ((row[0] * ex + row[1] * ey) + row[2] * ez) - diag;
    const double perm = (std::fabs(row[0] * ex) + std::fabs(row[1] * ey)) + (std::fabs(row[2] * ez) + 1.0);
    return std::fabs(s) + 8 * k_eps * perm;
}

// g >= max |M A - I| over the nine entries (rows m0, m1, m2 of M; columns a, b, c of A), from frame_residual.
inline double frame_residual_max(const double* m0, const double* m1, const double* m2, double ax, double ay, double az,
                                 double bx, double by, double bz, double cx, double cy, double cz) noexcept {
    double g = max_of(max_of(frame_residual(m0, ax, ay, az, 1), frame_residual(m0, bx, by, bz, 0)),
                      frame_residual(m0, cx, cy, cz, 0));
    g = max_of(g, max_of(max_of(frame_residual(m1, ax, ay, az, 0), frame_residual(m1, bx, by, bz, 1)),
                         frame_residual(m1, cx, cy, cz, 0)));
    return max_of(g, max_of(max_of(frame_residual(m2, ax, ay, az, 0), frame_residual(m2, bx, by, bz, 0)),
                            frame_residual(m2, cx, cy, cz, 1)));
}

// The frame of finite cell C (D = 3); tau0 = +inf when the certificate would be too loose for k_frame_accuracy.
// Written out rather than in loops over axes: g++ -O2 would keep the small arrays of such loops in memory.
inline cell_frame make_frame(const cell_complex& cx, const cell& C) noexcept {
    constexpr double u = k_eps;
    cell_frame f;
    const double *p0 = cx.P(C.v[0]), *p1 = cx.P(C.v[1]), *p2 = cx.P(C.v[2]), *p3 = cx.P(C.v[3]);
    f.tau0 = std::numeric_limits<double>::infinity();
    f.tau1 = 0;
    // edges a, b, c = p1, p2, p3 - p0 (rounded once); rows of M = adj(A) / det A: b x c, c x a, a x b over det
    const double ax = p1[0] - p0[0], ay = p1[1] - p0[1], az = p1[2] - p0[2];
    const double bx = p2[0] - p0[0], by = p2[1] - p0[1], bz = p2[2] - p0[2];
    const double cx_ = p3[0] - p0[0], cy = p3[1] - p0[1], cz = p3[2] - p0[2];
    const double bc[3] = {by * cz - bz * cy, bz * cx_ - bx * cz, bx * cy - by * cx_};
    const double ca[3] = {cy * az - cz * ay, cz * ax - cx_ * az, cx_ * ay - cy * ax};
    const double ab[3] = {ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx};
    const double det = (ax * bc[0] + ay * bc[1]) + az * bc[2];
    if (!(std::fabs(det) > 0) || !std::isfinite(det)) {
        for (auto& row : f.m) row[0] = row[1] = row[2] = 0;
        return f;
    }
    const double inv = 1.0 / det;
    f.m[0][0] = bc[0] * inv, f.m[0][1] = bc[1] * inv, f.m[0][2] = bc[2] * inv;
    f.m[1][0] = ca[0] * inv, f.m[1][1] = ca[1] * inv, f.m[1][2] = ca[2] * inv;
    f.m[2][0] = ab[0] * inv, f.m[2][1] = ab[1] * inv, f.m[2][2] = ab[2] * inv;
    const double r = max_of(max_of(std::fabs(f.m[0][0]) + std::fabs(f.m[0][1]) + std::fabs(f.m[0][2]),
                                   std::fabs(f.m[1][0]) + std::fabs(f.m[1][1]) + std::fabs(f.m[1][2])),
                            std::fabs(f.m[2][0]) + std::fabs(f.m[2][1]) + std::fabs(f.m[2][2]));
    // g >= max |M A - I| (exact A), from the computed residual (frame_residual)
    double g = frame_residual_max(f.m[0], f.m[1], f.m[2], ax, ay, az, bx, by, bz, cx_, cy, cz);
    if (!std::isfinite(g) || !std::isfinite(r)) return f;  // max_of would drop a NaN: overflowed products, no frame
    g *= 1 + 1e-6;
    const double tau0 = 4.25 * (g + u), tau1 = 16.5 * u * r * (1 + 1e-6);
    // inside the cell delta <= the largest edge coordinate (up to rounding): the largest tau an accepted query has
    const double extent = max_of(max_of(max_abs4(ax, ay, az, bx), max_abs4(by, bz, cx_, cy)), std::fabs(cz));
    if (!(g <= 1.0 / 64) || !(tau0 + tau1 * extent * (1 + 1e-6) <= k_frame_accuracy)) return f;
    f.tau0 = tau0;
    f.tau1 = tau1;
    return f;
}

// Frames are built this many cells at a time by make_frame_block.
constexpr std::size_t k_frame_block = 64;

// The frames of cells [first, first + n) (n <= k_frame_block) into out: make_frame's arithmetic, operation for
// operation, on structure-of-arrays blocks and with selects in place of its early returns, so that the compiler can
// vectorize the loop (the quiet comparisons std::isgreater and std::islessequal cannot trap, so they need no
// branch). make_frame is the reference: test_cell_frames holds the two equal bit for bit without FMA, and within
// the bound any two certified frames of a cell obey with it (the compiler may fuse other products in each loop).
inline void make_frame_block(const cell_complex& cx, std::size_t first, std::size_t n, cell_frame* out) noexcept {
    constexpr double u = k_eps, inf = std::numeric_limits<double>::infinity();
    double e[9][k_frame_block];  // edges a, b, c = p1, p2, p3 - p0, by coordinate
    for (std::size_t i = 0; i < n; ++i) {
        const cell& C = cx.cells[first + i];
        const double *p0 = cx.P(C.v[0]), *p1 = cx.P(C.v[1]), *p2 = cx.P(C.v[2]), *p3 = cx.P(C.v[3]);
        for (std::size_t k = 0; k < 3; ++k) {
            e[k][i] = p1[k] - p0[k];
            e[3 + k][i] = p2[k] - p0[k];
            e[6 + k][i] = p3[k] - p0[k];
        }
    }
    double m[9][k_frame_block], t0[k_frame_block], t1[k_frame_block];
    for (std::size_t i = 0; i < n; ++i) {
        const double ax = e[0][i], ay = e[1][i], az = e[2][i];
        const double bx = e[3][i], by = e[4][i], bz = e[5][i];
        const double cx_ = e[6][i], cy = e[7][i], cz = e[8][i];
        const double bc0 = by * cz - bz * cy, bc1 = bz * cx_ - bx * cz, bc2 = bx * cy - by * cx_;
        const double ca0 = cy * az - cz * ay, ca1 = cz * ax - cx_ * az, ca2 = cx_ * ay - cy * ax;
        const double ab0 = ay * bz - az * by, ab1 = az * bx - ax * bz, ab2 = ax * by - ay * bx;
        const double det = (ax * bc0 + ay * bc1) + az * bc2;
        const bool nonzero = std::isgreater(std::fabs(det), 0.0), finite_det = std::isfinite(det);
        const bool has_inverse = nonzero & finite_det;
        const double inv = 1.0 / det;
        const double m00 = bc0 * inv, m01 = bc1 * inv, m02 = bc2 * inv;
        const double m10 = ca0 * inv, m11 = ca1 * inv, m12 = ca2 * inv;
        const double m20 = ab0 * inv, m21 = ab1 * inv, m22 = ab2 * inv;
        const double r = max_of(max_of(std::fabs(m00) + std::fabs(m01) + std::fabs(m02),
                                       std::fabs(m10) + std::fabs(m11) + std::fabs(m12)),
                                std::fabs(m20) + std::fabs(m21) + std::fabs(m22));
        const double row0[3] = {m00, m01, m02}, row1[3] = {m10, m11, m12}, row2[3] = {m20, m21, m22};
        const double g = frame_residual_max(row0, row1, row2, ax, ay, az, bx, by, bz, cx_, cy, cz);
        const bool finite_g = std::isfinite(g), finite_r = std::isfinite(r);
        const double gs = g * (1 + 1e-6);
        const double tau0 = 4.25 * (gs + u), tau1 = 16.5 * u * r * (1 + 1e-6);
        const double extent = max_of(max_of(max_abs4(ax, ay, az, bx), max_abs4(by, bz, cx_, cy)), std::fabs(cz));
        const bool small_g = std::islessequal(gs, 1.0 / 64);
        const bool accurate = std::islessequal(tau0 + tau1 * extent * (1 + 1e-6), k_frame_accuracy);
        const bool framed = has_inverse & finite_g & finite_r & small_g & accurate;
        m[0][i] = has_inverse ? m00 : 0.0, m[1][i] = has_inverse ? m01 : 0.0, m[2][i] = has_inverse ? m02 : 0.0;
        m[3][i] = has_inverse ? m10 : 0.0, m[4][i] = has_inverse ? m11 : 0.0, m[5][i] = has_inverse ? m12 : 0.0;
        m[6][i] = has_inverse ? m20 : 0.0, m[7][i] = has_inverse ? m21 : 0.0, m[8][i] = has_inverse ? m22 : 0.0;
        t0[i] = framed ? tau0 : inf;
        t1[i] = framed ? tau1 : 0.0;
    }
    for (std::size_t i = 0; i < n; ++i) {
        cell_frame& f = out[i];
        for (std::size_t k = 0; k < 9; ++k) f.m[k / 3][k % 3] = m[k][i];
        f.tau0 = t0[i];
        f.tau1 = t1[i];
    }
}

// Frames of the finite cells [0, cx.finite) of a 3D triangulation, or none above k_frame_max_cells.
inline std::vector<cell_frame> make_frames(const cell_complex& cx) {
    std::vector<cell_frame> frames;
    if (cx.finite > k_frame_max_cells) return frames;
    frames.resize(cx.finite);
    for (std::size_t c = 0; c < cx.finite; c += k_frame_block)
        make_frame_block(cx, c, std::min(k_frame_block, cx.finite - c), frames.data() + c);
    return frames;
}

// Locates q (3D) in finite cell c by its frame alone: true and loc set (status inside, steps 0) when q is certainly
// strictly inside c; false (loc untouched) when the walk has to decide. Out of line so that it does not change the
// code layout and register allocation of the walk's loop in locate_walk.
template <class Scalar>
[[gnu::noinline]] inline bool locate_in_frame(const cell_complex& cx, const cell_frame& f, int c, const double* q,
                            location<Scalar>& loc) noexcept {
    const cell& C = cx.cells[idx(c)];
    const double* p0 = cx.P(C.v[0]);
    const double d0 = q[0] - p0[0], d1 = q[1] - p0[1], d2 = q[2] - p0[2];
    const double l1 = f.m[0][0] * d0 + f.m[0][1] * d1 + f.m[0][2] * d2;
    const double l2 = f.m[1][0] * d0 + f.m[1][1] * d1 + f.m[1][2] * d2;
    const double l3 = f.m[2][0] * d0 + f.m[2][1] * d1 + f.m[2][2] * d2;
    const double l0 = 1.0 - ((l1 + l2) + l3);
    const double tau = f.tau0 + f.tau1 * max_of(max_of(std::fabs(d0), std::fabs(d1)), std::fabs(d2));
    if (!(l0 > tau && l1 > tau && l2 > tau && l3 > tau)) return false;  // a NaN anywhere rejects
    loc.cell = c;
    for (std::size_t i = 0; i < 4; ++i) loc.vertices[i] = cx.input_of_vertex[idx(C.v[i])];
    loc.weights[0] = static_cast<Scalar>(l0);
    loc.weights[1] = static_cast<Scalar>(l1);
    loc.weights[2] = static_cast<Scalar>(l2);
    loc.weights[3] = static_cast<Scalar>(l3);
    for (std::size_t k = 0; k < 3; ++k) loc.point[k] = static_cast<Scalar>(q[k]);
    loc.status = locate_status::inside;
    loc.steps = 0;
    return true;
}

}  // namespace loco::geometry::detail

#endif
