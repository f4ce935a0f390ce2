// The reactive controller (paper sections III-IV, DESIGN.md §1, §3-4): per frame, input (v, omega, v_l) ->
// filtered input -> control-space cell and weights -> T_d and phase -> blended Fourier pose + root motion.
//
//   loco::controller<Scalar, Skeleton>          immutable: the library, the control space and the options; shared
//   (loco::foot_locked_controller<Scalar, Skeleton>: the same with the foot lock, below)
//   loco::controller_context<Scalar, Skeleton>  per agent: phase, ground pose, last cell and blend, filter, scratch
//
// step(context, dt, input, channels, root) is noexcept, allocates nothing after the context is sized
// (controller::resize), touches only the context, the caller's buffers and immutable data, and is deterministic.
// Input: (v, omega, v_lateral) in the control space's parametrization (speed: v >= 0 tangential speed;
// signed_forward: the first component is the signed forward speed v_f). Buffers (caller-owned):
//   channels  the skeleton's frame row (library.dof_count() scalars, skeleton DOF order). Every joint DOF is
//             written each step; the pelvis's 6 DOFs and the carriers' DOFs (the joints above the pelvis,
//             motion_library.hpp) only with options.fill_root_channels (write_root_channels), otherwise untouched.
//   root      the pelvis world transform (position in metres, orientation), always written.
// Phase: the time phase phi advances by dt / T_d (step_report::phase); the pose, the trends and the contacts are
// evaluated at the registered phase u = sum_i w_i warp_i(phi) (step_report::registered_phase; = phi for a library
// without time warps, motion_library.hpp "Keytime registration"). Code that reads the library's contact phases for a
// step (a foot lock run by hand) passes registered_phase.
// Standing: a library's standing samples (velocities within 1e-3 of (0, 0, 0): a standing clip, or the one the builder derives,
// offline/standing.hpp) are constant poses with both feet in contact; the control space's origin is such a vertex, so
// a command of 0 blends into it and a walker at rest starts from it. The phase keeps running while standing (by dt /
// T_d, T_d the standing sample's period, the slowest walk's for a derived one): the pose does not depend on it, and a
// start takes the walk up at the phase reached. Without the gate below (options.standing_rate = 0, the default) the
// blend follows the filtered input: a stop blends the slowest walks into the standing pose as the speed falls. With
// options.standing_rate > 0 the standing weight w_s (sum of the standing samples' weights) is gated by the registered
// phase u of the blend (registered events: left toe-off 0, right heel strike 0.05, right
// toe-off 0.5, left heel strike 0.55): while w_s rises (stopping) it may only change in the second half of each
// swing (u in (0.25, 0.5) and (0.75, 1); gate max(0, -sin 4 pi u)): the swing foot comes down where the standing
// pose puts it while the other stays planted; while it falls (starting) only early in each single support (u in
// (0.05, 0.3) and (0.55, 0.8); gate max(0, sin 4 pi (u - 0.05))): the stance foot of the walk stays planted and the
// other lifts off at full height. A change starts only once the filtered input's standing weight is within
// options.standing_commit of 1 (stopping) or 0 (starting), or has settled (a slow walk held), and only in a window
// that opened after that, so that it runs through a whole window; until then the walker keeps the last blended point. w_s changes by at most options.standing_rate * gate *
// dt per step. A step whose input would change w_s faster blends the point p on the segment from the last blended point
// towards the filtered input with the largest change allowed (bisection, at most 12 extra point locations), and
// integrates eq. (2) with p's velocities (step_report::applied): the blend and the root stay consistent, and the walker
// finishes its step before it stops or starts (up to about a cycle later than the input says). Once held back, the
// blended point catches up with the filtered input at most twice the filter's rate limits per axis, never in a jump.
// Away from the standing samples' cells w_s is 0 on both sides and nothing changes.
// Applied rate: outside the hull the applied point (the velocities blended and integrated) is the nearest hull point
// of the filtered input in the control space's scaled coordinates (each axis divided by its sample range). That is
// continuous in the input, but the scale can make it fast: on a library whose omega and v_lateral spread little (a
// few straight walks and their mirrors) those axes are stretched many times as much as v, so an input that turns at
// the filter's rate limit, far outside the thin hull, moves by a good part of a sample range per frame, and its hull
// point, decided by the direction of the offset, swings between extreme samples of unrelated speed: the blend swaps
// samples, distal joints pop and the root's speed jumps. With the filter on, the applied point therefore moves by at
// most options.applied_rate (4) sample ranges per second on each axis (|dp_a| <= applied_rate * dt / scale_a), along
// the segment from the last applied point towards this step's point (one more point location when that binds; the
// segment lies in the hull, which is convex), so the blend weights, linear in the scaled point within a cell, change
// at a bounded rate whatever the command does. It binds only where the filter's own rate limits exceed applied_rate
// ranges per second on an axis (a library with a small sample range there). step_report::status stays the input's
// (clamped when it was outside the hull).
// Foot lock (options.foot_lock, off by default; only in foot_locked_controller, the controller whose third argument is
// loco::foot_lock<Scalar>: this header includes none of its code): after the pose is written, the stance feet are held
// where they landed with two-bone IK (runtime/foot_lock.hpp); the legs' hip, knee and ankle channels are rewritten in
// the same buffer and step_report::foot_lock says what was done. The lock state lives in the context (fixed size, no heap);
// the step stays noexcept and allocation-free. The library must carry its skeleton hierarchy and two-bone legs:
// controller::create() reports why not; the constructor then leaves the lock off (foot_lock_enabled() false).
#ifndef LOCO_RUNTIME_CONTROLLER_HPP
#define LOCO_RUNTIME_CONTROLLER_HPP

#include <loco/core/assert.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/runtime/blend.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/foot_lock_types.hpp>
#include <loco/runtime/input_filter.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/skeleton_policy.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace loco {

template <class Scalar>
struct controller_options {
    input_filter_options<Scalar> filter;  // on by default
    bool fill_root_channels = false;      // also write the pelvis's and carriers' DOFs (costs an Euler decomposition)
    foot_lock_options<Scalar> foot_lock;  // foot_lock.enabled: hold stance feet with two-bone IK after each step
    // Stopping and starting on a step (header comment "Standing"): with standing_rate > 0 the weight of the library's
    // standing samples changes by at most standing_rate * gate(u) * dt per step, gate(u) in [0, 1] open in the second
    // half of each swing while stopping and early in each single support while starting. Off (0) by default: the gate
    // holds the walker back by up to a cycle, which a path follower tuned to the input filter's lag does not expect
    // (planning/path.hpp: the walker overshoots a stop, then corrects its heading by turning on the spot). 12 /s is
    // the value measured in docs/runtime.md.
    Scalar standing_rate = Scalar(0);
    // A change of the standing weight starts only once the filtered input's own standing weight is within this of
    // 1 (stopping) or 0 (starting), or has stopped changing (a slow walk held): the change then fits in one window.
    Scalar standing_commit = Scalar(0.3);
    // The applied point moves by at most applied_rate sample ranges per second on each axis of the control space
    // (header comment "Applied rate"): an axis's whole range in 1 / applied_rate s. Only with the filter on; 0: off.
    Scalar applied_rate = Scalar(4);
};

// What one step did.
template <class Scalar>
struct step_report {
    locate_status status = locate_status::rejected;  // of this step's input: inside, clamped, or rejected (non-finite
                                                   // input or outside with the reject policy: last valid input kept)
    int cell = -1;                                 // control-space cell used
    blend_weights<Scalar> blend;                   // samples and weights used
    std::array<Scalar, 3> filtered{{0, 0, 0}};     // the input after the filter (what was located)
    std::array<Scalar, 3> applied{{0, 0, 0}};      // the point blended (= filtered when inside; hull point if clamped;
                                                   // nearer the last one when options.applied_rate binds)
    Scalar v_forward = 0;                          // forward speed integrated by eq. (2), m/s
    Scalar period = 0;                             // T_d, s
    Scalar phase = 0;                              // phi after the step, [0, 1) (time phase)
    Scalar registered_phase = 0;                   // u = sum_i w_i warp_i(phi), [0, 1): the phase the pose and
                                                   // the contacts are evaluated at (= phase without registration)
    bool wrapped = false;                          // phi passed 1 (a new cycle started) during the step
    foot_lock_report<Scalar> foot_lock;            // what the foot lock did (applied false when it is off or
                                                   // the step wrote no channels)
};

template <class Scalar, class Skeleton = dynamic_skeleton>
class controller_context {
    static_assert(check_skeleton_policy<Skeleton>(), "controller_context: Skeleton is not a skeleton policy");

public:
    using scalar = Scalar;
    static constexpr bool is_fixed = Skeleton::static_dofs != dynamic_dofs;

    // Places the walker at ground pose `g` (heading in radians) with phase `phase` in [0, 1) and forgets the
    // previous input, cell and filter state. noexcept, no allocation.
    void reset(const ground_pose<Scalar>& g = {}, Scalar phase = 0) noexcept {
        m_ground = g;
        m_phase = phase - std::floor(phase);
        m_cell = -1;
        m_has_input = false;
        m_has_blend = false;
        m_last_input = {{0, 0, 0}};
        m_filter = input_filter<Scalar>(m_filter.options());
        m_foot_lock.reset();
        m_standing = 0;
        m_standing_target = 0;
        m_lagging = false;
        m_window_ok = false;
        for (std::size_t j = 0; j < m_stride; ++j) trend()[j] = Scalar(0);
    }

    Scalar phase() const noexcept { return m_phase; }
    const ground_pose<Scalar>& ground() const noexcept { return m_ground; }
    int cell() const noexcept { return m_cell; }
    const std::array<Scalar, 3>& last_input() const noexcept { return m_last_input; }
    const input_filter<Scalar>& filter() const noexcept { return m_filter; }
    // The foot lock's per-agent state (used when the controller's options.foot_lock is on).
    const foot_lock_state<Scalar>& foot_lock() const noexcept { return m_foot_lock; }
    bool sized() const noexcept { return m_stride != 0; }

    // The blended channel table of the last step (library column order, stride scalars: residual 0..5, joints 6..).
    const Scalar* blended() const noexcept { return eval(); }

private:
    template <class S, class K, class L>
    friend class controller;

    Scalar* eval() noexcept { return m_data; }
    const Scalar* eval() const noexcept { return m_data; }
    Scalar* trend() noexcept { return m_data + m_stride; }

    ground_pose<Scalar> m_ground;
    Scalar m_phase = 0;
    int m_cell = -1;
    bool m_has_input = false;
    bool m_has_blend = false;
    std::array<Scalar, 3> m_last_input{{0, 0, 0}};
    blend_weights<Scalar> m_blend;
    std::array<Scalar, 3> m_applied{{0, 0, 0}};
    Scalar m_standing = 0;         // standing weight of m_blend
    Scalar m_standing_target = 0;  // standing weight of the last step's filtered input
    bool m_lagging = false;        // the blended point is behind the filtered input (the standing gate held it)
    bool m_window_ok = false;      // the standing change was committed when the current gate window opened
    input_filter<Scalar> m_filter;
    foot_lock_state<Scalar> m_foot_lock;
    std::size_t m_stride = 0;
    Scalar* m_data = nullptr;  // 2 * stride scalars: blend output, trend accumulator
    typename Skeleton::template scratch<Scalar> m_scratch{};
    std::vector<Scalar> m_owned;  // dynamic policy without caller memory: allocated once by resize()

public:
    controller_context() = default;
    // The scratch pointer refers into this object (fixed policy) or m_owned: copies re-point it.
    controller_context(const controller_context& o) { *this = o; }
    controller_context& operator=(const controller_context& o) {
        if (this == &o) return *this;
        m_ground = o.m_ground;
        m_phase = o.m_phase;
        m_cell = o.m_cell;
        m_has_input = o.m_has_input;
        m_has_blend = o.m_has_blend;
        m_last_input = o.m_last_input;
        m_blend = o.m_blend;
        m_applied = o.m_applied;
        m_standing = o.m_standing;
        m_standing_target = o.m_standing_target;
        m_lagging = o.m_lagging;
        m_window_ok = o.m_window_ok;
        m_filter = o.m_filter;
        m_foot_lock = o.m_foot_lock;
        m_stride = o.m_stride;
        m_scratch = o.m_scratch;
        m_owned = o.m_owned;
        if constexpr (is_fixed) {
            m_data = m_scratch.data();
        } else {
            if (!o.m_owned.empty()) m_data = m_owned.data();
            else m_data = o.m_data;  // caller memory is shared: the caller gives each copy its own with resize()
        }
        return *this;
    }
};

template <class Scalar>
class foot_lock;  // runtime/foot_lock.hpp

namespace detail {
struct no_foot_lock {};  // the member a controller without a foot lock holds in its place
}  // namespace detail

// FootLock: void (no foot lock compiled in: this header alone, no IK or lane-vector code) or loco::foot_lock<Scalar>
// (include runtime/foot_lock.hpp; foot_locked_controller below names it).
template <class Scalar, class Skeleton = dynamic_skeleton, class FootLock = void>
class controller {
    static_assert(check_skeleton_policy<Skeleton>(), "controller: Skeleton is not a skeleton policy");

public:
    using scalar = Scalar;
    using context = controller_context<Scalar, Skeleton>;
    // Whether this controller type can run the foot lock (options.foot_lock.enabled then turns it on).
    static constexpr bool has_foot_lock = !std::is_void_v<FootLock>;

    // Keeps references: `lib` and `space` (built from `lib`) must outlive the controller. With opt.foot_lock.enabled and
    // a library the foot lock cannot work with, the lock stays off (foot_lock_enabled() is false, foot_lock_error()
    // says why); create() returns that error instead. Offline (may allocate when the foot lock is set up).
    controller(const motion_library<Scalar>& lib, const control_space<Scalar>& space, const controller_options<Scalar>& opt = {},
               Skeleton skel = Skeleton{})
        : m_lib(&lib), m_space(&space), m_options(opt), m_skeleton(skel), m_base(to_quat(lib.data().base_rotation)),
          m_file_to_world(to_quat(lib.data().file_to_world)) {
        const typename scalar_traits<Scalar>::quat cr = to_quat(lib.data().carrier_rotation).normalized();
        m_parent_inv = cr.conjugate() * m_file_to_world.conjugate();
        const auto& cp = lib.data().carrier_position;
        m_parent_inv_position = cr.conjugate() * typename scalar_traits<Scalar>::vec3(cp[0], cp[1], cp[2]);
        // The joint channels' scatter (joint_dof_map) as runs of consecutive DOFs: one copy per run.
        const auto map = lib.joint_dof_map();
        for (std::size_t j = 0; j < map.size(); ++j) {
            if (!m_runs.empty() && m_runs.back().from + m_runs.back().count == j &&
                m_runs.back().to + m_runs.back().count == static_cast<std::size_t>(map[j]))
                ++m_runs.back().count;
            else
                m_runs.push_back({j, static_cast<std::size_t>(map[j]), 1});
        }
        for (std::size_t a = 0; a < 3; ++a) {
            const Scalar lim = opt.filter.enabled && opt.applied_rate > Scalar(0) ? opt.applied_rate / space.scale()[a] : Scalar(0);
            m_applied_rate[a] = lim;
            m_rate_limited = m_rate_limited || lim > Scalar(0);
        }
        m_is_standing.assign(lib.sample_count(), 0);
        for (std::size_t i = 0; i < lib.sample_count(); ++i) {
            const auto& si = lib.sample(i);
            const Scalar tol = Scalar(1e-3);  // m/s, rad/s: a standing clip measures ~1e-7, the slowest walks > 0.05
            if (std::abs(si.v) <= tol && std::abs(si.omega) <= tol && std::abs(si.v_lateral) <= tol && std::abs(si.v_forward) <= tol) {
                m_is_standing[i] = 1;
                m_has_standing = true;
            }
        }
        if (opt.foot_lock.enabled) {
            if constexpr (has_foot_lock) {
                auto fl = FootLock::create(lib, opt.foot_lock);
                if (fl) {
                    m_foot_lock = std::move(fl).value();
                    m_foot_lock_on = true;
                } else {
                    m_foot_lock_error = fl.err().to_string();
                }
            } else {
                m_foot_lock_error = no_foot_lock_error();
            }
        }
    }

    // The constructor, with the foot lock's set-up error (missing skeleton hierarchy or leg joints, bad options)
    // returned instead of a controller whose lock is off.
    static result<controller> create(const motion_library<Scalar>& lib, const control_space<Scalar>& space,
                                     const controller_options<Scalar>& opt = {}, Skeleton skel = Skeleton{}) {
        if (!opt.foot_lock.enabled) return controller(lib, space, opt, skel);
        if constexpr (has_foot_lock) {
            auto fl = FootLock::create(lib, opt.foot_lock);
            if (!fl) return fl.err();
            controller_options<Scalar> without = opt;
            without.foot_lock.enabled = false;
            controller c(lib, space, without, skel);
            c.m_options.foot_lock.enabled = true;
            c.m_foot_lock = std::move(fl).value();
            c.m_foot_lock_on = true;
            return c;
        } else {
            return make_error(error_code::unsupported, no_foot_lock_error());
        }
    }

    // The reason a controller without a foot lock gives for options.foot_lock.enabled.
    static std::string no_foot_lock_error() {
        return "controller: options.foot_lock.enabled, but this controller type has no foot lock (use "
               "loco::foot_locked_controller from <loco/runtime/foot_lock.hpp>)";
    }

    // Whether step() applies the foot lock (options().foot_lock.enabled and the lock could be set up).
    bool foot_lock_enabled() const noexcept { return m_foot_lock_on; }
    // Why the requested foot lock is off (empty when it is on or was not requested).
    const std::string& foot_lock_error() const noexcept { return m_foot_lock_error; }

    const motion_library<Scalar>& library() const noexcept { return *m_lib; }
    const control_space<Scalar>& space() const noexcept { return *m_space; }
    const controller_options<Scalar>& options() const noexcept { return m_options; }

    // Scalars of scratch one context needs (for caller-provided memory).
    std::size_t scratch_size() const noexcept { return 2 * m_lib->stride(); }

    // Sizes a context for this controller's library and resets it. Fixed policy: no allocation; returns false when the
    // library does not fit the policy (DOF count differs). Dynamic policy: allocates once (offline), or uses `memory`
    // (caller-owned, at least scratch_size() scalars) when given.
    bool resize(context& ctx, span<Scalar> memory = {}) const {
        const std::size_t stride = m_lib->stride();
        if constexpr (context::is_fixed) {
            if (m_skeleton.dof_count() != m_lib->dof_count() || ctx.m_scratch.size() < 2 * stride) return false;
            ctx.m_data = ctx.m_scratch.data();
        } else {
            if (m_skeleton.dof_count() != 0 && m_skeleton.dof_count() != m_lib->dof_count()) return false;
            if (!memory.empty()) {
                if (memory.size() < 2 * stride) return false;
                ctx.m_owned.clear();
                ctx.m_data = memory.data();
            } else {
                ctx.m_owned.assign(2 * stride, Scalar(0));
                ctx.m_data = ctx.m_owned.data();
            }
            ctx.m_scratch = span<Scalar>(ctx.m_data, 2 * stride);
        }
        ctx.m_stride = stride;
        ctx.m_filter = input_filter<Scalar>(m_options.filter);
        ctx.reset();
        return true;
    }

    // One frame of dt seconds (finite, >= 0) with `input`. See the header comment for the buffers.
    step_report<Scalar> step(context& ctx, Scalar dt, const std::array<Scalar, 3>& input, span<Scalar> channels,
                             root_transform<Scalar>& root) const noexcept {
        LOCO_ASSERT(channels.size() >= m_lib->dof_count(), "controller::step: channel buffer smaller than the DOF count");
        return run(ctx, dt, input, channels.data(), root);
    }

    // Like step() but evaluates only the root residual (no joint channels): phase, blend, ground pose and root
    // transform advance exactly as in step(). For level-of-detail crowds. With the foot lock on, its stance
    // bookkeeping advances (foot_lock::skip: releases start and fade) but no foot is locked without a pose; the next
    // step() takes each newly planted foot where it then is.
    step_report<Scalar> advance(context& ctx, Scalar dt, const std::array<Scalar, 3>& input, root_transform<Scalar>& root) const noexcept {
        return run(ctx, dt, input, nullptr, root);
    }

private:
    step_report<Scalar> run(context& ctx, Scalar dt, const std::array<Scalar, 3>& input, Scalar* channels,
                            root_transform<Scalar>& root) const noexcept {
        LOCO_ASSERT(ctx.sized() && ctx.m_stride == m_lib->stride(), "controller::step: context not sized by resize()");
        step_report<Scalar> rep;
        if (!(std::isfinite(dt) && dt >= Scalar(0))) dt = Scalar(0);
        const bool finite = std::isfinite(input[0]) && std::isfinite(input[1]) && std::isfinite(input[2]);
        bool rejected = !finite;
        if (finite) {
            ctx.m_last_input = input;
            ctx.m_has_input = true;
        }
        // Before the first valid input the walker targets the library's first sample.
        const std::array<Scalar, 3> target = ctx.m_has_input ? ctx.m_last_input : m_space->coordinates(0);
        const std::array<Scalar, 3> filtered = ctx.m_filter.update(target, dt);
        rep.filtered = filtered;
        control_query<Scalar> q = m_space->query(filtered, ctx.m_cell);
        if (q.status != locate_status::rejected) {
            if (m_has_standing && ctx.m_has_blend && m_options.standing_rate > Scalar(0)) gate_standing(ctx, dt, filtered, q);
            if (ctx.m_has_blend && m_rate_limited) limit_applied_rate(ctx, dt, q);
            ctx.m_blend = q.blend;
            ctx.m_applied = q.point;
            ctx.m_cell = q.cell;
            ctx.m_has_blend = true;
            ctx.m_standing = standing_weight(q.blend);
            rep.status = q.status;
        } else {
            rejected = true;
            if (!ctx.m_has_blend) {  // nothing valid yet: play the first sample
                ctx.m_blend.count = 1;
                ctx.m_blend.samples = {{0, 0, 0, 0}};
                ctx.m_blend.weights = {{Scalar(1), 0, 0, 0}};
                ctx.m_applied = m_space->coordinates(0);
                ctx.m_has_blend = true;
                ctx.m_standing = standing_weight(ctx.m_blend);
            }
        }
        if (rejected) rep.status = locate_status::rejected;
        const blend_weights<Scalar>& b = ctx.m_blend;
        rep.blend = b;
        rep.cell = ctx.m_cell;
        rep.applied = ctx.m_applied;

        // Phase: phi += dt / T_d (DESIGN.md §3), kept in [0, 1). The pose and the contacts are evaluated at the
        // registered phase u = sum_i w_i warp_i(phi) (motion_library.hpp; u = phi without registration).
        const Scalar period = blended_period(*m_lib, b);
        const Scalar dphi = period > Scalar(0) ? dt / period : Scalar(0);
        const Scalar phi_before = ctx.m_phase;
        Scalar phi = phi_before + dphi, turns = 0;
        if (phi >= Scalar(1)) {
            turns = std::floor(phi);
            phi -= turns;
            rep.wrapped = true;
        }
        if (!(phi < Scalar(1))) phi = Scalar(0);  // round-off guard: floor may leave exactly 1 in float
        ctx.m_phase = phi;
        rep.period = period;
        rep.phase = phi;
        const Scalar u = blended_registered_phase(*m_lib, b, phi);
        rep.registered_phase = u;

        // Root: eq. (2) integrated exactly for the constant applied input over the step.
        const Scalar vl = ctx.m_applied[2], om = ctx.m_applied[1];
        Scalar vf = ctx.m_applied[0];
        if (m_space->parametrization() == control_parametrization::speed) {
            const Scalar d = vf * vf - vl * vl;
            vf = d > Scalar(0) ? std::sqrt(d) : Scalar(0);
        }
        rep.v_forward = vf;
        ctx.m_ground = integrate_ground(ctx.m_ground, vf, om, vl, dt);

        // Pose: fused blend of the Fourier tables at the new phase, plus the accumulated trends.
        Scalar* out = ctx.eval();
        evaluate_blend(*m_lib, b, u, out, channels ? m_lib->stride() : root_residual_channels);
        if (!m_lib->drifting_channels().empty()) {
            Scalar* acc = ctx.trend();
            // The trends are per registered cycle: advance by du = turns + u - u(phi before), both under this
            // step's blend (a change of weights moves u but is no progress along the cycle).
            const Scalar du = m_lib->registered() ? turns + u - blended_registered_phase(*m_lib, b, phi_before) : dphi;
            accumulate_trend(*m_lib, b, du, acc);
            for (int j : m_lib->drifting_channels()) out[static_cast<std::size_t>(j)] += acc[static_cast<std::size_t>(j)];
        }
        root = compose_root(ctx.m_ground, out, m_base);
        if (channels) {
            // channels[map[j]] = out[root_residual_channels + j] for every joint column j (map = joint_dof_map).
            for (const channel_run& r : m_runs)
                std::copy_n(out + root_residual_channels + r.from, r.count, channels + r.to);
            if constexpr (has_foot_lock) {
                if (m_foot_lock_on)  // the report written in place (foot_lock::apply(rep, ...): a copy would stall)
                    m_foot_lock.apply(rep.foot_lock, ctx.m_foot_lock, b, u, dt, root, span<Scalar>(channels, m_lib->dof_count()));
            }
            if (m_options.fill_root_channels) write_root_channels(root, span<Scalar>(channels, m_lib->dof_count()));
        } else if constexpr (has_foot_lock) {
            if (m_foot_lock_on) m_foot_lock.skip(ctx.m_foot_lock, b, u, dt);
        }
        return rep;
    }

    // Applied rate (header comment): moves q's point no further from the last applied point than the allowance per
    // axis (m_applied_rate = applied_rate / scale, per second), keeping the direction of the move, and re-locates it.
    // q.status stays the input's.
    void limit_applied_rate(const context& ctx, Scalar dt, control_query<Scalar>& q) const noexcept {
        const std::array<Scalar, 3>& p0 = ctx.m_applied;
        Scalar scale = 1;
        for (std::size_t a = 0; a < 3; ++a) {
            const Scalar allowed = m_applied_rate[a] * dt, d = std::abs(q.point[a] - p0[a]);
            if (m_applied_rate[a] > Scalar(0) && d > allowed) scale = std::min(scale, allowed / d);
        }
        if (!(scale < Scalar(1))) return;
        const std::array<Scalar, 3> p{{p0[0] + scale * (q.point[0] - p0[0]), p0[1] + scale * (q.point[1] - p0[1]),
                                       p0[2] + scale * (q.point[2] - p0[2])}};
        const control_query<Scalar> g = m_space->query(p, ctx.m_cell);
        if (g.status == locate_status::rejected) return;
        const locate_status input_status = q.status;
        q = g;
        q.status = input_status;
    }

    // Sum of the weights of the library's standing samples in `b`.
    Scalar standing_weight(const blend_weights<Scalar>& b) const noexcept {
        Scalar w = 0;
        for (int i = 0; i < b.count && i < 4; ++i)
            if (m_is_standing[static_cast<std::size_t>(b.samples[static_cast<std::size_t>(i)])]) w += b.weights[static_cast<std::size_t>(i)];
        return w;
    }

    // The standing gate (header comment "Standing"): replaces `q` (the query of the filtered input `x`) by the query of
    // the point on the segment from the last blended point towards x whose standing weight differs from the last one
    // by at most the step's allowance.
    void gate_standing(context& ctx, Scalar dt, const std::array<Scalar, 3>& x, control_query<Scalar>& q) const noexcept {
        const Scalar before = ctx.m_standing, target = standing_weight(q.blend);
        const std::array<Scalar, 3> ungated = q.point;  // what the step blends without the gate
        const Scalar previous_target = ctx.m_standing_target;
        ctx.m_standing_target = target;
        const std::array<Scalar, 3> p0 = ctx.m_applied;
        std::array<Scalar, 3> goal = x;
        if (ctx.m_lagging) {
            // Behind the filtered input after gated steps: catch up at most catch_up_rate per axis (twice the
            // filter's rate limits), scaling the whole move so that it keeps its direction, rather than jump to it.
            Scalar scale = 1;
            for (std::size_t a = 0; a < 3; ++a) {
                const Scalar lim = m_options.filter.rate_limit[a] > Scalar(0) ? 2 * m_options.filter.rate_limit[a] : Scalar(a == 1 ? 6 : 3);
                const Scalar d = std::abs(x[a] - p0[a]);
                if (d > lim * dt) scale = std::min(scale, lim * dt / d);
            }
            if (scale < Scalar(1)) {
                for (std::size_t a = 0; a < 3; ++a) goal[a] = p0[a] + scale * (x[a] - p0[a]);
                const control_query<Scalar> g = m_space->query(goal, ctx.m_cell);
                if (g.status != locate_status::rejected) q = g;
                else goal = x;
            }
        }
        const Scalar after = standing_weight(q.blend);
        if (after != before) {
            constexpr Scalar four_pi = Scalar(12.566370614359172953850573533118);
            const Scalar u = blended_registered_phase(*m_lib, ctx.m_blend, ctx.m_phase);
            const bool rising = after > before;
            Scalar gate = rising ? -std::sin(four_pi * u) : std::sin(four_pi * (u - Scalar(0.05)));
            // Committed: the input's target is (nearly) all standing / all walking, or has settled (a slow walk held).
            // A window is used only when the change was committed before it opened, so that it runs to its end.
            const bool settled = std::abs(target - previous_target) < Scalar(1e-4);
            const bool committed = settled || (rising ? target >= Scalar(1) - m_options.standing_commit : target <= m_options.standing_commit);
            if (gate <= Scalar(0)) ctx.m_window_ok = committed;
            if (!ctx.m_window_ok) gate = 0;
            const Scalar allowed = m_options.standing_rate * (gate > Scalar(0) ? gate : Scalar(0)) * dt;
            if (std::abs(after - before) > allowed) {
                auto at = [&](Scalar a) {
                    return std::array<Scalar, 3>{{p0[0] + a * (goal[0] - p0[0]), p0[1] + a * (goal[1] - p0[1]), p0[2] + a * (goal[2] - p0[2])}};
                };
                Scalar lo = 0, hi = 1;
                control_query<Scalar> best = m_space->query(p0, ctx.m_cell);
                if (best.status == locate_status::rejected) return;
                for (int k = 0; k < 12; ++k) {
                    const Scalar mid = (lo + hi) / 2;
                    const control_query<Scalar> m = m_space->query(at(mid), best.cell);
                    if (m.status != locate_status::rejected && std::abs(standing_weight(m.blend) - before) <= allowed) {
                        lo = mid;
                        best = m;
                    } else {
                        hi = mid;
                    }
                }
                q = best;
            }
        }
        const Scalar tiny = Scalar(1e-6);
        ctx.m_lagging = std::abs(q.point[0] - ungated[0]) > tiny || std::abs(q.point[1] - ungated[1]) > tiny ||
                        std::abs(q.point[2] - ungated[2]) > tiny;
    }

public:

    // The pelvis's 6 DOFs and the carriers' DOFs (motion_library.hpp) from the pelvis world transform: the carriers
    // get their fixed values (carrier_values), the pelvis its local transform
    //   L_pelvis = [carrier_rotation | carrier_position]^-1 * [file_to_world | 0]^-1 * W_pelvis
    // as position channels (metres, its parent's axes) and Euler angles in its rotation order.
    void write_root_channels(const root_transform<Scalar>& root, span<Scalar> channels) const noexcept {
        using T = scalar_traits<Scalar>;
        const auto& d = m_lib->data();
        const typename T::vec3 p = m_parent_inv * root.position - m_parent_inv_position;
        const typename T::mat3 r = (m_parent_inv * root.rotation).toRotationMatrix();
        const auto e = to_euler_ordered<Scalar>(d.root_rotation_order.c_str(), r);
        for (std::size_t a = 0; a < 3; ++a) {
            channels[static_cast<std::size_t>(d.root_position_dofs[a])] = p[static_cast<Eigen::Index>(a)];
            channels[static_cast<std::size_t>(d.root_rotation_dofs[a])] = e[a];
        }
        for (std::size_t k = 0; k < d.carrier_dofs.size(); ++k)
            channels[static_cast<std::size_t>(d.carrier_dofs[k])] = d.carrier_values[k];
    }

private:
    const motion_library<Scalar>* m_lib;
    const control_space<Scalar>* m_space;
    controller_options<Scalar> m_options;
    Skeleton m_skeleton;
    typename scalar_traits<Scalar>::quat m_base;
    typename scalar_traits<Scalar>::quat m_file_to_world;
    // Inverse of the pelvis's parent world transform [file_to_world * carrier_rotation | file_to_world *
    // carrier_position]: L = m_parent_inv * W - m_parent_inv_position.
    typename scalar_traits<Scalar>::quat m_parent_inv = scalar_traits<Scalar>::quat::Identity();
    typename scalar_traits<Scalar>::vec3 m_parent_inv_position = scalar_traits<Scalar>::vec3::Zero();
    // Joint columns [from, from + count) of the blend output go to DOFs [to, to + count) (joint_dof_map in runs).
    struct channel_run {
        std::size_t from, to, count;
    };
    std::vector<channel_run> m_runs;
    std::array<Scalar, 3> m_applied_rate{{0, 0, 0}};  // per axis, unscaled units per second: applied_rate / scale; 0 = free
    bool m_rate_limited = false;
    std::vector<char> m_is_standing;  // per sample: a standing sample (velocities (0, 0, 0))
    bool m_has_standing = false;
    std::conditional_t<has_foot_lock, FootLock, detail::no_foot_lock> m_foot_lock{};  // immutable once built; refers to *m_lib
    bool m_foot_lock_on = false;
    std::string m_foot_lock_error;
};

// A controller that can run the foot lock (options.foot_lock.enabled turns it on). Needs runtime/foot_lock.hpp.
template <class Scalar, class Skeleton = dynamic_skeleton>
using foot_locked_controller = controller<Scalar, Skeleton, foot_lock<Scalar>>;

}  // namespace loco

#endif
