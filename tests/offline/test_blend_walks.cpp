// Blends stay walks: the commands whose blends mix samples of opposite gaits (forward with backward walking near
// v = 0, the diagonal left with the diagonal right step on a straight command, side steps and turns on the spot
// between opposite directions) are run through the controller (60 fps, input filter and foot lock on, as
// `loco quality` runs its scripts) and graded by the measures detected in the output pose
// (offline/quality_measures.hpp): stances per cycle, duty factor, torso tilt and ankle reach against the raw clips
// of the same library (offline/quality.hpp, grade_motion). On the synthetic library, and on each real library built
// as `loco build` builds it (every cycle, each clip's mirror) when the shared mocap folder is there. Each case states
// whether it walks; the cases that do not are the findings of docs/quality.md ("Blends that do not walk").
#include <loco/offline/library_builder.hpp>
#include <loco/offline/quality.hpp>
#include <loco/offline/standing.hpp>
#include <loco/offline/synthetic_library.hpp>
#include <loco/offline/synthetic_walker.hpp>
#include <loco/runtime/foot_lock.hpp>

#include "support/clip_library.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace bw_off = loco::offline;

// One risky command: (v, omega, v_lateral) as planning::command (v < 0 walking backwards), held for 10 s.
struct bw_case {
    const char* name;
    double v, omega, v_lateral;
    bool backward_only;  // only on libraries with backward samples
};

const bw_case k_bw_cases[] = {
    {"forward/backward v = 0", 0.0, 0, 0, true},
    {"forward/backward v = +0.3", 0.3, 0, 0, true},
    {"forward/backward v = -0.3", -0.3, 0, 0, true},
    {"diagonals left/right: straight 1.0", 1.0, 0, 0, false},
    {"diagonals left/right: straight 1.2", 1.2, 0, 0, false},
    {"side step left 0.3", 0.3, 0, 0.3, false},
    {"side step right 0.3", 0.3, 0, -0.3, false},
    {"side steps left/right: 0.1 left", 0.1, 0, 0.1, false},
    {"turn on the spot left 0.5", 0, 0.5, 0, false},
    {"turn on the spot right 0.5", 0, -0.5, 0, false},
    {"turns on the spot left/right: 0.25 left", 0, 0.25, 0, false},
};

struct bw_outcome {
    bool walks = false;
    std::string text;  // measures, failed rules, the blend
};

// The controller's blend on the last frame, as "name 0.73 + name 0.27".
std::string bw_blend_text(const loco::motion_library<double>& lib, const loco::blend_weights<double>& b) {
    std::ostringstream s;
    s.precision(2);
    for (int i = 0; i < b.count; ++i) {
        if (b.weights[static_cast<std::size_t>(i)] < 0.01) continue;
        std::string n = lib.sample(static_cast<std::size_t>(b.samples[static_cast<std::size_t>(i)])).name;
        const std::size_t slash = n.rfind('/');
        if (slash != std::string::npos) n = n.substr(slash + 1);
        s << (s.tellp() > 0 ? " + " : "") << n << " " << std::fixed << b.weights[static_cast<std::size_t>(i)];
    }
    return s.str();
}

// Runs one case and grades it: it walks when the stances, duty, tilt and reach rules pass and it walks for >= 1 s.
bw_outcome bw_run(const loco::motion_library<double>& lib, const loco::control_space<double>& space,
                  const loco::foot_locked_controller<double>& ctrl, const bw_off::raw_baseline& base, const bw_case& c) {
    bw_off::command_script s;
    s.name = c.name;
    s.commands = {loco::planning::command{0, c.v, c.omega, c.v_lateral}};
    s.duration = 10;
    auto recs = bw_off::run_script(ctrl, s, 60);
    REQUIRE_MESSAGE(recs.ok(), recs.err().to_string());
    const auto& rec = recs->front();
    const loco::motion_clip m = bw_off::quality_motion(rec, lib.skeleton().hierarchy);
    auto q = bw_off::measure_motion(m, c.name, &s.commands, rec.frame_time);
    REQUIRE_MESSAGE(q.ok(), q.err().to_string());
    bw_off::mark_hull(*q, space);
    const auto rules = bw_off::grade_motion(*q, base);
    bw_outcome out;
    out.walks = q->gait.walking_time >= 1.0;
    std::string failed;
    for (auto r : {bw_off::quality_rule::stances, bw_off::quality_rule::duty, bw_off::quality_rule::tilt, bw_off::quality_rule::reach})
        if (!rules[static_cast<std::size_t>(r)].pass) {
            out.walks = false;
            failed += std::string(failed.empty() ? "" : ", ") + bw_off::to_string(r);
        }
    char b[320];
    std::snprintf(b, sizeof b,
                  "walking %.1f s, %zu cycles, stances per cycle %.2f / %.2f, duty %.2f / %.2f, tilt p99 %.1f deg "
                  "(raw max %.1f), reach %.2f (raw max %.2f)%s%s",
                  q->gait.walking_time, q->gait.cycles, q->gait.foot[0].stances_per_cycle, q->gait.foot[1].stances_per_cycle,
                  q->gait.foot[0].duty, q->gait.foot[1].duty, q->posture.tilt_p99_deg, base.tilt_max_deg, q->posture.reach_max,
                  base.reach_max, failed.empty() ? "" : "; fails ", failed.c_str());
    out.text = b;
    const auto& last = rec.frames.back().report;
    out.text += std::string("; ") + (last.status == loco::locate_status::inside ? "inside" : "outside the hull, projected") +
                ": " + bw_blend_text(lib, last.blend);
    return out;
}

// Runs every case on a library; `expect_fail` names the cases known not to walk there (docs/quality.md). Each case
// must walk, or fail exactly when it is listed; the command 0 on a library with a standing sample
// (offline::has_standing_sample) must stand instead.
void bw_check_library(const std::string& label, const loco::motion_library<double>& lib, const bw_off::raw_baseline& base,
                      const std::vector<std::string>& expect_fail) {
    const loco::control_space_options<double> so = loco::control_space_options_for(lib);
    const bool backward = so.parametrization == loco::control_parametrization::signed_forward;
    const bool stands = bw_off::has_standing_sample(lib.data());
    auto space = loco::control_space<double>::build(lib, so);
    REQUIRE_MESSAGE(space.ok(), space.err().to_string());
    loco::controller_options<double> co;
    co.foot_lock.enabled = true;
    auto ctrl = loco::foot_locked_controller<double>::create(lib, *space, co);
    REQUIRE_MESSAGE(ctrl.ok(), ctrl.err().to_string());
    for (const bw_case& c : k_bw_cases) {
        if (c.backward_only && !backward) continue;
        const bw_outcome o = bw_run(lib, *space, *ctrl, base, c);
        const bool stop = c.v == 0 && c.omega == 0 && c.v_lateral == 0;
        const std::string what = label + ", " + c.name + ": ";
        if (stop && stands) {
            MESSAGE(what << std::string(o.walks ? "WALKS" : "stands") << " (a stop on a library that stands); " << o.text);
            CHECK_MESSAGE(!o.walks, what << "a stop walks on a library with a standing sample");
            continue;
        }
        const bool listed = std::find(expect_fail.begin(), expect_fail.end(), std::string(c.name)) != expect_fail.end();
        const std::string verdict = std::string(o.walks ? "walks" : "DOES NOT WALK") + (listed ? " (listed)" : "");
        MESSAGE(what << verdict << "; " << o.text);
        CHECK_MESSAGE(o.walks != listed, what << std::string(listed ? "listed as not walking, but walks" : "does not walk"));
    }
}

bw_off::raw_baseline bw_baseline(const std::vector<loco::motion_clip>& clips) {
    std::vector<bw_off::motion_measures> raw;
    for (const auto& c : clips) {
        auto m = bw_off::measure_motion(c, "raw");
        REQUIRE_MESSAGE(m.ok(), m.err().to_string());
        raw.push_back(std::move(*m));
    }
    return bw_off::baseline_of(raw);
}

}  // namespace

TEST_CASE("blends stay walks: the synthetic library") {
    auto lib = bw_off::build_synthetic_library<double>();
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    std::vector<loco::motion_clip> raw;
    for (const auto& sp : bw_off::default_synthetic_set()) {
        auto c = bw_off::synthesize_walk(sp.command, sp.name);
        REQUIRE(c.ok());
        if (!c->standing) raw.push_back(c->clip);
    }
    bw_check_library("synthetic", *lib, bw_baseline(raw), {});
}

TEST_CASE("blends stay walks: the real libraries") {
    const std::string dir = loco_test::mocap_dir();
    if (dir.empty()) {
        MESSAGE("SKIPPED: mocap folder not found (set LOCO_MOCAP_DIR); blends of the real libraries not run");
        return;
    }
    struct real_set {
        const char* label;
        std::vector<std::string> files;
        std::vector<std::string> expect_fail;
    };
    std::vector<std::string> diagonals;
    for (const auto& f : loco_test::bvh_files(dir + "/bandai"))
        if (f.find("walk-left") != std::string::npos || f.find("walk-right") != std::string::npos) diagonals.push_back(f);
    // The listed cases (docs/quality.md, "Blends that do not walk"): on Bandai normal the turns on the spot lie far
    // outside the hull and project next to the standing vertex (93-98 % standing).
    const std::vector<real_set> sets = {
        {"Bandai (10 clips)", loco_test::bvh_files(dir + "/bandai"), {}},
        {"Bandai without walk-back (9 clips)", loco_test::bvh_files(dir + "/bandai", "walk-back"), {}},
        {"Bandai diagonal steps only (4 clips)", diagonals, {}},
        {"Bandai normal (42 clips)", loco_test::bvh_files(dir + "/bandai_normal"),
         {"turn on the spot left 0.5", "turn on the spot right 0.5", "turns on the spot left/right: 0.25 left"}},
        {"CMU 16", loco_test::bvh_files(dir + "/cmu16_retarget30"), {}},
        {"CMU 07", loco_test::bvh_files(dir + "/cmu_cgspeed", "16_"), {}},
    };
    for (const auto& s : sets) {
        REQUIRE(!s.files.empty());
        const auto b = loco_test::build_as_tool(s.files);
        MESSAGE(std::string(s.label) << ": " << b.lib.sample_count() << " samples");
        bw_check_library(s.label, b.lib, bw_baseline(b.clips), s.expect_fail);
    }
}
