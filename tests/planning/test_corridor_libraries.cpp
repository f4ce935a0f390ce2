// The corridor (paper Fig. 12) on every library that turns: both walkers' ground points stay 0.15 m inside the walls
// and 0.5 m apart. The synthetic library and a turning library without lateral samples always; the shared real
// libraries (built as `loco build` builds them by default) when the clips are present.
#include <loco/offline/library_builder.hpp>
#include <loco/offline/synthetic_library.hpp>
#include <loco/io/motion_output.hpp>
#include <loco/offline/quality.hpp>
#include <loco/offline/quality_measures.hpp>
#include <loco/planning/scenarios.hpp>
#include <loco/runtime/foot_lock.hpp>

#include "runtime/controller_fixture.hpp"
#include "support/clip_library.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

namespace lpc = loco::planning;

struct corridor_figures {
    double clearance[2] = {1e9, 1e9};  // m, A and B: smallest signed wall clearance of the ground point
    double closest = 1e9;              // m, smallest distance between A's and B's ground points
    std::vector<std::string> plan;
};

corridor_figures run_corridor(const loco::motion_library<double>& lib, bool feasible, bool foot_lock = true) {
    corridor_figures r;
    const loco::control_space<double> cs = loco_test::space_of(lib);
    loco::controller_options<double> co;
    co.foot_lock.enabled = foot_lock;
    auto ctrl = loco::foot_locked_controller<double>::create(lib, cs, co);
    REQUIRE_MESSAGE(ctrl.ok(), ctrl.err().to_string());
    const lpc::scenario sc = lpc::corridor_scenario();
    lpc::scenario_run_options ro;
    ro.feasible = feasible;
    lpc::feasible_path_report rep;
    ro.report = &rep;
    auto run = lpc::run_scenario(ctrl.value(), sc, ro);
    REQUIRE_MESSAGE(run.ok(), run.err().to_string());
    const auto& recs = run.value();
    REQUIRE(recs.size() == 2);
    for (std::size_t a = 0; a < 2; ++a)
        for (const auto& f : recs[a].frames)
            r.clearance[a] = std::min(r.clearance[a], lpc::wall_clearance(sc, f.ground.x, f.ground.y));
    for (std::size_t f = 0; f < recs[0].frames.size(); ++f)
        r.closest = std::min(r.closest, std::hypot(recs[0].frames[f].ground.x - recs[1].frames[f].ground.x,
                                                   recs[0].frames[f].ground.y - recs[1].frames[f].ground.y));
    r.plan = rep.changes;
    return r;
}

void check_corridor(const loco::motion_library<double>& lib, const std::string& name) {
    const corridor_figures f = run_corridor(lib, true);
    for (const auto& line : f.plan) MESSAGE(name << " plan: " << line);
    MESSAGE(name << ": wall clearance A " << f.clearance[0] << " m, B " << f.clearance[1] << " m; closest A-B "
                 << f.closest << " m");
    CAPTURE(name);
    CHECK(f.clearance[0] >= 0.15);
    CHECK(f.clearance[1] >= 0.15);
    CHECK(f.closest >= 0.5);
}

}  // namespace

TEST_CASE("corridor: the synthetic library keeps both walkers inside the walls and apart") {
    auto lib = loco::offline::build_synthetic_library<double>();
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    check_corridor(lib.value(), "synthetic");
}

TEST_CASE("corridor: a library that turns but has no lateral samples detours A's side steps and stays inside") {
    // Walks at 0.6 to 1.4 m/s turning up to 0.7 rad/s, never sideways (as the CMU-16 clips).
    loco_test::analytic_options o;
    o.joint_channels = 12;
    o.harmonics = 2;
    o.smooth = true;
    for (double v : {0.6, 1.0, 1.4})
        for (double om : {-0.7, 0.0, 0.7}) o.points.push_back({v, om, 0.0});
    const auto lib = loco_test::analytic_library<double>(o);
    const corridor_figures before = run_corridor(lib, false, false);
    MESSAGE("no lateral samples, paths as written: clearance A " << before.clearance[0] << " B " << before.clearance[1]
                                                                 << ", closest " << before.closest);
    const corridor_figures after = run_corridor(lib, true, false);
    for (const auto& line : after.plan) MESSAGE("plan: " << line);
    MESSAGE("no lateral samples, feasible paths: clearance A " << after.clearance[0] << " B " << after.clearance[1]
                                                               << ", closest " << after.closest);
    // The paths as written cannot be walked: the follower's lateral commands are projected away, B's 1 m turn needs
    // 0.9 rad/s, B's stop is clamped onto a walk. The feasible paths are walked inside the walls and apart.
    CHECK((std::min(before.clearance[0], before.clearance[1]) < 0.15 || before.closest < 0.5));
    CHECK(after.clearance[0] >= 0.15);
    CHECK(after.clearance[1] >= 0.15);
    CHECK(after.closest >= 0.5);
    bool detour = false, wider = false;
    for (const auto& line : after.plan) {
        detour = detour || (line.rfind("A:", 0) == 0 && line.find("detour") != std::string::npos);
        wider = wider || (line.rfind("B:", 0) == 0 && line.find("widened") != std::string::npos);
    }
    CHECK(detour);
    CHECK(wider);
}

TEST_CASE("corridor: the real libraries keep both walkers inside the walls and apart") {
    LOCO_REQUIRE_MOCAP(dir);
    struct set {
        const char* name;
        std::string folder;
        const char* exclude;
    };
    const std::vector<set> sets{{"Bandai (10)", dir + "/bandai", ""},
                                {"Bandai without walk-back (9)", dir + "/bandai", "walk-back"},
                                {"Bandai normal (42)", dir + "/bandai_normal", ""},
                                {"CMU-16 (11)", dir + "/cmu16_retarget30", ""}};
    for (const auto& s : sets) {
        const auto files = loco_test::bvh_files(s.folder, s.exclude);
        if (files.empty()) {
            MESSAGE("SKIPPED: no clips in " << s.folder);
            continue;
        }
        for (bool mirror : {true, false}) {
            const auto lib = loco_test::build_as_tool(files, mirror).lib;
            check_corridor(lib, std::string(s.name) + (mirror ? ", mirrored" : ", --mirror off") + " (" +
                                    std::to_string(lib.sample_count()) + " samples)");
        }
    }
}

namespace {

// B's stop on `lib` (its standing sample): still (ground speed under 2 cm/s) for at least 1.5 s of the 3 s
// stop, blended (almost) only from the standing sample, then walking on, with no pop.
void check_b_stops(const loco::motion_library<double>& lib, const std::string& name) {
    int standing = -1;
    for (std::size_t i = 0; i < lib.sample_count(); ++i)
        if (std::abs(lib.sample(i).v) < 1e-3 && std::abs(lib.sample(i).omega) < 1e-3 && std::abs(lib.sample(i).v_lateral) < 1e-3)
            standing = static_cast<int>(i);
    REQUIRE_MESSAGE(standing >= 0, name);
    auto cs = loco::control_space<double>::build(lib);
    REQUIRE(cs.ok());
    loco::controller_options<double> co;
    co.foot_lock.enabled = true;
    auto ctrl = loco::foot_locked_controller<double>::create(lib, cs.value(), co);
    REQUIRE_MESSAGE(ctrl.ok(), ctrl.err().to_string());
    auto run = lpc::run_scenario(ctrl.value(), lpc::corridor_scenario());
    REQUIRE_MESSAGE(run.ok(), run.err().to_string());
    const auto& b = run.value()[1];
    std::size_t still = 0, longest = 0, standing_frames = 0;
    double after = 0;
    for (std::size_t f = 1; f < b.frames.size(); ++f) {
        const double speed = std::hypot(b.frames[f].ground.x - b.frames[f - 1].ground.x,
                                        b.frames[f].ground.y - b.frames[f - 1].ground.y) / b.frame_time;
        still = speed < 0.02 ? still + 1 : 0;
        longest = std::max(longest, still);
        if (still > 0) {
            double w = 0;
            for (int k = 0; k < b.frames[f].report.blend.count; ++k)
                if (b.frames[f].report.blend.samples[static_cast<std::size_t>(k)] == standing)
                    w += b.frames[f].report.blend.weights[static_cast<std::size_t>(k)];
            standing_frames += w > 0.9 ? 1 : 0;
        }
        if (longest > 60 && still == 0) after = std::max(after, speed);
    }
    INFO(name);
    MESSAGE(name << ": B stands still for " << static_cast<double>(longest) / 60.0 << " s (" << standing_frames
                 << " frames on the standing sample '" << lib.sample(static_cast<std::size_t>(standing)).name
                 << "'), then walks at up to " << after << " m/s");
    CHECK(longest >= 90);             // at least 1.5 s of the 3 s stop
    CHECK(standing_frames >= 90);
    CHECK(after > 0.9);               // and walks on
    auto clip = loco::recording_to_clip(b, lib);
    REQUIRE(clip.ok());
    const auto p = loco::offline::pops(clip.value());
    MESSAGE("largest joint turn between frames: " << p.max_turn_deg << " deg (" << p.worst_joint << ")");
    CHECK(p.frames == 0);
}

}  // namespace

TEST_CASE("corridor: on a library with a standing sample B stops, stands on the standing cycle and starts again without a pop") {
    auto lib = loco::offline::build_synthetic_library<double>();
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    check_b_stops(lib.value(), "synthetic");
}

TEST_CASE("corridor: on the real libraries B stops on the derived standing sample and starts again without a pop") {
    LOCO_REQUIRE_MOCAP(dir);
    // Libraries with turning samples (CMU 07 walks straight only: B cannot make its turn to the stop).
    const std::vector<std::pair<const char*, std::string>> sets{{"CMU-16 (11)", dir + "/cmu16_retarget30"},
                                                                {"Bandai without walk-back (9)", dir + "/bandai"}};
    for (const auto& s : sets) {
        const std::vector<std::string> files = loco_test::bvh_files(s.second, "walk-back");
        if (files.empty()) {
            MESSAGE("SKIPPED: no clips in " << s.second);
            continue;
        }
        const auto lib = loco_test::build_as_tool(files, true).lib;
        bool derived = false;
        for (std::size_t i = 0; i < lib.sample_count(); ++i) derived = derived || lib.sample(i).name == "standing (derived)";
        CHECK(derived);
        check_b_stops(lib, s.first);
    }
}

TEST_CASE("corridor: on the CMU cgspeed 07 library (a nearly one-dimensional hull) does not pop") {
    LOCO_REQUIRE_MOCAP(dir);
    const auto files = loco_test::bvh_files(dir + "/cmu_cgspeed", "16_");
    REQUIRE(files.size() == 4);
    const auto b = loco_test::build_as_tool(files);
    auto space = loco::control_space<double>::build(b.lib, loco::control_space_options_for(b.lib));
    REQUIRE_MESSAGE(space.ok(), space.err().to_string());
    loco::controller_options<double> co;
    co.foot_lock.enabled = true;
    auto ctrl = loco::foot_locked_controller<double>::create(b.lib, *space, co);
    REQUIRE_MESSAGE(ctrl.ok(), ctrl.err().to_string());
    namespace off = loco::offline;
    const auto scripts = off::standard_scripts();
    const auto* sc = off::find_script(scripts, "corridor");
    REQUIRE(sc != nullptr);
    auto recs = off::run_script(*ctrl, *sc, 60);
    REQUIRE_MESSAGE(recs.ok(), recs.err().to_string());
    for (const auto& rec : *recs) {
        auto m = off::measure_motion(off::quality_motion(rec, b.lib.skeleton().hierarchy), "corridor " + rec.name, nullptr, rec.frame_time);
        REQUIRE_MESSAGE(m.ok(), m.err().to_string());
        MESSAGE("corridor " << rec.name << ": " << m->pops.frames << " pop frames, largest turn " << m->pops.max_turn_deg
                            << " deg (" << m->pops.worst_joint << ", frame " << m->pops.worst_frame << ")");
        CHECK(m->pops.frames == 0);
    }
}
