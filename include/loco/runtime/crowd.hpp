// loco::crowd: N agents sharing one controller (one library, one control space), stepped in one call.
// Memory: one contiguous scratch arena for all contexts, one (agent, DOF) row-major pose table, one root array —
// all allocated once by resize(). step(first, last, ...) touches only agents [first, last) and immutable shared data,
// so disjoint ranges may run concurrently on an engine's job system (no locks, no shared writes).
// Parallel step, job-system neutral: split the agents with partition(part, parts) (contiguous, sizes differing by at
// most one granule of 16 agents, so that neighbouring tasks write at most a cache line or two in common),
// run step(range, ...) for every part on the caller's workers, and wait for all of them before the next frame. Each
// agent's result depends only on its own state and input, so poses and roots are bit for bit the same whatever the
// number of parts or the order in which they run (examples/crowd/ has a small std::thread pool doing this).
// Layout: the crowd object itself (its vectors' pointers, read for every agent by every part) is aligned to and
// fills whole cache lines. A crowd declared on the stack of a thread that also steps a part would otherwise share a
// line with that thread's locals of the inlined step, written for every agent: the other threads' reads of the
// line then bounce it between the cores, and each part's step costs about half as much again.
// Options: pose_interval > 1 evaluates the joint channels of an agent only every pose_interval-th step (staggered
// by agent index; the root, phase and blend are advanced every step) — a level-of-detail knob for far agents.
#ifndef LOCO_RUNTIME_CROWD_HPP
#define LOCO_RUNTIME_CROWD_HPP

#include <loco/core/span.hpp>
#include <loco/runtime/controller.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace loco {

// A half-open range of agent indices [first, last).
struct agent_range {
    std::size_t first = 0;
    std::size_t last = 0;
    std::size_t size() const noexcept { return last - first; }
};

// Part `part` of `parts` contiguous ranges covering [0, n) in order: the boundaries are multiples of `granule`
// agents (the last range ends at n) and the range sizes differ by at most one granule (the last parts take the
// extra granules, the short one included; with fewer granules than parts the first parts are empty). part >= parts
// gives an empty range; parts == 0 is taken as 1.
inline agent_range partition(std::size_t n, std::size_t part, std::size_t parts, std::size_t granule = 16) noexcept {
    if (parts == 0) parts = 1;
    if (granule == 0) granule = 1;
    const std::size_t blocks = (n + granule - 1) / granule, base = blocks / parts, first_long = parts - blocks % parts;
    auto edge = [&](std::size_t k) {
        const std::size_t b = base * k + (k > first_long ? k - first_long : 0);
        return b * granule < n ? b * granule : n;
    };
    if (part >= parts) return {n, n};
    return {edge(part), edge(part + 1)};
}

// FootLock as in controller: void, or loco::foot_lock<Scalar> for a crowd of foot_locked_controller.
template <class Scalar, class Skeleton = dynamic_skeleton, class FootLock = void>
class alignas(64) crowd {
public:
    using controller_type = controller<Scalar, Skeleton, FootLock>;
    using context_type = controller_context<Scalar, Skeleton>;

    explicit crowd(const controller_type& c) noexcept : m_ctrl(&c) {}

    // Allocates for n agents (offline) and resets them at the origin. Returns false if the library does not fit
    // the skeleton policy.
    bool resize(std::size_t n) {
        m_contexts.assign(n, context_type{});
        m_dofs = m_ctrl->library().dof_count();
        m_poses.assign(n * m_dofs, Scalar(0));
        m_roots.assign(n, root_transform<Scalar>{});
        m_status.assign(n, locate_status::inside);
        m_counter.assign(n, 0u);
        const std::size_t per = m_ctrl->scratch_size();
        if constexpr (!context_type::is_fixed) m_arena.assign(n * per, Scalar(0));
        for (std::size_t i = 0; i < n; ++i) {
            bool ok;
            if constexpr (context_type::is_fixed) ok = m_ctrl->resize(m_contexts[i]);
            else ok = m_ctrl->resize(m_contexts[i], span<Scalar>(m_arena.data() + i * per, per));
            if (!ok) return false;
            m_counter[i] = static_cast<unsigned>(i);
        }
        return true;
    }

    std::size_t size() const noexcept { return m_contexts.size(); }
    std::size_t dof_count() const noexcept { return m_dofs; }
    void set_pose_interval(unsigned k) noexcept { m_pose_interval = k == 0 ? 1u : k; }

    context_type& context(std::size_t i) noexcept { return m_contexts[i]; }
    const context_type& context(std::size_t i) const noexcept { return m_contexts[i]; }
    span<const Scalar> pose(std::size_t i) const noexcept { return span<const Scalar>(m_poses.data() + i * m_dofs, m_dofs); }
    const root_transform<Scalar>& root(std::size_t i) const noexcept { return m_roots[i]; }
    locate_status status(std::size_t i) const noexcept { return m_status[i]; }

    // Steps agents [first, last) by dt with inputs[i] for agent i (inputs.size() >= last). noexcept, no allocation.
    void step(std::size_t first, std::size_t last, Scalar dt, span<const std::array<Scalar, 3>> inputs) noexcept {
        LOCO_ASSERT(last <= size() && inputs.size() >= last, "crowd::step: range outside the crowd or the inputs");
        for (std::size_t i = first; i < last; ++i) {
            const span<Scalar> row(m_poses.data() + i * m_dofs, m_dofs);
            if (m_pose_interval > 1 && (m_counter[i]++ % m_pose_interval) != 0) {
                m_status[i] = m_ctrl->advance(m_contexts[i], dt, inputs[i], m_roots[i]).status;
            } else {
                m_status[i] = m_ctrl->step(m_contexts[i], dt, inputs[i], row, m_roots[i]).status;
            }
        }
    }
    void step(Scalar dt, span<const std::array<Scalar, 3>> inputs) noexcept { step(0, size(), dt, inputs); }
    void step(agent_range r, Scalar dt, span<const std::array<Scalar, 3>> inputs) noexcept { step(r.first, r.last, dt, inputs); }

    // Part `part` of `parts` of this crowd's agents (loco::partition with 16-agent granules).
    agent_range partition(std::size_t part, std::size_t parts) const noexcept { return loco::partition(size(), part, parts); }

private:
    const controller_type* m_ctrl;
    std::vector<context_type> m_contexts;
    std::vector<Scalar> m_arena;
    std::vector<Scalar> m_poses;
    std::vector<root_transform<Scalar>> m_roots;
    std::vector<locate_status> m_status;
    std::vector<unsigned> m_counter;
    std::size_t m_dofs = 0;
    unsigned m_pose_interval = 1;
};

}  // namespace loco

#endif
