#include <loco/runtime/control_space.hpp>

#include "runtime/analytic_library.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <limits>

namespace {
template <class Scalar>
loco::control_space<Scalar> make_space(const loco::motion_library<Scalar>& lib, const loco::control_space_options<Scalar>& o = {}) {
    auto r = loco::control_space<Scalar>::build(lib, o);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    return std::move(r).value();
}
template <class Scalar>
std::array<double, 3> reconstruct(const loco::control_space<Scalar>& cs, const loco::control_query<Scalar>& q) {
    std::array<double, 3> p{{0, 0, 0}};
    for (int i = 0; i < q.blend.count; ++i)
        for (std::size_t a = 0; a < 3; ++a)
            p[a] += static_cast<double>(q.blend.weights[static_cast<std::size_t>(i)]) *
                    static_cast<double>(cs.coordinates(static_cast<std::size_t>(q.blend.samples[static_cast<std::size_t>(i)]))[a]);
    return p;
}
}  // namespace

TEST_CASE_TEMPLATE("control_space: a sample's own point gives that sample with weight 1", Scalar, float, double) {
    loco_test::analytic_options opt;
    opt.joint_channels = 3;
    opt.harmonics = 1;
    opt.seed = loco_test::logged_seed(21, "space");
    const auto lib = loco_test::analytic_library<Scalar>(opt);
    const auto cs = make_space(lib);
    CHECK(cs.dimension() == 3);
    for (std::size_t i = 0; i < lib.sample_count(); ++i) {
        const auto q = cs.query(cs.coordinates(i));
        REQUIRE(q.status == loco::locate_status::inside);
        double w = 0;
        for (int k = 0; k < q.blend.count; ++k)
            if (q.blend.samples[static_cast<std::size_t>(k)] == static_cast<int>(i)) w = static_cast<double>(q.blend.weights[static_cast<std::size_t>(k)]);
        CHECK(w == doctest::Approx(1.0).epsilon(sizeof(Scalar) == 4 ? 1e-5 : 1e-12));
    }
}

TEST_CASE_TEMPLATE("control_space: weights reproduce the point inside, sum to 1 and vary continuously", Scalar, float, double) {
    loco_test::analytic_options opt;
    opt.joint_channels = 3;
    opt.harmonics = 1;
    opt.seed = loco_test::logged_seed(22, "space");
    const auto lib = loco_test::analytic_library<Scalar>(opt);
    const auto cs = make_space(lib);
    // A path through the space: the blended point is continuous in the input, and each sample's weight too
    // (a sample absent from the cell has weight 0).
    const int n = 2000;
    std::vector<double> prev(lib.sample_count(), 0.0);
    int hint = -1;
    for (int s = 0; s <= n; ++s) {
        const double t = static_cast<double>(s) / n;
        const std::array<Scalar, 3> in{{static_cast<Scalar>(0.5 + 0.9 * t), static_cast<Scalar>(-0.6 + 1.1 * t * t),
                                        static_cast<Scalar>(0.2 * std::sin(6 * t))}};
        const auto q = cs.query(in, hint);
        hint = q.cell;
        REQUIRE(q.status == loco::locate_status::inside);
        double sum = 0;
        std::vector<double> w(lib.sample_count(), 0.0);
        for (int k = 0; k < q.blend.count; ++k) {
            const double wk = static_cast<double>(q.blend.weights[static_cast<std::size_t>(k)]);
            REQUIRE(wk >= 0);
            REQUIRE(wk <= 1);
            sum += wk;
            w[static_cast<std::size_t>(q.blend.samples[static_cast<std::size_t>(k)])] += wk;
        }
        CHECK(sum == doctest::Approx(1.0).epsilon(1e-5));
        const auto p = reconstruct(cs, q);
        for (std::size_t a = 0; a < 3; ++a) REQUIRE(std::abs(p[a] - static_cast<double>(in[a])) < (sizeof(Scalar) == 4 ? 1e-4 : 1e-10));
        if (s > 0)
            for (std::size_t i = 0; i < w.size(); ++i) REQUIRE(std::abs(w[i] - prev[i]) < 0.05);  // step 1/2000 of the path
        prev = w;
    }
}

TEST_CASE_TEMPLATE("control_space: outside the hull is clamped continuously; non-finite is rejected", Scalar, float, double) {
    loco_test::analytic_options opt;
    opt.joint_channels = 3;
    opt.harmonics = 1;
    opt.seed = loco_test::logged_seed(23, "space");
    const auto lib = loco_test::analytic_library<Scalar>(opt);
    const auto cs = make_space(lib);
    const auto far = cs.query({{Scalar(5), Scalar(0), Scalar(0)}});
    CHECK(far.status == loco::locate_status::clamped);
    CHECK(static_cast<double>(far.point[0]) < 1.7);
    // Crossing the hull boundary along v: the clamped point and the weights change continuously.
    std::array<double, 3> prev{};
    for (int s = 0; s <= 400; ++s) {
        const Scalar v = static_cast<Scalar>(1.2 + 0.8 * s / 400.0);
        const auto q = cs.query({{v, Scalar(0.1), Scalar(0.05)}});
        REQUIRE(q.status != loco::locate_status::rejected);
        const auto p = reconstruct(cs, q);
        for (std::size_t a = 0; a < 3; ++a) CHECK(std::abs(p[a] - static_cast<double>(q.point[a])) < 1e-4);
        if (s > 0)
            for (std::size_t a = 0; a < 3; ++a) CHECK(std::abs(p[a] - prev[a]) < 0.01);
        prev = p;
    }
    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN(), inf = std::numeric_limits<Scalar>::infinity();
    CHECK(cs.query({{nan, 0, 0}}).status == loco::locate_status::rejected);
    CHECK(cs.query({{1, inf, 0}}).status == loco::locate_status::rejected);
    CHECK(cs.query({{1, 0, -inf}}).blend.count == 0);
    // Policies.
    loco::control_space_options<Scalar> o;
    o.outside = loco::outside_policy::reject;
    CHECK(make_space(lib, o).query({{Scalar(5), 0, 0}}).status == loco::locate_status::rejected);
    o.outside = loco::outside_policy::nearest_sample;
    const auto ns = make_space(lib, o).query({{Scalar(5), 0, 0}});
    CHECK(ns.status == loco::locate_status::clamped);
    CHECK(ns.blend.count == 1);
}

TEST_CASE("control_space: per-axis scale (automatic = 1/spread, or given) and the backward rule") {
    loco_test::analytic_options opt;
    opt.joint_channels = 3;
    opt.harmonics = 1;
    auto d = loco_test::analytic_library_data<double>(opt);
    auto lib = loco::motion_library<double>::create(d).value();
    const auto cs = make_space(lib);
    double lo = 1e9, hi = -1e9;
    for (const auto& s : d.samples) {
        lo = std::min(lo, s.omega);
        hi = std::max(hi, s.omega);
    }
    CHECK(cs.scale()[1] == doctest::Approx(1.0 / (hi - lo)));
    loco::control_space_options<double> o;
    o.scale = {{2.0, 0.5, 4.0}};
    CHECK(make_space(lib, o).scale()[2] == 4.0);
    d.samples[4].v_forward = -d.samples[4].v_forward;
    d.samples[4].backward = true;
    auto back = loco::motion_library<double>::create(d).value();
    auto r = loco::control_space<double>::build(back);
    REQUIRE(!r.ok());
    CHECK(r.err().code == loco::error_code::unsupported);
    CHECK(r.err().message.find("signed_forward") != std::string::npos);
    loco::control_space_options<double> sf;
    sf.parametrization = loco::control_parametrization::signed_forward;
    const auto cs2 = make_space(back, sf);
    CHECK(cs2.coordinates(4)[0] < 0);
}
