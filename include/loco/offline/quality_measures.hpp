// Motion-quality measures computed from a motion itself: a skeleton, frames of channel values and a frame rate. The
// same code measures a raw BVH clip and a synthesised recording (quality_motion() turns a recording into a clip), so
// every figure has a raw-clip baseline. docs/quality.md defines each measure in words; the comments below give the
// equations. Offline only: allocates, returns loco::result with the motion's name in errors.
//
// World frame: right-handed, z up, metres (forward kinematics applies the skeleton's file_to_world). Joints come from
// the semantic map (skeleton/semantic.hpp): hips, knees, ankles, toes (the toe JOINT, the ball of the foot) and
// shoulders of both sides.
//
// Ground: the plane z = a x + b y + c that offline/gait.hpp fits to the toe joints' slow samples (the foot contacts).
//   h(p) = p.z - (a p.x + b p.y + c): height above the ground, so a planted toe joint reads h ~ 0 whatever the
//   joint's radius, and a floor tilted by 1 degree (some CMU takes) does not read as a foot rising.
//
// Foot skating (Zhang, Starke, Komura, Saito 2018, "Mode-adaptive neural networks for quadruped motion control"):
//   per foot and pair of consecutive frames k, k+1 of the toe joint p:
//     d = |(p_{k+1} - p_k)_xy|, h = max(0, (h(p_k) + h(p_{k+1})) / 2),
//     s = d (2 - 2^(h / H)) when h < H, else 0;  H = 3.3 cm.
//   skating = mean of s over all pairs x frame rate, in cm/s (a toe dragged flat on the ground at u cm/s reads u,
//   one in the air reads 0); overall = mean of the two feet.
//
// Gait validity, from the pose (gait.hpp's contacts of the motion's own toe and ankle tracks):
//   standstill = a run of frames where both feet are in contact for at least standstill_time (0.5 s) while the
//     mid-hip point moves horizontally at less than standstill_speed (0.15 m/s) on average and the hip line turns at
//     less than standstill_turn_rate (0.2 rad/s, net over the run: a turn on the spot is not a standstill);
//     walking spans = the rest of the motion.
//   cycles = in each walking span, left toe-off to the next left toe-off (the right foot's toe-offs when the left
//     has fewer than two there: a left foot that never lifts still gets cycles, and fails);
//   stances of a foot = its contacts that start inside a cycle (t0, t1]; stances per cycle = stances / cycles;
//   duty factor of a foot = time of its contacts inside the cycles / time of the cycles, a contact lasting from its
//     first frame to one frame after its last.
//   Contacts are gait.hpp's, with the thresholds of quality_options::gait: speed_fraction 0.5 and
//   contact_height_fraction 0.4 (the analysis' defaults, 0.3 and 0.25, are tuned to place the toe-off event and
//   read duty factors of 0.40-0.62 on raw clips; these read 0.54-0.68, in the range of measured human gait).
//
// Posture: tilt = angle between mid-hip -> mid-shoulder and the vertical (p99 nearest rank, and max, in degrees);
//   reach = horizontal distance mid-hip -> ankle over the leg length (hip-knee + knee-ankle, mean of both legs),
//   max (and p99) over frames and feet.
//
// Pops: frame k pops when some joint's local rotation turns by more than theta since frame k - m, the frame about
//   1/60 s earlier: m = max(1, round(fps / 60)), theta = 20 deg x m x 60 / fps (an angular speed of 1200 deg/s over
//   the window). At 60 fps: 20 deg since the previous frame; at 120 fps: 20 deg over two frames (single-frame
//   jitter of the capture's toe and finger markers does not count); at 30 fps: 40 deg since the previous frame.
//   The turn is the angle of R_{k-m}^T R_k. Every joint with rotation channels counts, the root included.
//
// Velocity tracking: over every whole gait cycle of the motion (left toe-off to the next, as gait.hpp detects them
//   in the motion) inside which the command is constant and has been for command_settle seconds at its start, the
//   cycle's (v, omega, v_lateral) measured at the mid-shoulder point exactly as the library builder measures clips
//   (offline/velocities.hpp), against the command (v signed: < 0 when walking backwards).
#ifndef LOCO_OFFLINE_QUALITY_MEASURES_HPP
#define LOCO_OFFLINE_QUALITY_MEASURES_HPP

#include <loco/core/result.hpp>
#include <loco/core/span.hpp>
#include <loco/io/recording.hpp>
#include <loco/offline/cycle.hpp>
#include <loco/offline/gait.hpp>
#include <loco/offline/velocities.hpp>
#include <loco/planning/path.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace loco::offline {

struct quality_options {
    double skating_height = 0.033;  // H, m
    double pop_degrees = 20;        // largest joint turn per frame at pop_fps
    double pop_fps = 60;
    double standstill_time = 0.5;   // s, shortest double support that can be a standstill
    double standstill_speed = 0.15;  // m/s, mean mid-hip horizontal speed below which it is one
    double standstill_turn_rate = 0.2;  // rad/s, mean turn rate of the hip line below which it is one
    double command_settle = 1.0;    // s, how long a command is constant before a tracked cycle starts
    gait_options<double> gait = contact_options();
    static gait_options<double> contact_options() {
        gait_options<double> g;
        g.speed_fraction = 0.5;
        g.contact_height_fraction = 0.4;
        return g;
    }
};

// Ground plane z = a x + b y + c (m).
struct ground_plane {
    double a = 0, b = 0, c = 0;
    double height(const Eigen::Vector3d& p) const noexcept { return p.z() - (a * p.x() + b * p.y() + c); }
};

// World tracks of the measured points, one entry per frame; index 0 left, 1 right.
struct motion_tracks {
    double frame_time = 0;  // s
    double first_time = 0;  // s, time of frame 0
    std::array<std::vector<Eigen::Vector3d>, 2> toe, ankle, hip, shoulder;
    double leg_length = 0;  // m, hip-knee + knee-ankle, mean of both legs
    std::size_t frames() const noexcept { return toe[0].size(); }
    double time(std::size_t k) const noexcept { return first_time + frame_time * static_cast<double>(k); }
};

inline result<motion_tracks> quality_tracks(const motion_clip& m, const std::string& name = {}, double first_time = 0) {
    const semantic_map map = auto_semantic_map(m.skeleton);
    const semantic_role need[10] = {semantic_role::left_toe,      semantic_role::right_toe,   semantic_role::left_ankle,
                                    semantic_role::right_ankle,   semantic_role::left_hip,    semantic_role::right_hip,
                                    semantic_role::left_shoulder, semantic_role::right_shoulder, semantic_role::left_knee,
                                    semantic_role::right_knee};
    for (semantic_role r : need)
        if (!map.has(r))
            return make_error(error_code::not_found,
                              std::string("quality: no joint for the semantic role '") + to_string(r) + "'", name);
    if (!(m.frame_time > 0) || !std::isfinite(m.frame_time))
        return make_error(error_code::invalid_argument, "quality: frame time must be > 0", name);
    const std::size_t n = m.frame_count();
    if (n < 4) return make_error(error_code::invalid_argument, "quality: motion too short (" + std::to_string(n) + " frames)", name);
    motion_tracks t;
    t.frame_time = m.frame_time;
    t.first_time = first_time;
    std::vector<Eigen::Isometry3d> world(static_cast<std::size_t>(m.skeleton.joint_count()));
    auto at = [&](semantic_role r) { return world[static_cast<std::size_t>(map.joint(r))].translation(); };
    for (std::size_t f = 0; f < n; ++f) {
        if (!forward_kinematics<double>(m.skeleton, m.frame(f), span<Eigen::Isometry3d>(world)))
            return make_error(error_code::invalid_argument, "quality: frame size differs from the skeleton", name);
        t.toe[0].push_back(at(semantic_role::left_toe));
        t.toe[1].push_back(at(semantic_role::right_toe));
        t.ankle[0].push_back(at(semantic_role::left_ankle));
        t.ankle[1].push_back(at(semantic_role::right_ankle));
        t.hip[0].push_back(at(semantic_role::left_hip));
        t.hip[1].push_back(at(semantic_role::right_hip));
        t.shoulder[0].push_back(at(semantic_role::left_shoulder));
        t.shoulder[1].push_back(at(semantic_role::right_shoulder));
        if (f == 0)
            t.leg_length = 0.5 * ((at(semantic_role::left_knee) - at(semantic_role::left_hip)).norm() +
                                  (at(semantic_role::left_ankle) - at(semantic_role::left_knee)).norm() +
                                  (at(semantic_role::right_knee) - at(semantic_role::right_hip)).norm() +
                                  (at(semantic_role::right_ankle) - at(semantic_role::right_knee)).norm());
        for (std::size_t s = 0; s < 2; ++s)
            if (!t.toe[s].back().allFinite() || !t.ankle[s].back().allFinite() || !t.hip[s].back().allFinite() ||
                !t.shoulder[s].back().allFinite())
                return make_error(error_code::invalid_argument, "quality: non-finite joint position at frame " + std::to_string(f),
                                  name);
    }
    if (!(t.leg_length > 0)) return make_error(error_code::invalid_argument, "quality: zero leg length", name);
    return t;
}

// ------------------------------------------------------------------------------------------------ foot skating

// Mean skating speed of one toe track, cm/s (see the header comment). 0 for fewer than two frames.
inline double foot_skating(const std::vector<Eigen::Vector3d>& toe, const ground_plane& g, double frame_time,
                           double H = 0.033) {
    if (toe.size() < 2) return 0;
    double sum = 0;
    for (std::size_t k = 0; k + 1 < toe.size(); ++k) {
        const double h = std::max(0.0, 0.5 * (g.height(toe[k]) + g.height(toe[k + 1])));
        if (h >= H) continue;
        const double d = std::hypot(toe[k + 1].x() - toe[k].x(), toe[k + 1].y() - toe[k].y());
        sum += d * (2 - std::exp2(h / H));
    }
    return sum / static_cast<double>(toe.size() - 1) / frame_time * 100;
}

struct skating_measure {
    std::array<double, 2> foot{{0, 0}};  // cm/s, left and right
    double overall = 0;                  // cm/s, mean of the feet
};

// ------------------------------------------------------------------------------------------------ gait validity

struct foot_gait {
    std::size_t stances = 0;         // contacts starting inside the cycles
    double stance_time = 0;          // s, stance inside the cycles
    double stances_per_cycle = 0;
    double duty = 0;                 // stance_time / time of the cycles (0 without cycles)
    std::size_t toe_offs = 0;        // over the whole motion
};

struct gait_measure {
    std::size_t cycles = 0;          // complete cycles in the walking spans
    int reference_foot = 0;          // 0 left toe-offs bound the cycles, 1 right (somewhere the left never lifted)
    std::array<foot_gait, 2> foot;
    std::size_t walking_spans = 0;   // runs of frames outside standstills
    double walking_time = 0;         // s, outside standstills
    double cycled_time = 0;          // s, inside cycles
    double standstill_time = 0;      // s
    std::vector<std::pair<double, double>> standstills;  // [start, end] s
};

namespace detail {

inline bool in_contact(const foot_events<double>& ev, double t, double eps) {
    for (const auto& c : ev.contacts)
        if (t >= c.first - eps && t <= c.second + eps) return true;
    return false;
}

}  // namespace detail

inline gait_measure gait_validity(const motion_tracks& t, const gait_analysis<double>& g, const quality_options& o = {}) {
    gait_measure out;
    const std::size_t n = t.frames();
    const double dt = t.frame_time, eps = 1e-6 * dt;
    const foot_events<double>* ev[2] = {&g.left, &g.right};
    std::vector<char> contact[2];
    std::vector<std::pair<double, double>> stance[2];
    for (std::size_t f = 0; f < 2; ++f) {
        for (const auto& c : ev[f]->contacts) stance[f].emplace_back(c.first, c.second + dt);
        contact[f].resize(n);
        for (std::size_t k = 0; k < n; ++k) contact[f][k] = detail::in_contact(*ev[f], t.time(k), eps) ? 1 : 0;
        out.foot[f].toe_offs = ev[f]->toe_offs.size();
    }
    // Mid-hip horizontal speed (central differences).
    std::vector<double> speed(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
        const Eigen::Vector3d pa = 0.5 * (t.hip[0][a] + t.hip[1][a]), pb = 0.5 * (t.hip[0][b] + t.hip[1][b]);
        speed[k] = std::hypot(pb.x() - pa.x(), pb.y() - pa.y()) / (dt * static_cast<double>(b - a));
    }
    auto hip_heading = [&](std::size_t k) {
        const Eigen::Vector3d d = t.hip[0][k] - t.hip[1][k];  // right -> left
        return std::atan2(d.y(), d.x());
    };
    auto angle_difference = [](double a, double b) { return std::remainder(a - b, 2 * 3.14159265358979323846); };
    std::vector<char> still(n, 0);
    for (std::size_t k = 0; k < n;) {
        if (!(contact[0][k] && contact[1][k])) {
            ++k;
            continue;
        }
        std::size_t e = k;
        double s = speed[k];
        while (e + 1 < n && contact[0][e + 1] && contact[1][e + 1]) s += speed[++e];
        const double mean = s / static_cast<double>(e - k + 1);
        const double turn = std::abs(angle_difference(hip_heading(e), hip_heading(k)));
        const double length = static_cast<double>(e - k) * dt;
        if (length >= o.standstill_time && mean < o.standstill_speed && turn < o.standstill_turn_rate * length) {
            out.standstills.emplace_back(t.time(k), t.time(e));
            out.standstill_time += static_cast<double>(e - k) * dt;
            for (std::size_t i = k; i <= e; ++i) still[i] = 1;
        }
        k = e + 1;
    }
    // Walking spans: maximal runs of frames outside the standstills.
    for (std::size_t k = 0; k < n;) {
        if (still[k]) {
            ++k;
            continue;
        }
        std::size_t e = k;
        while (e + 1 < n && !still[e + 1]) ++e;
        const double a = t.time(k), b = t.time(e);
        ++out.walking_spans;
        out.walking_time += b - a;
        std::vector<double> lto[2];
        for (std::size_t f = 0; f < 2; ++f)
            for (double x : ev[f]->toe_offs)
                if (x >= a - eps && x <= b + eps) lto[f].push_back(x);
        const int ref = lto[0].size() >= 2 ? 0 : (lto[1].size() >= 2 ? 1 : -1);
        if (ref == 1) out.reference_foot = 1;
        if (ref >= 0) {
            const auto& b_ = lto[static_cast<std::size_t>(ref)];
            for (std::size_t i = 0; i + 1 < b_.size(); ++i) {
                const double t0 = b_[i], t1 = b_[i + 1];
                if (t1 - t0 < o.gait.min_period || t1 - t0 > o.gait.max_period) continue;
                ++out.cycles;
                out.cycled_time += t1 - t0;
                for (std::size_t f = 0; f < 2; ++f)
                    for (const auto& st : stance[f])
                        out.foot[f].stance_time += std::max(0.0, std::min(st.second, t1) - std::max(st.first, t0));
                for (std::size_t f = 0; f < 2; ++f)
                    for (const auto& c : ev[f]->contacts)
                        if (c.first > t0 + eps && c.first <= t1 + eps && c.first > t.time(0) + eps) ++out.foot[f].stances;
            }
        }
        k = e + 1;
    }
    for (std::size_t f = 0; f < 2; ++f) {
        out.foot[f].stances_per_cycle = out.cycles ? static_cast<double>(out.foot[f].stances) / static_cast<double>(out.cycles) : 0;
        out.foot[f].duty = out.cycled_time > 0 ? out.foot[f].stance_time / out.cycled_time : 0;
    }
    return out;
}

// ------------------------------------------------------------------------------------------------ posture

struct posture_measure {
    double tilt_p99_deg = 0, tilt_max_deg = 0;
    double reach_p99 = 0, reach_max = 0;  // leg lengths
};

namespace detail {

// Nearest rank: the smallest value with at least q of the values at or below it.
inline double nearest_rank(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const auto r = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, r > 0 ? r - 1 : 0)];
}

}  // namespace detail

inline posture_measure posture(const motion_tracks& t) {
    posture_measure out;
    std::vector<double> tilt, reach;
    for (std::size_t k = 0; k < t.frames(); ++k) {
        const Eigen::Vector3d hip = 0.5 * (t.hip[0][k] + t.hip[1][k]);
        const Eigen::Vector3d up = 0.5 * (t.shoulder[0][k] + t.shoulder[1][k]) - hip;
        tilt.push_back(std::atan2(std::hypot(up.x(), up.y()), up.z()) * 180 / 3.14159265358979323846);
        for (std::size_t f = 0; f < 2; ++f)
            reach.push_back(std::hypot(t.ankle[f][k].x() - hip.x(), t.ankle[f][k].y() - hip.y()) / t.leg_length);
    }
    out.tilt_p99_deg = detail::nearest_rank(tilt, 0.99);
    out.tilt_max_deg = tilt.empty() ? 0 : *std::max_element(tilt.begin(), tilt.end());
    out.reach_p99 = detail::nearest_rank(reach, 0.99);
    out.reach_max = reach.empty() ? 0 : *std::max_element(reach.begin(), reach.end());
    return out;
}

// ------------------------------------------------------------------------------------------------ pops

struct pop_measure {
    std::size_t frames = 0;       // frames that pop
    std::size_t lag = 1;          // frames compared: k - lag and k
    double threshold_deg = 0;     // over `lag` frames
    double max_turn_deg = 0;      // largest joint turn over `lag` frames
    std::string worst_joint;      // where it happened
    std::size_t worst_frame = 0;
};

inline pop_measure pops(const motion_clip& m, const quality_options& o = {}) {
    pop_measure out;
    const skeleton& s = m.skeleton;
    const std::size_t n = m.frame_count();
    const double rate = 1 / m.frame_time;
    const std::size_t lag = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(rate / o.pop_fps + 0.5)));
    out.lag = lag;
    out.threshold_deg = o.pop_degrees * static_cast<double>(lag) * o.pop_fps / rate;
    std::vector<Eigen::Quaterniond> q(n * static_cast<std::size_t>(s.joint_count()));
    for (std::size_t k = 0; k < n; ++k)
        for (int j = 0; j < s.joint_count(); ++j)
            if (s.rotation_count(j) > 0)
                q[k * static_cast<std::size_t>(s.joint_count()) + static_cast<std::size_t>(j)] =
                    Eigen::Quaterniond(joint_local_rotation<double>(s, j, m.frame(k)));
    for (std::size_t k = lag; k < n; ++k) {
        bool pop = false;
        for (int j = 0; j < s.joint_count(); ++j) {
            if (s.rotation_count(j) == 0) continue;
            const std::size_t J = static_cast<std::size_t>(s.joint_count()), ju = static_cast<std::size_t>(j);
            const Eigen::Quaterniond d = q[(k - lag) * J + ju].conjugate() * q[k * J + ju];
            const double turn = 2 * std::atan2(d.vec().norm(), std::abs(d.w())) * 180 / 3.14159265358979323846;
            if (turn > out.max_turn_deg) {
                out.max_turn_deg = turn;
                out.worst_joint = s.name(j);
                out.worst_frame = k;
            }
            pop = pop || turn > out.threshold_deg;
        }
        out.frames += pop ? 1 : 0;
    }
    return out;
}

// ------------------------------------------------------------------------------------------------ velocity tracking

struct tracked_cycle {
    double t0 = 0, t1 = 0;                     // s
    std::array<double, 3> command{{0, 0, 0}};   // (v, omega, v_lateral), v signed
    std::array<double, 3> measured{{0, 0, 0}};  // the same, measured
    std::array<double, 3> error{{0, 0, 0}};     // measured - command
    bool inside_hull = true;                    // the command lies inside the library's control space (quality.hpp)
};

// The command's (v, omega, v_lateral); v < 0 walks backwards.
inline std::array<double, 3> command_vector(const planning::command& c) { return {{c.v, c.omega, c.v_lateral}}; }

inline result<std::vector<tracked_cycle>> track_script(const motion_tracks& t, const gait_analysis<double>& g,
                                                       const std::vector<planning::command>& script,
                                                       const quality_options& o = {}, const std::string& name = {}) {
    std::vector<tracked_cycle> out;
    if (script.empty()) return out;
    clip_tracks ct;
    ct.frame_time = t.frame_time;
    ct.first_time = t.first_time;
    ct.left_shoulder = t.shoulder[0];
    ct.right_shoulder = t.shoulder[1];
    const auto& lto = g.left.toe_offs;
    for (std::size_t i = 0; i + 1 < lto.size(); ++i) {
        const double t0 = lto[i], t1 = lto[i + 1];
        if (t1 - t0 < o.gait.min_period || t1 - t0 > o.gait.max_period) continue;
        // The command in force at t0, since when, and whether it changes before t1.
        std::size_t c = 0;
        for (std::size_t k = 0; k < script.size(); ++k)
            if (script[k].t <= t0) c = k;
        if (t0 - script[c].t < o.command_settle) continue;
        if (c + 1 < script.size() && script[c + 1].t <= t1) continue;
        const std::vector<double> ts = cycle_sample_times(ct, t0, t1);
        std::vector<Eigen::Vector3d> l, r;
        for (double x : ts) {
            l.push_back(track_at(ct.left_shoulder, ct.first_time, ct.frame_time, x));
            r.push_back(track_at(ct.right_shoulder, ct.first_time, ct.frame_time, x));
        }
        auto v = measure_cycle_velocities<double>(span<const double>(ts), span<const Eigen::Vector3d>(l),
                                                  span<const Eigen::Vector3d>(r), {}, name);
        if (!v) return v.err();
        tracked_cycle tc;
        tc.t0 = t0;
        tc.t1 = t1;
        tc.command = command_vector(script[c]);
        tc.measured = {{v->backward ? -v->v : v->v, v->omega, v->v_lateral}};
        for (std::size_t a = 0; a < 3; ++a) tc.error[a] = tc.measured[a] - tc.command[a];
        out.push_back(tc);
    }
    return out;
}

// ------------------------------------------------------------------------------------------------ all measures

struct motion_measures {
    std::string name;
    double duration = 0;  // s
    double fps = 0;
    ground_plane ground;
    double ground_tilt_deg = 0;
    skating_measure skating;
    gait_measure gait;
    posture_measure posture;
    pop_measure pops;
    bool tracked = false;  // a script was given
    std::vector<tracked_cycle> tracking;
};

// Every measure of one motion. `script` (may be null: a raw clip) is the command schedule the motion was made from,
// with the motion's frame k at first_time + k frame_time on the script's clock.
inline result<motion_measures> measure_motion(const motion_clip& m, const std::string& name = {},
                                              const std::vector<planning::command>* script = nullptr,
                                              double first_time = 0, const quality_options& o = {}) {
    auto t = quality_tracks(m, name, first_time);
    if (!t) return t.err();
    const foot_positions<double> lf{span<const Eigen::Vector3d>(t->toe[0]), span<const Eigen::Vector3d>(t->ankle[0])};
    const foot_positions<double> rf{span<const Eigen::Vector3d>(t->toe[1]), span<const Eigen::Vector3d>(t->ankle[1])};
    auto g = detect_gait_events<double>(lf, rf, m.frame_time, first_time, o.gait, name);
    if (!g) return g.err();
    motion_measures out;
    out.name = name;
    out.fps = 1 / m.frame_time;
    out.duration = m.frame_time * static_cast<double>(t->frames() - 1);
    out.ground = {g->plane_a, g->plane_b, g->plane_c};
    out.ground_tilt_deg = g->ground_tilt() * 180 / 3.14159265358979323846;
    for (std::size_t f = 0; f < 2; ++f) out.skating.foot[f] = foot_skating(t->toe[f], out.ground, m.frame_time, o.skating_height);
    out.skating.overall = 0.5 * (out.skating.foot[0] + out.skating.foot[1]);
    out.gait = gait_validity(*t, *g, o);
    out.posture = posture(*t);
    out.pops = pops(m, o);
    if (script) {
        out.tracked = true;
        auto tr = track_script(*t, *g, *script, o, name);
        if (!tr) return tr.err();
        out.tracking = std::move(*tr);
    }
    return out;
}

// A recording as a motion: its rows (complete skeleton frames) in double, on the skeleton of its library.
template <class Scalar>
motion_clip quality_motion(const motion_recording<Scalar>& rec, const skeleton& skel) {
    motion_clip m;
    m.skeleton = skel;
    m.frame_time = rec.frame_time;
    m.frames.reserve(rec.channels.size());
    for (Scalar x : rec.channels) m.frames.push_back(static_cast<double>(x));
    return m;
}

}  // namespace loco::offline

#endif
