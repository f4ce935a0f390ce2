// Solver for the transcribed goal problem (planning/goal_problem.hpp): an equality-constrained SQP (Newton on
// the KKT system, exact Hessian of the Lagrangian with inertia correction) inside an augmented-Lagrangian loop for the
// inequalities (velocity, acceleration and duration bounds).
//
//   outer (augmented Lagrangian, Conn-Gould-Toint style): minimise  L_A(z) = J(z) + sum_i P(g_i(z); nu_i, rho)
//         s.t. c(z) = 0, with P(g; nu, rho) = (max(0, nu + rho g)^2 - nu^2) / (2 rho); then nu_i <- max(0, nu_i + rho g_i)
//         and rho <- 10 rho when the bound violation did not shrink by 4.
//   inner (SQP): [H + delta I, A^T; A, -eps I] [p; lambda+] = [-grad L_A; -c], H the Hessian of L_A + lambda^T c;
//         delta raised until the factorisation has the inertia (n, m, 0), so p is a descent direction of the l1 merit
//         function L_A + pi |c|_1 (pi >= 1.5 |lambda+|_inf); backtracking Armijo line search with one second-order
//         correction against the Maratos effect.
// The KKT matrix is sparse (block-banded plus the free-time column) and factorised with Eigen's SimplicialLDLT
// (natural order of a node-by-node interleaving of variables and multipliers; the pattern is built and analysed once
// per solve, the values are written in place).
//
// Converged means: |c|_inf <= constraint_tolerance, |grad_z (J + lambda^T c + mu^T g)|_inf <= stationarity_tolerance,
// max(g, 0) <= bound_tolerance, mu >= 0, max |mu_i g_i| <= bound_tolerance. Anything else is reported as a failure
// status with the residuals; the caller never receives an unconverged path as a plan.
// Define LOCO_GOAL_SOLVER_TRACE to print one line per SQP iteration to stderr.
#ifndef LOCO_PLANNING_GOAL_SOLVER_HPP
#define LOCO_PLANNING_GOAL_SOLVER_HPP

#include <loco/core/assert.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/planning/goal_problem.hpp>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

namespace loco::planning {

struct goal_solver_options {
    int max_iterations = 400;              // SQP iterations in total (over all outer iterations)
    double constraint_tolerance = 1e-8;    // |c|_inf, metres / radians / (m/s)
    double stationarity_tolerance = 1e-6;  // |grad of the Lagrangian|_inf
    double bound_tolerance = 1e-6;         // max violation of a bound and max |mu_i g_i|
    double initial_penalty = 100.0;        // rho_0 of the augmented Lagrangian
};

enum class goal_solver_status : std::uint8_t {
    converged = 0,
    max_iterations,        // iteration budget spent before the tolerances were met
    line_search_failed,    // no acceptable step along the SQP direction
    factorization_failed,  // the KKT matrix could not be factorised with the right inertia
    non_finite,            // a NaN or Inf appeared in the iterates
};

inline const char* to_string(goal_solver_status s) noexcept {
    switch (s) {
        case goal_solver_status::converged: return "converged";
        case goal_solver_status::max_iterations: return "iteration limit reached";
        case goal_solver_status::line_search_failed: return "line search failed";
        case goal_solver_status::factorization_failed: return "KKT factorisation failed";
        case goal_solver_status::non_finite: return "non-finite iterate";
    }
    return "unknown";
}

struct goal_solver_report {
    goal_solver_status status = goal_solver_status::max_iterations;
    int iterations = 0;                 // SQP iterations
    int outer_iterations = 0;           // augmented-Lagrangian multiplier updates
    int factorizations = 0;             // KKT factorisations (inertia correction and rejected steps included)
    double cost = 0;                    // J at the final iterate
    double constraint_violation = 0;    // |c|_inf
    double stationarity = 0;            // |grad L|_inf with the final multipliers
    double bound_violation = 0;         // max(max_i g_i, 0)
    double complementarity = 0;         // max_i |mu_i g_i|
    double penalty = 0;                 // final rho
    double max_regularization = 0;      // largest delta used for the inertia correction
    bool converged() const noexcept { return status == goal_solver_status::converged; }
};

struct goal_solution {
    Eigen::VectorXd z;       // decision vector (layout: goal_problem)
    Eigen::VectorXd lambda;  // multipliers of the equalities (J + lambda^T c stationary)
    Eigen::VectorXd mu;      // multipliers of the inequalities, >= 0
    goal_solver_report report;
};

namespace detail {

class goal_sqp {
public:
    goal_sqp(const goal_problem& p, const goal_solver_options& o)
        : m_p(p), m_o(o), m_n(p.variables()), m_m(p.equalities()), m_q(p.inequalities()), m_N(p.nodes()) {}

    goal_solution run(Eigen::VectorXd z) {
        goal_solution out;
        Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m_m);
        m_nu = Eigen::VectorXd::Zero(m_q);
        m_rho = m_o.initial_penalty;
        double omega = std::max(1e-2, m_o.stationarity_tolerance);
        double prev_violation = std::numeric_limits<double>::infinity();
        double merit_pi = 1.0, pi_try = 1.0, delta_last = 0, phi0 = 0, dphi = 0;
        bool inertia_needed = false;
        m_prox = 0;
        bool analysed = false;
        Eigen::VectorXd c, g, gl, ineq, step, rhs, sol, ztrial, ctrial, gtrial;
        goal_solver_report& rep = out.report;

        auto finish = [&](goal_solver_status st) {
            rep.status = st;
            out.z = z;
            out.lambda = lambda;
            m_p.inequality_values(z, ineq);
            out.mu = (m_nu + m_rho * ineq).cwiseMax(0.0);
            rep.cost = m_p.cost(z);
            m_p.constraints(z, c);
            rep.constraint_violation = c.cwiseAbs().maxCoeff();
            rep.bound_violation = std::max(0.0, ineq.maxCoeff());
            rep.complementarity = (out.mu.array() * ineq.array()).abs().maxCoeff();
            lagrangian_gradient(z, lambda, gl);
            rep.stationarity = gl.cwiseAbs().maxCoeff();
            rep.penalty = m_rho;
#ifdef LOCO_GOAL_SOLVER_TRACE
            {
                Eigen::Index im;
                gl.cwiseAbs().maxCoeff(&im);
                const int node = static_cast<int>(im) / 9;
                std::fprintf(stderr, "worst grad index %ld (node %d comp %ld) = %.3e\n", static_cast<long>(im), node,
                             static_cast<long>(im % 9), gl[im]);
                for (int k = std::max(0, node - 2); k < std::min(m_N, node + 3); ++k) {
                    const double* q = z.data() + 9 * k;
                    std::fprintf(stderr, "  node %d: %.4f %.4f %.4f | %.4f %.4f %.4f | %.4f %.4f %.4f  g:", k, q[0], q[1],
                                 q[2], q[3], q[4], q[5], q[6], q[7], q[8]);
                    for (int i = 0; i < 9; ++i) std::fprintf(stderr, " %.2e", gl[9 * k + i]);
                    std::fprintf(stderr, "\n");
                }
            }
#endif
            return out;
        };

        for (;;) {
            if (!z.allFinite()) return finish(goal_solver_status::non_finite);
            m_p.constraints(z, c);
            al_gradient(z, g);
            assemble_jacobian(z);
            // stationarity of the AL subproblem with the current multipliers
            gl = g;
            add_jacobian_transpose(lambda, gl);
            const double stat = gl.cwiseAbs().maxCoeff(), cviol = c.cwiseAbs().maxCoeff();
            if (stat <= omega && cviol <= m_o.constraint_tolerance) {
                m_p.inequality_values(z, ineq);
                const Eigen::VectorXd mu = (m_nu + m_rho * ineq).cwiseMax(0.0);
                const double viol = std::max(0.0, ineq.maxCoeff());
                const double comp = (mu.array() * ineq.array()).abs().maxCoeff();
                if (omega <= m_o.stationarity_tolerance && viol <= m_o.bound_tolerance && comp <= m_o.bound_tolerance)
                    return finish(goal_solver_status::converged);
                m_nu = mu;
                ++rep.outer_iterations;
                if (viol > 0.25 * prev_violation) m_rho = std::min(m_rho * 10, 1e9);
                prev_violation = viol;
                omega = std::max(omega * 0.1, m_o.stationarity_tolerance);
                continue;  // re-evaluate with the new multipliers
            }
            if (rep.iterations >= m_o.max_iterations) return finish(goal_solver_status::max_iterations);
            ++rep.iterations;

            // KKT solve with inertia correction and a proximal (Levenberg-Marquardt) term: delta starts at the
            // proximal weight, is raised until the inertia is right, and the proximal weight grows when the full
            // step is rejected by the merit function (a trust region in disguise), shrinks when it is accepted.
            assemble_hessian(z, lambda);
            const int ti = m_p.time_index();
            const double c1 = c.lpNorm<1>();
            double alpha = 1, delta = 0, slack = 0;
            bool accepted = false;
            Eigen::VectorXd lambda_plus;
            for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
                // when the previous step needed an inertia correction, start just below it (saves a factorisation)
                delta = std::max(m_prox, (inertia_needed && delta_last / 3 > 1e-10) ? delta_last / 3 : 0.0);
                bool ok = false;
                for (int k = 0; k < 40; ++k) {
                    build_kkt(delta);
                    if (!analysed) {
                        m_ldlt.analyzePattern(m_kkt);
                        analysed = true;
                    }
                    m_ldlt.factorize(m_kkt);
                    ++rep.factorizations;
                    if (m_ldlt.info() == Eigen::Success && inertia_ok()) {
                        ok = true;
                        break;
                    }
                    if (delta == 0)
                        delta = delta_last > 0 ? std::max(1e-12, delta_last / 3) : 1e-6;
                    else
                        delta *= 8;
                }
                if (!ok) return finish(goal_solver_status::factorization_failed);
                inertia_needed = delta > m_prox;
                if (inertia_needed) delta_last = delta;
                rep.max_regularization = std::max(rep.max_regularization, delta);
                rhs.resize(m_n + m_m);
                rhs.head(m_n) = -g;
                rhs.tail(m_m) = -c;
                kkt_solve(rhs, sol);
                if (!sol.allFinite()) return finish(goal_solver_status::non_finite);
                step = sol.head(m_n);
                lambda_plus = sol.tail(m_m);
                // penalty of this attempt; kept only when its step is accepted (a rejected, badly conditioned step
                // may come with huge multipliers that would make the merit function useless afterwards)
                pi_try = std::max(merit_pi, 1.5 * lambda_plus.cwiseAbs().maxCoeff() + 1e-3);
                phi0 = al_value(z) + pi_try * c1;
                // the regularised KKT rows give c + A p = eps lambda+, not 0
                dphi = g.dot(step) - pi_try * std::max(0.0, c1 - k_dual_reg * lambda_plus.lpNorm<1>());
                // T may change by at most half its value in one step
                alpha = std::min(1.0, 0.5 * z[ti] / std::max(std::abs(step[ti]), 1e-300));
                ztrial = z + alpha * step;
                const double phit = merit(ztrial, pi_try, ctrial);
#ifdef LOCO_GOAL_SOLVER_TRACE
                std::fprintf(stderr, "   try %d prox %.1e delta %.1e phi0 %.6e dphi %.3e phi %.6e |p| %.2e pT %.3e\n",
                             attempt, m_prox, delta, phi0, dphi, phit, step.cwiseAbs().maxCoeff(), step[ti]);
#endif
                // slack: near the solution the merit changes by round-off only (relative 1e-12)
                slack = 1e-12 * (1 + std::abs(phi0));
                if (std::isfinite(phit) && phit <= phi0 + 1e-4 * alpha * std::min(dphi, 0.0) + slack) {
                    accepted = true;
                } else if (alpha == 1) {
                    // second-order correction: p_soc with A p_soc = -c(z + p), from the same factorisation
                    rhs.head(m_n).setZero();
                    rhs.tail(m_m) = -ctrial;
                    Eigen::VectorXd soc;
                    kkt_solve(rhs, soc);
                    soc.conservativeResize(m_n);
                    Eigen::VectorXd zsoc = ztrial + soc;
                    if (zsoc[ti] > 0.5 * z[ti]) {
                        const double phis = merit(zsoc, pi_try, gtrial);
                        if (std::isfinite(phis) && phis <= phi0 + 1e-4 * std::min(dphi, 0.0) + slack) {
                            ztrial = zsoc;
                            accepted = true;
                        }
                    }
                }
                if (!accepted && attempt == 0 && alpha == 1) {
                    // Watchdog for the end game, where the merit function changes by round-off only: accept the
                    // undamped Newton step when it halves the KKT residual |grad L|_inf + |c|_inf.
                    Eigen::VectorXd gw;
                    lagrangian_gradient(ztrial, lambda_plus, gw);
                    const double kkt_new = gw.cwiseAbs().maxCoeff() + ctrial.cwiseAbs().maxCoeff();
                    if (std::isfinite(kkt_new) && kkt_new < 0.5 * (stat + cviol) && stat + cviol < 1e-2) {
                        ztrial = z + step;
                        accepted = true;
                    }
                    assemble_jacobian(z);  // lagrangian_gradient re-assembled it at the trial point
                }
                if (accepted) {
                    m_prox = m_prox > 1e-8 ? m_prox / 4 : 0.0;
                } else {
                    m_prox = std::max(m_prox * 10, 1e-3);
                    if (m_prox > 1e4) {  // beyond this the step is a gradient step of negligible length
                        m_prox = 1e4;
                        break;
                    }
                }
            }
            // Still rejected: backtrack along the last (most damped) direction.
            for (int ls = 0; ls < 40 && !accepted; ++ls) {
                alpha *= 0.5;
                ztrial = z + alpha * step;
                const double phit = merit(ztrial, pi_try, ctrial);
                if (std::isfinite(phit) && phit <= phi0 + 1e-4 * alpha * std::min(dphi, 0.0) + slack) accepted = true;
            }
            if (!accepted) {
                // At a point that already satisfies the tolerances up to round-off the merit cannot decrease: take
                // the full step only when it is tiny, else fail.
                if (step.cwiseAbs().maxCoeff() > 1e-10) return finish(goal_solver_status::line_search_failed);
                ztrial = z + step;
                alpha = 1;
            }
#ifdef LOCO_GOAL_SOLVER_TRACE
            std::fprintf(stderr, "it %3d |c| %.2e stat %.2e omega %.1e alpha %.2e delta %.1e J %.5f T %.3f rho %.0e\n",
                         rep.iterations, cviol, stat, omega, alpha, delta, m_p.cost(z), z[ti], m_rho);
#endif
            merit_pi = pi_try;
            z = ztrial;
            lambda += alpha * (lambda_plus - lambda);
        }
    }

    // Gradient of J + lambda^T c + mu^T g with mu = max(0, nu + rho g) (the AL gradient plus A^T lambda).
    void lagrangian_gradient(const Eigen::VectorXd& z, const Eigen::VectorXd& lambda, Eigen::VectorXd& gl) {
        al_gradient(z, gl);
        assemble_jacobian(z);
        add_jacobian_transpose(lambda, gl);
    }

    // For tests: the bound multipliers nu and penalty rho used by the AL terms, and the dense Hessian of
    // L_A + lambda^T c that the SQP step uses (its goal-angle part by differences of the analytic gradient).
    void set_bound_multipliers(const Eigen::VectorXd& nu, double rho) {
        m_nu = nu;
        m_rho = rho;
    }
    Eigen::MatrixXd lagrangian_hessian(const Eigen::VectorXd& z, const Eigen::VectorXd& lambda) {
        if (m_nu.size() != m_q) m_nu = Eigen::VectorXd::Zero(m_q);
        assemble_hessian(z, lambda);
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m_n, m_n);
        for (int k = 0; k < m_N; ++k)
            H.block<9, 9>(goal_problem::k_node_size * k, goal_problem::k_node_size * k) = m_blocks[static_cast<std::size_t>(k)];
        const int ti = m_p.time_index();
        H.col(ti) += m_tcol;
        H.row(ti) += m_tcol.transpose();
        H(ti, ti) = m_ttt;
        return H;
    }
    // For tests: gradient of L_A + lambda^T c.
    Eigen::VectorXd al_lagrangian_gradient(const Eigen::VectorXd& z, const Eigen::VectorXd& lambda) {
        if (m_nu.size() != m_q) m_nu = Eigen::VectorXd::Zero(m_q);
        Eigen::VectorXd g;
        lagrangian_gradient(z, lambda, g);
        return g;
    }

private:
    // eps of the (2, 2) block: makes the KKT matrix quasi-definite once H + delta I is positive definite, so that
    // the LDL^T factorisation needs no pivoting
    static constexpr double k_dual_reg = 1e-10;

    struct trip {
        int r, c;
        double v;
    };

    double bound_lo(int i) const {
        const auto& b = m_p.bounds();
        return i < 3 ? b.velocity_min[static_cast<std::size_t>(i)] : b.acceleration_min[static_cast<std::size_t>(i - 3)];
    }
    double bound_hi(int i) const {
        const auto& b = m_p.bounds();
        return i < 3 ? b.velocity_max[static_cast<std::size_t>(i)] : b.acceleration_max[static_cast<std::size_t>(i - 3)];
    }
    int per_node_ineq() const { return 12 + (m_p.bounds().use_ellipsoid ? 1 : 0); }

    static double penalty(double gi, double nu, double rho) {
        const double m = std::max(0.0, nu + rho * gi);
        return (m * m - nu * nu) / (2 * rho);
    }

    double al_value(const Eigen::VectorXd& z) {
        m_p.inequality_values(z, m_gtmp);
        double v = m_p.cost(z);
        for (int i = 0; i < m_q; ++i) v += penalty(m_gtmp[i], m_nu[i], m_rho);
        return v;
    }
    double merit(const Eigen::VectorXd& z, double pi, Eigen::VectorXd& c) {
        m_p.constraints(z, c);
        return al_value(z) + pi * c.lpNorm<1>();
    }

    void al_gradient(const Eigen::VectorXd& z, Eigen::VectorXd& g) {
        m_p.cost_gradient(z, g);
        m_p.inequality_values(z, m_gtmp);
        const int pn = per_node_ineq();
        for (int k = 0; k < m_N; ++k) {
            const int r = pn * k, b = goal_problem::k_node_size * k;
            for (int i = 0; i < 6; ++i) {
                if (!m_p.box_row_active(k, i)) continue;
                const double mlo = std::max(0.0, m_nu[r + 2 * i] + m_rho * m_gtmp[r + 2 * i]);
                const double mhi = std::max(0.0, m_nu[r + 2 * i + 1] + m_rho * m_gtmp[r + 2 * i + 1]);
                g[b + 3 + i] += mhi - mlo;
            }
            if (pn == 13 && !m_p.is_boundary_node(k)) {
                const double me = std::max(0.0, m_nu[r + 12] + m_rho * m_gtmp[r + 12]);
                if (me > 0) {
                    double ge[3];
                    m_p.ellipsoid(z.data() + b, ge);
                    for (int i = 0; i < 3; ++i) g[b + 3 + i] += me * ge[i];
                }
            }
        }
        const int ti = m_p.time_index();
        const double mlo = std::max(0.0, m_nu[m_q - 2] + m_rho * m_gtmp[m_q - 2]);
        const double mhi = std::max(0.0, m_nu[m_q - 1] + m_rho * m_gtmp[m_q - 1]);
        g[ti] += mhi - mlo;
    }

    // Jacobian of c as triplets (row, column, value), fixed pattern.
    void assemble_jacobian(const Eigen::VectorXd& z) {
        m_jac.clear();
        const int ti = m_p.time_index();
        const double inv = 1.0 / (m_N - 1), h = z[ti] * inv;
        for (int k = 0; k + 1 < m_N; ++k) {
            double fsum[6];
            for (int side = 0; side < 2; ++side) {
                const int node = k + side;
                const double* q = z.data() + goal_problem::k_node_size * node;
                const int col = goal_problem::k_node_size * node;
                const double cs = std::cos(q[2]), sn = std::sin(q[2]);
                // the structural non-zeros of d c_k / d q: (row, column, d f_row / d q_column)
                const double sign = side == 0 ? -1.0 : 1.0, hh = -0.5 * h;
                const trip entries[16] = {
                    {0, 0, sign},
                    {0, 2, hh * (-q[3] * sn - q[5] * cs)},
                    {0, 3, hh * cs},
                    {0, 5, hh * -sn},
                    {1, 1, sign},
                    {1, 2, hh * (q[3] * cs - q[5] * sn)},
                    {1, 3, hh * sn},
                    {1, 5, hh * cs},
                    {2, 2, sign},
                    {2, 4, hh},
                    {3, 3, sign},
                    {3, 6, hh},
                    {4, 4, sign},
                    {4, 7, hh},
                    {5, 5, sign},
                    {5, 8, hh},
                };
                for (const trip& e : entries) m_jac.push_back({6 * k + e.r, col + e.c, e.v});
                double f[6];
                goal_problem::dynamics(q, f);
                for (int i = 0; i < 6; ++i) fsum[i] = (side == 0 ? 0 : fsum[i]) + f[i];
            }
            for (int i = 0; i < 6; ++i) m_jac.push_back({6 * k + i, ti, -0.5 * inv * fsum[i]});
        }
        const int r = 6 * (m_N - 1), last = goal_problem::k_node_size * (m_N - 1);
        for (int i = 0; i < 6; ++i) {
            m_jac.push_back({r + i, i, 1.0});
            m_jac.push_back({r + 6 + i, last + i, 1.0});
        }
    }

    void add_jacobian_transpose(const Eigen::VectorXd& y, Eigen::VectorXd& out) const {
        for (const trip& t : m_jac) out[t.c] += t.v * y[t.r];
    }

    // Hessian of L_A + lambda^T c: per-node 9x9 blocks, the T column and the (T, T) entry.
    void assemble_hessian(const Eigen::VectorXd& z, const Eigen::VectorXd& lambda) {
        const int ti = m_p.time_index();
        const double inv = 1.0 / (m_N - 1), T = z[ti], h = T * inv;
        const auto& w = m_p.weights();
        const double a[3] = {w.forward_acceleration, w.angular_acceleration, w.lateral_acceleration};
        m_blocks.assign(static_cast<std::size_t>(m_N), Eigen::Matrix<double, 9, 9>::Zero());
        m_tcol.setZero(m_n);
        m_ttt = 0;
        m_p.inequality_values(z, m_gtmp);
        const int pn = per_node_ineq();
        for (int k = 0; k < m_N; ++k) {
            auto& H = m_blocks[static_cast<std::size_t>(k)];
            const double* q = z.data() + goal_problem::k_node_size * k;
            const int b = goal_problem::k_node_size * k;
            const double wk = m_p.node_weight(k);
            // cost: acceleration terms
            for (int i = 0; i < 3; ++i) {
                H(6 + i, 6 + i) += 2 * a[i] * h * wk;
                m_tcol[b + 6 + i] += 2 * a[i] * q[6 + i] * wk * inv;
            }
            // cost: goal-angle term, Hessian by central differences of its analytic gradient
            double gp[3];
            m_p.node_cost(k, q, gp);
            for (int i = 0; i < 3; ++i) m_tcol[b + i] += wk * w.goal_angle * gp[i] * inv;
            if (w.goal_angle != 0 && !m_p.is_boundary_node(k)) {
                const double e = 1e-6;
                Eigen::Matrix3d Hq;
                for (int j = 0; j < 3; ++j) {
                    double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]}, gpp[3], gpm[3];
                    qp[j] += e;
                    qm[j] -= e;
                    m_p.goal_angle_term(qp[0], qp[1], qp[2], gpp);
                    m_p.goal_angle_term(qm[0], qm[1], qm[2], gpm);
                    for (int i = 0; i < 3; ++i) Hq(i, j) = (gpp[i] - gpm[i]) / (2 * e);
                }
                H.block<3, 3>(0, 0) += h * wk * w.goal_angle * 0.5 * (Hq + Hq.transpose());
            }
            // constraints: node multiplier mu_k = lambda_{k-1} + lambda_k on -(h/2) f(s_k, u_k)
            double mu[6] = {0, 0, 0, 0, 0, 0};
            for (int i = 0; i < 6; ++i) {
                if (k >= 1) mu[i] += lambda[6 * (k - 1) + i];
                if (k + 1 < m_N) mu[i] += lambda[6 * k + i];
            }
            const double cs = std::cos(q[2]), sn = std::sin(q[2]);
            const double f1 = q[3] * cs - q[5] * sn, f2 = q[3] * sn + q[5] * cs;
            const double coef = -0.5 * h;
            H(2, 2) += coef * (-(mu[0] * f1 + mu[1] * f2));
            H(2, 3) += coef * (-mu[0] * sn + mu[1] * cs);
            H(2, 5) += coef * (-mu[0] * cs - mu[1] * sn);
            H(3, 2) = H(2, 3);
            H(5, 2) = H(2, 5);
            const double ct = -0.5 * inv;
            m_tcol[b + 2] += ct * (mu[0] * (-q[3] * sn - q[5] * cs) + mu[1] * (q[3] * cs - q[5] * sn));
            m_tcol[b + 3] += ct * (mu[0] * cs + mu[1] * sn);
            m_tcol[b + 4] += ct * mu[2];
            m_tcol[b + 5] += ct * (-mu[0] * sn + mu[1] * cs);
            for (int i = 0; i < 3; ++i) m_tcol[b + 6 + i] += ct * mu[3 + i];
            // augmented-Lagrangian terms of the bounds
            const int r = pn * k;
            for (int i = 0; i < 6; ++i) {
                if (!m_p.box_row_active(k, i)) continue;
                if (m_nu[r + 2 * i] + m_rho * m_gtmp[r + 2 * i] > 0) H(3 + i, 3 + i) += m_rho;
                if (m_nu[r + 2 * i + 1] + m_rho * m_gtmp[r + 2 * i + 1] > 0) H(3 + i, 3 + i) += m_rho;
            }
            if (pn == 13 && !m_p.is_boundary_node(k)) {
                const double me = m_nu[r + 12] + m_rho * m_gtmp[r + 12];
                if (me > 0) {
                    double ge[3];
                    m_p.ellipsoid(q, ge);
                    const auto& bd = m_p.bounds();
                    for (int i = 0; i < 3; ++i) {
                        for (int j = 0; j < 3; ++j) H(3 + i, 3 + j) += m_rho * ge[i] * ge[j];
                        const double rr = bd.ellipsoid_radii[static_cast<std::size_t>(i)];
                        H(3 + i, 3 + i) += me * 2 / (rr * rr);
                    }
                }
            }
        }
        if (m_nu[m_q - 2] + m_rho * m_gtmp[m_q - 2] > 0) m_ttt += m_rho;
        if (m_nu[m_q - 1] + m_rho * m_gtmp[m_q - 1] > 0) m_ttt += m_rho;
    }

    // KKT position of unknown i (variables 0..n-1, then multipliers n..n+m-1): node by node, each node's 9
    // variables followed by the multipliers of the rows that couple it to the next node (start rows after node 0,
    // defect k after node k, goal rows after node N-1), T last. With this order the matrix is banded plus one dense
    // row and column, and the natural-order LDL^T has little fill-in.
    void build_order() {
        m_pos.assign(static_cast<std::size_t>(m_n + m_m), 0);
        int at = 0;
        const int start_rows = 6 * (m_N - 1), goal_rows = start_rows + 6;
        for (int k = 0; k < m_N; ++k) {
            for (int i = 0; i < 9; ++i) m_pos[static_cast<std::size_t>(9 * k + i)] = at++;
            if (k == 0)
                for (int i = 0; i < 6; ++i) m_pos[static_cast<std::size_t>(m_n + start_rows + i)] = at++;
            if (k + 1 < m_N)
                for (int i = 0; i < 6; ++i) m_pos[static_cast<std::size_t>(m_n + 6 * k + i)] = at++;
            else
                for (int i = 0; i < 6; ++i) m_pos[static_cast<std::size_t>(m_n + goal_rows + i)] = at++;
        }
        m_pos[static_cast<std::size_t>(m_p.time_index())] = at++;
        LOCO_ASSERT(at == m_n + m_m, "goal_sqp: KKT ordering must cover every unknown");
    }

    // Appends entry (r, c) of the KKT matrix (unpermuted indices) in the upper triangle of the permuted matrix.
    void put(int r, int c, double v) {
        int pr = m_pos[static_cast<std::size_t>(r)], pc = m_pos[static_cast<std::size_t>(c)];
        if (pr > pc) std::swap(pr, pc);
        if (m_slots.empty()) m_trip.emplace_back(pr, pc, v);
        else m_kkt.valuePtr()[m_slots[m_next++]] = v;
    }

    // Fills the KKT matrix. The first call builds the pattern (every entry that may be non-zero, in a fixed order)
    // and records where each entry lands in the compressed storage; later calls write the values in place.
    void build_kkt(double delta) {
        if (m_pos.empty()) build_order();
        m_next = 0;
        m_trip.clear();
        const int ti = m_p.time_index();
        for (int k = 0; k < m_N; ++k) {
            const auto& H = m_blocks[static_cast<std::size_t>(k)];
            const int b = goal_problem::k_node_size * k;
            // structural non-zeros of a node block (upper triangle): the goal-angle block on (x, y, theta), the
            // constraint curvature (theta, v_f) and (theta, v_l), the ellipsoid block on (v_f, omega, v_l), the diagonal
            static constexpr int k_pairs[17][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}, {2, 3}, {2, 5}, {3, 3},
                                                   {3, 4}, {3, 5}, {4, 4}, {4, 5}, {5, 5}, {6, 6}, {7, 7}, {8, 8}};
            for (const auto& ij : k_pairs) put(b + ij[0], b + ij[1], H(ij[0], ij[1]) + (ij[0] == ij[1] ? delta : 0.0));
        }
        for (int j = 0; j < ti; ++j) put(j, ti, m_tcol[j]);
        put(ti, ti, m_ttt + delta);
        for (const trip& t : m_jac) put(t.c, m_n + t.r, t.v);
        for (int r = 0; r < m_m; ++r) put(m_n + r, m_n + r, -k_dual_reg);
        if (m_slots.empty()) {
            m_kkt.resize(m_n + m_m, m_n + m_m);
            m_kkt.setFromTriplets(m_trip.begin(), m_trip.end());
            m_kkt.makeCompressed();
            m_slots.resize(m_trip.size());
            for (std::size_t i = 0; i < m_trip.size(); ++i)
                m_slots[i] = &m_kkt.coeffRef(m_trip[i].row(), m_trip[i].col()) - m_kkt.valuePtr();
        }
    }

    // Solves the factorised KKT system for an unpermuted right-hand side.
    void kkt_solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& out) {
        m_perm_rhs.resize(rhs.size());
        for (Eigen::Index i = 0; i < rhs.size(); ++i) m_perm_rhs[m_pos[static_cast<std::size_t>(i)]] = rhs[i];
        m_perm_sol = m_ldlt.solve(m_perm_rhs);
        out.resize(rhs.size());
        for (Eigen::Index i = 0; i < rhs.size(); ++i) out[i] = m_perm_sol[m_pos[static_cast<std::size_t>(i)]];
    }

    bool inertia_ok() const {
        const Eigen::VectorXd& d = m_ldlt.vectorD();
        int pos = 0, neg = 0;
        for (Eigen::Index i = 0; i < d.size(); ++i) {
            if (d[i] > 0) ++pos;
            else if (d[i] < 0) ++neg;
        }
        return pos == m_n && neg == m_m;
    }

    const goal_problem& m_p;
    goal_solver_options m_o;
    int m_n, m_m, m_q, m_N;
    Eigen::VectorXd m_nu, m_gtmp, m_tcol;
    double m_rho = 100, m_ttt = 0, m_prox = 0;
    std::vector<trip> m_jac;
    std::vector<Eigen::Matrix<double, 9, 9>> m_blocks;
    std::vector<Eigen::Triplet<double>> m_trip;
    Eigen::SparseMatrix<double> m_kkt;
    std::vector<int> m_pos;             // KKT ordering (build_order)
    std::vector<std::ptrdiff_t> m_slots;  // storage offset of each put() entry, in call order
    std::size_t m_next = 0;
    Eigen::VectorXd m_perm_rhs, m_perm_sol;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> m_ldlt;
};

}  // namespace detail

// Solves the transcribed problem from the initial guess z0 (size problem.variables()).
inline goal_solution solve_goal_problem(const goal_problem& problem, const Eigen::VectorXd& z0,
                                        const goal_solver_options& options = {}) {
    detail::goal_sqp sqp(problem, options);
    return sqp.run(z0);
}

}  // namespace loco::planning

#endif
