// Nearest point of the hull of a triangulation to a query outside it (private to loco::geometry): Euclidean, in
// the subspace coordinates, found by a descent over hull facets (facets visible from the query, moving to a strictly
// closer facet through the edge or vertex that holds the current closest point) with a brute-force fallback.
#ifndef LOCO_GEOMETRY_DETAIL_HULL_PROJECTION_HPP
#define LOCO_GEOMETRY_DETAIL_HULL_PROJECTION_HPP

#include <loco/core/strict_fp.hpp>
#include <loco/geometry/detail/cell_complex.hpp>
#include <loco/geometry/location.hpp>

#include <array>
#include <cstddef>
#include <limits>

namespace loco::geometry::detail {

// loc.point = the input-space point of weights w / sum over the vertices of C.
template <int D, class Scalar>
inline void reconstruct(const cell_complex& cx, location<Scalar>& loc, const cell& C, const double* w,
                        double sum) noexcept {
    for (std::size_t k = 0; k < 3; ++k) {
        double s = 0;
        for (int i = 0; i <= D; ++i)
            if (C.v[i] >= 0) s += w[i] / sum * cx.pts3[idx(C.v[i])][k];
        loc.point[k] = static_cast<Scalar>(s);
    }
}

// Closest point of hull facet (the finite vertices of infinite cell h) to q, in subspace coordinates.
// bary[i] is the weight of cell vertex i (0 for the infinite slot); returns the squared distance.
template <int D>
inline double facet_closest(const cell_complex& cx, const cell& h, const double* q, double* bary) noexcept {
    int f[3], fi[3], m = 0;
    for (int i = 0; i <= D; ++i) {
        bary[i] = 0;
        if (h.v[i] != k_inf) f[m] = h.v[i], fi[m++] = i;
    }
    if constexpr (D == 1) {
        bary[fi[0]] = 1;
        const double d = q[0] - cx.P(f[0])[0];
        return d * d;
    } else if constexpr (D == 2) {
        const double* a = cx.P(f[0]);
        const double* b = cx.P(f[1]);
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
        const double* a = cx.P(f[0]);
        const double* b = cx.P(f[1]);
        const double* c = cx.P(f[2]);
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
inline bool facet_visible(const cell_complex& cx, const cell& h, const double* q) noexcept {
    return cx.orient_with<D>(h, inf_pos<D>(h), q) >= 0;
}

// Sets loc to the nearest hull point of q (status clamped), starting the descent at infinite cell h (a hull
// facet visible from q), or scanning every hull facet when h < 0: the cell is the finite cell behind the nearest
// facet, the weight of its vertex off that facet 0.
template <int D, class Scalar>
inline void clamp_to_hull(const cell_complex& cx, location<Scalar>& loc, int h, const double* q) noexcept {
    double bary[4] = {0, 0, 0, 0}, best_bary[4] = {0, 0, 0, 0};
    int cur = h;
    double d = 0;
    if (cur >= 0) {
        d = facet_closest<D>(cx, cx.cells[idx(cur)], q, bary);
        const int cap = static_cast<int>(cx.cells.size() - cx.finite) * 2 + 16;
        for (int it = 0; it < cap && cur >= 0; ++it) {
            const cell& H = cx.cells[idx(cur)];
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
                const cell& G = cx.cells[idx(g)];
                if (!facet_visible<D>(cx, G, q)) return;
                const double dg = facet_closest<D>(cx, G, q, tb);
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
                    const cell& G = cx.cells[idx(g)];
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
        for (std::size_t g = cx.finite; g < cx.cells.size(); ++g) {
            double tb[4];
            const double dg = facet_closest<D>(cx, cx.cells[g], q, tb);
            if (dg < bd) {
                bd = dg;
                cur = static_cast<int>(g);
                for (int k = 0; k < 4; ++k) bary[k] = tb[k];
            }
        }
    }
    const cell& H = cx.cells[idx(cur)];
    const int k = inf_pos<D>(H);
    const int fc = H.n[k];
    const cell& F = cx.cells[idx(fc)];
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
        loc.vertices[idx(j)] = cx.input_of_vertex[idx(F.v[j])];
        loc.weights[idx(j)] = static_cast<Scalar>(w[j] / sum);
    }
    reconstruct<D>(cx, loc, F, w, sum);
}

}  // namespace loco::geometry::detail

#endif
