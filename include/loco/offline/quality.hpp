// Motion quality: the measures of a motion (offline/quality_measures.hpp: foot skating, gait validity, torso tilt
// and ankle reach, pops, velocity tracking), the raw-clip baseline they are read against, the quality targets and
// the rules that grade a synthesised motion, the command scripts the rules are checked on, and leave-one-out
// fidelity against a nearest-sample baseline. Offline only: allocates, returns loco::result. `loco quality` prints
// these; the targets and rules live here, not in the tool. docs/quality.md defines every figure.
//
// Rules (grade_motion), each against the raw clips of the same library where a baseline is needed:
//   stances   the motion walks (walking time >= 1 s) in at least one gait cycle; the cycles cover the walking time
//             but for at most twice the mean cycle period per walking span (+ uncycled_slack, 0.5 s); and each
//             foot's stances inside the cycles differ from the number of cycles by at most stance_tolerance (1);
//   duty      each foot's duty factor over the cycles is in [duty_min, duty_max] = [0.5, 0.8];
//   tilt      torso tilt p99 <= the raw clips' largest tilt + tilt_margin_deg (3 degrees);
//   reach     ankle reach max <= the raw clips' largest reach + reach_margin (0.05 leg lengths);
//   skating   foot skating (overall, cm/s) <= the median of the raw clips';
//   tracking  every tracked cycle whose command lies inside the control space's hull (mark_hull): each of v,
//             omega, v_lateral within tracking_relative (5 %) of the command or tracking_absolute (0.05 m/s or rad/s);
//   pops      no frame pops (max_pop_frames = 0).
// A rule that has nothing to check (no walking, no tracked cycle, no raw clip) does not apply and does not fail.
//
// Leave-one-out fidelity (docs/quality.md). For each sample i: its clip's group G (loo_clip_of: the clip's
//   other cycles and its mirror's cycles; the builder names them "clip#k" and "clip (mirror)#k"); the library
//   without G (same channels, same K), its control space (same parametrization and per-axis scale policy), a query
//   at i's own velocities. Outside the reduced hull (status clamped) the sample is reported as outside and left out
//   of the averages. Inside, the blended cycle is compared with sample i's own cycle at `phases` uniform REGISTERED
//   phases u (the same u for both: the same moment of the gait), by the positions of every joint below the pelvis
//   and of their end sites, relative to the pelvis, in the moving frame of eq. (2) (pelvis_relative_points: the
//   ground frame's heading, so the pelvis's own yaw, pitch and roll wobble count; its translation does not):
//   error = sqrt(mean over phases and points of |p_blend - p_i|^2), in cm. Forward kinematics makes it
//   independent of how the rotations are written (rotation order, Euler branch). Baseline: the nearest remaining
//   sample (Euclidean distance in the reduced space's scaled coordinates) played alone, same error.
//   improvement = 1 - mean(error) / mean(baseline) over the inside samples. Diagnostics per inside sample: the
//   error with the sample's cycle moved by the best whole number of phase steps within 1/8 cycle (what a phase
//   misregistration could account for), and sum_j w_j^2 (if cycles differ by independent variation of the same
//   size, error / baseline ~ sqrt((1 + sum_j w_j^2) / 2) for close neighbours: docs/quality.md).
#ifndef LOCO_OFFLINE_QUALITY_HPP
#define LOCO_OFFLINE_QUALITY_HPP

#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/io/recording.hpp>
#include <loco/offline/quality_measures.hpp>
#include <loco/planning/path.hpp>
#include <loco/planning/scenarios.hpp>
#include <loco/runtime/blend.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>
#include <loco/runtime/motion_library.hpp>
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
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace loco::offline {

// ------------------------------------------------------------------------------------------------ targets

// The raw clips' figures a synthesised motion is held to, and their spread (for the tables).
struct raw_baseline {
    std::size_t clips = 0;
    double skating_median = 0, skating_min = 0, skating_max = 0;  // cm/s, overall skating over the clips
    double tilt_max_deg = 0;        // largest tilt of any clip
    double tilt_p99_max_deg = 0;    // largest tilt p99 of any clip
    double reach_max = 0;           // largest ankle reach of any clip (leg lengths)
    double duty_min = 0, duty_max = 0;                  // range of the per-foot duty factors
    double stances_per_cycle_min = 0, stances_per_cycle_max = 0;  // range over clips and feet
    std::size_t cycles = 0;         // total over the clips
    std::size_t pop_frames = 0;     // total over the clips
};

inline raw_baseline baseline_of(const std::vector<motion_measures>& raw) {
    raw_baseline b;
    b.clips = raw.size();
    if (raw.empty()) return b;
    std::vector<double> sk;
    b.duty_min = b.stances_per_cycle_min = std::numeric_limits<double>::infinity();
    b.duty_max = b.stances_per_cycle_max = -std::numeric_limits<double>::infinity();
    for (const auto& m : raw) {
        sk.push_back(m.skating.overall);
        b.tilt_max_deg = std::max(b.tilt_max_deg, m.posture.tilt_max_deg);
        b.tilt_p99_max_deg = std::max(b.tilt_p99_max_deg, m.posture.tilt_p99_deg);
        b.reach_max = std::max(b.reach_max, m.posture.reach_max);
        b.cycles += m.gait.cycles;
        b.pop_frames += m.pops.frames;
        if (m.gait.cycles == 0) continue;
        for (const auto& f : m.gait.foot) {
            b.duty_min = std::min(b.duty_min, f.duty);
            b.duty_max = std::max(b.duty_max, f.duty);
            b.stances_per_cycle_min = std::min(b.stances_per_cycle_min, f.stances_per_cycle);
            b.stances_per_cycle_max = std::max(b.stances_per_cycle_max, f.stances_per_cycle);
        }
    }
    if (b.cycles == 0) b.duty_min = b.duty_max = b.stances_per_cycle_min = b.stances_per_cycle_max = 0;
    std::sort(sk.begin(), sk.end());
    const std::size_t n = sk.size();
    b.skating_median = n % 2 ? sk[n / 2] : 0.5 * (sk[n / 2 - 1] + sk[n / 2]);
    b.skating_min = sk.front();
    b.skating_max = sk.back();
    return b;
}

struct quality_targets {
    double min_walking_time = 1.0;     // s: below this the gait rules do not apply
    double stance_tolerance = 1;       // |stances - cycles| per foot over the motion
    double uncycled_slack = 0.5;       // s of walking outside the cycles allowed beyond one cycle per span end
    double duty_min = 0.5, duty_max = 0.8;
    double tilt_margin_deg = 3;        // tilt p99 <= raw tilt max + this
    double reach_margin = 0.05;        // reach max <= raw reach max + this (leg lengths)
    double tracking_relative = 0.05;   // of |command|, per component
    double tracking_absolute = 0.05;   // m/s or rad/s, per component
    std::size_t max_pop_frames = 0;
};

enum class quality_rule : unsigned char { stances, duty, tilt, reach, skating, tracking, pops };
constexpr std::size_t quality_rule_count = 7;

inline const char* to_string(quality_rule r) noexcept {
    static const char* const names[quality_rule_count] = {"stances", "duty", "tilt", "reach", "skating", "tracking", "pops"};
    return names[static_cast<std::size_t>(r)];
}

struct rule_result {
    quality_rule rule = quality_rule::stances;
    bool applies = true;  // false: nothing to check (no walking, no tracked cycle, no raw clip)
    bool pass = true;
    double value = 0;     // the figure checked (see target_text for its unit)
    std::string detail;   // what was found, for people
};

inline bool tracking_within(double measured, double command, const quality_targets& q = {}) {
    const double e = std::abs(measured - command);
    return e <= q.tracking_absolute || e <= q.tracking_relative * std::abs(command);
}

inline bool tracked_cycle_passes(const tracked_cycle& c, const quality_targets& q = {}) {
    for (std::size_t a = 0; a < 3; ++a)
        if (!tracking_within(c.measured[a], c.command[a], q)) return false;
    return true;
}

// The tracked cycles of a motion whose command lies inside the hull (mark_hull), and how many of those pass.
struct tracking_tally {
    std::size_t inside = 0, passed = 0;
};

inline tracking_tally tally_tracking(const motion_measures& m, const quality_targets& q = {}) {
    tracking_tally t;
    for (const auto& c : m.tracking)
        if (c.inside_hull) {
            ++t.inside;
            t.passed += tracked_cycle_passes(c, q) ? 1 : 0;
        }
    return t;
}

// The target of a rule as text, with its bound filled in from the baseline (e.g. "<= 12.40 cm/s (raw median)").
inline std::string target_text(quality_rule r, const raw_baseline& b, const quality_targets& q = {}) {
    char s[128];
    switch (r) {
        case quality_rule::stances: std::snprintf(s, sizeof s, "1 per cycle, +-%g per foot", q.stance_tolerance); break;
        case quality_rule::duty: std::snprintf(s, sizeof s, "%.2f-%.2f", q.duty_min, q.duty_max); break;
        case quality_rule::tilt: std::snprintf(s, sizeof s, "p99 <= %.1f deg (raw max + %g)", b.tilt_max_deg + q.tilt_margin_deg, q.tilt_margin_deg); break;
        case quality_rule::reach: std::snprintf(s, sizeof s, "<= %.2f (raw max + %g)", b.reach_max + q.reach_margin, q.reach_margin); break;
        case quality_rule::skating: std::snprintf(s, sizeof s, "<= %.2f cm/s (raw median)", b.skating_median); break;
        case quality_rule::tracking:
            std::snprintf(s, sizeof s, "within %g %% or %g", q.tracking_relative * 100, q.tracking_absolute);
            break;
        case quality_rule::pops: std::snprintf(s, sizeof s, "<= %zu frames", q.max_pop_frames); break;
    }
    return s;
}

// Grades a motion against the raw clips' baseline; one result per rule, in quality_rule order.
inline std::vector<rule_result> grade_motion(const motion_measures& m, const raw_baseline& b, const quality_targets& q = {}) {
    std::vector<rule_result> out(quality_rule_count);
    for (std::size_t i = 0; i < quality_rule_count; ++i) out[i].rule = static_cast<quality_rule>(i);
    char s[160];
    const bool walks = m.gait.walking_time >= q.min_walking_time;
    {
        rule_result& r = out[0];
        r.applies = walks;
        double worst = 0;
        for (const auto& f : m.gait.foot)
            worst = std::max(worst, std::abs(static_cast<double>(f.stances) - static_cast<double>(m.gait.cycles)));
        r.value = worst;
        // The cycles cover the walking but for the part of a cycle at each end of each walking span.
        const double period = m.gait.cycles ? m.gait.cycled_time / static_cast<double>(m.gait.cycles) : 0;
        const double uncycled = m.gait.walking_time - m.gait.cycled_time;
        const bool covered = uncycled <= 2 * period * static_cast<double>(m.gait.walking_spans) + q.uncycled_slack;
        r.pass = !walks || (m.gait.cycles > 0 && worst <= q.stance_tolerance && covered);
        std::snprintf(s, sizeof s, "%zu cycles covering %.1f of %.1f s of walking; stances left %zu, right %zu",
                      m.gait.cycles, m.gait.cycled_time, m.gait.walking_time, m.gait.foot[0].stances, m.gait.foot[1].stances);
        r.detail = s;
    }
    {
        rule_result& r = out[1];
        r.applies = walks;
        const double lo = std::min(m.gait.foot[0].duty, m.gait.foot[1].duty), hi = std::max(m.gait.foot[0].duty, m.gait.foot[1].duty);
        r.value = q.duty_min - lo > hi - q.duty_max ? lo : hi;  // the bound missed by more
        r.pass = !walks || (m.gait.cycles > 0 && lo >= q.duty_min && hi <= q.duty_max);
        std::snprintf(s, sizeof s, "left %.3f, right %.3f", m.gait.foot[0].duty, m.gait.foot[1].duty);
        r.detail = s;
    }
    // Tilt, reach and skating: the value at most a bound from the raw clips, graded only when there are raw clips.
    const bool base = b.clips > 0;
    const auto at_most = [base](rule_result& r, double value, double bound, const char* detail) {
        r.applies = base;
        r.value = value;
        r.pass = !base || value <= bound;
        r.detail = detail;
    };
    std::snprintf(s, sizeof s, "p99 %.2f deg, max %.2f deg", m.posture.tilt_p99_deg, m.posture.tilt_max_deg);
    at_most(out[2], m.posture.tilt_p99_deg, b.tilt_max_deg + q.tilt_margin_deg, s);
    std::snprintf(s, sizeof s, "max %.3f, p99 %.3f leg lengths", m.posture.reach_max, m.posture.reach_p99);
    at_most(out[3], m.posture.reach_max, b.reach_max + q.reach_margin, s);
    std::snprintf(s, sizeof s, "%.2f cm/s (left %.2f, right %.2f)", m.skating.overall, m.skating.foot[0], m.skating.foot[1]);
    at_most(out[4], m.skating.overall, b.skating_median, s);
    {
        rule_result& r = out[5];
        const tracking_tally t = tally_tracking(m, q);
        r.applies = m.tracked && t.inside > 0;
        r.value = t.inside ? static_cast<double>(t.passed) / static_cast<double>(t.inside) : 0;
        r.pass = t.passed == t.inside;
        std::snprintf(s, sizeof s, "%zu of %zu cycles with the command inside the hull (%zu outside)", t.passed, t.inside,
                      m.tracking.size() - t.inside);
        r.detail = s;
    }
    {
        rule_result& r = out[6];
        r.value = static_cast<double>(m.pops.frames);
        r.pass = m.pops.frames <= q.max_pop_frames;
        std::snprintf(s, sizeof s, "%zu frames, largest turn %.1f deg (%s, frame %zu; threshold %.1f)", m.pops.frames,
                      m.pops.max_turn_deg, m.pops.worst_joint.c_str(), m.pops.worst_frame, m.pops.threshold_deg);
        r.detail = s;
    }
    return out;
}

// Marks each tracked cycle whose command lies outside the control space (the tracking rule holds inside only).
template <class Scalar>
void mark_hull(motion_measures& m, const control_space<Scalar>& space) {
    const bool signed_fw = space.parametrization() == control_parametrization::signed_forward;
    for (auto& c : m.tracking) {
        const planning::command k{0, c.command[0], c.command[1], c.command[2]};
        const double first = signed_fw ? std::copysign(planning::forward_speed(k), k.v) : k.v;
        const std::array<Scalar, 3> x{{static_cast<Scalar>(first), static_cast<Scalar>(k.omega), static_cast<Scalar>(k.v_lateral)}};
        c.inside_hull = space.query(x).status == locate_status::inside;
    }
}

inline bool passes(const std::vector<rule_result>& rules) {
    for (const auto& r : rules)
        if (!r.pass) return false;
    return true;
}

// ------------------------------------------------------------------------------------------------ command scripts

// A command script: piecewise constant commands (planning::command: v is the tangential speed, < 0 walking
// backwards; omega; v_lateral), or the corridor scenario (all its agents are run).
struct command_script {
    std::string name;
    std::vector<planning::command> commands;  // empty for a scenario
    double duration = 0;                      // s
    bool scenario = false;
    bool backward = false;                    // needs a library with backward samples
};

// The scripts the targets are checked on: straight 0.8 / 1.0 / 1.4 m/s, curve left r = 2 m at 1.0 m/s, curve right
// r = 1.5 m at 0.8 m/s, diagonals left and right (v = 0.9, v_lateral = +-0.3), backward 1.0 m/s, a mixed script
// (straight, diagonal, turn on the spot, curve), stop-and-go (1.2, then 0 for 2 s, then 1.2 m/s) and the corridor.
inline std::vector<command_script> standard_scripts() {
    using planning::command;
    std::vector<command_script> v;
    auto one = [](const char* name, double vel, double om, double vl, double dur) {
        command_script s;
        s.name = name;
        s.commands = {command{0, vel, om, vl}};
        s.duration = dur;
        s.backward = vel < 0;
        return s;
    };
    v.push_back(one("straight_0.8", 0.8, 0, 0, 12));
    v.push_back(one("straight_1.0", 1.0, 0, 0, 12));
    v.push_back(one("straight_1.4", 1.4, 0, 0, 12));
    v.push_back(one("curve_left_r2_1.0", 1.0, 0.5, 0, 12));
    v.push_back(one("curve_right_r1.5_0.8", 0.8, -0.8 / 1.5, 0, 12));
    v.push_back(one("diagonal_left_0.9", 0.9, 0, 0.3, 12));
    v.push_back(one("diagonal_right_0.9", 0.9, 0, -0.3, 12));
    v.push_back(one("backward_1.0", -1.0, 0, 0, 12));
    command_script mixed;
    mixed.name = "mixed";
    mixed.commands = {command{0, 1.0, 0, 0}, command{3, 0.4, 0, 0.4}, command{6, 0, 0.8, 0}, command{9, 1.1, -0.5, 0}};
    mixed.duration = 12;
    v.push_back(mixed);
    command_script stop;
    stop.name = "stop_and_go";
    stop.commands = {command{0, 1.2, 0, 0}, command{5, 0, 0, 0}, command{7, 1.2, 0, 0}};
    stop.duration = 12;
    v.push_back(stop);
    command_script corridor;
    corridor.name = "corridor";
    corridor.scenario = true;
    corridor.duration = planning::corridor_scenario().duration;
    v.push_back(corridor);
    return v;
}

// The standard script called `name`, or null.
inline const command_script* find_script(const std::vector<command_script>& scripts, const std::string& name) {
    for (const auto& s : scripts)
        if (s.name == name) return &s;
    return nullptr;
}

// Runs a script through `ctrl` at `fps` (a fresh context, phase 0, the controller's input filter) and records it.
// A scenario script returns one recording per agent.
template <class Scalar, class Skeleton, class FootLock>
result<std::vector<motion_recording<Scalar>>> run_script(const controller<Scalar, Skeleton, FootLock>& ctrl, const command_script& s,
                                                         double fps = 60) {
    if (!(fps > 0)) return make_error(error_code::invalid_argument, "fps must be > 0");
    if (s.scenario) {
        planning::scenario_run_options o;
        o.fps = fps;
        o.duration = s.duration;
        return planning::run_scenario(ctrl, planning::corridor_scenario(), o);
    }
    controller_context<Scalar, Skeleton> ctx;
    if (!ctrl.resize(ctx)) return make_error(error_code::mismatch, "the library does not fit the skeleton policy");
    const bool signed_fw = ctrl.space().parametrization() == control_parametrization::signed_forward;
    const double dt = 1.0 / fps;
    const auto frames = static_cast<std::size_t>(std::floor(s.duration * fps + 0.5));
    motion_recording<Scalar> rec;
    rec.name = s.name;
    rec.frame_time = dt;
    for (std::size_t f = 0; f < frames; ++f) {
        const planning::command c = planning::command_at(s.commands, static_cast<double>(f) * dt);
        const double first = signed_fw ? std::copysign(planning::forward_speed(c), c.v) : c.v;
        record_step(ctrl, ctx, static_cast<Scalar>(dt),
                    {{static_cast<Scalar>(first), static_cast<Scalar>(c.omega), static_cast<Scalar>(c.v_lateral)}}, rec,
                    static_cast<double>(f + 1) * dt);
    }
    std::vector<motion_recording<Scalar>> out;
    out.push_back(std::move(rec));
    return out;
}

// What the foot lock did over a run.
struct foot_lock_stats {
    std::size_t locked_frames = 0;   // foot-frames (two feet per frame) in locked mode
    std::size_t releases = 0;        // locks ended
    std::size_t early_releases = 0;  // of which by the correction cap or the reach limit (not at stance end)
    double max_correction = 0;       // m, largest horizontal correction applied
    double mean_release = 0;         // m, mean correction at the moment of release (what then fades out)
    double max_release = 0;          // m
};

// Applies the foot lock to a recording, frame by frame in order, exactly as it runs after each controller step
// (the lock reads only the step's outputs, so applying it afterwards gives the same frames).
template <class Scalar>
foot_lock_state<Scalar> apply_foot_lock(const foot_lock<Scalar>& fl, motion_recording<Scalar>& rec,
                                        foot_lock_stats* stats = nullptr) {
    foot_lock_state<Scalar> st;
    foot_lock_stats s;
    double release_sum = 0;
    for (std::size_t f = 0; f < rec.frame_count(); ++f) {
        const auto& fr = rec.frames[f];
        const auto r = fl.apply(st, fr.report.blend, fr.report.registered_phase, static_cast<Scalar>(rec.frame_time), fr.root,
                                span<Scalar>(rec.channels.data() + f * rec.dofs, rec.dofs));
        for (std::size_t k = 0; k < 2; ++k) {
            const double c = static_cast<double>(r.correction[k]);
            s.max_correction = std::max(s.max_correction, c);
            if (r.mode[k] == foot_lock_mode::locked) ++s.locked_frames;
            if (r.released[k] != foot_lock_release::none) {
                ++s.releases;
                if (r.released[k] != foot_lock_release::stance_end) ++s.early_releases;
                release_sum += c;
                s.max_release = std::max(s.max_release, c);
            }
        }
    }
    s.mean_release = s.releases ? release_sum / static_cast<double>(s.releases) : 0.0;
    if (stats) *stats = s;
    return st;
}

// ------------------------------------------------------------------------------------------------ fidelity

// The clip a sample was cut from (the leave-one-out group): the sample's name without a trailing "#<cycle>" (the
// builder's suffix when a clip gives several cycles) and then without a trailing " (mirror)" (the suffix of the
// mirrored clip's samples), so that "walk#3", "walk (mirror)#1" and "walk" all name the clip "walk".
inline std::string loo_clip_of(const std::string& sample_name) {
    std::string s = sample_name;
    const std::size_t hash = s.rfind('#');
    if (hash != std::string::npos && hash + 1 < s.size() &&
        s.find_first_not_of("0123456789", hash + 1) == std::string::npos)
        s.erase(hash);
    const std::string mirror = " (mirror)";
    if (s.size() >= mirror.size() && s.compare(s.size() - mirror.size(), mirror.size(), mirror) == 0)
        s.erase(s.size() - mirror.size());
    return s;
}

// The pose of a blend at registered phase u in [0, 1), as points relative to the pelvis in the moving frame:
// the library's channels sum_i w_i C_i . basis(u) + (sum_i w_i trend_i) u, the pelvis placed by the residual on the
// ground pose (0, 0, 0) (compose_root: world axes = the moving frame's, x forward, y left, z up), then forward
// kinematics down the hierarchy below the pelvis. Points, in skeleton order: every joint below the pelvis, then
// its end site when it has one, each minus the pelvis position (metres). The carriers above the pelvis play no part.
// The library needs its skeleton hierarchy (empty output otherwise).
template <class Scalar>
void pelvis_relative_points(const motion_library<Scalar>& lib, const blend_weights<Scalar>& b, Scalar u,
                            std::vector<Eigen::Vector3d>& out) {
    using T = scalar_traits<Scalar>;
    out.clear();
    const skeleton& h = lib.skeleton().hierarchy;
    const int n = h.joint_count();
    if (n == 0) return;
    std::vector<Scalar> val(lib.stride(), Scalar(0)), trend(lib.stride(), Scalar(0));
    evaluate_blend(lib, b, u, val.data());
    accumulate_trend(lib, b, Scalar(1), trend.data());
    for (std::size_t c = 0; c < lib.channel_count(); ++c) val[c] += trend[c] * u;
    std::vector<Scalar> dofs(lib.dof_count(), Scalar(0));
    const auto map = lib.joint_dof_map();
    for (std::size_t j = 0; j < map.size(); ++j) dofs[static_cast<std::size_t>(map[j])] = val[root_residual_channels + j];
    const auto& bq = lib.data().base_rotation;
    const typename T::quat base(bq[0], bq[1], bq[2], bq[3]);
    const root_transform<Scalar> root = compose_root(ground_pose<Scalar>{}, val.data(), base);
    const int pelvis = lib.data().root_joint;
    std::vector<Eigen::Matrix3d> wr(static_cast<std::size_t>(n));
    std::vector<Eigen::Vector3d> wt(static_cast<std::size_t>(n));
    std::vector<char> below(static_cast<std::size_t>(n), 0);
    const Eigen::Vector3d p0 = root.position.template cast<double>();
    const span<const Scalar> row(dofs.data(), dofs.size());
    for (int j = 0; j < n; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        const int p = h.parent(j);
        if (j == pelvis) {
            wr[ju] = root.rotation.normalized().toRotationMatrix().template cast<double>();
            wt[ju] = p0;
            below[ju] = 1;
        } else if (p >= 0 && below[static_cast<std::size_t>(p)]) {
            const auto pu = static_cast<std::size_t>(p);
            wt[ju] = wt[pu] + wr[pu] * joint_local_translation<Scalar>(h, j, row).template cast<double>();
            wr[ju] = wr[pu] * joint_local_rotation<Scalar>(h, j, row).template cast<double>();
            below[ju] = 1;
            out.push_back(wt[ju] - p0);
        } else {
            continue;
        }
        if (h.has_end_site(j)) out.push_back(wt[ju] + wr[ju] * h.end_site(j) - p0);
    }
}

// The pelvis-relative points (pelvis_relative_points) of a blend at `phases` uniform registered phases
// u = k / phases, k = 0 .. phases - 1: one vector of points per phase.
template <class Scalar>
std::vector<std::vector<Eigen::Vector3d>> cycle_points(const motion_library<Scalar>& lib, const blend_weights<Scalar>& b,
                                                       int phases = 64) {
    std::vector<std::vector<Eigen::Vector3d>> out(static_cast<std::size_t>(std::max(phases, 0)));
    for (int k = 0; k < phases; ++k)
        pelvis_relative_points(lib, b, static_cast<Scalar>(static_cast<double>(k) / phases), out[static_cast<std::size_t>(k)]);
    return out;
}

// RMS distance in cm between two cycles of points (cycle_points, same phase count and skeleton), phase k of `a`
// against phase (k + shift) mod phases of `b`: sqrt(mean over phases and points of |p_a - p_b|^2) x 100.
inline double points_rms_cm(const std::vector<std::vector<Eigen::Vector3d>>& a, const std::vector<std::vector<Eigen::Vector3d>>& b,
                            int shift = 0) {
    const auto n = static_cast<long>(std::min(a.size(), b.size()));
    double ss = 0;
    std::size_t m = 0;
    for (long k = 0; k < n; ++k) {
        const auto& pa = a[static_cast<std::size_t>(k)];
        const auto& pb = b[static_cast<std::size_t>(((k + shift) % n + n) % n)];
        for (std::size_t q = 0; q < std::min(pa.size(), pb.size()); ++q) {
            ss += (pa[q] - pb[q]).squaredNorm();
            ++m;
        }
    }
    return m ? 100 * std::sqrt(ss / static_cast<double>(m)) : 0.0;
}

// RMS distance in cm between the pelvis-relative points of two blends over `phases` uniform registered phases (the
// same u for both: the same moment of the gait under keytime registration). Both libraries must have the same
// skeleton.
template <class Scalar>
double pose_rms_cm(const motion_library<Scalar>& la, const blend_weights<Scalar>& ba, const motion_library<Scalar>& lb,
                   const blend_weights<Scalar>& bb, int phases = 64) {
    return points_rms_cm(cycle_points(la, ba, phases), cycle_points(lb, bb, phases));
}

// The library without the samples flagged in `drop` (same channels, K, skeleton).
template <class Scalar>
result<motion_library<Scalar>> library_without(const motion_library<Scalar>& lib, const std::vector<char>& drop) {
    if (drop.size() != lib.sample_count()) return make_error(error_code::invalid_argument, "one flag per sample expected");
    const motion_library_data<Scalar>& src = lib.data();
    motion_library_data<Scalar> d = src;
    const std::size_t c = lib.channel_count(), rows = lib.rows();
    d.samples.clear();
    d.coefficients.clear();
    d.trends.clear();
    for (std::size_t i = 0; i < drop.size(); ++i) {
        if (drop[i]) continue;
        d.samples.push_back(src.samples[i]);
        d.coefficients.insert(d.coefficients.end(), src.coefficients.begin() + static_cast<std::ptrdiff_t>(i * rows * c),
                              src.coefficients.begin() + static_cast<std::ptrdiff_t>((i + 1) * rows * c));
        d.trends.insert(d.trends.end(), src.trends.begin() + static_cast<std::ptrdiff_t>(i * c),
                        src.trends.begin() + static_cast<std::ptrdiff_t>((i + 1) * c));
    }
    if (d.samples.empty()) return make_error(error_code::invalid_argument, "no sample left");
    return motion_library<Scalar>::create(std::move(d));
}

// The library without sample i.
template <class Scalar>
result<motion_library<Scalar>> library_without(const motion_library<Scalar>& lib, std::size_t i) {
    if (i >= lib.sample_count()) return make_error(error_code::invalid_argument, "sample index out of range");
    std::vector<char> drop(lib.sample_count(), 0);
    drop[i] = 1;
    return library_without(lib, drop);
}

struct loo_sample {
    std::string name;
    std::string clip;             // loo_clip_of(name): every sample of this clip and of its mirror is left out
    std::size_t index = 0;
    std::size_t left_out = 0;     // samples removed with it (itself included)
    bool inside = false;          // inside the hull of the remaining samples
    double error_cm = 0;          // blend of the remaining samples vs the sample's own cycle (inside only; else NaN)
    double baseline_cm = 0;       // nearest remaining sample alone vs the sample's own cycle
    double shifted_error_cm = 0;  // error_cm with the sample's cycle moved by the best of -phases/8 .. phases/8 phase
                                  // steps (how much a phase misregistration could explain; inside only, else NaN)
    int best_shift = 0;           // that shift, in steps of 1 / phases
    double weight_square = 0;     // sum of the squared blend weights (inside only)
    std::string nearest;          // name of that nearest sample
    std::vector<std::pair<std::string, double>> blend;  // the remaining samples blended and their weights (inside)
    std::string error;            // non-empty when the reduced library or control space could not be built
};

struct loo_summary {
    std::vector<loo_sample> samples;
    std::size_t inside = 0;
    int phases = 0;
    double mean_error_cm = 0, mean_baseline_cm = 0;  // over the inside samples
    double improvement = 0;                          // 1 - mean_error / mean_baseline
    double mean_shifted_error_cm = 0;                // mean of shifted_error_cm over the inside samples
    double mean_weight_square = 0;                   // mean of weight_square over the inside samples
};

// Leave-one-out fidelity (header comment). `phases` registered phases per comparison.
template <class Scalar>
result<loo_summary> leave_one_out(const motion_library<Scalar>& lib, const control_space_options<Scalar>& so = {},
                                  int phases = 64) {
    if (lib.sample_count() < 3) return make_error(error_code::invalid_argument, "leave-one-out needs at least 3 samples");
    if (lib.skeleton().hierarchy.joint_count() == 0)
        return make_error(error_code::invalid_argument, "leave-one-out needs the library's skeleton hierarchy");
    if (phases < 1) return make_error(error_code::invalid_argument, "leave-one-out needs at least 1 phase");
    auto full = control_space<Scalar>::build(lib, so);
    if (!full) return full.err();
    std::vector<std::string> clip(lib.sample_count());
    for (std::size_t i = 0; i < lib.sample_count(); ++i) clip[i] = loo_clip_of(lib.sample(i).name);
    loo_summary out;
    out.phases = phases;
    double sum = 0, sum_b = 0, sum_s = 0, sum_w = 0;
    for (std::size_t i = 0; i < lib.sample_count(); ++i) {
        loo_sample r;
        r.index = i;
        r.name = lib.sample(i).name;
        r.clip = clip[i];
        r.error_cm = r.baseline_cm = r.shifted_error_cm = std::numeric_limits<double>::quiet_NaN();
        std::vector<char> drop(lib.sample_count(), 0);
        std::vector<std::size_t> kept;  // full-library index of each remaining sample
        for (std::size_t j = 0; j < lib.sample_count(); ++j) {
            drop[j] = clip[j] == clip[i] ? 1 : 0;
            r.left_out += drop[j] ? 1 : 0;
            if (!drop[j]) kept.push_back(j);
        }
        auto li = library_without(lib, drop);
        if (!li) {
            r.error = li.err().message;
            out.samples.push_back(std::move(r));
            continue;
        }
        auto cs = control_space<Scalar>::build(*li, so);
        blend_weights<Scalar> self;
        self.count = 1;
        self.samples = {{static_cast<int>(i), 0, 0, 0}};
        self.weights = {{Scalar(1), 0, 0, 0}};
        const std::array<Scalar, 3> x = full->coordinates(i);
        // Nearest remaining sample, in the reduced space's scaled coordinates when it exists (else the full space's).
        const std::array<Scalar, 3> sc = cs ? cs->scale() : full->scale();
        std::size_t best = 0;
        double bd = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < kept.size(); ++j) {
            double dd = 0;
            for (std::size_t a = 0; a < 3; ++a) {
                const double e = static_cast<double>((full->coordinates(kept[j])[a] - x[a]) * sc[a]);
                dd += e * e;
            }
            if (dd < bd) {
                bd = dd;
                best = j;
            }
        }
        blend_weights<Scalar> nb;
        nb.count = 1;
        nb.samples = {{static_cast<int>(best), 0, 0, 0}};
        nb.weights = {{Scalar(1), 0, 0, 0}};
        r.nearest = li->sample(best).name;
        const auto own = cycle_points(lib, self, phases);
        r.baseline_cm = points_rms_cm(cycle_points(*li, nb, phases), own);
        if (!cs) {
            r.error = cs.err().message;
        } else {
            const control_query<Scalar> q = cs->query(x);
            r.inside = q.status == locate_status::inside;
            if (r.inside) {
                const auto blended = cycle_points(*li, q.blend, phases);
                r.error_cm = r.shifted_error_cm = points_rms_cm(blended, own);
                for (int s = -phases / 8; s <= phases / 8; ++s) {
                    const double e = points_rms_cm(blended, own, s);
                    if (e < r.shifted_error_cm) {
                        r.shifted_error_cm = e;
                        r.best_shift = s;
                    }
                }
                for (int k = 0; k < q.blend.count; ++k) {
                    const double w = static_cast<double>(q.blend.weights[static_cast<std::size_t>(k)]);
                    r.blend.emplace_back(li->sample(static_cast<std::size_t>(q.blend.samples[static_cast<std::size_t>(k)])).name, w);
                    r.weight_square += w * w;
                }
                sum += r.error_cm;
                sum_s += r.shifted_error_cm;
                sum_w += r.weight_square;
                sum_b += r.baseline_cm;
                ++out.inside;
            }
        }
        out.samples.push_back(std::move(r));
    }
    if (out.inside) {
        out.mean_error_cm = sum / static_cast<double>(out.inside);
        out.mean_baseline_cm = sum_b / static_cast<double>(out.inside);
        out.improvement = out.mean_baseline_cm > 0 ? 1 - out.mean_error_cm / out.mean_baseline_cm : 0;
        out.mean_shifted_error_cm = sum_s / static_cast<double>(out.inside);
        out.mean_weight_square = sum_w / static_cast<double>(out.inside);
    }
    return out;
}
}  // namespace loco::offline

#endif
