// Library builder: clips -> motion_library<Scalar> (runtime/motion_library.hpp, whose header documents the layout).
// Offline only: allocates, returns loco::result; errors name the clip (and, for a skeleton mismatch, both clips).
//
// Per clip (all clips must share one skeleton: same joint names, parents and channels; offsets may differ by at most
// `offset_tolerance` metres, as between Bandai takes):
//   1. analysis (offline/cycle.hpp): forward kinematics, gait events, one cycle (the most regular, or the fastest
//      turning) or every complete cycle but the irregular ones (builder_options; dropped cycles are listed in
//      warnings()), or a given [t0, t1]; velocities at the mid-shoulder point (DESIGN.md 3);
//   2. every rotation channel is unwrapped over the clip; each cycle is resampled at N = samples_per_cycle points
//      t_n = t0 + n T / N (n = 0..N-1, sub-frame start, exact period) by Catmull-Rom interpolation of the frames;
//   3. the motion root is the semantic map's pelvis (skeleton/semantic.hpp); the joints above it are carriers, not
//      blended (motion_library.hpp). The pelvis world transform comes from forward kinematics through the carriers at
//      every frame and is interpolated between frames as a rigid transform (position and rotation vector), so that
//      turning or moving the clip on the ground, or writing it with other Euler orders, changes nothing;
//      root residual: the pelvis in the moving frame of eq. (2) integrated with the cycle's own constant
//      (v_forward, omega, v_lateral), started where the mean offset of the mid-shoulder point and the mean of
//      theta_S - theta vanish (loco::residual_from_root, runtime/root_motion.hpp). B (base_rotation) is the mean
//      pelvis orientation in the moving frame over the first clip's cycle, so residual angles stay near 0;
//   4. cycle closure: a channel's end-of-cycle change d = m(t1) - m(t0) is removed as a linear ramp d (phi - 1/2),
//      so that the encoded cycle is exactly periodic and stays centred on the data. Of d, the whole turns 2 pi k
//      (rotation channels only: a drifting channel, e.g. an Euler channel that turns through +-180 degrees) are
//      stored as the channel's trend per cycle; the remainder (the clip's own non-periodicity) is not stored;
//   5. branches: a joint with three rotation channels about three different axes, R_i(a) R_j(b) R_k(c), is written
//      on one of its two Euler solutions, (a, b, c) or (a + pi, pi - b, c + pi) at every sample of the cycle (the
//      same rotations): the one whose cycle means, halfway blended with the first sample's (each channel mod 2 pi),
//      give the rotation nearer the geodesic halfway rotation between the two. Near the middle angle's +-90 degrees
//      the two writings of nearby rotations sit on either side (a mirrored or re-exported spine at b = 95 degrees
//      where the others have 85, its a and c 180 degrees away), and their linear blend twists the body by degrees
//      that no sample has, so that a blend's shoulders no longer face where its velocities say. Then a rotation
//      channel's mean is moved by a multiple of 2 pi to within pi of the first sample's mean;
//   6. K harmonics per channel with loco::real_dft (signal/dft.hpp), stored as motion_library expects
//      (row 0 = a0/2, rows 2k-1, 2k = a_k, b_k);
//   7. velocities: v, omega, v_lateral as measured; v_forward as measured for a backward cycle, else max(v_forward, 0)
//      (a side step measured at -0.001 m/s is not a backward walk);
//   8. foot contacts of the cycle as phase intervals [start, end) in [0, 1) (end < start wraps through 0; a foot in
//      contact for the whole cycle is [0, 1 - ulp)), in registered phase (below).
// Keytime registration (builder_options::register_events, on by default; motion_library.hpp documents the warp):
//   the cycle's gait events after its left toe-off (phase 0) -- left heel strike, right toe-off, right heel strike,
//   at time phases p_k = (t_k - t0) / T -- are mapped to the fixed registered phases builder_options::event_phases
//   by the monotone piecewise-linear warp u = w(p) through (0, 0), (p_k, r_k), (1, 1). Step 2 then resamples at
//   u_n = n / N instead of p_n = n / N, i.e. at t_n = t0 + T w^-1(n / N), so that every channel (residual included)
//   and the contacts are encoded as functions of u, and the same u is the same gait event in every sample (blends
//   of samples whose events sit at other time phases keep one stance per foot). Each event is taken on the branch
//   nearest its registered phase (a heel strike found just before the cycle end may belong just after its start);
//   of the events found, the largest set that is in the order of the registered phases, min_event_gap apart (and
//   from the cycle ends) and warps no stretch of the cycle by more than max_warp_slope gets knots; the others (the sample's warnings name them) and the events the analysis
//   did not find (a cycle given by time range, e.g. standing) get none; no knot = the identity warp.
//   The moving frame's placement and B use time means over uniform time samples as before.
// Standing (builder_options::derive_standing, on by default): finish() appends a standing sample derived from the
//   slowest forward cycles (offline/standing.hpp) when no sample has all three velocities 0; standing() reports it.
// Each sample's report gives, over the joint rotation channels and the clip's frames inside the cycle, in degrees:
// the RMS and largest difference between the K-harmonic series (plus trend) and the closed cycle (the truncation
// error), and the RMS of what closing the cycle changed (the clip's non-periodicity).
#ifndef LOCO_OFFLINE_LIBRARY_BUILDER_HPP
#define LOCO_OFFLINE_LIBRARY_BUILDER_HPP

#include <loco/core/angle.hpp>
#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/offline/cycle.hpp>
#include <loco/offline/gait.hpp>
#include <loco/offline/standing.hpp>
#include <loco/offline/velocities.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/signal/dft.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace loco::offline {

struct builder_options {
    int harmonics = 8;                // K
    int samples_per_cycle = 0;        // N; 0 = max(64, 4 K + 4)
    bool all_cycles = false;          // one sample per complete cycle of each clip (but the irregular ones, below)
    // With all_cycles, a cycle is dropped (with the reason in warnings()) when its period is more than
    // max_period_deviation off the median period of the clip's complete cycles, or its right toe-off phase is more
    // than max_toe_off_deviation off 0.5. The clip's most regular cycle is always kept.
    double max_period_deviation = 0.2;
    double max_toe_off_deviation = 0.15;
    cycle_choice choice = cycle_choice::most_regular;
    double offset_tolerance = 0.02;   // m, largest offset difference between the clips' skeletons
    // Keytime registration (header comment). event_phases: registered phases of the left heel strike, the right
    // toe-off and the right heel strike (distinct, inside (0, 1), in any order); fixed rather than taken from the
    // library, so that adding a clip changes no other sample. Defaults: where the gait analysis (offline/gait.hpp)
    // finds these events in real walking, rounded (its heel strike, the ankle down at its stance height, comes just
    // after the other foot's toe-off): right heel strike 0.05, right toe-off 0.5, left heel strike 0.55.
    bool register_events = true;
    std::array<double, 3> event_phases{{0.55, 0.5, 0.05}};
    double min_event_gap = 0.02;      // time phase
    // Largest slope of the warp (and of its inverse): events that would stretch or squeeze a stretch of the cycle
    // more get no knot (a strong warp puts kinks into the resampled channels, which K harmonics smear).
    double max_warp_slope = 2.0;
    // A library without a standing sample (all velocities 0) gets one derived from its slowest forward cycles by
    // finish() (offline/standing.hpp), so that a command of 0 stops the walker on both feet.
    bool derive_standing = true;
    standing_options standing;
    std::string description;          // stored in the library
    analysis_options analysis;        // gait / velocity settings (all_cycles, choice and user range are set per clip)
};

// One clip to add. first_time: time of frame 0 (frame_time when a T-pose frame 0 was dropped). When has_cycle, the
// cycle [t0, t1] is used as given (e.g. a standing clip, which has no gait events).
struct builder_clip {
    std::string name;
    const motion_clip* clip = nullptr;  // not owned; must outlive the add() call
    double first_time = 0;
    bool has_cycle = false;
    double t0 = 0, t1 = 0;
};

struct sample_report {
    std::string name;
    cycle_result cycle;
    double fourier_rms_deg = 0;  // joint rotation channels: K-harmonic series vs the closed cycle at the clip's frames
    double fourier_max_deg = 0;
    double closure_rms_deg = 0;  // RMS change made by closing the cycle (the clip's own non-periodicity)
    std::vector<std::string> warnings;
};

template <class Scalar>
class library_builder {
public:
    explicit library_builder(builder_options options = {}) : m_opt(std::move(options)) {}

    // Analyses one clip and appends its sample(s). Returns the reports of the samples added. On an error the
    // builder is left as it was before the call (so that a caller may skip a bad clip and go on).
    result<std::vector<sample_report>> add(const builder_clip& in) {
        const state saved{m_data, m_started, m_reference, m_reference_name, m_base, m_ref_mean, m_warnings};
        auto r = add_clip(in);
        if (!r) {
            m_data = saved.data;
            m_started = saved.started;
            m_reference = saved.reference;
            m_reference_name = saved.reference_name;
            m_base = saved.base;
            m_ref_mean = saved.ref_mean;
            m_warnings = saved.warnings;
        }
        return r;
    }

    // What the builder dropped so far (irregular cycles), one message per cycle naming the clip and the reason.
    const std::vector<std::string>& warnings() const noexcept { return m_warnings; }

    std::size_t sample_count() const noexcept { return m_data.samples.size(); }

    // The standing sample the last finish() derived (offline/standing.hpp), or nothing (the clips had one, the
    // option was off, or it could not be derived).
    const std::optional<standing_report>& standing() const noexcept { return m_standing; }

    // Validates and returns the library (the builder is left empty). With builder_options::derive_standing and no
    // standing sample among the clips', appends the derived one (standing(); when it cannot be derived, warnings()
    // says why and the library has none).
    result<motion_library<Scalar>> finish() {
        if (m_data.samples.empty()) return make_error(error_code::invalid_argument, "library builder: no clip was added");
        m_data.description = m_opt.description;
        m_standing.reset();
        if (m_opt.derive_standing && !has_standing_sample(m_data)) {
            auto st = derive_standing_sample(m_data, m_opt.standing);
            if (st) m_standing = std::move(st).value();
            else m_warnings.push_back("no standing sample: " + st.err().message);
        }
        auto lib = motion_library<Scalar>::create(std::move(m_data));
        m_data = {};
        m_started = false;
        return lib;
    }

private:
    struct state {
        motion_library_data<Scalar> data;
        bool started;
        skeleton reference;
        std::string reference_name;
        Eigen::Quaterniond base;
        std::vector<double> ref_mean;
        std::vector<std::string> warnings;
    };

    result<std::vector<sample_report>> add_clip(const builder_clip& in) {
        if (!in.clip) return make_error(error_code::invalid_argument, "library builder: null clip", in.name);
        const motion_clip& clip = *in.clip;
        if (m_opt.harmonics < 0 || m_opt.harmonics > max_harmonics)
            return make_error(error_code::invalid_argument,
                              "harmonics K must be in [0, " + std::to_string(max_harmonics) + "]", in.name);
        const int N = m_opt.samples_per_cycle > 0 ? m_opt.samples_per_cycle : std::max(64, 4 * m_opt.harmonics + 4);
        if (N < 2 * m_opt.harmonics + 1)
            return make_error(error_code::invalid_argument, "samples per cycle must be at least 2K + 1", in.name);
        if (auto st = check_skeleton(clip.skeleton, in.name); !st) return st.err();
        if (auto mr = find_motion_root(clip.skeleton, in.name); !mr) return mr.err();

        analysis_options ao = m_opt.analysis;
        ao.all_cycles = m_opt.all_cycles;
        ao.choice = m_opt.choice;
        ao.user_range = in.has_cycle;
        ao.t0 = in.t0;
        ao.t1 = in.t1;
        const semantic_map map = auto_semantic_map(clip.skeleton);
        auto tracks = extract_tracks(clip, map, in.first_time, in.name);
        if (!tracks) return tracks.err();
        auto analysis = analyze_tracks(*tracks, in.name, ao);
        if (!analysis) return analysis.err();

        const skeleton& sk = clip.skeleton;
        const std::size_t frames = clip.frame_count(), dofs = clip.dof_count();
        // Unwrapped rotation channels over the whole clip, column-major per DOF.
        std::vector<std::vector<double>> chan(dofs, std::vector<double>(frames));
        for (std::size_t d = 0; d < dofs; ++d)
            for (std::size_t f = 0; f < frames; ++f) chan[d][f] = clip.value(f, static_cast<int>(d));
        std::vector<char> is_rot(dofs, 0);
        for (int j = 0; j < sk.joint_count(); ++j)
            for (int i = 0; i < sk.rotation_count(j); ++i) is_rot[static_cast<std::size_t>(sk.rotation_dof(j, i))] = 1;
        for (std::size_t d = 0; d < dofs; ++d)
            if (is_rot[d]) unwrap(span<double>(chan[d]));

        std::vector<double> periods;
        for (const cycle_result& cr : analysis->cycles) periods.push_back(cr.cycle.period());
        std::sort(periods.begin(), periods.end());
        const double median_period =
            periods.empty() ? 0 : 0.5 * (periods[(periods.size() - 1) / 2] + periods[periods.size() / 2]);
        std::vector<sample_report> reports;
        for (std::size_t ci = 0; ci < analysis->cycles.size(); ++ci) {
            const cycle_result& cr = analysis->cycles[ci];
            if (m_opt.all_cycles && !in.has_cycle && ci != analysis->selected && analysis->cycles.size() > 1) {
                const double dev = cr.cycle.period() / median_period - 1;
                const double rto = cr.cycle.right_toe_off >= 0 ? (cr.cycle.right_toe_off - cr.cycle.t0) / cr.cycle.period() : 0.5;
                char b[200];
                b[0] = 0;
                if (std::abs(dev) > m_opt.max_period_deviation)
                    std::snprintf(b, sizeof b, "period %.3f s is %.0f %% off the clip's median %.3f s", cr.cycle.period(),
                                  100 * std::abs(dev), median_period);
                else if (std::abs(rto - 0.5) > m_opt.max_toe_off_deviation)
                    std::snprintf(b, sizeof b, "right toe-off at phase %.2f (0.5 +- %.2f expected)", rto, m_opt.max_toe_off_deviation);
                if (b[0]) {
                    m_warnings.push_back(in.name + ": cycle " + std::to_string(cr.cycle.index + 1) + " of " +
                                         std::to_string(analysis->cycles.size()) + " [" + fmt3(cr.cycle.t0) + ", " +
                                         fmt3(cr.cycle.t1) + "] s dropped: " + b);
                    continue;
                }
            }
            std::string name = in.name;
            if (analysis->cycles.size() > 1) name += "#" + std::to_string(cr.cycle.index + 1);
            auto rep = add_cycle(name, clip, *tracks, analysis->gait, cr, chan, is_rot, N);
            if (!rep) return rep.err();
            reports.push_back(std::move(*rep));
        }
        return reports;
    }

    status_result check_skeleton(const skeleton& s, const std::string& name) {
        if (!m_started) return {};
        const skeleton& r = m_reference;
        auto mismatch = [&](const std::string& why) {
            return make_error(error_code::mismatch,
                              "skeleton differs from the library's (first clip '" + m_reference_name + "'): " + why, name);
        };
        if (s.joint_count() != r.joint_count())
            return mismatch(std::to_string(s.joint_count()) + " joints, the library has " + std::to_string(r.joint_count()));
        for (int j = 0; j < s.joint_count(); ++j) {
            if (s.name(j) != r.name(j)) return mismatch("joint " + std::to_string(j) + " is '" + s.name(j) + "', not '" + r.name(j) + "'");
            if (s.parent(j) != r.parent(j)) return mismatch("joint '" + s.name(j) + "' has another parent");
            if (s.channel_count(j) != r.channel_count(j)) return mismatch("joint '" + s.name(j) + "' has other channels");
            for (int i = 0; i < s.channel_count(j); ++i)
                if (s.channels(j)[static_cast<std::size_t>(i)] != r.channels(j)[static_cast<std::size_t>(i)])
                    return mismatch("joint '" + s.name(j) + "' has another channel order");
            double worst = 0;
            for (int a = 0; a < 3; ++a)  // components replaced by position channels do not count (Bandai)
                if (s.position_dof(j, a) < 0) worst = std::max(worst, std::abs(s.offset(j)[a] - r.offset(j)[a]));
            if (worst > m_opt.offset_tolerance)
                return mismatch("joint '" + s.name(j) + "' offset differs by more than " +
                                std::to_string(m_opt.offset_tolerance) + " m");
        }
        if ((s.file_to_world() - r.file_to_world()).norm() > 1e-9) return mismatch("another file-to-world rotation");
        return {};
    }

    // The motion root (runtime/motion_library.hpp): the semantic map's pelvis, the joints above it (carriers) and
    // their rest transform.
    struct motion_root_info {
        int pelvis = -1;
        std::vector<int> chain;  // the file's root down to the pelvis (pelvis last)
        std::array<int, 3> position_dofs{}, rotation_dofs{};
        std::vector<int> carrier_dofs;
        std::vector<double> carrier_values;  // rest values: 0 for rotations, the offset component for positions
        Eigen::Matrix3d carrier_rotation = Eigen::Matrix3d::Identity();  // pelvis's parent, file axes
        Eigen::Vector3d carrier_position = Eigen::Vector3d::Zero();
    };
    static result<motion_root_info> find_motion_root(const skeleton& sk, const std::string& name) {
        motion_root_info m;
        const semantic_map map = auto_semantic_map(sk);
        m.pelvis = map.joint(semantic_role::pelvis);
        if (m.pelvis < 0)
            return make_error(error_code::not_found,
                              "no pelvis joint (looked for Hips, pelvis, hip, root; set the semantic map's pelvis role)", name);
        const int root = m.pelvis;
        for (int a = 0; a < 3; ++a) m.position_dofs[static_cast<std::size_t>(a)] = sk.position_dof(root, a);
        if (sk.rotation_count(root) != 3 || m.position_dofs[0] < 0 || m.position_dofs[1] < 0 || m.position_dofs[2] < 0)
            return make_error(error_code::unsupported,
                              "the pelvis joint '" + sk.name(root) + "' needs 3 position and 3 rotation channels", name);
        for (int i = 0; i < 3; ++i) m.rotation_dofs[static_cast<std::size_t>(i)] = sk.rotation_dof(root, i);
        for (int j = root; j >= 0; j = sk.parent(j)) m.chain.insert(m.chain.begin(), j);
        std::vector<double> rest(static_cast<std::size_t>(sk.dof_count()), 0.0);
        for (std::size_t k = 0; k + 1 < m.chain.size(); ++k) {
            const int j = m.chain[k];
            for (int i = 0; i < sk.channel_count(j); ++i) {
                const int d = sk.first_dof(j) + i;
                const channel_type c = sk.channels(j)[static_cast<std::size_t>(i)];
                const double v = is_position(c) ? sk.offset(j)[channel_axis(c)] : 0.0;
                m.carrier_dofs.push_back(d);
                m.carrier_values.push_back(v);
                rest[static_cast<std::size_t>(d)] = v;
            }
        }
        // A joint hanging from a carrier but not from the pelvis would lose its carrier's motion: not supported.
        for (int j = 0; j < sk.joint_count(); ++j) {
            int a = j;
            while (a >= 0 && a != root) a = sk.parent(a);
            const bool under_pelvis = a == root;
            const bool carrier = std::find(m.chain.begin(), m.chain.end(), j) != m.chain.end();
            if (!under_pelvis && !carrier)
                return make_error(error_code::unsupported,
                                  "joint '" + sk.name(j) + "' is neither below the pelvis '" + sk.name(root) +
                                      "' nor above it",
                                  name);
        }
        const span<const double> r(rest);
        for (std::size_t k = 0; k + 1 < m.chain.size(); ++k) {
            const int j = m.chain[k];
            m.carrier_position += m.carrier_rotation * joint_local_translation<double>(sk, j, r);
            m.carrier_rotation = m.carrier_rotation * joint_local_rotation<double>(sk, j, r);
        }
        return m;
    }

    // The Catmull-Rom interpolation of catmull_rom() below as weights w[k] of the samples i - 1 + k (k = 0..3) at
    // position u, with the same end rules (before the first sample and after the last: that sample; in the first and
    // last interval the missing neighbour extrapolated linearly, 2 p1 - p2). Samples outside [0, n) get weight 0.
    static void catmull_rom_weights(std::size_t n, double u, std::size_t& i, std::array<double, 4>& w) {
        w = {{0, 0, 0, 0}};
        if (n == 1 || u <= 0) {
            i = 0;
            w[1] = 1;
            return;
        }
        if (u >= static_cast<double>(n - 1)) {
            i = n - 1;
            w[1] = 1;
            return;
        }
        i = static_cast<std::size_t>(std::floor(u));
        const double t = u - static_cast<double>(i), t2 = t * t, t3 = t2 * t;
        w[0] = 0.5 * (-t + 2 * t2 - t3);
        w[1] = 1 - 2.5 * t2 + 1.5 * t3;
        w[2] = 0.5 * (t + 4 * t2 - 3 * t3);
        w[3] = 0.5 * (-t2 + t3);
        if (i == 0) {  // p0 = 2 p1 - p2
            w[1] += 2 * w[0];
            w[2] -= w[0];
            w[0] = 0;
        }
        if (i + 2 >= n) {  // p3 = 2 p2 - p1
            w[2] += 2 * w[3];
            w[1] -= w[3];
            w[3] = 0;
        }
    }

    static double catmull_rom(const std::vector<double>& v, double u) {
        const std::size_t n = v.size();
        if (n == 1) return v[0];
        if (u <= 0) return v[0];
        if (u >= static_cast<double>(n - 1)) return v[n - 1];
        const std::size_t i = static_cast<std::size_t>(std::floor(u));
        const double t = u - static_cast<double>(i);
        const double p1 = v[i], p2 = v[std::min(i + 1, n - 1)];
        const double p0 = i > 0 ? v[i - 1] : 2 * p1 - p2;
        const double p3 = i + 2 < n ? v[i + 2] : 2 * p2 - p1;
        return p1 + 0.5 * t * (p2 - p0 + t * (2 * p0 - 5 * p1 + 4 * p2 - p3 + t * (3 * (p1 - p2) + p3 - p0)));
    }

    result<sample_report> add_cycle(const std::string& name, const motion_clip& clip, const clip_tracks& tr,
                                    const gait_analysis<double>& gait, const cycle_result& cr,
                                    const std::vector<std::vector<double>>& chan, const std::vector<char>& is_rot, int N) {
        const skeleton& sk = clip.skeleton;
        const std::size_t dofs = clip.dof_count();
        const cycle_velocities<double>& vel = cr.velocities;
        const double t0 = cr.cycle.t0, T = cr.cycle.period();
        auto motion_root = find_motion_root(sk, name);
        if (!motion_root) return motion_root.err();
        const motion_root_info& mr = *motion_root;
        const int root = mr.pelvis;
        const std::array<int, 3>& pos_dofs = mr.position_dofs;
        const std::array<int, 3>& rot_dofs = mr.rotation_dofs;
        const std::size_t Nu = static_cast<std::size_t>(N);

        // Keytime registration: the warp's interior knots (time phase, registered phase).
        std::vector<std::pair<double, double>> knots;
        std::vector<std::string> warp_warnings;
        if (m_opt.register_events) {
            const double ev[3] = {cr.cycle.left_heel_strike, cr.cycle.right_toe_off, cr.cycle.right_heel_strike};
            const char* ev_name[3] = {"left heel strike", "right toe-off", "right heel strike"};
            // Each event on the branch nearest its registered phase (p - round(p - r): a right heel strike found at
            // 0.97 with r = 0.05 is the one of the next cycle, at -0.03, outside); then the largest set of events
            // whose phases increase in the order of their registered phases, min_event_gap apart and from the
            // cycle ends, with every segment's slope in [1 / max_warp_slope, max_warp_slope] (ties: the smallest
            // sum |p - r|). The others get no knot (the warnings name them).
            std::array<double, 3> p{{-1, -1, -1}};
            std::array<std::size_t, 3> order{{0, 1, 2}};
            std::sort(order.begin(), order.end(),
                      [&](std::size_t x, std::size_t y) { return m_opt.event_phases[x] < m_opt.event_phases[y]; });
            for (std::size_t k = 0; k < 3; ++k)
                if (ev[k] >= 0) {
                    const double q = (ev[k] - t0) / T, r = m_opt.event_phases[k];
                    p[k] = q - std::round(q - r);
                }
            unsigned best = 0;
            int best_n = 0;
            double best_cost = 0;
            for (unsigned set = 1; set < 8; ++set) {
                double last_p = 0, last_r = 0, cost = 0;
                int n = 0;
                bool ok = true;
                auto slope_ok = [&](double p1, double r1) {
                    const double sl = (r1 - last_r) / (p1 - last_p);
                    return sl <= m_opt.max_warp_slope && sl * m_opt.max_warp_slope >= 1;
                };
                for (std::size_t k : order) {
                    if (!(set & (1u << k))) continue;
                    const double r = m_opt.event_phases[k];
                    ok = ok && ev[k] >= 0 && p[k] > last_p + m_opt.min_event_gap && p[k] < 1 - m_opt.min_event_gap &&
                         r > last_r && r < 1 && slope_ok(p[k], r);
                    last_p = p[k];
                    last_r = r;
                    cost += std::abs(p[k] - r);
                    ++n;
                }
                ok = ok && slope_ok(1, 1);
                if (ok && (n > best_n || (n == best_n && cost < best_cost))) {
                    best = set;
                    best_n = n;
                    best_cost = cost;
                }
            }
            for (std::size_t k : order) {
                if (best & (1u << k)) knots.emplace_back(p[k], m_opt.event_phases[k]);
                else if (ev[k] >= 0)
                    warp_warnings.push_back(std::string(ev_name[k]) + " at phase " + fmt3((ev[k] - t0) / T) +
                                            " not registered (out of order with the others, too close to a cycle end, or too far from " +
                                            fmt3(m_opt.event_phases[k]) + ")");
            }
        }
        // u = w(p) and p = w^-1(u), piecewise linear through (0, 0), the knots, (1, 1).
        auto warp_map = [&knots](double x, bool inverse) {
            double a0 = 0, b0 = 0;
            for (std::size_t k = 0; k <= knots.size(); ++k) {
                double a1 = 1, b1 = 1;
                if (k < knots.size()) {
                    a1 = inverse ? knots[k].second : knots[k].first;
                    b1 = inverse ? knots[k].first : knots[k].second;
                }
                if (x < a1 || k == knots.size()) return b0 + (x - a0) * (b1 - b0) / (a1 - a0);
                a0 = a1;
                b0 = b1;
            }
            return x;
        };
        // Resampled DOF rows at t_n = t0 + T w^-1(n / N) (uniform in registered phase).
        std::vector<double> times(Nu), uniform_times(Nu);
        std::vector<std::vector<double>> rows(Nu, std::vector<double>(dofs));
        for (std::size_t n = 0; n < Nu; ++n) {
            const double un = static_cast<double>(n) / static_cast<double>(N);
            uniform_times[n] = t0 + T * un;
            times[n] = knots.empty() ? uniform_times[n] : t0 + T * warp_map(un, true);
            const double u = (times[n] - tr.first_time) / tr.frame_time;
            for (std::size_t d = 0; d < dofs; ++d) rows[n][d] = catmull_rom(chan[d], u);
        }
        // Value at the cycle end t1 (for the closure), same interpolation.
        std::vector<double> end_row(dofs);
        {
            const double u = (t0 + T - tr.first_time) / tr.frame_time;
            for (std::size_t d = 0; d < dofs; ++d) end_row[d] = catmull_rom(chan[d], u);
        }

        // Moving frame (eq. 2) with the cycle's velocities, placed on the mid-shoulder point and shoulder heading.
        auto frame_start = [&](const std::vector<double>& ts) {
            std::vector<Eigen::Vector2d> P(ts.size());
            std::vector<double> th(ts.size());
            for (std::size_t n = 0; n < ts.size(); ++n) {
                const Eigen::Vector3d l = track_at(tr.left_shoulder, tr.first_time, tr.frame_time, ts[n]);
                const Eigen::Vector3d r = track_at(tr.right_shoulder, tr.first_time, tr.frame_time, ts[n]);
                P[n] = Eigen::Vector2d(0.5 * (l.x() + r.x()), 0.5 * (l.y() + r.y()));
                th[n] = shoulder_heading<double>(l, r);
            }
            unwrap(span<double>(th));
            double theta0 = 0;
            for (std::size_t n = 0; n < ts.size(); ++n) theta0 += (th[n] - vel.omega * (ts[n] - t0)) / static_cast<double>(ts.size());
            Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
            Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
            for (std::size_t n = 0; n < ts.size(); ++n) {
                const ground_pose<double> g =
                    integrate_ground<double>(ground_pose<double>{0, 0, theta0}, vel.v_forward, vel.omega, vel.v_lateral, ts[n] - t0);
                const double c = std::cos(theta0 + vel.omega * (ts[n] - t0)), s = std::sin(theta0 + vel.omega * (ts[n] - t0));
                Eigen::Matrix2d RT;
                RT << c, s, -s, c;
                M += RT;
                rhs += RT * (P[n] - Eigen::Vector2d(g.x, g.y));
            }
            Eigen::Vector2d xy = Eigen::Vector2d::Zero();
            if (std::abs(M.determinant()) > 1e-9 * static_cast<double>(ts.size() * ts.size())) xy = M.inverse() * rhs;
            return ground_pose<double>{xy.x(), xy.y(), theta0};
        };
        const ground_pose<double> g0 = frame_start(uniform_times);
        auto frame_at_t = [&](double t) {
            ground_pose<double> g = integrate_ground<double>(ground_pose<double>{0, 0, g0.theta}, vel.v_forward, vel.omega,
                                                             vel.v_lateral, t - t0);
            g.x += g0.x;
            g.y += g0.y;
            g.theta = g0.theta + vel.omega * (t - t0);  // unwrapped
            return g;
        };
        const Eigen::Matrix3d F = sk.file_to_world();
        // The pelvis world transform at every frame: forward kinematics through its ancestors (the carriers as
        // recorded). Between frames it is interpolated as a rigid transform, which no rigid motion of the whole clip
        // changes (interpolating its Euler channels would): the position by Catmull-Rom per component, the rotation
        // by Catmull-Rom of the rotation vectors log(R_i^T R_k) of the four frames around t, relative to frame i.
        const std::size_t frames = clip.frame_count();
        std::vector<Eigen::Vector3d> frame_p(frames);
        std::vector<Eigen::Matrix3d> frame_r(frames);
        for (std::size_t f = 0; f < frames; ++f) {
            const span<const double> r = clip.frame(f);
            Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
            Eigen::Vector3d t = Eigen::Vector3d::Zero();
            for (int j : mr.chain) {  // the file's root first, the pelvis last
                t += R * joint_local_translation<double>(sk, j, r);
                R = R * joint_local_rotation<double>(sk, j, r);
            }
            frame_p[f] = F * t;
            frame_r[f] = F * R;
        }
        auto pelvis_at = [&](double t, Eigen::Vector3d& p, Eigen::Quaterniond& q) {
            std::size_t i = 0;
            std::array<double, 4> w{};
            catmull_rom_weights(frames, (t - tr.first_time) / tr.frame_time, i, w);
            // Frames i - 1 .. i + 2 (clamped to the clip; the weights already fold the end extrapolation in).
            p = Eigen::Vector3d::Zero();
            Eigen::Vector3d rv = Eigen::Vector3d::Zero();
            for (std::size_t k = 0; k < 4; ++k) {
                if (w[k] == 0) continue;
                const std::size_t f = std::min(frames - 1, i + k > 0 ? i + k - 1 : 0);
                p += w[k] * frame_p[f];
                const Eigen::AngleAxisd d(frame_r[i].transpose() * frame_r[f]);
                rv += w[k] * d.angle() * d.axis();
            }
            const double a = rv.norm();
            const Eigen::Matrix3d R =
                a > 0 ? Eigen::Matrix3d(frame_r[i] * Eigen::AngleAxisd(a, rv / a).toRotationMatrix()) : frame_r[i];
            q = Eigen::Quaterniond(R);
        };
        if (!m_started) {
            // B = mean pelvis orientation in the moving frame over this (the first) cycle.
            Eigen::Vector4d acc = Eigen::Vector4d::Zero();
            Eigen::Quaterniond first;
            for (std::size_t n = 0; n < Nu; ++n) {
                Eigen::Vector3d p;
                Eigen::Quaterniond q;
                pelvis_at(uniform_times[n], p, q);
                const ground_pose<double> g = frame_at_t(uniform_times[n]);
                Eigen::Quaterniond e = Eigen::Quaterniond(Eigen::AngleAxisd(-g.theta, Eigen::Vector3d::UnitZ())) * q;
                if (n == 0) first = e;
                if (e.coeffs().dot(first.coeffs()) < 0) e.coeffs() *= -1;
                acc += e.coeffs();
            }
            Eigen::Quaterniond b;
            b.coeffs() = acc.normalized();
            m_base = b;
        }
        // Residual rows (6 values per sample) at t_n and at t1.
        auto residual = [&](double t) {
            Eigen::Vector3d p;
            Eigen::Quaterniond q;
            pelvis_at(t, p, q);
            ground_pose<double> g = frame_at_t(t);
            g.theta = wrap_angle(g.theta);
            return residual_from_root<double>(g, p, q, m_base);
        };
        // Columns: 6 residual channels, then every non-root DOF in skeleton order.
        std::vector<int> joint_dofs;
        for (std::size_t d = 0; d < dofs; ++d) {
            const int di = static_cast<int>(d);
            if (std::find(pos_dofs.begin(), pos_dofs.end(), di) != pos_dofs.end()) continue;
            if (std::find(rot_dofs.begin(), rot_dofs.end(), di) != rot_dofs.end()) continue;
            if (std::find(mr.carrier_dofs.begin(), mr.carrier_dofs.end(), di) != mr.carrier_dofs.end()) continue;
            joint_dofs.push_back(di);
        }
        const std::size_t C = root_residual_channels + joint_dofs.size();
        std::vector<std::vector<double>> col(C, std::vector<double>(Nu));
        std::vector<double> col_end(C);
        std::vector<char> col_rot(C, 0);
        for (std::size_t n = 0; n < Nu; ++n) {
            const auto r = residual(times[n]);
            for (std::size_t k = 0; k < 6; ++k) col[k][n] = r[k];
        }
        {
            const auto r = residual(t0 + T);
            for (std::size_t k = 0; k < 6; ++k) col_end[k] = r[k];
        }
        for (std::size_t k = 3; k < 6; ++k) col_rot[k] = 1;
        for (std::size_t j = 0; j < joint_dofs.size(); ++j) {
            const std::size_t d = static_cast<std::size_t>(joint_dofs[j]);
            for (std::size_t n = 0; n < Nu; ++n) col[6 + j][n] = rows[n][d];
            col_end[6 + j] = end_row[d];
            col_rot[6 + j] = is_rot[d];
        }
        // Residual angles: unwrap within the cycle (the end value continues the sequence).
        for (std::size_t k = 3; k < 6; ++k) {
            unwrap(span<double>(col[k]));
            col_end[k] = col[k][Nu - 1] + angle_difference(col_end[k], col[k][Nu - 1]);
        }

        if (!m_started) {
            m_started = true;
            m_reference = sk;
            m_reference_name = name;
            m_data.skeleton = library_skeleton::from(sk);
            m_data.root_joint = root;
            m_data.root_position_dofs = pos_dofs;
            m_data.root_rotation_dofs = rot_dofs;
            m_data.root_rotation_order = sk.rotation_order(root);
            m_data.carrier_dofs = mr.carrier_dofs;
            m_data.carrier_values.clear();
            for (double v : mr.carrier_values) m_data.carrier_values.push_back(static_cast<Scalar>(v));
            const Eigen::Quaterniond cq(mr.carrier_rotation);
            m_data.carrier_rotation = {{static_cast<Scalar>(cq.w()), static_cast<Scalar>(cq.x()), static_cast<Scalar>(cq.y()),
                                        static_cast<Scalar>(cq.z())}};
            for (std::size_t a = 0; a < 3; ++a)
                m_data.carrier_position[a] = static_cast<Scalar>(mr.carrier_position[static_cast<Eigen::Index>(a)]);
            const Eigen::Quaterniond f(F);
            m_data.file_to_world = {{static_cast<Scalar>(f.w()), static_cast<Scalar>(f.x()), static_cast<Scalar>(f.y()),
                                     static_cast<Scalar>(f.z())}};
            m_data.base_rotation = {{static_cast<Scalar>(m_base.w()), static_cast<Scalar>(m_base.x()),
                                     static_cast<Scalar>(m_base.y()), static_cast<Scalar>(m_base.z())}};
            const char* rn[6] = {"residual.forward", "residual.left", "residual.up", "residual.yaw", "residual.pitch", "residual.roll"};
            for (std::size_t k = 0; k < 6; ++k) m_data.channels.push_back({static_cast<channel_kind>(k), -1, rn[k]});
            for (int d : joint_dofs) {
                std::string cname = "dof" + std::to_string(d);
                for (int j = 0; j < sk.joint_count(); ++j)
                    if (d >= sk.first_dof(j) && d < sk.first_dof(j) + sk.channel_count(j))
                        cname = sk.name(j) + "." + to_string(sk.channels(j)[static_cast<std::size_t>(d - sk.first_dof(j))]);
                m_data.channels.push_back({channel_kind::joint, d, cname});
            }
            m_data.harmonics = m_opt.harmonics;
            m_ref_mean.assign(C, 0.0);
        }

        // Euler solution of each joint with three rotation channels (header comment, step 5): the cycle as
        // recorded, or rewritten on the joint's other solution, whichever blends better with the first sample
        // (judged on the cycle means, taken as m_ref_mean is: after the closure ramp is removed). The first sample
        // is the reference for every joint and is kept as recorded. x' = sign x + offset per column.
        const bool first_sample = m_data.samples.empty();
        std::vector<double> sign(C, 1.0), offset(C, 0.0);
        if (!first_sample) {
            std::vector<int> column_of(dofs, -1);
            for (std::size_t j = 0; j < joint_dofs.size(); ++j) column_of[static_cast<std::size_t>(joint_dofs[j])] = static_cast<int>(6 + j);
            for (const auto& ej : euler_joints(sk, column_of)) {
                std::array<double, 3> ref{}, same{}, other{};
                for (std::size_t q = 0; q < 3; ++q) {
                    const std::size_t c = ej.columns[q];
                    const double d = col_end[c] - col[c][0];  // the closure ramp (below), removed from the mean
                    double mean = 0;
                    for (std::size_t n = 0; n < Nu; ++n)
                        mean += (col[c][n] - d * (static_cast<double>(n) / static_cast<double>(N) - 0.5)) /
                                static_cast<double>(Nu);
                    ref[q] = m_ref_mean[c];
                    same[q] = align_branch(mean, ref[q]);
                    other[q] = align_branch(q == 1 ? pi - mean : mean + pi, ref[q]);
                }
                if (!(midpoint_error(ej.order, ref, other) < midpoint_error(ej.order, ref, same))) continue;
                for (std::size_t q = 0; q < 3; ++q) {
                    const std::size_t c = ej.columns[q];
                    sign[c] = q == 1 ? -1.0 : 1.0;
                    offset[c] = pi;
                    for (double& v : col[c]) v = sign[c] * v + offset[c];
                    col_end[c] = sign[c] * col_end[c] + offset[c];
                }
            }
        }

        // Closure, trend, branch alignment, DFT.
        const std::size_t K = static_cast<std::size_t>(m_opt.harmonics), rows_k = 2 * K + 1;
        std::vector<double> trend(C, 0.0), ramp(C, 0.0), shift(C, 0.0);
        std::vector<double> a(K + 1), b(K + 1), coef(rows_k * C);
        for (std::size_t c = 0; c < C; ++c) {
            const double d = col_end[c] - col[c][0];
            if (col_rot[c]) trend[c] = two_pi * std::round(d / two_pi);
            ramp[c] = d;  // the whole change is removed as a ramp; trend (whole turns) is stored
            std::vector<double>& x = col[c];
            for (std::size_t n = 0; n < Nu; ++n) x[n] -= ramp[c] * (static_cast<double>(n) / static_cast<double>(N) - 0.5);
            double mean = 0;
            for (double v : x) mean += v / static_cast<double>(Nu);
            if (col_rot[c]) {
                if (first_sample) m_ref_mean[c] = mean;
                shift[c] = align_branch(mean, m_ref_mean[c]) - mean;
                shift[c] = two_pi * std::round(shift[c] / two_pi);
                for (double& v : x) v += shift[c];
            }
            if (!real_dft<double>(span<const double>(x), K, span<double>(a), span<double>(b)))
                return make_error(error_code::invalid_argument, "DFT failed (K > N/2)", name);
            coef[0 * C + c] = a[0] / 2;
            for (std::size_t k = 1; k <= K; ++k) {
                coef[(2 * k - 1) * C + c] = a[k];
                coef[(2 * k) * C + c] = b[k];
            }
        }

        // Report, over the clip's frames inside the cycle and the joint rotation channels: the Fourier truncation
        // error (series + trend vs the closed cycle) and what closing the cycle changed (the removed ramp).
        sample_report rep;
        rep.name = name;
        rep.cycle = cr;
        rep.warnings = cr.warnings;
        rep.warnings.insert(rep.warnings.end(), warp_warnings.begin(), warp_warnings.end());
        {
            double ss = 0, mx = 0, css = 0;
            std::size_t count = 0;
            std::vector<double> ak(K + 1), bk(K + 1);
            for (std::size_t f = 0; f < tr.frames(); ++f) {
                const double t = tr.time(f);
                if (t < t0 || t >= t0 + T) continue;
                const double ph = knots.empty() ? (t - t0) / T : warp_map((t - t0) / T, false);
                for (std::size_t c = 6; c < C; ++c) {
                    if (!col_rot[c]) continue;
                    ak[0] = 2 * coef[c];
                    bk[0] = 0;
                    for (std::size_t k = 1; k <= K; ++k) {
                        ak[k] = coef[(2 * k - 1) * C + c];
                        bk[k] = coef[(2 * k) * C + c];
                    }
                    const double rec = fourier_value<double>(span<const double>(ak), span<const double>(bk), ph) + trend[c] * ph;
                    const double closing = (ramp[c] - trend[c]) * (ph - 0.5);
                    const double closed = sign[c] * chan[static_cast<std::size_t>(joint_dofs[c - 6])][f] + offset[c] +
                                          shift[c] - closing - trend[c] * 0.5;
                    const double e = rec - closed;
                    ss += e * e;
                    css += closing * closing;
                    mx = std::max(mx, std::abs(e));
                    ++count;
                }
            }
            const double deg = 180 / 3.14159265358979323846;
            rep.fourier_rms_deg = count ? std::sqrt(ss / static_cast<double>(count)) * deg : 0;
            rep.fourier_max_deg = mx * deg;
            rep.closure_rms_deg = count ? std::sqrt(css / static_cast<double>(count)) * deg : 0;
        }

        sample_info<Scalar> si;
        si.name = name;
        si.v = static_cast<Scalar>(vel.v);
        si.omega = static_cast<Scalar>(vel.omega);
        si.v_lateral = static_cast<Scalar>(vel.v_lateral);
        // A cycle not flagged backward (v_forward >= -backward_min_speed, e.g. a side step measured at -0.001 m/s)
        // is stored with v_forward >= 0, so that it fits a (v, omega, v_lateral) control space.
        si.v_forward = static_cast<Scalar>(vel.backward ? vel.v_forward : std::max(vel.v_forward, 0.0));
        si.backward = si.v_forward < 0;
        si.period = static_cast<Scalar>(T);
        const foot_events<double>* feet[2] = {&gait.left, &gait.right};
        for (std::size_t f = 0; f < 2; ++f) {
            auto iv = contact_phases(*feet[f], t0, t0 + T);
            if (!knots.empty())
                for (auto& e : iv) e = {warp_map(e.first, false), warp_map(e.second, false)};
            si.contacts[f] = to_phase_intervals(std::move(iv));
        }
        for (const auto& k : knots) si.warp.push_back({static_cast<Scalar>(k.first), static_cast<Scalar>(k.second)});
        m_data.samples.push_back(std::move(si));
        for (double x : coef) m_data.coefficients.push_back(static_cast<Scalar>(x));
        for (double x : trend) m_data.trends.push_back(static_cast<Scalar>(x));
        return rep;
    }

    // Clipped [s, e] phases in [0, 1] -> motion_library's [start, end) in [0, 1), merging the interval that runs into
    // the cycle end with the one starting at 0 (a wrapping interval).
    static std::vector<phase_interval<Scalar>> to_phase_intervals(std::vector<std::pair<double, double>> iv) {
        std::vector<phase_interval<Scalar>> out;
        const double eps = 1e-9;
        const Scalar almost_one = std::nextafter(Scalar(1), Scalar(0));
        std::sort(iv.begin(), iv.end());
        if (iv.size() == 1 && iv[0].first <= eps && iv[0].second >= 1 - eps) {
            out.push_back({Scalar(0), almost_one});
            return out;
        }
        bool wrap = iv.size() >= 2 && iv.front().first <= eps && iv.back().second >= 1 - eps;
        for (std::size_t i = 0; i < iv.size(); ++i) {
            if (wrap && (i == 0 || i + 1 == iv.size())) continue;
            const double s = iv[i].first, e = iv[i].second;
            out.push_back({static_cast<Scalar>(s), e >= 1 - eps ? Scalar(0) : static_cast<Scalar>(e)});
        }
        if (wrap) out.push_back({static_cast<Scalar>(iv.back().first), static_cast<Scalar>(iv.front().second)});
        for (auto& p : out) {
            if (!(p.start < Scalar(1))) p.start = almost_one;
            if (!(p.end < Scalar(1))) p.end = almost_one;
        }
        return out;
    }

    static std::string fmt3(double x) {
        char b[32];
        std::snprintf(b, sizeof b, "%.3f", x);
        return b;
    }

    // A joint with exactly three rotation channels about three different axes (a Tait-Bryan order): their library
    // columns (in the joint's channel order) and the order. Its rotation R_i(a) R_j(b) R_k(c) is also
    // R_i(a + pi) R_j(pi - b) R_k(c + pi), its other Euler solution.
    struct euler_joint {
        std::array<std::size_t, 3> columns{};
        std::string order;
    };

    // The joints above (column_of: skeleton DOF -> library column, -1 for none; joints with a rotation channel
    // that is not a column are left out).
    static std::vector<euler_joint> euler_joints(const skeleton& sk, const std::vector<int>& column_of) {
        std::vector<euler_joint> out;
        for (int j = 0; j < sk.joint_count(); ++j) {
            const auto ch = sk.channels(j);
            euler_joint e;
            int n = 0, axes = 0;
            bool ok = true;
            for (std::size_t k = 0; k < ch.size() && ok; ++k) {
                if (!is_rotation(ch[k])) continue;
                const int c = column_of[static_cast<std::size_t>(sk.first_dof(j)) + k];
                ok = n < 3 && c >= 0;
                if (ok) e.columns[static_cast<std::size_t>(n++)] = static_cast<std::size_t>(c);
                axes |= 1 << channel_axis(ch[k]);
            }
            if (!ok || n != 3 || axes != 7) continue;
            e.order = sk.rotation_order(j);
            out.push_back(std::move(e));
        }
        return out;
    }

    // How far the halfway point of the linear blend of two Euler triplets (radians, rotation order `order`) is from
    // the halfway point of the rotation between them (the geodesic), in radians: 0 for triplets that differ about
    // one axis, large for two writings of nearby rotations on the two sides of the middle angle's +-90 degrees.
    static double midpoint_error(const std::string& order, const std::array<double, 3>& x, const std::array<double, 3>& y) {
        const std::array<double, 3> m{{(x[0] + y[0]) / 2, (x[1] + y[1]) / 2, (x[2] + y[2]) / 2}};
        const Eigen::Quaterniond qx = euler_ordered<double>(order.c_str(), x);
        const Eigen::Quaterniond qy = euler_ordered<double>(order.c_str(), y);
        const Eigen::Quaterniond half = qx.slerp(0.5, qy);
        return half.angularDistance(euler_ordered<double>(order.c_str(), m));
    }

    static constexpr double pi = 3.14159265358979323846264338327950288;
    static constexpr double two_pi = 6.28318530717958647692528676655900577;
    builder_options m_opt;
    std::vector<std::string> m_warnings;
    motion_library_data<Scalar> m_data;
    bool m_started = false;
    skeleton m_reference;
    std::string m_reference_name;
    Eigen::Quaterniond m_base = Eigen::Quaterniond::Identity();
    std::vector<double> m_ref_mean;
    std::optional<standing_report> m_standing;
};

// Convenience: builds a library from clips in one call, with an optional progress callback (done, total, name).
template <class Scalar>
result<motion_library<Scalar>> build_library(const std::vector<builder_clip>& clips, const builder_options& options = {},
                                             std::vector<sample_report>* reports = nullptr,
                                             const std::function<void(std::size_t, std::size_t, const std::string&)>& progress = {}) {
    library_builder<Scalar> b(options);
    for (std::size_t i = 0; i < clips.size(); ++i) {
        if (progress) progress(i, clips.size(), clips[i].name);
        auto r = b.add(clips[i]);
        if (!r) return r.err();
        if (reports) reports->insert(reports->end(), r->begin(), r->end());
    }
    if (progress) progress(clips.size(), clips.size(), {});
    return b.finish();
}

}  // namespace loco::offline

#endif
