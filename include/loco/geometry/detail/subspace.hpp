// Affine dimension of a point set and the coordinate frame of its affine hull (private to loco::geometry).
//
// The dimension 0..3 is found exactly (exact orientation predicates). Dimension 3 keeps the input coordinates.
// Dimension 2: when the plane is axis-aligned (one coordinate constant) the two other coordinates are used exactly
// (x,y / y,z / z,x in that cyclic order), else an orthonormal frame of the plane, the in-plane coordinates rounded
// once. Dimension 1: the coordinate of the dominant axis of the line (ordering along it is exact for collinear
// points). Queries are projected onto the same frame; `project` tells whether they lie on the affine hull (exactly
// for axis-aligned subspaces, within 64 eps * (|q| + extent) otherwise).
#ifndef LOCO_GEOMETRY_DETAIL_SUBSPACE_HPP
#define LOCO_GEOMETRY_DETAIL_SUBSPACE_HPP

#include <loco/core/strict_fp.hpp>
#include <loco/geometry/predicates.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace loco::geometry::detail {

inline bool collinear_exact(const double* a, const double* b, const double* c) noexcept {
    const double axy[2] = {a[0], a[1]}, bxy[2] = {b[0], b[1]}, cxy[2] = {c[0], c[1]};
    const double ayz[2] = {a[1], a[2]}, byz[2] = {b[1], b[2]}, cyz[2] = {c[1], c[2]};
    const double azx[2] = {a[2], a[0]}, bzx[2] = {b[2], b[0]}, czx[2] = {c[2], c[0]};
    return orient2d(axy, bxy, cxy) == 0 && orient2d(ayz, byz, cyz) == 0 && orient2d(azx, bzx, czx) == 0;
}

struct affine_dimension {
    int dim = 0;
    int simplex[4] = {0, 0, 0, 0};  // indices of dim + 1 affinely independent points (simplex[0] = 0)
};

// Affine dimension of distinct points (exact): the farthest point from the first, then the point of largest
// floating-point cross product (resp. orientation), each confirmed exactly, else any exact independent one.
inline affine_dimension detect_dimension(const std::vector<std::array<double, 3>>& pts3) {
    affine_dimension r;
    const std::size_t nv = pts3.size();
    if (nv == 1) return r;
    const double* p0 = pts3[0].data();
    auto dist2 = [&](const double* a, const double* b) {
        double s = 0;
        for (int k = 0; k < 3; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
        return s;
    };
    std::size_t i1 = 1;
    for (std::size_t i = 1; i < nv; ++i)
        if (dist2(pts3[i].data(), p0) > dist2(pts3[i1].data(), p0)) i1 = i;
    const double* p1 = pts3[i1].data();
    auto cross2 = [&](const double* p) {
        const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        const double w[3] = {p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
        const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        return c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    };
    std::size_t i2 = 0;
    double best = -1;
    for (std::size_t i = 1; i < nv; ++i) {
        const double c = cross2(pts3[i].data());
        if (c > best) best = c, i2 = i;
    }
    if (collinear_exact(p0, p1, pts3[i2].data())) {
        i2 = 0;
        for (std::size_t i = 1; i < nv && i2 == 0; ++i)
            if (!collinear_exact(p0, p1, pts3[i].data())) i2 = i;
    }
    r.simplex[1] = static_cast<int>(i1);
    if (i2 == 0) {
        r.dim = 1;
        return r;
    }
    r.simplex[2] = static_cast<int>(i2);
    const double* p2 = pts3[i2].data();
    std::size_t i3 = 0;
    best = -1;
    for (std::size_t i = 1; i < nv; ++i) {
        const double* p = pts3[i].data();
        double det = 0;
        orient3d_filter_shewchuk(p1, p0, p2, p, det);
        if (std::fabs(det) > best) best = std::fabs(det), i3 = i;
    }
    if (orient3d(p0, p1, p2, pts3[i3].data()) == 0) {
        i3 = 0;
        for (std::size_t i = 1; i < nv && i3 == 0; ++i)
            if (orient3d(p0, p1, p2, pts3[i].data()) != 0) i3 = i;
    }
    if (i3 == 0) {
        r.dim = 2;
        return r;
    }
    r.simplex[3] = static_cast<int>(i3);
    r.dim = 3;
    return r;
}

struct subspace_frame {
    int dim = 0;
    bool axis_aligned = true;
    int axis[2] = {0, 1};                       // axis-aligned: input axes giving the subspace coordinates
    std::array<double, 3> origin{{0, 0, 0}};    // a point of the set (general frame: the frame's origin)
    std::array<double, 3> dir[2]{{{1, 0, 0}}, {{0, 1, 0}}};  // general frame: orthonormal directions
    double extent = 0;                          // largest bounding-box side (input space)

    // The frame of pts3 (affine dimension a.dim) and the subspace coordinates of every point (D = a.dim used).
    void make(const std::vector<std::array<double, 3>>& pts3, const affine_dimension& a,
              std::vector<std::array<double, 3>>& pts) {
        dim = a.dim;
        origin = pts3[0];
        const std::size_t nv = pts3.size();
        pts.assign(nv, std::array<double, 3>{{0, 0, 0}});
        if (dim == 3) {
            pts = pts3;
            return;
        }
        // Which input coordinates are constant over all points?
        bool constant[3] = {true, true, true};
        for (const auto& p : pts3)
            for (std::size_t k = 0; k < 3; ++k)
                if (p[k] != pts3[0][k]) constant[k] = false;
        const double* p0 = pts3[0].data();
        const double* p1 = pts3[static_cast<std::size_t>(a.simplex[1])].data();
        if (dim == 1) {
            int ax = 0;
            for (int k = 1; k < 3; ++k)
                if (std::fabs(p1[k] - p0[k]) > std::fabs(p1[ax] - p0[ax])) ax = k;
            axis[0] = ax;
            int nconst = 0;
            for (int k = 0; k < 3; ++k) nconst += constant[k] ? 1 : 0;
            axis_aligned = nconst == 2;
            double len = 0;
            for (int k = 0; k < 3; ++k) len += (p1[k] - p0[k]) * (p1[k] - p0[k]);
            len = std::sqrt(len);
            for (int k = 0; k < 3; ++k) dir[0][static_cast<std::size_t>(k)] = (p1[k] - p0[k]) / len;
            for (std::size_t i = 0; i < nv; ++i) pts[i][0] = pts3[i][static_cast<std::size_t>(ax)];
            return;
        }
        for (int k = 0; k < 3; ++k)
            if (constant[k]) {  // axis-aligned plane: the two other coordinates, cyclic order
                axis_aligned = true;
                axis[0] = (k + 1) % 3;
                axis[1] = (k + 2) % 3;
                for (std::size_t i = 0; i < nv; ++i) {
                    pts[i][0] = pts3[i][static_cast<std::size_t>(axis[0])];
                    pts[i][1] = pts3[i][static_cast<std::size_t>(axis[1])];
                }
                return;
            }
        axis_aligned = false;
        const double* p2 = pts3[static_cast<std::size_t>(a.simplex[2])].data();
        double u[3], w[3];
        for (int k = 0; k < 3; ++k) u[k] = p1[k] - p0[k], w[k] = p2[k] - p0[k];
        const double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        double e2[3] = {nrm[1] * u[2] - nrm[2] * u[1], nrm[2] * u[0] - nrm[0] * u[2], nrm[0] * u[1] - nrm[1] * u[0]};
        const double lu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        const double l2 = std::sqrt(e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]);
        for (std::size_t k = 0; k < 3; ++k) {
            dir[0][k] = u[k] / lu;
            dir[1][k] = e2[k] / l2;
        }
        for (std::size_t i = 0; i < nv; ++i) {
            double d[3];
            for (std::size_t k = 0; k < 3; ++k) d[k] = pts3[i][k] - origin[k];
            for (std::size_t b = 0; b < 2; ++b) pts[i][b] = d[0] * dir[b][0] + d[1] * dir[b][1] + d[2] * dir[b][2];
        }
    }

    // Projects a query onto the frame (dim 1 or 2); returns true when the query lies on the affine hull. Out of
    // line: inlined, it would enlarge the frame of triangulation::locate on the 3D path, which never calls it.
    [[gnu::noinline]] bool project(const std::array<double, 3>& q, double* sub) const noexcept {
        if (axis_aligned) {
            bool on = true;
            if (dim == 2) {
                sub[0] = q[static_cast<std::size_t>(axis[0])];
                sub[1] = q[static_cast<std::size_t>(axis[1])];
                const std::size_t k = static_cast<std::size_t>(3 - axis[0] - axis[1]);
                on = q[k] == origin[k];
            } else {
                sub[0] = q[static_cast<std::size_t>(axis[0])];
                for (std::size_t k = 0; k < 3; ++k)
                    if (static_cast<int>(k) != axis[0] && q[k] != origin[k]) on = false;
            }
            return on;
        }
        double d[3], rec[3];
        for (std::size_t k = 0; k < 3; ++k) d[k] = q[k] - origin[k];
        if (dim == 1) {  // vertices use the dominant-axis coordinate: project, then take that coordinate
            const double t = d[0] * dir[0][0] + d[1] * dir[0][1] + d[2] * dir[0][2];
            double off = 0, mag = 0;
            for (int k = 0; k < 3; ++k) {
                const std::size_t s = static_cast<std::size_t>(k);
                const double pk = origin[s] + t * dir[0][s];
                if (k == axis[0]) sub[0] = pk;
                off = std::max(off, std::fabs(pk - q[s]));
                mag = std::max(mag, std::fabs(q[s]));
            }
            return off <= 64.0 * std::numeric_limits<double>::epsilon() * (mag + extent);
        }
        for (std::size_t b = 0; b < static_cast<std::size_t>(dim); ++b)
            sub[b] = d[0] * dir[b][0] + d[1] * dir[b][1] + d[2] * dir[b][2];
        double off = 0, mag = 0;
        for (std::size_t k = 0; k < 3; ++k) {
            rec[k] = 0;
            for (std::size_t b = 0; b < static_cast<std::size_t>(dim); ++b) rec[k] += sub[b] * dir[b][k];
            off = std::max(off, std::fabs(rec[k] - d[k]));
            mag = std::max(mag, std::fabs(q[k]));
        }
        return off <= 64.0 * std::numeric_limits<double>::epsilon() * (mag + extent);
    }
};

}  // namespace loco::geometry::detail

#endif
