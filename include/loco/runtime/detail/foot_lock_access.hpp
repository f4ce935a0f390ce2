// The foot lock's test and benchmark access point (runtime/foot_lock.hpp): a frame on a chosen path, whether the
// fast path pairs the legs, the swing's progress on either path. Included at the end of foot_lock.hpp; not part of the
// API.
#ifndef LOCO_RUNTIME_DETAIL_FOOT_LOCK_ACCESS_HPP
#define LOCO_RUNTIME_DETAIL_FOOT_LOCK_ACCESS_HPP

#include <loco/runtime/foot_lock.hpp>

namespace loco {
namespace detail {
// The test and benchmark access point: a frame computed on path P (detail::foot_lock_path; the same contract as
// foot_lock::apply), and whether the fast path runs both legs side by side.
struct foot_lock_access {
    template <foot_lock_path P, class Scalar>
    static foot_lock_report<Scalar> apply_path(const foot_lock<Scalar>& fl, foot_lock_state<Scalar>& st,
                                               const blend_weights<Scalar>& b, Scalar phase, Scalar dt,
                                               const root_transform<Scalar>& root, span<Scalar> channels) noexcept {
        foot_lock_report<Scalar> rep;
        if constexpr (P == foot_lock_path::reference)
            fl.apply_reference(rep, st, b, phase, dt, root, channels);
        else
            fl.apply_path(rep, P, st, b, phase, dt, root, channels);
        return rep;
    }
    // Where foot `foot` is in its swing at registered phase u for blend b (foot_lock::swing_progress: done, left) and
    // the lift's height (swing_height), from the reference's stepping set and swing_progress, or, with `cache`, from
    // the fast path's (cached_stepping, cached_swing_progress on cache->swing, kept and refilled as apply() does).
    // out: {done, left, stepping weight, swing height}; returns swing_progress's result.
    template <class Scalar>
    static bool swing(const foot_lock<Scalar>& fl, foot_lock_state<Scalar>* cache, const blend_weights<Scalar>& b,
                      int foot, Scalar u, Scalar (&out)[4]) noexcept {
        typename foot_lock<Scalar>::stepping_set sp;
        bool r;
        out[0] = out[1] = Scalar(0);
        if (cache) {
            fl.cached_stepping(cache->swing, b, sp);
            r = fl.cached_swing_progress(cache->swing, b, sp, foot, u, out[0], out[1]);
        } else {
            sp = fl.stepping(b);
            r = fl.swing_progress(b, sp, foot, u, out[0], out[1]);
        }
        out[2] = sp.weight;
        out[3] = fl.swing_height(sp, foot, u);
        return r;
    }
    template <class Scalar>
    static bool paired(const foot_lock<Scalar>& fl) noexcept {
#if defined(LOCO_LANE_VECTORS)
        return fl.m_fast.paired();
#else
        (void)fl;
        return false;
#endif
    }
};
}  // namespace detail

}  // namespace loco

#endif
