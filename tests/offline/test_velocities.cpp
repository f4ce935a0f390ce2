// offline/velocities: DESIGN.md 3 on analytic shoulder paths with known (v_f, omega, v_l), closed form of eq. (2),
// with periodic sway, surge and heading wobble added (all periodic over the cycle, as in real walking).
#include <loco/offline/velocities.hpp>
#include <loco/core/rng.hpp>

#include "support/test_support.hpp"

#include <cmath>
#include <vector>

namespace {

struct truth {
    double vf, omega, vl;
};

// Shoulders of a walker following eq. (2) with constant velocities from pose (x0, y0, th0), sampled n times over
// [0, T], plus a lateral sway (amplitude sway m, one oscillation per cycle), a surge (2 per cycle) and a heading
// wobble (rad), all periodic over the cycle.
template <class Scalar>
void make_path(const truth& g, double T, int n, double sway, double wobble, double th0, std::vector<Scalar>& times,
               std::vector<typename loco::scalar_traits<Scalar>::vec3>& left,
               std::vector<typename loco::scalar_traits<Scalar>::vec3>& right) {
    times.clear();
    left.clear();
    right.clear();
    const double x0 = 3.0, y0 = -2.0, half_width = 0.18, two_pi = 2 * M_PI;
    for (int i = 0; i < n; ++i) {
        const double t = T * i / (n - 1);
        const double th = th0 + g.omega * t;
        double x, y;
        if (std::abs(g.omega) < 1e-12) {
            x = x0 + (g.vf * std::cos(th0) - g.vl * std::sin(th0)) * t;
            y = y0 + (g.vf * std::sin(th0) + g.vl * std::cos(th0)) * t;
        } else {
            x = x0 + (g.vf * (std::sin(th) - std::sin(th0)) + g.vl * (std::cos(th) - std::cos(th0))) / g.omega;
            y = y0 + (-g.vf * (std::cos(th) - std::cos(th0)) + g.vl * (std::sin(th) - std::sin(th0))) / g.omega;
        }
        const double ph = two_pi * t / T;
        const double lat = sway * std::sin(ph + 0.3), surge = 0.01 * std::sin(2 * ph);
        x += -lat * std::sin(th) + surge * std::cos(th);
        y += lat * std::cos(th) + surge * std::sin(th);
        const double hd = th + wobble * std::sin(ph + 1.1);
        const double lx = -std::sin(hd) * half_width, ly = std::cos(hd) * half_width;  // to the left of the heading
        times.push_back(static_cast<Scalar>(t));
        left.emplace_back(static_cast<Scalar>(x + lx), static_cast<Scalar>(y + ly), Scalar(1.4));
        right.emplace_back(static_cast<Scalar>(x - lx), static_cast<Scalar>(y - ly), Scalar(1.41));
    }
}

}  // namespace

TEST_CASE_TEMPLATE("shoulder heading: forward = up x (right - left)", Scalar, float, double) {
    using vec3 = typename loco::scalar_traits<Scalar>::vec3;
    // Facing +x: left shoulder at +y.
    CHECK(loco::offline::shoulder_heading<Scalar>(vec3(0, 1, 0), vec3(0, -1, 0)) == doctest::Approx(0.0));
    // Facing +y: left shoulder at -x.
    CHECK(loco::offline::shoulder_heading<Scalar>(vec3(-1, 0, 0), vec3(1, 0, 0)) == doctest::Approx(M_PI / 2));
}

TEST_CASE_TEMPLATE("exact line and arc paths give back the generating velocities", Scalar, float, double) {
    const truth cases[] = {
        {1.3, 0.0, 0.0},   {0.9, 0.0, 0.35},  {1.0, 0.0, -0.4},  {0.0, 0.0, 0.5},   {-1.0, 0.0, 0.0},
        {1.0, 0.7, 0.0},   {1.0, -0.5, 0.0},  {0.5, 1.0, 0.0},   {1.2, 0.4, 0.2},   {1.0, -0.33, 0.0},
        {-0.8, 0.4, 0.0},
    };
    for (const truth& g : cases) {
        for (double th0 : {0.0, 2.0, -2.9}) {
            std::vector<Scalar> t;
            std::vector<typename loco::scalar_traits<Scalar>::vec3> l, r;
            make_path<Scalar>(g, 1.1, 67, 0.0, 0.0, th0, t, l, r);
            const auto res = loco::offline::measure_cycle_velocities<Scalar>(t, l, r);
            REQUIRE(res.ok());
            const double v = std::hypot(g.vf, g.vl);
            INFO("vf " << g.vf << " omega " << g.omega << " vl " << g.vl << " th0 " << th0);
            CHECK(res->period == doctest::Approx(1.1).epsilon(1e-5));
            CHECK(res->v == doctest::Approx(v).epsilon(1e-3));
            CHECK(res->omega == doctest::Approx(g.omega).epsilon(1e-3));
            CHECK(std::abs(res->v_lateral - g.vl) < 2e-3);
            CHECK(std::abs(res->v_forward - g.vf) < 2e-3);
            CHECK(res->backward == (g.vf < 0));
            CHECK(res->pattern == (std::abs(g.omega) > 0 ? loco::offline::path_pattern::arc : loco::offline::path_pattern::line));
            if (res->pattern == loco::offline::path_pattern::arc)
                CHECK(res->radius == doctest::Approx(v / std::abs(g.omega)).epsilon(1e-3));
        }
    }
}

TEST_CASE_TEMPLATE("periodic sway and heading wobble do not bias the velocities", Scalar, float, double) {
    // A 4 cm sway over a 1.4 m stride would tilt a plain least-squares line by ~2.5 degrees (v_l off by 0.06 m/s).
    const truth cases[] = {{1.3, 0.0, 0.0}, {1.0, 0.0, 0.4}, {1.1, 0.6, 0.0}, {0.9, -0.45, 0.0}, {0.8, 0.3, -0.3}};
    for (const truth& g : cases) {
        std::vector<Scalar> t;
        std::vector<typename loco::scalar_traits<Scalar>::vec3> l, r;
        make_path<Scalar>(g, 1.05, 64, 0.04, 0.12, 0.7, t, l, r);
        const auto res = loco::offline::measure_cycle_velocities<Scalar>(t, l, r);
        REQUIRE(res.ok());
        INFO("vf " << g.vf << " omega " << g.omega << " vl " << g.vl);
        const double v = std::hypot(g.vf, g.vl);
        CHECK(res->v == doctest::Approx(v).epsilon(0.02));
        CHECK(res->omega == doctest::Approx(g.omega).epsilon(1e-3));
        // J0(0.12) = 0.9964: the circular average of a wobbling angle shrinks the lateral part a little.
        CHECK(std::abs(res->v_lateral - g.vl) < 0.02);
        CHECK(std::abs(res->v_forward - g.vf) < 0.02);
        CHECK(res->heading_wobble == doctest::Approx(0.24).epsilon(0.05));
    }
}

TEST_CASE_TEMPLATE("turning on the spot and standing give v near 0", Scalar, float, double) {
    for (const truth g : {truth{0, 1.2, 0}, truth{0, -0.9, 0}, truth{0, 0, 0}}) {
        std::vector<Scalar> t;
        std::vector<typename loco::scalar_traits<Scalar>::vec3> l, r;
        make_path<Scalar>(g, 1.0, 61, 0.03, 0.1, -1.0, t, l, r);
        const auto res = loco::offline::measure_cycle_velocities<Scalar>(t, l, r);
        REQUIRE(res.ok());
        CHECK(res->v < 0.02);
        CHECK(std::abs(res->v_lateral) < 0.02);
        CHECK(res->omega == doctest::Approx(g.omega).epsilon(1e-3));
    }
}

TEST_CASE("non-uniform samples (sub-frame start and end) are weighted correctly") {
    std::vector<double> t;
    std::vector<Eigen::Vector3d> l, r;
    make_path<double>(truth{1.2, 0.5, 0.1}, 1.0, 200, 0.03, 0.05, 0.0, t, l, r);
    // Keep every 7th sample plus the exact ends: irregular spacing at both ends.
    std::vector<double> t2;
    std::vector<Eigen::Vector3d> l2, r2;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (i == 0 || i + 1 == t.size() || i % 7 == 3) {
            t2.push_back(t[i]);
            l2.push_back(l[i]);
            r2.push_back(r[i]);
        }
    const auto res = loco::offline::measure_cycle_velocities<double>(t2, l2, r2);
    REQUIRE(res.ok());
    CHECK(res->v == doctest::Approx(std::hypot(1.2, 0.1)).epsilon(0.02));
    CHECK(res->v_lateral == doctest::Approx(0.1).epsilon(0.05));
    CHECK(res->omega == doctest::Approx(0.5).epsilon(1e-6));
}

TEST_CASE("bad input is rejected with the clip's name") {
    std::vector<double> t{0.0, 0.5};
    std::vector<Eigen::Vector3d> l(2, Eigen::Vector3d::Zero()), r(2, Eigen::Vector3d::Zero());
    auto res = loco::offline::measure_cycle_velocities<double>(t, l, r, {}, "walk.bvh");
    REQUIRE(!res.ok());
    CHECK(res.err().to_string().find("walk.bvh") != std::string::npos);
    t = {0.0, 0.5, 0.4};
    l.resize(3, Eigen::Vector3d::Zero());
    r.resize(3, Eigen::Vector3d::Zero());
    res = loco::offline::measure_cycle_velocities<double>(t, l, r);
    CHECK(!res.ok());
    t = {0.0, 0.5, 1.0};
    l[1].x() = std::nan("");
    res = loco::offline::measure_cycle_velocities<double>(t, l, r);
    CHECK(!res.ok());
}

// The hand-written least-squares solver (Householder QR with column pivoting) against the normal equations solved
// in long double by Gauss-Jordan elimination with partial pivoting (independent code), and its rank test.
TEST_CASE_TEMPLATE("least_squares matches the normal equations; rank deficiency is refused", Scalar, float, double) {
    using matx = typename loco::scalar_traits<Scalar>::matx;
    loco::splitmix64 rng(loco_test::logged_seed(0x1ea57u, "least_squares"));
    const double tol = std::is_same<Scalar, float>::value ? 2e-4 : 1e-10;
    for (int trial = 0; trial < 50; ++trial) {
        const int n = 5 + static_cast<int>(rng.next() % 60), m = 1 + static_cast<int>(rng.next() % 5) + (n > 12 ? 6 : 0);
        const int r = 1 + static_cast<int>(rng.next() % 3);
        matx A(n, m), B(n, r);
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < m; ++j) A(i, j) = static_cast<Scalar>(rng.uniform(-1.0, 1.0));
            for (int j = 0; j < r; ++j) B(i, j) = static_cast<Scalar>(rng.uniform(-3.0, 3.0));
        }
        // Reference: (A^T A) x = A^T b in long double.
        std::vector<std::vector<long double>> N(static_cast<std::size_t>(m),
                                                std::vector<long double>(static_cast<std::size_t>(m + r), 0.0L));
        for (int a = 0; a < m; ++a) {
            for (int i = 0; i < n; ++i) {
                for (int b = 0; b < m; ++b) N[size_t(a)][size_t(b)] += (long double)A(i, a) * (long double)A(i, b);
                for (int c = 0; c < r; ++c) N[size_t(a)][size_t(m + c)] += (long double)A(i, a) * (long double)B(i, c);
            }
        }
        for (int k = 0; k < m; ++k) {
            int p = k;
            for (int i = k + 1; i < m; ++i)
                if (std::fabs(N[size_t(i)][size_t(k)]) > std::fabs(N[size_t(p)][size_t(k)])) p = i;
            std::swap(N[size_t(k)], N[size_t(p)]);
            for (int i = 0; i < m; ++i) {
                if (i == k) continue;
                const long double f = N[size_t(i)][size_t(k)] / N[size_t(k)][size_t(k)];
                for (int j = k; j < m + r; ++j) N[size_t(i)][size_t(j)] -= f * N[size_t(k)][size_t(j)];
            }
        }
        matx QR = A, Bw = B, X;
        REQUIRE(loco::offline::detail::least_squares<Scalar>(QR, Bw, X));
        REQUIRE(X.rows() == m);
        REQUIRE(X.cols() == r);
        for (int j = 0; j < m; ++j)
            for (int c = 0; c < r; ++c) {
                const long double ref = N[size_t(j)][size_t(m + c)] / N[size_t(j)][size_t(j)];
                CHECK(std::abs(static_cast<double>(X(j, c)) - static_cast<double>(ref)) < tol * (1 + std::fabs((double)ref)));
            }
        // A duplicated column (and an all-zero column) make A rank deficient: refused, X untouched.
        if (m >= 2) {
            matx D = A, Bd = B, Xd(1, 1);
            Xd(0, 0) = Scalar(7);
            D.col(m - 1) = D.col(0) * Scalar(2);
            CHECK_FALSE(loco::offline::detail::least_squares<Scalar>(D, Bd, Xd));
            CHECK(Xd(0, 0) == Scalar(7));
            matx Z = A, Bz = B;
            Z.col(0).setZero();
            CHECK_FALSE(loco::offline::detail::least_squares<Scalar>(Z, Bz, Xd));
        }
    }
    // Fewer equations than unknowns: refused.
    matx A = matx::Ones(2, 3), B = matx::Ones(2, 1), X;
    CHECK_FALSE(loco::offline::detail::least_squares<Scalar>(A, B, X));
}
