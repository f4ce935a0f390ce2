// Velocity bounds of the goal planner (planning/goal_problem.hpp) from a motion library's control-space hull.
//
// The hull is only known through a predicate inside(v_f, omega, v_l) -> bool (true when the controller can play that
// velocity without clamping, e.g. control_space::query(...).status == inside after mapping (v_f, v_l) to the space's
// parametrization), so this header needs no runtime type. The result is a box plus an origin-centred ellipsoid that
// lie inside the hull:
//   1. the box: along each half-axis (+v_f, -v_f when backward walking is allowed, +-omega, +-v_l), the largest
//      extent t with inside(t e_axis), by bisection;
//   2. the ellipsoid: semi-axes r_i = the smaller of the two half-axis extents (v_f: the forward one), shrunk
//      uniformly until every probe point r * d (d over a fixed spherical design of 642 directions, the half-space
//      v_f >= 0 only without backward walking) is inside, then each semi-axis grown greedily (bisection) as far as the
//      probes stay inside;
//   3. everything times `margin` (default 0.95), so that the plan keeps a little distance to the hull.
// Offline: O(probes x bisection steps) predicate calls.
#ifndef LOCO_PLANNING_GOAL_BOUNDS_HPP
#define LOCO_PLANNING_GOAL_BOUNDS_HPP

#include <loco/core/strict_fp.hpp>
#include <loco/planning/goal_problem.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace loco::planning {

struct hull_bounds_report {
    std::array<double, 3> extent_min{{0, 0, 0}};  // half-axis extents found (v_f, omega, v_l), before the margin
    std::array<double, 3> extent_max{{0, 0, 0}};
    std::array<double, 3> radii{{0, 0, 0}};       // ellipsoid semi-axes before the margin
    bool ok = false;                              // false when the rest point or an axis has no room (see message)
    const char* message = "";
};

namespace detail {
// Unit vectors of an icosphere subdivided 3 times (642 directions), deterministic.
inline std::vector<std::array<double, 3>> sphere_probes() {
    std::vector<std::array<double, 3>> v;
    const double g = (1 + std::sqrt(5.0)) / 2;
    const double base[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                                {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    for (const auto& b : base) v.push_back({{b[0], b[1], b[2]}});
    std::vector<std::array<int, 3>> f = {{{0, 11, 5}}, {{0, 5, 1}}, {{0, 1, 7}}, {{0, 7, 10}}, {{0, 10, 11}},
                                         {{1, 5, 9}},  {{5, 11, 4}}, {{11, 10, 2}}, {{10, 7, 6}}, {{7, 1, 8}},
                                         {{3, 9, 4}},  {{3, 4, 2}},  {{3, 2, 6}},  {{3, 6, 8}},  {{3, 8, 9}},
                                         {{4, 9, 5}},  {{2, 4, 11}}, {{6, 2, 10}}, {{8, 6, 7}},  {{9, 8, 1}}};
    for (int level = 0; level < 3; ++level) {
        std::vector<std::array<int, 3>> nf;
        std::vector<std::array<int, 3>> edges;  // (a, b, midpoint) with a < b
        auto mid = [&](int a, int b) {
            if (a > b) std::swap(a, b);
            for (const auto& e : edges)
                if (e[0] == a && e[1] == b) return e[2];
            const auto& p = v[static_cast<std::size_t>(a)];
            const auto& q = v[static_cast<std::size_t>(b)];
            v.push_back({{p[0] + q[0], p[1] + q[1], p[2] + q[2]}});
            edges.push_back({{a, b, static_cast<int>(v.size()) - 1}});
            return static_cast<int>(v.size()) - 1;
        };
        for (const auto& t : f) {
            const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
            nf.push_back({{t[0], ab, ca}});
            nf.push_back({{t[1], bc, ab}});
            nf.push_back({{t[2], ca, bc}});
            nf.push_back({{ab, bc, ca}});
        }
        f = std::move(nf);
    }
    for (auto& p : v) {
        const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (double& c : p) c /= n;
    }
    return v;
}
}  // namespace detail

// `inside(v_f, omega, v_l)`: the hull predicate. `search_max`: per axis an upper limit of the extents (e.g. the
// largest |coordinate| of the library's samples). `base` supplies the acceleration and duration bounds, kept as they
// are. Returns `base` unchanged with report.ok = false when even the rest point is outside.
template <class Inside>
goal_motion_bounds goal_bounds_from_hull(Inside inside, const std::array<double, 3>& search_max, bool allow_backward,
                                         const goal_motion_bounds& base = {}, double margin = 0.95,
                                         hull_bounds_report* report = nullptr) {
    hull_bounds_report rep;
    goal_motion_bounds out = base;
    auto at = [&](int axis, double t) {
        double p[3] = {0, 0, 0};
        p[axis] = t;
        return inside(p[0], p[1], p[2]);
    };
    if (!inside(0.0, 0.0, 0.0)) {
        rep.message = "the rest point (0, 0, 0) is outside the library's hull (no standing clip?)";
        if (report) *report = rep;
        return out;
    }
    // 1. half-axis extents by bisection (the hull is convex and contains 0, so inside(t e) is monotone in t)
    auto extent = [&](int axis, double sign) {
        double lo = 0, hi = std::max(search_max[static_cast<std::size_t>(axis)], 1e-6) * 1.05;
        if (at(axis, sign * hi)) return hi;
        for (int i = 0; i < 40; ++i) {
            const double m = 0.5 * (lo + hi);
            (at(axis, sign * m) ? lo : hi) = m;
        }
        return lo;
    };
    for (int a = 0; a < 3; ++a) {
        const auto sa = static_cast<std::size_t>(a);
        rep.extent_max[sa] = extent(a, 1.0);
        rep.extent_min[sa] = (a == 0 && !allow_backward) ? 0.0 : extent(a, -1.0);
    }
    if (!(rep.extent_max[0] > 1e-3 && rep.extent_max[1] > 1e-3 && rep.extent_min[1] > 1e-3 && rep.extent_max[2] > 1e-3 &&
          rep.extent_min[2] > 1e-3)) {
        rep.message = "the library's hull has no room along one of +v_f, +-omega, +-v_l around the rest point";
        if (report) *report = rep;
        return out;
    }
    // 2. ellipsoid
    std::vector<std::array<double, 3>> dirs;
    for (const auto& d : detail::sphere_probes())
        if (allow_backward || d[0] >= -1e-12) dirs.push_back(d);
    std::array<double, 3> r{{allow_backward ? std::min(rep.extent_max[0], rep.extent_min[0]) : rep.extent_max[0],
                             std::min(rep.extent_max[1], rep.extent_min[1]),
                             std::min(rep.extent_max[2], rep.extent_min[2])}};
    auto fits = [&](const std::array<double, 3>& rr) {
        for (const auto& d : dirs)
            if (!inside(rr[0] * d[0], rr[1] * d[1], rr[2] * d[2])) return false;
        return true;
    };
    if (!fits(r)) {
        double lo = 0, hi = 1;
        for (int i = 0; i < 30; ++i) {
            const double m = 0.5 * (lo + hi);
            (fits({{r[0] * m, r[1] * m, r[2] * m}}) ? lo : hi) = m;
        }
        for (double& c : r) c *= lo;
    }
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t a = 0; a < 3; ++a) {
            const double cap = allow_backward || a != 0 ? std::min(rep.extent_max[a], rep.extent_min[a]) : rep.extent_max[a];
            double lo = r[a], hi = std::max(cap, r[a]);
            for (int i = 0; i < 25 && hi - lo > 1e-4 * cap; ++i) {
                const double m = 0.5 * (lo + hi);
                auto t = r;
                t[a] = m;
                (fits(t) ? lo : hi) = m;
            }
            r[a] = lo;
        }
    rep.radii = r;
    rep.ok = r[0] > 1e-3 && r[1] > 1e-3 && r[2] > 1e-3;
    if (!rep.ok) rep.message = "no ellipsoid of useful size fits in the library's hull";
    // 3. margin
    for (std::size_t a = 0; a < 3; ++a) {
        out.velocity_max[a] = margin * rep.extent_max[a];
        out.velocity_min[a] = -margin * rep.extent_min[a];
        out.ellipsoid_radii[a] = std::max(margin * r[a], 1e-6);
        out.ellipsoid_centre[a] = 0;
    }
    out.use_ellipsoid = rep.ok;
    if (report) *report = rep;
    return out;
}

}  // namespace loco::planning

#endif
