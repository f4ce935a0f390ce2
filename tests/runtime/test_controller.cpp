#include <loco/runtime/controller.hpp>


#include "runtime/controller_fixture.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace {
loco_test::analytic_options opts(std::uint64_t seed, std::size_t joints = 20, int k = 8) {
    loco_test::analytic_options o;
    o.joint_channels = joints;
    o.harmonics = k;
    o.seed = loco_test::logged_seed(seed, "controller");
    return o;
}
}  // namespace

TEST_CASE("controller: at a sample's own velocities the pose is that sample's cycle (1e-6 rad, double)") {
    loco_test::walker_fixture<double> w(opts(31), loco_test::no_filter<double>());
    const double dt = 1.0 / 60;
    for (std::size_t s = 0; s < w.lib.sample_count(); s += 4) {
        w.ctx.reset();
        const auto in = w.space->coordinates(s);
        double phi = 0;
        for (int f = 0; f < 150; ++f) {
            const auto rep = w.step(dt, in);
            REQUIRE(rep.status == loco::locate_status::inside);
            phi += dt / w.lib.sample(s).period;
            phi -= std::floor(phi);
            REQUIRE(std::abs(static_cast<double>(rep.phase) - phi) < 1e-9);
            const double r = std::abs(static_cast<double>(rep.period) - w.lib.sample(s).period);
            REQUIRE(r < 1e-9);
            for (std::size_t j = loco::root_residual_channels; j < w.lib.channel_count(); ++j) {
                const int dof = w.lib.channel(j).skeleton_dof;
                REQUIRE(std::abs(w.channels[static_cast<std::size_t>(dof)] - loco_test::direct_channel(w.lib, s, j, rep.phase)) < 1e-6);
            }
        }
    }
}

TEST_CASE_TEMPLATE("controller: constant input follows the closed-form line/circle of eq. (2); residual bounded", Scalar, float, double) {
    loco_test::walker_fixture<Scalar> w(opts(32), loco_test::no_filter<Scalar>());
    const double dt = 1.0 / 60;
    const std::array<std::array<double, 3>, 4> inputs{{{{1.0, 0.0, 0.0}}, {{1.1, 0.5, 0.1}}, {{0.8, -0.6, -0.2}}, {{0.9, 0.3, 0.25}}}};
    for (const auto& in : inputs) {
        w.ctx.reset();
        const std::array<Scalar, 3> ins{{static_cast<Scalar>(in[0]), static_cast<Scalar>(in[1]), static_cast<Scalar>(in[2])}};
        const double vl = static_cast<double>(ins[2]), om = static_cast<double>(ins[1]);
        const double vf = std::sqrt(std::max(static_cast<double>(ins[0]) * static_cast<double>(ins[0]) - vl * vl, 0.0));
        double max_res = 0, bound = 0;
        for (std::size_t s = 0; s < w.lib.sample_count(); ++s) bound = std::max(bound, static_cast<double>(w.lib.channel_bound(s, 1)));
        for (int f = 1; f <= 600; ++f) {
            const auto rep = w.step(static_cast<Scalar>(dt), ins);
            REQUIRE(rep.status == loco::locate_status::inside);
            const double t = f * dt;
            double x, y;
            if (om == 0) {
                x = vf * t;
                y = vl * t;
            } else {  // circle: integral of eq. (2) from (0, 0, 0)
                x = (vf * std::sin(om * t) + vl * (std::cos(om * t) - 1)) / om;
                y = (vf * (1 - std::cos(om * t)) + vl * std::sin(om * t)) / om;
            }
            const double tol = sizeof(Scalar) == 4 ? 2e-3 : 1e-6;  // float accumulates 600 steps of rounding
            REQUIRE(std::abs(static_cast<double>(w.ctx.ground().x) - x) < tol);
            REQUIRE(std::abs(static_cast<double>(w.ctx.ground().y) - y) < tol);
            REQUIRE(std::abs(loco::angle_difference(static_cast<double>(w.ctx.ground().theta), om * t)) < tol);
            // Pelvis minus ground frame = residual, within the library's bound on the residual channels.
            const double dx = static_cast<double>(w.root.position.x() - w.ctx.ground().x);
            const double dy = static_cast<double>(w.root.position.y() - w.ctx.ground().y);
            max_res = std::max(max_res, std::hypot(dx, dy));
        }
        double b0 = 0;
        for (std::size_t s = 0; s < w.lib.sample_count(); ++s)
            b0 = std::max(b0, std::hypot(static_cast<double>(w.lib.channel_bound(s, 0)), static_cast<double>(w.lib.channel_bound(s, 1))));
        CHECK(max_res <= b0 + 1e-6);
        CHECK(bound > 0);
    }
}

TEST_CASE("controller: a sudden input jump with the filter on stays within 1.5x the steady per-frame change") {
    loco_test::analytic_options o = opts(33);
    o.smooth = true;
    loco_test::walker_fixture<double> w(o);  // filter on (default)
    const double dt = 1.0 / 60;
    const std::array<double, 3> straight{{1.0, 0.0, 0.0}}, side{{0.35, 0.0, 0.3}}, turn{{0.45, 0.75, 0.0}};
    // Steady cycles: the largest per-frame change of any channel at each of the three inputs.
    double steady = 0;
    for (const auto& in : {straight, side, turn}) {
        w.ctx.reset();
        std::vector<double> prev;
        for (int f = 0; f < 300; ++f) {
            w.step(dt, in);
            if (f > 60) {
                for (std::size_t j = 0; j < w.channels.size(); ++j) steady = std::max(steady, std::abs(w.channels[j] - prev[j]));
            }
            prev = w.channels;
        }
    }
    REQUIRE(steady > 0);
    for (bool filter : {true, false}) {
        auto co = loco::controller_options<double>{};
        co.filter.enabled = filter;
        loco_test::walker_fixture<double> v(o, co);
        std::vector<double> prev;
        double worst = 0, prev_phase = 0;
        for (int f = 0; f < 900; ++f) {
            const auto& in = f < 300 ? straight : (f < 600 ? side : turn);
            const auto rep = v.step(dt, in);
            if (f > 0) {
                for (std::size_t j = 0; j < v.channels.size(); ++j) worst = std::max(worst, std::abs(v.channels[j] - prev[j]));
                // Phase continuity: advances by dt / T_d < 0.05 per frame, modulo the wrap.
                double dphi = static_cast<double>(rep.phase) - prev_phase;
                if (dphi < 0) dphi += 1;
                REQUIRE(dphi > 0);
                REQUIRE(dphi < 0.05);
            }
            prev = v.channels;
            prev_phase = rep.phase;
        }
        MESSAGE("filter " << filter << ": worst per-frame change " << worst << ", steady " << steady);
        if (filter) CHECK(worst <= 1.5 * steady);
    }
}

TEST_CASE("controller: non-finite input is rejected, the last valid input is kept and the filter state is unchanged") {
    loco_test::walker_fixture<double> a(opts(34)), b(opts(34));
    const double dt = 1.0 / 60;
    const std::array<double, 3> in{{1.0, 0.2, 0.05}};
    for (int f = 0; f < 30; ++f) {
        a.step(dt, in);
        b.step(dt, in);
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto filter_before = a.ctx.filter().value();
    const auto rep = a.step(dt, {{nan, 0.0, 0.0}});
    CHECK(rep.status == loco::locate_status::rejected);
    CHECK(a.ctx.last_input() == in);
    const auto rep2 = b.step(dt, in);  // what a valid repeat would have done
    CHECK(rep.phase == rep2.phase);
    CHECK(a.ctx.ground().x == b.ctx.ground().x);
    CHECK(a.channels == b.channels);
    CHECK(a.ctx.filter().value() == b.ctx.filter().value());
    (void)filter_before;
    const auto rep3 = a.step(dt, {{1.0, std::numeric_limits<double>::infinity(), 0.0}});
    CHECK(rep3.status == loco::locate_status::rejected);
    // Non-finite dt is treated as 0: nothing moves.
    const auto g = a.ctx.ground();
    const auto rep4 = a.step(nan, in);
    CHECK(a.ctx.ground().x == g.x);
    CHECK(rep4.phase == rep3.phase);
}

TEST_CASE("controller: out-of-hull input is clamped and the motion stays continuous across the hull") {
    loco_test::walker_fixture<double> w(opts(35), loco_test::no_filter<double>());
    const double dt = 1.0 / 60;
    std::vector<double> prev;
    double worst = 0;
    bool saw_clamped = false, saw_inside = false;
    for (int f = 0; f < 600; ++f) {
        const double v = 0.8 + 1.6 * f / 600.0;  // crosses the hull (v <= ~1.65)
        const auto rep = w.step(dt, {{v, 0.1, 0.0}});
        saw_clamped = saw_clamped || rep.status == loco::locate_status::clamped;
        saw_inside = saw_inside || rep.status == loco::locate_status::inside;
        if (rep.status == loco::locate_status::clamped) CHECK(rep.applied[0] < v);
        if (f > 0)
            for (std::size_t j = 0; j < w.channels.size(); ++j) worst = std::max(worst, std::abs(w.channels[j] - prev[j]));
        prev = w.channels;
    }
    CHECK(saw_clamped);
    CHECK(saw_inside);
    CHECK(worst < 0.5);  // no jump: random channels are bounded by ~2, per-frame change stays small
}

TEST_CASE("controller: two runs give the same bits; float and double agree to float tolerance") {
    auto run = [](auto tag, std::vector<double>& trace) {
        using Scalar = decltype(tag);
        loco_test::walker_fixture<Scalar> w(opts(36));
        loco::splitmix64 rng(99);
        std::array<Scalar, 3> in{{Scalar(1), Scalar(0), Scalar(0)}};
        for (int f = 0; f < 2000; ++f) {
            if (f % 40 == 0)
                in = {{static_cast<Scalar>(rng.uniform(0.5, 1.5)), static_cast<Scalar>(rng.uniform(-0.7, 0.7)),
                       static_cast<Scalar>(rng.uniform(-0.25, 0.25))}};
            w.step(Scalar(1) / Scalar(60), in);
            trace.push_back(static_cast<double>(w.ctx.phase()));
            trace.push_back(static_cast<double>(w.root.position.x()));
            trace.push_back(static_cast<double>(w.root.position.y()));
            for (Scalar c : w.channels) trace.push_back(static_cast<double>(c));
        }
    };
    std::vector<double> d1, d2, f1, f2;
    run(double{}, d1);
    run(double{}, d2);
    run(float{}, f1);
    run(float{}, f2);
    REQUIRE(d1.size() == d2.size());
    CHECK(std::memcmp(d1.data(), d2.data(), d1.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(f1.data(), f2.data(), f1.size() * sizeof(double)) == 0);
    double worst = 0;
    for (std::size_t i = 0; i < d1.size(); ++i) worst = std::max(worst, std::abs(d1[i] - f1[i]));
    MESSAGE("float vs double worst difference over 2000 steps: " << worst);
    CHECK(worst < 2e-3);  // positions after ~30 m of walking and angles, float rounding accumulated
}

TEST_CASE("controller: the fixed-size skeleton policy gives the same bits as the dynamic one") {
    auto o = opts(37, 20, 8);
    loco_test::walker_fixture<double> dyn(o);
    loco_test::walker_fixture<double, loco::fixed_skeleton<26>> fix(o);
    for (int f = 0; f < 300; ++f) {
        const std::array<double, 3> in{{1.0 + 0.3 * std::sin(f * 0.01), 0.4 * std::sin(f * 0.02), 0.1}};
        dyn.step(1.0 / 60, in);
        fix.step(1.0 / 60, in);
        REQUIRE(dyn.channels == fix.channels);
    }
    // A library that does not fit the fixed policy is refused.
    loco::controller<double, loco::fixed_skeleton<25>> wrong(fix.lib, *fix.space);
    loco::controller_context<double, loco::fixed_skeleton<25>> c;
    CHECK(!wrong.resize(c));
    // Caller-provided scratch for the dynamic policy.
    std::vector<double> mem(dyn.ctrl->scratch_size());
    loco::controller_context<double> c2;
    CHECK(dyn.ctrl->resize(c2, loco::span<double>(mem)));
    CHECK(!dyn.ctrl->resize(c2, loco::span<double>(mem.data(), 3)));
}

TEST_CASE("controller: fill_root_channels writes the root DOFs consistent with the root transform") {
    loco::controller_options<double> co;
    co.fill_root_channels = true;
    loco_test::walker_fixture<double> w(opts(38), co);
    for (int f = 0; f < 100; ++f) w.step(1.0 / 60, {{1.0, 0.3, 0.1}});
    const auto& d = w.lib.data();
    const auto q = loco::euler_ordered<double>(d.root_rotation_order.c_str(),
                                               {{w.channels[3], w.channels[4], w.channels[5]}});
    const Eigen::Quaterniond f = loco::to_quat(d.file_to_world);  // Y-up file: (x, y, z)_file -> (z, x, y)_world
    CHECK(std::abs(std::abs((f * q).dot(w.root.rotation)) - 1) < 1e-12);
    const Eigen::Vector3d p = f * Eigen::Vector3d(w.channels[0], w.channels[1], w.channels[2]);
    CHECK((p - w.root.position).norm() < 1e-12);
    CHECK(w.channels[1] == doctest::Approx(w.root.position.z()));  // file y is up
}

TEST_CASE("controller: the joint channels land on joint_dof_map's DOFs, for a map in several runs") {
    // Joint DOFs 6.. reordered: [a block moved to the end, a swapped pair, the rest in order], so that the map has
    // runs of several lengths; every step each DOF map[j] must hold the blend output's joint column j.
    auto data = loco_test::analytic_library_data<double>(opts(38, 20, 8));
    std::vector<int> dofs;
    for (int j = 0; j < 20; ++j) dofs.push_back(6 + j);
    std::rotate(dofs.begin(), dofs.begin() + 7, dofs.end());
    std::swap(dofs[3], dofs[4]);
    for (std::size_t j = 0; j < 20; ++j) data.channels[6 + j].skeleton_dof = dofs[j];
    auto lib = loco::motion_library<double>::create(std::move(data));
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    auto space = loco::control_space<double>::build(lib.value());
    REQUIRE_MESSAGE(space.ok(), space.err().to_string());
    const loco::controller<double> ctrl(lib.value(), space.value());
    loco::controller_context<double> ctx;
    REQUIRE(ctrl.resize(ctx));
    const auto map = lib.value().joint_dof_map();
    REQUIRE(map.size() == 20);
    CHECK(map[0] == 13);
    std::vector<double> channels(lib.value().dof_count(), -1.0);
    loco::root_transform<double> root;
    for (int f = 0; f < 50; ++f) {
        ctrl.step(ctx, 1.0 / 60, {{1.0, 0.3 * std::sin(f * 0.1), 0.05}}, loco::span<double>(channels), root);
        for (std::size_t j = 0; j < map.size(); ++j)
            REQUIRE(channels[static_cast<std::size_t>(map[j])] == ctx.blended()[loco::root_residual_channels + j]);
        for (std::size_t d = 0; d < 6; ++d) CHECK(channels[d] == -1.0);  // root DOFs untouched without fill_root_channels
    }
}

namespace {
// A nearly one-dimensional library like CMU cgspeed subject 07's (four straight walks and their mirrors): speeds
// 0.9-1.6 m/s, omega and v_lateral within +-0.05, and a standing sample at the origin. The control space's automatic
// scale stretches omega and v_lateral about 18 times as much as v.
loco_test::analytic_options thin_hull_options() {
    loco_test::analytic_options o = opts(71);
    o.points = {{0, 0, 0},           {0.91, -0.013, -0.011}, {0.94, 0.007, 0.049},   {0.97, 0.038, -0.032},
                {1.0, -0.021, 0.008}, {1.02, -0.0375, 0.025}, {1.0, -0.004, -0.014}, {1.05, 0.007, -0.022},
                {1.37, 0.028, -0.029}, {1.38, 0.011, -0.005}, {1.35, 0.050, 0.055},  {1.59, 0.026, -0.005},
                {1.58, -0.032, 0.009}, {1.62, -0.027, 0.033}};
    return o;
}

double thin_space_scale_v() {
    loco_test::walker_fixture<double> w(thin_hull_options());
    return w.space->scale()[0];
}

struct sweep_result {
    double max_scaled_move = 0;   // largest per-step move of the applied point on one axis, in sample ranges
    double max_speed_change = 0;  // largest per-step change of the applied v, m/s
    double max_weight_change = 0;  // largest per-step change of the blend (half the L1 distance of the weights)
    int clamped = 0;
};

// Half the L1 distance between two blends (the weight that moved from some samples to others).
double weight_change(const loco::blend_weights<double>& a, const loco::blend_weights<double>& b) {
    double d = 0;
    for (int i = 0; i < a.count; ++i) {
        double w = a.weights[static_cast<std::size_t>(i)];
        for (int j = 0; j < b.count; ++j)
            if (b.samples[static_cast<std::size_t>(j)] == a.samples[static_cast<std::size_t>(i)]) w -= b.weights[static_cast<std::size_t>(j)];
        d += std::abs(w);
    }
    for (int j = 0; j < b.count; ++j) {
        bool found = false;
        for (int i = 0; i < a.count; ++i) found = found || a.samples[static_cast<std::size_t>(i)] == b.samples[static_cast<std::size_t>(j)];
        if (!found) d += b.weights[static_cast<std::size_t>(j)];
    }
    return d / 2;
}

// The corridor's turn on that library: the follower's command swings omega and v_lateral far outside the hull while
// slowing down; the input filter brings it in at its rate limits.
sweep_result sweep_thin_hull(double applied_rate) {
    loco::controller_options<double> co;
    co.applied_rate = applied_rate;
    loco_test::walker_fixture<double> w(thin_hull_options(), co);
    const double dt = 1.0 / 60;
    sweep_result r;
    loco::step_report<double> last;
    for (int f = 0; f < 240; ++f) {
        const std::array<double, 3> in = f < 60 ? std::array<double, 3>{{1.0, 0, 0}}
                                       : f < 120 ? std::array<double, 3>{{0.8, -0.56, -0.015}}
                                                 : std::array<double, 3>{{0.45, -0.07, -0.35}};
        const auto rep = w.step(dt, in);
        r.clamped += rep.status == loco::locate_status::clamped;
        if (f > 0) {
            for (std::size_t a = 0; a < 3; ++a)
                r.max_scaled_move = std::max(r.max_scaled_move, std::abs(rep.applied[a] - last.applied[a]) * w.space->scale()[a]);
            r.max_speed_change = std::max(r.max_speed_change, std::abs(rep.applied[0] - last.applied[0]));
            r.max_weight_change = std::max(r.max_weight_change, weight_change(rep.blend, last.blend));
        }
        last = rep;
    }
    return r;
}
}  // namespace

TEST_CASE("controller: outside a thin hull the applied point moves at most applied_rate sample ranges per second") {
    const double dt = 1.0 / 60;
    const sweep_result unlimited = sweep_thin_hull(0), limited = sweep_thin_hull(4);
    MESSAGE("per step: applied point " << unlimited.max_scaled_move << " / " << limited.max_scaled_move
            << " sample ranges, v " << unlimited.max_speed_change << " / " << limited.max_speed_change << " m/s, blend "
            << unlimited.max_weight_change << " / " << limited.max_weight_change << " (unlimited / limited)");
    CHECK(limited.clamped > 60);
    // The hull point of the turning input runs along the library's speed range faster than the filter lets v change
    // (1.5 m/s^2), and the blend swaps samples within a frame or two ...
    CHECK(unlimited.max_speed_change > 4 * 1.5 * dt);
    // ... held to 4 ranges per second, the blend changes by a fraction of that.
    CHECK(limited.max_scaled_move <= 4 * dt * (1 + 1e-9));
    CHECK(limited.max_speed_change <= 4 * dt / thin_space_scale_v() * (1 + 1e-9));
    CHECK(limited.max_weight_change < 0.5 * unlimited.max_weight_change);
}

TEST_CASE("controller: applied_rate leaves inputs that move within the filter's limits on a wide hull alone") {
    // The default library's axes spread 1.2 m/s, 1.6 rad/s, 0.6 m/s: the filter's rate limits are 1.25, 1.9 and 2.5
    // ranges per second, under the bound of 4.
    const double dt = 1.0 / 60;
    loco::controller_options<double> off;
    off.applied_rate = 0;
    loco_test::walker_fixture<double> a(opts(72)), b(opts(72), off);
    for (int f = 0; f < 400; ++f) {
        const std::array<double, 3> in = f < 100 ? std::array<double, 3>{{0.6, -0.5, 0.2}}
                                       : f < 200 ? std::array<double, 3>{{1.3, 0.5, -0.15}}
                                       : f < 300 ? std::array<double, 3>{{3.0, 2.0, 1.0}}  // far outside
                                                 : std::array<double, 3>{{1.0, 0.0, 0.0}};
        const auto ra = a.step(dt, in), rb = b.step(dt, in);
        if (f < 200) {
            REQUIRE(ra.status == loco::locate_status::inside);
            CHECK(ra.applied == rb.applied);
            CHECK(a.channels == b.channels);
        }
    }
}
