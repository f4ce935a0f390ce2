// Keytime registration (offline/library_builder.hpp, runtime/motion_library.hpp): cycles whose gait events sit at
// other phases blend into one stance per foot, at the phases the blended warp gives; the stances are detected in the
// output pose (foot heights and speeds, offline/gait.hpp), not read from the library's contact labels.
#include <loco/io/recording.hpp>
#include <loco/offline/gait.hpp>
#include <loco/offline/library_builder.hpp>
#include <loco/offline/quality_measures.hpp>
#include <loco/offline/synthetic_walker.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>

#include "support/test_support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace {

namespace kt = loco::offline;

// The gait events (left heel strike, right toe-off, right heel strike) the analysis finds in a clip's cycle, as time
// phases after its left toe-off, and the cycle's contacts in time phase (a library built without registration).
struct keytime_events {
    std::array<double, 3> phase{};
    std::array<std::vector<loco::phase_interval<double>>, 2> contacts;
};
keytime_events keytime_analysed(const loco::motion_clip& clip) {
    kt::builder_options bo;
    bo.register_events = false;
    kt::library_builder<double> b(bo);
    kt::builder_clip in;
    in.name = "probe";
    in.clip = &clip;
    auto r = b.add(in);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    const auto& c = (*r)[0].cycle.cycle;
    auto lib = b.finish();
    REQUIRE(lib.ok());
    keytime_events e;
    e.phase = {{(c.left_heel_strike - c.t0) / c.period(), (c.right_toe_off - c.t0) / c.period(),
                (c.right_heel_strike - c.t0) / c.period()}};
    e.contacts = lib->sample(0).contacts;
    return e;
}

// The synthetic walker re-timed so that its gait events (as the analysis finds them) fall at the time phases
// `events` instead: frame t of the result shows the walker at phase k + g(x), x = the result's phase in cycle k, g the
// piecewise-linear map from `events` to the plain walker's event phases. The pose comes from the nearest frame of a
// 960 fps rendering. Cycle period and mean velocities are the walker's.
kt::synthetic_clip keytime_shifted_walker(const kt::walker_command& cmd, std::array<double, 3> events, const std::string& name) {
    kt::walker_options fine;
    fine.fps = 960;
    fine.cycles = 6;
    auto c = kt::synthesize_walk(cmd, name, fine);
    REQUIRE(c.ok());
    auto plain = kt::synthesize_walk(cmd, name);
    REQUIRE(plain.ok());
    const keytime_events model = keytime_analysed(plain->clip);
    kt::synthetic_clip out = *c;
    const double T = c->period, ph0 = fine.start_phase;
    const double from[5] = {0, events[0], events[1], events[2], 1};
    const double to[5] = {0, model.phase[0], model.phase[1], model.phase[2], 1};
    const std::size_t dofs = static_cast<std::size_t>(c->clip.dof_count());
    const std::size_t fine_frames = c->clip.frame_count();
    out.clip.frame_time = 1.0 / 60;
    const std::size_t n = static_cast<std::size_t>((static_cast<double>(fine_frames - 1) / 960) * 60);
    out.clip.frames.assign(n * dofs, 0.0);
    for (std::size_t f = 0; f < n; ++f) {
        const double ph = static_cast<double>(f) / 60 / T + ph0, k = std::floor(ph), x = ph - k;
        std::size_t s = 0;
        while (s < 3 && x >= from[s + 1]) ++s;
        const double g = to[s] + (x - from[s]) / (from[s + 1] - from[s]) * (to[s + 1] - to[s]);
        const double t = (k + g - ph0) * T;
        const std::size_t src = std::min(fine_frames - 1, static_cast<std::size_t>(std::max(0.0, std::round(t * 960))));
        for (std::size_t d = 0; d < dofs; ++d) out.clip.frames[f * dofs + d] = c->clip.frames[src * dofs + d];
    }
    return out;
}

struct keytime_walk {
    loco::motion_library<double> lib;
    std::vector<double> phase, registered;  // per output frame
    loco::blend_weights<double> blend;
    kt::gait_analysis<double> gait;
    kt::gait_measure measure;
    double first_time = 0, frame_time = 1.0 / 60;
};

// Registration to the plain walker's own event phases (its gait analysis finds them in the order left heel
// strike, right toe-off, right heel strike, unlike the real clips the builder's defaults are set for).
kt::builder_options keytime_walker_options() {
    auto plain = kt::synthesize_walk({1.0, 0, 0}, "plain");
    REQUIRE(plain.ok());
    kt::builder_options bo;
    bo.event_phases = keytime_analysed(plain->clip).phase;
    bo.max_warp_slope = 20;  // the fixture's shifts squeeze the walker's short last segment (after 0.97) hard
    bo.derive_standing = false;  // the two walking samples only: their blend is what is tested
    return bo;
}

// A 50/50 blend of the walker at 0.9 m/s with its events moved to `ea` and at 1.1 m/s with them at `eb`, 10 s.
keytime_walk keytime_blend_walk(bool register_events, std::array<double, 3> ea, std::array<double, 3> eb) {
    const auto a = keytime_shifted_walker({0.9, 0, 0}, ea, "early");
    const auto b = keytime_shifted_walker({1.1, 0, 0}, eb, "late");
    kt::builder_options bo = keytime_walker_options();
    bo.register_events = register_events;
    kt::library_builder<double> builder(bo);
    for (const auto* c : {&a, &b}) {
        kt::builder_clip in;
        in.name = c->name;
        in.clip = &c->clip;
        auto r = builder.add(in);
        REQUIRE_MESSAGE(r.ok(), r.err().to_string());
        REQUIRE(r->size() == 1);
    }
    auto lib = builder.finish();
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    keytime_walk w;
    w.lib = std::move(lib).value();
    // The command half-way between the two samples: a 50/50 blend.
    const auto& sa = w.lib.sample(0);
    const auto& sb = w.lib.sample(1);
    const std::array<double, 3> command{{0.5 * (sa.v + sb.v), 0.5 * (sa.omega + sb.omega), 0.5 * (sa.v_lateral + sb.v_lateral)}};
    auto space = loco::control_space<double>::build(w.lib);
    REQUIRE_MESSAGE(space.ok(), space.err().to_string());
    loco::controller_options<double> co;
    co.filter.enabled = false;
    loco::controller<double> ctrl(w.lib, *space, co);
    loco::controller_context<double> ctx;
    REQUIRE(ctrl.resize(ctx));
    loco::motion_recording<double> rec;
    rec.frame_time = w.frame_time;
    for (int f = 0; f < 600; ++f) {
        loco::record_step(ctrl, ctx, w.frame_time, command, rec, w.frame_time * (f + 1));
        w.phase.push_back(rec.frames.back().report.phase);
        w.registered.push_back(rec.frames.back().report.registered_phase);
    }
    w.blend = rec.frames.back().report.blend;
    const loco::motion_clip out = kt::quality_motion(rec, w.lib.data().skeleton.hierarchy);
    auto tracks = kt::quality_tracks(out, "blend");
    REQUIRE_MESSAGE(tracks.ok(), tracks.err().to_string());
    const kt::foot_positions<double> lf{loco::span<const Eigen::Vector3d>(tracks->toe[0]),
                                        loco::span<const Eigen::Vector3d>(tracks->ankle[0])};
    const kt::foot_positions<double> rf{loco::span<const Eigen::Vector3d>(tracks->toe[1]),
                                        loco::span<const Eigen::Vector3d>(tracks->ankle[1])};
    auto g = kt::detect_gait_events<double>(lf, rf, out.frame_time, 0.0, kt::quality_options{}.gait, "blend");
    REQUIRE_MESSAGE(g.ok(), g.err().to_string());
    w.gait = *g;
    w.measure = kt::gait_validity(*tracks, *g);
    return w;
}

// Time phase at which the blended warp reaches registered phase r (bisection; the blended warp is increasing).
double keytime_inverse(const loco::motion_library<double>& lib, const loco::blend_weights<double>& b, double r) {
    double lo = 0, hi = 1;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (loco::blended_registered_phase(lib, b, mid) < r ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double keytime_circular(double a, double b) { return std::abs(std::remainder(a - b, 1.0)); }

}  // namespace

TEST_CASE("keytime: the builder's warp puts each cycle's gait events at the registered phases") {
    const auto a = keytime_shifted_walker({0.9, 0, 0}, {{0.25, 0.32, 0.62}}, "early");
    const kt::builder_options opt = keytime_walker_options();
    kt::library_builder<double> builder(opt);
    kt::builder_clip in;
    in.name = "early";
    in.clip = &a.clip;
    auto r = builder.add(in);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    auto lib = builder.finish();
    REQUIRE(lib.ok());
    REQUIRE(lib->registered());
    const auto& cyc = (*r)[0].cycle.cycle;
    const auto& knots = lib->sample(0).warp;
    REQUIRE(knots.size() == 3);
    const double ev[3] = {cyc.left_heel_strike, cyc.right_toe_off, cyc.right_heel_strike};
    const double target[3] = {0.25, 0.32, 0.62};
    for (std::size_t k = 0; k < 3; ++k) {
        CHECK(knots[k].time == (ev[k] - cyc.t0) / cyc.period());  // the analysis' events
        CHECK(std::abs(knots[k].time - target[k]) < 0.02);        // where the fixture put them
        CHECK(knots[k].registered == opt.event_phases[k]);
        CHECK(lib->warp(0, knots[k].time) == opt.event_phases[k]);  // exactly
    }
    // The contacts are stored in registered phase: the time-phase contacts of the unregistered build, each end
    // mapped through the warp.
    const keytime_events plain = keytime_analysed(a.clip);
    for (std::size_t f = 0; f < 2; ++f) {
        const auto& got = lib->sample(0).contacts[f];
        REQUIRE(got.size() == plain.contacts[f].size());
        for (std::size_t i = 0; i < got.size(); ++i) {
            CHECK(got[i].start == doctest::Approx(lib->warp(0, plain.contacts[f][i].start)).epsilon(1e-9));
            CHECK(got[i].end == doctest::Approx(lib->warp(0, plain.contacts[f][i].end)).epsilon(1e-9));
        }
    }
}

// Far apart: the right foot swings over 0.32 .. 0.62 in one cycle and 0.55 .. 0.92 in the other.
const std::array<double, 3> keytime_far_a{{0.25, 0.32, 0.62}}, keytime_far_b{{0.42, 0.55, 0.92}};
// Both moved the same way, by similar amounts (warps of similar slopes: the blended stance foot stays put).
const std::array<double, 3> keytime_near_a{{0.38, 0.43, 0.945}}, keytime_near_b{{0.42, 0.47, 0.955}};

TEST_CASE("keytime: two cycles with far apart event phases blend into one stance per foot, unlike without registration") {
    for (int reg = 1; reg >= 0; --reg) {
        const keytime_walk w = keytime_blend_walk(reg == 1, keytime_far_a, keytime_far_b);
        REQUIRE(w.blend.count == 2);
        for (int i = 0; i < 2; ++i) CHECK(w.blend.weights[static_cast<std::size_t>(i)] == doctest::Approx(0.5).epsilon(0.05));
        MESSAGE(std::string(reg ? "registered" : "unregistered") << " 50/50 blend: " << w.measure.cycles << " cycles, stances left "
                                                      << w.measure.foot[0].stances << ", right " << w.measure.foot[1].stances);
        REQUIRE(w.measure.cycles >= 6);
        if (reg) {  // the gait of the output pose: exactly one stance per foot in every cycle
            CHECK(w.lib.registered());
            CHECK(w.measure.foot[0].stances == w.measure.cycles);
            CHECK(w.measure.foot[1].stances == w.measure.cycles);
        } else {  // the fixture shows the failure: extra stances of the foot whose half-swings do not overlap
            CHECK(!w.lib.registered());
            for (std::size_t i = 0; i < w.phase.size(); ++i) CHECK(w.registered[i] == w.phase[i]);
            CHECK(w.measure.foot[0].stances + w.measure.foot[1].stances > 2 * w.measure.cycles);
        }
    }
}

TEST_CASE("keytime: a registered blend's gait events fall where the blended warp puts them") {
    const keytime_walk w = keytime_blend_walk(true, keytime_near_a, keytime_near_b);
    REQUIRE(w.blend.count == 2);
    for (int i = 0; i < 2; ++i) CHECK(w.blend.weights[static_cast<std::size_t>(i)] == doctest::Approx(0.5).epsilon(0.05));
    REQUIRE(w.measure.cycles >= 6);
    CHECK(w.measure.foot[0].stances == w.measure.cycles);
    CHECK(w.measure.foot[1].stances == w.measure.cycles);
    // Where the blended warp puts the events: u^-1 of the registered phases (0 for the left toe-off).
    const auto reg = keytime_walker_options().event_phases;
    const double lto = 0, lhs = keytime_inverse(w.lib, w.blend, reg[0]), rto = keytime_inverse(w.lib, w.blend, reg[1]),
                 rhs = keytime_inverse(w.lib, w.blend, reg[2]);
    MESSAGE("blended events (time phase): left heel strike " << lhs << ", right toe-off " << rto << ", right heel strike "
                                                             << rhs);
    // ... which are not the registered phases themselves (the test would pass without the runtime warp otherwise).
    CHECK(std::abs(lhs - reg[0]) > 0.04);
    CHECK(std::abs(rto - reg[1]) > 0.03);
    // Frame k of the output (detected at time k dt) is the pose after step k + 1, whose time phase is phase[k].
    auto phase_at = [&](double t) {
        const std::size_t k = std::min(w.phase.size() - 1, static_cast<std::size_t>(std::max(0.0, std::round(t / w.frame_time))));
        return w.phase[k];
    };
    auto check_events = [&](const std::vector<double>& times, double expected, const std::string& what) {
        std::size_t n = 0;
        for (double t : times) {
            if (t < 1.5) continue;  // after the first cycle
            INFO(what << " at t = " << t << ", phase " << phase_at(t) << ", expected " << expected);
            CHECK(keytime_circular(phase_at(t), expected) < 0.03);
            ++n;
        }
        CHECK(n >= 5);
    };
    check_events(w.gait.left.toe_offs, lto, "left toe-off");
    check_events(w.gait.left.heel_strikes, lhs, "left heel strike");
    check_events(w.gait.right.toe_offs, rto, "right toe-off");
    check_events(w.gait.right.heel_strikes, rhs, "right heel strike");
}

TEST_CASE("keytime: a cycle without gait events gets the identity warp, bit-identical to no registration") {
    auto stand = kt::synthesize_walk({0, 0, 0}, "stand");
    REQUIRE(stand.ok());
    auto walk = kt::synthesize_walk({1.0, 0, 0}, "walk");
    REQUIRE(walk.ok());
    loco::motion_library<double> libs[2];
    for (int reg = 0; reg < 2; ++reg) {
        kt::builder_options bo;
        bo.register_events = reg == 1;
        kt::library_builder<double> builder(bo);
        kt::builder_clip cs;
        cs.name = "stand";
        cs.clip = &stand->clip;
        cs.has_cycle = true;
        cs.t0 = 0.1;
        cs.t1 = 0.1 + stand->period;
        REQUIRE(builder.add(cs).ok());
        auto lib = builder.finish();
        REQUIRE(lib.ok());
        libs[reg] = *lib;
    }
    CHECK(libs[1].sample(0).warp.empty());
    CHECK(!libs[1].registered());
    CHECK(libs[0].data().coefficients == libs[1].data().coefficients);
    CHECK(libs[0].data().trends == libs[1].data().trends);
    // With the builder's defaults (set for real clips) the plain walker keeps the events that fit their order,
    // near the identity.
    kt::library_builder<double> on, off_builder([] {
        kt::builder_options o;
        o.register_events = false;
        return o;
    }());
    kt::builder_clip cw;
    cw.name = "walk";
    cw.clip = &walk->clip;
    REQUIRE(on.add(cw).ok());
    REQUIRE(off_builder.add(cw).ok());
    auto l_on = on.finish(), l_off = off_builder.finish();
    REQUIRE(l_on.ok());
    REQUIRE(l_off.ok());
    REQUIRE(!l_on->sample(0).warp.empty());
    for (const auto& k : l_on->sample(0).warp) {
        MESSAGE("plain walker event at time phase " << k.time << " -> registered " << k.registered);
        CHECK(std::abs(k.time - k.registered) < 0.08);
    }
}
