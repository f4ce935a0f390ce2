// Foot lock: removes the stance foot slide of blended locomotion with two-bone IK. A self-contained job in the ozz
// style: loco::foot_lock<Scalar> is immutable (built once from the library, shareable across threads);
// loco::foot_lock_state<Scalar> is the per-agent state, plain data of fixed size (no heap); apply() is noexcept,
// allocates nothing and is deterministic. It runs AFTER the controller's step, on the pose the step wrote into the
// caller's buffer, and rewrites the hip, knee and ankle rotation channels of both legs in that same buffer.
//
// INTEGRATION. Usually through the controller: loco::foot_locked_controller<Scalar> (runtime/controller.hpp) with
// controller_options::foot_lock.enabled = true (controller::create
// reports a library the lock cannot work with); the controller then owns the foot lock, the context its state, and
// step() applies it (step_report::foot_lock). Run by hand (the same bits; for a pipeline that edits the pose in
// between):
//
//     auto fl = loco::foot_lock<Scalar>::create(library);            // once, offline (result: check fl.ok())
//     loco::foot_lock_state<Scalar> fls;                             // per agent, next to its controller_context
//     ...
//     const auto rep = ctrl.step(ctx, dt, input, channels, root);    // every frame
//     if (foot_lock_on) fl->apply(fls, rep.blend, rep.registered_phase, dt, root, channels);  // fl: result<foot_lock>
//     ...
//     fls.reset();                                                   // whenever ctx.reset() teleports the walker
//
// What it does, per foot and frame:
//   stance   = sum_i w_i [phi in stance_i(foot)] >= options.contact_threshold x sum_i w_i over the blend's stepping
//              samples (not steady_sample(): a standing sample's whole-cycle stance would hide the swings of the
//              steps it is blended with): the library's per-sample contact phases blended by the step's weights at
//              the step's phase (gait_stance()); both feet stand when the stepping weights sum to less than
//              detail::gait_weight_min.
//   support  = the lower of two sole points of the foot: the ball (the toe joint, taken options.sole_depth below its
//              centre) and the heel (a point fixed in the ankle's frame, heel_proxy_offset(): straight below the ankle,
//              at the ball's sole level in the rest pose), with options.support_hysteresis against chatter. A foot that
//              rolls (heel strike -> flat -> heel-off) pivots about its support point, which therefore stays put.
//              The ball is tracked at the toe joint's horizontal position.
//   lock     = at contact start the support point's world position is recorded (the anchor). During stance the
//              horizontal correction d = anchor - animated support point is applied to the whole foot: the ankle
//              target is the animated ankle + d (its height is the animation's), the foot keeps its animated world
//              orientation, so the ankle and the toe stay where they landed while the foot still rolls heel -> toe.
//              Two-bone IK (skeleton/kinematics.hpp) places hip-knee-ankle with the knee in the plane of its animated
//              bend (the natural way); the pole is given at least detail::knee_forward() x the foot's length along
//              the foot (toe - ankle), so that a straight or slightly backward-bent animated knee bends forwards and
//              its plane does not flip between frames. When the support point changes (heel -> toe) the anchor is re-recorded so
//              that d is continuous.
//   settle   = while the stance lasts the support point is not let rise above the lowest it has been in the lock (the
//              ankle target is lowered by as much, the pull-down growing at most at detail::settle_speed: blends of
//              samples at different moments of their stances lift a stance foot in mid-stance); after the stance (the
//              hold) that pull-down fades out over release_time.
//   raise    = when the ankle target is farther from the hip than options.max_reach x (thigh + shin) (a trailing leg
//              at heel-off), it is moved straight up onto that sphere: the foot stays over its anchor and leaves the
//              ground early instead of sliding back, while the rise is at most options.max_raise and the target is
//              at most options.raise_reach x (thigh + shin) from the hip horizontally.
//   hold     = at the end of stance a lock whose support is the toe joint holds on while that toe is still below
//              options.swing_clearance above its stance level, for at most options.release_time: the toe leaves
//              the ground where it stood, not dragged by the release's fade.
//   release  = at the end of stance (and of the hold), or early when |d| > options.max_correction or the ankle target is out of reach
//              by more than the raise allows (the lock is released instead of hyper-extending the leg, and not
//              re-taken before the next stance; a foot released while raised keeps its rise until the stance
//              ends, so that it does not land twice). The last applied correction (d and the rise) then
//              fades out with a smoothstep over options.release_time seconds. A new lock taken while fading starts
//              from the current (corrected) foot position, so the correction eases in from what is applied: no pop at
//              lock or release. A target out of reach while fading is pulled back inside max_reach.
//   lift     = a swinging foot (no stance) whose toe joint is h above its last stance level (the lowest toe joint
//              height of its last lock) is raised by the larger of H b - h, b a bump over the swing's progress from
//              the blend's contact phases (swing_lift) and H its height (swing_height: c = options.swing_clearance
//              for a blend of steps alone; towards the stepping samples' own toe clearance, computed at create(),
//              where standing samples in the blend shrink the steps), and, while h < c, w (c - h), w the smoothstep of
//              the toe's horizontal speed as shown from options.swing_speed to twice that: blends of clips lower the
//              swing's toe clearance (a toe dipping in mid-swing lands twice; a small step of a blend that mostly
//              stands hardly leaves the ground), and a toe that passes fast just above the floor reads as a skating
//              foot. Both are 0 where a lock starts or ends.
//   channels = hip: R_parent^T R_thigh'; knee: R_thigh'^T R_shin'; ankle: R_shin'^T R_foot (animated world foot);
//              each decomposed in the joint's own channel order, on the Euler solution and 2 pi branch closest to
//              the animated values, so channel values never jump.
// Computation: a free foot costs the stance test only when the lift is off or has no stance level yet, or while the foot
// is in a stance it may not lock. A locked, fading or swinging foot computes its own chain root -> ankle (not the
// whole skeleton), and its IK when it is corrected or lifted. This header holds the state machine and the reference computation
// (reference_forward, reference_solve: chain forward kinematics with std::sin/std::cos, two_bone_ik, Euler angles
// with the C library's atan2/asin). Where lane vectors exist (g++ and clang, unless LOCO_NO_LANE_VECTORS:
// detail/lane_vectors.hpp) apply() runs the fast path of detail/foot_lock_fast.hpp instead (polynomial sin, cos and
// atan2 in lane batches, both legs side by side; the swing's progress from the blend's contact boundaries kept in
// foot_lock_state::swing while the blend holds the same samples, detail/foot_lock_cache.hpp), which
// tests/runtime/test_foot_lock_fast.cpp holds to the reference.
// foot_points() is the reference forward kinematics everywhere (the tests and offline/quality.hpp measure the result
// with it).
// Units: metres, seconds, radians; positions in loco's world frame (z up). Buffers: `channels` is the caller's frame
// row (library.dof_count() scalars, skeleton DOF order), read and written; `root` is the pelvis world transform the
// step wrote (read only). The library must carry its skeleton hierarchy (library_skeleton::hierarchy) and the legs
// hip -> knee -> ankle -> toe as parent -> child joints, each of hip, knee and ankle with three rotation channels.
#ifndef LOCO_RUNTIME_FOOT_LOCK_HPP
#define LOCO_RUNTIME_FOOT_LOCK_HPP

#include <loco/core/angle.hpp>
#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/runtime/blend.hpp>
#include <loco/runtime/foot_lock_types.hpp>
#include <loco/runtime/detail/foot_lock_fast.hpp>
#include <loco/runtime/detail/foot_lock_ik.hpp>
#include <loco/runtime/detail/foot_lock_swing.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace loco {

// Blended stance indicator of foot `foot` (0 left, 1 right) at phase phi: sum_i w_i [phi in stance_i], in [0, 1].
template <class Scalar>
Scalar blended_stance(const motion_library<Scalar>& lib, const blend_weights<Scalar>& b, int foot, Scalar phi) noexcept {
    Scalar s = 0;
    const std::size_t f = foot == 0 ? 0 : 1;
    for (int i = 0; i < b.count && i < 4; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const int sample = b.samples[k];
        if (sample < 0 || static_cast<std::size_t>(sample) >= lib.sample_count()) continue;
        for (const auto& iv : lib.sample(static_cast<std::size_t>(sample)).contacts[f])
            if (iv.contains(phi)) {
                s += b.weights[k];
                break;
            }
    }
    return s;
}

// Whether sample `s` is steady: both feet stand through its whole cycle (a standing sample), so its contacts say
// nothing about the phase of a step.
template <class Scalar>
bool steady_sample(const sample_info<Scalar>& s) noexcept {
    const Scalar gap = Scalar(1e-3);  // of a cycle, the most a whole-cycle stance may miss (e.g. [0, 1 - 1e-6))
    for (const auto& foot : s.contacts) {
        bool whole = false;
        for (const auto& iv : foot)
            whole = whole || (iv.start <= iv.end ? iv.start <= gap && iv.end >= Scalar(1) - gap : iv.start - iv.end <= gap);
        if (!whole) return false;
    }
    return true;
}

// The foot lock's stance test of foot `foot` (0 left, 1 right) at phase phi: over the blend's stepping samples (not
// steady_sample), sum_i w_i [phi in stance_i] >= threshold sum_i w_i; true when those weights sum to less than
// detail::gait_weight_min (the blend stands). A standing sample blended in thus scales the steps without hiding their
// swings: its contacts (stance all through) would otherwise outweigh a step's swing.
template <class Scalar>
bool gait_stance(const motion_library<Scalar>& lib, const blend_weights<Scalar>& b, int foot, Scalar phi,
                 Scalar threshold) noexcept {
    Scalar s = 0, w = 0;
    const std::size_t f = foot == 0 ? 0 : 1;
    for (int i = 0; i < b.count && i < 4; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const int sample = b.samples[k];
        if (sample < 0 || static_cast<std::size_t>(sample) >= lib.sample_count()) continue;
        const sample_info<Scalar>& m = lib.sample(static_cast<std::size_t>(sample));
        if (steady_sample(m)) continue;
        w += b.weights[k];
        for (const auto& iv : m.contacts[f])
            if (iv.contains(phi)) {
                s += b.weights[k];
                break;
            }
    }
    return !(w >= detail::gait_weight_min<Scalar>) || s >= threshold * w;
}

// Heel point of a foot in the ankle joint's frame (metres, file axes): the point straight below the ankle (world
// vertical of the rest pose) at the sole level, `sole_depth` metres below the toe joint's rest height. All joints
// of a rest pose share the orientation file_to_world, so the point is F^T (0, 0, h_toe - h_ankle - sole_depth).
inline Eigen::Vector3d heel_proxy_offset(const skeleton& s, int toe, double sole_depth = 0.02) {
    const Eigen::Matrix3d& F = s.file_to_world();
    const Eigen::Vector3d toe_world = F * s.offset(toe);  // toe from the ankle, world axes, rest pose
    return F.transpose() * Eigen::Vector3d(0, 0, toe_world.z() - sole_depth);
}

namespace detail {
// The two Tait-Bryan solutions of R = R_i(a) R_j(b) R_k(c), (a, b, c) and (a + pi, pi - b, c + pi), each moved to
// the 2 pi branch nearest `near`; returns the one closest to `near` (the smaller sum of |angle - near|).
template <class Scalar>
std::array<Scalar, 3> euler_nearest(const char* order, const Eigen::Matrix<Scalar, 3, 3>& r,
                                    const std::array<Scalar, 3>& near) noexcept {
    using T = scalar_traits<Scalar>;
    const std::array<Scalar, 3> e = to_euler_ordered<Scalar>(order, r);
    const std::array<Scalar, 3> alt{{e[0] + T::pi, T::pi - e[1], e[2] + T::pi}};
    std::array<Scalar, 3> best{}, other{};
    Scalar d0 = 0, d1 = 0;
    for (std::size_t a = 0; a < 3; ++a) {
        best[a] = align_branch(e[a], near[a]);
        other[a] = align_branch(alt[a], near[a]);
        d0 += std::abs(best[a] - near[a]);
        d1 += std::abs(other[a] - near[a]);
    }
    return d1 < d0 ? other : best;
}
template <class Scalar>
Scalar smoothstep01(Scalar x) noexcept {
    x = x < Scalar(0) ? Scalar(0) : (x > Scalar(1) ? Scalar(1) : x);
    return x * x * (Scalar(3) - Scalar(2) * x);
}

// How a frame is computed, for the tests and the benchmark (foot_lock_access): apply() is `automatic`.
enum class foot_lock_path : std::uint8_t {
    automatic,        // the fast path where lane vectors exist (both legs side by side when their chains match), else
                      // the reference
    reference,        // the scalar reference (foot_lock.hpp): the specification of the others
    per_leg,          // the fast path one leg after the other
    paired_fallback,  // the fast path's paired forward kinematics, then its per-leg IK (what a paired frame does when a
                      // solving leg meets a degenerate case of the IK)
};
struct foot_lock_access;
// The progress lift (foot_lock::swing_lift): the registered phase (cycles) over which it rises after a stance and
// falls before the next, and the stepping weight (foot_lock::stepping) from which it has its full height.
template <class Scalar>
constexpr Scalar swing_ramp = Scalar(0.1);
template <class Scalar>
constexpr Scalar swing_full_weight = Scalar(0.3);
// The weight of a blend's steady (standing) samples from which the progress lift has the full height of the stepping
// samples' own toe clearance (foot_lock::swing_height).
template <class Scalar>
constexpr Scalar swing_shrunk_weight = Scalar(0.5);
// m/s, the fastest the settle (the lock's pull-down of a stance foot that the animation lifts) may grow: a foot that
// the animation lifts faster (a lift-off the blended contacts call late) rises, slowed by as much.
template <class Scalar>
constexpr Scalar settle_speed = Scalar(0.2);
}  // namespace detail

template <class Scalar>
class foot_lock {
public:
    using scalar = Scalar;
    using vec3 = typename scalar_traits<Scalar>::vec3;
    using mat3 = typename scalar_traits<Scalar>::mat3;
    // Joints from the root to the ankle (the root, any joints between it and the hip, hip, knee, ankle).
    static constexpr int max_chain = 12;

    // World positions of the points of one leg, from a pose (foot_points()).
    struct leg_points {
        vec3 hip = vec3::Zero(), knee = vec3::Zero(), ankle = vec3::Zero(), toe = vec3::Zero(), heel = vec3::Zero();
    };

    foot_lock() = default;

    // Offline: keeps a reference to `lib` (which must outlive the foot lock), finds both legs through the semantic map
    // (auto_semantic_map of the library's skeleton when `map` is null) and checks what the job needs. Errors name the
    // missing joint or the reason.
    static result<foot_lock> create(const motion_library<Scalar>& lib, const foot_lock_options<Scalar>& options = {},
                                    const semantic_map* map = nullptr);  // runtime/detail/foot_lock_create.hpp

    const foot_lock_options<Scalar>& options() const noexcept { return m_options; }

    // World positions of hip, knee, ankle, toe joint and heel point (at the sole) of leg `side` (0 left, 1 right) for
    // the pose (`root`, `channels`): the reference forward kinematics. noexcept, no allocation.
    leg_points foot_points(int side, const root_transform<Scalar>& root, span<const Scalar> channels) const noexcept {
        const leg& L = m_legs[side == 0 ? 0 : 1];
        mat3 R[max_chain];
        vec3 P[max_chain];
        chain_fk(L, root, channels.data(), R, P);
        return points(L, channels.data(), R, P);
    }

    const motion_library<Scalar>& library() const noexcept { return *m_lib; }

    // One frame (see the header comment). `b` and `phase` are the step's blend and phase (step_report::blend,
    // step_report::phase), dt the step's duration (s), root the pelvis transform the step wrote. Returns what was done;
    // with non-finite input or a buffer of the wrong size nothing is written (report.applied false).
    foot_lock_report<Scalar> apply(foot_lock_state<Scalar>& st, const blend_weights<Scalar>& b, Scalar phase, Scalar dt,
                                   const root_transform<Scalar>& root, span<Scalar> channels) const noexcept {
        foot_lock_report<Scalar> rep;
        apply_path(rep, detail::foot_lock_path::automatic, st, b, phase, dt, root, channels);
        return rep;
    }
    // apply() with its report written into `rep` (every field) instead of returned: for a caller that keeps the
    // report inside a larger struct, as controller::step does in step_report::foot_lock.
    void apply(foot_lock_report<Scalar>& rep, foot_lock_state<Scalar>& st, const blend_weights<Scalar>& b, Scalar phase,
               Scalar dt, const root_transform<Scalar>& root, span<Scalar> channels) const noexcept {
        apply_path(rep, detail::foot_lock_path::automatic, st, b, phase, dt, root, channels);
    }

    // A frame without a pose (controller::advance, level-of-detail crowds): the stance bookkeeping advances with the
    // step's blend and phase; a lock whose stance ended starts its release and a release fades on by dt, so that the
    // next apply() continues from the right state; no lock is taken (there is no pose to take the anchor from: the
    // next apply() takes it where the foot then is). Writes nothing else. noexcept, no allocation.
    void skip(foot_lock_state<Scalar>& st, const blend_weights<Scalar>& b, Scalar phase, Scalar dt) const noexcept {
        if (!m_lib || !std::isfinite(phase) || !std::isfinite(dt)) return;
        if (dt < Scalar(0)) dt = Scalar(0);
        bool stance_now[2];
        stance_both(b, phase, stance_now);
        for (std::size_t si = 0; si < 2; ++si) {
            foot_lock_foot<Scalar>& f = st.feet[si];
            const bool stance = stance_now[si];
            if (!stance) f.blocked = false;
            if (f.mode == foot_lock_mode::releasing && f.raised && !stance) end_raised(f);
            if (f.mode == foot_lock_mode::locked && !stance) start_release(f, foot_lock_release::stance_end);
            if (f.mode == foot_lock_mode::releasing) advance_release(f, dt, f.applied);
            f.stance = stance;
            f.toe_valid = false;
        }
        st.started = true;
    }

private:
    friend struct detail::foot_lock_access;
    using path_t = detail::foot_lock_path;

    using chain_joint = detail::foot_chain_joint<Scalar>;
    struct leg {
        std::array<chain_joint, max_chain> joints{};
        int count = 0;
        int hip = 0, knee = 0, ankle = 0;  // indices into joints
        vec3 toe_offset = vec3::Zero();
        int toe_position_dof[3] = {-1, -1, -1};
        vec3 heel_offset = vec3::Zero();
        bool fixed_lengths = true;      // thigh and shin have no position channels: lengths below
        Scalar thigh = 0, shin = 0;     // |knee offset|, |ankle offset| (m)
    };

    // apply() on path p: automatic, per_leg or paired_fallback (the reference: apply_reference). Without lane vectors
    // every path is the reference.
    void apply_path(foot_lock_report<Scalar>& rep, path_t p, foot_lock_state<Scalar>& st, const blend_weights<Scalar>& b,
                    Scalar phase, Scalar dt, const root_transform<Scalar>& root, span<Scalar> channels) const noexcept {
        rep = foot_lock_report<Scalar>{};
        if (!m_lib || channels.size() < m_dofs || !std::isfinite(phase) || !std::isfinite(dt) || !root.position.allFinite())
            return;
        if (dt < Scalar(0)) dt = Scalar(0);
#if defined(LOCO_LANE_VECTORS)
        if (p == path_t::per_leg)
            run_legs<path_t::per_leg>(st, b, phase, dt, root, channels.data(), rep);
        else if (p == path_t::paired_fallback)
            run_legs<path_t::paired_fallback>(st, b, phase, dt, root, channels.data(), rep);
        else
            run_legs<path_t::automatic>(st, b, phase, dt, root, channels.data(), rep);
#else
        (void)p;
        run_legs<path_t::reference>(st, b, phase, dt, root, channels.data(), rep);
#endif
        st.started = true;
        rep.applied = true;
    }
    // apply() on the reference path (instantiated only where it is asked for: foot_lock_access).
    void apply_reference(foot_lock_report<Scalar>& rep, foot_lock_state<Scalar>& st, const blend_weights<Scalar>& b,
                         Scalar phase, Scalar dt, const root_transform<Scalar>& root, span<Scalar> channels) const noexcept {
        rep = foot_lock_report<Scalar>{};
        if (!m_lib || channels.size() < m_dofs || !std::isfinite(phase) || !std::isfinite(dt) || !root.position.allFinite())
            return;
        if (dt < Scalar(0)) dt = Scalar(0);
        run_legs<path_t::reference>(st, b, phase, dt, root, channels.data(), rep);
        st.started = true;
        rep.applied = true;
    }

    // ---- Reference forward kinematics ----------------------------------------------------------------------------
    static vec3 local_translation(const chain_joint& c, const Scalar* ch) noexcept {
        vec3 t = c.offset;
        for (int a = 0; a < 3; ++a)
            if (c.position_dof[a] >= 0) t[a] = ch[static_cast<std::size_t>(c.position_dof[a])];
        return t;
    }
    static mat3 local_rotation(const chain_joint& c, const Scalar* ch) noexcept {
        mat3 r = mat3::Identity();
        for (int i = 0; i < c.rotations; ++i) loco::detail::post_rotate_axis(r, c.axis[i], ch[static_cast<std::size_t>(c.dof[i])]);
        return r;
    }
    // World rotation and position of every chain joint; the root's come from `root` (R_w = F R_file, p_w).
    void chain_fk(const leg& L, const root_transform<Scalar>& root, const Scalar* ch, mat3* R, vec3* P) const noexcept {
        R[0] = root.rotation.toRotationMatrix();
        P[0] = root.position;
        for (int k = 1; k < L.count; ++k) {
            const chain_joint& c = L.joints[static_cast<std::size_t>(k)];
            P[k] = P[k - 1] + R[k - 1] * local_translation(c, ch);
            R[k] = R[k - 1] * local_rotation(c, ch);
        }
    }
    static vec3 toe_translation(const leg& L, const Scalar* ch) noexcept {
        vec3 t = L.toe_offset;
        for (int a = 0; a < 3; ++a)
            if (L.toe_position_dof[a] >= 0) t[a] = ch[static_cast<std::size_t>(L.toe_position_dof[a])];
        return t;
    }
    // R v, summed left to right per row.
    static vec3 rotate(const mat3& r, const vec3& v) noexcept {
        const Scalar* A = r.data();
        return vec3(A[0] * v.x() + A[3] * v.y() + A[6] * v.z(), A[1] * v.x() + A[4] * v.y() + A[7] * v.z(),
                    A[2] * v.x() + A[5] * v.y() + A[8] * v.z());
    }
    static leg_points points(const leg& L, const Scalar* ch, const mat3* R, const vec3* P) noexcept {
        leg_points p;
        p.hip = P[L.hip];
        p.knee = P[L.knee];
        p.ankle = P[L.ankle];
        p.toe = P[L.ankle] + rotate(R[L.ankle], toe_translation(L, ch));
        p.heel = P[L.ankle] + rotate(R[L.ankle], L.heel_offset);
        return p;
    }

    // ---- The frame ------------------------------------------------------------------------------------------------
    // stance_now of both feet (the header comment's blended stance indicator).
    void stance_both(const blend_weights<Scalar>& b, Scalar phi, bool* stance) const noexcept {
#if defined(LOCO_LANE_VECTORS)
        m_fast.stance_both(b, phi, stance);
#else
        for (int si = 0; si < 2; ++si) stance[si] = gait_stance(*m_lib, b, si, phi, m_options.contact_threshold);
#endif
    }

    // Both legs of one frame: the stance bookkeeping of each leg; when a leg is (or becomes) locked or fading, the
    // forward kinematics of its chain, the lock state machine, then the IK and the new channels of the legs that
    // solve. The stages run over both legs in turn, so that the two legs' independent work overlaps in the processor.
    template <path_t Path>
    void run_legs(foot_lock_state<Scalar>& st, const blend_weights<Scalar>& b, Scalar phase, Scalar dt,
                  const root_transform<Scalar>& root, Scalar* ch, foot_lock_report<Scalar>& rep) const noexcept {
        int active[2] = {0, 0};  // the legs locked or fading at the start of the frame, or about to lock
        bool stance_now[2];
        if constexpr (Path == path_t::reference) {
            for (int si = 0; si < 2; ++si) stance_now[si] = gait_stance(*m_lib, b, si, phase, m_options.contact_threshold);
        } else {
            stance_both(b, phase, stance_now);
        }
        for (std::size_t si = 0; si < 2; ++si) {
            foot_lock_foot<Scalar>& f = st.feet[si];
            const bool stance = stance_now[si];
            if (!st.started) f.stance = stance;  // first frame: a foot already in stance locks where it is
            if (!stance) f.blocked = false;
            rep.stance[si] = stance;
            // A free foot: in stance and blocked, or swinging without the lift (off, or no stance level yet): nothing
            // to do, the animated leg stays as it is.
            if (f.mode == foot_lock_mode::free && (stance ? f.blocked : !(lift_on() && f.floor_valid))) {
                f.stance = stance;
                f.toe_valid = false;
                rep.mode[si] = f.mode;
                continue;
            }
            active[si] = 1;
        }
        if (!active[0] && !active[1]) return;
        // The progress lift of the active swinging feet (swing_lift): its height H > 0 (swing_height: swing_clearance,
        // or more where steady samples shrink the steps) now, its bump H b when swing_lift asks for it (a toe at or
        // above H needs none), b in [0, 1] over the swing, less where the blend's stepping samples weigh little (their
        // steps are small); 0 for the other feet.
        Scalar height[2] = {Scalar(0), Scalar(0)};
        stepping_set sp;
        for (std::size_t si = 0; si < 2; ++si) {
            if (!(active[si] && !stance_now[si] && lift_on() && st.feet[si].floor_valid)) continue;
            if (sp.count < 0 && Path == path_t::reference) sp = stepping(b);
            if (sp.count < 0 && Path != path_t::reference) cached_stepping(st.swing, b, sp);
            height[si] = swing_height(sp, static_cast<int>(si), phase);
        }
        const auto bump = [&](std::size_t si) -> Scalar {
            if (!(height[si] > Scalar(0))) return Scalar(0);
            const int foot = static_cast<int>(si);
            Scalar done = 0, left = 0;
            const bool swinging = Path == path_t::reference ? swing_progress(b, sp, foot, phase, done, left)
                                                            : cached_swing_progress(st.swing, b, sp, foot, phase, done, left);
            if (!swinging) return Scalar(0);
            return detail::smoothstep01(done / detail::swing_ramp<Scalar>) * detail::smoothstep01(left / detail::swing_ramp<Scalar>) *
                   detail::smoothstep01(sp.weight / detail::swing_full_weight<Scalar>) * height[si];
        };
        Scalar reach[2] = {0, 0}, d[2][3] = {{0, 0, 0}, {0, 0, 0}};
        int solve[2] = {0, 0};  // the legs that end the frame locked, fading or lifted
#if defined(LOCO_LANE_VECTORS)
        if constexpr (Path != path_t::reference) {
            typename fast::leg_frame_type lf[2];
            typename fast::batch bt;
            typename fast::pair_frame_type pf;
            const bool paired = m_fast.template forward<Path == path_t::per_leg>(lf, bt, pf, root, ch, active);
            typename fast::lengths len[2];
            const auto lengths = [&](std::size_t si, const leg_points& p, Scalar& thigh, Scalar& shin) {
                len[si] = m_fast.leg_lengths(si, p);
                thigh = len[si].l1;
                shin = len[si].l2;
            };
            if (!lock_legs(st, lf[0].p, lf[1].p, active, dt, height, bump, rep, reach, d, solve, lengths)) return;
            rep.paired = m_fast.template solve<Path == path_t::paired_fallback>(lf, bt, pf, paired, solve, d, reach, len, ch);
            return;
        }
#endif
        reference_frame fr;
        reference_forward(fr, root, ch, active);
        const auto lengths = [this](std::size_t si, const leg_points& p, Scalar& thigh, Scalar& shin) {
            const leg& L = m_legs[si];
            thigh = L.fixed_lengths ? L.thigh : std::sqrt((p.knee - p.hip).squaredNorm());
            shin = L.fixed_lengths ? L.shin : std::sqrt((p.ankle - p.knee).squaredNorm());
        };
        if (!lock_legs(st, fr.p[0], fr.p[1], active, dt, height, bump, rep, reach, d, solve, lengths)) return;
        reference_solve(fr, solve, d, reach, ch);
    }

    // The lock state machine of the active legs (update_state) from their animated points p0 (left), p1 (right): the
    // corrections d and the reach of their ankle targets (max_reach x (thigh + shin), the bone lengths from
    // lengths(si, points, thigh, shin)); solve: the legs that end the frame locked or fading. Returns whether any does.
    // height, bump(si): the progress lift's height and bump of leg si (run_legs).
    template <class Bump, class Lengths>
    EIGEN_ALWAYS_INLINE bool lock_legs(foot_lock_state<Scalar>& st, const leg_points& p0, const leg_points& p1,
                                       const int (&active)[2], Scalar dt, const Scalar (&height)[2], const Bump& bump,
                                       foot_lock_report<Scalar>& rep,
                                       Scalar (&reach)[2], Scalar (&d)[2][3], int (&solve)[2],
                                       const Lengths& lengths) const noexcept {
        bool any_solve = false;
        for (std::size_t si = 0; si < 2; ++si) {
            if (!active[si]) continue;
            const leg_points& p = si == 0 ? p0 : p1;
            Scalar thigh = 0, shin = 0;
            lengths(si, p, thigh, shin);
            reach[si] = m_options.max_reach * (thigh + shin);
            if (!update_state(st.feet[si], p, reach[si], dt, height[si], [&]() { return bump(si); }, rep, si, d[si])) continue;
            solve[si] = 1;
            any_solve = true;
        }
        return any_solve;
    }

    // ---- Reference frame ------------------------------------------------------------------------------------------
    struct reference_frame {
        mat3 R[2][max_chain];  // world rotations of the chain joints, per leg
        vec3 P[2][max_chain];  // world positions
        leg_points p[2];
    };
    // Forward kinematics of the active legs' chains.
    void reference_forward(reference_frame& fr, const root_transform<Scalar>& root, const Scalar* ch,
                           const int (&active)[2]) const noexcept {
        for (std::size_t si = 0; si < 2; ++si) {
            if (!active[si]) continue;
            chain_fk(m_legs[si], root, ch, fr.R[si], fr.P[si]);
            fr.p[si] = points(m_legs[si], ch, fr.R[si], fr.P[si]);
        }
    }
    // The IK of the legs that solve: ankle target = animated ankle + (d_x, d_y, d_z), pulled back within `reach` of the
    // hip; the knee in the plane of its animated bend (the pole: the knee's offset from the hip-ankle line, with the
    // foot's forward direction toe - ankle as a tie-breaker for a straight leg). New world rotations: thigh' =
    // D_hip R_thigh, shin' = D_knee D_hip R_shin, the foot's animated; the new local rotations' Euler angles nearest
    // the animated channels.
    void reference_solve(const reference_frame& fr, const int (&solve)[2], const Scalar (&d)[2][3],
                         const Scalar (&reach)[2], Scalar* ch) const noexcept {
        for (std::size_t si = 0; si < 2; ++si) {
            if (!solve[si]) continue;
            const leg& L = m_legs[si];
            const leg_points& p = fr.p[si];
            vec3 target(p.ankle.x() + d[si][0], p.ankle.y() + d[si][1], p.ankle.z() + d[si][2]);
            const vec3 ht = target - p.hip;
            if (ht.norm() > reach[si]) target = p.hip + ht * (reach[si] / ht.norm());
            const vec3 axis = p.ankle - p.hip;
            vec3 pole = p.knee - p.hip;
            if (axis.squaredNorm() > Scalar(0)) pole -= axis * (axis.dot(pole) / axis.squaredNorm());
            pole += Scalar(1e-3) * (p.toe - p.ankle);
            // At least detail::knee_forward() of the foot's length along the foot (a straight or backward-bent
            // animated knee would let the bend plane flip).
            const vec3 fw = p.toe - p.ankle;
            const Scalar fk = pole.dot(fw), ff = fw.squaredNorm();
            if (fk < detail::knee_forward<Scalar>() * ff) pole += fw * ((detail::knee_forward<Scalar>() * ff - fk) / ff);
            const two_bone_ik_result<Scalar> ik = two_bone_ik<Scalar>(p.hip, p.knee, p.ankle, target, pole);
            const mat3 hip_delta = ik.root_delta.toRotationMatrix();
            const mat3 knee_delta = ik.mid_delta.toRotationMatrix();
            const mat3* R = fr.R[si];
            const mat3 world[4] = {R[L.hip - 1], hip_delta * R[L.hip], knee_delta * hip_delta * R[L.knee], R[L.ankle]};
            for (int j = 0; j < 3; ++j) {
                const chain_joint& c = L.joints[static_cast<std::size_t>(L.hip + j)];
                const char order[4] = {axis_name(c.axis[0]), axis_name(c.axis[1]), axis_name(c.axis[2]), 0};
                const std::array<Scalar, 3> animated{{ch[static_cast<std::size_t>(c.dof[0])], ch[static_cast<std::size_t>(c.dof[1])],
                                                      ch[static_cast<std::size_t>(c.dof[2])]}};
                const mat3 local = world[j].transpose() * world[j + 1];
                const std::array<Scalar, 3> e = detail::euler_nearest<Scalar>(order, local, animated);
                for (int q = 0; q < 3; ++q) ch[static_cast<std::size_t>(c.dof[q])] = e[static_cast<std::size_t>(q)];
            }
        }
    }
    static char axis_name(int axis) noexcept { return axis == 0 ? 'X' : (axis == 1 ? 'Y' : 'Z'); }

    // ---- The lock state machine -----------------------------------------------------------------------------------
    // The lock state machine of one active foot (header comment: lock, release), from the animated leg's points.
    // Writes the horizontal correction to apply into d; returns false when the foot ends the frame free.
    // height, bump(): the progress lift's height and bump of this foot (swing_lift).
    template <class Bump>
    EIGEN_ALWAYS_INLINE bool update_state(foot_lock_foot<Scalar>& f, const leg_points& p, Scalar reach, Scalar dt,
                                          Scalar height, const Bump& bump, foot_lock_report<Scalar>& rep, std::size_t si,
                                          Scalar* d) const noexcept {
        const bool stance = rep.stance[si];
        const Scalar sole = m_options.sole_depth;
        if (f.mode == foot_lock_mode::releasing && f.raised && !stance) end_raised(f);
        if (f.mode == foot_lock_mode::locked && !stance) {
            // Toe-off: a toe joint that is the support and still below swing_clearance stays held for up to
            // release_time after the stance ends, so that it leaves the ground where it stood.
            f.hold_elapsed = f.stance ? Scalar(0) : f.hold_elapsed + dt;
            const bool hold = lift_on() && f.toe_support && f.floor_valid && p.toe.z() - f.floor < m_options.swing_clearance &&
                              f.hold_elapsed < m_options.release_time;
            if (!hold) {
                start_release(f, foot_lock_release::stance_end);
                rep.released[si] = foot_lock_release::stance_end;
            }
        }
        if (f.mode != foot_lock_mode::locked && stance && !f.blocked) {
            // Lock: the anchor is where the support point is now, with what is applied now (continuity).
            f.toe_support = p.toe.z() - sole < p.heel.z();
            const vec3& s = f.toe_support ? p.toe : p.heel;
            const Scalar cur[3] = {f.mode == foot_lock_mode::releasing ? f.offset[0] * f.fade : Scalar(0),
                                   f.mode == foot_lock_mode::releasing ? f.offset[1] * f.fade : Scalar(0),
                                   f.mode == foot_lock_mode::releasing && !f.raised ? f.offset[2] * f.fade : Scalar(0)};
            f.anchor[0] = s.x() + cur[0];
            f.anchor[1] = s.y() + cur[1];
            // A settle still fading goes on from where it is (a raise fading does not: the foot lands).
            f.settle = cur[2] < Scalar(0) ? cur[2] : Scalar(0);
            f.anchor[2] = s.z() + f.settle;
            f.mode = foot_lock_mode::locked;
            f.fade = Scalar(1);
            f.settle_elapsed = Scalar(0);
            f.last_release = foot_lock_release::none;
        }
        d[0] = d[1] = d[2] = Scalar(0);
        if (f.mode == foot_lock_mode::locked) {
            // The stance level of the toe joint (its animated height; the lock moves the foot horizontally only).
            if (stance && (!f.floor_valid || !f.stance || p.toe.z() < f.floor)) f.floor = p.toe.z();
            f.floor_valid = true;
            // Support point: switch with hysteresis, re-anchoring so that the correction stays continuous.
            const Scalar h = m_options.support_hysteresis;
            const bool to_toe = !f.toe_support && p.toe.z() - sole < p.heel.z() - h;
            const bool to_heel = f.toe_support && p.heel.z() < p.toe.z() - sole - h;
            if (to_toe || to_heel) {
                const vec3& old_s = f.toe_support ? p.toe : p.heel;
                const Scalar ox = f.anchor[0] - old_s.x(), oy = f.anchor[1] - old_s.y(), oz = f.anchor[2] - old_s.z();
                f.toe_support = to_toe;
                const vec3& ns = f.toe_support ? p.toe : p.heel;
                f.anchor[0] = ns.x() + ox;
                f.anchor[1] = ns.y() + oy;
                f.anchor[2] = ns.z() + oz;
            }
            const vec3& s = f.toe_support ? p.toe : p.heel;
            d[0] = f.anchor[0] - s.x();
            d[1] = f.anchor[1] - s.y();
            // Settle: while the stance lasts the support point is not let rise above the lowest it has been in this
            // lock (a blend of samples at different moments of their stances lifts a stance foot in mid-stance), the
            // pull-down growing at most at detail::settle_speed; once the stance has ended (the toe hold) it fades
            // out over release_time.
            if (stance && !(f.settle_elapsed > Scalar(0))) {
                if (s.z() < f.anchor[2]) f.anchor[2] = s.z();
                const Scalar target = f.anchor[2] - s.z(), slowest = f.settle - detail::settle_speed<Scalar> * dt;
                f.settle = target > slowest ? target : slowest;
                d[2] = f.settle;
            } else {
                d[2] = m_options.release_time > Scalar(0)
                           ? f.settle * (Scalar(1) - detail::smoothstep01(f.settle_elapsed / m_options.release_time))
                           : Scalar(0);
                f.settle_elapsed += dt;
            }
            const vec3 target(p.ankle.x() + d[0], p.ankle.y() + d[1], p.ankle.z() + d[2]);
            const bool too_far = d[0] * d[0] + d[1] * d[1] > m_options.max_correction * m_options.max_correction;
            bool out_of_reach = (target - p.hip).squaredNorm() > reach * reach;
            if (out_of_reach && !too_far) {
                // Heel-off of a trailing leg that cannot reach its anchor: the ankle target rises straight up onto
                // the sphere of radius `reach` about the hip (the foot stays over its anchor and leaves the ground
                // early instead of sliding back), while that takes at most max_raise.
                const Scalar hx = target.x() - p.hip.x(), hy = target.y() - p.hip.y();
                const Scalar h2 = hx * hx + hy * hy, r2 = reach * reach - h2;
                const Scalar hr = m_options.raise_reach * reach / m_options.max_reach;  // x (thigh + shin)
                if (r2 > Scalar(0) && h2 <= hr * hr) {
                    const Scalar dz = (p.hip.z() - std::sqrt(r2)) - p.ankle.z();
                    if (dz > d[2] && dz <= m_options.max_raise) {
                        d[2] = dz;
                        out_of_reach = false;
                    }
                }
            }
            if (too_far || out_of_reach) {
                const foot_lock_release why = too_far ? foot_lock_release::max_correction : foot_lock_release::reach;
                start_release(f, why);
                rep.released[si] = why;
            }
        }
        if (f.mode == foot_lock_mode::releasing) advance_release(f, dt, d);
        f.applied[0] = d[0];
        f.applied[1] = d[1];
        f.applied[2] = d[2];
        if (!stance && lift_on() && f.floor_valid) d[2] += swing_lift(f, p, d, dt, height, bump);
        f.toe[0] = p.toe.x() + d[0];
        f.toe[1] = p.toe.y() + d[1];
        f.toe_valid = true;
        f.stance = stance;
        rep.mode[si] = f.mode;
        rep.correction[si] = std::sqrt(d[0] * d[0] + d[1] * d[1]);
        rep.lift[si] = d[2];
        return f.mode != foot_lock_mode::free || d[2] > Scalar(0);
    }

    bool lift_on() const noexcept { return m_options.swing_clearance > Scalar(0); }

    // Where in its swing foot `foot` is at registered phase u: done = the phase since its last stance ended, left = the
    // phase until the next starts (both in cycles); false when the blend has no stance for it. The blended stance
    // indicator is a step function of u whose steps are the contact boundaries of the blend's samples (at most
    // swing_points of them are used); the swing is the run of steps below the threshold that holds u, by the same
    // test as stance_now (blended_stance).
    static constexpr int swing_points = detail::swing_points;
    // The blend's stepping samples (not steady_sample), in blend order: their indices and weights, and the sum of
    // those weights (the stepping weight), added in the order gait_stance adds them. count < 0: not yet taken.
    struct stepping_set {
        int count = -1;
        int sample[4] = {-1, -1, -1, -1};
        Scalar w[4] = {0, 0, 0, 0};
        Scalar weight = 0;
    };
    stepping_set stepping(const blend_weights<Scalar>& b) const noexcept {
        stepping_set sp;
        sp.count = 0;
        for (int i = 0; i < b.count && i < 4; ++i) {
            const auto k = static_cast<std::size_t>(i);
            const int sample = b.samples[k];
            if (sample < 0 || static_cast<std::size_t>(sample) >= m_lib->sample_count() || m_steady[static_cast<std::size_t>(sample)])
                continue;
            const auto n = static_cast<std::size_t>(sp.count++);
            sp.sample[n] = sample;
            sp.w[n] = b.weights[k];
            sp.weight += b.weights[k];
        }
        return sp;
    }
    // gait_stance() of foot `fi` at phase phi over the stepping samples `sp` (the same sums in the same order).
    bool stepping_stance(const stepping_set& sp, std::size_t fi, Scalar phi) const noexcept {
        Scalar s = 0;
        for (int j = 0; j < sp.count; ++j) {
            const auto k = static_cast<std::size_t>(j);
            for (const auto& iv : m_lib->sample(static_cast<std::size_t>(sp.sample[k])).contacts[fi])
                if (iv.contains(phi)) {
                    s += sp.w[k];
                    break;
                }
        }
        return !(sp.weight >= detail::gait_weight_min<Scalar>) || s >= m_options.contact_threshold * sp.weight;
    }
    bool swing_progress(const blend_weights<Scalar>& b, const stepping_set& sp, int foot, Scalar u, Scalar& done,
                        Scalar& left) const noexcept {
        Scalar pt[swing_points];
        const std::size_t fi = foot == 0 ? 0 : 1;
        const int n = contact_boundaries(b, fi, pt);
        if (n == 0) return false;
        const auto on = [&](int k) { return stepping_stance(sp, fi, pt[(k % n + n) % n]); };
        int j = n - 1;  // the step that holds u: [pt[j], pt[j + 1]), circularly
        for (int k = 0; k < n; ++k)
            if (pt[k] <= u) j = k;
        int end = -1, start = -1;
        for (int k = 1; k <= n && end < 0; ++k)
            if (on(j + k)) end = (j + k) % n;
        for (int k = 0; k < n && start < 0; ++k)
            if (on(j - k - 1)) start = ((j - k) % n + n) % n;
        if (end < 0 || start < 0) return false;
        const auto wrap = [](Scalar x) { return x < Scalar(0) ? x + Scalar(1) : x; };
        done = wrap(u - pt[start]);
        left = wrap(pt[end] - u);
        return true;
    }
    // The contact boundaries of foot fi over the blend's samples with a positive weight: their interval starts and
    // ends, sorted, without duplicates, the first swing_points of them in blend order. Returns how many.
    int contact_boundaries(const blend_weights<Scalar>& b, std::size_t fi, Scalar (&pt)[swing_points]) const noexcept {
        int n = 0;
        for (int i = 0; i < b.count && i < 4; ++i) {
            const auto k = static_cast<std::size_t>(i);
            const int sample = b.samples[k];
            if (!(b.weights[k] > Scalar(0)) || sample < 0 || static_cast<std::size_t>(sample) >= m_lib->sample_count()) continue;
            for (const auto& iv : m_lib->sample(static_cast<std::size_t>(sample)).contacts[fi])
                for (const Scalar x : {iv.start, iv.end}) {
                    // Sorted insertion without duplicates.
                    int j = 0;
                    while (j < n && pt[j] < x) ++j;
                    if (n == swing_points || (j < n && pt[j] == x)) continue;
                    for (int q = n; q > j; --q) pt[q] = pt[q - 1];
                    pt[j] = x;
                    ++n;
                }
        }
        return n;
    }

    // ---- The fast path's stepping() and swing_progress(), from the agent's swing_cache (detail/foot_lock_cache.hpp)
    using swing_cache = detail::foot_lock_swing_cache<Scalar>;
    void cached_stepping(swing_cache& c, const blend_weights<Scalar>& b, stepping_set& sp) const noexcept;
    bool cached_swing_progress(swing_cache& c, const blend_weights<Scalar>& b, const stepping_set& sp, int foot,
                               Scalar u, Scalar& done, Scalar& left) const noexcept;
    void fill_swing_cache(swing_cache& c, const blend_weights<Scalar>& b) const noexcept;

    // The swing clearance lift of a swinging foot (foot_lock_options::swing_clearance), m, the larger of two, with h the
    // animated toe joint's height above the stance level and c = swing_clearance:
    //  - by the swing's progress: `bump` - h, bump = H b, b = smoothstep(done / r) smoothstep(left / r) times the
    //    stepping weight's smoothstep (swing_progress; r = detail::swing_ramp cycles), H = swing_height (c for a
    //    blend of steps alone): the toe is kept at least H b high, which rises once after the stance and
    //    falls once before the next, so a blend whose toe dips in mid-swing still lands once per cycle (and a
    //    swing of a few frames, where the blend's contact phases disagree, is hardly lifted);
    //  - by the toe's speed, while h < c: w (c - h), w the smoothstep of its horizontal speed as shown (the animated
    //    toe moved by this frame's horizontal correction d, against the previous frame's) from swing_speed to 2
    //    swing_speed (0 without a previous frame): a fast toe near either end of the swing is kept off the floor.
    // 0 when h >= max(c, bump); at most max(c, bump). bump_of() gives the bump, at most `height` (H; a product of
    // smoothsteps, each at most 1, times H): it is not asked for when h >= max(c, height).
    template <class Bump>
    Scalar swing_lift(const foot_lock_foot<Scalar>& f, const leg_points& p, const Scalar* d, Scalar dt, Scalar height,
                      const Bump& bump_of) const noexcept {
        const Scalar c = m_options.swing_clearance;
        const Scalar h = p.toe.z() + d[2] - f.floor;
        if (!(h < (height > c ? height : c))) return Scalar(0);
        const Scalar bump = bump_of();
        const Scalar most = bump > c ? bump : c;
        if (!(h < most)) return Scalar(0);
        Scalar lift = 0;
        if (h < c && f.toe_valid && dt > Scalar(0)) {
            const Scalar vx = (p.toe.x() + d[0]) - f.toe[0], vy = (p.toe.y() + d[1]) - f.toe[1];
            const Scalar v = std::sqrt(vx * vx + vy * vy) / dt;
            lift = detail::smoothstep01((v - m_options.swing_speed) / m_options.swing_speed) * (c - h);
        }
        const Scalar by_progress = bump - h;
        if (by_progress > lift) lift = by_progress;
        return lift < most ? lift : most;
    }

    // The height the progress lift keeps a swinging toe at (times its bump), m: c + a (max(c, H) - c), c =
    // swing_clearance, H the stepping samples' own toe clearance at phase u (library_clearance), a = min(1, s /
    // detail::swing_shrunk_weight), s = 1 - w the weight of the blend's steady samples (w: the stepping weight, foot_lock::stepping). A blend
    // of steps alone (s = 0) is kept at c: its toe already swings as the clips' do, only a blend's dip is filled. A
    // step shrunk by a standing sample (s > 0) is lifted towards the clearance of the steps it comes from, all of it
    // from s = swing_shrunk_weight on, so that it still leaves the ground as they do.
    Scalar swing_height(const stepping_set& sp, int foot, Scalar u) const noexcept {
        const Scalar c = m_options.swing_clearance, w = sp.weight;
        const Scalar s = w < Scalar(1) ? Scalar(1) - w : Scalar(0);
        if (!(s > Scalar(0))) return c;
        const Scalar h = library_clearance(sp, foot, u);
        const Scalar a = s < detail::swing_shrunk_weight<Scalar> ? s / detail::swing_shrunk_weight<Scalar> : Scalar(1);
        return h > c ? c + a * (h - c) : c;
    }
    // The toe joint's clearance of the blend's stepping samples at registered phase u, m: sum_i w_i clearance_i(u) /
    // sum_i w_i over the stepping samples (not steady_sample), clearance_i the height of sample i's toe joint above
    // its stance level (build_clearance), linear between its clearance_bins; 0 without stepping samples.
    Scalar library_clearance(const stepping_set& sp, int foot, Scalar u) const noexcept {
        Scalar s = 0, w = 0;
        const std::size_t fi = foot == 0 ? 0 : 1;
        Scalar x = u * Scalar(clearance_bins);
        x = x < Scalar(0) ? Scalar(0) : x;
        std::size_t k0 = static_cast<std::size_t>(x);
        const Scalar t = x - static_cast<Scalar>(k0);
        k0 %= static_cast<std::size_t>(clearance_bins);
        const std::size_t k1 = (k0 + 1) % static_cast<std::size_t>(clearance_bins);
        for (int n = 0; n < sp.count; ++n) {
            const auto k = static_cast<std::size_t>(n);
            if (!(sp.w[k] > Scalar(0))) continue;
            const Scalar* c = m_clearance.data() + (static_cast<std::size_t>(sp.sample[k]) * 2 + fi) * static_cast<std::size_t>(clearance_bins);
            w += sp.w[k];
            s += sp.w[k] * (c[k0] + t * (c[k1] - c[k0]));
        }
        return w > Scalar(0) ? s / w : Scalar(0);
    }
    // Offline (create): per sample and foot, clearance_bins heights of the toe joint above its stance level (the
    // lowest it is inside the sample's stance phases), at registered phases k / clearance_bins, from the sample's own
    // pose (its Fourier series, trend and root residual, forward kinematics as foot_points).
    void build_clearance();  // runtime/detail/foot_lock_create.hpp

    // A release fades on by dt (smoothstep over options.release_time); d = the correction still applied. The foot
    // is free when the fade reaches 0.
    void advance_release(foot_lock_foot<Scalar>& f, Scalar dt, Scalar* d) const noexcept {
        f.release_elapsed += dt;
        f.fade = m_options.release_time > Scalar(0) ? Scalar(1) - detail::smoothstep01(f.release_elapsed / m_options.release_time)
                                                   : Scalar(0);
        d[0] = f.offset[0] * f.fade;
        d[1] = f.offset[1] * f.fade;
        d[2] = f.raised ? f.offset[2] : f.offset[2] * f.fade;
        if (!(f.fade > Scalar(0))) {
            f.fade = Scalar(0);
            d[0] = d[1] = Scalar(0);
            if (!f.raised) {
                f.mode = foot_lock_mode::free;
                d[2] = Scalar(0);
            }
        }
    }
    // The end of the stance of a raised foot released early (`raised`): its rise, kept so far, fades from here on
    // with what is left of its horizontal correction.
    void end_raised(foot_lock_foot<Scalar>& f) const noexcept {
        f.raised = false;
        f.offset[0] *= f.fade;
        f.offset[1] *= f.fade;
        f.fade = Scalar(1);
        f.release_elapsed = Scalar(0);
    }

    void start_release(foot_lock_foot<Scalar>& f, foot_lock_release why) const noexcept {
        f.mode = foot_lock_mode::releasing;
        f.offset[0] = f.applied[0];
        f.offset[1] = f.applied[1];
        f.offset[2] = f.applied[2];
        f.fade = Scalar(1);
        f.release_elapsed = Scalar(0);
        f.last_release = why;
        if (why != foot_lock_release::stance_end) f.blocked = true;
        // A raised foot released during its stance stays up until the stance ends (lowered now, it would land a
        // second time in the same stance).
        f.raised = why != foot_lock_release::stance_end && f.offset[2] > Scalar(0);
    }


    const motion_library<Scalar>* m_lib = nullptr;  // not owned; must outlive the foot lock
    std::uint64_t m_serial = 0;                      // detail::next_foot_lock_serial() of create()
    foot_lock_options<Scalar> m_options;
    std::size_t m_dofs = 0;
    std::array<leg, 2> m_legs{};
    std::vector<char> m_steady;  // per sample: steady_sample()
    // Per sample and foot, clearance_bins scalars (build_clearance): the toe joint's clearance.
    static constexpr int clearance_bins = 32;
    std::vector<Scalar> m_clearance;
#if defined(LOCO_LANE_VECTORS)
    using fast = detail::foot_lock_fast<Scalar, leg_points, max_chain>;
    fast m_fast;
#endif
};

}  // namespace loco

#include <loco/runtime/detail/foot_lock_access.hpp>
#include <loco/runtime/detail/foot_lock_cache.hpp>
#include <loco/runtime/detail/foot_lock_create.hpp>

#endif
