// Goal-directed locomotion (planning/goal.hpp): the plan reaches the goal, is mirror symmetric, shows the
// holonomic / nonholonomic behaviours of the model, satisfies first-order optimality checked by finite differences
// (independent of the solver's analytic derivatives), beats hand-made baselines, and never returns an unconverged path.
#include <loco/core/rng.hpp>
#include <loco/planning/goal.hpp>

#include "support/test_support.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace lp = loco::planning;

namespace {

constexpr double k_pi = 3.14159265358979323846;

lp::goal_plan<double> plan_or_fail(double x, double y, double th, const lp::goal_plan_options& o = {}) {
    auto r = lp::plan_goal(loco::ground_pose<double>{0, 0, 0}, loco::ground_pose<double>{x, y, th}, o);
    if (!r) FAIL("plan_goal failed: " << r.err().message);
    REQUIRE(r.ok());
    return std::move(r).value();
}

// Integrates eq. (2) with RK4 from the plan's interpolated velocities (independent of the collocation equations).
std::array<double, 3> integrate_velocities(const lp::goal_plan<double>& p, double dt) {
    double x = p.nodes.front().x, y = p.nodes.front().y, th = p.nodes.front().theta;
    auto rate = [&](double t, double xth, double* out) {
        const auto s = p.at(t);
        out[0] = s.v_f * std::cos(xth) - s.v_l * std::sin(xth);
        out[1] = s.v_f * std::sin(xth) + s.v_l * std::cos(xth);
        out[2] = s.omega;
    };
    const int steps = static_cast<int>(std::ceil(p.duration / dt));
    const double h = p.duration / steps;
    for (int i = 0; i < steps; ++i) {
        const double t = i * h;
        double k1[3], k2[3], k3[3], k4[3];
        rate(t, th, k1);
        rate(t + h / 2, th + h / 2 * k1[2], k2);
        rate(t + h / 2, th + h / 2 * k2[2], k3);
        rate(t + h, th + h * k3[2], k4);
        x += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
        y += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
        th += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
    }
    return {{x, y, th}};
}

double integral_abs(const lp::goal_plan<double>& p, double lp::goal_plan_sample<double>::*m) {
    double s = 0;
    const auto d = p.resample(0.01);
    for (std::size_t i = 0; i + 1 < d.size(); ++i) s += 0.5 * (d[i + 1].t - d[i].t) * (std::abs(d[i].*m) + std::abs(d[i + 1].*m));
    return s;
}

}  // namespace

TEST_CASE("the plan reaches the goal at rest, and integrating its velocities lands there too") {
    const double goals[][3] = {{0, 0.6, 0}, {6, 3, std::atan2(3.0, 6.0)}, {2, -1, 1.0}, {0, 0, 1.57}, {1, 1, -1.57},
                               {-2, 0, k_pi},  {3, -4, 2.5}};
    for (const auto& g : goals) {
        CAPTURE(g[0]);
        CAPTURE(g[1]);
        CAPTURE(g[2]);
        const auto p = plan_or_fail(g[0], g[1], g[2]);
        CHECK(p.report.converged());
        const auto& e = p.nodes.back();
        CHECK(std::hypot(e.x - g[0], e.y - g[1]) < 0.02);
        CHECK(std::abs(loco::angle_difference(e.theta, g[2])) < 2 * k_pi / 180);
        CHECK(std::abs(e.v_f) < 1e-6);
        CHECK(std::abs(e.omega) < 1e-6);
        CHECK(std::abs(e.v_l) < 1e-6);
        const auto& b = p.nodes.front();
        CHECK(std::abs(b.x) + std::abs(b.y) + std::abs(b.theta) + std::abs(b.v_f) + std::abs(b.omega) + std::abs(b.v_l) < 1e-7);
        // Independent of the collocation: dead-reckoning the plan's velocity profile also ends at the goal.
        const auto q = integrate_velocities(p, 0.002);
        CHECK(std::hypot(q[0] - g[0], q[1] - g[1]) < 0.02);
        CHECK(std::abs(loco::angle_difference(q[2], g[2])) < 2 * k_pi / 180);
        // Bounds hold on the nodes (to the solver's tolerance) and the plan's interpolation hits its nodes.
        const lp::goal_motion_bounds bd;
        for (const auto& s : p.nodes) {
            CHECK(s.v_f >= bd.velocity_min[0] - 1e-5);
            CHECK(s.v_f <= bd.velocity_max[0] + 1e-5);
            CHECK(std::abs(s.omega) <= bd.velocity_max[1] + 1e-5);
            CHECK(std::abs(s.v_l) <= bd.velocity_max[2] + 1e-5);
            CHECK(std::abs(s.a_f) <= bd.acceleration_max[0] + 1e-5);
            CHECK(std::abs(s.a_omega) <= bd.acceleration_max[1] + 1e-5);
            CHECK(std::abs(s.a_l) <= bd.acceleration_max[2] + 1e-5);
            const auto a = p.at(s.t);
            CHECK(a.x == doctest::Approx(s.x).epsilon(1e-9));
            CHECK(a.theta == doctest::Approx(s.theta).epsilon(1e-9));
            CHECK(a.v_l == doctest::Approx(s.v_l).epsilon(1e-9));
        }
        const auto d = p.resample(0.05);
        CHECK(d.back().t == doctest::Approx(p.duration));
    }
}

TEST_CASE("mirrored goals give mirrored paths") {
    const double goals[][3] = {{0.6, 0.4, 0.3}, {4, 2, 0.9}, {1, 1.5, -0.7}};
    for (const auto& g : goals) {
        const auto a = plan_or_fail(g[0], g[1], g[2]);
        const auto b = plan_or_fail(g[0], -g[1], -g[2]);
        CHECK(a.duration == doctest::Approx(b.duration).epsilon(1e-5));
        CHECK(a.cost == doctest::Approx(b.cost).epsilon(1e-6));
        REQUIRE(a.nodes.size() == b.nodes.size());
        double worst = 0;
        for (std::size_t k = 0; k < a.nodes.size(); ++k) {
            const auto& p = a.nodes[k];
            const auto& q = b.nodes[k];
            worst = std::max({worst, std::abs(p.x - q.x), std::abs(p.y + q.y), std::abs(p.theta + q.theta),
                              std::abs(p.v_f - q.v_f), std::abs(p.omega + q.omega), std::abs(p.v_l + q.v_l)});
        }
        CAPTURE(g[1]);
        CHECK(worst < 1e-4);
    }
}

TEST_CASE("a goal 0.6 m to the side is reached by side-stepping") {
    for (double side : {0.6, -0.6}) {
        const auto p = plan_or_fail(0, side, 0);
        const double lat = integral_abs(p, &lp::goal_plan_sample<double>::v_l);
        const double fwd = integral_abs(p, &lp::goal_plan_sample<double>::v_f);
        MESSAGE("side " << side << ": int|v_l| = " << lat << " m, int|v_f| = " << fwd << " m, T = " << p.duration << " s");
        CHECK(lat > 0.55);
        CHECK(lat > 4 * fwd);
        double max_turn = 0;
        for (const auto& s : p.nodes) max_turn = std::max(max_turn, std::abs(s.theta));
        CHECK(max_turn < 15 * k_pi / 180);  // the body keeps (roughly) its heading: no turn-walk-turn
    }
}

TEST_CASE("a far goal along the line of sight is reached by forward walking that turns early") {
    const double gx = 6, gy = 3, los = std::atan2(gy, gx);
    const auto p = plan_or_fail(gx, gy, los);
    const double lat = integral_abs(p, &lp::goal_plan_sample<double>::v_l);
    const double fwd = integral_abs(p, &lp::goal_plan_sample<double>::v_f);
    double max_lat = 0;
    for (const auto& s : p.nodes) max_lat = std::max(max_lat, std::abs(s.v_l));
    MESSAGE("int|v_f| = " << fwd << " m, int|v_l| = " << lat << " m, max|v_l| = " << max_lat << " m/s, T = " << p.duration);
    CHECK(fwd > 6.0);
    CHECK(lat < 0.1 * fwd);
    CHECK(max_lat < 0.25);
    // Turns early: 90 % of the final heading is reached within the first 40 % of the time, while less than a third
    // of the distance has been covered.
    const auto d = p.resample(0.01);
    const auto it = std::find_if(d.begin(), d.end(), [&](const auto& s) { return s.theta >= 0.9 * los; });
    REQUIRE(it != d.end());
    MESSAGE("90 % of the turn at t = " << it->t << " s of " << p.duration << " s, at distance " << std::hypot(it->x, it->y));
    CHECK(it->t < 0.4 * p.duration);
    CHECK(std::hypot(it->x, it->y) < std::hypot(gx, gy) / 3);
}

TEST_CASE("first-order optimality: the Lagrangian gradient from finite differences vanishes at the solution") {
    lp::goal_plan_options o;
    o.nodes = 20;
    const double goals[][3] = {{0.8, 0.5, 0.2}, {3, 1.5, 0.46}, {0, 0.6, 0}};
    for (const auto& g : goals) {
        CAPTURE(g[0]);
        CAPTURE(g[1]);
        const auto p = plan_or_fail(g[0], g[1], g[2], o);
        const std::array<double, 6> s0{{0, 0, 0, 0, 0, 0}}, s1{{g[0], g[1], g[2], 0, 0, 0}};
        const lp::goal_problem prob(o.nodes, s0, s1, o.weights, o.bounds);
        const Eigen::VectorXd& z = p.solution.z;
        const auto n = static_cast<Eigen::Index>(prob.variables());
        REQUIRE(z.size() == n);
        // central differences of J, c and g, step 1e-6
        Eigen::VectorXd gJ(n), c0, g0;
        prob.constraints(z, c0);
        prob.inequality_values(z, g0);
        Eigen::MatrixXd A(c0.size(), n), G(g0.size(), n);
        const double e = 1e-6;
        for (Eigen::Index j = 0; j < n; ++j) {
            Eigen::VectorXd zp = z, zm = z, cp, cm, gp, gm;
            zp[j] += e;
            zm[j] -= e;
            gJ[j] = (prob.cost(zp) - prob.cost(zm)) / (2 * e);
            prob.constraints(zp, cp);
            prob.constraints(zm, cm);
            A.col(j) = (cp - cm) / (2 * e);
            prob.inequality_values(zp, gp);
            prob.inequality_values(zm, gm);
            G.col(j) = (gp - gm) / (2 * e);
        }
        const Eigen::VectorXd& lambda = p.solution.lambda;
        const Eigen::VectorXd& mu = p.solution.mu;
        const Eigen::VectorXd gradL = gJ + A.transpose() * lambda + G.transpose() * mu;
        MESSAGE("|grad J|_inf = " << gJ.cwiseAbs().maxCoeff() << ", |grad L|_inf (finite differences) = "
                                  << gradL.cwiseAbs().maxCoeff());
        CHECK(gradL.cwiseAbs().maxCoeff() < 1e-4);
        CHECK(mu.minCoeff() >= 0);
        CHECK(g0.maxCoeff() < 1e-5);
        CHECK((mu.array() * g0.array()).abs().maxCoeff() < 1e-5);
        CHECK(c0.cwiseAbs().maxCoeff() < 1e-7);

        // Projected gradient: along every direction tangent to the equalities and the active bounds the cost does not
        // change to first order (orthonormal basis of the null space from a full SVD of the stacked Jacobians).
        std::vector<Eigen::Index> active;
        for (Eigen::Index i = 0; i < g0.size(); ++i)
            if (g0[i] > -1e-5 && G.row(i).squaredNorm() > 0) active.push_back(i);
        Eigen::MatrixXd C(c0.size() + static_cast<Eigen::Index>(active.size()), n);
        C.topRows(c0.size()) = A;
        for (std::size_t i = 0; i < active.size(); ++i) C.row(c0.size() + static_cast<Eigen::Index>(i)) = G.row(active[i]);
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeFullV);
        const Eigen::Index rank = (svd.singularValues().array() > 1e-8 * svd.singularValues()[0]).count();
        const Eigen::MatrixXd N = svd.matrixV().rightCols(n - rank);
        const Eigen::VectorXd projected = N.transpose() * gJ;
        MESSAGE("null-space dimension " << N.cols() << ", |N^T grad J|_inf = " << projected.cwiseAbs().maxCoeff());
        CHECK(N.cols() > 0);
        CHECK(projected.cwiseAbs().maxCoeff() < 1e-4);
        // ... while the cost gradient itself is far from zero (the check is not vacuous).
        CHECK(gJ.cwiseAbs().maxCoeff() > 0.1);
    }
}

namespace {

// Minimum-jerk move of size D over duration t, sampled into `out` from time t0: each sample's rates and
// accelerations are written by `put` (phase fraction derivatives d1 / t, d2 / t^2).
struct move_profile {
    static double s(double u) { return u * u * u * (10 - 15 * u + 6 * u * u); }
    static double d1(double u) { return 30 * u * u * (1 - u) * (1 - u); }
    static double d2(double u) { return 60 * u - 180 * u * u + 120 * u * u * u; }
};

// The smallest duration a minimum-jerk move of size D may take within rate limit vm and acceleration limit am.
double min_duration(double D, double vm, double am) {
    D = std::abs(D);
    return std::max(1.875 * D / vm, std::sqrt(5.7735 * D / am));
}

// Translation holding the heading `th` from (x0, y0) by (dx, dy), duration t.
std::vector<lp::goal_plan_sample<double>> translate(double t0, double t, double x0, double y0, double th, double dx,
                                                   double dy, int n) {
    std::vector<lp::goal_plan_sample<double>> out;
    const double c = std::cos(th), s = std::sin(th);
    for (int i = 0; i <= n; ++i) {
        const double u = static_cast<double>(i) / n;
        lp::goal_plan_sample<double> q;
        q.t = t0 + u * t;
        q.x = x0 + dx * move_profile::s(u);
        q.y = y0 + dy * move_profile::s(u);
        q.theta = th;
        const double ax = dx * move_profile::d2(u) / (t * t), ay = dy * move_profile::d2(u) / (t * t);
        const double vx = dx * move_profile::d1(u) / t, vy = dy * move_profile::d1(u) / t;
        q.v_f = c * vx + s * vy;
        q.v_l = -s * vx + c * vy;
        q.a_f = c * ax + s * ay;
        q.a_l = -s * ax + c * ay;
        out.push_back(q);
    }
    return out;
}

std::vector<lp::goal_plan_sample<double>> rotate(double t0, double t, double x, double y, double th0, double dth, int n) {
    std::vector<lp::goal_plan_sample<double>> out;
    for (int i = 0; i <= n; ++i) {
        const double u = static_cast<double>(i) / n;
        lp::goal_plan_sample<double> q;
        q.t = t0 + u * t;
        q.x = x;
        q.y = y;
        q.theta = th0 + dth * move_profile::s(u);
        q.omega = dth * move_profile::d1(u) / (t > 0 ? t : 1);
        q.a_omega = t > 0 ? dth * move_profile::d2(u) / (t * t) : 0;
        out.push_back(q);
    }
    return out;
}

// Best (over a duration scan) cost of a phase built by `make(duration)`.
template <class F>
double best_phase(double tmin, F make, const loco::ground_pose<double>& goal, const lp::goal_cost_weights& w) {
    if (tmin <= 0) return 0;
    double best = 1e300;
    for (int i = 0; i <= 120; ++i) best = std::min(best, lp::integrate_goal_cost(make(tmin * (1 + 0.025 * i)), goal, w));
    return best;
}

}  // namespace

TEST_CASE("the optimum costs no more than straight-line-then-turn and turn-walk-turn baselines") {
    const lp::goal_plan_options o;
    const auto& b = o.bounds;
    const double goals[][3] = {{0, 0.6, 0}, {6, 3, std::atan2(3.0, 6.0)}, {2, 1, 0}, {1, -1, 1.0}, {3, 0, 1.57}};
    for (const auto& g : goals) {
        CAPTURE(g[0]);
        CAPTURE(g[1]);
        CAPTURE(g[2]);
        const loco::ground_pose<double> goal{g[0], g[1], g[2]};
        const auto p = plan_or_fail(g[0], g[1], g[2], o);
        const double plan_cost = lp::integrate_goal_cost(p.resample(0.002), goal, o.weights);
        // the trapezoidal cost of the transcription and the fine-grid cost of the interpolated plan agree
        CHECK(plan_cost == doctest::Approx(p.cost).epsilon(0.02));
        const int n = 1500;
        // (a) straight line holding theta0 = 0 (a holonomic diagonal walk), then turn on the spot
        const double vmax_f = b.velocity_max[0], vmax_l = b.velocity_max[2], amax_f = b.acceleration_max[0];
        const double amax_l = b.acceleration_max[2], wmax = b.velocity_max[1], awmax = b.acceleration_max[1];
        const double D = std::hypot(g[0], g[1]);
        const double ex = g[0] / D, ey = g[1] / D;  // body-frame direction (theta0 = 0)
        const double t_line = std::max(min_duration(D * std::abs(ex), vmax_f, amax_f), min_duration(D * std::abs(ey), vmax_l, amax_l));
        const double line = best_phase(t_line, [&](double t) { return translate(0, t, 0, 0, 0, g[0], g[1], n); }, goal, o.weights);
        const double turn_end = best_phase(min_duration(g[2], wmax, awmax),
                                           [&](double t) { return rotate(0, t, g[0], g[1], 0, g[2], n); }, goal, o.weights);
        const double baseline_a = line + turn_end;
        // (b) turn towards the goal, walk straight forward, turn to the final heading
        const double beta = std::atan2(g[1], g[0]);
        const double t1 = best_phase(min_duration(beta, wmax, awmax), [&](double t) { return rotate(0, t, 0, 0, 0, beta, n); },
                                     goal, o.weights);
        const double t2 = best_phase(min_duration(D, vmax_f, amax_f),
                                     [&](double t) { return translate(0, t, 0, 0, beta, g[0], g[1], n); }, goal, o.weights);
        const double t3 = best_phase(min_duration(g[2] - beta, wmax, awmax),
                                     [&](double t) { return rotate(0, t, g[0], g[1], beta, g[2] - beta, n); }, goal, o.weights);
        const double baseline_b = t1 + t2 + t3;
        MESSAGE("plan " << plan_cost << " (transcribed " << p.cost << "), straight-line-then-turn " << baseline_a
                        << ", turn-walk-turn " << baseline_b);
        CHECK(plan_cost <= baseline_a);
        CHECK(plan_cost <= baseline_b);
    }
}

TEST_CASE_TEMPLATE("float and double plans agree (the solve runs in double)", Scalar, float, double) {
    auto r = lp::plan_goal(loco::ground_pose<Scalar>{Scalar(0), Scalar(0), Scalar(0)},
                           loco::ground_pose<Scalar>{Scalar(1.5), Scalar(-0.5), Scalar(0.3)});
    REQUIRE(r.ok());
    const auto ref = plan_or_fail(1.5, -0.5, 0.3);
    REQUIRE(r->nodes.size() == ref.nodes.size());
    for (std::size_t k = 0; k < ref.nodes.size(); ++k) {
        CHECK(static_cast<double>(r->nodes[k].x) == doctest::Approx(ref.nodes[k].x).epsilon(1e-5));
        CHECK(static_cast<double>(r->nodes[k].theta) == doctest::Approx(ref.nodes[k].theta).epsilon(1e-5));
    }
}

TEST_CASE("bad input and unconverged solves are errors, never a silent path") {
    const loco::ground_pose<double> a{0, 0, 0};
    CHECK(lp::plan_goal(a, loco::ground_pose<double>{std::nan(""), 0, 0}).err().code == loco::error_code::invalid_argument);
    lp::goal_plan_options o;
    o.nodes = 5;
    CHECK(lp::plan_goal(a, loco::ground_pose<double>{1, 0, 0}, o).err().code == loco::error_code::invalid_argument);
    o = {};
    o.bounds.velocity_min[0] = 0.1;  // the rest state would violate the box
    CHECK(lp::plan_goal(a, loco::ground_pose<double>{1, 0, 0}, o).err().code == loco::error_code::invalid_argument);
    o = {};
    o.weights.goal_angle = -1;
    CHECK(lp::plan_goal(a, loco::ground_pose<double>{1, 0, 0}, o).err().code == loco::error_code::invalid_argument);
    // An iteration budget far too small: the planner must say so.
    o = {};
    o.solver.max_iterations = 2;
    const auto r = lp::plan_goal(a, loco::ground_pose<double>{4, 2, 1.0}, o);
    REQUIRE_FALSE(r.ok());
    CHECK(r.err().code == loco::error_code::degenerate);
    CHECK(r.err().message.find("did not converge") != std::string::npos);
    MESSAGE(r.err().message);
}

TEST_CASE("the analytic Hessian used by the SQP step matches differences of the analytic gradient") {
    const std::array<double, 6> s0{{0, 0, 0, 0, 0, 0}}, s1{{0.7, 0.4, 0.5, 0, 0, 0}};
    lp::goal_motion_bounds bd;
    bd.use_ellipsoid = true;
    bd.ellipsoid_radii = {{1.6, 1.6, 0.6}};
    const lp::goal_problem prob(12, s0, s1, lp::goal_cost_weights{}, bd);
    loco::splitmix64 rng(loco_test::logged_seed(42, "hessian check"));
    Eigen::VectorXd z = lp::detail::goal_initial_guess(prob, 1.0);
    for (Eigen::Index i = 0; i < z.size(); ++i) z[i] += 0.2 * (rng.uniform01() - 0.5);
    z *= 1.5;  // push some velocities and accelerations past their bounds so that the AL terms are active
    z[prob.time_index()] = 2.0;
    Eigen::VectorXd lambda(prob.equalities()), nu(prob.inequalities());
    for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda[i] = rng.uniform01() - 0.5;
    for (Eigen::Index i = 0; i < nu.size(); ++i) nu[i] = rng.uniform01();
    lp::detail::goal_sqp sqp(prob, lp::goal_solver_options{});
    sqp.set_bound_multipliers(nu, 50.0);
    const Eigen::MatrixXd H = sqp.lagrangian_hessian(z, lambda);
    Eigen::MatrixXd Hfd(z.size(), z.size());
    for (Eigen::Index j = 0; j < z.size(); ++j) {
        Eigen::VectorXd zp = z, zm = z;
        zp[j] += 1e-6;
        zm[j] -= 1e-6;
        Hfd.col(j) = (sqp.al_lagrangian_gradient(zp, lambda) - sqp.al_lagrangian_gradient(zm, lambda)) / 2e-6;
    }
    CHECK((H - Hfd).cwiseAbs().maxCoeff() < 1e-4 * std::max(1.0, H.cwiseAbs().maxCoeff()));
    // and the analytic cost gradient matches differences of the cost
    Eigen::VectorXd g;
    prob.cost_gradient(z, g);
    double worst = 0;
    for (Eigen::Index j = 0; j < z.size(); ++j) {
        Eigen::VectorXd zp = z, zm = z;
        zp[j] += 1e-6;
        zm[j] -= 1e-6;
        worst = std::max(worst, std::abs((prob.cost(zp) - prob.cost(zm)) / 2e-6 - g[j]));
    }
    CHECK(worst < 1e-6);
}
