// runtime/controller.hpp, "Standing": the standing weight w_s (the weight of the library's standing sample) rises
// only in the stop windows of the registered phase (second half of a swing) and falls only in the start windows
// (early single support), at most standing_rate * dt per step, once the input has committed; the blended point never
// jumps; standing_rate = 0 turns the gate off (the blend follows the filtered input). On an analytic library whose
// first sample stands at the origin.
#include <loco/runtime/controller.hpp>

#include "runtime/analytic_library.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <vector>

namespace {

struct standing_run {
    std::vector<double> w_stand, u, applied_v, filtered_v;
};

standing_run run_stop_and_go(double rate) {
    loco_test::analytic_options o;
    o.joint_channels = 8;
    o.harmonics = 3;
    o.smooth = true;
    o.points = {{0.0, 0.0, 0.0}, {0.6, 0.0, 0.0}, {1.2, 0.0, 0.0}, {0.6, 0.5, 0.0}, {0.6, -0.5, 0.0}, {1.2, 0.5, 0.0}, {1.2, -0.5, 0.0}};
    const auto lib = loco_test::analytic_library<double>(o);
    REQUIRE(lib.sample(0).v == 0);
    auto space = loco::control_space<double>::build(lib);
    REQUIRE(space.ok());
    loco::controller_options<double> co;
    co.standing_rate = rate;
    loco::controller<double> ctrl(lib, *space, co);
    loco::controller_context<double> ctx;
    REQUIRE(ctrl.resize(ctx));
    std::vector<double> ch(lib.dof_count());
    loco::root_transform<double> root;
    standing_run r;
    for (int f = 0; f < 9 * 60; ++f) {
        const double v = f >= 3 * 60 && f < 6 * 60 ? 0.0 : 1.2;
        const auto rep = ctrl.step(ctx, 1.0 / 60, {{v, 0, 0}}, loco::span<double>(ch), root);
        double w = 0;
        for (int k = 0; k < rep.blend.count; ++k)
            if (rep.blend.samples[static_cast<std::size_t>(k)] == 0) w += rep.blend.weights[static_cast<std::size_t>(k)];
        r.w_stand.push_back(w);
        r.u.push_back(rep.registered_phase);
        r.applied_v.push_back(rep.applied[0]);
        r.filtered_v.push_back(rep.filtered[0]);
    }
    return r;
}

}  // namespace

TEST_CASE("standing gate: the standing weight changes only in its phase windows, by a bounded rate, without jumps") {
    const double dt = 1.0 / 60, pi = 3.14159265358979323846;
    const standing_run r = run_stop_and_go(12);
    double top = 0;
    int rises = 0, falls = 0;
    for (std::size_t f = 1; f < r.w_stand.size(); ++f) {
        const double dw = r.w_stand[f] - r.w_stand[f - 1];
        const double u = r.u[f - 1];  // the phase the step's gate saw (the previous blend at the previous phase)
        top = std::max(top, r.w_stand[f]);
        INFO("frame " << f << " w_s " << r.w_stand[f - 1] << " -> " << r.w_stand[f] << " at u " << u);
        CHECK(std::abs(dw) <= 12 * dt + 1e-9);
        if (dw > 1e-9) {
            ++rises;
            CHECK(-std::sin(4 * pi * u) > 0);  // second half of a swing
        }
        if (dw < -1e-9) {
            ++falls;
            CHECK(std::sin(4 * pi * (u - 0.05)) > 0);  // early single support
        }
        // The blended point moves at most twice the filter's rate limit (1.5 m/s^2) per step, never in a jump.
        CHECK(std::abs(r.applied_v[f] - r.applied_v[f - 1]) <= 2 * 1.5 * dt + 1e-9);
    }
    CHECK(rises > 0);
    CHECK(falls > 0);
    CHECK(top > 1 - 1e-6);                       // it came to rest on the standing sample
    CHECK(r.w_stand.back() < 1e-9);              // and walks again
    CHECK(std::abs(r.applied_v.back() - 1.2) < 1e-6);  // caught up with the input
    // While walking far from the origin (before the stop) the gate changes nothing.
    for (std::size_t f = 60; f < 3 * 60; ++f) CHECK(r.applied_v[f] == r.filtered_v[f]);
}

TEST_CASE("standing gate off (standing_rate 0): the blend follows the filtered input") {
    const standing_run r = run_stop_and_go(0);
    bool moved_in_closed_window = false;
    for (std::size_t f = 0; f < r.w_stand.size(); ++f) {
        CHECK(r.applied_v[f] == r.filtered_v[f]);
        if (f > 0 && r.w_stand[f] > r.w_stand[f - 1] + 1e-9 && -std::sin(4 * 3.14159265358979323846 * r.u[f - 1]) <= 0)
            moved_in_closed_window = true;
    }
    CHECK(moved_in_closed_window);  // without the gate the weight follows the input at any phase
}
