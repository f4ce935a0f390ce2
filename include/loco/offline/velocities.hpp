// Per-cycle velocities of a walk, measured at the mid-shoulder point (DESIGN.md 3, the paper's section II).
//
// Input: the world positions (right-handed, z up, metres) of the left and right shoulder joints, sampled at
// increasing times t_0 = t0 .. t_{n-1} = t1 that span exactly one gait cycle (start and end at the same gait event,
// e.g. left toe-off; the samples need not be uniform, so sub-frame start and end samples can be included).
//
//   P(t)      = horizontal projection of the midpoint of the two shoulders;
//   theta_S(t)= heading = direction of the horizontal left->right shoulder vector + pi/2, unwrapped in time
//               (forward = up x (right - left); holds for CMU, CMU-retargeted and Bandai clips);
//   the path of P is fitted by a line (straight, side and diagonal steps) or a circular arc (curves, turns);
//   v         = length of the fitted pattern between the projections of P(t0) and P(t1), divided by T = t1 - t0;
//   theta_T(t)= tangent direction of the pattern at the projection of P(t), oriented along the travel;
//   omega     = (theta_S(t1) - theta_S(t0)) / T;
//   v_lateral = v sin(d), v_forward = v cos(d), d = circular time-average over the cycle of theta_T - theta_S.
//   The paper prints sin(theta_S - theta_T); with its own eq. (2) that sign moves the body the wrong way, so loco
//   uses theta_T - theta_S: v_lateral > 0 moves the body to its LEFT, omega > 0 turns left.
//
// Fits: P(t) = pattern(t) + periodic(t), the periodic part being harmonics 1..sway_harmonics of the cycle frequency
// (the shoulders sway once per cycle; a plain fit would read that sway as tilt or curvature). Line pattern:
// P0 + V (t - t0), so v = |V|. Arc pattern: a circle of radius R (centre and phase fitted) travelled at the heading
// rate omega, as eq. (2) gives for constant velocities, so v = R |omega| and the arc sweeps omega T. The arc is
// used when the heading turns by at least `arc_min_turn` over the cycle, its fit is well posed and it fits P better
// than the line. Otherwise the line. Offline only (allocates); returns loco::result.
#ifndef LOCO_OFFLINE_VELOCITIES_HPP
#define LOCO_OFFLINE_VELOCITIES_HPP

#include <loco/core/angle.hpp>
#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/core/strict_fp.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace loco::offline {

enum class path_pattern : unsigned char { line, arc };

inline const char* to_string(path_pattern p) noexcept { return p == path_pattern::arc ? "arc" : "line"; }

template <class Scalar>
struct velocity_options {
    // Heading change over the cycle (rad) below which the path is always fitted by a line (about 4.6 degrees).
    Scalar arc_min_turn = Scalar(0.08);
    // Harmonics of the cycle frequency fitted alongside the line or arc, per coordinate, to absorb the periodic
    // sway and surge of the shoulders (0 = plain fit).
    int sway_harmonics = 2;
    // A cycle is flagged backward when v_forward < -backward_min_speed (m/s): a pure side step whose forward part
    // is -1e-3 m/s is a side step, not a backward walk.
    Scalar backward_min_speed = Scalar(0.05);
};

template <class Scalar>
struct cycle_velocities {
    Scalar t0 = 0, t1 = 0, period = 0;  // s
    Scalar v = 0;                        // m/s, tangential speed along the fitted pattern, >= 0
    Scalar omega = 0;                    // rad/s, + = turning left
    Scalar v_lateral = 0;                // m/s, + = moving to the body's left
    Scalar v_forward = 0;                // m/s, signed, < 0 walking backwards
    path_pattern pattern = path_pattern::line;
    Scalar radius = std::numeric_limits<Scalar>::infinity();  // m, arc radius; +inf for a line
    bool backward = false;               // v_forward < -backward_min_speed
    Scalar heading_start = 0;            // theta_S(t0), rad (unwrapped sequence starts in (-pi, pi])
    Scalar heading_end = 0;              // theta_S(t1), rad, on the same unwrapped branch
    Scalar drift_angle = 0;              // averaged theta_T - theta_S, rad, in (-pi, pi]
    Scalar heading_wobble = 0;           // peak-to-peak of theta_S about its linear trend over the cycle, rad
    Scalar path_length = 0;              // m, length of the fitted pattern over the cycle
    Scalar fit_rms = 0;                  // m, RMS distance of P to the chosen pattern
    Scalar line_rms = 0, arc_rms = std::numeric_limits<Scalar>::infinity();  // m, both fits (diagnostics)
};

// Heading of the shoulder line (rad, in (-pi, pi]): facing direction = up x (right - left), horizontal part.
template <class Scalar>
Scalar shoulder_heading(const typename scalar_traits<Scalar>::vec3& left,
                        const typename scalar_traits<Scalar>::vec3& right) noexcept {
    const Scalar rx = right.x() - left.x(), ry = right.y() - left.y();
    // up x (rx, ry, 0) = (-ry, rx, 0)
    return std::atan2(rx, -ry);
}

namespace detail {

// Trapezoid weights of non-uniform samples, normalised to sum 1.
template <class Scalar>
std::vector<Scalar> trapezoid_weights(span<const Scalar> t) {
    const std::size_t n = t.size();
    std::vector<Scalar> w(n, Scalar(0));
    if (n == 1) {
        w[0] = 1;
        return w;
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const Scalar h = (t[i + 1] - t[i]) / 2;
        w[i] += h;
        w[i + 1] += h;
    }
    Scalar s = 0;
    for (Scalar x : w) s += x;
    for (Scalar& x : w) x /= s;
    return w;
}

// Linear least squares min ||A x_j - b_j|| for every column b_j of B (n x r), by Householder QR with column
// pivoting (Golub & Van Loan, Matrix Computations, alg. 5.4.1), written out here so that the offline code does not
// instantiate Eigen's QR module (seconds of compile time in every translation unit that builds a library). A and B
// are overwritten; on success X (m x r) holds the solutions. Returns false (X untouched) when n < m or A is
// numerically rank deficient: |R_kk| <= m eps max|R_jj| (Eigen's ColPivHouseholderQR default threshold).
template <class Scalar>
bool least_squares(typename scalar_traits<Scalar>::matx& A, typename scalar_traits<Scalar>::matx& B,
                   typename scalar_traits<Scalar>::matx& X) {
    const Eigen::Index n = A.rows(), m = A.cols(), r = B.cols();
    if (n < m || B.rows() != n || m == 0) return false;
    std::vector<Eigen::Index> perm(static_cast<std::size_t>(m));
    std::iota(perm.begin(), perm.end(), Eigen::Index(0));
    Scalar max_pivot = 0;
    for (Eigen::Index k = 0; k < m; ++k) {
        // Pivot: the remaining column of largest norm below row k (recomputed exactly; m is small).
        Eigen::Index best = k;
        Scalar best_norm2 = -1;
        for (Eigen::Index j = k; j < m; ++j) {
            Scalar s2 = 0;
            for (Eigen::Index i = k; i < n; ++i) s2 += A(i, j) * A(i, j);
            if (s2 > best_norm2) {
                best_norm2 = s2;
                best = j;
            }
        }
        if (best != k) {
            for (Eigen::Index i = 0; i < n; ++i) std::swap(A(i, k), A(i, best));
            std::swap(perm[static_cast<std::size_t>(k)], perm[static_cast<std::size_t>(best)]);
        }
        const Scalar norm = std::sqrt(best_norm2);
        if (!(norm > 0)) return false;
        // Householder reflector H = I - v v^T / (v^T v / 2) mapping A(k:n, k) onto alpha e_1, alpha = -sign(A_kk) norm.
        const Scalar alpha = A(k, k) > 0 ? -norm : norm;
        const Scalar v0 = A(k, k) - alpha;
        const Scalar half_vtv = norm * norm - A(k, k) * alpha;  // (v^T v) / 2 with v = A(k:n, k) - alpha e_1
        auto reflect = [&](auto& M, Eigen::Index col) {
            Scalar dot = v0 * M(k, col);
            for (Eigen::Index i = k + 1; i < n; ++i) dot += A(i, k) * M(i, col);
            const Scalar f = dot / half_vtv;
            M(k, col) -= f * v0;
            for (Eigen::Index i = k + 1; i < n; ++i) M(i, col) -= f * A(i, k);
        };
        if (half_vtv > 0) {
            for (Eigen::Index j = k + 1; j < m; ++j) reflect(A, j);
            for (Eigen::Index j = 0; j < r; ++j) reflect(B, j);
        }
        A(k, k) = alpha;
        for (Eigen::Index i = k + 1; i < n; ++i) A(i, k) = 0;
        max_pivot = std::max(max_pivot, std::abs(alpha));
    }
    const Scalar threshold = Scalar(m) * std::numeric_limits<Scalar>::epsilon() * max_pivot;
    for (Eigen::Index k = 0; k < m; ++k)
        if (!(std::abs(A(k, k)) > threshold)) return false;
    X.resize(m, r);
    for (Eigen::Index c = 0; c < r; ++c) {
        for (Eigen::Index k = m - 1; k >= 0; --k) {
            Scalar acc = B(k, c);
            for (Eigen::Index j = k + 1; j < m; ++j) acc -= A(k, j) * B(j, c);
            B(k, c) = acc / A(k, k);  // B's first m rows now hold the solution in pivoted order
        }
        for (Eigen::Index k = 0; k < m; ++k) X(perm[static_cast<std::size_t>(k)], c) = B(k, c);
    }
    return true;
}

// Result of fitting P(tau) = pattern(tau) + periodic(tau), tau = t - t0 in [0, T], by weighted least squares.
// The periodic part (harmonics 1..K of the cycle frequency, per coordinate) absorbs the sway and surge of the
// shoulders, which a plain line or circle fit would mistake for a tilt or a curvature (a lateral sway of 3 cm over a
// 1.3 m stride tilts a plain least-squares line by ~2.5 degrees).
template <class Scalar>
struct pattern_fit {
    bool ok = false;
    Scalar rss = 0;     // weighted residual sum of squares (weights sum to 1: a mean square, m^2)
    Scalar p0 = 0, p1 = 0, p2 = 0, p3 = 0;  // line: x0, y0, vx, vy; arc: cx, cy, a = R cos(phi0), b = R sin(phi0)
};

// Line: x = x0 + vx tau + hx(tau), y = y0 + vy tau + hy(tau).
template <class Scalar>
pattern_fit<Scalar> fit_line(const std::vector<Scalar>& tau, const std::vector<Scalar>& x, const std::vector<Scalar>& y,
                             const std::vector<Scalar>& w, Scalar period, int harmonics) {
    using T = scalar_traits<Scalar>;
    using matx = typename T::matx;
    using vecx = typename T::vecx;
    const Eigen::Index n = static_cast<Eigen::Index>(tau.size());
    const Eigen::Index m = 2 + 2 * harmonics;
    matx A(n, m);
    vecx bx(n), by(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        const Scalar sw = std::sqrt(w[k]);
        A(i, 0) = sw;
        A(i, 1) = sw * tau[k] / period;
        for (int h = 1; h <= harmonics; ++h) {
            const Scalar arg = T::two_pi * Scalar(h) * tau[k] / period;
            A(i, 2 * h) = sw * std::cos(arg);
            A(i, 2 * h + 1) = sw * std::sin(arg);
        }
        bx(i) = sw * x[k];
        by(i) = sw * y[k];
    }
    matx QR = A, B(n, 2), X;
    B.col(0) = bx;
    B.col(1) = by;
    pattern_fit<Scalar> f;
    if (!least_squares<Scalar>(QR, B, X)) return f;
    const vecx sx = X.col(0), sy = X.col(1);
    f.ok = sx.allFinite() && sy.allFinite();
    f.rss = (A * sx - bx).squaredNorm() + (A * sy - by).squaredNorm();
    f.p0 = sx(0);
    f.p1 = sy(0);
    f.p2 = sx(1) / period;
    f.p3 = sy(1) / period;
    return f;
}

// Arc of angular rate `rate` (rad/s) about its centre: [x, y] = [cx, cy] + Rz(rate tau) ([a, b] + [hx, hy](tau)),
// the periodic sway [hx, hy] being expressed in the frame that turns with the body. Linear in everything but `rate`.
template <class Scalar>
pattern_fit<Scalar> fit_arc(const std::vector<Scalar>& tau, const std::vector<Scalar>& x, const std::vector<Scalar>& y,
                            const std::vector<Scalar>& w, Scalar period, int harmonics, Scalar rate) {
    using T = scalar_traits<Scalar>;
    using matx = typename T::matx;
    using vecx = typename T::vecx;
    const Eigen::Index n = static_cast<Eigen::Index>(tau.size());
    const Eigen::Index m = 4 + 4 * harmonics;
    matx A = matx::Zero(2 * n, m);
    vecx b(2 * n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        const Scalar sw = std::sqrt(w[k]);
        const Scalar c = std::cos(rate * tau[k]), s = std::sin(rate * tau[k]);
        A(2 * i, 0) = sw;
        A(2 * i, 2) = sw * c;
        A(2 * i, 3) = -sw * s;
        A(2 * i + 1, 1) = sw;
        A(2 * i + 1, 2) = sw * s;
        A(2 * i + 1, 3) = sw * c;
        // Periodic terms in the ROTATING frame (the sway is periodic in the body's frame, which turns at `rate`):
        // world offset = Rz(rate tau) [hx(tau), hy(tau)].
        for (int h = 1; h <= harmonics; ++h) {
            const Scalar arg = T::two_pi * Scalar(h) * tau[k] / period;
            const Scalar basis[2] = {std::cos(arg), std::sin(arg)};
            const Eigen::Index col = 4 + 4 * (h - 1);
            for (int q = 0; q < 2; ++q) {
                A(2 * i, col + q) = sw * c * basis[q];           // hx -> x
                A(2 * i + 1, col + q) = sw * s * basis[q];       // hx -> y
                A(2 * i, col + 2 + q) = -sw * s * basis[q];      // hy -> x
                A(2 * i + 1, col + 2 + q) = sw * c * basis[q];   // hy -> y
            }
        }
        b(2 * i) = sw * x[k];
        b(2 * i + 1) = sw * y[k];
    }
    matx QR = A, B = b, X;
    pattern_fit<Scalar> f;
    if (!least_squares<Scalar>(QR, B, X)) return f;
    const vecx sol = X.col(0);
    f.ok = sol.allFinite();
    f.rss = (A * sol - b).squaredNorm();
    f.p0 = sol(0);
    f.p1 = sol(1);
    f.p2 = sol(2);
    f.p3 = sol(3);
    return f;
}

}  // namespace detail

// Measures the velocities of one cycle. `times` increasing, same size as the shoulder arrays (>= 3 samples).
// Errors (invalid_argument) name `clip` when given.
template <class Scalar>
result<cycle_velocities<Scalar>> measure_cycle_velocities(span<const Scalar> times,
                                                          span<const typename scalar_traits<Scalar>::vec3> left_shoulder,
                                                          span<const typename scalar_traits<Scalar>::vec3> right_shoulder,
                                                          const velocity_options<Scalar>& options = {},
                                                          const std::string& clip = {}) {
    using T = scalar_traits<Scalar>;
    const std::size_t n = times.size();
    if (left_shoulder.size() != n || right_shoulder.size() != n)
        return make_error(error_code::invalid_argument,
                          "measure_cycle_velocities: times and shoulder arrays differ in size", clip);
    if (n < 3) return make_error(error_code::invalid_argument, "a cycle needs at least 3 samples", clip);
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(times[i]) || !left_shoulder[i].allFinite() || !right_shoulder[i].allFinite())
            return make_error(error_code::invalid_argument, "non-finite sample " + std::to_string(i) + " in the cycle",
                              clip);
        if (i > 0 && !(times[i] > times[i - 1]))
            return make_error(error_code::invalid_argument, "cycle sample times must increase", clip);
    }
    cycle_velocities<Scalar> out;
    out.t0 = times[0];
    out.t1 = times[n - 1];
    out.period = out.t1 - out.t0;
    const Scalar period = out.period;
    const std::vector<Scalar> w = detail::trapezoid_weights(times);

    std::vector<Scalar> px(n), py(n), heading(n), tau(n);
    for (std::size_t i = 0; i < n; ++i) {
        px[i] = (left_shoulder[i].x() + right_shoulder[i].x()) / 2;
        py[i] = (left_shoulder[i].y() + right_shoulder[i].y()) / 2;
        heading[i] = shoulder_heading<Scalar>(left_shoulder[i], right_shoulder[i]);
        tau[i] = times[i] - out.t0;
    }
    unwrap(span<Scalar>(heading));
    out.heading_start = heading.front();
    out.heading_end = heading.back();
    const Scalar turn = heading.back() - heading.front();
    out.omega = turn / period;
    {
        Scalar lo = std::numeric_limits<Scalar>::infinity(), hi = -lo;
        for (std::size_t i = 0; i < n; ++i) {
            const Scalar dev = heading[i] - (heading.front() + turn * tau[i] / period);
            lo = std::min(lo, dev);
            hi = std::max(hi, dev);
        }
        out.heading_wobble = hi - lo;
    }
    // Periodic terms need enough samples: 2 harmonics from 16 samples on, none below.
    const int harmonics = n >= 16 ? std::max(0, options.sway_harmonics) : 0;

    const detail::pattern_fit<Scalar> line = detail::fit_line(tau, px, py, w, period, harmonics);
    out.line_rms = line.ok ? std::sqrt(line.rss) : std::numeric_limits<Scalar>::infinity();

    // Arc travelled at the heading rate: for constant velocities the angular rate of P about the centre equals
    // omega (eq. 2). (Searching the rate as a free parameter is ill-posed over one cycle: the periodic terms trade
    // curvature for rate.)
    detail::pattern_fit<Scalar> arc;
    const Scalar rate = out.omega;
    if (std::abs(turn) >= options.arc_min_turn) {
        arc = detail::fit_arc(tau, px, py, w, period, harmonics, rate);
        if (arc.ok) out.arc_rms = std::sqrt(arc.rss);
    }
    const Scalar arc_radius = arc.ok ? std::hypot(arc.p2, arc.p3) : Scalar(0);
    const bool use_arc = arc.ok && arc.rss < line.rss && arc_radius > 0;

    std::vector<Scalar> diff(n);
    if (use_arc) {
        out.pattern = path_pattern::arc;
        out.radius = arc_radius;
        out.path_length = arc_radius * std::abs(rate) * period;
        out.fit_rms = out.arc_rms;
        const Scalar phi0 = std::atan2(arc.p3, arc.p2);
        const Scalar side = rate > 0 ? T::half_pi : -T::half_pi;
        for (std::size_t i = 0; i < n; ++i) diff[i] = wrap_angle(phi0 + rate * tau[i] + side - heading[i]);
    } else {
        out.pattern = path_pattern::line;
        out.fit_rms = out.line_rms;
        const Scalar speed = line.ok ? std::hypot(line.p2, line.p3) : Scalar(0);
        out.path_length = speed * period;
        const Scalar theta_t = speed > 0 ? std::atan2(line.p3, line.p2) : heading.front();
        for (std::size_t i = 0; i < n; ++i) diff[i] = wrap_angle(theta_t - heading[i]);
    }
    out.v = out.path_length / period;
    Scalar s = 0, c = 0;
    for (std::size_t i = 0; i < n; ++i) {
        s += w[i] * std::sin(diff[i]);
        c += w[i] * std::cos(diff[i]);
    }
    out.drift_angle = (s == 0 && c == 0) ? Scalar(0) : std::atan2(s, c);
    out.v_lateral = out.v * std::sin(out.drift_angle);
    out.v_forward = out.v * std::cos(out.drift_angle);
    out.backward = out.v_forward < -options.backward_min_speed;
    return out;
}

}  // namespace loco::offline

#endif
