// What a library can make: for a speed s on the control space's first axis (s = v, the tangential speed |(v_f, v_l)|,
// in the speed parametrization; s = v_forward in signed_forward), the turn rates and lateral speeds inside the hull
// of the control space (runtime/control_space.hpp), i.e. the commands the controller blends without clamping.
//
// The hull is convex, so its slice by the plane {first axis = s} is a convex polygon in (omega, v_l) (a segment or a
// point when the library has fewer dimensions: no lateral samples give a segment on v_l = 0). The slice is the convex
// hull of the points where the plane cuts the hull's boundary edges (every edge of a cell when the control space has
// dimension < 3), so hull_slice() costs O(hull facets) plus a sort of the cut points. From the polygon:
//   - omega extent / lateral extent: the range of omega (of v_l) over the whole slice;
//   - turn interval: the omega interval on the line v_l = 0 (turning while walking straight ahead);
//   - lateral interval: the v_l interval on the line omega = 0 (side or diagonal steps holding the heading).
// Both intervals are empty when the line misses the slice (e.g. a speed below the slowest sample).
//
// feasibility_table samples the slices at evenly spaced speeds over the hull's speed range (offline) and answers by
// linear interpolation (noexcept, no allocation). Upper bounds of a convex body's slice are concave in s and lower
// bounds convex, so the interpolated intervals lie inside the true ones (conservative), exact at the table's speeds.
#ifndef LOCO_PLANNING_FEASIBILITY_HPP
#define LOCO_PLANNING_FEASIBILITY_HPP

#include <loco/runtime/control_space.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace loco::planning {

// A closed interval [lo, hi]; empty when lo > hi (the default).
struct interval {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();

    bool empty() const noexcept { return !(lo <= hi); }
    bool contains(double x) const noexcept { return x >= lo && x <= hi; }
    double width() const noexcept { return empty() ? 0.0 : hi - lo; }
    double clamp(double x) const noexcept { return empty() ? x : std::min(std::max(x, lo), hi); }
    // The interval less a fraction `margin` in [0, 1) of it, kept free for feedback corrections: each bound moves
    // towards 0 by that fraction when the interval holds 0 (turning both ways stays possible), else both move
    // towards the middle.
    interval shrunk(double margin) const noexcept {
        if (empty()) return *this;
        const double k = 1 - margin;
        if (contains(0.0)) return {k * lo, k * hi};
        const double m = 0.5 * (lo + hi);
        return {m + k * (lo - m), m + k * (hi - m)};
    }
    void add(double x) noexcept {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
    }
};

// The hull's slice at one speed. polygon: counter-clockwise convex hull of the cut points in (omega, v_l), without
// repeated points (1 point, 2 for a segment); empty when the plane misses the hull.
struct hull_slice_result {
    double speed = 0;
    std::vector<std::array<double, 2>> polygon;
    interval omega_extent, lateral_extent;
    interval turn;     // omega with v_l = 0
    interval lateral;  // v_l with omega = 0
};

namespace detail {

// Interval of coordinate `other` on the line {coordinate `axis` = value} inside the convex polygon `poly`.
inline interval line_cut(const std::vector<std::array<double, 2>>& poly, std::size_t axis, double tol, double value = 0) {
    interval r;
    const std::size_t n = poly.size(), other = 1 - axis;
    for (std::size_t i = 0; i < n; ++i) {
        std::array<double, 2> a = poly[i], b = poly[(i + 1) % n];
        a[axis] -= value;
        b[axis] -= value;
        if (std::abs(a[axis]) <= tol) r.add(a[other]);
        if ((a[axis] < -tol && b[axis] > tol) || (a[axis] > tol && b[axis] < -tol)) {
            const double t = a[axis] / (a[axis] - b[axis]);
            r.add(a[other] + t * (b[other] - a[other]));
        }
    }
    return r;
}

// Andrew's monotone chain; keeps collinear extremes only.
inline std::vector<std::array<double, 2>> convex_hull_2d(std::vector<std::array<double, 2>> p, double tol) {
    std::sort(p.begin(), p.end());
    std::vector<std::array<double, 2>> u;
    for (const auto& q : p)
        if (u.empty() || std::abs(q[0] - u.back()[0]) > tol || std::abs(q[1] - u.back()[1]) > tol) u.push_back(q);
    if (u.size() < 3) return u;
    auto cross = [](const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    std::vector<std::array<double, 2>> h(2 * u.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], u[i]) <= tol * tol) --k;
        h[k++] = u[i];
    }
    for (std::size_t i = u.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(h[k - 2], h[k - 1], u[i - 1]) <= tol * tol) --k;
        h[k++] = u[i - 1];
    }
    h.resize(k - 1);
    return h;
}

}  // namespace detail

// The hull's boundary edges of a control space (unscaled coordinates), extracted once (offline).
class hull_edges {
public:
    hull_edges() = default;

    template <class Scalar>
    explicit hull_edges(const control_space<Scalar>& cs) {
        const auto& tri = cs.triangulation();
        const int dim = tri.dimension();
        m_points.resize(cs.sample_count());
        for (std::size_t i = 0; i < cs.sample_count(); ++i)
            for (std::size_t a = 0; a < 3; ++a) m_points[i][a] = static_cast<double>(cs.coordinates(i)[a]);
        if (dim == 0) {
            if (tri.cell_count() > 0) m_edges.push_back({{tri.cell_vertices(0)[0], tri.cell_vertices(0)[0]}});
            set_range();
            return;
        }
        std::vector<std::pair<int, int>> edges;
        if (dim < 3) {
            // Every cell edge (the slice of a lower-dimensional hull may lie in its relative interior).
            for (std::size_t c = 0; c < tri.cell_count(); ++c) {
                const auto v = tri.cell_vertices(c);
                for (int i = 0; i <= dim; ++i)
                    for (int j = i + 1; j <= dim; ++j)
                        edges.emplace_back(std::min(v[static_cast<std::size_t>(i)], v[static_cast<std::size_t>(j)]),
                                           std::max(v[static_cast<std::size_t>(i)], v[static_cast<std::size_t>(j)]));
            }
        } else {
            // Boundary triangles: the faces of exactly one finite cell; their edges.
            std::map<std::array<int, 3>, int> faces;
            for (std::size_t c = 0; c < tri.cell_count(); ++c) {
                const auto v = tri.cell_vertices(c);
                for (std::size_t skip = 0; skip < 4; ++skip) {
                    std::array<int, 3> f{};
                    std::size_t k = 0;
                    for (std::size_t i = 0; i < 4; ++i)
                        if (i != skip) f[k++] = v[i];
                    std::sort(f.begin(), f.end());
                    ++faces[f];
                }
            }
            for (const auto& kv : faces)
                if (kv.second == 1) {
                    const auto& f = kv.first;
                    edges.emplace_back(f[0], f[1]);
                    edges.emplace_back(f[0], f[2]);
                    edges.emplace_back(f[1], f[2]);
                }
        }
        std::sort(edges.begin(), edges.end());
        edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
        for (const auto& e : edges) m_edges.push_back({{e.first, e.second}});
        set_range();
    }

    // Speeds (first axis) the hull spans.
    interval speed_range() const noexcept { return m_speed; }
    std::size_t edge_count() const noexcept { return m_edges.size(); }

    // The slice at `speed`; tol (same units) decides what lies on the plane and merges cut points.
    hull_slice_result slice(double speed, double tol = 1e-9) const {
        hull_slice_result r;
        r.speed = speed;
        std::vector<std::array<double, 2>> cuts;
        for (const auto& e : m_edges) {
            const auto& a = m_points[static_cast<std::size_t>(e[0])];
            const auto& b = m_points[static_cast<std::size_t>(e[1])];
            const double da = a[0] - speed, db = b[0] - speed;
            if (std::abs(da) <= tol) cuts.push_back({{a[1], a[2]}});
            if (std::abs(db) <= tol) cuts.push_back({{b[1], b[2]}});
            if ((da < -tol && db > tol) || (da > tol && db < -tol)) {
                const double t = da / (da - db);
                cuts.push_back({{a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])}});
            }
        }
        r.polygon = detail::convex_hull_2d(std::move(cuts), tol);
        for (const auto& p : r.polygon) {
            r.omega_extent.add(p[0]);
            r.lateral_extent.add(p[1]);
        }
        r.turn = detail::line_cut(r.polygon, 1, tol);
        r.lateral = detail::line_cut(r.polygon, 0, tol);
        return r;
    }

private:
    void set_range() {
        for (const auto& e : m_edges)
            for (int v : e) m_speed.add(m_points[static_cast<std::size_t>(v)][0]);
    }

    std::vector<std::array<double, 3>> m_points;
    std::vector<std::array<int, 2>> m_edges;
    interval m_speed;
};

// Slices at `count` evenly spaced speeds over the hull's speed range; noexcept interpolated lookups.
class feasibility_table {
public:
    feasibility_table() = default;

    template <class Scalar>
    explicit feasibility_table(const control_space<Scalar>& cs, std::size_t count = 64) : m_hull(cs) {
        const hull_edges& h = m_hull;
        m_signed = cs.parametrization() == control_parametrization::signed_forward;
        m_speed = h.speed_range();
        if (m_speed.empty()) return;
        const std::size_t n = m_speed.width() > 0 ? std::max<std::size_t>(count, 2) : 1;
        m_step = n > 1 ? m_speed.width() / static_cast<double>(n - 1) : 0;
        for (std::size_t i = 0; i < n; ++i) {
            // The last speed exactly at the top (no round-off outside the hull).
            const double s = i + 1 == n ? m_speed.hi : m_speed.lo + static_cast<double>(i) * m_step;
            const hull_slice_result sl = h.slice(s);
            m_turn.push_back(sl.turn);
            m_lateral.push_back(sl.lateral);
            m_turn_any.push_back(sl.omega_extent);
        }
    }

    interval speed_range() const noexcept { return m_speed; }
    // True when the speed axis is v_forward (signed_forward parametrization), false when it is v = |(v_f, v_l)|.
    bool signed_forward() const noexcept { return m_signed; }
    // The speed-axis value of a command given by its forward and lateral speeds.
    double axis_speed(double v_forward, double v_lateral) const noexcept {
        return m_signed ? v_forward : std::hypot(v_forward, v_lateral);
    }
    std::size_t size() const noexcept { return m_turn.size(); }
    double speed_at(std::size_t i) const noexcept {
        return i + 1 == m_turn.size() ? m_speed.hi : m_speed.lo + static_cast<double>(i) * m_step;
    }

    // Turn rates the library makes at `speed` walking straight ahead (v_l = 0); empty outside the speed range.
    interval turn(double speed) const noexcept { return lookup(m_turn, speed); }
    // Lateral speeds at `speed` holding the heading (omega = 0).
    interval lateral(double speed) const noexcept { return lookup(m_lateral, speed); }
    // Turn rates at `speed` with any lateral speed (the slice's omega extent). In the speed parametrization the axis
    // is the path speed, so a walker turning at omega with a lateral speed v_l still follows a circle of radius
    // speed / omega, its body turned by asin(v_l / speed) off the tangent (many clips turn that way).
    interval turn_any(double speed) const noexcept { return lookup(m_turn_any, speed); }
    // The lateral speeds that go with turn rate omega at `speed` (offline: slices the hull, O(hull edges)).
    interval lateral_for_turn(double speed, double omega) const {
        return detail::line_cut(m_hull.slice(speed).polygon, 0, 1e-9, omega);
    }
    const hull_edges& hull() const noexcept { return m_hull; }

    // The largest speed s <= max_speed at which the turn rate kappa * s is feasible with `margin` (a fraction of the
    // turn interval's bound kept free for the follower's corrections, in [0, 1)); < 0 when there is none. Scans the
    // table's speeds and bisects the last step, O(table size).
    // With any_lateral, the turn rate may come with a lateral speed (turn_any; speed parametrization).
    double speed_for_curvature(double kappa, double max_speed, double margin = 0, bool any_lateral = false) const noexcept {
        auto ok = [&](double s) {
            const interval w = any_lateral ? turn_any(s) : turn(s);
            if (w.empty()) return false;
            return w.shrunk(margin).contains(kappa * s);
        };
        if (m_turn.empty() || max_speed < m_speed.lo) return -1;
        double hi = std::min(max_speed, m_speed.hi);
        if (ok(hi)) return hi;
        // Walk down the table to the first feasible speed, then bisect between it and the infeasible one above.
        for (std::size_t k = m_turn.size(); k-- > 0;) {
            const double s = speed_at(k);
            if (s >= hi) continue;
            if (ok(s)) {
                double a = s, b = hi;
                for (int it = 0; it < 40; ++it) {
                    const double m = 0.5 * (a + b);
                    (ok(m) ? a : b) = m;
                }
                return a;
            }
            hi = s;
        }
        return -1;
    }

    // The tightest turn (largest curvature |omega| / s, with `margin`) the library makes to the left (sign > 0) or
    // right (sign < 0) at a speed s in (0, max_speed] (at the lowest hull speed when the hull starts above max_speed),
    // over the table's speeds, and at least min_speed (a hull that reaches a standing sample at the origin turns
    // at any curvature crawling): {curvature (1/m, >= 0), speed}; {0, -1} when it cannot turn that way.
    std::pair<double, double> max_curvature(int sign, double max_speed, double margin = 0, bool any_lateral = false,
                                            double min_speed = 0) const noexcept {
        std::pair<double, double> best{0.0, -1.0};
        const double cap = std::max(max_speed, m_speed.lo);
        const std::vector<interval>& tv = any_lateral ? m_turn_any : m_turn;
        for (std::size_t k = 0; k < tv.size(); ++k) {
            const double s = speed_at(k);
            if (!(s > 1e-6) || s < min_speed || s > cap + 1e-12 || tv[k].empty()) continue;
            const interval w = tv[k].shrunk(margin);
            const double b = sign > 0 ? w.hi : -w.lo;
            if (b / s > best.first) best = {b / s, s};
        }
        return best;
    }

private:
    interval lookup(const std::vector<interval>& v, double speed) const noexcept {
        if (v.empty() || !(speed >= m_speed.lo && speed <= m_speed.hi)) return {};
        if (v.size() == 1 || !(m_step > 0)) return v.front();
        const double x = (speed - m_speed.lo) / m_step;
        std::size_t i = static_cast<std::size_t>(std::floor(x));
        if (i + 1 >= v.size()) i = v.size() - 2;
        const double a = std::min(std::max(x - static_cast<double>(i), 0.0), 1.0);
        const interval &p = v[i], &q = v[i + 1];
        if (p.empty() || q.empty()) return a < 0.5 ? (a == 0 ? p : interval{}) : (a == 1 ? q : interval{});
        interval r;
        r.lo = p.lo + a * (q.lo - p.lo);
        r.hi = p.hi + a * (q.hi - p.hi);
        return r;
    }

    interval m_speed;
    bool m_signed = false;
    double m_step = 0;
    std::vector<interval> m_turn, m_lateral, m_turn_any;
    hull_edges m_hull;
};


}  // namespace loco::planning

#endif
