// The invariant checker of loco's triangulations, apart from the triangulation itself (as CDT ships its topology
// verifier): verify(t) checks a built triangulation<Scalar> (triangulation.hpp) with exact predicates and returns
// the first violation found (error degenerate, naming the cells or points), or success. triangulation::verify()
// calls it. Offline: allocates, O(cells).
//
// Checked: finite cells first, then the infinite ones; every finite cell positively oriented; every neighbour id
// valid and every link symmetric, the two cells sharing the facet between them; the empty-circumsphere property
// without perturbation (no vertex strictly inside; by Delaunay's lemma, checked across every interior facet); the
// hull convex and no two infinite cells adjacent across a hull facet; every distinct point a vertex.
#ifndef LOCO_GEOMETRY_VERIFY_HPP
#define LOCO_GEOMETRY_VERIFY_HPP

#include <loco/core/result.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/geometry/detail/cell_complex.hpp>
#include <loco/geometry/predicates.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace loco::geometry {

template <class Scalar>
class triangulation;

namespace detail {

inline status_result verify_failure(const std::string& what) {
    return make_error(error_code::degenerate, "triangulation: " + what);
}

template <int D>
inline status_result verify_cells(const cell_complex& cx) {
    std::vector<char> used(cx.pts.size(), 0);
    const int nc = static_cast<int>(cx.cells.size());
    for (int c = 0; c < nc; ++c) {
        const cell& C = cx.cells[idx(c)];
        const int k = inf_pos<D>(C);
        if ((k < 0) != (static_cast<std::size_t>(c) < cx.finite))
            return verify_failure("cell order (finite first) broken");
        if (k < 0 && cx.orient_with<D>(C, 0, cx.P(C.v[0])) <= 0)
            return verify_failure("cell " + std::to_string(c) + " is not positively oriented");
        for (int i = 0; i <= D; ++i) {
            if (C.v[i] >= 0) used[idx(C.v[i])] = 1;
            const int nb = C.n[i];
            if (nb < 0 || nb >= nc) return verify_failure("cell " + std::to_string(c) + " has an invalid neighbour");
            const cell& N = cx.cells[idx(nb)];
            int j = -1;
            for (int t = 0; t <= D; ++t)
                if (N.n[t] == c) j = t;
            if (j < 0)
                return verify_failure("neighbours " + std::to_string(c) + " and " + std::to_string(nb) +
                                      " are not symmetric");
            int fa[3], fb[3], na = 0, nbn = 0;
            for (int t = 0; t <= D; ++t) {
                if (t != i) fa[na++] = C.v[t];
                if (t != j) fb[nbn++] = N.v[t];
            }
            sort_small(fa, na);
            sort_small(fb, nbn);
            if (!std::equal(fa, fa + na, fb))
                return verify_failure("cells " + std::to_string(c) + " and " + std::to_string(nb) +
                                      " do not share their facet");
            const int w = N.v[j];
            if (k < 0 && w >= 0) {  // local Delaunay (exact, no perturbation)
                const double* pts[D + 2];
                for (int t = 0; t <= D; ++t) pts[t] = cx.P(C.v[t]);
                pts[D + 1] = cx.P(w);
                int r;
                if constexpr (D == 1) r = 0;
                else if constexpr (D == 2) r = incircle(pts[0], pts[1], pts[2], pts[3]);
                else r = insphere(pts[0], pts[1], pts[2], pts[3], pts[4]);
                if (r > 0) return verify_failure("vertex " + std::to_string(cx.input_of_vertex[idx(w)]) +
                                       " is strictly inside the circumsphere of cell " + std::to_string(c));
            }
            if (k >= 0 && i != k && w >= 0 && cx.orient_with<D>(C, k, cx.P(w)) > 0)
                return verify_failure("hull is not convex at infinite cell " + std::to_string(c));
            if (k >= 0 && i == k && w < 0)
                return verify_failure("infinite cell " + std::to_string(c) + " faces another infinite cell");
        }
    }
    for (std::size_t v = 0; v < used.size(); ++v)
        if (!used[v]) return verify_failure("point " + std::to_string(cx.input_of_vertex[v]) + " is not a vertex");
    return {};
}

}  // namespace detail

template <class Scalar>
inline status_result verify(const triangulation<Scalar>& t) {
    if (t.dimension() == 0) return t.point_count() ? status_result{} : detail::verify_failure("empty triangulation");
    switch (t.dimension()) {
        case 1: return detail::verify_cells<1>(t.m_cx);
        case 2: return detail::verify_cells<2>(t.m_cx);
        default: return detail::verify_cells<3>(t.m_cx);
    }
}

}  // namespace loco::geometry

#endif
