// offline/quality_measures.hpp and offline/quality.hpp: each measure on a hand-computed case, then on motions with
// known failures generated from the synthetic walker (a dragging stance foot, a tilted body, a foot that never lifts,
// a pop, a tilted floor) — each flagged by its measure and its rule — on the plain walker and the raw clips (when the
// shared mocap folder is there), which pass; leave-one-out fidelity on a library linear in the velocity; the rules
// on a small synthetic library's output.
#include <loco/io/bvh.hpp>
#include <loco/offline/quality.hpp>
#include <loco/runtime/foot_lock.hpp>

#include "support/clip_library.hpp"
#include "support/quality_fixture.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

constexpr double k_pi = 3.14159265358979323846;

using loco::offline::motion_measures;
using loco::offline::quality_rule;

motion_measures measured_motion(const loco::motion_clip& m, const std::vector<loco::planning::command>* script = nullptr) {
    auto r = loco::offline::measure_motion(m, "fixture", script);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    return std::move(r).value();
}

const loco::offline::rule_result& rule_of(const std::vector<loco::offline::rule_result>& v, quality_rule r) {
    return v[static_cast<std::size_t>(r)];
}

// The synthetic walker's own clips at a few speeds and turns: the baseline the fixtures are graded against.
loco::offline::raw_baseline walker_baseline() {
    std::vector<motion_measures> raw;
    for (const loco::offline::walker_command c : {loco::offline::walker_command{0.8, 0, 0}, loco::offline::walker_command{1.0, 0, 0},
                                                  loco::offline::walker_command{1.4, 0, 0}, loco::offline::walker_command{1.0, 0.5, 0},
                                                  loco::offline::walker_command{0.8, -0.5, 0}})
        raw.push_back(measured_motion(loco_test::walker_motion(c, 4)));
    return loco::offline::baseline_of(raw);
}

// A one-joint library: root (6 DOFs, the pelvis: identity base rotation, height 0.95 m) + joint "j" at (0, 0.5, 0)
// (3 rotation channels X, Y, Z, so R_j = Rx(j.x) Ry(j.y) Rz(j.z)) with an end site at k_line_end_site; samples on the
// line v = 0.5, 1, 1.5, 2 with channel j.x = v (rad, constant) and j.y = 0.2 v sin(2 pi u): linear in the velocity,
// so that blending neighbours reproduces a sample exactly. Pelvis-relative points: j at (0, 0.5, 0) and the end site
// at (0, 0.5, 0) + R_j k_line_end_site.
const Eigen::Vector3d k_line_end_site(0.1, 0.2, 0.3);
loco::motion_library<double> line_library() {
    using ct = loco::channel_type;
    loco::skeleton s;
    const int root = *s.add_joint("root", -1, Eigen::Vector3d::Zero(),
                                  {ct::x_position, ct::y_position, ct::z_position, ct::z_rotation, ct::x_rotation, ct::y_rotation});
    const int j = *s.add_joint("j", root, Eigen::Vector3d(0, 0.5, 0), {ct::x_rotation, ct::y_rotation, ct::z_rotation});
    s.set_end_site(j, k_line_end_site);
    loco::motion_library_data<double> d;
    d.skeleton = loco::library_skeleton::from(s);
    const char* rn[6] = {"residual.forward", "residual.left", "residual.up", "residual.yaw", "residual.pitch", "residual.roll"};
    for (std::size_t k = 0; k < 6; ++k) d.channels.push_back({static_cast<loco::channel_kind>(k), -1, rn[k]});
    for (int k = 0; k < 3; ++k) d.channels.push_back({loco::channel_kind::joint, 6 + k, "j." + std::to_string(k)});
    d.root_rotation_order = "ZXY";
    d.harmonics = 2;
    const std::size_t rows = 5, C = 9;
    for (double v : {0.5, 1.0, 1.5, 2.0}) {
        loco::sample_info<double> si;
        si.name = "v" + std::to_string(v);
        si.v = si.v_forward = v;
        si.period = 1;
        d.samples.push_back(si);
        std::vector<double> c(rows * C, 0.0);
        c[0 * C + 2] = 0.95;     // pelvis height
        c[0 * C + 6] = v;        // a0/2 of j.x
        c[2 * C + 7] = 0.2 * v;  // b1 of j.y
        d.coefficients.insert(d.coefficients.end(), c.begin(), c.end());
        d.trends.insert(d.trends.end(), C, 0.0);
    }
    auto lib = loco::motion_library<double>::create(std::move(d));
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    return std::move(lib).value();
}

}  // namespace

TEST_CASE("foot skating: a hand-computed case, the height weight, a tilted ground") {
    using loco::offline::foot_skating;
    using loco::offline::ground_plane;
    const double H = 0.033, dt = 0.1;
    // Pairs: (0 -> 1) flat on the ground, d = 1 cm, weight 1; (1 -> 2) mean height H/2, d = 2 cm, weight 2 - sqrt(2);
    // (2 -> 3) mean height H: no weight; (3 -> 4) height H/2 but no displacement.
    const std::vector<Eigen::Vector3d> toe{{0, 0, 0}, {0.01, 0, 0}, {0.01, 0.02, H}, {0.05, 0.02, H}, {0.05, 0.02, 0}};
    const double expected = (0.01 + 0.02 * (2 - std::sqrt(2.0))) / 4 / dt * 100;  // cm/s
    CHECK(foot_skating(toe, ground_plane{}, dt, H) == doctest::Approx(expected).epsilon(1e-12));
    CHECK(expected == doctest::Approx(5.42893).epsilon(1e-5));
    // Below the ground counts as on it (weight 1, not more).
    std::vector<Eigen::Vector3d> low = toe;
    for (auto& p : low) p.z() -= 0.05;
    CHECK(foot_skating(low, ground_plane{}, dt, H) == doctest::Approx((0.01 + 0.02 + 0.04) / 4 / dt * 100).epsilon(1e-12));
    // A toe dragged at 0.2 m/s along a floor tilted by 1 degree reads 20 cm/s against that floor's plane, and less
    // against a level one as it climbs out of the H band.
    const double a = std::tan(k_pi / 180);
    std::vector<Eigen::Vector3d> drag;
    for (int k = 0; k <= 200; ++k) drag.emplace_back(0.2 * k * dt, 0.0, a * 0.2 * k * dt);
    CHECK(foot_skating(drag, ground_plane{a, 0, 0}, dt, H) == doctest::Approx(20).epsilon(1e-9));
    CHECK(foot_skating(drag, ground_plane{}, dt, H) < 10);
    // Too short to have a pair.
    CHECK(foot_skating({{0, 0, 0}}, ground_plane{}, dt, H) == 0);
}

TEST_CASE("the plain synthetic walker passes every measure; the fixtures' failures are each flagged") {
    using namespace loco::offline;
    const raw_baseline base = walker_baseline();
    const std::vector<loco::planning::command> script{{0, 1.0, 0, 0}};
    const motion_measures plain = measured_motion(loco_test::walker_motion(), &script);
    const auto plain_rules = grade_motion(plain, base);
    MESSAGE("walker: skating " << plain.skating.overall << " cm/s (baseline median " << base.skating_median << "), duty "
                               << plain.gait.foot[0].duty << " / " << plain.gait.foot[1].duty << ", tilt p99 "
                               << plain.posture.tilt_p99_deg << ", reach " << plain.posture.reach_max);
    // Skating is held to the median of walker clips like this one: within 10 % of it.
    for (const auto& r : plain_rules)
        if (r.rule != quality_rule::skating) CHECK_MESSAGE(r.pass, std::string(to_string(r.rule)) << ": " << r.detail);
    CHECK(plain.skating.overall <= 1.1 * base.skating_median);
    CHECK(plain.skating.overall < 3);
    // The walker stands 60 % of each cycle by construction and has one stance per foot per cycle.
    CHECK(plain.gait.cycles >= 6);
    // The measured contact also covers the start of the walker's swing, whose toe speed rises linearly from zero
    // at toe-off and stays below the contact speed threshold for a while.
    for (const auto& f : plain.gait.foot) {
        CHECK(f.stances == plain.gait.cycles);
        CHECK(f.duty >= 0.6);
        CHECK(f.duty <= 0.75);
    }
    CHECK(plain.gait.standstill_time == 0);
    CHECK(plain.pops.frames == 0);
    CHECK(plain.posture.tilt_max_deg < 10);
    // Tracking: the walker's cycles measure its own command within 2 %, a command 0.2 m/s faster fails by 0.2.
    REQUIRE(plain.tracking.size() >= 5);
    for (const auto& c : plain.tracking) {
        CHECK(c.t0 >= 1.0);
        CHECK(std::abs(c.error[0]) <= 0.02);
        CHECK(tracked_cycle_passes(c));
    }
    const std::vector<loco::planning::command> faster{{0, 1.2, 0, 0}};
    const motion_measures off_cmd = measured_motion(loco_test::walker_motion(), &faster);
    for (const auto& c : off_cmd.tracking) {
        CHECK(c.error[0] == doctest::Approx(-0.2).epsilon(0.1));
        CHECK_FALSE(tracked_cycle_passes(c));
    }
    CHECK_FALSE(rule_of(grade_motion(off_cmd, base), quality_rule::tracking).pass);
    // A command that changes: only the cycles that start 1 s after the change and end before the next are tracked.
    const std::vector<loco::planning::command> changing{{0, 1.0, 0, 0}, {4, 1.0, 0, 0}};
    const motion_measures ch = measured_motion(loco_test::walker_motion(), &changing);
    for (const auto& c : ch.tracking) CHECK((c.t1 < 4 || c.t0 >= 5));
    CHECK(ch.tracking.size() < plain.tracking.size());

    SUBCASE("the stances rule needs cycles that cover the walking") {
        // The same figures with the cycles found in only a short part of the walk: not a walk.
        motion_measures m = plain;
        m.gait.cycles = 1;
        m.gait.cycled_time = plain.gait.cycled_time / static_cast<double>(plain.gait.cycles);
        for (auto& f : m.gait.foot) f.stances = 1;
        CHECK_FALSE(rule_of(grade_motion(m, base), quality_rule::stances).pass);
        m.gait.walking_time = m.gait.cycled_time * 2.5;  // one cycle and part of one at each end
        CHECK(rule_of(grade_motion(m, base), quality_rule::stances).pass);
    }
    SUBCASE("a stance foot that drags") {
        const double u = 0.3;  // m/s
        const motion_measures m = measured_motion(loco_test::dragging_walk(u));
        MESSAGE("drag: skating " << m.skating.overall << " cm/s vs " << plain.skating.overall);
        // Each planted frame pair now moves by u dt at a height weight near 1, for about 60 % of the cycle.
        CHECK(m.skating.overall > 0.5 * u * 100);
        CHECK(m.skating.overall > plain.skating.overall + 0.4 * u * 100);
        CHECK_FALSE(rule_of(grade_motion(m, base), quality_rule::skating).pass);
    }
    SUBCASE("a body tilted 35 degrees") {
        const motion_measures m = measured_motion(loco_test::tilted_walk(35));
        CHECK(m.posture.tilt_p99_deg > 34);
        CHECK(m.posture.tilt_max_deg < 40);
        const auto rules = grade_motion(m, base);
        CHECK_FALSE(rule_of(rules, quality_rule::tilt).pass);
        CHECK(rule_of(rules, quality_rule::stances).pass);  // the legs still walk
    }
    SUBCASE("a foot that never lifts") {
        const motion_measures m = measured_motion(loco_test::stuck_foot_walk());
        MESSAGE("stuck right foot: cycles " << m.gait.cycles << ", stances " << m.gait.foot[0].stances << " / "
                                           << m.gait.foot[1].stances << ", duty " << m.gait.foot[0].duty << " / "
                                           << m.gait.foot[1].duty << ", skating right " << m.skating.foot[1]);
        const auto rules = grade_motion(m, base);
        CHECK(m.gait.foot[1].stances != m.gait.cycles);
        CHECK_FALSE(rule_of(rules, quality_rule::stances).pass);
        CHECK(m.skating.foot[1] > 50);  // it is carried along the ground
        CHECK_FALSE(rule_of(rules, quality_rule::skating).pass);
    }
    SUBCASE("a pop") {
        const motion_measures m = measured_motion(loco_test::popping_walk(200, 40));
        CHECK(m.pops.frames == 2);  // into the pose and back out of it
        CHECK(m.pops.worst_joint == "LeftForeArm");
        CHECK(m.pops.max_turn_deg == doctest::Approx(40).epsilon(0.01));
        CHECK_FALSE(rule_of(grade_motion(m, base), quality_rule::pops).pass);
        // 15 degrees at 60 fps is below the threshold; at 120 fps the window is two frames, 20 degrees.
        CHECK(measured_motion(loco_test::popping_walk(200, 15)).pops.frames == 0);
        CHECK(plain.pops.threshold_deg == doctest::Approx(20));
        const motion_measures fast = measured_motion(loco_test::walker_motion({1.0, 0, 0}, 4, 120));
        CHECK(fast.pops.lag == 2);
        CHECK(fast.pops.threshold_deg == doctest::Approx(20));
        const motion_measures slow = measured_motion(loco_test::walker_motion({1.0, 0, 0}, 4, 30));
        CHECK(slow.pops.lag == 1);
        CHECK(slow.pops.threshold_deg == doctest::Approx(40));
    }
    SUBCASE("a floor tilted by 1 degree changes nothing") {
        const motion_measures m = measured_motion(loco_test::walk_on_tilted_floor(1));
        CHECK(m.ground_tilt_deg == doctest::Approx(1).epsilon(0.05));
        CHECK(m.skating.overall == doctest::Approx(plain.skating.overall).epsilon(0.05).scale(0.2));
        CHECK(m.gait.cycles == plain.gait.cycles);
        CHECK(m.posture.tilt_p99_deg < plain.posture.tilt_p99_deg + 1.5);
    }
    SUBCASE("a standstill is reported as such, not as a stance") {
        auto c = loco::offline::synthesize_walk({0, 0, 0}, "standing");
        REQUIRE(c.ok());
        const motion_measures m = measured_motion(c->clip);
        const double duration = c->clip.frame_time * static_cast<double>(c->clip.frame_count() - 1);
        CHECK(m.gait.standstill_time == doctest::Approx(duration).epsilon(0.05));
        CHECK(m.gait.cycles == 0);
        CHECK(m.gait.walking_time < 0.5);
        for (const auto& r : grade_motion(m, base)) CHECK(r.pass);
        CHECK_FALSE(rule_of(grade_motion(m, base), quality_rule::stances).applies);
    }
}

TEST_CASE("the raw clips pass the measures that have a fixed target") {
    LOCO_REQUIRE_MOCAP(dir);
    std::size_t clips = 0;
    for (const char* sub : {"cmu16_retarget30", "cmu_cgspeed", "bandai", "bandai_normal"}) {
        std::vector<motion_measures> raw;
        for (const auto& f : loco_test::bvh_files(dir + "/" + sub)) {
            loco::bvh_read_options ro;
            ro.leading_tpose = loco::bvh_tpose::detect;
            auto c = loco::read_bvh_file(f, ro);
            REQUIRE_MESSAGE(c.ok(), c.err().to_string());
            auto m = loco::offline::measure_motion(*c, f);
            REQUIRE_MESSAGE(m.ok(), m.err().to_string());
            const auto& g = m->gait;
            INFO(f);
            if (g.cycles > 0) {
                for (const auto& foot : g.foot) {
                    CHECK(std::abs(static_cast<double>(foot.stances) - static_cast<double>(g.cycles)) <= 1);
                    CHECK(foot.duty >= 0.5);
                    CHECK(foot.duty <= 0.8);
                }
            }
            CHECK(m->posture.tilt_max_deg < 20);
            CHECK(m->posture.reach_max < 0.75);
            // Raw captures have a few marker glitches (CMU toes and fingers): under 2 % of the frames.
            CHECK(static_cast<double>(m->pops.frames) <= 0.02 * static_cast<double>(c->frame_count()));
            CHECK(m->skating.overall < 60);
            raw.push_back(std::move(*m));
            ++clips;
        }
        if (raw.empty()) continue;
        const auto b = loco::offline::baseline_of(raw);
        MESSAGE(std::string(sub) << ": " << raw.size() << " clips, skating median " << b.skating_median << " cm/s (" << b.skating_min
                    << "-" << b.skating_max << "), tilt max " << b.tilt_max_deg << " deg, reach max " << b.reach_max
                    << ", duty " << b.duty_min << "-" << b.duty_max << ", pops " << b.pop_frames);
        // A stance foot dragged at 0.5 m/s skates more than these clips do on median.
        CHECK(b.skating_median < measured_motion(loco_test::dragging_walk(0.5)).skating.overall);
    }
    CHECK(clips > 0);
}

namespace {

constexpr double k_loo_pi = 3.14159265358979323846;

// The pelvis-relative points of line_library()'s pose at v and registered phase u, by hand (header comment).
std::vector<Eigen::Vector3d> loo_line_points(double v, double u) {
    const Eigen::Vector3d j(0, 0.5, 0);
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(v, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(0.2 * v * std::sin(2 * k_loo_pi * u), Eigen::Vector3d::UnitY()))
                                  .toRotationMatrix();
    return {j, j + r * k_line_end_site};
}

// sqrt(mean over 64 phases and both points of |a - b|^2) in cm, with b optionally turned by yaw about the vertical.
double loo_line_rms_cm(double va, double vb, double yaw_b = 0) {
    double ss = 0;
    for (int k = 0; k < 64; ++k) {
        const auto a = loo_line_points(va, k / 64.0), b = loo_line_points(vb, k / 64.0);
        for (std::size_t q = 0; q < 2; ++q) ss += (a[q] - Eigen::AngleAxisd(yaw_b, Eigen::Vector3d::UnitZ()) * b[q]).squaredNorm();
    }
    return 100 * std::sqrt(ss / 128);
}

loco::motion_library<double> loo_relabelled(const loco::motion_library<double>& lib, const std::vector<std::string>& names) {
    auto d = lib.data();
    for (std::size_t i = 0; i < names.size(); ++i) d.samples[i].name = names[i];
    auto r = loco::motion_library<double>::create(d);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    return std::move(r).value();
}

double& loo_coefficient(loco::motion_library_data<double>& d, std::size_t rows, std::size_t sample, std::size_t row, std::size_t col) {
    return d.coefficients[(sample * rows + row) * d.channels.size() + col];
}

}  // namespace

TEST_CASE("fidelity: pelvis-relative points of a cycle, against forward kinematics by hand") {
    using namespace loco::offline;
    const auto lib = line_library();
    loco::blend_weights<double> b;
    b.count = 1;
    b.weights[0] = 1;
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < 4; ++i)
        for (double u : {0.0, 0.1, 0.37, 0.9}) {
            b.samples[0] = i;
            pelvis_relative_points(lib, b, u, p);
            const auto ref = loo_line_points(0.5 * (i + 1), u);
            REQUIRE(p.size() == 2);
            for (std::size_t q = 0; q < 2; ++q) CHECK((p[q] - ref[q]).norm() < 1e-12);
        }
    b.samples[0] = 1;
    CHECK(pose_rms_cm(lib, b, lib, b) == 0.0);
    loco::blend_weights<double> c = b;
    c.samples[0] = 3;
    CHECK(pose_rms_cm(lib, b, lib, c) == doctest::Approx(loo_line_rms_cm(1.0, 2.0)).epsilon(1e-12));
}

TEST_CASE("fidelity: leave-one-out on a library linear in the velocity, against the nearest sample's pose in cm") {
    using namespace loco::offline;
    const auto lib = line_library();
    auto r = leave_one_out(lib);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    REQUIRE(r->samples.size() == 4);
    // The ends are outside the hull of the others; the middle samples are reproduced exactly by their neighbours.
    CHECK_FALSE(r->samples[0].inside);
    CHECK_FALSE(r->samples[3].inside);
    CHECK(std::isnan(r->samples[0].error_cm));
    CHECK(r->inside == 2);
    double base = 0;
    for (std::size_t i : {std::size_t(1), std::size_t(2)}) {
        const auto& x = r->samples[i];
        CHECK(x.inside);
        CHECK(x.left_out == 1);
        CHECK(x.error_cm < 1e-9);
        // The nearest remaining sample is 0.5 away in v, on one side or the other.
        const double v = 0.5 * static_cast<double>(i + 1);
        const double vn = x.nearest == lib.sample(i - 1).name ? v - 0.5 : v + 0.5;
        CHECK((x.nearest == lib.sample(i - 1).name || x.nearest == lib.sample(i + 1).name));
        CHECK(x.baseline_cm == doctest::Approx(loo_line_rms_cm(v, vn)).epsilon(1e-12));
        CHECK(x.baseline_cm > 1);
        base += x.baseline_cm / 2;
    }
    CHECK(r->mean_baseline_cm == doctest::Approx(base).epsilon(1e-12));
    CHECK(r->improvement == doctest::Approx(1.0).epsilon(1e-9));
    // The middle samples are halfway between their neighbours: weights 1/2 and 1/2; nothing for a phase shift to fix.
    for (std::size_t i : {std::size_t(1), std::size_t(2)}) {
        CHECK(r->samples[i].weight_square == doctest::Approx(0.5).epsilon(1e-9));
        CHECK(r->samples[i].best_shift == 0);
        CHECK(r->samples[i].shifted_error_cm < 1e-9);
    }
    CHECK(r->mean_weight_square == doctest::Approx(0.5).epsilon(1e-9));
}

TEST_CASE("fidelity: a cycle registered two phase steps late is found by the phase-shift diagnostic") {
    using namespace loco::offline;
    const auto lib = line_library();
    auto d = lib.data();
    const std::size_t rows = lib.rows();
    // Sample 1's j.y = 0.2 sin(2 pi (u + 2/64)): a1 = 0.2 sin(2 pi 2/64), b1 = 0.2 cos(2 pi 2/64).
    const double a = 2 * k_loo_pi * 2 / 64;
    loo_coefficient(d, rows, 1, 1, 7) = 0.2 * std::sin(a);
    loo_coefficient(d, rows, 1, 2, 7) = 0.2 * std::cos(a);
    auto late = loco::motion_library<double>::create(d);
    REQUIRE(late.ok());
    auto r = leave_one_out(*late);
    REQUIRE(r.ok());
    const auto& x = r->samples[1];
    REQUIRE(x.inside);
    CHECK(x.error_cm > 0.1);
    CHECK(x.best_shift == -2);
    CHECK(x.shifted_error_cm < 1e-9);
}

TEST_CASE("fidelity: a sample's own clip and its mirror are left out with it") {
    using namespace loco::offline;
    CHECK(loo_clip_of("walk") == "walk");
    CHECK(loo_clip_of("walk#3") == "walk");
    CHECK(loo_clip_of("walk (mirror)") == "walk");
    CHECK(loo_clip_of("walk (mirror)#12") == "walk");
    CHECK(loo_clip_of("a/b/turn_left.bvh (mirror)#1") == "a/b/turn_left.bvh");
    CHECK(loo_clip_of("walk#x") == "walk#x");
    CHECK(loo_clip_of("walk#") == "walk#");
    CHECK(loo_clip_of("walk (mirror) 2") == "walk (mirror) 2");
    // v = 1.5 and 2 are a cycle of one clip and a cycle of its mirror: v = 1.5 is no longer inside the others' hull.
    const auto plain = line_library();
    const auto lib = loo_relabelled(plain, {"slow", "mid", "walk.bvh#2", "walk.bvh (mirror)#1"});
    auto r = leave_one_out(lib);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    CHECK(r->samples[1].inside);
    CHECK(r->samples[1].left_out == 1);
    CHECK_FALSE(r->samples[2].inside);
    CHECK(r->samples[2].left_out == 2);
    CHECK(r->samples[2].clip == "walk.bvh");
    CHECK(r->samples[2].nearest == "mid");
    CHECK(r->samples[2].baseline_cm == doctest::Approx(loo_line_rms_cm(1.5, 1.0)).epsilon(1e-12));
    CHECK(r->samples[3].left_out == 2);
    CHECK(r->samples[3].nearest == "mid");
    CHECK(r->inside == 1);
    // With other names the same sample is inside and reproduced.
    auto q = leave_one_out(plain);
    REQUIRE(q.ok());
    CHECK(q->samples[2].inside);
    CHECK(q->samples[2].error_cm < 1e-9);
}

TEST_CASE("fidelity: the same pose written with other Euler angles gives the same figures") {
    using namespace loco::offline;
    const auto lib = line_library();
    auto d = lib.data();
    const std::size_t rows = lib.rows();
    // Sample 1's joint j rewritten as (a + pi, pi - b, c + pi): the same rotation Rx(a) Ry(b) Rz(c), other angles.
    loo_coefficient(d, rows, 1, 0, 6) += k_loo_pi;
    for (std::size_t row = 0; row < rows; ++row) loo_coefficient(d, rows, 1, row, 7) = -loo_coefficient(d, rows, 1, row, 7);
    loo_coefficient(d, rows, 1, 0, 7) += k_loo_pi;
    loo_coefficient(d, rows, 1, 0, 8) += k_loo_pi;
    auto re = loco::motion_library<double>::create(d);
    REQUIRE_MESSAGE(re.ok(), re.err().to_string());
    loco::blend_weights<double> b;
    b.count = 1;
    b.weights[0] = 1;
    b.samples[0] = 1;
    std::vector<double> ch(lib.stride()), cr(lib.stride());
    loco::evaluate_blend(lib, b, 0.3, ch.data());
    loco::evaluate_blend(*re, b, 0.3, cr.data());
    CHECK(std::abs(cr[6] - ch[6]) == doctest::Approx(k_loo_pi));  // the channels differ by half turns
    auto r0 = leave_one_out(lib);
    auto r1 = leave_one_out(*re);
    REQUIRE(r0.ok());
    REQUIRE(r1.ok());
    CHECK(r1->samples[1].inside);
    CHECK(r1->samples[1].error_cm < 1e-9);
    CHECK(r1->samples[1].nearest == r0->samples[1].nearest);
    CHECK(r1->samples[1].baseline_cm == doctest::Approx(r0->samples[1].baseline_cm).epsilon(1e-12));
}

TEST_CASE("fidelity: pelvis-relative (its translation does not count), heading-aligned (its yaw does)") {
    using namespace loco::offline;
    const auto lib = line_library();
    const std::size_t rows = lib.rows();
    {
        auto d = lib.data();
        loo_coefficient(d, rows, 1, 0, 0) += 0.2;   // forward
        loo_coefficient(d, rows, 1, 2, 1) += 0.05;  // left, b1: a sway
        loo_coefficient(d, rows, 1, 0, 2) -= 0.1;   // up
        auto moved = loco::motion_library<double>::create(d);
        REQUIRE(moved.ok());
        auto r = leave_one_out(*moved);
        REQUIRE(r.ok());
        CHECK(r->samples[1].inside);
        CHECK(r->samples[1].error_cm < 1e-9);
    }
    {
        const double yaw = 0.1;
        auto d = lib.data();
        loo_coefficient(d, rows, 1, 0, 3) += yaw;
        auto turned = loco::motion_library<double>::create(d);
        REQUIRE(turned.ok());
        auto r = leave_one_out(*turned);
        REQUIRE(r.ok());
        CHECK(r->samples[1].inside);
        // The blend of v = 0.5 and 1.5 (unchanged) against v = 1 turned by 0.1 rad about the vertical.
        CHECK(r->samples[1].error_cm == doctest::Approx(loo_line_rms_cm(1.0, 1.0, yaw)).epsilon(1e-9));
        CHECK(r->samples[1].error_cm > 1);
    }
}

namespace {

// The quality fixture's clips written in skeleton convention `c` (offline/synthetic_walker.hpp), built into a library.
loco::motion_library<double> loo_convention_library(const loco::offline::skeleton_convention& c) {
    std::vector<loco::motion_clip> clips;
    std::vector<std::string> names;
    for (const auto& sp : loco_test::quality_clip_set()) {
        auto w = loco::offline::synthesize_walk(sp.command, sp.name);
        REQUIRE_MESSAGE(w.ok(), w.err().to_string());
        auto r = loco::offline::write_in_convention(w->clip, c);
        REQUIRE_MESSAGE(r.ok(), r.err().to_string());
        clips.push_back(std::move(*r));
        names.push_back(sp.name);
    }
    return loco_test::library_of<double>(clips, {}, names);
}

// pelvis_relative_points at each step's blend and registered phase against the controller's own pose: forward
// kinematics of its channel row (carriers and pelvis written by fill_root_channels), pelvis-relative, turned into the
// ground frame by the context's heading. Returns the number of frames compared.
std::size_t loo_compare_with_controller(const loco::motion_library<double>& lib) {
    auto space = loco::control_space<double>::build(lib);
    REQUIRE_MESSAGE(space.ok(), space.err().to_string());
    loco::controller_options<double> co;
    co.fill_root_channels = true;
    co.foot_lock.enabled = false;
    auto ctrl = loco::foot_locked_controller<double>::create(lib, *space, co);
    REQUIRE_MESSAGE(ctrl.ok(), ctrl.err().to_string());
    const loco::skeleton& h = lib.skeleton().hierarchy;
    loco::controller_context<double> ctx;
    REQUIRE(ctrl->resize(ctx));
    std::vector<double> row(lib.dof_count(), 0.0);
    std::vector<loco::scalar_traits<double>::isometry3> w(static_cast<std::size_t>(h.joint_count()));
    std::vector<Eigen::Vector3d> p;
    const int pelvis = lib.data().root_joint;
    std::size_t checked = 0;
    for (int f = 0; f < 150; ++f) {
        loco::root_transform<double> root;
        const auto rep = ctrl->step(ctx, 1.0 / 60, {{1.1, 0.3, 0.1}}, loco::span<double>(row.data(), row.size()), root);
        if (f % 10 != 9) continue;
        REQUIRE(loco::forward_kinematics<double>(h, loco::span<const double>(row.data(), row.size()),
                                                 loco::span<loco::scalar_traits<double>::isometry3>(w.data(), w.size())));
        loco::offline::pelvis_relative_points(lib, rep.blend, rep.registered_phase, p);
        const Eigen::Matrix3d to_frame = Eigen::AngleAxisd(-ctx.ground().theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::Vector3d p0 = w[static_cast<std::size_t>(pelvis)].translation();
        std::vector<char> below(static_cast<std::size_t>(h.joint_count()), 0);
        std::size_t q = 0;
        for (int j = 0; j < h.joint_count(); ++j) {
            const int par = h.parent(j);
            below[static_cast<std::size_t>(j)] = j == pelvis || (par >= 0 && below[static_cast<std::size_t>(par)]);
            if (!below[static_cast<std::size_t>(j)]) continue;  // a carrier above the pelvis
            if (j != pelvis) {
                REQUIRE(q < p.size());
                CHECK((to_frame * (w[static_cast<std::size_t>(j)].translation() - p0) - p[q]).norm() < 1e-9);
                ++q;
            }
            if (h.has_end_site(j)) {
                REQUIRE(q < p.size());
                CHECK((to_frame * (loco::end_site_position<double>(h, w, j) - p0) - p[q]).norm() < 1e-9);
                ++q;
            }
        }
        CHECK(q == p.size());
        ++checked;
    }
    return checked;
}

}  // namespace

TEST_CASE("fidelity: pelvis-relative points agree with the controller's pose, in several skeleton conventions") {
    using conv = loco::offline::skeleton_convention;
    CHECK(loo_compare_with_controller(loco_test::quality_library<double>()) == 15);
    conv bandai;  // a zero carrier above the pelvis, a pelvis rest roll of 90 degrees, position channels everywhere
    bandai.carrier = conv::carrier_kind::identity;
    bandai.carrier_name = "joint_Root";
    bandai.pelvis_rest_roll = 1.5707963267948966;
    bandai.position_channels_everywhere = true;
    const auto lb = loo_convention_library(bandai);
    REQUIRE(lb.data().carrier_dofs.size() == 6);
    CHECK(loo_compare_with_controller(lb) == 15);
    conv engine;  // a carrier on the ground under the pelvis, Z up, another rotation order
    engine.carrier = conv::carrier_kind::ground;
    engine.z_up = true;
    engine.rotation_order = "XYZ";
    CHECK(loo_compare_with_controller(loo_convention_library(engine)) == 15);
}

TEST_CASE("fidelity: leave-one-out on a small synthetic library beats the nearest sample") {
    using namespace loco::offline;
    const auto lib = loco_test::quality_library<double>();
    auto r = leave_one_out(lib);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    MESSAGE("synthetic: " << r->inside << " of " << r->samples.size() << " inside, blend " << r->mean_error_cm << " cm, nearest "
                          << r->mean_baseline_cm << " cm");
    CHECK(r->inside >= 2);
    for (const auto& x : r->samples) {
        CHECK(x.left_out == 1);
        CHECK(x.baseline_cm > 0);
        if (x.inside) CHECK(x.error_cm < x.baseline_cm);
    }
    CHECK(r->improvement > 0.25);
}

TEST_CASE("the rules on a small synthetic library's output, foot lock off and on") {
    using namespace loco::offline;
    const raw_baseline base = walker_baseline();
    std::vector<double> skating_off;
    for (const bool lock : {false, true}) {
        loco::controller_options<double> co;
        co.foot_lock.enabled = lock;
        loco_test::quality_fixture<double> fx(co);
        const auto scripts = standard_scripts();
        std::size_t k = 0;
        for (const char* name : {"straight_1.0", "curve_left_r2_1.0", "diagonal_left_0.9"}) {
            const command_script* s = find_script(scripts, name);
            REQUIRE(s != nullptr);
            auto recs = run_script(*fx.ctrl, *s);
            REQUIRE_MESSAGE(recs.ok(), recs.err().to_string());
            const auto& rec = recs->front();
            const loco::motion_clip m = quality_motion(rec, fx.lib.skeleton().hierarchy);
            auto q = measure_motion(m, name, &s->commands, rec.frame_time);
            REQUIRE_MESSAGE(q.ok(), q.err().to_string());
            const auto rules = grade_motion(*q, base);
            MESSAGE(std::string(name) << " lock " << lock << ": skating " << q->skating.overall << " cm/s, cycles " << q->gait.cycles
                         << ", duty " << q->gait.foot[0].duty << " / " << q->gait.foot[1].duty << ", tilt p99 "
                         << q->posture.tilt_p99_deg << ", tracked " << q->tracking.size());
            for (quality_rule r : {quality_rule::stances, quality_rule::duty, quality_rule::tilt, quality_rule::reach,
                                   quality_rule::tracking, quality_rule::pops})
                CHECK_MESSAGE(rule_of(rules, r).pass,
                              name << " lock " << lock << " " << std::string(to_string(r)) << ": " << rule_of(rules, r).detail);
            CHECK(rule_of(rules, quality_rule::tracking).applies);
            CHECK(q->gait.cycles >= 8);
            // The foot lock holds the stance feet: less skating than without it.
            if (!lock) skating_off.push_back(q->skating.overall);
            else CHECK(q->skating.overall < 0.8 * skating_off[k]);
            ++k;
        }
    }
}

