// SYNTHETIC walker: a procedural kinematic model that produces walking clips for any constant (v_forward, omega,
// v_lateral). It is NOT motion capture: it exists so that a fresh machine can build a complete library (the demo's
// default) and so that the analysis has ground truth (known velocities, period and left toe-off times).
// Offline only (allocates).
//
// Skeleton: MotionBuilder / HumanIK joint names (Hips, Spine, Spine1, Neck, Head, LeftShoulder, LeftArm, LeftForeArm,
// LeftHand, LeftUpLeg, LeftLeg, LeftFoot, LeftToeBase and the Right mirror), centimetres in the file, Y up, the rest
// pose a T-pose facing +Z with the character's left at +X (the conventions of the CMU and Bandai files). The root has
// 6 channels, every other joint 3, all in the order Zrotation Xrotation Yrotation. 21 joints, 66 DOFs.
//
// Model, in loco's world frame (z up, metres). The reference frame (x, y, theta)(t) integrates eq. (2) with the
// clip's constant velocities; it is the mid-shoulder point P and the shoulder heading on average, so the velocities
// the analysis measures at P are the commanded ones.
//   Gait: period T(v) = 1.15 - 0.12 min(v, 1.6) s (v = |(v_f, v_l)|); phase 0 = left toe-off; each foot swings for
//   40 % of the cycle (left [0, 0.4), right [0.5, 0.9)) and stands for 60 %: heel rocker (foot rotates about the heel
//   to flat), flat, heel-off (rotates about the toe joint, which stays planted), toe-off.
//   Foot placement: each stance's toe joint is planted where the reference frame is at mid-stance, offset laterally
//   (wider for side steps so that the feet never cross) and forward by 10 cm, the foot turned out by 5 degrees.
//   Swing: the toe joint travels to the next heel strike with a (1 - cos) profile (speed rising linearly from zero,
//   as a foot pushed off with a finite acceleration) and lifts by 5-9 cm; the foot pitches from heel-off to heel strike.
//   Legs: the pelvis (sway, bob, twist, list, forward tilt, a twist towards the travel direction on diagonal steps)
//   is placed first; its height is limited softly so both ankles stay in reach; two-bone IK (skeleton/kinematics)
//   places each knee, the knee pointing along the foot.
//   Upper body: the spine counter-rotates the pelvis twist (shoulders keep the heading), leans into turns and
//   forward with speed; arms swing opposite the legs; the head stays level.
//   Standing (all velocities 0): both feet planted, a gentle sway with the nominal period, no gait events.
// write_in_convention() rewrites a clip in other skeleton conventions (carrier joints above the pelvis, a pelvis rest
// roll, position channels on every joint, Z-up axes, any rotation order) with the same world motion: the fixtures of
// the builder's root handling.
#ifndef LOCO_OFFLINE_SYNTHETIC_WALKER_HPP
#define LOCO_OFFLINE_SYNTHETIC_WALKER_HPP

#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace loco::offline {

// pi without relying on the POSIX M_PI macro.
constexpr double k_pi = 3.14159265358979323846;

struct walker_command {
    double v_forward = 1.0;  // m/s (< 0 backwards)
    double omega = 0.0;      // rad/s, > 0 turns left
    double v_lateral = 0.0;  // m/s, > 0 to the left
    bool standing() const noexcept { return v_forward == 0 && omega == 0 && v_lateral == 0; }
};

struct walker_options {
    double fps = 60;          // frames per second of the clip
    double cycles = 3.2;      // clip duration in gait cycles
    double start_phase = 0.75;  // gait phase at t = 0 (0 = left toe-off), so clips start mid-stride
};

// A synthetic clip and its ground truth.
struct synthetic_clip {
    std::string name;
    motion_clip clip;                  // frame 0 at t = 0
    walker_command command;            // velocities of the reference frame (the truth at the mid-shoulder point)
    double period = 1;                 // s
    std::vector<double> left_toe_offs;   // s, every left toe-off inside the clip
    std::vector<double> right_toe_offs;  // s
    bool standing = false;
};

// The walker's skeleton (see the header comment). Units: metres in memory, unit_scale 0.01 (files in cm).
inline skeleton synthetic_skeleton() {
    using ct = channel_type;
    const std::vector<ct> rot{ct::z_rotation, ct::x_rotation, ct::y_rotation};
    const std::vector<ct> root{ct::x_position, ct::y_position, ct::z_position, ct::z_rotation, ct::x_rotation, ct::y_rotation};
    skeleton s;
    auto add = [&](const char* name, const char* parent, double x, double y, double z, bool is_root = false) {
        const int p = parent ? s.find_joint(parent) : -1;
        auto r = s.add_joint(name, p, Eigen::Vector3d(x, y, z) * 0.01, is_root ? root : rot);
        LOCO_ASSERT(r.ok(), "synthetic_skeleton: bad joint");
        return r.ok() ? *r : -1;
    };
    add("Hips", nullptr, 0, 0, 0, true);
    add("Spine", "Hips", 0, 10, 0);
    add("Spine1", "Spine", 0, 15, 0);
    add("Neck", "Spine1", 0, 22, 0);
    const int head = add("Head", "Neck", 0, 10, 0);
    s.set_end_site(head, Eigen::Vector3d(0, 0.16, 0));
    for (int side = 0; side < 2; ++side) {
        const double m = side == 0 ? 1 : -1;
        const std::string L = side == 0 ? "Left" : "Right";
        add((L + "Shoulder").c_str(), "Spine1", 3 * m, 19, 0);
        add((L + "Arm").c_str(), (L + "Shoulder").c_str(), 15 * m, 0, 0);
        add((L + "ForeArm").c_str(), (L + "Arm").c_str(), 28 * m, 0, 0);
        const int hand = add((L + "Hand").c_str(), (L + "ForeArm").c_str(), 25 * m, 0, 0);
        s.set_end_site(hand, Eigen::Vector3d(0.17 * m, 0, 0));
    }
    for (int side = 0; side < 2; ++side) {
        const double m = side == 0 ? 1 : -1;
        const std::string L = side == 0 ? "Left" : "Right";
        add((L + "UpLeg").c_str(), "Hips", 9 * m, -5, 0);
        add((L + "Leg").c_str(), (L + "UpLeg").c_str(), 0, -44, 0);
        add((L + "Foot").c_str(), (L + "Leg").c_str(), 0, -42, 0);
        const int toe = add((L + "ToeBase").c_str(), (L + "Foot").c_str(), 0, -6, 13);
        s.set_end_site(toe, Eigen::Vector3d(0, 0, 0.06));
    }
    s.set_unit_scale(0.01);
    return s;
}

namespace detail {

using mat3 = Eigen::Matrix3d;
using vec3 = Eigen::Vector3d;

inline mat3 rot_x(double a) { return Eigen::AngleAxisd(a, vec3::UnitX()).toRotationMatrix(); }
inline mat3 rot_y(double a) { return Eigen::AngleAxisd(a, vec3::UnitY()).toRotationMatrix(); }
inline mat3 rot_z(double a) { return Eigen::AngleAxisd(a, vec3::UnitZ()).toRotationMatrix(); }
inline double smoothstep(double x) {
    x = std::min(std::max(x, 0.0), 1.0);
    return x * x * (3 - 2 * x);
}
inline double frac(double x) { return x - std::floor(x); }

// Closed-form eq. (2) from the origin (runtime/root_motion.hpp's integrate_ground), for any t (negative too).
inline ground_pose<double> frame_at(const walker_command& c, double t) {
    return integrate_ground<double>(ground_pose<double>{}, c.v_forward, c.omega, c.v_lateral, t);
}
inline double frame_heading(const walker_command& c, double t) { return c.omega * t; }  // unwrapped

// Foot geometry in the foot frame (x forward, y left, z up), relative to the toe joint; metres.
constexpr double k_toe_height = 0.02;  // toe joint above the ground, foot flat (ankle 8 cm - 6 cm)
inline vec3 ankle_from_toe() { return vec3(-0.13, 0, 0.06); }
inline vec3 heel_from_toe() { return vec3(-0.17, 0, -0.02); }

struct foot_pose {
    vec3 toe;      // toe joint, world
    double yaw;    // rad
    double pitch;  // rad, > 0 heel up (toes down)
    double toe_bend;  // rad, toe segment pitch relative to the foot (keeps the toes flat during heel-off)
};

class walker_model {
public:
    walker_model(const walker_command& c, const walker_options& o) : m_c(c), m_o(o) {
        const double v = std::hypot(c.v_forward, c.v_lateral);
        m_T = 1.15 - 0.12 * std::min(v, 1.6);
        m_standing = c.standing();
        const double vs = std::min(std::max(c.v_forward, 0.0) / 1.4, 1.0);  // forward walking "intensity"
        const double vi = std::min(v / 1.4, 1.0);
        m_lift = 0.05 + 0.04 * vi;
        m_heel_off = (10 + 25 * vs) * k_pi / 180;
        m_heel_strike = (4 + 14 * vs) * k_pi / 180;
        m_width = std::max(0.1, 0.06 + std::abs(c.v_lateral) * m_T / 4);
        m_sway = m_standing ? 0.015 : 0.035 - 0.012 * vi;
        m_bob = m_standing ? 0.003 : 0.008 + 0.016 * vi;
        m_twist = m_standing ? 0.0 : (3 + 5 * vi) * k_pi / 180;
        m_arm = m_standing ? 2 * k_pi / 180 : (5 + 18 * vs + 4 * vi) * k_pi / 180;
        // Pelvis turns towards the travel direction on diagonal steps (the shoulders do not).
        const double travel = std::atan2(c.v_lateral, std::max(c.v_forward, 0.2));
        m_diagonal = std::max(-0.26, std::min(0.26, 0.5 * travel));
    }
    double period() const noexcept { return m_T; }
    bool standing() const noexcept { return m_standing; }
    double phase(double t) const noexcept { return t / m_T + m_o.start_phase; }
    // Time of left toe-off number k (phase k).
    double toe_off_time(double k, int foot) const noexcept { return (k + (foot == 0 ? 0.0 : 0.5) - m_o.start_phase) * m_T; }

    // Planted (flat) pose of foot `foot` (0 left, 1 right) for its stance that ends at its toe-off k+1.
    foot_pose planted(int foot, double k) const {
        const double t_mid = toe_off_time(k + 0.7, foot);  // mid-stance
        const ground_pose<double> g = frame_at(m_c, t_mid);
        const double th = frame_heading(m_c, t_mid);
        const double side = foot == 0 ? 1 : -1;
        const vec3 off(0.10, side * m_width, 0);
        const vec3 p = vec3(g.x, g.y, 0) + rot_z(th) * off;
        foot_pose f;
        f.toe = vec3(p.x(), p.y(), k_toe_height);
        f.yaw = th + side * 5 * k_pi / 180;
        f.pitch = 0;
        f.toe_bend = 0;
        return f;
    }

    // Foot pose at time t.
    foot_pose foot(int foot, double t) const {
        if (m_standing) {
            foot_pose f = planted(foot, 0);
            return f;
        }
        const double ph = phase(t) - (foot == 0 ? 0.0 : 0.5);  // phase from this foot's toe-off
        const double k = std::floor(ph);
        const double u = ph - k;  // [0, 1): swing [0, 0.4), stance [0.4, 1)
        if (u < 0.4) {
            const double s = u / 0.4;
            const foot_pose a = planted(foot, k - 1);  // stance that just ended (toe-off at phase k)
            const foot_pose b = planted(foot, k);      // next stance
            foot_pose lo = a;
            lo.pitch = m_heel_off;
            const foot_pose hs = heel_strike_pose(b);
            const double c = (1 - std::cos(k_pi * s)) / 2;
            foot_pose f;
            f.toe = lo.toe + c * (hs.toe - lo.toe) + vec3(0, 0, m_lift * std::sin(k_pi * s));
            f.yaw = a.yaw + c * (b.yaw - a.yaw);
            f.pitch = lo.pitch + smoothstep(s) * (hs.pitch - lo.pitch);
            f.toe_bend = -m_heel_off * (1 - smoothstep(s * 2));
            return f;
        }
        const foot_pose b = planted(foot, k);
        if (u < 0.46) {  // heel rocker: rotate about the heel from -heel_strike to flat
            const double s = (u - 0.4) / 0.06;
            return about_heel(b, -m_heel_strike * (1 - smoothstep(s)));
        }
        if (u < 0.75) return b;
        // Heel-off: rotate about the planted toe joint.
        const double s = (u - 0.75) / 0.25;
        foot_pose f = b;
        f.pitch = m_heel_off * s * s * (3 - 2 * s) * 0.5 + m_heel_off * 0.5 * s;
        f.toe_bend = -f.pitch;
        return f;
    }

    foot_pose heel_strike_pose(const foot_pose& flat) const { return about_heel(flat, -m_heel_strike); }
    // The flat pose rotated by pitch about its heel point.
    foot_pose about_heel(const foot_pose& flat, double pitch) const {
        const mat3 r0 = rot_z(flat.yaw);
        const vec3 heel = flat.toe + r0 * heel_from_toe();
        foot_pose f = flat;
        f.pitch = pitch;
        f.toe = heel - r0 * rot_y(pitch) * heel_from_toe();
        f.toe_bend = 0;
        return f;
    }
    static vec3 ankle_of(const foot_pose& f) { return f.toe + rot_z(f.yaw) * rot_y(f.pitch) * ankle_from_toe(); }

    // Pelvis placement relative to the reference frame, in the frame's axes (x forward, y left), and orientation
    // angles (yaw relative to the frame heading, pitch, roll).
    struct pelvis_state {
        vec3 offset;
        double yaw, pitch, roll;
        double height;  // nominal, before the reach limit
    };
    pelvis_state pelvis(double t) const {
        const double ph = phase(t);
        const double w = 2 * k_pi * ph;
        pelvis_state p;
        // Sway towards the stance foot: left mid-stance at phase 0.7, right at 0.2.
        p.offset = vec3(0.008 * std::cos(2 * w), m_sway * std::cos(w - 2 * k_pi * 0.7), 0);
        p.height = 0.955 + m_bob * std::cos(2 * (w - 2 * k_pi * 0.2));
        p.yaw = m_diagonal - m_twist * std::sin(w + 0.4);
        p.pitch = (4 + 4 * std::min(std::max(m_c.v_forward, 0.0), 1.6)) * k_pi / 180 + 0.02 * std::cos(2 * w);
        p.roll = (m_standing ? 0.5 : 3.0) * k_pi / 180 * std::sin(2 * w - 0.5);
        return p;
    }
    double arm_swing() const noexcept { return m_arm; }
    double twist() const noexcept { return m_twist; }
    double diagonal() const noexcept { return m_diagonal; }
    const walker_command& command() const noexcept { return m_c; }

private:
    walker_command m_c;
    walker_options m_o;
    double m_T = 1, m_lift = 0.07, m_heel_off = 0.5, m_heel_strike = 0.2, m_width = 0.1, m_sway = 0.03, m_bob = 0.02,
           m_twist = 0.1, m_arm = 0.3, m_diagonal = 0;
    bool m_standing = false;
};

// Body rotation A (world) -> BVH local rotation of a joint whose parent has body rotation Ap: F^T Ap^T A F,
// decomposed in the joint's channel order (ZXY).
inline void put_rotation(const skeleton& s, int j, const mat3& Ap, const mat3& A, span<double> row) {
    const mat3& F = s.file_to_world();
    const mat3 local = F.transpose() * Ap.transpose() * A * F;
    const std::string order = s.rotation_order(j);
    const auto e = to_euler_ordered<double>(order.c_str(), local);
    for (int i = 0; i < s.rotation_count(j); ++i) row[static_cast<std::size_t>(s.rotation_dof(j, i))] = e[static_cast<std::size_t>(i)];
}

// Columns: body rotation whose x axis points along `fwd` (projected) and z along `up`.
inline mat3 frame_from(const vec3& up, const vec3& lateral_hint) {
    const vec3 z = up.normalized();
    vec3 y = lateral_hint - z * z.dot(lateral_hint);
    if (y.norm() < 1e-9) y = z.unitOrthogonal();
    y.normalize();
    const vec3 x = y.cross(z);
    mat3 m;
    m.col(0) = x;
    m.col(1) = y;
    m.col(2) = z;
    return m;
}

// One frame of the walker into `row` (skeleton DOFs). `offset` shifts the pelvis in the frame's axes (used to put
// the mean mid-shoulder point on the reference frame).
inline void pose_frame(const walker_model& m, const skeleton& s, double t, const vec3& offset, span<double> row) {
    const walker_command& c = m.command();
    const ground_pose<double> g = frame_at(c, t);
    const double th = frame_heading(c, t);
    const auto ps = m.pelvis(t);
    const mat3 Rth = rot_z(th);
    const mat3 A_hips = rot_z(th + ps.yaw) * rot_y(ps.pitch) * rot_x(ps.roll);
    const mat3& F = s.file_to_world();
    const int hips = s.find_joint("Hips");
    // Feet and the reach limit on the pelvis height.
    foot_pose feet[2] = {m.foot(0, t), m.foot(1, t)};
    vec3 ankle[2] = {walker_model::ankle_of(feet[0]), walker_model::ankle_of(feet[1])};
    const vec3 pelvis_xy = vec3(g.x, g.y, 0) + Rth * (ps.offset + offset);
    const int upleg[2] = {s.find_joint("LeftUpLeg"), s.find_joint("RightUpLeg")};
    const double l1 = 0.44, l2 = 0.42, reach = 0.985 * (l1 + l2);
    double height = ps.height;
    double limit[2];
    for (int f = 0; f < 2; ++f) {
        const vec3 hip_rel = A_hips * F * s.offset(upleg[f]);  // hip joint from the pelvis, world
        const vec3 d = pelvis_xy + vec3(hip_rel.x(), hip_rel.y(), 0) - ankle[f];
        const double h2 = reach * reach - (d.x() * d.x() + d.y() * d.y());
        limit[f] = ankle[f].z() + std::sqrt(std::max(h2, 0.01)) - hip_rel.z();
    }
    // Soft minimum (1 cm) of the nominal height and both limits: smooth, and never above either limit.
    const double k = 0.01;
    const double lo = std::min({height, limit[0], limit[1]});
    height = lo - k * std::log(std::exp(-(height - lo) / k) + std::exp(-(limit[0] - lo) / k) + std::exp(-(limit[1] - lo) / k));
    const vec3 pelvis(pelvis_xy.x(), pelvis_xy.y(), height);

    // Root channels.
    const vec3 root_file = F.transpose() * pelvis;
    for (int a = 0; a < 3; ++a) row[static_cast<std::size_t>(s.position_dof(hips, a))] = root_file[a];
    put_rotation(s, hips, mat3::Identity(), A_hips, row);

    // Spine: counter-rotate the pelvis yaw (twist and diagonal) so the shoulders keep the heading, lean into turns.
    const double v = std::hypot(c.v_forward, c.v_lateral);
    const double lean_turn = std::max(-0.12, std::min(0.12, 0.5 * std::atan(v * c.omega / 9.81)));
    const double ph = m.phase(t) * 2 * k_pi;
    const double chest_yaw = 0.25 * m.twist() * std::sin(ph + 0.4);  // residual shoulder wobble about the heading
    const mat3 A_thorax = Rth * rot_z(chest_yaw) * rot_x(-lean_turn) * rot_y(0.02 + 0.01 * std::cos(2 * ph));
    const mat3 A_spine = rot_z(th + 0.5 * (ps.yaw + chest_yaw)) * rot_y(0.5 * ps.pitch) * rot_x(0.5 * ps.roll);
    const int spine = s.find_joint("Spine"), spine1 = s.find_joint("Spine1"), neck = s.find_joint("Neck"),
              head = s.find_joint("Head");
    put_rotation(s, spine, A_hips, A_spine, row);
    put_rotation(s, spine1, A_spine, A_thorax, row);
    const mat3 A_head = Rth * rot_y(0.05);
    const mat3 A_neck = Rth * rot_z(0.5 * chest_yaw) * rot_y(0.12);
    put_rotation(s, neck, A_thorax, A_neck, row);
    put_rotation(s, head, A_neck, A_head, row);

    // Arms: down by the side, swinging opposite the legs (left arm forward at right mid-swing, phase 0.7).
    for (int f = 0; f < 2; ++f) {
        const double side = f == 0 ? 1 : -1;
        const std::string L = f == 0 ? "Left" : "Right";
        const double swing = m.arm_swing() * std::cos(ph - 2 * k_pi * (f == 0 ? 0.7 : 0.2));
        const double elbow = (12 + 14 * std::min(v / 1.4, 1.0)) * k_pi / 180 + 0.6 * std::max(swing, 0.0);
        const mat3 A_clav = A_thorax;
        const mat3 down = rot_x(-side * 80 * k_pi / 180);  // T-pose arm (along +-y) to the side, 10 deg out
        const mat3 A_arm = A_thorax * rot_y(-swing) * down;
        const mat3 A_fore = A_thorax * rot_y(-swing - elbow) * down;
        put_rotation(s, s.find_joint(L + "Shoulder"), A_thorax, A_clav, row);
        put_rotation(s, s.find_joint(L + "Arm"), A_clav, A_arm, row);
        put_rotation(s, s.find_joint(L + "ForeArm"), A_arm, A_fore, row);
        put_rotation(s, s.find_joint(L + "Hand"), A_fore, A_fore * rot_x(side * 0.1), row);
    }

    // Legs: two-bone IK from the hip joint to the ankle, knee along the foot.
    for (int f = 0; f < 2; ++f) {
        const std::string L = f == 0 ? "Left" : "Right";
        const vec3 hip = pelvis + A_hips * F * s.offset(upleg[f]);
        const mat3 Ry = rot_z(feet[f].yaw);
        const vec3 fwd = Ry * vec3::UnitX();
        const vec3 b = hip + l1 * (0.02 * fwd - vec3::UnitZ()).normalized(), cc = b - vec3::UnitZ() * l2;
        const auto ik = two_bone_ik<double>(hip, b, cc, ankle[f], fwd);
        const vec3 knee = ik.mid;
        const vec3 ank = ik.end;
        vec3 hinge = (knee - hip).cross(ank - knee);
        if (hinge.norm() < 1e-6) hinge = Ry * vec3::UnitY();
        if (hinge.dot(Ry * vec3::UnitY()) < 0) hinge = -hinge;
        const mat3 A_thigh = frame_from(hip - knee, hinge);
        const mat3 A_shin = frame_from(knee - ank, hinge);
        const mat3 A_foot = Ry * rot_y(feet[f].pitch);
        const mat3 A_toe = A_foot * rot_y(feet[f].toe_bend);
        put_rotation(s, upleg[f], A_hips, A_thigh, row);
        put_rotation(s, s.find_joint(L + "Leg"), A_thigh, A_shin, row);
        put_rotation(s, s.find_joint(L + "Foot"), A_shin, A_foot, row);
        put_rotation(s, s.find_joint(L + "ToeBase"), A_foot, A_toe, row);
    }
}

}  // namespace detail

// Generates one clip. `name` is used as the clip name.
inline result<synthetic_clip> synthesize_walk(const walker_command& cmd, const std::string& name,
                                              const walker_options& opt = {}) {
    if (!std::isfinite(cmd.v_forward) || !std::isfinite(cmd.omega) || !std::isfinite(cmd.v_lateral) ||
        std::hypot(cmd.v_forward, cmd.v_lateral) > 2.5 || std::abs(cmd.omega) > 3.0)
        return make_error(error_code::invalid_argument,
                          "synthetic walker: velocities must be finite, |(v_f, v_l)| <= 2.5 m/s and |omega| <= 3 rad/s",
                          name);
    if (!(opt.fps >= 10 && opt.fps <= 1000) || !(opt.cycles >= 1.05 && opt.cycles <= 100))
        return make_error(error_code::invalid_argument, "synthetic walker: fps in [10, 1000] and cycles in [1.05, 100]", name);
    synthetic_clip out;
    out.name = name;
    out.command = cmd;
    out.clip.skeleton = synthetic_skeleton();
    out.clip.frame_time = 1.0 / opt.fps;
    const detail::walker_model model(cmd, opt);
    out.period = model.period();
    out.standing = model.standing();
    const skeleton& s = out.clip.skeleton;
    const std::size_t dofs = static_cast<std::size_t>(s.dof_count());
    const std::size_t n = static_cast<std::size_t>(std::ceil(opt.cycles * model.period() * opt.fps)) + 1;
    std::vector<double> row(dofs, 0.0);
    std::vector<Eigen::Isometry3d> world(static_cast<std::size_t>(s.joint_count()));
    const int la = s.find_joint("LeftArm"), ra = s.find_joint("RightArm");
    // Pass 1: where is the mid-shoulder point relative to the reference frame, on average over one cycle?
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    for (int pass = 0; pass < 2; ++pass) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        const int m = 64;
        for (int i = 0; i < m; ++i) {
            const double t = model.period() * i / m;
            detail::pose_frame(model, s, t, offset, span<double>(row));
            forward_kinematics<double>(s, span<const double>(row), span<Eigen::Isometry3d>(world));
            const Eigen::Vector3d p = 0.5 * (world[static_cast<std::size_t>(la)].translation() +
                                             world[static_cast<std::size_t>(ra)].translation());
            const ground_pose<double> g = detail::frame_at(cmd, t);
            const Eigen::Vector3d d = detail::rot_z(-detail::frame_heading(cmd, t)) * (p - Eigen::Vector3d(g.x, g.y, 0));
            mean += d / m;
        }
        offset -= Eigen::Vector3d(mean.x(), mean.y(), 0);
    }
    out.clip.frames.resize(n * dofs);
    for (std::size_t f = 0; f < n; ++f) {
        const double t = static_cast<double>(f) * out.clip.frame_time;
        detail::pose_frame(model, s, t, offset, out.clip.frame(f));
    }
    if (!model.standing()) {
        const double t_end = static_cast<double>(n - 1) * out.clip.frame_time;
        for (int foot = 0; foot < 2; ++foot)
            for (double k = -2; k < opt.cycles + 2; k += 1) {
                const double t = model.toe_off_time(k, foot);
                if (t >= 0 && t <= t_end) (foot == 0 ? out.left_toe_offs : out.right_toe_offs).push_back(t);
            }
    }
    return out;
}

// The same motion written in another skeleton convention (a test fixture for the builder's root handling,
// DESIGN.md 3 "skeletons as they come"). World joint positions are unchanged (up to round-off) except for the rigid
// `heading` / `ground_shift` motion, which moves the whole body.
struct skeleton_convention {
    enum class carrier_kind : unsigned char {
        none,      // the pelvis is the file's root
        identity,  // a carrier joint above the pelvis at the origin, its channels (if any) all 0 (Bandai's joint_Root)
        constant,  // a carrier whose channels hold a constant transform that is not its rest pose (rest offset
                   // (0.05, 0, 0.02) m in file axes; channels: (0.3, -0.2, 0.1) m in world axes, 30 deg about up)
        ground     // a carrier on the ground under the pelvis, turned with the pelvis heading (engine `root` bones)
    };
    carrier_kind carrier = carrier_kind::none;
    bool carrier_channels = true;             // identity carrier: 6 channels (all 0) or none
    std::string carrier_name = "root";        // also one of the semantic map's pelvis names: the map must prefer Hips
    double pelvis_rest_roll = 0;              // rad, a rest rotation of the pelvis about its forward axis (Bandai: 90 deg)
    bool position_channels_everywhere = false;  // every joint gets 3 position channels holding its offset (Bandai)
    bool z_up = false;                        // file axes = loco's world axes (x forward, y left, z up)
    std::string rotation_order = "ZXY";       // of every joint's rotation channels
    double heading = 0;                       // rad, the whole clip turned about the vertical through the origin
    Eigen::Vector2d ground_shift = Eigen::Vector2d::Zero();  // m, then moved on the ground (world x, y)
};

// Rewrites `plain` (a clip of synthetic_skeleton(): the pelvis `Hips` is joint 0 and the root, Y up) in convention
// `c`. Offline (allocates).
inline result<motion_clip> write_in_convention(const motion_clip& plain, const skeleton_convention& c) {
    using mat3 = Eigen::Matrix3d;
    using vec3 = Eigen::Vector3d;
    using ct = channel_type;
    const skeleton& ps = plain.skeleton;
    if (ps.joint_count() < 1 || ps.parent(0) != -1)
        return make_error(error_code::invalid_argument, "write_in_convention: joint 0 must be the root (the pelvis)");
    for (int j = 1; j < ps.joint_count(); ++j)
        if (ps.parent(j) < 0) return make_error(error_code::invalid_argument, "write_in_convention: one root only");
    const std::string& order = c.rotation_order;
    if (order.size() != 3 || order[0] == order[1] || order[1] == order[2] || order[0] == order[2] ||
        order.find_first_not_of("XYZ") != std::string::npos)
        return make_error(error_code::invalid_argument, "write_in_convention: rotation order must be a Tait-Bryan order");
    auto rot_channel = [](char a) { return a == 'X' ? ct::x_rotation : (a == 'Y' ? ct::y_rotation : ct::z_rotation); };
    const std::vector<ct> pos{ct::x_position, ct::y_position, ct::z_position};
    std::vector<ct> rot;
    for (char a : order) rot.push_back(rot_channel(a));
    std::vector<ct> six = pos;
    six.insert(six.end(), rot.begin(), rot.end());

    const mat3 F = ps.file_to_world();
    // New file axes: file' = M file. Z-up: file' = world (M = F, F' = identity).
    const mat3 M = c.z_up ? F : mat3::Identity();
    const mat3 Fn = F * M.transpose();
    // Rest roll about the pelvis's forward axis (file +Z in the plain file), in the new file axes.
    const vec3 fwd = M * vec3::UnitZ();
    const mat3 Q = Eigen::AngleAxisd(c.pelvis_rest_roll, fwd).toRotationMatrix();
    const mat3 G = Eigen::AngleAxisd(c.heading, vec3::UnitZ()).toRotationMatrix();
    const vec3 shift(c.ground_shift.x(), c.ground_shift.y(), 0);

    skeleton ns;
    ns.set_file_to_world(Fn);
    ns.set_unit_scale(ps.unit_scale());
    using kind = skeleton_convention::carrier_kind;
    const bool has_carrier = c.carrier != kind::none;
    const bool carrier_six = c.carrier != kind::identity || c.carrier_channels;
    const vec3 constant_offset(0.3, -0.2, 0.1);  // world
    const mat3 constant_rot = Fn.transpose() * Eigen::AngleAxisd(0.5235987755982988, vec3::UnitZ()).toRotationMatrix() * Fn;
    if (has_carrier) {
        // The carrier's offset is its rest position; the constant carrier's channels hold something else.
        const vec3 rest = c.carrier == kind::constant ? vec3(0.05, 0.0, 0.02) : vec3::Zero();
        auto r = ns.add_joint(c.carrier_name, -1, rest, carrier_six ? six : std::vector<ct>{});
        if (!r) return r.err();
    }
    const int shift_j = has_carrier ? 1 : 0;
    for (int j = 0; j < ps.joint_count(); ++j) {
        const int p = ps.parent(j);
        vec3 off = M * ps.offset(j);
        if (p == 0) off = Q.transpose() * off;
        std::vector<ct> ch = j == 0 ? six : (c.position_channels_everywhere ? six : rot);
        auto r = ns.add_joint(ps.name(j), p < 0 ? (has_carrier ? 0 : -1) : p + shift_j, j == 0 ? vec3::Zero() : off, ch);
        if (!r) return r.err();
        if (ps.has_end_site(j)) ns.set_end_site(*r, M * ps.end_site(j));
    }
    motion_clip out;
    out.skeleton = ns;
    out.frame_time = plain.frame_time;
    const std::size_t frames = plain.frame_count(), dofs = static_cast<std::size_t>(ns.dof_count());
    out.frames.assign(frames * dofs, 0.0);
    const bool plain_order = order == ps.rotation_order(1 < ps.joint_count() ? 1 : 0) && !c.z_up;
    auto put_euler = [&](span<double> row, int nj, const mat3& r) {
        const auto e = to_euler_ordered<double>(order.c_str(), r);
        for (int i = 0; i < 3; ++i) row[static_cast<std::size_t>(ns.rotation_dof(nj, i))] = e[static_cast<std::size_t>(i)];
    };
    for (std::size_t f = 0; f < frames; ++f) {
        const span<const double> src = plain.frame(f);
        span<double> row = out.frame(f);
        // Pelvis world (plain: its parent is [F | 0]), moved rigidly, its axes relabelled and rolled.
        const mat3 Wr = G * F * joint_local_rotation<double>(ps, 0, src);
        const vec3 Wt = G * F * joint_local_translation<double>(ps, 0, src) + shift;
        const mat3 Vp = Wr * M.transpose() * Q;
        // Carrier world transform [F' Cr | F' Ct] and its channels.
        mat3 Cr = mat3::Identity();
        vec3 Ct = vec3::Zero();
        if (c.carrier == kind::constant) {
            Cr = constant_rot;
            Ct = Fn.transpose() * constant_offset;
        } else if (c.carrier == kind::ground) {
            const vec3 fw = Wr * F.transpose() * vec3::UnitX();  // the pelvis's facing direction, world
            const double yaw = std::atan2(fw.y(), fw.x());
            Cr = Fn.transpose() * Eigen::AngleAxisd(yaw, vec3::UnitZ()).toRotationMatrix() * Fn;
            Ct = Fn.transpose() * vec3(Wt.x(), Wt.y(), 0);
        }
        if (has_carrier && carrier_six) {
            for (int a = 0; a < 3; ++a) row[static_cast<std::size_t>(ns.position_dof(0, a))] = Ct[a];
            put_euler(row, 0, Cr);
        }
        // Pelvis local = carrier^-1 * [F'^-1 Vp | F'^-1 Wt].
        const mat3 Lr = Cr.transpose() * Fn.transpose() * Vp;
        const vec3 Lt = Cr.transpose() * (Fn.transpose() * Wt - Ct);
        const int np = shift_j;
        for (int a = 0; a < 3; ++a) row[static_cast<std::size_t>(ns.position_dof(np, a))] = Lt[a];
        put_euler(row, np, Lr);
        for (int j = 1; j < ps.joint_count(); ++j) {
            const int nj = j + shift_j;
            if (c.position_channels_everywhere)
                for (int a = 0; a < 3; ++a) row[static_cast<std::size_t>(ns.position_dof(nj, a))] = ns.offset(nj)[a];
            const bool rolled_child = ps.parent(j) == 0 && c.pelvis_rest_roll != 0;
            if (plain_order && !rolled_child) {  // same local rotation, same order: the values as they were
                for (int i = 0; i < 3; ++i)
                    row[static_cast<std::size_t>(ns.rotation_dof(nj, i))] = src[static_cast<std::size_t>(ps.rotation_dof(j, i))];
                continue;
            }
            mat3 r = M * joint_local_rotation<double>(ps, j, src) * M.transpose();
            if (ps.parent(j) == 0) r = Q.transpose() * r;
            put_euler(row, nj, r);
        }
    }
    return out;
}

struct synthetic_spec {
    std::string name;
    walker_command command;
};

// The default synthetic library set: 68 clips (names say what they are; all prefixed "synthetic_").
//   7 straight walks 0.4..1.6 m/s; curves of radius 1, 2, 3 m left and right at 0.5, 0.8, 1.1, 1.4 m/s (24);
//   turns on the spot at +-0.3, 0.6, 0.9, 1.2 rad/s (8); pure side steps left/right at 0.15, 0.3, 0.45, 0.6 m/s (8);
//   diagonal steps at 0.6, 0.9, 1.2 m/s, 25 and 50 degrees off the heading, left and right (12); standing (1);
//   curved walks with a lateral component (8).
inline std::vector<synthetic_spec> default_synthetic_set() {
    std::vector<synthetic_spec> v;
    char b[96];
    for (int i = 0; i < 7; ++i) {
        const double s = 0.4 + 0.2 * i;
        std::snprintf(b, sizeof b, "synthetic_straight_v%.2f", s);
        v.push_back({b, {s, 0, 0}});
    }
    for (double r : {1.0, 2.0, 3.0})
        for (int side : {1, -1})
            for (double s : {0.5, 0.8, 1.1, 1.4}) {
                std::snprintf(b, sizeof b, "synthetic_curve_%s_r%.0f_v%.2f", side > 0 ? "left" : "right", r, s);
                v.push_back({b, {s, side * s / r, 0}});
            }
    for (int side : {1, -1})
        for (double w : {0.3, 0.6, 0.9, 1.2}) {
            std::snprintf(b, sizeof b, "synthetic_turn_on_spot_%s_w%.2f", side > 0 ? "left" : "right", w);
            v.push_back({b, {0, side * w, 0}});
        }
    for (int side : {1, -1})
        for (double s : {0.15, 0.3, 0.45, 0.6}) {
            std::snprintf(b, sizeof b, "synthetic_side_step_%s_v%.2f", side > 0 ? "left" : "right", s);
            v.push_back({b, {0, 0, side * s}});
        }
    for (double s : {0.6, 0.9, 1.2})
        for (double deg : {25.0, 50.0})
            for (int side : {1, -1}) {
                const double a = deg * k_pi / 180;
                std::snprintf(b, sizeof b, "synthetic_diagonal_%s_%.0fdeg_v%.2f", side > 0 ? "left" : "right", deg, s);
                v.push_back({b, {s * std::cos(a), 0, side * s * std::sin(a)}});
            }
    v.push_back({"synthetic_standing", {0, 0, 0}});
    for (int ws : {1, -1})
        for (int ls : {1, -1})
            for (double s : {0.7, 1.1}) {
                std::snprintf(b, sizeof b, "synthetic_curve_%s_drift_%s_v%.2f", ws > 0 ? "left" : "right",
                              ls > 0 ? "left" : "right", s);
                v.push_back({b, {s, ws * 0.45, ls * 0.2}});
            }
    return v;
}

}  // namespace loco::offline

#endif
