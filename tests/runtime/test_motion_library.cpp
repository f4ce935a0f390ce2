#include <loco/runtime/motion_library.hpp>
#include <loco/runtime/root_motion.hpp>

#include "runtime/analytic_library.hpp"
#include "support/test_support.hpp"

#include <cmath>

TEST_CASE_TEMPLATE("motion_library: create derives padded tables equal to the data", Scalar, float, double) {
    loco_test::analytic_options opt;
    opt.joint_channels = 13;
    opt.harmonics = 4;
    opt.seed = loco_test::logged_seed(7, "library");
    opt.with_trend = true;
    const auto lib = loco_test::analytic_library<Scalar>(opt);
    CHECK(lib.sample_count() == 27);
    CHECK(lib.channel_count() == 19);
    CHECK(lib.dof_count() == 19);
    CHECK(lib.rows() == 9);
    CHECK(lib.stride() == 24);
    CHECK(lib.validate().ok());
    const auto& d = lib.data();
    for (std::size_t s = 0; s < lib.sample_count(); ++s) {
        CHECK(lib.periods()[s] == d.samples[s].period);
        for (std::size_t r = 0; r < lib.rows(); ++r) {
            for (std::size_t j = 0; j < lib.channel_count(); ++j)
                REQUIRE(lib.coefficients(s)[r * lib.stride() + j] == d.coefficients[(s * lib.rows() + r) * 19 + j]);
            for (std::size_t j = lib.channel_count(); j < lib.stride(); ++j) REQUIRE(lib.coefficients(s)[r * lib.stride() + j] == 0);
        }
    }
    REQUIRE(lib.drifting_channels().size() == 1);
    CHECK(lib.drifting_channels()[0] == 6);
    REQUIRE(lib.joint_dof_map().size() == 13);
    CHECK(lib.joint_dof_map()[0] == 6);
}

TEST_CASE("motion_library: validate names the problem") {
    loco_test::analytic_options opt;
    opt.joint_channels = 4;
    opt.harmonics = 2;
    auto base = loco_test::analytic_library_data<double>(opt);
    {
        auto d = base;
        d.coefficients.pop_back();
        auto r = loco::motion_library<double>::create(d);
        REQUIRE(!r.ok());
        CHECK(r.err().message.find("coefficients") != std::string::npos);
    }
    {
        auto d = base;
        d.samples[3].period = 0;
        auto r = loco::motion_library<double>::create(d);
        REQUIRE(!r.ok());
        CHECK(r.err().message.find("sample 3") != std::string::npos);
    }
    {
        auto d = base;
        d.channels[7].skeleton_dof = 6;  // same as channel 6
        auto r = loco::motion_library<double>::create(d);
        REQUIRE(!r.ok());
        CHECK(r.err().message.find("used twice") != std::string::npos);
    }
    {
        auto d = base;
        d.samples[0].backward = true;
        CHECK(!loco::motion_library<double>::validate(d).ok());
    }
    {
        auto d = base;
        d.trends[2] = std::nan("");
        CHECK(!loco::motion_library<double>::validate(d).ok());
    }
    {
        auto d = base;
        d.samples[1].contacts[0].push_back({0.5, 1.0});
        CHECK(!loco::motion_library<double>::validate(d).ok());
    }
}

TEST_CASE("phase_interval::contains handles wrapping intervals") {
    loco::phase_interval<double> a{0.2, 0.6}, b{0.8, 0.3};
    CHECK(a.contains(0.2));
    CHECK(!a.contains(0.6));
    CHECK(b.contains(0.9));
    CHECK(b.contains(0.1));
    CHECK(!b.contains(0.5));
}

TEST_CASE_TEMPLATE("root_motion: closed-form arc matches fine numerical integration of eq. (2)", Scalar, float, double) {
    loco::splitmix64 rng(loco_test::logged_seed(11, "arc"));
    for (int trial = 0; trial < 50; ++trial) {
        const double vf = rng.uniform(-1.0, 2.0), om = trial % 5 == 0 ? 0.0 : rng.uniform(-2.0, 2.0), vl = rng.uniform(-0.5, 0.5);
        const double dt = rng.uniform(0.001, 2.0), th0 = rng.uniform(-3.0, 3.0);
        loco::ground_pose<Scalar> p{Scalar(0.5), Scalar(-0.25), static_cast<Scalar>(th0)};
        const auto q = loco::integrate_ground<Scalar>(p, static_cast<Scalar>(vf), static_cast<Scalar>(om), static_cast<Scalar>(vl),
                                                      static_cast<Scalar>(dt));
        // Reference: RK4-free exact integral by the explicit formula with omega != 0, or the line.
        double x = 0.5, y = -0.25;
        const int n = 20000;
        for (int i = 0; i < n; ++i) {  // midpoint rule on the exact theta(t)
            const double th = th0 + om * dt * (i + 0.5) / n;
            x += dt / n * (vf * std::cos(th) - vl * std::sin(th));
            y += dt / n * (vf * std::sin(th) + vl * std::cos(th));
        }
        const double tol = sizeof(Scalar) == 4 ? 2e-5 : 1e-7;
        CHECK(std::abs(static_cast<double>(q.x) - x) < tol);
        CHECK(std::abs(static_cast<double>(q.y) - y) < tol);
        CHECK(std::abs(loco::angle_difference(static_cast<double>(q.theta), th0 + om * dt)) < tol);
    }
}

TEST_CASE_TEMPLATE("root_motion: compose_root and residual_from_root are inverse", Scalar, float, double) {
    using T = loco::scalar_traits<Scalar>;
    loco::splitmix64 rng(loco_test::logged_seed(12, "residual"));
    const auto base = loco::euler_zyx<Scalar>(Scalar(0.3), Scalar(-0.2), T::half_pi);  // e.g. a Y-up file
    for (int trial = 0; trial < 50; ++trial) {
        loco::ground_pose<Scalar> g{rng.uniform<Scalar>(-5, 5), rng.uniform<Scalar>(-5, 5), rng.uniform<Scalar>(-3, 3)};
        Scalar res[6];
        for (int k = 0; k < 6; ++k) res[k] = static_cast<Scalar>(k == 2 ? rng.uniform(0.8, 1.0) : rng.uniform(-1.0, 1.0) * (k < 2 ? 0.1 : 1.0));
        const auto root = loco::compose_root<Scalar>(g, res, base);
        const auto back = loco::residual_from_root<Scalar>(g, root.position, root.rotation, base);
        const Scalar tol = sizeof(Scalar) == 4 ? Scalar(2e-5) : Scalar(1e-12);
        for (int k = 0; k < 6; ++k) CHECK(std::abs(back[static_cast<std::size_t>(k)] - res[k]) < tol);
        // The position follows the moving frame: forward residual along the heading.
        CHECK(std::abs(root.position.z() - res[2]) < tol);
    }
}

TEST_CASE_TEMPLATE("root_motion: ordered Euler angles round-trip for all six orders", Scalar, float, double) {
    loco::splitmix64 rng(loco_test::logged_seed(13, "euler"));
    const char* orders[6] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
    for (const char* o : orders) {
        for (int trial = 0; trial < 30; ++trial) {
            const std::array<Scalar, 3> a{{rng.uniform<Scalar>(-3, 3), static_cast<Scalar>(rng.uniform(-1.4, 1.4)), rng.uniform<Scalar>(-3, 3)}};
            const auto q = loco::euler_ordered<Scalar>(o, a);
            const auto b = loco::to_euler_ordered<Scalar>(o, q.toRotationMatrix());
            const auto q2 = loco::euler_ordered<Scalar>(o, b);
            CHECK(std::abs(std::abs(q.dot(q2)) - 1) < (sizeof(Scalar) == 4 ? Scalar(1e-5) : Scalar(1e-12)));
            CHECK(std::abs(b[1] - a[1]) < (sizeof(Scalar) == 4 ? Scalar(1e-3) : Scalar(1e-9)));
        }
    }
    // Explicit check of the convention R = R_first * R_second * R_third for ZXY.
    const auto q = loco::euler_ordered<Scalar>("ZXY", {{Scalar(0.3), Scalar(0.2), Scalar(0.1)}});
    using quat = typename loco::scalar_traits<Scalar>::quat;
    using vec3 = typename loco::scalar_traits<Scalar>::vec3;
    const quat ref = quat(Eigen::AngleAxis<Scalar>(Scalar(0.3), vec3::UnitZ())) * quat(Eigen::AngleAxis<Scalar>(Scalar(0.2), vec3::UnitX())) *
                     quat(Eigen::AngleAxis<Scalar>(Scalar(0.1), vec3::UnitY()));
    CHECK(std::abs(std::abs(q.dot(ref)) - 1) < Scalar(1e-6));
}
