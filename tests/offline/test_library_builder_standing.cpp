// offline/standing.hpp through the library builder: a library without a standing clip gets a derived standing sample
// whose pose stands on both feet (forward kinematics against the raw clips' stance heights and widths), and a command
// of 0 brings the controller's walker to rest on both feet and lets it start again without a pop. Contacts and rest
// are detected from the output pose (forward kinematics), never from the library's contact labels. On the synthetic
// walker without its standing clip, and on the CMU 16 clips when the mocap folder is present.
#include <loco/io/bvh.hpp>
#include <loco/offline/library_builder.hpp>
#include <loco/offline/standing.hpp>
#include <loco/offline/synthetic_library.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>

#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

namespace off = loco::offline;

namespace {

using iso = loco::scalar_traits<double>::isometry3;

struct standing_joints {
    int ankle[2], toe[2], hip[2], shoulder[2];
    explicit standing_joints(const loco::skeleton& sk) {
        const loco::semantic_map m = loco::auto_semantic_map(sk);
        using r = loco::semantic_role;
        ankle[0] = m.joint(r::left_ankle), ankle[1] = m.joint(r::right_ankle);
        toe[0] = m.joint(r::left_toe), toe[1] = m.joint(r::right_toe);
        hip[0] = m.joint(r::left_hip), hip[1] = m.joint(r::right_hip);
        shoulder[0] = m.joint(r::left_shoulder), shoulder[1] = m.joint(r::right_shoulder);
    }
};

Eigen::Vector3d standing_at(const std::vector<iso>& w, int j) { return w[static_cast<std::size_t>(j)].translation(); }

// Raw clip figures: the lowest ankle and toe heights (the stance level), the widest ankle separation along the hip
// line (horizontal, left hip - right hip), and the largest torso tilt, over every frame.
struct raw_figures {
    double ankle_z[2] = {1e9, 1e9}, toe_z[2] = {1e9, 1e9};
    double max_width = 0, max_tilt_deg = 0;
};

raw_figures measure_raw(const loco::motion_clip& c) {
    const loco::skeleton& sk = c.skeleton;
    const standing_joints j(sk);
    raw_figures f;
    std::vector<iso> w(static_cast<std::size_t>(sk.joint_count()));
    for (std::size_t k = 0; k < c.frame_count(); ++k) {
        loco::forward_kinematics<double>(sk, c.frame(k), loco::span<iso>(w));
        const Eigen::Vector3d mid = 0.5 * (standing_at(w, j.hip[0]) + standing_at(w, j.hip[1]));
        Eigen::Vector3d across = standing_at(w, j.hip[0]) - standing_at(w, j.hip[1]);
        across.z() = 0;
        across.normalize();
        for (int s = 0; s < 2; ++s) {
            f.ankle_z[s] = std::min(f.ankle_z[s], standing_at(w, j.ankle[s]).z());
            f.toe_z[s] = std::min(f.toe_z[s], standing_at(w, j.toe[s]).z());
        }
        f.max_width = std::max(f.max_width, std::abs((standing_at(w, j.ankle[0]) - standing_at(w, j.ankle[1])).dot(across)));
        const Eigen::Vector3d v = 0.5 * (standing_at(w, j.shoulder[0]) + standing_at(w, j.shoulder[1])) - mid;
        f.max_tilt_deg = std::max(f.max_tilt_deg, std::atan2(std::hypot(v.x(), v.y()), v.z()) * 180 / 3.14159265358979323846);
    }
    return f;
}

std::size_t derived_index(const loco::motion_library<double>& lib) {
    for (std::size_t i = 0; i < lib.sample_count(); ++i)
        if (lib.sample(i).name == "standing (derived)") return i;
    return lib.sample_count();
}

// The derived sample: zero velocities, both feet in contact all cycle, identity warp, no harmonics; its pose by FK
// (the controller's own evaluation at rest, fill_root_channels) against the raw clip's figures.
void check_derived_pose(const loco::motion_library<double>& lib, const raw_figures& raw, double stance_tol) {
    const std::size_t s = derived_index(lib);
    REQUIRE(s < lib.sample_count());
    const auto& si = lib.sample(s);
    CHECK(si.v == 0);
    CHECK(si.omega == 0);
    CHECK(si.v_lateral == 0);
    CHECK(si.warp.empty());
    CHECK(si.period > 0.5);
    for (const auto& foot : si.contacts) {
        REQUIRE(foot.size() == 1);
        CHECK(foot[0].start == 0);
        CHECK(foot[0].end > 0.999);
    }
    for (std::size_t r = 1; r < lib.rows(); ++r)
        for (std::size_t c = 0; c < lib.channel_count(); ++c) CHECK(lib.coefficients(s)[r * lib.stride() + c] == 0);

    const loco::skeleton& sk = lib.skeleton().hierarchy;
    const standing_joints j(sk);
    auto space = loco::control_space<double>::build(lib);
    REQUIRE(space.ok());
    loco::controller_options<double> co;
    co.filter.enabled = false;
    co.fill_root_channels = true;
    loco::foot_locked_controller<double> ctrl(lib, *space, co);
    loco::controller_context<double> ctx;
    REQUIRE(ctrl.resize(ctx));
    std::vector<double> ch(lib.dof_count());
    loco::root_transform<double> root;
    const auto rep = ctrl.step(ctx, 1.0 / 60, {{0, 0, 0}}, loco::span<double>(ch), root);
    double ws = 0;
    for (int k = 0; k < rep.blend.count; ++k)
        if (static_cast<std::size_t>(rep.blend.samples[static_cast<std::size_t>(k)]) == s) ws += rep.blend.weights[static_cast<std::size_t>(k)];
    REQUIRE(ws > 1 - 1e-9);
    std::vector<iso> w(static_cast<std::size_t>(sk.joint_count()));
    REQUIRE(loco::forward_kinematics<double>(sk, loco::span<const double>(ch), loco::span<iso>(w)));
    for (int f = 0; f < 2; ++f) {
        CHECK(std::abs(standing_at(w, j.ankle[f]).z() - raw.ankle_z[f]) < stance_tol);
        CHECK(std::abs(standing_at(w, j.toe[f]).z() - raw.toe_z[f]) < stance_tol);
    }
    const Eigen::Vector3d d = standing_at(w, j.ankle[0]) - standing_at(w, j.ankle[1]);
    Eigen::Vector3d across = standing_at(w, j.hip[0]) - standing_at(w, j.hip[1]);
    across.z() = 0;
    across.normalize();
    // The left ankle to the left (not crossed), no wider apart than the clips' ankles go, side by side.
    CHECK(d.dot(across) > 0.05);
    CHECK(d.dot(across) <= raw.max_width + 0.01);
    CHECK(std::abs(d.dot(Eigen::Vector3d::UnitZ().cross(across))) < 0.1);
    const Eigen::Vector3d mid = 0.5 * (standing_at(w, j.hip[0]) + standing_at(w, j.hip[1]));
    const Eigen::Vector3d up = 0.5 * (standing_at(w, j.shoulder[0]) + standing_at(w, j.shoulder[1])) - mid;
    CHECK(std::atan2(std::hypot(up.x(), up.y()), up.z()) * 180 / 3.14159265358979323846 <= raw.max_tilt_deg + 1);
    // Feet under the hips: the ankles' midpoint within 10 cm of the mid-hip point, horizontally.
    const Eigen::Vector3d feet = 0.5 * (standing_at(w, j.ankle[0]) + standing_at(w, j.ankle[1]));
    CHECK(std::hypot(feet.x() - mid.x(), feet.y() - mid.y()) < 0.1);
}

// Walk at `speed`, command 0 for 3 s, walk again; 60 fps, input filter and foot lock on. From FK of the output:
// over the last second of the stop both toes and ankles stay at the stance level (within 1.5 cm of the lowest the
// walk puts them) and move < 1 cm, the mid-hip point moves < 0.02 m/s; no joint turns > 20 deg between frames over
// the whole run; after the restart the walker travels and each foot lifts again.
void check_stop_and_go(const loco::motion_library<double>& lib, double speed) {
    const loco::skeleton& sk = lib.skeleton().hierarchy;
    const standing_joints j(sk);
    auto space = loco::control_space<double>::build(lib);
    REQUIRE(space.ok());
    loco::controller_options<double> co;
    co.fill_root_channels = true;
    co.foot_lock.enabled = true;
    auto made = loco::foot_locked_controller<double>::create(lib, *space, co);
    REQUIRE_MESSAGE(made.ok(), made.err().to_string());
    const loco::foot_locked_controller<double>& ctrl = *made;
    loco::controller_context<double> ctx;
    REQUIRE(ctrl.resize(ctx));
    const double dt = 1.0 / 60;
    const int frames = 11 * 60, stop_at = 4 * 60, go_at = 7 * 60;
    std::vector<double> ch(lib.dof_count()), prev;
    loco::root_transform<double> root;
    std::vector<iso> w(static_cast<std::size_t>(sk.joint_count()));
    std::vector<std::array<Eigen::Vector3d, 5>> track;  // ankles, toes, mid-hip per frame
    double worst_turn = 0;
    int worst_frame = -1;
    for (int f = 0; f < frames; ++f) {
        const double v = f >= stop_at && f < go_at ? 0.0 : speed;
        ctrl.step(ctx, dt, {{v, 0, 0}}, loco::span<double>(ch), root);
        REQUIRE(loco::forward_kinematics<double>(sk, loco::span<const double>(ch), loco::span<iso>(w)));
        track.push_back({{standing_at(w, j.ankle[0]), standing_at(w, j.ankle[1]), standing_at(w, j.toe[0]), standing_at(w, j.toe[1]),
                          0.5 * (standing_at(w, j.hip[0]) + standing_at(w, j.hip[1]))}});
        if (!prev.empty())
            for (int jj = 0; jj < sk.joint_count(); ++jj) {
                if (sk.rotation_count(jj) == 0) continue;
                const Eigen::Matrix3d a = loco::joint_local_rotation<double>(sk, jj, loco::span<const double>(prev));
                const Eigen::Matrix3d b = loco::joint_local_rotation<double>(sk, jj, loco::span<const double>(ch));
                const double turn = Eigen::AngleAxisd(a.transpose() * b).angle() * 180 / 3.14159265358979323846;
                if (turn > worst_turn) {
                    worst_turn = turn;
                    worst_frame = f;
                }
            }
        prev = ch;
    }
    INFO("worst per-frame joint turn " << worst_turn << " deg at frame " << worst_frame);
    CHECK(worst_turn < 20);
    // Stance level: the lowest each joint goes while walking (before the stop).
    double low[4] = {1e9, 1e9, 1e9, 1e9};
    for (int f = 60; f < stop_at; ++f)
        for (int k = 0; k < 4; ++k) low[k] = std::min(low[k], track[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)].z());
    const int settled = go_at - 60;
    for (int f = settled; f < go_at; ++f)
        for (int k = 0; k < 4; ++k) {
            const auto& p = track[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)];
            CHECK(p.z() - low[k] < 0.015);
            const auto& q = track[static_cast<std::size_t>(settled)][static_cast<std::size_t>(k)];
            CHECK(std::hypot(p.x() - q.x(), p.y() - q.y()) < 0.01);
        }
    const auto& h0 = track[static_cast<std::size_t>(settled)][4];
    const auto& h1 = track[static_cast<std::size_t>(go_at - 1)][4];
    CHECK(std::hypot(h1.x() - h0.x(), h1.y() - h0.y()) / (static_cast<double>(go_at - 1 - settled) * dt) < 0.02);
    // Restart: travels, and each ankle rises well off its stance level at least once in the last 3 s.
    const auto& e = track.back()[4];
    CHECK(e.x() - h1.x() > speed * 1.5);
    for (int k = 0; k < 2; ++k) {
        double top = -1e9;
        for (int f = go_at; f < frames; ++f) top = std::max(top, track[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)].z());
        CHECK(top - low[k] > 0.05);
    }
}

}  // namespace

TEST_CASE("the synthetic walker without its standing clip gets a derived standing sample that stands and restarts") {
    std::vector<off::synthetic_spec> specs;
    for (const auto& s : off::default_synthetic_set())
        if (s.name != "synthetic_standing") specs.push_back(s);
    REQUIRE(specs.size() + 1 == off::default_synthetic_set().size());
    auto lib = off::build_synthetic_library<double>({}, nullptr, {}, specs);
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    REQUIRE(lib->sample_count() == specs.size() + 1);
    // The raw reference: the slowest straight walk of the set.
    auto raw = off::synthesize_walk({0.4, 0, 0}, "raw");
    REQUIRE(raw.ok());
    check_derived_pose(*lib, measure_raw(raw->clip), 0.01);
    check_stop_and_go(*lib, 1.0);

    // Off: no standing sample, and a 0 command then keeps walking (the hull has no origin).
    off::builder_options off_opt;
    off_opt.derive_standing = false;
    auto none = off::build_synthetic_library<double>(off_opt, nullptr, {}, specs);
    REQUIRE(none.ok());
    CHECK(none->sample_count() == specs.size());
    CHECK(derived_index(*none) == none->sample_count());
    CHECK_FALSE(off::has_standing_sample(none->data()));
}

TEST_CASE("a library with its own standing sample gets no derived one") {
    auto lib = off::build_synthetic_library<double>();
    REQUIRE(lib.ok());
    CHECK(derived_index(*lib) == lib->sample_count());
    CHECK(lib->sample_count() == off::default_synthetic_set().size());
}

TEST_CASE("derivation needs forward walking: a library of side steps only is refused with the reason") {
    std::vector<off::synthetic_spec> specs;
    for (const auto& s : off::default_synthetic_set())
        if (s.command.v_forward == 0 && s.command.v_lateral != 0 && s.command.omega == 0) specs.push_back(s);
    REQUIRE(!specs.empty());
    off::library_builder<double> b;
    for (const auto& s : specs) {
        auto c = off::synthesize_walk(s.command, s.name);
        REQUIRE(c.ok());
        off::builder_clip in;
        in.name = s.name;
        in.clip = &c->clip;
        REQUIRE(b.add(in).ok());
    }
    auto lib = b.finish();
    REQUIRE(lib.ok());
    CHECK_FALSE(b.standing().has_value());
    CHECK(derived_index(*lib) == lib->sample_count());
    bool said = false;
    for (const auto& w : b.warnings()) said = said || w.find("no forward walking cycle") != std::string::npos;
    CHECK(said);
}

TEST_CASE("CMU 16: the derived standing sample stands on both feet and the walker stops and restarts") {
    LOCO_REQUIRE_MOCAP(dir);
    const std::string d = dir + "/cmu16_retarget30/";
    const char* names[] = {"16_11_walk_veer_left.bvh", "16_13_walk_veer_right.bvh", "16_15_walk.bvh", "16_21_walk.bvh",
                           "16_17_walk_90-degree_left_turn.bvh", "16_19_walk_90-degree_right_turn.bvh"};
    std::vector<loco::motion_clip> clips;
    std::vector<double> first;
    for (const char* n : names) {
        if (!std::ifstream(d + n).good()) {
            MESSAGE("SKIPPED: " << d + n << " not found");
            return;
        }
        loco::bvh_read_options o;
        o.leading_tpose = loco::bvh_tpose::detect;
        loco::bvh_read_report rep;
        auto c = loco::read_bvh_file(d + n, o, &rep);
        REQUIRE_MESSAGE(c.ok(), c.err().to_string());
        first.push_back(rep.tpose_dropped ? c->frame_time : 0.0);
        clips.push_back(std::move(*c));
    }
    off::builder_options bo;
    bo.all_cycles = true;
    off::library_builder<double> b(bo);
    for (std::size_t i = 0; i < clips.size(); ++i) {
        off::builder_clip in;
        in.name = names[i];
        in.clip = &clips[i];
        in.first_time = first[i];
        auto r = b.add(in);
        REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    }
    auto lib = b.finish();
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    REQUIRE(b.standing().has_value());
    CHECK(b.standing()->ankle_height_error[0] < 0.01);
    CHECK(b.standing()->ankle_height_error[1] < 0.01);
    // Raw reference: the clips' mean stance level, their widest ankle separation and largest tilt.
    raw_figures raw;
    for (int f = 0; f < 2; ++f) raw.ankle_z[f] = raw.toe_z[f] = 0;
    for (const auto& c : clips) {
        const raw_figures one = measure_raw(c);
        for (int f = 0; f < 2; ++f) {
            raw.ankle_z[f] += one.ankle_z[f] / static_cast<double>(clips.size());
            raw.toe_z[f] += one.toe_z[f] / static_cast<double>(clips.size());
        }
        raw.max_width = std::max(raw.max_width, one.max_width);
        raw.max_tilt_deg = std::max(raw.max_tilt_deg, one.max_tilt_deg);
    }
    check_derived_pose(*lib, raw, 0.015);
    check_stop_and_go(*lib, 1.1);
}
