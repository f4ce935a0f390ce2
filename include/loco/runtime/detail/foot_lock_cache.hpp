// The foot lock's fast path through the swing (runtime/foot_lock.hpp): foot_lock::stepping() and swing_progress()
// from the blend's swing structure that the agent's state keeps (foot_lock_state::swing, detail/foot_lock_swing.hpp),
// refilled when the blend's samples change. Included at the end of foot_lock.hpp; not a header to include alone.
#ifndef LOCO_RUNTIME_DETAIL_FOOT_LOCK_CACHE_HPP
#define LOCO_RUNTIME_DETAIL_FOOT_LOCK_CACHE_HPP

#include <loco/runtime/foot_lock.hpp>

#include <cstddef>
#include <cstdint>

namespace loco {

// The stepping set of blend b into sp (a stepping_set not yet taken, filled in place: a copy of it, written entry by entry and read back whole,
// would wait for those stores.)
template <class Scalar>
inline void foot_lock<Scalar>::cached_stepping(swing_cache& c, const blend_weights<Scalar>& b, stepping_set& sp) const noexcept {
    if (!c.holds(m_serial, b)) fill_swing_cache(c, b);
    sp.count = c.steps;
    for (int j = 0; j < c.steps; ++j) {
        const auto k = static_cast<std::size_t>(j);
        const auto slot = static_cast<std::size_t>(c.step_slot[k]);
        sp.sample[k] = b.samples[slot];
        sp.w[k] = b.weights[slot];
        sp.weight += b.weights[slot];
    }
}
// swing_progress from the cache that cached_stepping(c, b) has just checked, sp its stepping set. The stance test
// once per distinct set of stepping samples in stance at a boundary (their weights added in stepping_stance's
// order; a weight not in the set adds +0, which leaves the sum as it is, the sums starting at +0), the steps as
// bit masks over the boundaries, and the step that holds u found from the previous frame's (c.hint).
template <class Scalar>
inline bool foot_lock<Scalar>::cached_swing_progress(swing_cache& c, const blend_weights<Scalar>& b, const stepping_set& sp,
                                                     int foot, Scalar u, Scalar& done, Scalar& left) const noexcept {
    const std::size_t fi = foot == 0 ? 0 : 1;
    if (!c.ordered) return swing_progress(b, sp, foot, u, done, left);
    const int n = c.points[fi];
    if (n == 0) return false;
    const Scalar* pt = c.at[fi];
    const bool stands = !(sp.weight >= detail::gait_weight_min<Scalar>);
    const Scalar need = m_options.contact_threshold * sp.weight;
    unsigned on = 0;  // bit k: boundary k is in stance
    for (int i = 0; i < c.kinds[fi]; ++i) {
        const auto q = static_cast<std::size_t>(i);
        const unsigned m = c.kind_mask[fi][q];
        Scalar s = 0;
        for (std::size_t j = 0; j < 4; ++j) s += ((m >> j) & 1u) ? sp.w[j] : Scalar(0);
        on |= (stands || s >= need) ? unsigned(c.kind_points[fi][q]) : 0u;
    }
    if (on == 0) return false;
    // The last boundary at or before u (the boundaries are sorted): from the previous frame's.
    int j = c.hint[fi] < n ? c.hint[fi] : n - 1;
    if (j >= 0 && !(pt[j] <= u)) {
        do --j;
        while (j >= 0 && !(pt[j] <= u));
    } else {
        while (j + 1 < n && pt[j + 1] <= u) ++j;
    }
    c.hint[fi] = j;
    if (j < 0) j = n - 1;  // the step that holds u (swing_progress)
    // The first boundary in stance after j (circularly, j itself last) and the last one before it.
    const unsigned after = on & ~((2u << j) - 1u), before = on & ((1u << j) - 1u);
    const int end = detail::lowest_bit(after ? after : on);
    const int q = detail::highest_bit(before ? before : on);
    const int start = q + 1 < n ? q + 1 : 0;
    const auto wrap = [](Scalar x) { return x < Scalar(0) ? x + Scalar(1) : x; };
    done = wrap(u - pt[start]);
    left = wrap(pt[end] - u);
    return true;
}
template <class Scalar>
inline void foot_lock<Scalar>::fill_swing_cache(swing_cache& c, const blend_weights<Scalar>& b) const noexcept {
    c = swing_cache{};
    c.owner = m_serial;
    c.count = b.count;
    for (int i = 0; i < b.count && i < 4; ++i) {
        const auto k = static_cast<std::size_t>(i);
        c.samples[k] = b.samples[k];
        c.positive |= b.weights[k] > Scalar(0) ? 1u << i : 0u;
        const int sample = b.samples[k];
        if (sample < 0 || static_cast<std::size_t>(sample) >= m_lib->sample_count() || m_steady[static_cast<std::size_t>(sample)])
            continue;
        c.step_slot[static_cast<std::size_t>(c.steps++)] = static_cast<std::uint8_t>(i);
    }
    for (std::size_t fi = 0; fi < 2; ++fi) {
        const int n = contact_boundaries(b, fi, c.at[fi]);
        c.points[fi] = n;
        for (int k = 0; k < n; ++k) {
            const Scalar x = c.at[fi][static_cast<std::size_t>(k)];
            c.ordered = c.ordered && x == x;
            unsigned bits = 0;
            for (int j = 0; j < c.steps; ++j) {
                const int sample = b.samples[c.step_slot[static_cast<std::size_t>(j)]];
                for (const auto& iv : m_lib->sample(static_cast<std::size_t>(sample)).contacts[fi])
                    if (iv.contains(x)) {
                        bits |= 1u << j;
                        break;
                    }
            }
            int q = 0;
            while (q < c.kinds[fi] && c.kind_mask[fi][static_cast<std::size_t>(q)] != bits) ++q;
            if (q == c.kinds[fi]) c.kind_mask[fi][static_cast<std::size_t>(c.kinds[fi]++)] = static_cast<std::uint8_t>(bits);
            c.kind_points[fi][static_cast<std::size_t>(q)] |= static_cast<std::uint16_t>(1u << k);
        }
    }
}

}  // namespace loco

#endif
