// offline/library_builder + offline/synthetic_library: the synthetic library's layout and values, each sample
// reproducing its own clip (joint channels and the pelvis through the eq. (2) frame and the residual), trends,
// branch alignment, each 3-angle joint on one Euler solution across samples (synthetic; Bandai's spine and diagonal
// steps when the shared clips are there), contact phases, skeleton mismatch errors, save -> load bit-identical, speed
// per clip.
#include <loco/io/bvh.hpp>
#include <loco/io/library_io.hpp>
#include <loco/offline/library_builder.hpp>
#include <loco/offline/mirror.hpp>
#include <loco/offline/quality.hpp>
#include <loco/offline/synthetic_library.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/signal/dft.hpp>
#include <loco/runtime/foot_lock.hpp>

#include "support/clip_library.hpp"
#include "support/test_support.hpp"

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace off = loco::offline;

namespace {

// Value of library column c of sample i at phase ph (direct cos/sin, the reference evaluation) plus its trend.
template <class Scalar>
double column_value(const loco::motion_library<Scalar>& lib, std::size_t i, std::size_t c, double ph) {
    const std::size_t K = static_cast<std::size_t>(lib.harmonics());
    std::vector<double> a(K + 1), b(K + 1);
    const Scalar* t = lib.coefficients(i);
    a[0] = 2 * static_cast<double>(t[c]);
    b[0] = 0;
    for (std::size_t k = 1; k <= K; ++k) {
        a[k] = static_cast<double>(t[(2 * k - 1) * lib.stride() + c]);
        b[k] = static_cast<double>(t[(2 * k) * lib.stride() + c]);
    }
    return loco::fourier_value<double>(loco::span<const double>(a), loco::span<const double>(b), ph) +
           static_cast<double>(lib.trends(i)[c]) * ph;
}

struct built {
    off::synthetic_clip clip;
    loco::motion_library<double> lib;
    std::vector<off::sample_report> reports;
};

built build_one(const off::walker_command& cmd, const std::string& name, off::builder_options opt = {}) {
    built b;
    auto c = off::synthesize_walk(cmd, name);
    REQUIRE(c.ok());
    b.clip = *c;
    off::library_builder<double> builder(opt);
    off::builder_clip in;
    in.name = name;
    in.clip = &b.clip.clip;
    auto r = builder.add(in);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    b.reports = *r;
    auto lib = builder.finish();
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    b.lib = *lib;
    return b;
}

}  // namespace

TEST_CASE_TEMPLATE("the synthetic library: 68 samples at the commanded velocities, saved and loaded bit for bit", Scalar,
                   float, double) {
    std::vector<off::sample_report> reports;
    std::size_t progress_calls = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto lib = off::build_synthetic_library<Scalar>({}, &reports,
                                                    [&](std::size_t, std::size_t total, const std::string&) {
                                                        ++progress_calls;
                                                        CHECK(total == 68);
                                                    });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    MESSAGE("68 synthetic clips generated and built in " << seconds << " s");
    CHECK(seconds / 68 < 0.5);  // "well under a second per clip", even under sanitizers
    CHECK(progress_calls == 69);
    CHECK(lib->sample_count() == 68);
    CHECK(lib->channel_count() == 66);  // 6 residual + 60 joint rotation channels
    CHECK(lib->harmonics() == 8);
    CHECK(lib->data().description.find("SYNTHETIC") != std::string::npos);
    CHECK(lib->data().skeleton.hierarchy.joint_count() == 21);
    const auto specs = off::default_synthetic_set();
    for (std::size_t i = 0; i < specs.size(); ++i) {
        const auto& s = lib->sample(i);
        const auto& c = specs[i].command;
        INFO(s.name);
        CHECK(s.name == specs[i].name);
        CHECK(std::abs(static_cast<double>(s.omega) - c.omega) < std::max(0.02, 0.02 * std::abs(c.omega)));
        CHECK(std::abs(static_cast<double>(s.v_lateral) - c.v_lateral) < std::max(0.02, 0.02 * std::abs(c.v_lateral)));
        CHECK(std::abs(static_cast<double>(s.v_forward) - c.v_forward) < std::max(0.02, 0.02 * std::abs(c.v_forward)));
        CHECK(reports[i].fourier_rms_deg < 0.5);
        for (const auto& foot : s.contacts) CHECK(!foot.empty());
    }
    const std::string bytes = loco::serialize_library(*lib);
    auto back = loco::deserialize_library<Scalar>(bytes);
    REQUIRE(back.ok());
    CHECK(loco::serialize_library(*back) == bytes);
}

TEST_CASE("a sample reproduces its own clip: joint channels and the pelvis through frame + residual") {
    for (const off::walker_command& cmd : {off::walker_command{1.2, 0, 0}, off::walker_command{0.9, 0.6, 0},
                                           off::walker_command{0, 0, 0.4}, off::walker_command{0, -0.8, 0},
                                           off::walker_command{0.7, 0, -0.4}}) {
        INFO("command " << cmd.v_forward << " " << cmd.omega << " " << cmd.v_lateral);
        const built b = build_one(cmd, "one");
        const auto& lib = b.lib;
        const auto& rep = b.reports.at(0);
        const auto& smp = lib.sample(0);
        const double t0 = rep.cycle.cycle.t0, T = rep.cycle.cycle.period();
        const loco::skeleton& sk = b.clip.clip.skeleton;
        const auto map = lib.joint_dof_map();
        const Eigen::Quaterniond B = loco::to_quat<double>(lib.data().base_rotation);
        auto pelvis = [&](std::size_t f, Eigen::Vector3d& p, Eigen::Quaterniond& q) {
            const auto row = b.clip.clip.frame(f);
            p = sk.file_to_world() * loco::joint_local_translation<double>(sk, 0, row);
            q = Eigen::Quaterniond(sk.file_to_world() * loco::joint_local_rotation<double>(sk, 0, row));
        };
        auto residual = [&](double ph) {
            std::array<double, 6> r{};
            for (std::size_t k = 0; k < 6; ++k) r[k] = column_value(lib, 0, k, ph);
            return r;
        };
        double worst_joint = 0, worst_pos = 0, worst_rot = 0;
        bool have_start = false;
        loco::ground_pose<double> g_start;
        double t_start = 0;
        for (std::size_t f = 0; f < b.clip.clip.frame_count(); ++f) {
            const double t = static_cast<double>(f) * b.clip.clip.frame_time;
            if (t < t0 || t >= t0 + T) continue;
            const double ph = (t - t0) / T;
            for (std::size_t j = 0; j < map.size(); ++j) {
                const double want = b.clip.clip.value(f, map[j]);
                const double got = column_value(lib, 0, 6 + j, ph);
                worst_joint = std::max(worst_joint, std::abs(loco::angle_difference(got, want)));
            }
            Eigen::Vector3d p;
            Eigen::Quaterniond q;
            pelvis(f, p, q);
            const auto r = residual(ph);
            if (!have_start) {
                // The moving frame at the first frame of the cycle, from the pelvis and the residual there.
                const Eigen::Matrix3d heading =
                    (q * B.conjugate() * loco::euler_zyx<double>(r[3], r[4], r[5]).conjugate()).toRotationMatrix();
                g_start.theta = std::atan2(heading(1, 0), heading(0, 0));
                const double c = std::cos(g_start.theta), s = std::sin(g_start.theta);
                g_start.x = p.x() - (c * r[0] - s * r[1]);
                g_start.y = p.y() - (s * r[0] + c * r[1]);
                t_start = t;
                have_start = true;
            }
            // Eq. (2) with the sample's velocities from there, composed with the residual: the clip's pelvis.
            const auto g = loco::integrate_ground<double>(g_start, smp.v_forward, smp.omega, smp.v_lateral, t - t_start);
            const auto root = loco::compose_root<double>(g, r.data(), B);
            worst_pos = std::max(worst_pos, (root.position - p).norm());
            worst_rot = std::max(worst_rot, root.rotation.angularDistance(q));
        }
        CHECK(worst_joint < 0.05);  // rad (~3 degrees, at the sharpest foot transitions): K = 8 truncation
        CHECK(rep.fourier_rms_deg < 0.5);
        CHECK(worst_pos < 0.01);    // m
        CHECK(worst_rot < 0.02);    // rad
        // The residual's mean translation is ~0 (the frame follows the mid-shoulder point, the pelvis is under it).
        for (std::size_t k = 0; k < 2; ++k) CHECK(std::abs(lib.coefficients(0)[k]) < 0.06);
        // Contacts: the left foot's stance ends at its toe-off, phase 0 (an interval wrapping through 0 or ending
        // just after it).
        bool left_ends_near_zero = false;
        for (const auto& iv : smp.contacts[0]) left_ends_near_zero = left_ends_near_zero || iv.end < 0.06;
        CHECK(left_ends_near_zero);
    }
}

TEST_CASE("a drifting channel keeps its whole turns as a trend; branches are aligned across clips") {
    auto a = off::synthesize_walk({1.0, 0, 0}, "a");
    auto b = off::synthesize_walk({1.0, 0.2, 0}, "b");
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    const loco::skeleton& sk = a->clip.skeleton;
    const int hand = sk.find_joint("LeftHand");
    const int dof = sk.rotation_dof(hand, 2);  // its last rotation channel (Y)
    // Clip a: the channel spins one full turn per cycle (a wrapped ramp). Clip b: the channel + 2 pi (another branch).
    for (std::size_t f = 0; f < a->clip.frame_count(); ++f) {
        const double t = static_cast<double>(f) * a->clip.frame_time;
        a->clip.frame(f)[static_cast<std::size_t>(dof)] = loco::wrap_angle(2 * M_PI * t / a->period);
    }
    for (std::size_t f = 0; f < b->clip.frame_count(); ++f) b->clip.frame(f)[static_cast<std::size_t>(dof)] += 2 * M_PI;
    off::library_builder<double> builder;
    off::builder_clip ca, cb;
    ca.name = "a";
    ca.clip = &a->clip;
    cb.name = "b";
    cb.clip = &b->clip;
    REQUIRE(builder.add(ca).ok());
    REQUIRE(builder.add(cb).ok());
    auto lib = builder.finish();
    REQUIRE(lib.ok());
    std::size_t col = 0;
    for (std::size_t j = 0; j < lib->joint_dof_map().size(); ++j)
        if (lib->joint_dof_map()[j] == dof) col = 6 + j;
    REQUIRE(col >= 6);
    CHECK(lib->trends(0)[col] == doctest::Approx(2 * M_PI).epsilon(1e-9));
    CHECK(lib->trends(1)[col] == 0.0);
    REQUIRE(lib->drifting_channels().size() == 1);
    // Branch: every other channel of b has its mean within pi of a's (the +2 pi of clip b was taken out).
    const std::size_t hand_x = col - 2;  // LeftHand's first rotation channel (untouched)
    CHECK(std::abs(lib->coefficients(1)[hand_x] - lib->coefficients(0)[hand_x]) < M_PI);
    const int hip = sk.find_joint("LeftUpLeg");
    std::size_t hip_col = 0;
    for (std::size_t j = 0; j < lib->joint_dof_map().size(); ++j)
        if (lib->joint_dof_map()[j] == sk.rotation_dof(hip, 0)) hip_col = 6 + j;
    CHECK(std::abs(lib->coefficients(1)[hip_col] - lib->coefficients(0)[hip_col]) < 0.5);
}

TEST_CASE("a joint written on its other Euler solution is put back on the library's: same library, same blends") {
    // R_z(a) R_x(b) R_y(c) = R_z(a + pi) R_x(pi - b) R_y(c + pi): the same motion written on the joint's other Euler
    // solution, as a mirror or another exporter may write it. Linear blends of the two writings are other rotations.
    auto a = off::synthesize_walk({1.0, 0, 0}, "a");
    auto b = off::synthesize_walk({1.2, 0.3, 0.1}, "b");
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    const loco::skeleton& sk = a->clip.skeleton;
    const int spine = sk.find_joint("Spine1");
    REQUIRE(sk.rotation_count(spine) == 3);
    auto other_solution = [&](loco::motion_clip c) {
        for (std::size_t f = 0; f < c.frame_count(); ++f)
            for (int i = 0; i < 3; ++i) {
                double& x = c.frame(f)[static_cast<std::size_t>(sk.rotation_dof(spine, i))];
                x = i == 1 ? M_PI - x : x + M_PI;
            }
        return c;
    };
    const loco::motion_clip a2 = other_solution(a->clip), b2 = other_solution(b->clip);
    {  // the rewritten clip is the same motion
        const auto ra = loco::joint_local_rotation<double>(sk, spine, a->clip.frame(10));
        const auto rb = loco::joint_local_rotation<double>(sk, spine, a2.frame(10));
        REQUIRE((ra - rb).norm() < 1e-12);
    }
    auto build = [](const loco::motion_clip& x, const loco::motion_clip& y) {
        off::builder_options o;
        o.derive_standing = false;
        off::library_builder<double> builder(o);
        off::builder_clip cx, cy;
        cx.name = "x";
        cx.clip = &x;
        cy.name = "y";
        cy.clip = &y;
        REQUIRE(builder.add(cx).ok());
        REQUIRE(builder.add(cy).ok());
        auto lib = builder.finish();
        REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
        return *lib;
    };
    const auto plain = build(a->clip, b->clip);
    // The second sample on the other solution: put back on the first one's, so the library is the same.
    const auto second = build(a->clip, b2);
    REQUIRE(second.data().coefficients.size() == plain.data().coefficients.size());
    double worst = 0;
    for (std::size_t k = 0; k < plain.data().coefficients.size(); ++k)
        worst = std::max(worst, std::abs(second.data().coefficients[k] - plain.data().coefficients[k]));
    CHECK(worst < 1e-9);
    // The first sample (the reference) on the other solution: the second follows it, and every blend of the two
    // gives the same pose as the plain library's.
    const auto first = build(a2, b->clip);
    for (double w : {0.25, 0.5, 0.75}) {
        loco::blend_weights<double> bw;
        bw.count = 2;
        bw.samples = {{0, 1, 0, 0}};
        bw.weights = {{w, 1 - w, 0, 0}};
        CHECK(off::pose_rms_cm(first, bw, plain, bw, 16) < 1e-7);
        CHECK(off::pose_rms_cm(second, bw, plain, bw, 16) < 1e-7);
    }
}

TEST_CASE("Bandai: every sample's spine on one Euler solution, and the diagonal steps track their command") {
    // Bandai's Spine is written near its middle angle's 90 degrees (ZXY, X about 85), and the mirrored walk-right
    // cycles come out at X about 95 (the other solution). The builder must put every sample on one solution, so that
    // blending them does not twist the shoulders off the walking direction and a diagonal command is tracked.
    const std::string dir = loco_test::mocap_dir();
    const auto files = loco_test::bvh_files(dir + "/bandai");
    if (files.empty()) {
        MESSAGE("SKIPPED: mocap folder not found (set LOCO_MOCAP_DIR); Bandai's Euler solutions not checked");
        return;
    }
    const auto built = loco_test::build_as_tool(files);
    const loco::motion_library<double>& lib = built.lib;
    // The Spine's middle angle (X) of every sample on the first sample's side of 90 degrees.
    std::size_t spine_x = 0;
    for (std::size_t c = 0; c < lib.channel_count(); ++c)
        if (lib.data().channels[c].name == "Spine.Xrotation") spine_x = c;
    REQUIRE(spine_x >= 6);
    const double first = lib.coefficients(0)[spine_x];
    for (std::size_t i = 0; i < lib.sample_count(); ++i) {
        const double x = lib.coefficients(i)[spine_x];
        if (lib.sample(i).name == "standing (derived)") continue;
        CHECK_MESSAGE((x - M_PI / 2) * (first - M_PI / 2) > 0, lib.sample(i).name << ": Spine X mean " << x * 180 / M_PI << " deg");
    }
    // The diagonal steps, as `loco quality` runs them: every whole cycle within 5 % or 0.05 of the command.
    auto space = loco::control_space<double>::build(lib, loco::control_space_options_for(lib));
    REQUIRE_MESSAGE(space.ok(), space.err().to_string());
    loco::controller_options<double> co;
    co.foot_lock.enabled = true;
    auto ctrl = loco::foot_locked_controller<double>::create(lib, *space, co);
    REQUIRE_MESSAGE(ctrl.ok(), ctrl.err().to_string());
    const auto scripts = off::standard_scripts();
    for (const char* name : {"diagonal_left_0.9", "diagonal_right_0.9"}) {
        const auto* sc = off::find_script(scripts, name);
        REQUIRE(sc != nullptr);
        auto recs = off::run_script(*ctrl, *sc, 60);
        REQUIRE_MESSAGE(recs.ok(), recs.err().to_string());
        const auto& rec = recs->front();
        auto m = off::measure_motion(off::quality_motion(rec, lib.skeleton().hierarchy), name, &sc->commands, rec.frame_time);
        REQUIRE_MESSAGE(m.ok(), m.err().to_string());
        off::mark_hull(*m, *space);
        const off::tracking_tally t = off::tally_tracking(*m);
        double worst = 0;
        for (const auto& c : m->tracking) worst = std::max(worst, std::abs(c.error[2]));
        MESSAGE(std::string(name) << ": " << t.passed << " of " << t.inside << " cycles within target, worst v_lateral error " << worst);
        CHECK(t.inside >= 5);
        CHECK(t.passed == t.inside);
    }
}

TEST_CASE("clips with another skeleton are rejected with both names; other errors name the clip") {
    auto a = off::synthesize_walk({1.0, 0, 0}, "a");
    REQUIRE(a.ok());
    loco::motion_clip other;
    other.frame_time = a->clip.frame_time;
    const loco::skeleton& s = a->clip.skeleton;
    for (int j = 0; j < s.joint_count(); ++j) {
        std::vector<loco::channel_type> ch(s.channels(j).begin(), s.channels(j).end());
        const std::string name = s.name(j) == "Head" ? std::string("Skull") : s.name(j);
        REQUIRE(other.skeleton.add_joint(name, s.parent(j), s.offset(j), ch).ok());
    }
    other.frames = a->clip.frames;
    off::library_builder<double> builder;
    off::builder_clip ca, cb;
    ca.name = "first.bvh";
    ca.clip = &a->clip;
    cb.name = "second.bvh";
    cb.clip = &other;
    REQUIRE(builder.add(ca).ok());
    auto r = builder.add(cb);
    REQUIRE(!r.ok());
    CHECK(r.err().code == loco::error_code::mismatch);
    const std::string msg = r.err().to_string();
    CHECK(msg.find("first.bvh") != std::string::npos);
    CHECK(msg.find("second.bvh") != std::string::npos);
    CHECK(msg.find("Skull") != std::string::npos);
    // A standing clip has no cycle: an error naming it, unless a cycle is given.
    auto stand = off::synthesize_walk({0, 0, 0}, "stand");
    REQUIRE(stand.ok());
    off::builder_clip cs;
    cs.name = "stand.bvh";
    cs.clip = &stand->clip;
    auto rs = builder.add(cs);
    REQUIRE(!rs.ok());
    CHECK(rs.err().to_string().find("stand.bvh") != std::string::npos);
    cs.has_cycle = true;
    cs.t0 = 0.1;
    cs.t1 = 0.1 + stand->period;
    CHECK(builder.add(cs).ok());
    CHECK(builder.sample_count() == 2);
    // K out of range.
    off::builder_options bad;
    bad.harmonics = 100;
    off::library_builder<double> b2(bad);
    CHECK(!b2.add(ca).ok());
}

TEST_CASE("harmonics K is a setting; all cycles give one sample each") {
    off::builder_options o;
    o.harmonics = 4;
    o.all_cycles = true;
    o.derive_standing = false;  // the clip's cycles only (test_library_builder_standing.cpp covers the derived one)
    const built b = build_one({1.1, 0, 0}, "k4", o);
    CHECK(b.lib.harmonics() == 4);
    CHECK(b.lib.rows() == 9);
    CHECK(b.lib.sample_count() == b.reports.size());
    CHECK(b.lib.sample_count() >= 2);
    CHECK(b.lib.sample(0).name.find("k4#") == 0);
}

TEST_CASE("all cycles: every regular cycle is a sample, an irregular one is dropped with the reason; a failed add changes nothing") {
    // A 5-cycle walk whose third cycle (left toe-off to left toe-off) is played 40 % slower: sampled at 60 fps from
    // the same walk at 1000 fps through a time warp of slope 1 / 1.4 over that cycle.
    off::walker_options fine;
    fine.fps = 1000;
    fine.cycles = 5.4;
    auto src = off::synthesize_walk({1.0, 0, 0}, "warped", fine);
    REQUIRE(src.ok());
    const auto& lto = src->left_toe_offs;
    REQUIRE(lto.size() >= 5);
    const double a = lto[2], b = lto[3], slow = 1.4;
    const double src_end = static_cast<double>(src->clip.frame_count() - 1) / fine.fps;
    auto warp = [&](double t) {  // new time -> source time
        if (t < a) return t;
        if (t < a + slow * (b - a)) return a + (t - a) / slow;
        return b + (t - a - slow * (b - a));
    };
    loco::motion_clip clip;
    clip.skeleton = src->clip.skeleton;
    clip.frame_time = 1.0 / 60;
    for (double t = 0; warp(t) <= src_end; t += clip.frame_time) {
        const std::size_t f = static_cast<std::size_t>(std::lround(warp(t) * fine.fps));
        const auto row = src->clip.frame(f);
        clip.frames.insert(clip.frames.end(), row.begin(), row.end());
    }
    off::builder_options opt;
    opt.all_cycles = true;
    opt.derive_standing = false;  // the clip's cycles only
    off::library_builder<double> builder(opt);
    off::builder_clip in;
    in.name = "warped.bvh";
    in.clip = &clip;
    auto r = builder.add(in);
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    REQUIRE(builder.warnings().size() == 1);
    const std::string& w = builder.warnings()[0];
    MESSAGE(w);
    CHECK(w.find("warped.bvh") == 0);
    CHECK(w.find("dropped") != std::string::npos);
    CHECK(w.find("off the clip's median") != std::string::npos);
    // The dropped cycle is the slow one: every kept cycle has the walker's period.
    CHECK(r->size() >= 3);
    for (const auto& s : *r) CHECK(s.cycle.cycle.period() == doctest::Approx(src->period).epsilon(0.05));
    // One cycle per clip keeps no warning.
    off::library_builder<double> one;
    auto r1 = one.add(in);
    REQUIRE(r1.ok());
    CHECK(r1->size() == 1);
    CHECK(one.warnings().empty());

    // A clip that fails (no complete cycle) leaves the builder as it was.
    const std::size_t before = builder.sample_count();
    off::walker_options shortopt;
    shortopt.cycles = 1.05;
    auto cut = off::synthesize_walk({1.0, 0, 0}, "short", shortopt);
    REQUIRE(cut.ok());
    off::builder_clip bad;
    bad.name = "short.bvh";
    bad.clip = &cut->clip;
    auto rb = builder.add(bad);
    REQUIRE(!rb.ok());
    CHECK(rb.err().to_string().find("short.bvh") != std::string::npos);
    CHECK(rb.err().message.find("no complete gait cycle") != std::string::npos);
    CHECK(builder.sample_count() == before);
    auto lib = builder.finish();
    REQUIRE(lib.ok());
    CHECK(lib->sample_count() == before);
}
