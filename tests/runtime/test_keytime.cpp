// Keytime registration at runtime (motion_library.hpp): the per-sample time warps, their blend, and the controller
// evaluating pose and trends at the registered phase.
#include <loco/runtime/blend.hpp>
#include <loco/runtime/controller.hpp>

#include "runtime/analytic_library.hpp"
#include "runtime/controller_fixture.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <vector>

namespace {

// Piecewise-linear warp through (0, 0), the knots, (1, 1), evaluated independently of motion_library::warp.
double keytime_reference_warp(const std::vector<loco::warp_knot<double>>& knots, double phi) {
    double t0 = 0, u0 = 0;
    for (std::size_t k = 0; k <= knots.size(); ++k) {
        const double t1 = k < knots.size() ? knots[k].time : 1.0, u1 = k < knots.size() ? knots[k].registered : 1.0;
        if (phi <= t1) return u0 + (phi - t0) / (t1 - t0) * (u1 - u0);
        t0 = t1;
        u0 = u1;
    }
    return 1;
}

}  // namespace

TEST_CASE("keytime: a sample's warp is monotone, hits its knots exactly and is the identity without knots") {
    loco_test::analytic_options o;
    o.with_warp = true;
    o.seed = loco_test::logged_seed(7, "warp");
    const auto lib = loco_test::analytic_library<double>(o);
    REQUIRE(lib.registered());
    for (std::size_t i = 0; i < lib.sample_count(); ++i) {
        const auto& knots = lib.sample(i).warp;
        REQUIRE(knots.size() == 3);
        for (const auto& k : knots) CHECK(lib.warp(i, k.time) == k.registered);  // exactly
        CHECK(lib.warp(i, 0.0) == 0.0);
        double last = -1;
        for (int n = 0; n < 1000; ++n) {
            const double phi = n / 1000.0;
            const double u = lib.warp(i, phi);
            CHECK(u > last);
            CHECK(u == doctest::Approx(keytime_reference_warp(knots, phi)).epsilon(1e-12));
            last = u;
        }
        CHECK(lib.warp(i, std::nextafter(1.0, 0.0)) == doctest::Approx(1.0));
    }
    const auto plain = loco_test::analytic_library<double>(loco_test::analytic_options{});
    CHECK(!plain.registered());
    loco::blend_weights<double> b;
    b.count = 2;
    b.samples = {{0, 1, 0, 0}};
    b.weights = {{0.3, 0.7, 0, 0}};
    for (int n = 0; n < 100; ++n) {
        const double phi = n / 100.0 + 0.001;
        CHECK(plain.warp(0, phi) == phi);
        CHECK(loco::blended_registered_phase(plain, b, phi) == phi);  // bit for bit: the unregistered path
    }
}

TEST_CASE("keytime: the blended warp is the weighted sum of the warps, monotone, in [0, 1)") {
    loco_test::analytic_options o;
    o.with_warp = true;
    o.seed = loco_test::logged_seed(8, "blended warp");
    const auto lib = loco_test::analytic_library<double>(o);
    loco::splitmix64 rng(o.seed);
    for (int trial = 0; trial < 50; ++trial) {
        loco::blend_weights<double> b;
        b.count = 4;
        double sum = 0;
        for (std::size_t i = 0; i < 4; ++i) {
            b.samples[i] = static_cast<int>(rng.uniform(0.0, static_cast<double>(lib.sample_count()) - 1e-9));
            b.weights[i] = rng.uniform(0.0, 1.0);
            sum += b.weights[i];
        }
        for (auto& w : b.weights) w /= sum;
        double last = -1;
        for (int n = 0; n < 500; ++n) {
            const double phi = n / 500.0;
            const double u = loco::blended_registered_phase(lib, b, phi);
            double ref = 0;
            for (std::size_t i = 0; i < 4; ++i)
                ref += b.weights[i] * keytime_reference_warp(lib.sample(static_cast<std::size_t>(b.samples[i])).warp, phi);
            CHECK(u == doctest::Approx(ref).epsilon(1e-12));
            CHECK(u > last);
            CHECK(u >= 0.0);
            CHECK(u < 1.0);
            last = u;
        }
    }
}

TEST_CASE("keytime: validate() rejects warps that are not increasing inside (0, 1)") {
    auto d = loco_test::analytic_library_data<double>(loco_test::analytic_options{});
    auto bad = [&](std::vector<loco::warp_knot<double>> w) {
        auto e = d;
        e.samples[0].warp = std::move(w);
        auto r = loco::motion_library<double>::create(std::move(e));
        REQUIRE(!r.ok());
        CHECK(r.err().message.find("warp") != std::string::npos);
    };
    bad({{0.5, 0.5}, {0.4, 0.6}});  // time decreasing
    bad({{0.4, 0.5}, {0.5, 0.5}});  // registered not strictly increasing
    bad({{0.0, 0.1}});              // on the end point
    bad({{0.5, 1.0}});
    bad({{0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}, {0.4, 0.4}, {0.5, 0.5}});  // more than max_warp_knots
    auto ok = d;
    ok.samples[0].warp = {{0.3, 0.4}, {0.6, 0.5}};
    CHECK(loco::motion_library<double>::create(std::move(ok)).ok());
}

TEST_CASE("keytime: the controller evaluates the pose and the trends at the registered phase") {
    loco_test::analytic_options o;
    o.with_warp = true;
    o.with_trend = true;
    o.smooth = true;
    o.seed = loco_test::logged_seed(9, "controller");
    loco_test::walker_fixture<double> w(o, loco_test::no_filter_d());
    REQUIRE(w.lib.registered());
    REQUIRE(w.lib.drifting_channels().size() == 1);
    const std::array<double, 3> in{{1.0, 0.1, 0.05}};
    const double dt = 1.0 / 60;
    double turns = 0;
    int wraps = 0;
    for (int f = 0; f < 400; ++f) {
        const auto rep = w.step(dt, in);
        REQUIRE(rep.status == loco::locate_status::inside);
        if (rep.wrapped) {
            turns += 1;
            ++wraps;
        }
        const double u = loco::blended_registered_phase(w.lib, rep.blend, rep.phase);
        CHECK(rep.registered_phase == u);
        if (f > 0 && !rep.wrapped) CHECK(rep.registered_phase > 0);
        // Reference: sum_i w_i (series_i(u) + trend_i (whole cycles + u)), direct cos/sin per harmonic.
        for (std::size_t c : {std::size_t(2), std::size_t(6), std::size_t(9)}) {
            double ref = 0;
            for (int i = 0; i < rep.blend.count; ++i) {
                const std::size_t s = static_cast<std::size_t>(rep.blend.samples[static_cast<std::size_t>(i)]);
                const double wi = rep.blend.weights[static_cast<std::size_t>(i)];
                ref += wi * (loco_test::direct_channel(w.lib, s, c, u) + w.lib.trends(s)[c] * (turns + u));
            }
            CHECK(w.ctx.blended()[c] == doctest::Approx(ref).epsilon(1e-9));
        }
    }
    CHECK(wraps >= 5);
}

TEST_CASE("keytime: knots on the identity play as the unregistered library") {
    loco_test::analytic_options o;
    o.with_trend = true;
    o.seed = loco_test::logged_seed(10, "identity knots");
    auto d = loco_test::analytic_library_data<double>(o);
    for (auto& s : d.samples) s.warp = {{0.25, 0.25}, {0.5, 0.5}, {0.875, 0.875}};
    auto lr = loco::motion_library<double>::create(d);
    REQUIRE(lr.ok());
    REQUIRE(lr->registered());
    loco_test::walker_fixture<double> plain(o, loco_test::no_filter_d());
    auto space = loco::control_space<double>::build(*lr);
    REQUIRE(space.ok());
    loco::controller<double> ctrl(*lr, *space, loco_test::no_filter_d());
    loco::controller_context<double> ctx;
    REQUIRE(ctrl.resize(ctx));
    std::vector<double> ch(lr->dof_count(), 0.0);
    loco::root_transform<double> root;
    for (int f = 0; f < 300; ++f) {
        const std::array<double, 3> in{{0.8 + 0.002 * f, 0.2, 0.0}};
        const auto a = plain.step(1.0 / 60, in);
        const auto b = ctrl.step(ctx, 1.0 / 60, in, loco::span<double>(ch), root);
        CHECK(a.registered_phase == a.phase);
        CHECK(b.registered_phase == doctest::Approx(b.phase).epsilon(1e-14));
        for (std::size_t k = 0; k < ch.size(); ++k) CHECK(ch[k] == doctest::Approx(plain.channels[k]).epsilon(1e-11));
        CHECK((root.position - plain.root.position).norm() < 1e-11);
    }
}
