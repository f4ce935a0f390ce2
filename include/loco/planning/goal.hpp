// Goal-directed locomotion: a human-like trajectory between two ground configurations (x0, y0, theta0) and
// (x1, y1, theta1), from the optimal-control model of Mombaur, Truong and Laumond (Autonomous Robots 28(3), 2010),
// as used in section V.B of Truong et al. Near goals give holonomic side and diagonal steps, far goals forward
// walking that turns towards the goal early.
//
// Model, transcription and solver: planning/goal_problem.hpp and planning/goal_solver.hpp. This header is
// the offline API: plan_goal() validates its input, builds an initial guess, solves (in double whatever Scalar is),
// and returns either a converged plan with its convergence report or an error naming the failure and its residuals.
// It never returns an unconverged path as a plan.
//
// Angles: theta1 is taken on the branch nearest theta0 (theta0 + wrap(theta1 - theta0)), i.e. the plan never turns
// by more than the equivalent of half a turn plus what the path itself needs; the final heading of the plan is that
// unwrapped value.
#ifndef LOCO_PLANNING_GOAL_HPP
#define LOCO_PLANNING_GOAL_HPP

#include <loco/core/angle.hpp>
#include <loco/core/assert.hpp>
#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/planning/goal_bounds.hpp>
#include <loco/planning/goal_problem.hpp>
#include <loco/planning/goal_solver.hpp>
#include <loco/runtime/root_motion.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace loco::planning {

// Start and goal are loco::ground_pose<Scalar> (runtime/root_motion.hpp): position [m] and heading [rad]. The goal
// heading may be given on any branch (see the top of this file).

// One instant of a plan: time [s], pose, velocities (v_f, v_l [m/s], omega [rad/s]) and accelerations.
template <class Scalar>
struct goal_plan_sample {
    Scalar t = 0;
    Scalar x = 0, y = 0, theta = 0;
    Scalar v_f = 0, omega = 0, v_l = 0;
    Scalar a_f = 0, a_omega = 0, a_l = 0;
};

struct goal_plan_options {
    int nodes = 60;  // collocation nodes, 10 .. 400
    goal_cost_weights weights{};
    goal_motion_bounds bounds{};
    goal_solver_options solver{};
};

template <class Scalar>
struct goal_plan {
    std::vector<goal_plan_sample<Scalar>> nodes;  // the collocation nodes, t from 0 to duration
    Scalar duration = 0;                          // T [s]
    Scalar cost = 0;                              // J of the transcribed problem
    goal_solver_report report;                    // convergence report of the accepted solve
    goal_solution solution;                       // raw decision vector and multipliers (double)
    int attempts = 1;                             // initial guesses tried until one converged

    // The plan at time t (clamped to [0, duration]): accelerations linear between nodes (trapezoidal collocation),
    // velocities their exact integral, pose a cubic Hermite interpolant of the node poses and eq. (2) rates.
    goal_plan_sample<Scalar> at(Scalar t) const {
        LOCO_ASSERT(nodes.size() >= 2, "goal_plan::at on an empty plan");
        const double T = static_cast<double>(duration);
        const double tc = std::min(std::max(static_cast<double>(t), 0.0), T);
        const std::size_t n = nodes.size();
        const double h = T / static_cast<double>(n - 1);
        std::size_t k = h > 0 ? static_cast<std::size_t>(tc / h) : 0;
        if (k >= n - 1) k = n - 2;
        const auto& a = nodes[k];
        const auto& b = nodes[k + 1];
        const double s = h > 0 ? std::min(std::max((tc - static_cast<double>(k) * h) / h, 0.0), 1.0) : 0.0;
        auto d = [](Scalar v) { return static_cast<double>(v); };
        goal_plan_sample<Scalar> o;
        o.t = static_cast<Scalar>(tc);
        auto lin = [&](Scalar p, Scalar q) { return static_cast<Scalar>(d(p) + s * (d(q) - d(p))); };
        o.a_f = lin(a.a_f, b.a_f);
        o.a_omega = lin(a.a_omega, b.a_omega);
        o.a_l = lin(a.a_l, b.a_l);
        auto vel = [&](Scalar v0, Scalar u0, Scalar u1) {
            return static_cast<Scalar>(d(v0) + d(u0) * s * h + (d(u1) - d(u0)) * s * s * h / 2);
        };
        o.v_f = vel(a.v_f, a.a_f, b.a_f);
        o.omega = vel(a.omega, a.a_omega, b.a_omega);
        o.v_l = vel(a.v_l, a.a_l, b.a_l);
        // Hermite basis on [0, 1]
        const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
        const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
        auto rates = [&](const goal_plan_sample<Scalar>& p, double* r) {
            const double c = std::cos(d(p.theta)), sn = std::sin(d(p.theta));
            r[0] = d(p.v_f) * c - d(p.v_l) * sn;
            r[1] = d(p.v_f) * sn + d(p.v_l) * c;
            r[2] = d(p.omega);
        };
        double ra[3], rb[3];
        rates(a, ra);
        rates(b, rb);
        const double pa[3] = {d(a.x), d(a.y), d(a.theta)}, pb[3] = {d(b.x), d(b.y), d(b.theta)};
        double out[3];
        for (int i = 0; i < 3; ++i) out[i] = h00 * pa[i] + h10 * h * ra[i] + h01 * pb[i] + h11 * h * rb[i];
        o.x = static_cast<Scalar>(out[0]);
        o.y = static_cast<Scalar>(out[1]);
        o.theta = static_cast<Scalar>(out[2]);
        return o;
    }

    // Samples at t = 0, dt, 2 dt, ... and always at t = duration.
    std::vector<goal_plan_sample<Scalar>> resample(Scalar dt) const {
        std::vector<goal_plan_sample<Scalar>> out;
        LOCO_ASSERT(dt > 0, "goal_plan::resample needs dt > 0");
        const double T = static_cast<double>(duration), step = static_cast<double>(dt);
        const auto count = static_cast<std::size_t>(std::floor(T / step + 1e-9));
        out.reserve(count + 2);
        for (std::size_t i = 0; i <= count; ++i) out.push_back(at(static_cast<Scalar>(static_cast<double>(i) * step)));
        if (out.empty() || static_cast<double>(out.back().t) < T - 1e-12) out.push_back(at(duration));
        return out;
    }
};

// The model's cost J = int [1 + a1 a_f^2 + a2 a_omega^2 + a3 a_l^2 + a4 phi(d) psi^2] dt of any densely sampled
// trajectory (trapezoidal rule over the samples' t), e.g. to compare a plan with a hand-made baseline.
template <class Scalar>
double integrate_goal_cost(const std::vector<goal_plan_sample<Scalar>>& samples, const ground_pose<Scalar>& goal,
                           const goal_cost_weights& weights) {
    if (samples.size() < 2) return 0;
    std::array<double, 6> g{{static_cast<double>(goal.x), static_cast<double>(goal.y), static_cast<double>(goal.theta),
                             0, 0, 0}};
    const goal_problem p(2, g, g, weights, goal_motion_bounds{});
    auto l = [&](const goal_plan_sample<Scalar>& s) {
        const double q[9] = {static_cast<double>(s.x),   static_cast<double>(s.y),       static_cast<double>(s.theta),
                             0,
                             0,
                             0,
                             static_cast<double>(s.a_f), static_cast<double>(s.a_omega), static_cast<double>(s.a_l)};
        return 1.0 + p.running_cost(q, nullptr);
    };
    double J = 0;
    for (std::size_t i = 0; i + 1 < samples.size(); ++i)
        J += 0.5 * (static_cast<double>(samples[i + 1].t) - static_cast<double>(samples[i].t)) *
             (l(samples[i]) + l(samples[i + 1]));
    return J;
}

namespace detail {

// Initial guess: a straight line from start to goal and a heading blend, both along the minimum-jerk profile
// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, with T chosen so that the body velocities and accelerations of the guess
// stay within 80 % of the bounds (times time_scale).
inline Eigen::VectorXd goal_initial_guess(const goal_problem& p, double time_scale) {
    const int N = p.nodes();
    const auto& s0 = p.start();
    const auto& s1 = p.goal();
    const auto& b = p.bounds();
    const double dx = s1[0] - s0[0], dy = s1[1] - s0[1], dth = s1[2] - s0[2];
    // profile and its derivatives in tau
    auto prof = [](double t, double* d1, double* d2) {
        *d1 = 30 * t * t - 60 * t * t * t + 30 * t * t * t * t;
        *d2 = 60 * t - 180 * t * t + 120 * t * t * t;
        return 10 * t * t * t - 15 * t * t * t * t + 6 * t * t * t * t * t;
    };
    // velocities scale as 1/T, accelerations as 1/T^2: find the T for which the guess fits
    double vel_ratio = 0, acc_ratio = 0;
    // ratio of a rate to its bound; a one-sided bound (e.g. v_f >= 0) is measured against the other side, the
    // solver repairs the sign
    auto span_of = [](double lo, double hi, double v) {
        const double r = std::max(std::abs(lo), std::abs(hi));
        return v >= 0 ? v / (hi > 1e-9 ? hi : r) : v / (lo < -1e-9 ? lo : -r);
    };
    for (int k = 0; k < N; ++k) {
        const double tau = static_cast<double>(k) / (N - 1);
        double d1, d2;
        const double sv = prof(tau, &d1, &d2);
        const double th = s0[2] + dth * sv, c = std::cos(th), sn = std::sin(th);
        // body-frame rates per unit T (T = 1)
        const double vf = (c * dx + sn * dy) * d1, vl = (-sn * dx + c * dy) * d1, om = dth * d1;
        vel_ratio = std::max({vel_ratio, std::abs(span_of(b.velocity_min[0], b.velocity_max[0], vf)),
                              std::abs(span_of(b.velocity_min[1], b.velocity_max[1], om)),
                              std::abs(span_of(b.velocity_min[2], b.velocity_max[2], vl))});
        const double af = (c * dx + sn * dy) * d2, al = (-sn * dx + c * dy) * d2, ao = dth * d2;
        acc_ratio = std::max({acc_ratio, std::abs(span_of(b.acceleration_min[0], b.acceleration_max[0], af)),
                              std::abs(span_of(b.acceleration_min[1], b.acceleration_max[1], ao)),
                              std::abs(span_of(b.acceleration_min[2], b.acceleration_max[2], al))});
    }
    double T = std::max({1.0, vel_ratio / 0.8, std::sqrt(acc_ratio / 0.8)}) * time_scale;
    T = std::min(std::max(T, b.duration_min * 1.01), b.duration_max * 0.99);
    Eigen::VectorXd z(p.variables());
    for (int k = 0; k < N; ++k) {
        const double tau = static_cast<double>(k) / (N - 1);
        double d1, d2;
        const double sv = prof(tau, &d1, &d2);
        const double th = s0[2] + dth * sv, c = std::cos(th), sn = std::sin(th);
        // world velocity (dx, dy) d1 / T; body velocity = R(-theta) world velocity
        const double wx = dx * d1 / T, wy = dy * d1 / T, ax = dx * d2 / (T * T), ay = dy * d2 / (T * T);
        const double om = dth * d1 / T;
        double* q = z.data() + goal_problem::k_node_size * k;
        q[0] = s0[0] + dx * sv;
        q[1] = s0[1] + dy * sv;
        q[2] = th;
        q[3] = c * wx + sn * wy;
        q[4] = om;
        q[5] = -sn * wx + c * wy;
        // d/dt of the body velocity: R(-theta) a_world - omega J R(-theta) v_world
        q[6] = c * ax + sn * ay + om * q[5];
        q[7] = dth * d2 / (T * T);
        q[8] = -sn * ax + c * ay - om * q[3];
    }
    z[p.time_index()] = T;
    return z;
}

// Second initial guess: turn on the spot towards the goal position, walk straight to it, turn to the final heading
// (each phase along the minimum-jerk profile, durations from 80 % of the bounds). It breaks the symmetry of goals
// behind the walker, where the straight-line guess sits on the psi = +-pi ridge of the cost.
inline Eigen::VectorXd goal_turn_walk_turn_guess(const goal_problem& p) {
    const int N = p.nodes();
    const auto& s0 = p.start();
    const auto& s1 = p.goal();
    const auto& b = p.bounds();
    const double dx = s1[0] - s0[0], dy = s1[1] - s0[1], d = std::sqrt(dx * dx + dy * dy);
    const double beta = d > 1e-9 ? s0[2] + wrap_angle(std::atan2(dy, dx) - s0[2]) : s0[2];
    const double turn1 = beta - s0[2], turn2 = s1[2] - beta;
    const double wmax = 0.8 * std::min(std::abs(b.velocity_min[1]), b.velocity_max[1]);
    const double amax = 0.8 * std::min(std::abs(b.acceleration_min[1]), b.acceleration_max[1]);
    const double vmax = 0.8 * b.velocity_max[0], afmax = 0.8 * std::min(std::abs(b.acceleration_min[0]), b.acceleration_max[0]);
    // minimum-jerk move of size D: peak rate 1.875 D / t, peak acceleration 5.774 D / t^2
    auto phase_time = [](double D, double vm, double am) {
        D = std::abs(D);
        if (D < 1e-12) return 0.0;
        return std::max(1.875 * D / std::max(vm, 1e-9), std::sqrt(5.774 * D / std::max(am, 1e-9)));
    };
    const double t1 = phase_time(turn1, wmax, amax), t2 = phase_time(d, vmax, afmax), t3 = phase_time(turn2, wmax, amax);
    double T = std::max(t1 + t2 + t3, 1.0);
    T = std::min(std::max(T, b.duration_min * 1.01), b.duration_max * 0.99);
    const double scale = T / std::max(t1 + t2 + t3, 1e-9);
    const double e1 = t1 * scale, e2 = (t1 + t2) * scale;
    auto prof = [](double t, double* d1, double* d2) {
        *d1 = 30 * t * t - 60 * t * t * t + 30 * t * t * t * t;
        *d2 = 60 * t - 180 * t * t + 120 * t * t * t;
        return 10 * t * t * t - 15 * t * t * t * t + 6 * t * t * t * t * t;
    };
    Eigen::VectorXd z = Eigen::VectorXd::Zero(p.variables());
    const double ux = d > 1e-9 ? dx / d : 0.0, uy = d > 1e-9 ? dy / d : 0.0;
    for (int k = 0; k < N; ++k) {
        const double t = T * k / (N - 1);
        double* q = z.data() + goal_problem::k_node_size * k;
        double d1 = 0, d2 = 0;
        if (t < e1 && e1 > 0) {
            const double sv = prof(t / e1, &d1, &d2);
            q[0] = s0[0];
            q[1] = s0[1];
            q[2] = s0[2] + turn1 * sv;
            q[4] = turn1 * d1 / e1;
            q[7] = turn1 * d2 / (e1 * e1);
        } else if (t < e2 && e2 > e1) {
            const double L = e2 - e1, sv = prof((t - e1) / L, &d1, &d2);
            q[0] = s0[0] + dx * sv;
            q[1] = s0[1] + dy * sv;
            q[2] = beta;
            q[3] = d * d1 / L;
            q[6] = d * d2 / (L * L);
        } else {
            const double L = T - e2, sv = L > 0 ? prof(std::min((t - e2) / L, 1.0), &d1, &d2) : 1.0;
            q[0] = s0[0] + ux * d;
            q[1] = s0[1] + uy * d;
            q[2] = beta + turn2 * sv;
            if (L > 0) {
                q[4] = turn2 * d1 / L;
                q[7] = turn2 * d2 / (L * L);
            }
        }
    }
    z[p.time_index()] = T;
    return z;
}

inline std::string goal_failure_message(const goal_solver_report& r, int attempts) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "goal planner did not converge (%s) after %d attempt(s), last: %d SQP iterations, |c|=%.3g, "
                  "|grad L|=%.3g, bound violation %.3g; try more nodes, wider bounds or a reachable goal",
                  to_string(r.status), attempts, r.iterations, r.constraint_violation, r.stationarity,
                  r.bound_violation);
    return buf;
}

}  // namespace detail

// Plans the optimal trajectory from `from` to `to` (both at rest). Errors: invalid_argument for non-finite poses or
// inconsistent options; degenerate when no initial guess led to a converged solution (message with the residuals).
template <class Scalar>
result<goal_plan<Scalar>> plan_goal(const ground_pose<Scalar>& from, const ground_pose<Scalar>& to,
                                    const goal_plan_options& options = {}) {
    auto bad = [](const std::string& m) { return make_error(error_code::invalid_argument, "plan_goal: " + m); };
    const double x0 = static_cast<double>(from.x), y0 = static_cast<double>(from.y), t0 = static_cast<double>(from.theta);
    const double x1 = static_cast<double>(to.x), y1 = static_cast<double>(to.y), t1r = static_cast<double>(to.theta);
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(t0) || !std::isfinite(x1) || !std::isfinite(y1) ||
        !std::isfinite(t1r))
        return bad("start and goal poses must be finite");
    if (options.nodes < 10 || options.nodes > 400) return bad("nodes must be in [10, 400]");
    const auto& b = options.bounds;
    for (std::size_t i = 0; i < 3; ++i) {
        if (!(b.velocity_min[i] <= 0 && b.velocity_max[i] >= 0 && b.velocity_max[i] > b.velocity_min[i]))
            return bad("each velocity box must contain 0 (the walker starts and stops at rest) and be non-empty");
        if (!(b.acceleration_min[i] < 0 && b.acceleration_max[i] > 0))
            return bad("each acceleration box must contain 0 in its interior");
        if (b.use_ellipsoid && !(b.ellipsoid_radii[i] > 0)) return bad("ellipsoid radii must be > 0");
    }
    if (b.use_ellipsoid) {
        double e = 0;
        for (std::size_t i = 0; i < 3; ++i) e += std::pow(b.ellipsoid_centre[i] / b.ellipsoid_radii[i], 2);
        if (!(e < 1)) return bad("the velocity ellipsoid must contain the rest point (0, 0, 0)");
    }
    if (!(b.duration_min > 0 && b.duration_max > b.duration_min)) return bad("need 0 < duration_min < duration_max");
    const auto& w = options.weights;
    if (!(w.forward_acceleration > 0 && w.angular_acceleration > 0 && w.lateral_acceleration > 0 &&
          w.goal_angle >= 0 && w.fade_radius >= 0))
        return bad("acceleration weights must be > 0, goal_angle weight and fade_radius >= 0");

    const double t1 = t0 + wrap_angle(t1r - t0);
    const std::array<double, 6> s0{{x0, y0, t0, 0, 0, 0}}, s1{{x1, y1, t1, 0, 0, 0}};
    const goal_problem problem(options.nodes, s0, s1, w, b);

    // Initial guesses, tried in order until one converges: (1) the straight-line guess, (2) turn-walk-turn, (3), (4)
    // the straight-line guess slower and faster. When the goal lies more than 90 degrees off the initial heading and
    // beyond twice the fade radius, turn-walk-turn goes first: there the straight-line guess asks for walking
    // backwards, which converges more slowly and can end in a costlier local optimum.
    const double dxg = x1 - x0, dyg = y1 - y0, dist = std::sqrt(dxg * dxg + dyg * dyg);
    const bool behind = dist > 2 * w.fade_radius && std::abs(wrap_angle(std::atan2(dyg, dxg) - t0)) > 1.5707963267948966;
    const int order_ahead[4] = {0, 1, 2, 3}, order_behind[4] = {1, 0, 2, 3};
    goal_solution sol;
    bool have = false;
    int attempts = 0;
    for (int i = 0; i < 4 && !have; ++i) {
        const int guess = behind ? order_behind[i] : order_ahead[i];
        ++attempts;
        const Eigen::VectorXd z0 = guess == 1 ? detail::goal_turn_walk_turn_guess(problem)
                                              : detail::goal_initial_guess(problem, guess == 0 ? 1.0 : guess == 2 ? 2.0 : 0.6);
        sol = solve_goal_problem(problem, z0, options.solver);
        have = sol.report.converged();
    }
    if (!have) return make_error(error_code::degenerate, detail::goal_failure_message(sol.report, attempts));

    goal_plan<Scalar> plan;
    const int N = options.nodes;
    const double T = sol.z[problem.time_index()];
    plan.duration = static_cast<Scalar>(T);
    plan.cost = static_cast<Scalar>(sol.report.cost);
    plan.report = sol.report;
    plan.attempts = attempts;
    plan.nodes.resize(static_cast<std::size_t>(N));
    for (int k = 0; k < N; ++k) {
        const double* q = sol.z.data() + goal_problem::k_node_size * k;
        auto& s = plan.nodes[static_cast<std::size_t>(k)];
        s.t = static_cast<Scalar>(T * k / (N - 1));
        s.x = static_cast<Scalar>(q[0]);
        s.y = static_cast<Scalar>(q[1]);
        s.theta = static_cast<Scalar>(q[2]);
        s.v_f = static_cast<Scalar>(q[3]);
        s.omega = static_cast<Scalar>(q[4]);
        s.v_l = static_cast<Scalar>(q[5]);
        s.a_f = static_cast<Scalar>(q[6]);
        s.a_omega = static_cast<Scalar>(q[7]);
        s.a_l = static_cast<Scalar>(q[8]);
    }
    plan.solution = std::move(sol);
    return plan;
}

}  // namespace loco::planning

#endif
