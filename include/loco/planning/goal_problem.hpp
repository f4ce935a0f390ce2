// The transcribed optimal-control problem of goal-directed locomotion, after Mombaur, Truong and
// Laumond, "From human to humanoid locomotion - an inverse optimal control approach", Autonomous Robots 28(3), 2010.
//
// Continuous model (loco's frame, metres, seconds, radians; DESIGN.md 3):
//   state  s = (x, y, theta, v_f, omega, v_l),   controls u = (dv_f/dt, domega/dt, dv_l/dt)
//   eq. (2):  x' = v_f cos theta - v_l sin theta,  y' = v_f sin theta + v_l cos theta,  theta' = omega
//             v_f' = u_1,  omega' = u_2,  v_l' = u_3
//   cost     J = int_0^T [ 1 + a1 u_1^2 + a2 u_2^2 + a3 u_3^2 + a4 phi(d) psi^2 ] dt,   T free
//   psi      = angle from the heading to the direction of the goal position, in (-pi, pi]
//   phi(d)   = smoothstep(d / r_fade): the psi term fades out within r_fade of the goal position (psi is undefined
//              at the goal itself; without the fade the final turn towards theta_1 would be charged the full psi^2).
//              phi(d) = 3 (d/r)^2 - 2 (d/r)^3 for d < r, 1 beyond: C^1, and phi psi^2 has a bounded gradient at d = 0.
//   boundary s(0) = (x0, y0, theta0, 0, 0, 0),  s(T) = (x1, y1, theta1, 0, 0, 0)
//   bounds   box on (v_f, omega, v_l) and on u, optionally an ellipsoid on (v_f, omega, v_l), T in [T_min, T_max].
//
// Transcription: N nodes at t_k = k h, h = T / (N - 1); trapezoidal collocation of the dynamics
//   c_k = s_{k+1} - s_k - h/2 (f(s_k, u_k) + f(s_{k+1}, u_{k+1})) = 0,   k = 0 .. N-2
// and the trapezoidal rule for the integral, J = T + h sum_k w_k l_k (w = 1/2 at both ends, 1 inside).
// Decision vector z (size 9 N + 1): per node k, z[9k .. 9k+8] = (x, y, theta, v_f, omega, v_l, u_1, u_2, u_3);
// z[9N] = T. Equalities: 6 (N - 1) defects, then 6 rows s_0 = start and 6 rows s_{N-1} = goal.
// Inequalities g(z) <= 0: for every node the box bounds (lower then upper) on the 6 velocity/acceleration entries,
// then the optional ellipsoid, then T_min - T <= 0 and T - T_max <= 0. The velocity rows of the first and last
// node are constants (see inequality_values).
//
// Everything here is offline and in double (the solver's accuracy needs it); planning/goal.hpp wraps it.
#ifndef LOCO_PLANNING_GOAL_PROBLEM_HPP
#define LOCO_PLANNING_GOAL_PROBLEM_HPP

#include <loco/core/strict_fp.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace loco::planning {

// Cost weights of the model (dimensionless once multiplied by the squared rates; see README "Goal-directed locomotion"
// for how the defaults were chosen).
struct goal_cost_weights {
    double forward_acceleration = 1.2;  // a1, on (dv_f/dt)^2   [s^4/m^2 per s]
    double angular_acceleration = 1.7;  // a2, on (domega/dt)^2 [s^4/rad^2 per s]
    double lateral_acceleration = 0.7;  // a3, on (dv_l/dt)^2   [s^4/m^2 per s]
    double goal_angle = 5.2;            // a4, on psi^2         [1/rad^2 per s]
    double fade_radius = 0.5;           // r_fade [m]: the psi term vanishes smoothly within this distance of the goal
};

// Velocity and acceleration limits. A library's control-space hull can be summarised by its bounding box and,
// optionally, an inscribed ellipsoid (centre, semi-axes) in (v_f, omega, v_l); both are enforced when given.
struct goal_motion_bounds {
    // velocity box: v_f [m/s], omega [rad/s], v_l [m/s]
    std::array<double, 3> velocity_min{{0.0, -1.5, -0.5}};
    std::array<double, 3> velocity_max{{1.5, 1.5, 0.5}};
    // acceleration box: dv_f/dt [m/s^2], domega/dt [rad/s^2], dv_l/dt [m/s^2]
    std::array<double, 3> acceleration_min{{-1.0, -2.0, -1.0}};
    std::array<double, 3> acceleration_max{{1.0, 2.0, 1.0}};
    bool use_ellipsoid = false;
    std::array<double, 3> ellipsoid_centre{{0.0, 0.0, 0.0}};
    std::array<double, 3> ellipsoid_radii{{1.0, 1.0, 1.0}};  // semi-axes, all > 0
    double duration_min = 0.2;                                // [s]
    double duration_max = 120.0;                              // [s]
};

namespace detail {
inline double smoothstep_fade(double d, double r, double* derivative) noexcept {
    if (!(r > 0) || d >= r) {
        if (derivative) *derivative = 0;
        return 1;
    }
    const double x = d / r;
    if (derivative) *derivative = (6 * x - 6 * x * x) / r;
    return x * x * (3 - 2 * x);
}
}  // namespace detail

// The transcribed problem. Cheap to copy; every evaluation is a pure function of z.
class goal_problem {
public:
    static constexpr int k_node_size = 9;  // x, y, theta, v_f, omega, v_l, u_1, u_2, u_3
    static constexpr int k_state_size = 6;

    goal_problem(int nodes, const std::array<double, 6>& start, const std::array<double, 6>& goal,
                 const goal_cost_weights& weights, const goal_motion_bounds& bounds)
        : m_n(nodes), m_start(start), m_goal(goal), m_w(weights), m_b(bounds) {}

    int nodes() const noexcept { return m_n; }
    int variables() const noexcept { return k_node_size * m_n + 1; }
    int equalities() const noexcept { return k_state_size * (m_n - 1) + 2 * k_state_size; }
    int inequalities() const noexcept { return m_n * (12 + (m_b.use_ellipsoid ? 1 : 0)) + 2; }
    int time_index() const noexcept { return k_node_size * m_n; }
    const goal_cost_weights& weights() const noexcept { return m_w; }
    const goal_motion_bounds& bounds() const noexcept { return m_b; }
    const std::array<double, 6>& start() const noexcept { return m_start; }
    const std::array<double, 6>& goal() const noexcept { return m_goal; }

    // Kinematics f(s, u) of eq. (2) at one node (pointer to its 9 entries).
    static void dynamics(const double* q, double* f) noexcept {
        const double c = std::cos(q[2]), s = std::sin(q[2]);
        f[0] = q[3] * c - q[5] * s;
        f[1] = q[3] * s + q[5] * c;
        f[2] = q[4];
        f[3] = q[6];
        f[4] = q[7];
        f[5] = q[8];
    }

    // phi(d) psi^2 and its gradient with respect to (x, y, theta).
    double goal_angle_term(double x, double y, double theta, double* grad) const noexcept {
        const double dx = m_goal[0] - x, dy = m_goal[1] - y;
        const double d2 = dx * dx + dy * dy, d = std::sqrt(d2);
        if (grad) grad[0] = grad[1] = grad[2] = 0;
        if (d < 1e-12) return 0;
        const double c = std::cos(theta), s = std::sin(theta);
        // psi = angle from heading (c, s) to the goal direction (dx, dy)
        const double psi = std::atan2(c * dy - s * dx, c * dx + s * dy);
        double dphi = 0;
        const double phi = detail::smoothstep_fade(d, m_w.fade_radius, &dphi);
        if (grad) {
            // d psi / d(x, y) = (dy, -dx) / d^2, d psi / d theta = -1; d d / d(x, y) = -(dx, dy) / d
            const double gpx = dy / d2, gpy = -dx / d2;
            grad[0] = dphi * (-dx / d) * psi * psi + 2 * phi * psi * gpx;
            grad[1] = dphi * (-dy / d) * psi * psi + 2 * phi * psi * gpy;
            grad[2] = -2 * phi * psi;
        }
        return phi * psi * psi;
    }

    bool is_boundary_node(int k) const noexcept { return k == 0 || k == m_n - 1; }
    // true when inequality row `i` of a node's box (0..5: v_f, omega, v_l, u_1, u_2, u_3) depends on z
    bool box_row_active(int k, int i) const noexcept { return !(i < 3 && is_boundary_node(k)); }

    double node_weight(int k) const noexcept { return (k == 0 || k == m_n - 1) ? 0.5 : 1.0; }

    // Running cost l without the constant 1, at the pose and accelerations of q (9 entries).
    double running_cost(const double* q, double* grad_xyt) const noexcept {
        return m_w.forward_acceleration * q[6] * q[6] + m_w.angular_acceleration * q[7] * q[7] +
               m_w.lateral_acceleration * q[8] * q[8] + m_w.goal_angle * goal_angle_term(q[0], q[1], q[2], grad_xyt);
    }

    // Running cost of node k. At the two boundary nodes the pose is fixed by the equalities; their goal-angle term is
    // evaluated at the fixed pose (a constant), which leaves J unchanged on the feasible set and keeps the gradient
    // well defined when the goal lies exactly behind the start (psi = pi is a kink of psi^2).
    double node_cost(int k, const double* q, double* grad_xyt) const noexcept {
        if (!is_boundary_node(k)) return running_cost(q, grad_xyt);
        const std::array<double, 6>& fixed = k == 0 ? m_start : m_goal;
        if (grad_xyt) grad_xyt[0] = grad_xyt[1] = grad_xyt[2] = 0;
        return m_w.forward_acceleration * q[6] * q[6] + m_w.angular_acceleration * q[7] * q[7] +
               m_w.lateral_acceleration * q[8] * q[8] +
               m_w.goal_angle * goal_angle_term(fixed[0], fixed[1], fixed[2], nullptr);
    }

    // J(z) = T + h sum_k w_k l_k.
    double cost(const Eigen::VectorXd& z) const {
        const double T = z[time_index()], h = T / (m_n - 1);
        double sum = 0;
        for (int k = 0; k < m_n; ++k) sum += node_weight(k) * node_cost(k, z.data() + k_node_size * k, nullptr);
        return T + h * sum;
    }

    void cost_gradient(const Eigen::VectorXd& z, Eigen::VectorXd& g) const {
        g.setZero(variables());
        const double T = z[time_index()], inv = 1.0 / (m_n - 1), h = T * inv;
        double sum = 0;
        const double a[3] = {m_w.forward_acceleration, m_w.angular_acceleration, m_w.lateral_acceleration};
        for (int k = 0; k < m_n; ++k) {
            const double* q = z.data() + k_node_size * k;
            double gp[3];
            const double lk = node_cost(k, q, gp);
            const double wk = node_weight(k);
            sum += wk * lk;
            const int b = k_node_size * k;
            for (int i = 0; i < 3; ++i) g[b + i] = h * wk * m_w.goal_angle * gp[i];
            for (int i = 0; i < 3; ++i) g[b + 6 + i] = h * wk * 2 * a[i] * q[6 + i];
        }
        g[time_index()] = 1 + inv * sum;
    }

    // Equality constraints (defects, then boundary rows).
    void constraints(const Eigen::VectorXd& z, Eigen::VectorXd& c) const {
        c.resize(equalities());
        const double h = z[time_index()] / (m_n - 1);
        double f0[6], f1[6];
        dynamics(z.data(), f0);
        for (int k = 0; k + 1 < m_n; ++k) {
            const double* q0 = z.data() + k_node_size * k;
            const double* q1 = q0 + k_node_size;
            dynamics(q1, f1);
            for (int i = 0; i < 6; ++i) c[6 * k + i] = q1[i] - q0[i] - 0.5 * h * (f0[i] + f1[i]);
            for (int i = 0; i < 6; ++i) f0[i] = f1[i];
        }
        const int r = 6 * (m_n - 1);
        const double* ql = z.data() + k_node_size * (m_n - 1);
        for (int i = 0; i < 6; ++i) {
            c[r + i] = z[i] - m_start[static_cast<std::size_t>(i)];
            c[r + 6 + i] = ql[i] - m_goal[static_cast<std::size_t>(i)];
        }
    }

    // Inequalities g(z) <= 0 (order documented above).
    void inequality_values(const Eigen::VectorXd& z, Eigen::VectorXd& g) const {
        g.resize(inequalities());
        int r = 0;
        for (int k = 0; k < m_n; ++k) {
            const double* q = z.data() + k_node_size * k;
            for (int i = 0; i < 6; ++i) {
                const double lo = i < 3 ? m_b.velocity_min[static_cast<std::size_t>(i)]
                                        : m_b.acceleration_min[static_cast<std::size_t>(i - 3)];
                const double hi = i < 3 ? m_b.velocity_max[static_cast<std::size_t>(i)]
                                        : m_b.acceleration_max[static_cast<std::size_t>(i - 3)];
                // at the two boundary nodes the velocities are fixed to 0 by the equalities: their bounds are
                // evaluated at that value (constant, never active with lo <= 0 <= hi) so that no variable carries
                // both an equality and an active bound (degenerate multipliers)
                const double v = (i < 3 && is_boundary_node(k)) ? 0.0 : q[3 + i];
                g[r++] = lo - v;
                g[r++] = v - hi;
            }
            if (m_b.use_ellipsoid) g[r++] = is_boundary_node(k) ? ellipsoid(k_rest, nullptr) : ellipsoid(q, nullptr);
        }
        g[r++] = m_b.duration_min - z[time_index()];
        g[r++] = z[time_index()] - m_b.duration_max;
    }

    // Ellipsoid sum ((v_i - c_i) / r_i)^2 - 1 on (v_f, omega, v_l) and its gradient.
    double ellipsoid(const double* q, double* grad) const noexcept {
        double e = -1;
        for (int i = 0; i < 3; ++i) {
            const auto si = static_cast<std::size_t>(i);
            const double r = m_b.ellipsoid_radii[si], dv = q[3 + i] - m_b.ellipsoid_centre[si];
            e += dv * dv / (r * r);
            if (grad) grad[i] = 2 * dv / (r * r);
        }
        return e;
    }

private:
    static constexpr double k_rest[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    int m_n;
    std::array<double, 6> m_start, m_goal;
    goal_cost_weights m_w;
    goal_motion_bounds m_b;
};

}  // namespace loco::planning

#endif
