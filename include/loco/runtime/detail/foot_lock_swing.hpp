// The foot lock's per-agent cache of a blend's swing structure (runtime/foot_lock.hpp, foot_lock_state::swing): what
// foot_lock::swing_progress derives from the blend's samples alone, kept from frame to frame while the blend holds
// the same samples (a smooth walk changes them a few times per second at most), so that the fast path's frame reads
// it instead of sorting the samples' contact boundaries again. The weights change every frame and are not cached:
// the fast path adds them with the cached stance flags in the reference's order, so its results are the
// reference's bit for bit (tests/runtime/test_foot_lock_fast.cpp).
#ifndef LOCO_RUNTIME_DETAIL_FOOT_LOCK_SWING_HPP
#define LOCO_RUNTIME_DETAIL_FOOT_LOCK_SWING_HPP

#include <loco/runtime/blend.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace loco {
namespace detail {

// The most contact boundaries (interval starts and ends, both feet counted apart) a blend's swing is read from.
constexpr int swing_points = 16;
static_assert(swing_points <= 16 && sizeof(unsigned) >= 4, "boundary sets as 16-bit masks");

// The index of the lowest and of the highest set bit of x (x != 0).
inline int lowest_bit(unsigned x) noexcept {
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_ctz(x);
#else
    int i = 0;
    while (!((x >> i) & 1u)) ++i;
    return i;
#endif
}
inline int highest_bit(unsigned x) noexcept {
#if defined(__GNUC__) || defined(__clang__)
    return 31 - __builtin_clz(x);
#else
    int i = 31;
    while (!((x >> i) & 1u)) --i;
    return i;
#endif
}

// A number that tells foot lock objects apart for foot_lock_swing_cache::owner: distinct for every create() of the
// process (copies of one foot lock share it), never 0.
inline std::uint64_t next_foot_lock_serial() noexcept {
    static std::atomic<std::uint64_t> next{0};
    return next.fetch_add(1, std::memory_order_relaxed) + 1;
}

// What the swing of each foot is read from, for one set of blend samples (the key: count, samples and which of them
// have a positive weight) of one foot lock (owner). Plain data of fixed size.
template <class Scalar>
struct foot_lock_swing_cache {
    std::uint64_t owner = 0;  // the serial of the foot lock that filled it; 0: empty
    int count = -1;           // the key: blend_weights::count, the first min(count, 4) samples, positive weights
    int samples[4] = {-1, -1, -1, -1};
    unsigned positive = 0;  // bit i: weights[i] > 0
    // The blend's stepping samples (not steady_sample), in blend order: their slots in blend_weights.
    int steps = 0;
    std::uint8_t step_slot[4] = {0, 0, 0, 0};
    // Per foot: the sorted distinct contact boundaries of the samples with a positive weight (at most swing_points),
    // and the distinct sets of stepping samples in stance at them (bit j: stepping sample j), with for each set
    // the boundaries that have it (bit k: boundary k).
    int points[2] = {0, 0};
    Scalar at[2][swing_points] = {};
    int kinds[2] = {0, 0};
    std::uint8_t kind_mask[2][swing_points] = {};
    std::uint16_t kind_points[2][swing_points] = {};
    bool ordered = true;    // no boundary is NaN (else the fast path takes the reference's swing_progress)
    int hint[2] = {-1, -1};  // per foot, the last boundary at or before the previous frame's phase (-1: none)

    // Whether the cache holds the structure of blend `b` for the foot lock of serial `serial`.
    bool holds(std::uint64_t serial, const blend_weights<Scalar>& b) const noexcept {
        if (owner != serial || count != b.count) return false;
        const int n = b.count < 4 ? b.count : 4;
        unsigned pos = 0;
        for (int i = 0; i < n; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (samples[k] != b.samples[k]) return false;
            pos |= b.weights[k] > Scalar(0) ? 1u << i : 0u;
        }
        return pos == positive;
    }
};

}  // namespace detail
}  // namespace loco

#endif
