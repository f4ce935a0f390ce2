// loco::motion_library<Scalar>: the immutable result of the offline pipeline (issue 5), laid out for the per-frame
// kernel of the controller (DESIGN.md §3-4). Built once (offline, may allocate), then only read: any number of threads
// may share one library; it never changes after motion_library::create().
//
// HOW TO FILL IT (for the library builder, io/library_io and tests)
// ----------------------------------------------------------------
// Fill a motion_library_data<Scalar> (plain aggregate, every member documented below) and call
// motion_library<Scalar>::create(std::move(data)); it runs validate() and derives the padded runtime tables.
// io/library_io saves motion_library::data() and loads by filling a data object and calling create() again, so a
// save -> load round trip is bit-identical as long as the data members are.
//
// Channels (the columns of every table), in this exact order:
//   columns 0..5  the ROOT RESIDUAL (DESIGN.md §3), channel_kind residual_forward .. residual_roll;
//   columns 6..   the skeleton's remaining degrees of freedom (every DOF of the skeleton's frame row EXCEPT the six
//                 pelvis DOFs listed in root_position_dofs / root_rotation_dofs and the carrier_dofs), in skeleton
//                 order, channel_kind
//                 joint, skeleton_dof = the DOF's column in the skeleton's (frame, DOF) row. Rotations in radians,
//                 positions in metres in FILE axes (the skeleton's convention).
//
// Motion root = the PELVIS (the semantic map's, skeleton/semantic.hpp), whatever sits above it in the file. The joints
//   above it (carriers: an engine's `root` bone, Bandai's `joint_Root`) are not blended: their DOFs (carrier_dofs)
//   are not library columns, and the runtime writes carrier_values into them (their rest values: 0 for a rotation
//   channel, the offset component for a position channel). carrier_rotation / carrier_position is the transform of
//   the pelvis's parent in FILE axes with the carriers at those values (the product of the carriers' local
//   transforms; identity when the pelvis is the file's root), so that the pelvis world transform is
//     W_pelvis = [file_to_world | 0] * [carrier_rotation | carrier_position] * L_pelvis,
//   L_pelvis the pelvis's local transform from its own 6 channels (root_position_dofs, root_rotation_dofs).
//   Offline, the carriers' channels as recorded (constant, or a ground projection that follows the walker) enter
//   W_pelvis through forward kinematics; the residual below is taken from W_pelvis.
//
// Root residual: the pelvis motion in the moving frame of eq. (2). For each sample let
//   (x(t), y(t), theta(t)) be eq. (2) integrated with the sample's own constant (v_forward, omega, v_lateral) over
//   t in [0, T), started at the pose (x0, y0, theta0) that makes the cycle means of the mid-shoulder point's offset
//   from the frame (forward and left) and of the shoulder heading theta_S(t) - theta(t) zero. (The frame then follows
//   the mid-shoulder point P and the shoulder heading, in which the velocities are measured.) Then, with
//   Rz(a) the rotation by a about world z, p_w the pelvis world position and R_w its world orientation
//   (W_pelvis above; R_file the product of the pelvis's rotation channels in their file order):
//     [forward, left, up] = Rz(theta)^T * (p_w - [x, y, 0])                      (metres; up = pelvis height)
//     E(yaw, pitch, roll) = Rz(theta)^T * R_w * B^T,  E = Rz(yaw) * Ry(pitch) * Rx(roll)  (radians, moving axes
//                                                      x forward, y left, z up)
//   where B = base_rotation, the constant world orientation of the pelvis when the walker faces +x with a zero
//   residual (typically file_to_world times the yaw about the up axis that turns the rest pose to face +x).
//   At runtime (runtime/root_motion.hpp, compose_root): p_w = [x, y, 0] + Rz(theta) * [forward, left, up],
//   R_w = Rz(theta) * E(yaw, pitch, roll) * B, with (x, y, theta) integrated from the commanded input. Use
//   loco::residual_from_root() from runtime/root_motion.hpp to compute the six values from p_w and R_w offline.
//
// Keytime registration (time warp): every series below is a function of the REGISTERED phase u, not of the time
//   phase phi = t / T in [0, 1) (t = 0 at the sample's left toe-off). Per sample, u = warp(phi) is the monotone
//   piecewise-linear map through (0, 0), the interior knots sample_info::warp (phi_k, u_k), strictly increasing in
//   both, inside (0, 1), at most max_warp_knots), and (1, 1). The builder puts the knots at the sample's gait events
//   (left heel strike, right toe-off, right heel strike) and maps them to common registered phases, so that the same
//   u is the same moment of the gait in every sample. No knots = the identity (u = phi), e.g. a standing cycle.
//   At runtime (controller.hpp) the time phase advances by dt / T_d as before, the registered phase is
//   u = sum_i w_i warp_i(phi) (a convex combination of increasing maps with the same end points: increasing, 0 at 0,
//   1 at 1), and pose and contacts are evaluated at u. A library whose warps are all the identity plays exactly as
//   one without registration (registered() is false; u = phi bit for bit).
// Fourier coefficients (DESIGN.md §3): m(u) = a0/2 + sum_k a_k cos(2 pi k u) + b_k sin(2 pi k u) +
//   trend * u, u the registered phase above (= phi for the identity warp). Stored as
//     coefficients[(sample * rows + row) * channel_count + channel],  rows = 2K + 1,
//     row 0 = a0 / 2 (ALREADY HALVED), row 2k - 1 = a_k, row 2k = b_k (k = 1..K).
//   trends[sample * channel_count + channel] = the linear drift of that channel over ONE cycle (value at phi = 1
//   minus value at phi = 0, before the periodic part was fitted), 0 for periodic channels. The residual channels are
//   periodic by construction (trend 0 or near it). The runtime accumulates sum_i w_i trend_i * du (du the step's
//   advance of the registered phase under the step's blend, counting whole cycles) so that a drifting channel stays
//   continuous across cycle wraps.
//
// Foot contacts: per sample and foot (0 = left, 1 = right) the stance intervals as REGISTERED phases [start, end),
//   start and end in [0, 1); end < start means the interval wraps through u = 0 (e.g. [0.8, 0.3)).
#ifndef LOCO_RUNTIME_MOTION_LIBRARY_HPP
#define LOCO_RUNTIME_MOTION_LIBRARY_HPP

#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace loco {

// Kind of a library column (see the header comment for the fixed order).
enum class channel_kind : std::uint8_t {
    residual_forward = 0,  // metres, along the moving frame's heading
    residual_left = 1,     // metres, to the moving frame's left
    residual_up = 2,       // metres, pelvis height above the ground
    residual_yaw = 3,      // radians, about z of the moving frame
    residual_pitch = 4,    // radians, about y (left) after yaw
    residual_roll = 5,     // radians, about x (forward) after yaw and pitch
    joint = 6,             // one skeleton DOF (rotation in radians or position in metres, file axes)
};

constexpr std::size_t root_residual_channels = 6;
// The largest K the runtime evaluates (its basis lives on the stack); validate() rejects more.
constexpr int max_harmonics = 64;

struct channel_info {
    channel_kind kind = channel_kind::joint;
    int skeleton_dof = -1;  // column in the skeleton's frame row for joint channels; -1 for residual channels
    std::string name;       // for messages and files, e.g. "LeftUpLeg.Xrotation", "residual.forward"
};

// Stance interval [start, end) in phase units; wraps through 0 when end < start.
template <class Scalar>
struct phase_interval {
    Scalar start = 0;
    Scalar end = 0;
    // True when phase phi (in [0, 1)) is inside the interval.
    bool contains(Scalar phi) const noexcept { return start <= end ? (phi >= start && phi < end) : (phi >= start || phi < end); }
};

// Interior knot of a sample's time warp (header comment): time phase `time` maps to registered phase `registered`.
template <class Scalar>
struct warp_knot {
    Scalar time = 0;        // phi_k in (0, 1)
    Scalar registered = 0;  // u_k in (0, 1)
};
// Most interior knots one sample's warp may have (the builder uses 3: one per gait event after the left toe-off).
constexpr std::size_t max_warp_knots = 4;

// One sample of the library = one gait cycle of one clip, with the velocities of DESIGN.md §3.
template <class Scalar>
struct sample_info {
    std::string name;      // clip name (and cycle index when several cycles of a clip are kept)
    Scalar v = 0;          // tangential speed v_hat >= 0, m/s
    Scalar omega = 0;      // angular velocity, rad/s, > 0 turns left
    Scalar v_lateral = 0;  // lateral velocity, m/s, > 0 moves left
    Scalar v_forward = 0;  // signed forward velocity, m/s, < 0 walking backwards
    bool backward = false; // v_forward < 0
    Scalar period = 1;     // T, seconds, > 0
    std::array<std::vector<phase_interval<Scalar>>, 2> contacts;  // [0] left foot, [1] right foot (registered phase)
    std::vector<warp_knot<Scalar>> warp;  // interior knots of the time warp (header comment); empty = identity
};

// The library's skeleton. joint_names, parents and dof_count are what the runtime needs; `hierarchy` is the full
// loco::skeleton (offsets, channels, end sites, file_to_world, unit_scale) that writers need to produce BVH files.
// Fill it with library_skeleton::from(skel). (io/library_io is asked to save the hierarchy; a library without one
// still plays, but cannot be written as BVH: hierarchy.joint_count() == 0.) validate() checks that both parts agree.
struct library_skeleton {
    std::vector<std::string> joint_names;  // skeleton order
    std::vector<int> parents;              // -1 for the root
    std::size_t dof_count = 0;             // width of one frame row (all channels of all joints)
    skeleton hierarchy;                    // empty (0 joints) when unknown

    static library_skeleton from(const skeleton& s) {
        library_skeleton l;
        for (int j = 0; j < s.joint_count(); ++j) {
            l.joint_names.push_back(s.name(j));
            l.parents.push_back(s.parent(j));
        }
        l.dof_count = static_cast<std::size_t>(s.dof_count());
        l.hierarchy = s;
        return l;
    }
};

template <class Scalar>
struct motion_library_data {
    library_skeleton skeleton;
    // The motion root (the pelvis, see the header comment): its joint index, and the skeleton DOF columns of its
    // position (x, y, z channels, metres, in its parent's axes) and rotation channels (in the order they appear in
    // the file; rotation_order names their axes, e.g. "ZXY": R_file = Rz * Rx * Ry).
    int root_joint = 0;
    std::array<int, 3> root_position_dofs{{0, 1, 2}};
    std::array<int, 3> root_rotation_dofs{{3, 4, 5}};
    std::string root_rotation_order = "ZXY";
    // Joints above the pelvis (header comment): their DOFs (skeleton order), the value written into each, and the
    // fixed transform of the pelvis's parent in file axes (quaternion (w, x, y, z); metres).
    std::vector<int> carrier_dofs;
    std::vector<Scalar> carrier_values;
    std::array<Scalar, 4> carrier_rotation{{1, 0, 0, 0}};
    std::array<Scalar, 3> carrier_position{{0, 0, 0}};
    // file_to_world (proper rotation) as quaternion (w, x, y, z) (= skeleton.hierarchy.file_to_world() when there is
    // a hierarchy); the runtime maps world root motion back to file axes with it.
    std::array<Scalar, 4> file_to_world{{1, 0, 0, 0}};
    std::array<Scalar, 4> base_rotation{{1, 0, 0, 0}};  // B of the header comment, quaternion (w, x, y, z)
    std::vector<channel_info> channels;                 // columns, see the header comment
    int harmonics = 8;                                  // K
    std::vector<sample_info<Scalar>> samples;
    std::vector<Scalar> coefficients;  // sample_count * (2K+1) * channel_count
    std::vector<Scalar> trends;        // sample_count * channel_count
    std::string description;           // e.g. "synthetic walker (procedural, not motion capture), 68 clips"
};

template <class Scalar>
class motion_library {
public:
    using scalar = Scalar;
    // Column count of the runtime tables is padded to a multiple of this (8 floats = one AVX register).
    static constexpr std::size_t k_lane = 8;

    motion_library() = default;

    // Validates and builds the runtime tables. Offline: allocates.
    static result<motion_library> create(motion_library_data<Scalar> data) {
        status_result ok = validate(data);
        if (!ok) return ok.err();
        motion_library lib;
        lib.m_data = std::move(data);
        lib.derive();
        return lib;
    }

    // Checks every size and range of `d`; the message names the first problem found.
    static status_result validate(const motion_library_data<Scalar>& d) {
        auto bad = [](const std::string& m) { return make_error(error_code::invalid_argument, "motion library: " + m); };
        const std::size_t c = d.channels.size();
        if (d.harmonics < 0 || d.harmonics > max_harmonics)
            return bad("harmonics K must be in [0, " + std::to_string(max_harmonics) + "], got " + std::to_string(d.harmonics));
        if (d.samples.empty()) return bad("no samples");
        if (c < root_residual_channels) return bad("fewer than the 6 root residual channels");
        for (std::size_t j = 0; j < root_residual_channels; ++j)
            if (d.channels[j].kind != static_cast<channel_kind>(j))
                return bad("channel " + std::to_string(j) + " must be the residual channel of kind " + std::to_string(j));
        const std::size_t dofs = d.skeleton.dof_count;
        if (d.skeleton.parents.size() != d.skeleton.joint_names.size()) return bad("skeleton: parents and joint_names differ in size");
        if (const loco::skeleton& h = d.skeleton.hierarchy; h.joint_count() > 0) {
            if (static_cast<std::size_t>(h.joint_count()) != d.skeleton.joint_names.size() ||
                static_cast<std::size_t>(h.dof_count()) != dofs)
                return bad("skeleton: hierarchy disagrees with joint_names / dof_count");
            for (int j = 0; j < h.joint_count(); ++j)
                if (h.name(j) != d.skeleton.joint_names[static_cast<std::size_t>(j)] ||
                    h.parent(j) != d.skeleton.parents[static_cast<std::size_t>(j)])
                    return bad("skeleton: hierarchy joint " + std::to_string(j) + " disagrees with joint_names / parents");
        }
        std::vector<char> used(dofs, 0);
        auto mark = [&](int dof, const char* what) -> std::string {
            if (dof < 0 || static_cast<std::size_t>(dof) >= dofs)
                return std::string(what) + " DOF " + std::to_string(dof) + " outside the skeleton's " + std::to_string(dofs);
            if (used[static_cast<std::size_t>(dof)]) return std::string(what) + " DOF " + std::to_string(dof) + " used twice";
            used[static_cast<std::size_t>(dof)] = 1;
            return {};
        };
        for (int k : d.root_position_dofs)
            if (auto m = mark(k, "root position"); !m.empty()) return bad(m);
        for (int k : d.root_rotation_dofs)
            if (auto m = mark(k, "root rotation"); !m.empty()) return bad(m);
        if (d.carrier_values.size() != d.carrier_dofs.size()) return bad("carrier_values and carrier_dofs differ in size");
        for (int k : d.carrier_dofs)
            if (auto m = mark(k, "carrier"); !m.empty()) return bad(m);
        for (Scalar x : d.carrier_values)
            if (!std::isfinite(x)) return bad("non-finite carrier value");
        for (Scalar x : d.carrier_position)
            if (!std::isfinite(x)) return bad("non-finite carrier position");
        if (d.root_joint < 0 || static_cast<std::size_t>(d.root_joint) >= d.skeleton.joint_names.size())
            return bad("root_joint " + std::to_string(d.root_joint) + " is not a joint of the skeleton");
        if (const loco::skeleton& h = d.skeleton.hierarchy; h.joint_count() > 0) {
            for (int a = 0; a < 3; ++a)
                if (h.position_dof(d.root_joint, a) != d.root_position_dofs[static_cast<std::size_t>(a)] ||
                    (h.rotation_count(d.root_joint) == 3 &&
                     h.rotation_dof(d.root_joint, a) != d.root_rotation_dofs[static_cast<std::size_t>(a)]))
                    return bad("root DOFs are not the channels of the root joint '" + h.name(d.root_joint) + "'");
            if (h.rotation_count(d.root_joint) != 3 || h.rotation_order(d.root_joint) != d.root_rotation_order)
                return bad("root_rotation_order disagrees with the root joint '" + h.name(d.root_joint) + "'");
        }
        if (d.root_rotation_order.size() != 3) return bad("root_rotation_order must name 3 axes");
        for (char a : d.root_rotation_order)
            if (a != 'X' && a != 'Y' && a != 'Z') return bad("root_rotation_order must use X, Y, Z");
        for (std::size_t j = root_residual_channels; j < c; ++j) {
            if (d.channels[j].kind != channel_kind::joint) return bad("channel " + std::to_string(j) + " must be a joint channel");
            if (auto m = mark(d.channels[j].skeleton_dof, ("channel " + std::to_string(j)).c_str()); !m.empty()) return bad(m);
        }
        const std::size_t covered = c - root_residual_channels + 6 + d.carrier_dofs.size();
        if (covered != dofs)
            return bad("the joint channels, the 6 root DOFs and the carrier DOFs must cover the skeleton's " +
                       std::to_string(dofs) + " DOFs, got " + std::to_string(covered));
        const std::size_t s = d.samples.size(), rows = 2 * static_cast<std::size_t>(d.harmonics) + 1;
        if (d.coefficients.size() != s * rows * c)
            return bad("coefficients has " + std::to_string(d.coefficients.size()) + " values, expected samples*(2K+1)*channels = " +
                       std::to_string(s * rows * c));
        if (d.trends.size() != s * c)
            return bad("trends has " + std::to_string(d.trends.size()) + " values, expected samples*channels = " + std::to_string(s * c));
        for (Scalar x : d.coefficients)
            if (!std::isfinite(x)) return bad("non-finite coefficient");
        for (Scalar x : d.trends)
            if (!std::isfinite(x)) return bad("non-finite trend");
        for (std::size_t i = 0; i < s; ++i) {
            const auto& sm = d.samples[i];
            const std::string who = "sample " + std::to_string(i) + " '" + sm.name + "': ";
            if (!(sm.period > 0) || !std::isfinite(sm.period)) return bad(who + "period must be finite and > 0");
            if (!std::isfinite(sm.v) || !std::isfinite(sm.omega) || !std::isfinite(sm.v_lateral) || !std::isfinite(sm.v_forward))
                return bad(who + "non-finite velocity");
            if (sm.v < 0) return bad(who + "v must be >= 0");
            if (sm.backward != (sm.v_forward < 0)) return bad(who + "backward flag disagrees with the sign of v_forward");
            for (const auto& foot : sm.contacts)
                for (const auto& iv : foot)
                    if (!(iv.start >= 0 && iv.start < 1 && iv.end >= 0 && iv.end < 1))
                        return bad(who + "contact phases must be in [0, 1)");
            if (sm.warp.size() > max_warp_knots)
                return bad(who + "more than " + std::to_string(max_warp_knots) + " warp knots");
            Scalar pt = 0, pu = 0;
            for (const auto& k : sm.warp) {
                if (!(k.time > pt && k.time < 1 && k.registered > pu && k.registered < 1))
                    return bad(who + "warp knots must be strictly increasing inside (0, 1) in both phases");
                pt = k.time;
                pu = k.registered;
            }
        }
        Scalar n2 = 0;
        for (Scalar q : d.base_rotation) n2 += q * q;
        if (!(std::abs(n2 - 1) < Scalar(1e-3))) return bad("base_rotation is not a unit quaternion");
        n2 = 0;
        for (Scalar q : d.file_to_world) n2 += q * q;
        if (!(std::abs(n2 - 1) < Scalar(1e-3))) return bad("file_to_world is not a unit quaternion");
        n2 = 0;
        for (Scalar q : d.carrier_rotation) n2 += q * q;
        if (!(std::abs(n2 - 1) < Scalar(1e-3))) return bad("carrier_rotation is not a unit quaternion");
        return {};
    }
    status_result validate() const { return validate(m_data); }

    const motion_library_data<Scalar>& data() const noexcept { return m_data; }
    const library_skeleton& skeleton() const noexcept { return m_data.skeleton; }

    std::size_t sample_count() const noexcept { return m_data.samples.size(); }
    std::size_t channel_count() const noexcept { return m_data.channels.size(); }  // residual + joint channels
    std::size_t dof_count() const noexcept { return m_data.skeleton.dof_count; }   // skeleton frame row width
    int harmonics() const noexcept { return m_data.harmonics; }
    std::size_t rows() const noexcept { return 2 * static_cast<std::size_t>(m_data.harmonics) + 1; }
    // Padded column count of the runtime tables (>= channel_count, multiple of k_lane).
    std::size_t stride() const noexcept { return m_stride; }
    const sample_info<Scalar>& sample(std::size_t i) const noexcept { return m_data.samples[i]; }
    const channel_info& channel(std::size_t j) const noexcept { return m_data.channels[j]; }

    // Runtime table of one sample: rows() x stride() scalars, row-major, padding columns zero, 64-byte aligned rows
    // are not guaranteed (std::vector storage); contiguous over channels so the kernel's inner loop vectorises.
    const Scalar* coefficients(std::size_t sample) const noexcept { return m_table.data() + sample * rows() * m_stride; }
    // Trend per cycle of one sample, stride() scalars (padding zero).
    const Scalar* trends(std::size_t sample) const noexcept { return m_trend_table.data() + sample * m_stride; }
    // Periods T_i (s), contiguous.
    span<const Scalar> periods() const noexcept { return span<const Scalar>(m_periods.data(), m_periods.size()); }
    // Channels with a non-zero trend in at least one sample (usually empty).
    span<const int> drifting_channels() const noexcept { return span<const int>(m_drifting.data(), m_drifting.size()); }
    // For each joint column j >= 6, the skeleton DOF it fills (index j - 6).
    span<const int> joint_dof_map() const noexcept { return span<const int>(m_dof_map.data(), m_dof_map.size()); }
    // Whether some sample has a non-identity time warp (header comment). False: the runtime takes u = phi.
    bool registered() const noexcept { return m_registered; }
    // Registered phase u = warp(phi) of one sample, phi in [0, 1): the segment found by a scan over at most
    // max_warp_knots + 1 segments, then one multiply-add. noexcept, no allocation.
    Scalar warp(std::size_t sample, Scalar phi) const noexcept {
        const std::size_t base = sample * k_warp_row;
        const std::size_t n = m_warp_count[sample];
        const Scalar* t = m_warp_time.data() + base;
        std::size_t k = 0;
        while (k < n && phi >= t[k + 1]) ++k;
        return m_warp_registered[base + k] + (phi - t[k]) * m_warp_slope[base + k];
    }

    // Largest |value| a channel reaches in any sample (sum of |coefficients|): a bound used by tests and checks.
    Scalar channel_bound(std::size_t sample, std::size_t channel) const noexcept {
        Scalar b = 0;
        for (std::size_t r = 0; r < rows(); ++r) b += std::abs(coefficients(sample)[r * m_stride + channel]);
        return b;
    }

private:
    void derive() {
        const std::size_t c = channel_count(), s = sample_count(), r = rows();
        m_stride = (c + k_lane - 1) / k_lane * k_lane;
        m_table.assign(s * r * m_stride, Scalar(0));
        m_trend_table.assign(s * m_stride, Scalar(0));
        m_periods.resize(s);
        for (std::size_t i = 0; i < s; ++i) {
            m_periods[i] = m_data.samples[i].period;
            for (std::size_t row = 0; row < r; ++row)
                for (std::size_t j = 0; j < c; ++j)
                    m_table[(i * r + row) * m_stride + j] = m_data.coefficients[(i * r + row) * c + j];
            for (std::size_t j = 0; j < c; ++j) m_trend_table[i * m_stride + j] = m_data.trends[i * c + j];
        }
        m_drifting.clear();
        for (std::size_t j = 0; j < c; ++j) {
            bool drift = false;
            for (std::size_t i = 0; i < s; ++i) drift = drift || m_data.trends[i * c + j] != Scalar(0);
            if (drift) m_drifting.push_back(static_cast<int>(j));
        }
        m_dof_map.clear();
        for (std::size_t j = root_residual_channels; j < c; ++j) m_dof_map.push_back(m_data.channels[j].skeleton_dof);
        // Warp tables: per sample k_warp_row knots (0, 0), the interior knots, (1, 1), padding; slope of each segment.
        m_registered = false;
        m_warp_count.assign(s, 0);
        m_warp_time.assign(s * k_warp_row, Scalar(1));
        m_warp_registered.assign(s * k_warp_row, Scalar(1));
        m_warp_slope.assign(s * k_warp_row, Scalar(1));
        for (std::size_t i = 0; i < s; ++i) {
            const auto& w = m_data.samples[i].warp;
            const std::size_t base = i * k_warp_row;
            m_warp_count[i] = w.size();
            m_registered = m_registered || !w.empty();
            m_warp_time[base] = Scalar(0);
            m_warp_registered[base] = Scalar(0);
            for (std::size_t k = 0; k < w.size(); ++k) {
                m_warp_time[base + 1 + k] = w[k].time;
                m_warp_registered[base + 1 + k] = w[k].registered;
            }
            for (std::size_t k = 0; k <= w.size(); ++k)
                m_warp_slope[base + k] = (m_warp_registered[base + k + 1] - m_warp_registered[base + k]) /
                                         (m_warp_time[base + k + 1] - m_warp_time[base + k]);
        }
    }

    static constexpr std::size_t k_warp_row = max_warp_knots + 2;

    motion_library_data<Scalar> m_data;
    std::size_t m_stride = 0;
    std::vector<Scalar> m_table;        // [sample][row][stride]
    std::vector<Scalar> m_trend_table;  // [sample][stride]
    std::vector<Scalar> m_periods;
    std::vector<int> m_drifting;
    std::vector<int> m_dof_map;
    bool m_registered = false;
    std::vector<std::size_t> m_warp_count;     // interior knots per sample
    std::vector<Scalar> m_warp_time;           // [sample][k_warp_row] knot time phases
    std::vector<Scalar> m_warp_registered;     // [sample][k_warp_row] knot registered phases
    std::vector<Scalar> m_warp_slope;          // [sample][k_warp_row] slope of the segment starting at each knot
};

}  // namespace loco

#endif
