// The foot lock's plain data: its options, the per-agent state and the per-frame report (runtime/foot_lock.hpp says
// what they mean). The controller's options, context and step report hold them, so controller.hpp includes this
// header and not the foot lock itself.
#ifndef LOCO_RUNTIME_FOOT_LOCK_TYPES_HPP
#define LOCO_RUNTIME_FOOT_LOCK_TYPES_HPP

#include <loco/runtime/detail/foot_lock_swing.hpp>

#include <array>
#include <cstdint>

namespace loco {

template <class Scalar>
struct foot_lock_options {
    bool enabled = false;                      // controller_options::foot_lock: on or off (foot_lock::create ignores it)
    Scalar contact_threshold = Scalar(0.5);    // blended stance indicator at or above this: stance, in (0, 1]
    Scalar release_time = Scalar(0.15);        // s, fade-out of the correction after lift-off or a release
    Scalar max_correction = Scalar(0.15);      // m, horizontal correction beyond which the lock is released
    Scalar max_reach = Scalar(0.995);          // fraction of thigh + shin length the ankle target may be from the hip
    Scalar support_hysteresis = Scalar(0.004); // m, the other point must be this much lower to become the support
    // m, depth of the sole below the toe joint's centre (the ball of the foot; anatomically about 2 cm). Sets the
    // heel point's height; used only when the foot lock is created (heel_proxy_offset).
    Scalar sole_depth = Scalar(0.02);
    // Swing clearance (the lift): m, how high above its last stance level a swinging toe joint is held while it moves
    // fast; 0 turns the lift off. The lift raises the whole foot (its world orientation kept) by
    // w (swing_clearance - h) when the animated toe is h < swing_clearance above that level, w = smoothstep of the
    // toe's horizontal speed from swing_speed to 2 swing_speed: a toe rolling off or landing (slow) is left alone.
    Scalar swing_clearance = Scalar(0.035);
    Scalar swing_speed = Scalar(1);            // m/s, where the lift starts to act (full at twice this speed)
    // m, how far the lock may raise a locked foot whose anchor is out of reach (the ankle target moved straight up
    // onto the reach sphere, the foot held over its anchor); a foot that would need more is released (reach).
    Scalar max_raise = Scalar(0.06);
    // Fraction of thigh + shin the ankle target may be from the hip horizontally for the raise to hold the foot;
    // farther, the lock is released (a raised foot far behind the hip would overstretch the stride).
    Scalar raise_reach = Scalar(0.53);
};

enum class foot_lock_mode : std::uint8_t {
    free,       // no correction: the animated leg is left untouched
    locked,     // stance: the support point is held at its anchor
    releasing,  // the last correction fades out
};

inline const char* to_string(foot_lock_mode m) noexcept {
    return m == foot_lock_mode::free ? "free" : (m == foot_lock_mode::locked ? "locked" : "releasing");
}

// Why a lock ended early (or none).
enum class foot_lock_release : std::uint8_t { none, stance_end, max_correction, reach };

template <class Scalar>
struct foot_lock_foot {
    foot_lock_mode mode = foot_lock_mode::free;
    bool stance = false;       // blended stance indicator of the last frame
    bool blocked = false;      // released early during this stance: no new lock before the next one
    bool toe_support = false;  // the support point is the toe joint (else the heel point)
    Scalar anchor[3] = {0, 0, 0};   // world position of the support point while locked, m
    Scalar offset[3] = {0, 0, 0};   // correction d at the release (world x, y, z), m: what fades out
    Scalar applied[3] = {0, 0, 0};  // correction applied at the last frame by the lock and its fade (no swing lift), m
    Scalar fade = 0;                // 1 while locked, smoothstep down to 0 while releasing
    Scalar release_elapsed = 0;     // s since the release
    foot_lock_release last_release = foot_lock_release::none;
    bool floor_valid = false;       // `floor` holds the toe joint's level of a stance
    bool toe_valid = false;         // `toe` holds the animated toe of the previous frame
    Scalar floor = 0;               // world z of the toe joint in the last stance (its lowest while locked), m
    Scalar hold_elapsed = 0;        // s the lock has held the toe since its stance ended
    Scalar settle = 0;              // vertical correction (<= 0) of the lock during its stance (the settle), m
    Scalar settle_elapsed = 0;      // s since the settle began to fade (the stance ended)
    bool raised = false;            // released early while raised: the rise is kept until the stance ends
    Scalar toe[2] = {0, 0};         // animated toe joint (world x, y) of the previous frame, m
};

// Per-agent state: fixed size, trivially copyable; reset() when the walker is teleported.
template <class Scalar>
struct foot_lock_state {
    std::array<foot_lock_foot<Scalar>, 2> feet{};  // [0] left, [1] right
    bool started = false;
    // The fast path's copy of what the current blend's samples say about the swings (the contact boundaries, which
    // samples step): refilled when the blend's samples change; the reference path does not read it.
    detail::foot_lock_swing_cache<Scalar> swing{};
    void reset() noexcept { *this = foot_lock_state{}; }
};

template <class Scalar>
struct foot_lock_report {
    std::array<foot_lock_mode, 2> mode{{foot_lock_mode::free, foot_lock_mode::free}};
    std::array<bool, 2> stance{{false, false}};
    std::array<Scalar, 2> correction{{0, 0}};  // |applied horizontal correction|, m
    std::array<Scalar, 2> lift{{0, 0}};        // swing clearance lift applied (vertical, m)
    std::array<foot_lock_release, 2> released{{foot_lock_release::none, foot_lock_release::none}};  // this frame
    bool applied = false;                      // false: nothing was done (bad input)
    bool paired = false;                       // this frame's IK ran both legs side by side (the fast path's lanes)
};

}  // namespace loco

#endif  // LOCO_RUNTIME_FOOT_LOCK_TYPES_HPP
