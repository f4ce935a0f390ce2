// The control space (paper section III, DESIGN.md §3): the library's velocity points under a parametrization,
// scaled per axis and triangulated (Delaunay, in their affine dimension, by loco::geometry::triangulation). A query
// returns the cell's samples and barycentric weights (paper eq. 4) and a status: inside, clamped to the hull (the
// input was projected onto the nearest hull point) or rejected (non-finite input, or outside with the reject policy).
//
// Parametrizations: speed = the paper's (v, omega, v_l) with v >= 0 the tangential speed (the runtime then uses
// v_f = sqrt(max(v^2 - v_l^2, 0))); signed_forward = (v_f, omega, v_l) with signed forward speed, needed for
// backward clips (a backward clip in a speed-parametrized space is an error at build time).
//
// build() is offline (allocates, returns result); query() is noexcept, allocation-free, deterministic, and walks
// from `hint` (the previous cell) so smooth input costs O(1). The control space copies what it needs from the
// library; it is immutable after build and may be shared by any number of threads.
#ifndef LOCO_RUNTIME_CONTROL_SPACE_HPP
#define LOCO_RUNTIME_CONTROL_SPACE_HPP

#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/geometry/triangulation.hpp>
#include <loco/runtime/blend.hpp>
#include <loco/runtime/motion_library.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace loco {

enum class control_parametrization : std::uint8_t {
    speed,           // (v, omega, v_lateral), v >= 0
    signed_forward,  // (v_forward, omega, v_lateral), v_forward < 0 walks backwards
};

// What a query outside the hull returns.
enum class outside_policy : std::uint8_t {
    clamp,           // project onto the nearest hull point, status clamped (default)
    nearest_sample,  // play the nearest sample alone (weight 1), status clamped; O(samples)
    reject,          // status rejected: the controller keeps its last valid input
};

// What a query returned: inside the hull, clamped onto it (or to the nearest sample), or rejected (non-finite).
using geometry::locate_status;
using geometry::to_string;

template <class Scalar>
struct control_space_options {
    control_parametrization parametrization = control_parametrization::speed;
    // Per-axis scale applied before triangulating (coordinates are multiplied by it). An entry <= 0 means automatic:
    // 1 / (max - min) of that axis over the samples (1 when the axis has no spread).
    std::array<Scalar, 3> scale{{0, 0, 0}};
    outside_policy outside = outside_policy::clamp;
};

template <class Scalar>
struct control_query {
    blend_weights<Scalar> blend;                  // samples (library indices) and weights, count = dimension + 1
    int cell = -1;                                // triangulation cell, the hint for the next query
    locate_status status = locate_status::rejected;
    std::array<Scalar, 3> point{{0, 0, 0}};        // the point actually blended, unscaled (= input when inside)
    int steps = 0;                                // walk steps taken by the point location
};

template <class Scalar>
class control_space {
public:
    using triangulation_type = geometry::triangulation<Scalar>;

    static result<control_space> build(const motion_library<Scalar>& lib, const control_space_options<Scalar>& opt = {}) {
        control_space cs;
        cs.m_options = opt;
        const std::size_t n = lib.sample_count();
        if (n == 0) return make_error(error_code::invalid_argument, "control space: the library has no samples");
        cs.m_coords.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const auto& s = lib.sample(i);
            if (opt.parametrization == control_parametrization::speed && s.backward)
                return make_error(error_code::unsupported,
                                  "control space: sample " + std::to_string(i) + " '" + s.name +
                                      "' walks backwards; (v, omega, v_lateral) cannot tell it from forward walking. "
                                      "Use the signed_forward parametrization (v_forward, omega, v_lateral).");
            cs.m_coords[i] = {{opt.parametrization == control_parametrization::speed ? s.v : s.v_forward, s.omega, s.v_lateral}};
        }
        for (std::size_t a = 0; a < 3; ++a) {
            Scalar sc = opt.scale[a];
            if (!(sc > Scalar(0))) {
                Scalar lo = cs.m_coords[0][a], hi = lo;
                for (const auto& c : cs.m_coords) {
                    lo = c[a] < lo ? c[a] : lo;
                    hi = c[a] > hi ? c[a] : hi;
                }
                sc = hi - lo > Scalar(0) ? Scalar(1) / (hi - lo) : Scalar(1);
            }
            if (!std::isfinite(sc)) return make_error(error_code::invalid_argument, "control space: non-finite axis scale");
            cs.m_scale[a] = sc;
        }
        std::vector<std::array<Scalar, 3>> scaled(n);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t a = 0; a < 3; ++a) scaled[i][a] = cs.m_coords[i][a] * cs.m_scale[a];
        auto tri = triangulation_type::build(span<const std::array<Scalar, 3>>(scaled.data(), scaled.size()));
        if (!tri) {
            error e = tri.err();
            e.message = "control space: " + e.message;
            return e;
        }
        cs.m_tri = std::move(tri).value();
        cs.m_scaled = std::move(scaled);
        return cs;
    }

    const control_space_options<Scalar>& options() const noexcept { return m_options; }
    control_parametrization parametrization() const noexcept { return m_options.parametrization; }
    const std::array<Scalar, 3>& scale() const noexcept { return m_scale; }
    int dimension() const noexcept { return m_tri->dimension(); }
    std::size_t sample_count() const noexcept { return m_coords.size(); }
    // Unscaled coordinates of sample i in this parametrization.
    const std::array<Scalar, 3>& coordinates(std::size_t i) const noexcept { return m_coords[i]; }
    const triangulation_type& triangulation() const noexcept { return *m_tri; }

    // Locates `input` (unscaled, in this parametrization), walking from cell `hint` (-1: no hint).
    control_query<Scalar> query(const std::array<Scalar, 3>& input, int hint = -1) const noexcept {
        control_query<Scalar> q;
        if (!(std::isfinite(input[0]) && std::isfinite(input[1]) && std::isfinite(input[2]))) return q;  // rejected
        const std::array<Scalar, 3> s{{input[0] * m_scale[0], input[1] * m_scale[1], input[2] * m_scale[2]}};
        const geometry::location<Scalar> loc = m_tri->locate(s, hint);
        q.steps = loc.steps;
        q.cell = loc.cell;
        if (loc.status == geometry::locate_status::rejected) return q;
        if (loc.status == geometry::locate_status::clamped && m_options.outside == outside_policy::reject) return q;
        if (loc.status == geometry::locate_status::clamped && m_options.outside == outside_policy::nearest_sample) {
            std::size_t best = 0;
            Scalar bd = std::numeric_limits<Scalar>::infinity();
            for (std::size_t i = 0; i < m_scaled.size(); ++i) {
                Scalar d = 0;
                for (std::size_t a = 0; a < 3; ++a) d += (m_scaled[i][a] - s[a]) * (m_scaled[i][a] - s[a]);
                if (d < bd) {
                    bd = d;
                    best = i;
                }
            }
            q.blend.count = 1;
            q.blend.samples = {{static_cast<int>(best), 0, 0, 0}};
            q.blend.weights = {{Scalar(1), 0, 0, 0}};
            q.point = m_coords[best];
            q.status = locate_status::clamped;
            return q;
        }
        const int used = m_tri->dimension() + 1;
        Scalar sum = 0;
        for (int k = 0; k < used; ++k) {
            const auto kk = static_cast<std::size_t>(k);
            Scalar w = loc.weights[kk];
            // Round-off may leave a weight a hair below 0 or above 1: clamp, then renormalise below.
            w = w < Scalar(0) ? Scalar(0) : (w > Scalar(1) ? Scalar(1) : w);
            q.blend.samples[kk] = loc.vertices[kk];
            q.blend.weights[kk] = w;
            sum += w;
        }
        q.blend.count = used;
        if (sum > Scalar(0))
            for (int k = 0; k < used; ++k) q.blend.weights[static_cast<std::size_t>(k)] /= sum;
        if (loc.status == geometry::locate_status::inside) {
            q.point = input;
            q.status = locate_status::inside;
        } else {
            for (std::size_t a = 0; a < 3; ++a) q.point[a] = loc.point[a] / m_scale[a];
            q.status = locate_status::clamped;
        }
        return q;
    }

private:
    control_space_options<Scalar> m_options;
    std::array<Scalar, 3> m_scale{{1, 1, 1}};
    std::vector<std::array<Scalar, 3>> m_coords;  // unscaled
    std::vector<std::array<Scalar, 3>> m_scaled;
    std::optional<triangulation_type> m_tri;  // engaged after build()
};

// The options `loco` builds a library's control space with: signed_forward when one of its samples walks backwards
// (the first input is then the signed forward speed, so that no cell joins a backward step to a forward one through
// v = |velocity|), the paper's speed parametrisation otherwise; scale and outside policy at their defaults.
template <class Scalar>
control_space_options<Scalar> control_space_options_for(const motion_library<Scalar>& lib) noexcept {
    control_space_options<Scalar> o;
    for (std::size_t i = 0; i < lib.sample_count(); ++i)
        if (lib.sample(i).backward) o.parametrization = control_parametrization::signed_forward;
    return o;
}

}  // namespace loco

#endif
