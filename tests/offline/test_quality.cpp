// offline/quality.hpp: the measures on hand-made cases with known answers (a cycle against itself gives 0, a shift by
// a known amount gives that amount, a dragged foot slides by the drag, a rolling foot by nothing, a clip's known
// velocities are measured as such), then the targets on a small synthetic library.
#include <loco/offline/quality.hpp>

#include "support/quality_fixture.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_deg = 180 / k_pi;

// A foot as two sole points: heel (at the sole) and toe joint (sole_depth above the sole), 15 cm apart.
loco::offline::foot_track flat_foot(std::size_t frames) {
    loco::offline::foot_track f;
    for (std::size_t k = 0; k < frames; ++k) {
        f.heel.emplace_back(0.3, 0.1, 0.0);
        f.toe.emplace_back(0.45, 0.1, 0.02);
        f.stance.push_back(1);
    }
    return f;
}

// Rotates the foot about a pivot in the sagittal (x, z) plane by `pitch` (rad, > 0 lifts the heel).
Eigen::Vector3d rotate_about(const Eigen::Vector3d& p, const Eigen::Vector3d& pivot, double pitch) {
    return pivot + Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * (p - pivot);
}

// A one-joint library: root (6 DOFs) + joint "j" (3 rotation channels); samples on the line v = 0.5, 1, 1.5, 2 with
// channel j.x = v (rad, constant) and j.y = 0.2 v sin(2 pi phi): linear in the velocity, so that blending neighbours
// reproduces a sample exactly.
loco::motion_library<double> line_library() {
    using ct = loco::channel_type;
    loco::skeleton s;
    const int root = *s.add_joint("root", -1, Eigen::Vector3d::Zero(),
                                  {ct::x_position, ct::y_position, ct::z_position, ct::z_rotation, ct::x_rotation, ct::y_rotation});
    const int j = *s.add_joint("j", root, Eigen::Vector3d(0, 0.5, 0), {ct::x_rotation, ct::y_rotation, ct::z_rotation});
    static_cast<void>(j);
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

TEST_CASE("foot slide: a planted foot slides 0, a dragged foot slides the drag, a rolling foot slides 0") {
    using namespace loco::offline;
    SUBCASE("planted") {
        const foot_track f = flat_foot(40);
        CHECK(support_path_length(f, 0, 39) == 0.0);
    }
    SUBCASE("dragged by a known amount") {
        foot_track f = flat_foot(41);
        const Eigen::Vector3d drag(0.03, -0.04, 0.0);  // 5 cm
        for (std::size_t k = 0; k < 41; ++k) {
            const double u = static_cast<double>(k) / 40;
            f.heel[k] += u * drag;
            f.toe[k] += u * drag;
        }
        CHECK(support_path_length(f, 0, 40) == doctest::Approx(0.05).epsilon(1e-12));
        // Only the frames asked for count.
        CHECK(support_path_length(f, 10, 30) == doctest::Approx(0.025).epsilon(1e-12));
    }
    SUBCASE("heel rocker and heel-off roll about the support point") {
        foot_track f = flat_foot(61);
        const Eigen::Vector3d heel = f.heel[0], toe = f.toe[0];
        for (std::size_t k = 0; k < 61; ++k) {
            if (k < 20) {  // heel strike: toes up 15 deg, rotating down about the heel
                const double pitch = -0.26 * (1 - static_cast<double>(k) / 20);
                f.toe[k] = rotate_about(toe, heel, pitch);
            } else if (k > 40) {  // heel-off: rotating about the toe joint (the ball of the foot), up to 30 deg
                const double pitch = 0.52 * static_cast<double>(k - 40) / 20;
                f.heel[k] = rotate_about(heel, toe, pitch);
            }
        }
        CHECK(support_path_length(f, 0, 60) == doctest::Approx(0.0).scale(1e-9));
        // The same roll about the wrong points (ankle-like pivot 8 cm above the heel) is measured as slide.
        foot_track g = flat_foot(21);
        const Eigen::Vector3d high(0.3, 0.1, 0.08);
        for (std::size_t k = 0; k < 21; ++k) {
            const double pitch = -0.26 * (1 - static_cast<double>(k) / 20);
            g.heel[k] = rotate_about(g.heel[0], high, pitch);
            g.toe[k] = rotate_about(g.toe[0], high, pitch);
        }
        CHECK(support_path_length(g, 0, 20) > 0.015);
    }
    SUBCASE("complete stances only, and the summary statistics") {
        foot_track f = flat_foot(50);
        for (std::size_t k = 0; k < 50; ++k) f.stance[k] = (k < 5 || (k >= 10 && k < 20) || k >= 45) ? 1 : 0;
        const auto s = stance_slides(f, 1);
        REQUIRE(s.size() == 1);  // [0, 5) touches the start, [45, 50) the end
        CHECK(s[0].first == 10);
        CHECK(s[0].last == 19);
        CHECK(s[0].foot == 1);
        std::vector<stance_slide> v;
        for (int i = 1; i <= 20; ++i) v.push_back({0, 0, 1, 0.01 * i});
        const slide_summary m = summarize_slides(v);
        CHECK(m.stances == 20);
        CHECK(m.mean == doctest::Approx(0.105));
        CHECK(m.p95 == doctest::Approx(0.19));  // nearest rank: the 19th of 20
        CHECK(m.max == doctest::Approx(0.20));
    }
}

TEST_CASE("fidelity: a cycle against itself gives 0, a shift by delta gives delta") {
    using namespace loco::offline;
    const auto lib = line_library();
    const auto cols = joint_rotation_columns(lib);
    REQUIRE(cols.size() == 3);
    loco::blend_weights<double> b;
    b.count = 1;
    b.weights[0] = 1;
    for (int i = 0; i < 4; ++i) {
        b.samples[0] = i;
        CHECK(cycle_rms_deg(lib, b, lib, b, cols) == 0.0);
    }
    // Every joint rotation channel shifted by delta: the RMS error is delta.
    const double delta = 0.0123;
    auto d = lib.data();
    for (std::size_t s = 0; s < d.samples.size(); ++s)
        for (int c : cols) d.coefficients[(s * lib.rows() + 0) * lib.channel_count() + static_cast<std::size_t>(c)] += delta;
    auto shifted = loco::motion_library<double>::create(d);
    REQUIRE(shifted.ok());
    b.samples[0] = 2;
    CHECK(cycle_rms_deg(lib, b, *shifted, b, cols) == doctest::Approx(delta * k_deg).epsilon(1e-12));
}

TEST_CASE("fidelity: leave-one-out on a library linear in the velocity") {
    using namespace loco::offline;
    const auto lib = line_library();
    auto r = leave_one_out(lib);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    REQUIRE(r->samples.size() == 4);
    // The ends are outside the hull of the others; the middle samples are reproduced exactly by their neighbours.
    CHECK_FALSE(r->samples[0].inside);
    CHECK_FALSE(r->samples[3].inside);
    CHECK(r->inside == 2);
    // Nearest other sample: 0.5 away in v, so j.x is off by 0.5 rad and j.y by 0.1 sin(2 pi phi) (mean square 0.005).
    const double baseline = std::sqrt((0.25 + 0.005) / 3) * k_deg;
    for (std::size_t i : {std::size_t(1), std::size_t(2)}) {
        CHECK(r->samples[i].inside);
        CHECK(r->samples[i].rms_deg < 1e-9);
        CHECK(r->samples[i].baseline_rms_deg == doctest::Approx(baseline).epsilon(1e-12));
    }
    CHECK(r->mean_baseline_rms_deg == doctest::Approx(baseline).epsilon(1e-12));
    CHECK(r->improvement == doctest::Approx(1.0).epsilon(1e-9));
}

TEST_CASE("velocity tracking: a synthetic clip's known velocities are measured as such, and an offset as that offset") {
    using namespace loco::offline;
    for (const walker_command cmd : {walker_command{1.2, 0, 0}, walker_command{0.8, 0.4, 0}, walker_command{0.5, 0, 0.25}}) {
        walker_options wo;
        wo.cycles = 5.2;
        auto clip = synthesize_walk(cmd, "known", wo);
        REQUIRE(clip.ok());
        // The clip as a recording: frames at their times, a new cycle at the frame after each left toe-off.
        loco::motion_recording<double> rec;
        rec.frame_time = clip->clip.frame_time;
        rec.dofs = clip->clip.dof_count();
        rec.channels = clip->clip.frames;
        std::size_t next = 0;
        for (std::size_t f = 0; f < clip->clip.frame_count(); ++f) {
            loco::recorded_frame<double> fr;
            fr.t = static_cast<double>(f) * rec.frame_time;
            if (next < clip->left_toe_offs.size() && fr.t >= clip->left_toe_offs[next]) {
                fr.report.wrapped = true;
                ++next;
            }
            rec.frames.push_back(fr);
        }
        const double v = std::hypot(cmd.v_forward, cmd.v_lateral);
        const std::array<double, 3> truth{{v, cmd.omega, cmd.v_lateral}};
        auto t = track_velocities(rec, clip->clip.skeleton, truth, 0);
        REQUIRE_MESSAGE(t.ok(), t.err().to_string());
        REQUIRE(t->size() >= 3);
        for (const auto& c : *t) {
            CHECK(c.pass);
            for (std::size_t a = 0; a < 3; ++a) CHECK(std::abs(c.error[a]) <= std::max(0.02 * std::abs(truth[a]), 0.02));
        }
        // Against a command 0.1 m/s faster: the error is -0.1 (to the measure's own accuracy).
        auto o = track_velocities(rec, clip->clip.skeleton, {{v + 0.1, cmd.omega, cmd.v_lateral}}, 0);
        REQUIRE(o.ok());
        for (const auto& c : *o) {
            CHECK(c.error[0] == doctest::Approx(-0.1).epsilon(0.2));
            CHECK_FALSE(c.pass);
        }
    }
    CHECK(tracking_within(1.04, 1.0));
    CHECK_FALSE(tracking_within(1.06, 1.0));
    CHECK(tracking_within(0.029, 0.0));
    CHECK_FALSE(tracking_within(0.031, 0.0));
}

TEST_CASE("targets on a small synthetic library: foot slide with the lock, leave-one-out, velocity tracking") {
    using namespace loco::offline;
    loco_test::quality_fixture<double> fx;
    // Foot slide along two scripts, lock off and on.
    for (const auto& s : standard_scripts()) {
        if (s.name != "straight_1.0" && s.name != "mixed") continue;
        auto recs = run_script(*fx.ctrl, s);
        REQUIRE_MESSAGE(recs.ok(), recs.err().to_string());
        for (auto& rec : *recs) {
            const auto off = summarize_slides(all_stance_slides(recording_foot_tracks(*fx.lock, rec)));
            apply_foot_lock(*fx.lock, rec);
            const auto on = summarize_slides(all_stance_slides(recording_foot_tracks(*fx.lock, rec)));
            MESSAGE(s.name << ": " << on.stances << " stances, slide off mean " << off.mean * 100 << " cm p95 "
                           << off.p95 * 100 << " | on mean " << on.mean * 100 << " cm p95 " << on.p95 * 100);
            CHECK(on.stances >= 10);
            CHECK(on.mean <= 0.01);
            CHECK(on.p95 <= 0.02);
            CHECK(on.mean < 0.5 * off.mean);
        }
    }
    // Leave-one-out: the blend beats the nearest sample by at least 25 %.
    auto loo = leave_one_out(fx.lib);
    REQUIRE(loo.ok());
    MESSAGE("leave-one-out: " << loo->inside << " inside, rms " << loo->mean_rms_deg << " deg vs nearest "
                              << loo->mean_baseline_rms_deg << " deg");
    CHECK(loo->inside >= 1);
    CHECK(loo->improvement >= 0.25);
    // Velocity tracking at the samples and between them.
    loco::controller_options<double> co;
    co.filter.enabled = false;
    const loco::controller<double> plain(fx.lib, *fx.space, co);
    const auto cmds = tracking_commands(fx.lib, *fx.space, 6);
    std::size_t cycles = 0, pass = 0;
    for (const auto& c : cmds) {
        auto rec = run_constant(plain, c, 4.5);
        REQUIRE(rec.ok());
        auto t = track_velocities(*rec, fx.lib.skeleton().hierarchy, c);
        REQUIRE(t.ok());
        for (const auto& x : *t) {
            ++cycles;
            pass += x.pass ? 1 : 0;
            if (!x.pass)
                MESSAGE("command " << c[0] << " " << c[1] << " " << c[2] << " measured " << x.measured[0] << " "
                                   << x.measured[1] << " " << x.measured[2]);
        }
    }
    CHECK(cycles >= cmds.size() * 2);
    CHECK(pass == cycles);
}
