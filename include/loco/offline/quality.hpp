// Motion quality, measured (issue 7): leave-one-out fidelity against a nearest-sample baseline, stance foot slide
// (synthesised motion with the foot lock off and on, and the clips themselves), and per-cycle velocity tracking.
// Offline only: allocates, returns loco::result. `loco quality` prints these measures.
//
// DEFINITIONS (what the numbers mean)
//   Leave-one-out fidelity. For each sample i: the library without i (same channels, same K), its control space
//     (same parametrization and per-axis scale policy), a query at i's own velocities. Outside the reduced hull
//     (status clamped) the sample is reported as outside and left out of the averages. Inside, the blended cycle
//     sum_j w_j C_j . basis(phi) (+ trends) is compared with sample i's own cycle C_i . basis(phi) at `phases` uniform
//     phases over [0, 1) (both cycles start at left toe-off), over the JOINT ROTATION channels (every skeleton
//     rotation DOF except the root's; residual and position channels excluded): RMS error in degrees. Baseline: the
//     nearest other sample (Euclidean distance in the reduced space's scaled coordinates) played alone, same error.
//     improvement = 1 - mean(rms) / mean(baseline rms) over the inside samples.
//   Foot slide. Per foot and frame, the support point is the lower of the foot's two sole points, as the foot lock
//     defines them (runtime/foot_lock.hpp): the ball (toe joint, compared at sole_depth = 2 cm below its centre) and
//     the heel (heel_proxy_offset: below the ankle at the ball's sole level). A stance's slide is the horizontal
//     distance the support point travels during the stance: sum over consecutive frames of |dxy| of the point that
//     is lower on average over the two frames. A planted foot that rolls about its heel or its ball
//     slides 0; a foot dragged by D slides D. Stance intervals: for synthesised motion, the frames where the
//     library's blended contact phases say stance (foot_lock.hpp, blended_stance >= 0.5), the same intervals the foot
//     lock uses; for clips, heel strike to the next toe-off as offline/gait.hpp detects them. Only complete stances (not cut by the start or
//     end of the motion) count. Reported per stance in cm: mean, 95th percentile (nearest rank), max.
//   Velocity tracking. A constant command is played (input filter off, phase 0 at t = 0); every complete cycle
//     (phase wrap to phase wrap, the first cycle skipped) is measured at the mid-shoulder point exactly as the library
//     builder measures clips (offline/velocities.hpp: v, omega, v_lateral over the cycle), and compared with the
//     command. A component passes when |error| <= 5 % of |command| or <= 0.03 (m/s or rad/s) absolute.
#ifndef LOCO_OFFLINE_QUALITY_HPP
#define LOCO_OFFLINE_QUALITY_HPP

#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/offline/cycle.hpp>
#include <loco/offline/gait.hpp>
#include <loco/offline/velocities.hpp>
#include <loco/planning/path.hpp>
#include <loco/planning/scenarios.hpp>
#include <loco/runtime/blend.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/io/recording.hpp>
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

// ------------------------------------------------------------------------------------------------ foot slide

// Per-frame world positions of one foot's heel point and toe joint (metres, z up), and whether the frame is stance.
struct foot_track {
    std::vector<Eigen::Vector3d> heel, toe;  // heel point at the sole; toe joint centre
    std::vector<char> stance;
    double sole_depth = 0.02;  // m, the ball's sole is this far below the toe joint centre
    std::size_t frames() const noexcept { return toe.size(); }
};

struct stance_slide {
    int foot = 0;           // 0 left, 1 right
    std::size_t first = 0;  // first and last frame of the stance
    std::size_t last = 0;
    double slide = 0;       // m, horizontal distance travelled by the support point
};

// Horizontal distance travelled by the support point over frames [first, last] (see the header comment).
inline double support_path_length(const foot_track& f, std::size_t first, std::size_t last) {
    double s = 0;
    for (std::size_t k = first; k < last; ++k) {
        const bool toe = f.toe[k].z() + f.toe[k + 1].z() - 2 * f.sole_depth < f.heel[k].z() + f.heel[k + 1].z();
        const Eigen::Vector3d& a = toe ? f.toe[k] : f.heel[k];
        const Eigen::Vector3d& b = toe ? f.toe[k + 1] : f.heel[k + 1];
        s += std::hypot(b.x() - a.x(), b.y() - a.y());
    }
    return s;
}

// Every complete stance (a run of stance frames that neither starts at frame 0 nor ends at the last frame).
inline std::vector<stance_slide> stance_slides(const foot_track& f, int foot) {
    std::vector<stance_slide> out;
    const std::size_t n = f.frames();
    std::size_t k = 0;
    while (k < n) {
        if (!f.stance[k]) {
            ++k;
            continue;
        }
        std::size_t e = k;
        while (e + 1 < n && f.stance[e + 1]) ++e;
        if (k > 0 && e + 1 < n && e > k) out.push_back({foot, k, e, support_path_length(f, k, e)});
        k = e + 1;
    }
    return out;
}

struct slide_summary {
    std::size_t stances = 0;
    double mean = 0, p95 = 0, max = 0;  // m
};

inline slide_summary summarize_slides(const std::vector<stance_slide>& s) {
    slide_summary r;
    r.stances = s.size();
    if (s.empty()) return r;
    std::vector<double> v;
    for (const auto& x : s) v.push_back(x.slide);
    std::sort(v.begin(), v.end());
    double sum = 0;
    for (double x : v) sum += x;
    r.mean = sum / static_cast<double>(v.size());
    // Nearest rank: the smallest value with at least 95 % of the values at or below it.
    const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
    r.p95 = v[std::min(v.size() - 1, rank > 0 ? rank - 1 : 0)];
    r.max = v.back();
    return r;
}

// Foot tracks of a recording of the controller (stance from the library's blended contact phases).
template <class Scalar>
std::array<foot_track, 2> recording_foot_tracks(const foot_lock<Scalar>& fl, const motion_recording<Scalar>& rec,
                                               Scalar threshold = Scalar(0.5)) {
    std::array<foot_track, 2> t;
    for (std::size_t f = 0; f < rec.frame_count(); ++f) {
        const auto& fr = rec.frames[f];
        for (int side = 0; side < 2; ++side) {
            const auto p = fl.foot_points(side, fr.root, rec.row(f));
            foot_track& ft = t[static_cast<std::size_t>(side)];
            ft.heel.push_back(p.heel.template cast<double>());
            ft.toe.push_back(p.toe.template cast<double>());
            ft.stance.push_back(blended_stance(fl.library(), fr.report.blend, side, fr.report.phase) >= threshold ? 1 : 0);
            ft.sole_depth = static_cast<double>(fl.options().sole_depth);
        }
    }
    return t;
}

// Foot tracks of a clip (forward kinematics; stance = heel strike to the next toe-off, offline/gait.hpp events).
inline result<std::array<foot_track, 2>> clip_foot_tracks(const motion_clip& clip, const std::string& name = {},
                                                         const gait_options<double>& gopt = {}, double sole_depth = 0.02) {
    const semantic_map map = auto_semantic_map(clip.skeleton);
    auto tracks = extract_tracks(clip, map, 0.0, name);
    if (!tracks) return tracks.err();
    const foot_positions<double> lf{span<const Eigen::Vector3d>(tracks->left_toe), span<const Eigen::Vector3d>(tracks->left_ankle)};
    const foot_positions<double> rf{span<const Eigen::Vector3d>(tracks->right_toe), span<const Eigen::Vector3d>(tracks->right_ankle)};
    auto g = detect_gait_events<double>(lf, rf, clip.frame_time, 0.0, gopt, name);
    if (!g) return g.err();
    const skeleton& s = clip.skeleton;
    const int toe[2] = {map.joint(semantic_role::left_toe), map.joint(semantic_role::right_toe)};
    const int ankle[2] = {map.joint(semantic_role::left_ankle), map.joint(semantic_role::right_ankle)};
    const Eigen::Vector3d heel_off[2] = {heel_proxy_offset(s, toe[0], sole_depth), heel_proxy_offset(s, toe[1], sole_depth)};
    std::array<foot_track, 2> t;
    t[0].sole_depth = t[1].sole_depth = sole_depth;
    std::vector<Eigen::Isometry3d> world(static_cast<std::size_t>(s.joint_count()));
    const std::size_t n = clip.frame_count();
    for (int side = 0; side < 2; ++side) t[static_cast<std::size_t>(side)].stance.assign(n, 0);
    for (std::size_t f = 0; f < n; ++f) {
        if (!forward_kinematics<double>(s, clip.frame(f), span<Eigen::Isometry3d>(world)))
            return make_error(error_code::invalid_argument, "forward kinematics failed", name);
        for (int side = 0; side < 2; ++side) {
            const auto su = static_cast<std::size_t>(side);
            t[su].toe.push_back(world[static_cast<std::size_t>(toe[side])].translation());
            t[su].heel.push_back(world[static_cast<std::size_t>(ankle[side])] * heel_off[side]);
        }
    }
    // Stance = from a heel strike to the next toe-off (the gait events, sub-frame), frames inside.
    const foot_events<double>* ev[2] = {&g->left, &g->right};
    for (int side = 0; side < 2; ++side)
        for (double hs : ev[side]->heel_strikes) {
            const auto next = std::upper_bound(ev[side]->toe_offs.begin(), ev[side]->toe_offs.end(), hs);
            if (next == ev[side]->toe_offs.end()) break;
            const double a = hs / clip.frame_time, b = *next / clip.frame_time;
            for (std::size_t f = static_cast<std::size_t>(std::max(0.0, std::ceil(a))); f < n && static_cast<double>(f) <= b; ++f)
                t[static_cast<std::size_t>(side)].stance[f] = 1;
        }
    return t;
}

inline std::vector<stance_slide> all_stance_slides(const std::array<foot_track, 2>& t) {
    std::vector<stance_slide> out = stance_slides(t[0], 0);
    const auto r = stance_slides(t[1], 1);
    out.insert(out.end(), r.begin(), r.end());
    return out;
}

// ------------------------------------------------------------------------------------------------ command scripts

// A command script: piecewise constant commands (speed parametrization, planning::command), or a scenario agent.
struct command_script {
    std::string name;
    std::vector<planning::command> commands;  // empty for a scenario agent
    double duration = 0;                      // s
    bool scenario = false;                    // corridor scenario: all its agents are run
};

// The standard scripts of the foot-slide measure: straight at three speeds, curves left and right, side steps left
// and right, a mixed script (straight -> side step -> turn on the spot -> curve), and the corridor scenario.
inline std::vector<command_script> standard_scripts() {
    using planning::command;
    std::vector<command_script> v;
    auto one = [](const char* name, double vel, double om, double vl, double dur) {
        command_script s;
        s.name = name;
        s.commands = {command{0, vel, om, vl}};
        s.duration = dur;
        return s;
    };
    v.push_back(one("straight_0.6", 0.6, 0, 0, 10));
    v.push_back(one("straight_1.0", 1.0, 0, 0, 10));
    v.push_back(one("straight_1.4", 1.4, 0, 0, 10));
    v.push_back(one("curve_left_r2_1.0", 1.0, 0.5, 0, 10));
    v.push_back(one("curve_right_r1.5_0.8", 0.8, -0.8 / 1.5, 0, 10));
    v.push_back(one("side_step_left_0.3", 0.3, 0, 0.3, 10));
    v.push_back(one("side_step_right_0.45", 0.45, 0, -0.45, 10));
    command_script mixed;
    mixed.name = "mixed";
    mixed.commands = {command{0, 1.0, 0, 0}, command{3, 0.4, 0, 0.4}, command{6, 0, 0.8, 0}, command{9, 1.1, -0.5, 0}};
    mixed.duration = 12;
    v.push_back(mixed);
    command_script corridor;
    corridor.name = "corridor";
    corridor.scenario = true;
    corridor.duration = planning::corridor_scenario().duration;
    v.push_back(corridor);
    return v;
}

// Runs a script through `ctrl` at `fps` (a fresh context, phase 0, the controller's input filter) and records it.
// A scenario script returns one recording per agent.
template <class Scalar, class Skeleton>
result<std::vector<motion_recording<Scalar>>> run_script(const controller<Scalar, Skeleton>& ctrl, const command_script& s,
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
        const double first = signed_fw ? planning::forward_speed(c) : c.v;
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
        const auto r = fl.apply(st, fr.report.blend, fr.report.phase, static_cast<Scalar>(rec.frame_time), fr.root,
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

// RMS difference in degrees between two blended cycles over the given library columns, at `phases` uniform phases.
// Both libraries must have the same channel layout. Trends (sum_i w_i trend_i phi) are included.
template <class Scalar>
double cycle_rms_deg(const motion_library<Scalar>& la, const blend_weights<Scalar>& ba, const motion_library<Scalar>& lb,
                     const blend_weights<Scalar>& bb, const std::vector<int>& columns, int phases = 64) {
    std::vector<Scalar> oa(la.stride()), ob(lb.stride()), ta(la.stride(), Scalar(0)), tb(lb.stride(), Scalar(0));
    accumulate_trend(la, ba, Scalar(1), ta.data());
    accumulate_trend(lb, bb, Scalar(1), tb.data());
    double ss = 0;
    std::size_t n = 0;
    for (int k = 0; k < phases; ++k) {
        const Scalar phi = static_cast<Scalar>(static_cast<double>(k) / phases);
        evaluate_blend(la, ba, phi, oa.data());
        evaluate_blend(lb, bb, phi, ob.data());
        for (int c : columns) {
            const auto cu = static_cast<std::size_t>(c);
            const double e = static_cast<double>((oa[cu] + ta[cu] * phi) - (ob[cu] + tb[cu] * phi));
            ss += e * e;
            ++n;
        }
    }
    return n ? std::sqrt(ss / static_cast<double>(n)) * 180.0 / 3.14159265358979323846 : 0.0;
}

// Library columns of the joint rotation channels (every skeleton rotation DOF but the root's). Needs the hierarchy;
// without it, every joint column.
template <class Scalar>
std::vector<int> joint_rotation_columns(const motion_library<Scalar>& lib) {
    std::vector<int> out;
    const skeleton& h = lib.skeleton().hierarchy;
    std::vector<char> rot(lib.dof_count(), h.joint_count() == 0 ? 1 : 0);
    for (int j = 0; j < h.joint_count(); ++j)
        for (int i = 0; i < h.rotation_count(j); ++i) rot[static_cast<std::size_t>(h.rotation_dof(j, i))] = 1;
    for (std::size_t c = root_residual_channels; c < lib.channel_count(); ++c) {
        const int d = lib.channel(c).skeleton_dof;
        if (d >= 0 && rot[static_cast<std::size_t>(d)]) out.push_back(static_cast<int>(c));
    }
    return out;
}

// The library without sample i (same channels, K, skeleton).
template <class Scalar>
result<motion_library<Scalar>> library_without(const motion_library<Scalar>& lib, std::size_t i) {
    motion_library_data<Scalar> d = lib.data();
    const std::size_t c = lib.channel_count(), rows = lib.rows();
    if (i >= d.samples.size()) return make_error(error_code::invalid_argument, "sample index out of range");
    d.samples.erase(d.samples.begin() + static_cast<std::ptrdiff_t>(i));
    d.coefficients.erase(d.coefficients.begin() + static_cast<std::ptrdiff_t>(i * rows * c),
                         d.coefficients.begin() + static_cast<std::ptrdiff_t>((i + 1) * rows * c));
    d.trends.erase(d.trends.begin() + static_cast<std::ptrdiff_t>(i * c), d.trends.begin() + static_cast<std::ptrdiff_t>((i + 1) * c));
    return motion_library<Scalar>::create(std::move(d));
}

struct loo_sample {
    std::string name;
    std::size_t index = 0;
    bool inside = false;          // inside the hull of the other samples
    double rms_deg = 0;           // blended from the others vs the sample's own cycle (inside only; else NaN)
    double baseline_rms_deg = 0;  // nearest other sample alone vs the sample's own cycle
    std::string nearest;          // name of that nearest sample
    std::string error;            // non-empty when the reduced control space could not be built
};

struct loo_summary {
    std::vector<loo_sample> samples;
    std::size_t inside = 0;
    double mean_rms_deg = 0, mean_baseline_rms_deg = 0;  // over the inside samples
    double improvement = 0;                              // 1 - mean_rms / mean_baseline
};

template <class Scalar>
result<loo_summary> leave_one_out(const motion_library<Scalar>& lib, const control_space_options<Scalar>& so = {},
                                  int phases = 64) {
    if (lib.sample_count() < 3) return make_error(error_code::invalid_argument, "leave-one-out needs at least 3 samples");
    auto full = control_space<Scalar>::build(lib, so);
    if (!full) return full.err();
    const std::vector<int> cols = joint_rotation_columns(lib);
    loo_summary out;
    double sum = 0, sum_b = 0;
    for (std::size_t i = 0; i < lib.sample_count(); ++i) {
        loo_sample r;
        r.index = i;
        r.name = lib.sample(i).name;
        r.rms_deg = std::numeric_limits<double>::quiet_NaN();
        auto li = library_without(lib, i);
        if (!li) return li.err();
        auto cs = control_space<Scalar>::build(*li, so);
        blend_weights<Scalar> self;
        self.count = 1;
        self.samples = {{static_cast<int>(i), 0, 0, 0}};
        self.weights = {{Scalar(1), 0, 0, 0}};
        const std::array<Scalar, 3> x = full->coordinates(i);
        // Nearest other sample, in the reduced space's scaled coordinates when it exists (else the full space's).
        const std::array<Scalar, 3> sc = cs ? cs->scale() : full->scale();
        std::size_t best = 0;
        double bd = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < li->sample_count(); ++j) {
            const std::size_t jj = j < i ? j : j + 1;  // index in the full library
            double dd = 0;
            for (std::size_t a = 0; a < 3; ++a) {
                const double e = static_cast<double>((full->coordinates(jj)[a] - x[a]) * sc[a]);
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
        r.baseline_rms_deg = cycle_rms_deg(*li, nb, lib, self, cols, phases);
        if (!cs) {
            r.error = cs.err().message;
        } else {
            const control_query<Scalar> q = cs->query(x);
            r.inside = q.status == locate_status::inside;
            if (r.inside) {
                r.rms_deg = cycle_rms_deg(*li, q.blend, lib, self, cols, phases);
                sum += r.rms_deg;
                sum_b += r.baseline_rms_deg;
                ++out.inside;
            }
        }
        out.samples.push_back(std::move(r));
    }
    if (out.inside) {
        out.mean_rms_deg = sum / static_cast<double>(out.inside);
        out.mean_baseline_rms_deg = sum_b / static_cast<double>(out.inside);
        out.improvement = out.mean_baseline_rms_deg > 0 ? 1 - out.mean_rms_deg / out.mean_baseline_rms_deg : 0;
    }
    return out;
}

// ------------------------------------------------------------------------------------------------ velocity tracking

struct cycle_tracking {
    std::size_t cycle = 0;                     // 1-based index of the measured cycle in the run
    std::array<double, 3> command{{0, 0, 0}};  // (v, omega, v_lateral)
    std::array<double, 3> measured{{0, 0, 0}};
    std::array<double, 3> error{{0, 0, 0}};    // measured - command
    bool pass = false;                         // every component within 5 % or 0.03 absolute
};

inline bool tracking_within(double measured, double command, double relative = 0.05, double absolute = 0.03) {
    const double e = std::abs(measured - command);
    return e <= absolute || e <= relative * std::abs(command);
}

// Per-cycle velocities of a recording at the mid-shoulder point between successive phase wraps (the first
// `skip` cycles are skipped), against a constant command. The recording's rows are complete frames (root included).
template <class Scalar>
result<std::vector<cycle_tracking>> track_velocities(const motion_recording<Scalar>& rec, const skeleton& skel,
                                                    const std::array<double, 3>& command, std::size_t skip = 1) {
    const semantic_map map = auto_semantic_map(skel);
    if (!map.has(semantic_role::left_shoulder) || !map.has(semantic_role::right_shoulder))
        return make_error(error_code::not_found, "velocity tracking: no shoulder joints in the skeleton");
    const int ls = map.joint(semantic_role::left_shoulder), rs = map.joint(semantic_role::right_shoulder);
    std::vector<Eigen::Isometry3d> world(static_cast<std::size_t>(skel.joint_count()));
    std::vector<double> row(static_cast<std::size_t>(skel.dof_count()));
    std::vector<std::size_t> wraps;
    for (std::size_t f = 0; f < rec.frame_count(); ++f)
        if (rec.frames[f].report.wrapped) wraps.push_back(f);
    std::vector<cycle_tracking> out;
    for (std::size_t c = skip; c + 1 < wraps.size(); ++c) {
        std::vector<double> ts;
        std::vector<Eigen::Vector3d> l, r;
        for (std::size_t f = wraps[c]; f <= wraps[c + 1]; ++f) {
            for (std::size_t d = 0; d < row.size(); ++d) row[d] = static_cast<double>(rec.row(f)[d]);
            if (!forward_kinematics<double>(skel, span<const double>(row), span<Eigen::Isometry3d>(world)))
                return make_error(error_code::invalid_argument, "velocity tracking: frame size differs from the skeleton");
            ts.push_back(rec.frames[f].t);
            l.push_back(world[static_cast<std::size_t>(ls)].translation());
            r.push_back(world[static_cast<std::size_t>(rs)].translation());
        }
        auto v = measure_cycle_velocities<double>(span<const double>(ts), span<const Eigen::Vector3d>(l),
                                                  span<const Eigen::Vector3d>(r));
        if (!v) return v.err();
        cycle_tracking t;
        t.cycle = c + 1;
        t.command = command;
        t.measured = {{v->v, v->omega, v->v_lateral}};
        t.pass = true;
        for (std::size_t a = 0; a < 3; ++a) {
            t.error[a] = t.measured[a] - command[a];
            t.pass = t.pass && tracking_within(t.measured[a], command[a]);
        }
        out.push_back(t);
    }
    return out;
}

// Constant commands of the velocity-tracking measure: every library sample's own velocities and the midpoints of
// the edges of the control space's cells that stay inside the hull (speed parametrization), at most `max_between`.
template <class Scalar>
std::vector<std::array<double, 3>> tracking_commands(const motion_library<Scalar>& lib, const control_space<Scalar>& cs,
                                                     std::size_t max_between = 24) {
    std::vector<std::array<double, 3>> out;
    for (std::size_t i = 0; i < lib.sample_count(); ++i) {
        const auto& c = cs.coordinates(i);
        out.push_back({{static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])}});
    }
    // Midpoints between each sample and its nearest neighbour (scaled), deduplicated, that the space calls inside.
    std::size_t added = 0;
    for (std::size_t i = 0; i < lib.sample_count() && added < max_between; ++i) {
        std::size_t best = i;
        double bd = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < lib.sample_count(); ++j) {
            if (j == i) continue;
            double dd = 0;
            for (std::size_t a = 0; a < 3; ++a) {
                const double e = static_cast<double>((cs.coordinates(j)[a] - cs.coordinates(i)[a]) * cs.scale()[a]);
                dd += e * e;
            }
            if (dd < bd) {
                bd = dd;
                best = j;
            }
        }
        if (best == i || best < i) continue;
        std::array<Scalar, 3> m{};
        for (std::size_t a = 0; a < 3; ++a) m[a] = (cs.coordinates(i)[a] + cs.coordinates(best)[a]) / Scalar(2);
        if (cs.query(m).status != locate_status::inside) continue;
        out.push_back({{static_cast<double>(m[0]), static_cast<double>(m[1]), static_cast<double>(m[2])}});
        ++added;
    }
    return out;
}

// Plays a constant command (speed or signed_forward parametrization, as the controller's space) for `cycles`
// nominal cycles at `fps`, from phase 0, and records it. Use a controller whose input filter is off.
template <class Scalar, class Skeleton>
result<motion_recording<Scalar>> run_constant(const controller<Scalar, Skeleton>& ctrl, const std::array<double, 3>& command,
                                              double seconds, double fps = 60) {
    controller_context<Scalar, Skeleton> ctx;
    if (!ctrl.resize(ctx)) return make_error(error_code::mismatch, "the library does not fit the skeleton policy");
    motion_recording<Scalar> rec;
    rec.frame_time = 1.0 / fps;
    const auto frames = static_cast<std::size_t>(std::floor(seconds * fps + 0.5));
    const std::array<Scalar, 3> in{{static_cast<Scalar>(command[0]), static_cast<Scalar>(command[1]), static_cast<Scalar>(command[2])}};
    for (std::size_t f = 0; f < frames; ++f)
        record_step(ctrl, ctx, static_cast<Scalar>(rec.frame_time), in, rec, static_cast<double>(f + 1) * rec.frame_time);
    return rec;
}

}  // namespace loco::offline

#endif
