// The motion root is the pelvis whatever the skeleton convention (DESIGN.md 3): the synthetic walker written with
// carrier joints above the pelvis, a pelvis rest roll, position channels on every joint, Z-up axes and other rotation
// orders builds libraries that walk as the plain one does; turning and moving a clip on the ground changes nothing.
// On the real Bandai clips (a carrier `joint_Root` above `Hips`, rest roll 90 deg) a left curve stays upright and
// both feet lift.
#include <loco/io/bvh.hpp>
#include <loco/io/library_io.hpp>
#include <loco/offline/library_builder.hpp>
#include <loco/offline/synthetic_walker.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>

#include "support/clip_library.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace off = loco::offline;

namespace {

using conv_kind = off::skeleton_convention::carrier_kind;

// A small clip set: straight, curves both ways, diagonal both ways.
std::vector<off::synthetic_clip> convention_clip_set() {
    const off::walker_command cmds[] = {{1.0, 0, 0}, {0.8, 0.4, 0}, {1.2, 0, 0}, {0.9, -0.45, 0}, {0.8, 0, 0.25}, {0.8, 0, -0.25}};
    std::vector<off::synthetic_clip> out;
    int k = 0;
    for (const auto& c : cmds) {
        auto s = off::synthesize_walk(c, "conv_" + std::to_string(k++));
        REQUIRE(s.ok());
        out.push_back(std::move(*s));
    }
    return out;
}

loco::motion_library<double> build_from(const std::vector<loco::motion_clip>& clips, bool all_cycles = false) {
    off::builder_options bo;
    bo.all_cycles = all_cycles;
    return loco_test::library_of<double>(clips, bo);
}

std::vector<loco::motion_clip> rewrite_all(const std::vector<off::synthetic_clip>& set, const off::skeleton_convention& c) {
    std::vector<loco::motion_clip> out;
    for (const auto& s : set) {
        auto r = off::write_in_convention(s.clip, c);
        REQUIRE_MESSAGE(r.ok(), r.err().to_string());
        out.push_back(std::move(*r));
    }
    return out;
}

// The clips of `set` as synthesised (the plain convention).
std::vector<loco::motion_clip> plain_clips(const std::vector<off::synthetic_clip>& set) {
    std::vector<loco::motion_clip> out;
    for (const auto& s : set) out.push_back(s.clip);
    return out;
}

// World joint positions (metres) per frame, by joint name of `names`, of a walk synthesised at 60 fps from `lib`
// under a script of (t, v, omega, v_lateral) pieces. Rows: frame-major, then joint.
struct walk {
    std::vector<std::string> names;
    std::vector<Eigen::Vector3d> p;  // frames * names.size()
    std::size_t frames = 0;
    const Eigen::Vector3d& at(std::size_t f, std::size_t j) const { return p[f * names.size() + j]; }
};

walk synthesise(const loco::motion_library<double>& lib, const std::vector<std::array<double, 4>>& script, double seconds,
                const std::vector<std::string>& names) {
    const loco::control_space<double> cs = loco_test::space_of(lib);
    loco::controller_options<double> opt;
    opt.fill_root_channels = true;
    loco::controller<double> ctrl(lib, cs, opt);
    loco::controller_context<double> ctx;
    REQUIRE(ctrl.resize(ctx));
    const loco::skeleton& sk = lib.skeleton().hierarchy;
    std::vector<int> idx;
    for (const auto& n : names) {
        idx.push_back(sk.find_joint(n));
        REQUIRE(idx.back() >= 0);
    }
    std::vector<double> row(lib.dof_count(), 0.0);
    std::vector<Eigen::Isometry3d> world(static_cast<std::size_t>(sk.joint_count()));
    walk w;
    w.names = names;
    const double dt = 1.0 / 60;
    const std::size_t n = static_cast<std::size_t>(std::lround(seconds * 60));
    for (std::size_t f = 0; f < n; ++f) {
        const double t = static_cast<double>(f) * dt;
        std::array<double, 3> in{{script[0][1], script[0][2], script[0][3]}};
        for (const auto& s : script)
            if (t >= s[0]) in = {{s[1], s[2], s[3]}};
        loco::root_transform<double> root;
        ctrl.step(ctx, dt, in, loco::span<double>(row), root);
        REQUIRE(loco::forward_kinematics<double>(sk, loco::span<const double>(row), loco::span<Eigen::Isometry3d>(world)));
        // The channels written back give the pelvis the transform the step reported.
        const int pelvis = lib.data().root_joint;
        CHECK((world[static_cast<std::size_t>(pelvis)].translation() - root.position).norm() < 1e-9);
        for (int j : idx) w.p.push_back(world[static_cast<std::size_t>(j)].translation());
    }
    w.frames = n;
    return w;
}

const std::vector<std::string>& body_joints() {
    static const std::vector<std::string> n{"Hips",    "Spine1",  "Head",     "LeftHand", "RightHand", "LeftUpLeg",
                                            "LeftLeg", "LeftFoot", "RightFoot", "LeftToeBase", "RightToeBase"};
    return n;
}

const std::vector<std::array<double, 4>>& mixed_script() {
    static const std::vector<std::array<double, 4>> s{{0, 1.0, 0, 0}, {2, 0.9, 0.35, 0}, {4, 0.8, 0, 0.2}, {6, 1.1, -0.4, 0}};
    return s;
}

// The walk every convention is compared on: the mixed script for 8 s, the body joints.
walk mixed_walk(const loco::motion_library<double>& lib) { return synthesise(lib, mixed_script(), 8, body_joints()); }

double largest_difference(const walk& a, const walk& b) {
    REQUIRE(a.frames == b.frames);
    double worst = 0;
    for (std::size_t i = 0; i < a.p.size(); ++i) worst = std::max(worst, (a.p[i] - b.p[i]).norm());
    return worst;
}

}  // namespace

TEST_CASE("write_in_convention keeps every world joint position (the fixture is what it says)") {
    auto s = off::synthesize_walk({1.0, 0.3, 0.1}, "fixture");
    REQUIRE(s.ok());
    const loco::motion_clip& plain = s->clip;
    off::skeleton_convention c;
    c.carrier = conv_kind::ground;
    c.pelvis_rest_roll = 1.2;
    c.position_channels_everywhere = true;
    c.z_up = true;
    c.rotation_order = "YXZ";
    auto r = off::write_in_convention(plain, c);
    REQUIRE(r.ok());
    const loco::motion_clip& q = *r;
    CHECK(q.skeleton.joint_count() == plain.skeleton.joint_count() + 1);
    CHECK(q.skeleton.name(0) == "root");
    CHECK(q.skeleton.dof_count() == 6 * q.skeleton.joint_count());
    const loco::semantic_map m = loco::auto_semantic_map(q.skeleton);
    CHECK(q.skeleton.name(m.joint(loco::semantic_role::pelvis)) == "Hips");
    std::vector<Eigen::Isometry3d> wa(static_cast<std::size_t>(plain.skeleton.joint_count())),
        wb(static_cast<std::size_t>(q.skeleton.joint_count()));
    double worst = 0, carrier_moves = 0;
    for (std::size_t f = 0; f < plain.frame_count(); f += 7) {
        REQUIRE(loco::forward_kinematics<double>(plain.skeleton, plain.frame(f), loco::span<Eigen::Isometry3d>(wa)));
        REQUIRE(loco::forward_kinematics<double>(q.skeleton, q.frame(f), loco::span<Eigen::Isometry3d>(wb)));
        for (int j = 0; j < plain.skeleton.joint_count(); ++j)
            worst = std::max(worst, (wa[static_cast<std::size_t>(j)].translation() - wb[static_cast<std::size_t>(j + 1)].translation()).norm());
        carrier_moves = std::max(carrier_moves, wb[0].translation().norm());
    }
    CHECK(worst < 1e-12);
    CHECK(carrier_moves > 1.0);  // the ground carrier follows the walker
}

TEST_CASE("(a) a clip turned about the vertical and moved on the ground gives the same library within 1e-9") {
    const auto set = convention_clip_set();
    const std::vector<loco::motion_clip> plain = plain_clips(set);
    const loco::motion_library<double> a = build_from(plain);
    for (const double heading : {0.7, -2.9, 3.1}) {
        off::skeleton_convention c;
        c.heading = heading;
        c.ground_shift = Eigen::Vector2d(12.5, -7.25);
        const auto moved = rewrite_all(set, c);
        // Only the pelvis's channels changed.
        for (std::size_t i = 0; i < moved.size(); ++i)
            for (std::size_t f = 0; f < moved[i].frame_count(); ++f)
                for (std::size_t d = 6; d < moved[i].dof_count(); ++d) REQUIRE(moved[i].value(f, static_cast<int>(d)) == plain[i].value(f, static_cast<int>(d)));
        CHECK(std::abs(moved[0].value(0, 0) - plain[0].value(0, 0)) > 0.05);
        const loco::motion_library<double> b = build_from(moved);
        REQUIRE(a.sample_count() == b.sample_count());
        REQUIRE(a.channel_count() == b.channel_count());
        double worst = 0;
        for (std::size_t k = 0; k < a.data().coefficients.size(); ++k)
            worst = std::max(worst, std::abs(a.data().coefficients[k] - b.data().coefficients[k]));
        for (std::size_t k = 0; k < a.data().trends.size(); ++k)
            worst = std::max(worst, std::abs(a.data().trends[k] - b.data().trends[k]));
        for (std::size_t i = 0; i < a.sample_count(); ++i) {
            const auto &x = a.sample(i), &y = b.sample(i);
            for (double d : {x.v - y.v, x.omega - y.omega, x.v_lateral - y.v_lateral, x.v_forward - y.v_forward, x.period - y.period})
                worst = std::max(worst, std::abs(d));
            for (std::size_t foot = 0; foot < 2; ++foot) {
                REQUIRE(x.contacts[foot].size() == y.contacts[foot].size());
                for (std::size_t k = 0; k < x.contacts[foot].size(); ++k)
                    worst = std::max({worst, std::abs(x.contacts[foot][k].start - y.contacts[foot][k].start),
                                      std::abs(x.contacts[foot][k].end - y.contacts[foot][k].end)});
            }
        }
        for (std::size_t k = 0; k < 4; ++k) worst = std::max(worst, std::abs(a.data().base_rotation[k] - b.data().base_rotation[k]));
        MESSAGE("heading " << heading << ": largest library difference " << worst);
        CHECK(worst < 1e-9);
    }
}

TEST_CASE("(b) an identity carrier joint above the pelvis gives the same synthesised world joint positions within 1e-6 m") {
    const auto set = convention_clip_set();
    const std::vector<loco::motion_clip> plain = plain_clips(set);
    const walk ref = mixed_walk(build_from(plain));
    for (const bool with_channels : {true, false}) {
        off::skeleton_convention c;
        c.carrier = conv_kind::identity;
        c.carrier_channels = with_channels;
        const loco::motion_library<double> lib = build_from(rewrite_all(set, c));
        CHECK(lib.data().root_joint == 1);
        CHECK(lib.data().carrier_dofs.size() == (with_channels ? 6u : 0u));
        CHECK(lib.channel_count() == build_from(plain).channel_count());
        const walk w = mixed_walk(lib);
        const double d = largest_difference(ref, w);
        MESSAGE("identity carrier " << std::string(with_channels ? "with" : "without") << " channels: largest difference " << d << " m");
        CHECK(d < 1e-6);
    }
}

TEST_CASE("(c) a pelvis rest roll of 90 deg (Bandai's) walks as the plain walker does, within 1 mm") {
    const auto set = convention_clip_set();
    const std::vector<loco::motion_clip> plain = plain_clips(set);
    const walk ref = mixed_walk(build_from(plain));
    off::skeleton_convention c;
    c.pelvis_rest_roll = 0.5 * off::k_pi;
    const auto rolled = rewrite_all(set, c);
    // The pelvis's own Z channel sits near 90 deg, as in the Bandai files.
    CHECK(std::abs(rolled[0].value(0, rolled[0].skeleton.rotation_dof(0, 0)) - 0.5 * off::k_pi) < 0.3);
    const walk w = mixed_walk(build_from(rolled));
    const double d = largest_difference(ref, w);
    MESSAGE("pelvis rest roll 90 deg: largest difference " << d << " m");
    CHECK(d < 1e-3);
}

TEST_CASE("Bandai-like and engine-like skeletons walk as the plain walker does") {
    const auto set = convention_clip_set();
    const std::vector<loco::motion_clip> plain = plain_clips(set);
    const walk ref = mixed_walk(build_from(plain));
    struct variant {
        const char* what;
        off::skeleton_convention c;
        double tol;  // m
    };
    std::vector<variant> vs;
    {
        off::skeleton_convention c;  // Bandai: a zero carrier, rest roll, position channels everywhere
        c.carrier = conv_kind::identity;
        c.carrier_name = "joint_Root";
        c.pelvis_rest_roll = 0.5 * off::k_pi;
        c.position_channels_everywhere = true;
        vs.push_back({"Bandai-like", c, 1e-3});
    }
    {
        off::skeleton_convention c;  // engine: a root bone on the ground under the pelvis, turning with it
        c.carrier = conv_kind::ground;
        vs.push_back({"ground carrier", c, 1e-6});
    }
    {
        off::skeleton_convention c;  // a carrier at a constant transform that is not its rest pose
        c.carrier = conv_kind::constant;
        vs.push_back({"constant carrier", c, 1e-6});
    }
    {
        off::skeleton_convention c;  // Z-up file; XYZ there names the same axes as ZXY in the Y-up file
        c.z_up = true;
        c.rotation_order = "XYZ";
        vs.push_back({"Z-up XYZ", c, 1e-6});
    }
    {
        off::skeleton_convention c;  // another rotation order on every joint: Euler blends differ a little
        c.rotation_order = "YXZ";
        vs.push_back({"order YXZ", c, 0.01});
    }
    for (const auto& v : vs) {
        const walk w = mixed_walk(build_from(rewrite_all(set, v.c)));
        const double d = largest_difference(ref, w);
        MESSAGE(std::string(v.what) << ": largest difference " << d << " m");
        CHECK(d < v.tol);
    }
}

TEST_CASE("the pelvis and carrier data survive save -> load, and a pelvis without position channels is refused") {
    const auto set = convention_clip_set();
    off::skeleton_convention c;
    c.carrier = conv_kind::constant;
    const loco::motion_library<double> lib = build_from(rewrite_all(set, c));
    CHECK(lib.data().root_joint == 1);
    CHECK(lib.data().carrier_dofs == std::vector<int>({0, 1, 2, 3, 4, 5}));
    // The carrier's rest (its offset, zero rotation) is what the runtime writes, not the constant it was recorded at.
    CHECK(lib.data().carrier_values[0] == doctest::Approx(0.05));
    CHECK(lib.data().carrier_values[3] == 0);
    CHECK(lib.data().carrier_position[0] == doctest::Approx(0.05));
    const std::string bytes = loco::serialize_library(lib);
    auto back = loco::deserialize_library<double>(bytes, "carrier.loco");
    REQUIRE_MESSAGE(back.ok(), back.err().to_string());
    CHECK(loco::serialize_library(*back) == bytes);
    CHECK(back->data().carrier_values == lib.data().carrier_values);
    CHECK(back->data().carrier_rotation == lib.data().carrier_rotation);
    CHECK(back->data().carrier_position == lib.data().carrier_position);

    // A pelvis with rotation channels only cannot carry the world position: a clear error naming it.
    loco::motion_clip bad;
    using ct = loco::channel_type;
    REQUIRE(bad.skeleton.add_joint("root", -1, Eigen::Vector3d::Zero(), {ct::x_position, ct::y_position, ct::z_position}).ok());
    REQUIRE(bad.skeleton.add_joint("Hips", 0, Eigen::Vector3d::Zero(), {ct::z_rotation, ct::x_rotation, ct::y_rotation}).ok());
    bad.frames.assign(6 * 40, 0.0);
    off::library_builder<double> b;
    off::builder_clip in;
    in.name = "bad.bvh";
    in.clip = &bad;
    auto r = b.add(in);
    REQUIRE(!r.ok());
    CHECK(r.err().to_string().find("bad.bvh") != std::string::npos);
}

TEST_CASE("Bandai clips: a left curve stays upright and both feet lift") {
    LOCO_REQUIRE_MOCAP(root);
    const std::string dir = root + "/bandai";
    const std::vector<std::string> files = loco_test::bvh_files(dir);
    if (files.empty()) {
        MESSAGE("SKIPPED: no Bandai clips in " << dir);
        return;
    }
    const loco_test::read_clips in = loco_test::read_as_tool(files);
    off::builder_options bo;
    bo.all_cycles = true;  // the tool's default
    const auto lib = loco_test::library_of<double>(in.clips, bo, files, in.first_time);
    CHECK(lib.skeleton().hierarchy.name(lib.data().root_joint) == "Hips");
    CHECK(lib.data().carrier_dofs.size() == 6);
    const std::vector<std::string> names{"UpperLeg_L", "UpperLeg_R", "UpperArm_L", "UpperArm_R", "Toes_L", "Toes_R"};
    const walk w = synthesise(lib, {{0, 1.0, 0.5, 0}}, 20, names);
    double tilt = 0, ground = 1e9;
    for (std::size_t f = 0; f < w.frames; ++f) {
        const Eigen::Vector3d hip = 0.5 * (w.at(f, 0) + w.at(f, 1)), sh = 0.5 * (w.at(f, 2) + w.at(f, 3));
        const Eigen::Vector3d u = (sh - hip).normalized();
        tilt = std::max(tilt, std::acos(std::min(1.0, u.z())) * 180 / off::k_pi);
        ground = std::min({ground, w.at(f, 4).z(), w.at(f, 5).z()});
    }
    // Toe-off: the toe joint's horizontal speed rising above 0.6 m/s after it was planted (below 0.2 m/s); each
    // swing must lift the toe by 2 cm over the lowest toe height of the walk.
    int toe_offs[2] = {0, 0};
    double smallest_lift = 1e9;
    for (int s = 0; s < 2; ++s) {
        bool planted = false, swing = false;
        double lift = 0;
        for (std::size_t f = 1; f < w.frames; ++f) {
            const Eigen::Vector3d d = w.at(f, static_cast<std::size_t>(4 + s)) - w.at(f - 1, static_cast<std::size_t>(4 + s));
            const double speed = std::hypot(d.x(), d.y()) * 60;
            if (speed < 0.2) {
                if (swing) smallest_lift = std::min(smallest_lift, lift);
                planted = true;
                swing = false;
            }
            if (swing) lift = std::max(lift, w.at(f, static_cast<std::size_t>(4 + s)).z() - ground);
            if (planted && speed > 0.6) {
                ++toe_offs[s];
                planted = false;
                swing = true;
                lift = 0;
            }
        }
    }
    MESSAGE("Bandai left curve (v 1.0, omega 0.5), 20 s: torso tilt max " << tilt << " deg, toe-offs left " << toe_offs[0]
                                                                         << ", right " << toe_offs[1] << ", smallest swing lift " << smallest_lift << " m");
    CHECK(tilt < 10);
    CHECK(smallest_lift > 0.02);
    CHECK(toe_offs[0] >= 10);
    CHECK(toe_offs[1] >= 10);
}
