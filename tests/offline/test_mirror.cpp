// Left/right mirror of a motion clip (offline/mirror.hpp): pairs from names and files, the reflection in several
// skeleton conventions (rest orientations, rotation orders, carrier roots, position channels on every joint), a head
// without an end-site offset turned with its neck, the measured velocities of mirrored turns, and the shared real
// clips when present.
#include <loco/io/bvh.hpp>
#include <loco/offline/cycle.hpp>
#include <loco/offline/mirror.hpp>
#include <loco/offline/synthetic_walker.hpp>

#include "support/test_support.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

namespace off = loco::offline;
using loco::motion_clip;
using loco::skeleton;

const double mir_pi = 3.14159265358979323846;

// A skeleton of named joints (parent by name, "" for a root) with 3 rotation channels each, for the pairing tests.
skeleton mir_named(const std::vector<std::pair<std::string, std::string>>& joints) {
    skeleton s;
    using ct = loco::channel_type;
    for (const auto& j : joints) {
        auto r = s.add_joint(j.first, j.second.empty() ? -1 : s.find_joint(j.second), Eigen::Vector3d::Zero(),
                             {ct::z_rotation, ct::x_rotation, ct::y_rotation});
        REQUIRE(r.ok());
    }
    return s;
}

std::string mir_partner(const skeleton& s, const off::mirror_map& m, const std::string& name) {
    const int j = s.find_joint(name);
    REQUIRE(j >= 0);
    return s.name(m.partner[static_cast<std::size_t>(j)]);
}

std::vector<Eigen::Isometry3d> mir_fk(const motion_clip& c, std::size_t f) {
    std::vector<Eigen::Isometry3d> w(static_cast<std::size_t>(c.skeleton.joint_count()));
    REQUIRE(loco::forward_kinematics<double>(c.skeleton, c.frame(f), loco::span<Eigen::Isometry3d>(w)));
    return w;
}

// The same motion in another skeleton convention: joint j's local frame turned by q[j] (world rotation
// W~_j = W_j q_j, so offsets o~_j = q_parent^T o_j and end sites q_j^T e_j), rotation channels in `orders[j]`, position
// channels on every joint when `all_positions` (equal to the offset, as in the Bandai files), and an identity carrier
// root "joint_Root" with six channels above the pelvis when `carrier`. World joint positions are unchanged.
motion_clip mir_convert(const motion_clip& src, const std::vector<Eigen::Matrix3d>& q, const std::vector<std::string>& orders,
                        bool all_positions, bool carrier) {
    using ct = loco::channel_type;
    const skeleton& s = src.skeleton;
    const int n = s.joint_count();
    const int shift = carrier ? 1 : 0;
    skeleton t;
    t.set_file_to_world(s.file_to_world());
    t.set_unit_scale(s.unit_scale());
    const std::vector<ct> six{ct::x_position, ct::y_position, ct::z_position, ct::z_rotation, ct::x_rotation, ct::y_rotation};
    if (carrier) REQUIRE(t.add_joint("joint_Root", -1, Eigen::Vector3d::Zero(), six).ok());
    auto qp = [&](int j) { return s.parent(j) < 0 ? Eigen::Matrix3d::Identity() : q[static_cast<std::size_t>(s.parent(j))]; };
    for (int j = 0; j < n; ++j) {
        std::vector<ct> ch;
        if (all_positions || s.has_position_channels(j)) ch = {ct::x_position, ct::y_position, ct::z_position};
        for (char c : orders[static_cast<std::size_t>(j)])
            ch.push_back(c == 'X' ? ct::x_rotation : (c == 'Y' ? ct::y_rotation : ct::z_rotation));
        const int p = s.parent(j) < 0 ? (carrier ? 0 : -1) : s.parent(j) + shift;
        auto r = t.add_joint(s.name(j), p, qp(j).transpose() * s.offset(j), ch);
        REQUIRE(r.ok());
        if (s.has_end_site(j)) t.set_end_site(*r, q[static_cast<std::size_t>(j)].transpose() * s.end_site(j));
    }
    motion_clip out;
    out.skeleton = t;
    out.frame_time = src.frame_time;
    out.frames.assign(src.frame_count() * static_cast<std::size_t>(t.dof_count()), 0.0);
    for (std::size_t f = 0; f < src.frame_count(); ++f) {
        const auto row = src.frame(f);
        auto dst = out.frame(f);
        for (int j = 0; j < n; ++j) {
            const int tj = j + shift;
            const Eigen::Matrix3d r = qp(j).transpose() * loco::joint_local_rotation<double>(s, j, row) * q[static_cast<std::size_t>(j)];
            const Eigen::Vector3d tr = qp(j).transpose() * loco::joint_local_translation<double>(s, j, row);
            // Continuous channels, as in a file: the Euler solution nearest the previous frame's.
            const auto e = loco::to_euler_ordered<double>(orders[static_cast<std::size_t>(j)].c_str(), r);
            std::array<double, 3> best = e;
            if (f > 0) {
                const auto prev = out.frame(f - 1);
                const std::array<double, 3> alt{{e[0] + mir_pi, mir_pi - e[1], e[2] + mir_pi}};
                double c0 = 0, c1 = 0;
                std::array<double, 3> a0{}, a1{};
                for (std::size_t i = 0; i < 3; ++i) {
                    const double ref = prev[static_cast<std::size_t>(t.rotation_dof(tj, static_cast<int>(i)))];
                    a0[i] = loco::align_branch(e[i], ref);
                    a1[i] = loco::align_branch(alt[i], ref);
                    c0 += std::abs(a0[i] - ref);
                    c1 += std::abs(a1[i] - ref);
                }
                best = c1 < c0 ? a1 : a0;
            }
            for (int i = 0; i < 3; ++i) dst[static_cast<std::size_t>(t.rotation_dof(tj, i))] = best[static_cast<std::size_t>(i)];
            for (int a = 0; a < 3; ++a)
                if (t.position_dof(tj, a) >= 0) dst[static_cast<std::size_t>(t.position_dof(tj, a))] = tr[a];
        }
    }
    return out;
}

Eigen::Matrix3d mir_rz(double deg) { return Eigen::AngleAxisd(deg * mir_pi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d mir_rx(double deg) { return Eigen::AngleAxisd(deg * mir_pi / 180, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

// The conventions the reflection is tested in (all on the synthetic walker's motion).
struct mir_convention {
    std::string name;
    motion_clip clip;
    std::vector<Eigen::Matrix3d> q;  // per joint of the synthetic skeleton (see mir_convert)
    bool axis_aligned = true;        // every q a signed permutation
    int shift = 0;                   // joints added in front (carrier)
};

std::vector<mir_convention> mir_conventions(const motion_clip& plain) {
    const skeleton& s = plain.skeleton;
    const std::size_t n = static_cast<std::size_t>(s.joint_count());
    std::vector<mir_convention> out;
    const std::vector<Eigen::Matrix3d> ident(n, Eigen::Matrix3d::Identity());
    out.push_back({"plain (ZXY, T-pose rest)", plain, ident, true, 0});
    {  // Bandai's pelvis: a rest roll of 90 degrees, carried by the channels.
        std::vector<Eigen::Matrix3d> q = ident;
        q[static_cast<std::size_t>(s.find_joint("Hips"))] = mir_rz(90);
        out.push_back({"pelvis rest roll 90 deg, ZXY", mir_convert(plain, q, std::vector<std::string>(n, "ZXY"), false, false), q, true, 0});
        out.push_back({"pelvis rest roll 90 deg, ZYX (cgspeed order)",
                       mir_convert(plain, q, std::vector<std::string>(n, "ZYX"), false, false), q, true, 0});
    }
    {  // Bandai's shape: bones along local +x on the left and the spine, along -x on the right (Maya-style mirrored
       // frames), position channels on every joint, an identity carrier root above the pelvis.
        std::vector<Eigen::Matrix3d> q(n);
        for (std::size_t j = 0; j < n; ++j) {
            const std::string& nm = s.name(static_cast<int>(j));
            const bool right = nm.rfind("Right", 0) == 0;
            const bool leg = nm.find("Leg") != std::string::npos || nm.find("Foot") != std::string::npos ||
                             nm.find("Toe") != std::string::npos;
            const bool arm = nm.find("Shoulder") != std::string::npos || nm.find("Arm") != std::string::npos ||
                             nm.find("Hand") != std::string::npos;
            Eigen::Matrix3d base = mir_rz(90);            // local x up (spine, head)
            if (leg) base = mir_rz(-90);                  // local x down
            if (arm) base = right ? Eigen::Matrix3d(mir_rz(180) * mir_rx(180)) : Eigen::Matrix3d::Identity();  // along the arm
            if (leg && right) base = base * mir_rz(180);  // right leg: local x up the bone
            q[j] = base;
        }
        q[static_cast<std::size_t>(s.find_joint("Hips"))] = mir_rz(90);
        out.push_back({"Bandai-like frames, position channels everywhere, carrier root, ZXY",
                       mir_convert(plain, q, std::vector<std::string>(n, "ZXY"), true, true), q, true, 1});
    }
    {  // Arbitrary (non axis-aligned) local frames and mixed orders.
        std::mt19937_64 rng(loco_test::logged_seed(20261224, "mirror conventions: random frames"));
        std::normal_distribution<double> g(0, 1);
        std::vector<Eigen::Matrix3d> q(n);
        std::vector<std::string> orders(n);
        const char* const ord[3] = {"ZYX", "XYZ", "YZX"};
        for (std::size_t j = 0; j < n; ++j) {
            Eigen::Quaterniond r(g(rng), g(rng), g(rng), g(rng));
            q[j] = r.normalized().toRotationMatrix();
            orders[j] = ord[j % 3];
        }
        out.push_back({"random local frames, ZYX/XYZ/YZX", mir_convert(plain, q, orders, false, false), q, false, 0});
    }
    return out;
}

off::synthetic_clip mir_walk(double vf, double w, double vl) {
    off::walker_options o;
    o.fps = 30;
    o.cycles = 3.4;
    auto c = off::synthesize_walk({vf, w, vl}, "mirror test walk", o);
    REQUIRE(c.ok());
    return std::move(*c);
}

// |x - y| <= rel |y| + abs.
bool mir_close(double x, double y, double rel, double abs) { return std::abs(x - y) <= rel * std::abs(y) + abs; }

// Largest |a - b| over the clip's channels, rotation channels compared modulo 2 pi.
double mir_channel_distance(const motion_clip& a, const motion_clip& b) {
    const skeleton& s = a.skeleton;
    std::vector<char> rot(a.dof_count(), 0);
    for (int j = 0; j < s.joint_count(); ++j)
        for (int i = 0; i < s.rotation_count(j); ++i) rot[static_cast<std::size_t>(s.rotation_dof(j, i))] = 1;
    double d = 0;
    for (std::size_t f = 0; f < a.frame_count(); ++f)
        for (std::size_t k = 0; k < a.dof_count(); ++k) {
            const double x = a.frame(f)[k], y = b.frame(f)[k];
            const double e = rot[k] ? std::abs(loco::angle_difference(x, y)) : std::abs(x - y);
            d = std::max(d, e);
        }
    return d;
}

}  // namespace

TEST_CASE("mirror pairs: semantic map, name rules of the shared clips, a user's pair file, errors naming the joint") {
    {  // cgspeed / MotionBuilder names.
        const skeleton s = mir_named({{"Hips", ""}, {"LHipJoint", "Hips"}, {"LeftUpLeg", "LHipJoint"}, {"RHipJoint", "Hips"},
                                      {"RightUpLeg", "RHipJoint"}, {"LowerBack", "Hips"}, {"Spine", "LowerBack"},
                                      {"LeftShoulder", "Spine"}, {"LeftArm", "LeftShoulder"}, {"LThumb", "LeftArm"},
                                      {"RightShoulder", "Spine"}, {"RightArm", "RightShoulder"}, {"RThumb", "RightArm"},
                                      {"Head", "Spine"}});
        auto m = off::make_mirror_map(s);
        REQUIRE(m.ok());
        CHECK(mir_partner(s, *m, "LHipJoint") == "RHipJoint");
        CHECK(mir_partner(s, *m, "LeftUpLeg") == "RightUpLeg");
        CHECK(mir_partner(s, *m, "RightShoulder") == "LeftShoulder");
        CHECK(mir_partner(s, *m, "LThumb") == "RThumb");
        CHECK(mir_partner(s, *m, "LowerBack") == "LowerBack");  // "L" before a capital is a side only if "RowerBack" existed
        CHECK(mir_partner(s, *m, "Head") == "Head");
        CHECK(m->pair_count() == 5);
    }
    {  // CMU ASF style (the retargeted CMU-16 clips) and Bandai's suffixes.
        const skeleton s = mir_named({{"pelvis", ""}, {"lfemur", "pelvis"}, {"ltibia", "lfemur"}, {"rfemur", "pelvis"},
                                      {"rtibia", "rfemur"}, {"thorax", "pelvis"}, {"lclavicle", "thorax"},
                                      {"rclavicle", "thorax"}, {"head", "thorax"}});
        auto m = off::make_mirror_map(s);
        REQUIRE(m.ok());
        CHECK(mir_partner(s, *m, "lfemur") == "rfemur");
        CHECK(mir_partner(s, *m, "rtibia") == "ltibia");
        CHECK(mir_partner(s, *m, "lclavicle") == "rclavicle");
        CHECK(mir_partner(s, *m, "thorax") == "thorax");
        const skeleton b = mir_named({{"joint_Root", ""}, {"Hips", "joint_Root"}, {"Spine", "Hips"}, {"Shoulder_L", "Spine"},
                                      {"Shoulder_R", "Spine"}, {"UpperLeg_L", "Hips"}, {"UpperLeg_R", "Hips"},
                                      {"mixamorig:LeftHand", "Shoulder_L"}, {"mixamorig:RightHand", "Shoulder_R"}});
        auto mb = off::make_mirror_map(b);
        REQUIRE(mb.ok());
        CHECK(mir_partner(b, *mb, "UpperLeg_L") == "UpperLeg_R");
        CHECK(mir_partner(b, *mb, "Shoulder_R") == "Shoulder_L");
        CHECK(mir_partner(b, *mb, "mixamorig:LeftHand") == "mixamorig:RightHand");
        CHECK(mir_partner(b, *mb, "joint_Root") == "joint_Root");
    }
    // Names that do not say it: a pair file. Comments, blank lines; errors carry the file and line.
    const skeleton s = mir_named({{"pelvis", ""}, {"thighA", "pelvis"}, {"shinA", "thighA"}, {"thighB", "pelvis"},
                                  {"shinB", "thighB"}, {"chest", "pelvis"}});
    {
        auto m = off::make_mirror_map(s);
        REQUIRE(m.ok());
        CHECK(m->pair_count() == 0);
    }
    const std::string path = "test_mirror_pairs.txt";
    std::ofstream(path) << "# left right\n\nthighA thighB\n  shinA   shinB  # knees\n";
    auto pairs = off::read_mirror_pairs(path);
    REQUIRE(pairs.ok());
    REQUIRE(pairs->size() == 2);
    CHECK((*pairs)[1].line == 4);
    auto m = off::make_mirror_map(s, *pairs, path);
    REQUIRE(m.ok());
    CHECK(mir_partner(s, *m, "shinB") == "shinA");
    CHECK(mir_partner(s, *m, "chest") == "chest");
    std::ofstream(path) << "thighA thighB\nshinA\n";
    auto bad = off::read_mirror_pairs(path);
    REQUIRE(!bad.ok());
    CHECK(bad.err().code == loco::error_code::parse_error);
    CHECK(bad.err().line == 2);
    CHECK(bad.err().file == path);
    auto unknown = off::make_mirror_map(s, {{"thighA", "thighC", 7}}, path);
    REQUIRE(!unknown.ok());
    CHECK(unknown.err().message.find("thighC") != std::string::npos);
    CHECK(unknown.err().line == 7);
    // Pairs whose parents are not mirrors of each other.
    auto crossed = off::make_mirror_map(s, {{"thighA", "thighB", 1}, {"shinA", "chest", 2}});
    REQUIRE(!crossed.ok());
    CHECK(crossed.err().message.find("shinA") != std::string::npos);
    std::remove(path.c_str());
    CHECK(!off::read_mirror_pairs("/nonexistent/mirror_pairs.txt").ok());
    // A joint named as a side without its partner.
    const skeleton lonely = mir_named({{"Hips", ""}, {"LeftUpLeg", "Hips"}, {"RightUpLeg", "Hips"}, {"LeftHand", "Hips"}});
    auto e = off::make_mirror_map(lonely);
    REQUIRE(!e.ok());
    CHECK(e.err().message.find("'LeftHand'") != std::string::npos);
}

TEST_CASE("mirror: twice gives the original; positions are the mirror images of the partners' (FK), in every convention") {
  // A straight walk (its mean pose is nearly symmetric) and a curve with drift (its mean pose leans and twists).
  for (const auto& cmd : {std::array<double, 4>{{1.2, 0.0, 0.0, 1.0}}, std::array<double, 4>{{1.1, 0.45, 0.2, 15.0}}}) {
    CAPTURE(cmd[1]);
    const off::synthetic_clip walk = mir_walk(cmd[0], cmd[1], cmd[2]);
    const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
    std::vector<mir_convention> convs = mir_conventions(walk.clip);
    // The plain skeleton's rest pose is a symmetric T-pose: its true mirror is W'_j = M W_pi(j) S, S = F^T M F.
    const skeleton& ps = walk.clip.skeleton;
    const Eigen::Matrix3d S = ps.file_to_world().transpose() * M * ps.file_to_world();
    auto pm = off::make_mirror_map(ps);
    REQUIRE(pm.ok());
    auto plain_mirror = off::mirror_clip(walk.clip, *pm);
    REQUIRE(plain_mirror.ok());
    for (const mir_convention& cv : convs) {
        CAPTURE(cv.name);
        const motion_clip& c = cv.clip;
        // The conversion kept the motion.
        for (std::size_t f : {std::size_t(0), c.frame_count() / 2}) {
            const auto a = mir_fk(walk.clip, f), b = mir_fk(c, f);
            for (int j = 0; j < ps.joint_count(); ++j)
                REQUIRE((a[static_cast<std::size_t>(j)].translation() - b[static_cast<std::size_t>(j + cv.shift)].translation()).norm() < 1e-9);
        }
        auto map = off::make_mirror_map(c.skeleton);
        REQUIRE(map.ok());
        auto once = off::mirror_clip(c, *map);
        REQUIRE(once.ok());
        CHECK(once->skeleton.same_hierarchy(c.skeleton, 0));
        auto twice = off::mirror_clip(*once, *map);
        REQUIRE(twice.ok());
        CHECK(mir_channel_distance(*twice, c) < 1e-9);
        double pos_err = 0, site_err = 0, rot_err = 0;
        for (std::size_t f = 0; f < c.frame_count(); f += 3) {
            const auto w = mir_fk(c, f), wm = mir_fk(*once, f), wp = mir_fk(walk.clip, f), wpm = mir_fk(*plain_mirror, f);
            for (int j = 0; j < c.skeleton.joint_count(); ++j) {
                const auto k = static_cast<std::size_t>(map->partner[static_cast<std::size_t>(j)]);
                const auto uj = static_cast<std::size_t>(j);
                pos_err = std::max(pos_err, (wm[uj].translation() - M * w[k].translation()).norm());
                if (c.skeleton.has_end_site(j))
                    site_err = std::max(site_err, (loco::end_site_position<double>(once->skeleton, wm, j) -
                                                   M * loco::end_site_position<double>(c.skeleton, w, static_cast<int>(k)))
                                                      .norm());
                if (j < cv.shift) continue;
                // World orientation: the true mirror (plain skeleton) carried into this convention's frames.
                const std::size_t pj = uj - static_cast<std::size_t>(cv.shift);
                if (cv.name.rfind("plain", 0) == 0) {
                    const auto pk = static_cast<std::size_t>(pm->partner[pj]);
                    rot_err = std::max(rot_err, (wpm[pj].linear() - M * wp[pk].linear() * S).norm());
                } else {
                    const double re = (wm[uj].linear() - wpm[pj].linear() * cv.q[pj]).norm();
                    rot_err = std::max(rot_err, re);
                }
            }
        }
        CHECK(pos_err < 1e-9);
        CHECK(site_err < 1e-9);
        // Axis-aligned frames: the reflection is found exactly. Arbitrary frames: the twist of a joint with one
        // child along its bone is taken from the clip's mean pose (a few degrees; |dR|_F = 2 sqrt(2) sin(angle / 2)).
        if (cv.axis_aligned) CHECK(rot_err < 1e-9);
        else CHECK(rot_err < 2 * std::sqrt(2.0) * std::sin(cmd[3] * mir_pi / 180 / 2));
        MESSAGE(cv.name << ": |W' - true mirror|_F max " << rot_err);
    }
  }
}

TEST_CASE("mirror: a head without an end site offset, turned with its neck by 70 degrees, mirrors as the head") {
    // Nothing of the head's own fixes its plane; the body's heading frame would see the neck's and the head's twist
    // together (70 degrees, beyond the 45-degree snap) and reflect the head across the wrong axis.
    off::synthetic_clip walk = mir_walk(1.2, 0.0, 0.0);
    motion_clip& c = walk.clip;
    const int neck = c.skeleton.find_joint("Neck"), head = c.skeleton.find_joint("Head");
    REQUIRE(neck >= 0);
    REQUIRE(head >= 0);
    c.skeleton.set_end_site(head, Eigen::Vector3d::Zero());
    const Eigen::Matrix3d twist(Eigen::AngleAxisd(35 * mir_pi / 180, Eigen::Vector3d::UnitY()));  // about the bone
    for (std::size_t f = 0; f < c.frame_count(); ++f)
        for (int j : {neck, head}) {
            const std::string order = c.skeleton.rotation_order(j);
            const Eigen::Matrix3d r = loco::joint_local_rotation<double>(c.skeleton, j, c.frame(f)) * twist;
            const auto e = loco::to_euler_ordered<double>(order.c_str(), r);
            for (int i = 0; i < 3; ++i) c.frame(f)[static_cast<std::size_t>(c.skeleton.rotation_dof(j, i))] = e[static_cast<std::size_t>(i)];
        }
    auto map = off::make_mirror_map(c.skeleton);
    REQUIRE(map.ok());
    auto m = off::mirror_clip(c, *map);
    REQUIRE_MESSAGE(m.ok(), m.err().to_string());
    // The rest pose is a symmetric T-pose: the true mirror of a joint on the sagittal plane is W'_j = M W_j S.
    const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
    const Eigen::Matrix3d S = c.skeleton.file_to_world().transpose() * M * c.skeleton.file_to_world();
    double err_neck = 0, err_head = 0;
    for (std::size_t f = 0; f < c.frame_count(); f += 7) {
        const auto w = mir_fk(c, f), wm = mir_fk(*m, f);
        err_neck = std::max(err_neck, (wm[static_cast<std::size_t>(neck)].linear() - M * w[static_cast<std::size_t>(neck)].linear() * S).norm());
        err_head = std::max(err_head, (wm[static_cast<std::size_t>(head)].linear() - M * w[static_cast<std::size_t>(head)].linear() * S).norm());
    }
    CHECK(err_neck < 1e-9);
    CHECK(err_head < 1e-9);
}

TEST_CASE("mirror: a left turn measures as a right turn; the mirrored cycle starts at its own left toe-off") {
    for (const auto& cmd : {std::array<double, 3>{{1.1, 0.45, 0.2}}, std::array<double, 3>{{0.8, 0.4, 0.0}},
                            std::array<double, 3>{{0.9, 0.0, 0.3}}}) {
        CAPTURE(cmd[0]);
        CAPTURE(cmd[1]);
        CAPTURE(cmd[2]);
        const off::synthetic_clip walk = mir_walk(cmd[0], cmd[1], cmd[2]);
        for (const mir_convention& cv : mir_conventions(walk.clip)) {
            CAPTURE(cv.name);
            auto map = off::make_mirror_map(cv.clip.skeleton);
            REQUIRE(map.ok());
            auto mc = off::mirror_clip(cv.clip, *map);
            REQUIRE(mc.ok());
            off::analysis_options all;
            all.all_cycles = true;
            auto a = off::analyze_clip(cv.clip, "original", 0, all);
            auto b = off::analyze_clip(*mc, "mirror", 0, all);
            REQUIRE(a.ok());
            REQUIRE(b.ok());
            REQUIRE(!b->cycles.empty());
            // The mirror's left toe-offs are the original's right toe-offs, and its cycles start there.
            REQUIRE(b->gait.left.toe_offs.size() == a->gait.right.toe_offs.size());
            for (std::size_t i = 0; i < a->gait.right.toe_offs.size(); ++i)
                CHECK(b->gait.left.toe_offs[i] == doctest::Approx(a->gait.right.toe_offs[i]).epsilon(1e-9));
            for (const auto& c : b->cycles) {
                bool at_right_toe_off = false;
                for (double t : a->gait.right.toe_offs) at_right_toe_off = at_right_toe_off || std::abs(t - c.cycle.t0) < 1e-9;
                CHECK(at_right_toe_off);
                CHECK(c.left_toe_off == doctest::Approx(c.cycle.t0));
            }
            // Whole cycles of a constant command: the mirror measures the command mirrored.
            for (const auto& c : b->cycles) {
                const auto& v = c.velocities;
                CHECK(mir_close(v.omega, -cmd[1], 0.02, 0.005));
                CHECK(mir_close(v.v_lateral, -cmd[2], 0.02, 0.005));
                CHECK(mir_close(v.v, std::hypot(cmd[0], cmd[2]), 0.02, 0.0));
            }
            // Over the same window the original measures exactly the opposite omega and v_lateral.
            auto tr = off::extract_tracks(cv.clip, loco::auto_semantic_map(cv.clip.skeleton), 0);
            REQUIRE(tr.ok());
            for (const auto& c : b->cycles) {
                auto o = off::measure_cycle(*tr, c.cycle.t0, c.cycle.t1, {}, "original");
                REQUIRE(o.ok());
                CHECK(o->omega == doctest::Approx(-c.velocities.omega).epsilon(1e-9).scale(1e-9));
                CHECK(o->v_lateral == doctest::Approx(-c.velocities.v_lateral).epsilon(1e-9).scale(1e-9));
                CHECK(o->v == doctest::Approx(c.velocities.v).epsilon(1e-9));
            }
        }
    }
}

TEST_CASE("mirror: errors name the joint (asymmetric skeleton, channels that cannot hold the mirror)") {
    const off::synthetic_clip walk = mir_walk(1.0, 0.3, 0.0);
    {
        motion_clip c = walk.clip;
        const int r = c.skeleton.find_joint("RightUpLeg");
        c.skeleton.set_offset(r, c.skeleton.offset(r) + Eigen::Vector3d(0, 0.05, 0));
        auto map = off::make_mirror_map(c.skeleton);
        REQUIRE(map.ok());
        auto m = off::mirror_clip(c, *map, "asym.bvh");
        REQUIRE(!m.ok());
        MESSAGE(m.err().to_string());
        CHECK(m.err().message.find("'LeftUpLeg'") != std::string::npos);
        CHECK(m.err().message.find("'RightUpLeg'") != std::string::npos);
        CHECK(m.err().file == "asym.bvh");
        map->tolerance = 0.06;  // within a looser tolerance it mirrors
        CHECK(off::mirror_clip(c, *map).ok());
    }
    {  // The right knee has channels Y X only: the mirror of the left knee's rotation about z cannot be held.
        const motion_clip& c = walk.clip;
        const skeleton& s = c.skeleton;
        skeleton t;
        t.set_file_to_world(s.file_to_world());
        using ct = loco::channel_type;
        const int rk = s.find_joint("RightLeg"), lk = s.find_joint("LeftLeg");
        for (int j = 0; j < s.joint_count(); ++j) {
            std::vector<ct> ch(s.channels(j).begin(), s.channels(j).end());
            if (j == rk) ch = {ct::y_rotation, ct::x_rotation};
            REQUIRE(t.add_joint(s.name(j), s.parent(j), s.offset(j), ch).ok());
            if (s.has_end_site(j)) t.set_end_site(j, s.end_site(j));
        }
        motion_clip d;
        d.skeleton = t;
        d.frame_time = c.frame_time;
        for (std::size_t f = 0; f < c.frame_count(); ++f)
            for (int j = 0; j < s.joint_count(); ++j) {
                const auto row = c.frame(f);
                for (int i = 0; i < s.channel_count(j); ++i) {
                    const double v = row[static_cast<std::size_t>(s.first_dof(j) + i)];
                    if (j == rk && i == 0) continue;                    // the dropped Z channel
                    d.frames.push_back(j == lk && i == 0 ? v + 0.2 : v);  // the left knee turns about z
                }
            }
        REQUIRE(d.frames.size() == c.frame_count() * static_cast<std::size_t>(t.dof_count()));
        auto map = off::make_mirror_map(d.skeleton);
        REQUIRE(map.ok());
        auto m = off::mirror_clip(d, *map);
        REQUIRE(!m.ok());
        CHECK(m.err().message.find("'RightLeg'") != std::string::npos);
        CHECK(m.err().message.find("'YX'") != std::string::npos);
    }
}

TEST_CASE("mirror: the shared real clips (CMU-16 veer left in both skeletons, Bandai turns and diagonals)") {
    LOCO_REQUIRE_MOCAP(dir);
    // The cgspeed skeleton is the CMU subject's own: its offsets miss their mirror images by up to 1.6 cm (the
    // retargeted CMU-16 skeleton is symmetric; Bandai's position channels are mirrored as they are), which moves
    // the mirror's joints by up to 2.5 cm from the mirror images (the spine's joints lie off the plane) and its
    // measured v_lateral by up to 0.006 m/s.
    struct real_clip {
        const char* path;
        double min_abs_omega;  // of the most turning cycle (rad/s): the clip turns
        double position_tol;   // m
        double lateral_tol;    // m/s, beside 2 %
    };
    const real_clip clips[] = {{"cmu16_retarget30/16_11_walk_veer_left.bvh", 0.2, 0.005, 0.005},
                               {"cmu_cgspeed/16_11.bvh", 0.2, 0.03, 0.01},
                               {"bandai/dataset-2_walk-turn-left_normal_003.bvh", 0.3, 0.005, 0.005},
                               {"bandai/dataset-1_walk-left_normal_001.bvh", 0.0, 0.005, 0.005}};
    const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
    for (const real_clip& rc : clips) {
        const std::string path = dir + "/" + rc.path;
        CAPTURE(path);
        if (!std::ifstream(path).good()) {
            MESSAGE("SKIPPED: " << path << " not found");
            continue;
        }
        auto clip = loco::read_bvh_file(path);
        REQUIRE(clip.ok());
        auto map = off::make_mirror_map(clip->skeleton);
        REQUIRE(map.ok());
        auto mc = off::mirror_clip(*clip, *map, path);
        REQUIRE(mc.ok());
        auto twice = off::mirror_clip(*mc, *map, path);
        REQUIRE(twice.ok());
        CHECK(mir_channel_distance(*twice, *clip) < 1e-9);
        // Positions: mirror images of the partners' within the skeleton's own left/right asymmetry.
        double pos_err = 0;
        for (std::size_t f = 0; f < clip->frame_count(); f += 7) {
            const auto w = mir_fk(*clip, f), wm = mir_fk(*mc, f);
            for (int j = 0; j < clip->skeleton.joint_count(); ++j)
                pos_err = std::max(pos_err, (wm[static_cast<std::size_t>(j)].translation() -
                                             M * w[static_cast<std::size_t>(map->partner[static_cast<std::size_t>(j)])].translation())
                                                .norm());
        }
        double asymmetry = 0;  // largest |L_p^T o_pi(j) - o_j| (the mirror's own check)
        auto refl = off::find_mirror_reflections(*clip, *map);
        REQUIRE(refl.ok());
        for (int j = 0; j < clip->skeleton.joint_count(); ++j) {
            if (clip->skeleton.has_position_channels(j)) continue;
            const int k = map->partner[static_cast<std::size_t>(j)];
            asymmetry = std::max(asymmetry, (refl->parent_of(clip->skeleton, j).transpose() * clip->skeleton.offset(k) -
                                             clip->skeleton.offset(j)).norm());
        }
        MESSAGE("skeleton asymmetry: " << asymmetry * 1000 << " mm");
        CHECK(pos_err < rc.position_tol);
        MESSAGE("positions vs the mirror images of the partners': max " << pos_err * 1000 << " mm");
        off::analysis_options all;
        all.all_cycles = true;
        auto a = off::analyze_clip(*clip, "original", 0, all);
        auto b = off::analyze_clip(*mc, "mirror", 0, all);
        REQUIRE(a.ok());
        REQUIRE(b.ok());
        auto tr = off::extract_tracks(*clip, loco::auto_semantic_map(clip->skeleton), 0);
        REQUIRE(tr.ok());
        double most = 0;
        for (const auto& c : b->cycles) {
            auto o = off::measure_cycle(*tr, c.cycle.t0, c.cycle.t1, {}, "original");
            REQUIRE(o.ok());
            // Same window: omega and v_lateral change sign, |omega| within 2 % (exact up to the asymmetry).
            CHECK(mir_close(c.velocities.omega, -o->omega, 0.02, 0.005));
            CHECK(mir_close(c.velocities.v_lateral, -o->v_lateral, 0.02, rc.lateral_tol));
            CHECK(mir_close(c.velocities.v, o->v, 0.02, 0.0));
            MESSAGE("cycle [" << c.cycle.t0 << ", " << c.cycle.t1 << "]: original (v, omega, v_l) = (" << o->v << ", "
                              << o->omega << ", " << o->v_lateral << "), mirror (" << c.velocities.v << ", "
                              << c.velocities.omega << ", " << c.velocities.v_lateral << ")");
            if (std::abs(c.velocities.omega) > std::abs(most)) most = c.velocities.omega;
            bool at_right_toe_off = false;
            for (double t : a->gait.right.toe_offs) at_right_toe_off = at_right_toe_off || std::abs(t - c.cycle.t0) < 0.5 * clip->frame_time;
            CHECK(at_right_toe_off);
        }
        CHECK(-most >= rc.min_abs_omega);  // the left turn became a right turn
    }
}
