// Visibility walks over a triangulation's cells (private to loco::geometry): the exact walk that locates each
// point of a build, and the walk of locate with its barycentric weights.
//
// locate's walk: from the hint cell (or the jump grid's cell; a hint cell that the query is outside of and more
// than about one cell away from is replaced by the grid's cell too). In 3D the four orientations of a cell are
// evaluated at once (shared 2x2 minors, a semi-static filter, then Shewchuk's per-orientation bounds when needed)
// and reused as the barycentric weights (a cell where all four are certainly positive ends the walk after one
// branch); the facet the walk came through is not tested again, and among the facets
// the query certainly lies beyond one is chosen by a SplitMix64 stream (lower dimensions: faces tried from a
// SplitMix64-chosen start). Undecided signs are settled exactly. Leaving through a hull facet hands over to the
// nearest-hull-point search (hull_projection.hpp); the step cap falls back to a brute-force scan of all cells.
#ifndef LOCO_GEOMETRY_DETAIL_WALK_HPP
#define LOCO_GEOMETRY_DETAIL_WALK_HPP

#include <loco/core/rng.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/geometry/detail/cell_complex.hpp>
#include <loco/geometry/detail/cell_frame.hpp>
#include <loco/geometry/detail/hull_projection.hpp>
#include <loco/geometry/detail/jump_grid.hpp>
#include <loco/geometry/location.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace loco::geometry::detail {

// Visibility walk with exact predicates (build time); ends in a finite cell containing q or an infinite cell
// whose hull facet q sees.
template <int D>
inline int walk_exact(const cell_complex& cx, const double* q, int c, splitmix64& rng) {
    {
        const int k = inf_pos<D>(cx.cells[idx(c)]);
        if (k >= 0) {
            if (cx.orient_with<D>(cx.cells[idx(c)], k, q) > 0) return c;
            c = cx.cells[idx(c)].n[k];
        }
    }
    int prev = -1;
    if constexpr (D == 3) {
        // All four orientations at once with the semi-static bound; among the facets q is certainly beyond, one
        // at random; when there is none, the undecided facets are settled exactly.
        double o[4];
        for (;;) {
            const cell& C = cx.cells[idx(c)];
            if ((C.v[0] | C.v[1] | C.v[2] | C.v[3]) < 0) return c;
            const double b = cx.orient_all3_semi(C, q, o);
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
                    if (cx.orient_with<D>(C, und[u], q) < 0) next = C.n[und[u]];
            }
            if (next < 0) return c;
            prev = c;
            c = next;
        }
    }
    for (;;) {
        const cell& C = cx.cells[idx(c)];
        if (C.v[0] == k_inf || C.v[1] == k_inf || (D >= 2 && C.v[2] == k_inf) || (D >= 3 && C.v[3] == k_inf))
            return c;
        const int off = static_cast<int>(rng.below(D + 1));
        int next = -1;
        for (int t = 0; t <= D; ++t) {
            const int i = (off + t) % (D + 1);
            if (C.n[i] == prev) continue;
            if (cx.orient_with<D>(C, i, q) < 0) {
                next = C.n[i];
                break;
            }
        }
        if (next < 0) return c;
        prev = c;
        c = next;
    }
}

// Sets loc to cell c with barycentric weights o (the orientations of q against each facet, clamped at 0): status
// inside with point q3 when the query lies on the affine hull, else clamped with the point the weights give.
template <int D, class Scalar>
inline void finish_inside(const cell_complex& cx, location<Scalar>& loc, int c, const double* o,
                   const std::array<double, 3>& q3, bool on_subspace) noexcept {
    const cell& C = cx.cells[idx(c)];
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
        loc.vertices[idx(i)] = cx.input_of_vertex[idx(C.v[i])];
        loc.weights[idx(i)] = static_cast<Scalar>(w[i] * inv);
    }
    if (on_subspace) {
        loc.status = locate_status::inside;
        for (std::size_t k = 0; k < 3; ++k) loc.point[k] = static_cast<Scalar>(q3[k]);
    } else {
        loc.status = locate_status::clamped;
        reconstruct<D>(cx, loc, C, w, sum);
    }
}

// A 3D hint cell is far from a query outside it when the query lies beyond the cell's bounding box enlarged by
// half its width on some axis (more than about one cell away): a walk from there would cost more than a cold
// start from the jump grid.
inline bool hint_far3(const cell_complex& cx, const cell& C, const double* q) noexcept {
    bool far = false;
    for (int k = 0; k < 3; ++k) {
        const double a = cx.P(C.v[0])[k], b = cx.P(C.v[1])[k], c = cx.P(C.v[2])[k], d = cx.P(C.v[3])[k];
        const double lo = min_of(min_of(a, b), min_of(c, d)), hi = max_of(max_of(a, b), max_of(c, d));
        far |= std::fabs(2 * q[k] - (lo + hi)) > 2 * (hi - lo);
    }
    return far;
}
// Out of line (rare paths of the 3D walk; keeps the hot loop's registers free).
[[gnu::noinline]] inline int orient_exact3(const cell_complex& cx, const cell& C, int i, const double* q) noexcept {
    return cx.orient_with<3>(C, i, q);
}
template <class Scalar>
[[gnu::noinline]] inline void finish_accurate3(const cell_complex& cx, location<Scalar>& loc, int c, const double* q,
                                        const std::array<double, 3>& q3) noexcept {
    double o[4];
    for (int i = 0; i < 4; ++i) o[i] = cx.orient_accurate<3>(cx.cells[idx(c)], i, q);
    finish_inside<3>(cx, loc, c, o, q3, true);
}

// Location of q (subspace coordinates; q3 the query in the input space) by a visibility walk from `hint` (a cell id,
// or -1: the jump grid's cell), with the face order drawn from SplitMix64 streams seeded by `seed` and at most
// max_steps steps before a brute-force scan of every cell; on_subspace false: the query was projected onto the
// affine hull (status clamped even inside). D = 3: a hint cell with a frame (cell_frame.hpp; `frames` empty: none)
// first tries that; when it answers, the status, cell, vertices, steps and point are the walk's, and the weights are
// within k_frame_accuracy = 1e-13 of the exact ones (the walk's within 1.25e-13), not bit-identical to the walk's.
template <int D, class Scalar>
inline location<Scalar> locate_walk(const cell_complex& cx, const jump_grid& grid,
                                    const std::vector<cell_frame>& frames, std::uint64_t seed, int max_steps,
                                    const double* q, const std::array<double, 3>& q3, int hint,
                                    bool on_subspace) noexcept {
    location<Scalar> loc;
    if constexpr (D == 3)
        if (hint >= 0 && static_cast<std::size_t>(hint) < frames.size() &&
            locate_in_frame(cx, frames[idx(hint)], hint, q, loc))
            return loc;
    const int ncells = static_cast<int>(cx.cells.size());
    int c = (hint >= 0 && hint < ncells) ? hint : grid.cell_at<D>(q);
    // A hint far from the query: start from the jump grid instead. In 1D / 2D: about a vertex spacing away. In
    // 3D: checked only when q is not in the hint cell itself, by hint_far3.
    auto hint_far = [&](int h) noexcept {
        const cell& H = cx.cells[idx(h)];
        const double* pv = cx.P(H.v[0] != k_inf ? H.v[0] : H.v[1]);
        bool far = false;
        for (int k = 0; k < D; ++k) far = far || std::fabs(q[k] - pv[k]) * grid.far_inv[k] > 1.5;
        return far;
    };
    bool check_far = c == hint && (D == 3 || grid.far_n > 2);
    if (D != 3 && check_far && hint_far(c)) c = grid.cell_at<D>(q);
    if (static_cast<std::size_t>(c) >= cx.finite) c = cx.cells[idx(c)].n[inf_pos<D>(cx.cells[idx(c)])];
    int prev = -1, steps = 0;
    double o[4] = {0, 0, 0, 0}, bnd[4] = {0, 0, 0, 0};
    // One step across a facet into cell `next`; true when that is an infinite cell: q lies beyond its hull facet and
    // loc is the nearest hull point.
    auto step_to = [&](int next) noexcept {
        ++steps;
        if (static_cast<std::size_t>(next) >= cx.finite) {
            loc.steps = steps;
            clamp_to_hull<D>(cx, loc, next, q);
            return true;
        }
        prev = c;
        c = next;
        return false;
    };
    if constexpr (D == 3) {
        // All four orientations of each visited cell at once (shared minors). The facet the walk came through
        // is not tested (q is strictly on its inner side). Among the facets q certainly lies beyond, one is
        // chosen by a SplitMix64 stream seeded by the start cell (drawn only when there are several); facets
        // the filter cannot decide are settled exactly only when no facet is certainly negative.
        std::uint64_t rs = seed + static_cast<std::uint64_t>(c);
        // q in cell C with orientations o, accurate enough (checked by the caller): the weights, rounded from o.
        auto finish_float = [&](const cell& C) noexcept {
            const double w0 = o[0] > 0 ? o[0] : 0, w1 = o[1] > 0 ? o[1] : 0, w2 = o[2] > 0 ? o[2] : 0,
                         w3 = o[3] > 0 ? o[3] : 0;
            const double inv = 1.0 / ((w0 + w1) + (w2 + w3));  // > 0: the cell passed the caller's check
            loc.cell = c;
            for (std::size_t i = 0; i < 4; ++i) loc.vertices[i] = cx.input_of_vertex[idx(C.v[i])];
            loc.weights[0] = static_cast<Scalar>(w0 * inv);
            loc.weights[1] = static_cast<Scalar>(w1 * inv);
            loc.weights[2] = static_cast<Scalar>(w2 * inv);
            loc.weights[3] = static_cast<Scalar>(w3 * inv);
            for (std::size_t k = 0; k < 3; ++k) loc.point[k] = static_cast<Scalar>(q3[k]);
            loc.status = locate_status::inside;
        };
        while (steps <= max_steps) {
            const cell& C = cx.cells[idx(c)];
            // the neighbours' records load while this cell's orientations are computed (large triangulations:
            // the next step's cell is then usually in cache)
            __builtin_prefetch(&cx.cells[idx(C.n[0])]);
            __builtin_prefetch(&cx.cells[idx(C.n[1])]);
            __builtin_prefetch(&cx.cells[idx(C.n[2])]);
            __builtin_prefetch(&cx.cells[idx(C.n[3])]);
            int cand[4], nc = 0, und[4], nu = 0, came = -1;
            // Facet i (not the one the walk came through) into cand (q certainly beyond it) or und (undecided).
            // Called once per facet, not in a loop: g++ -O2 would keep a loop, with one shared branch per test.
            auto sort_facet = [&](int i) noexcept {
                if (i == came) return;
                if (o[i] < -bnd[i]) cand[nc++] = i;
                else if (!(o[i] > bnd[i])) und[nu++] = i;
            };
            // semi-static filter first
            const double b = cx.orient_all3_semi(C, q, o);
            bnd[0] = bnd[1] = bnd[2] = bnd[3] = b;
            const bool in = (o[0] > b) & (o[1] > b) & (o[2] > b) & (o[3] > b);  // & not &&: one branch; NaN: false
            if (in && 4 * b <= 1e-13 * ((o[0] + o[1]) + (o[2] + o[3]))) {
                // q certainly inside, weights accurate: the answer the sorting below would reach, after one branch
                // rather than a branch per facet (on a drifting stream q leaves its hint cell about every other
                // query, so those mispredict)
                loc.steps = steps;
                finish_float(C);
                return loc;
            }
            came = C.n[0] == prev ? 0 : C.n[1] == prev ? 1 : C.n[2] == prev ? 2 : C.n[3] == prev ? 3 : -1;
            sort_facet(0), sort_facet(1), sort_facet(2), sort_facet(3);
            if (nc == 0 && (nu > 0 || !(4 * bnd[0] <= 1e-13 * ((o[0] + o[1]) + (o[2] + o[3]))))) {
                // no facet certainly crossed, and undecided ones or weights needing accuracy (slivers):
                // Shewchuk's per-orientation bounds
                cx.orient_all3(C, q, o, bnd);
                nc = nu = 0;
                sort_facet(0), sort_facet(1), sort_facet(2), sort_facet(3);
            }
            if (nc == 0)
                for (int u = 0; u < nu; ++u) {  // filter undecided: exact sign
                    const int i = und[u];
                    const int sgn = orient_exact3(cx, C, i, q);
                    if (sgn < 0) cand[nc++] = i;
                    else if (sgn == 0 || o[i] < 0) o[i] = 0;
                }
            if (nc == 0) {
                if (came >= 0 && o[came] < 0) o[came] = 0;
                // Badly conditioned cell (flat sliver): the rounding of the float orientations could be a
                // visible part of the weights; recompute them exactly (rounded once).
                loc.steps = steps;
                if (!((bnd[0] + bnd[1]) + (bnd[2] + bnd[3]) <= 1e-13 * ((o[0] + o[1]) + (o[2] + o[3])))) {
                    finish_accurate3(cx, loc, c, q, q3);
                    return loc;
                }
                finish_float(C);
                return loc;
            }
            if (check_far) {
                check_far = false;
                if (hint_far3(cx, C, q)) {
                    c = grid.cell_at<D>(q);
                    rs = seed + static_cast<std::uint64_t>(c);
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
            if (step_to(next)) return loc;
        }
    } else {
        // Stateless deterministic face order: a SplitMix64 stream seeded by the start cell.
        splitmix64 rng(seed + static_cast<std::uint64_t>(c));
        while (steps <= max_steps) {
            const cell& C = cx.cells[idx(c)];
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
                double v = cx.orient_value<D>(C, fi, q, certain, &bnd[fi]);
                if (!certain) {
                    const int sgn = cx.orient_with<D>(C, fi, q);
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
                    const double v = cx.orient_value<D>(C, came, q, certain, &bnd[came]);
                    o[came] = v > 0 ? v : 0;
                }
                // Badly conditioned cell (flat sliver): the rounding of the float orientations could be a visible
                // part of the weights; recompute them exactly (rounded once).
                double bsum = 0, osum = 0;
                for (int i = 0; i <= D; ++i) bsum += bnd[i], osum += o[i];
                if (!(bsum <= 1e-13 * osum))
                    for (int i = 0; i <= D; ++i) {
                        const double v = cx.orient_accurate<D>(C, i, q);
                        o[i] = v > 0 ? v : 0;
                    }
                loc.steps = steps;
                finish_inside<D>(cx, loc, c, o, q3, on_subspace);
                return loc;
            }
            if (step_to(next)) return loc;
        }
    }
    // Step cap reached: brute force.
    loc.steps = steps;
    for (std::size_t fc = 0; fc < cx.finite; ++fc) {
        const cell& C = cx.cells[fc];
        bool in = true;
        for (int i = 0; i <= D && in; ++i) in = cx.orient_with<D>(C, i, q) >= 0;
        if (!in) continue;
        for (int i = 0; i <= D; ++i) {
            const double v = cx.orient_accurate<D>(C, i, q);
            o[i] = v > 0 ? v : 0;
        }
        finish_inside<D>(cx, loc, static_cast<int>(fc), o, q3, on_subspace);
        return loc;
    }
    clamp_to_hull<D>(cx, loc, -1, q);
    return loc;
}

}  // namespace loco::geometry::detail

#endif
