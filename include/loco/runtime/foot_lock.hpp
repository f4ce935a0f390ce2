// Foot lock (issue 7): removes the stance foot slide of blended locomotion with two-bone IK. A self-contained job in
// the ozz style: loco::foot_lock<Scalar> is immutable (built once from the library, shareable across threads);
// loco::foot_lock_state<Scalar> is the per-agent state, plain data of fixed size (no heap); apply() is noexcept,
// allocates nothing and is deterministic. It runs AFTER the controller's step, on the pose the step wrote into the
// caller's buffer, and rewrites the hip, knee and ankle rotation channels of both legs in that same buffer.
//
// INTEGRATION. Usually through the controller: controller_options::foot_lock = true (controller::create reports a
// library the lock cannot work with); the controller then owns the foot lock, the context its state, and step()
// applies it (step_report::foot_lock). Run by hand (the same bits; for a pipeline that edits the pose in between):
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
//   stance   = sum_i w_i [phi in stance_i(foot)] >= options.contact_threshold: the library's per-sample contact
//              phases blended by the step's weights at the step's phase (blended_stance()).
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
//              bend (the natural way). When the support point changes (heel -> toe) the anchor is re-recorded so
//              that d is continuous.
//   release  = at the end of stance, or early when |d| > options.max_correction or the ankle target is farther from
//              the hip than options.max_reach x (thigh + shin) (the leg would have to stretch beyond reach; the lock is
//              released instead of hyper-extending, and not re-taken before the next stance). The last applied d then
//              fades out with a smoothstep over options.release_time seconds. A new lock taken while fading starts
//              from the current (corrected) foot position, so the correction eases in from what is applied: no pop at
//              lock or release. A target out of reach while fading is pulled back inside max_reach.
//   channels = hip: R_parent^T R_thigh'; knee: R_thigh'^T R_shin'; ankle: R_shin'^T R_foot (animated world foot);
//              each decomposed in the joint's own channel order, on the Euler solution and 2 pi branch closest to
//              the animated values, so channel values never jump.
// Cost (bench/bench_foot_lock.cpp): a free foot (most of the swing) costs the blended stance test only. A locked or
//   fading foot computes only its own chain root -> ankle (not the whole skeleton); the sines and cosines of that
//   chain's rotation channels come from one batched polynomial evaluation (detail::fast_sincos), the IK deltas are
//   rotation matrices from two vectors (Rodrigues, no trigonometry: detail::two_bone_ik_rotations), and the nine Euler
//   angles of hip, knee and ankle of both legs one lane batch (detail::euler_args, detail::euler_nearest_batch: one
//   polynomial atan2 per angle of its argument rotated by the animated angle, so the result is already on the
//   branch nearest the animation; the middle angle as atan2(sin b, cos b), no asin). Both match the C library to a
//   few ulp (tested); the stance test reads a flat table of the library's stance intervals made by create() (both
//   feet in the lanes of a vector, no branch). When the two legs have the same chain (foot_lock::paired(); g++ and
//   clang), their forward kinematics and IK run side by side in the two lanes of a 16-byte vector (detail::pair_v)
//   whenever a leg is active, the same operations in the same order as one leg at a time (bit-identical where no
//   multiply-add is contracted; tested); a frame in which a solving leg meets one of the IK's degenerate cases takes
//   the per-leg path (foot_lock_path). The sin/cos batch is laid out as the Euler batch's rows (lane 2 joint + leg)
//   and, without joints above the hip, built in registers from the channels, and the paired path's Euler arguments
//   are shuffled into those rows in registers: no scalar stores read back as vectors (store-forwarding stalls). The
//   lane loops run as vector code on SSE2 and AVX2 targets and at -O2 too: with g++ and clang they are written on
//   GNU vector types (LOCO_LANE_VECTORS); the portable loops (other compilers, LOCO_NO_LANE_VECTORS) have no integer
//   arithmetic or control flow in the sin/cos loop, so -O3 vectorises that one anywhere.
//   foot_points() keeps std::sin/cos, so the tests and offline/quality.hpp measure the result with an independent
//   evaluation.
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
#include <loco/core/strict_fp.hpp>
#include <loco/runtime/blend.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#if defined(__GNUC__) && !defined(LOCO_NO_LANE_VECTORS) && defined(__SSE2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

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

// How foot_lock::apply_path() computes a frame (apply() is automatic; the others are for tests and benchmarks).
enum class foot_lock_path : std::uint8_t {
    automatic,        // both legs side by side in the lanes of a vector when foot_lock::paired() (also when only one
                      // of them is active: the other's lanes are computed and not used), else one after the other
    per_leg,          // the legs one after the other (the reference of the paired path)
    paired_fallback,  // paired forward kinematics, then the per-leg IK: what a paired frame does when a solving leg
                      // meets a degenerate case of the IK
};

template <class Scalar>
struct foot_lock_foot {
    foot_lock_mode mode = foot_lock_mode::free;
    bool stance = false;       // blended stance indicator of the last frame
    bool blocked = false;      // released early during this stance: no new lock before the next one
    bool toe_support = false;  // the support point is the toe joint (else the heel point)
    Scalar anchor[3] = {0, 0, 0};   // world position of the support point while locked, m
    Scalar offset[2] = {0, 0};      // horizontal correction d (world x, y), m
    Scalar applied[2] = {0, 0};     // correction applied at the last frame, m
    Scalar fade = 0;                // 1 while locked, smoothstep down to 0 while releasing
    Scalar release_elapsed = 0;     // s since the release
    foot_lock_release last_release = foot_lock_release::none;
};

// Per-agent state: fixed size, trivially copyable; reset() when the walker is teleported.
template <class Scalar>
struct foot_lock_state {
    std::array<foot_lock_foot<Scalar>, 2> feet{};  // [0] left, [1] right
    bool started = false;
    void reset() noexcept { *this = foot_lock_state{}; }
};

template <class Scalar>
struct foot_lock_report {
    std::array<foot_lock_mode, 2> mode{{foot_lock_mode::free, foot_lock_mode::free}};
    std::array<bool, 2> stance{{false, false}};
    std::array<Scalar, 2> correction{{0, 0}};  // |applied horizontal correction|, m
    std::array<foot_lock_release, 2> released{{foot_lock_release::none, foot_lock_release::none}};  // this frame
    bool applied = false;                      // false: nothing was done (bad input)
    bool paired = false;  // this frame's IK ran in the lanes of the paired path (foot_lock::paired(), run_legs)
};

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
// the 2 pi branch nearest `near`; returns the one closest to `near`. (Reference version with the C library's
// asin/atan2; the per-frame path uses euler_batch below.)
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

// ---- Batched polynomial trigonometry for the foot lock's per-frame path -----------------------------------------
// Branch-free lane loops (a compiler can vectorise them), deterministic (IEEE arithmetic in round-to-nearest mode),
// no table, no allocation. Accuracy against the C library is checked in tests/quality/test_foot_lock.cpp (a few ulp).
//   sin, cos: x = k pi/2 + y, k = round(2x/pi), y = x - k p1 - k p2 - k p3 (Cody-Waite: p1 + p2 + p3 = pi/2 and p1,
//             p2 carry 12 (float) / 30 (double) mantissa bits, so k p1 and k p2 are exact for |x| <= fast_trig_limit),
//             |y| <= pi/4; with t = y^2, sin y = y + y t S(t) and cos y = 1 + t C(t), S and C the Chebyshev fits
//             (mpmath.chebyfit) of (sin(sqrt t)/sqrt t - 1)/t and (cos(sqrt t) - 1)/t on t in [0, (pi/4)^2] with 3 and 4
//             (float; fit errors 2.0e-8, 3.1e-10, i.e. < 1.3e-8 resp. 2e-10 of the result) or 6 and 7 (double; 2.0e-17,
//             2.0e-19: < 1.3e-17 resp. 1.3e-19) coefficients, one or two fewer than Taylor series of the same accuracy;
//             the quadrant k mod 4 swaps and negates them. |x| > fast_trig_limit or non-finite: std::sin/std::cos.
//             S and C evaluated as poly_estrin (pairs of terms, then Horner in t^2).
//   atan2:    r = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; for r > tan(pi/8), atan r = pi/4 + atan((r - 1)/(r + 1)),
//             so that the argument z (one division: (min - max)/(min + max)) has |z| <= tan(pi/8); atan z = z P(z^2), P the Chebyshev fit (mpmath.chebyfit)
//             of atan(sqrt t)/sqrt t on t in [0, tan^2(pi/8)] with 6 (float; fit error 6.2e-10) or 12 (double;
//             1.3e-18) coefficients (poly_estrin); then the octant (pi/2 - a when |y| > |x|, pi - a when x < 0, -a when
//             y < 0) as one multiply-add, base +- z P (atan2_octant).
template <class Scalar>
struct fast_trig;
template <>
struct fast_trig<float> {
    static constexpr float p1 = 0x1.92p+0f, p2 = 0x1.fb4p-12f, p3 = 7.54978995e-8f;
    static constexpr float round_magic = 0x1.8p+23f;  // (v + m) - m rounds |v| < 2^22 to an integer
    static constexpr int sin_terms = 3, cos_terms = 4, atan_terms = 6;
    static constexpr double sin_coef[3] = {-0.1666666466231437862, 0.00833274827062974948488, -0.000195878908804123857859};
    static constexpr double cos_coef[4] = {-0.499999999691193105966, 0.0416666506445170328879, -0.00138875891556005750001,
                                           0.000024463788293265744293};
};
template <>
struct fast_trig<double> {
    static constexpr double p1 = 0x1.921fb54p+0, p2 = 0x1.10b46118p-30, p3 = 0x1.313198a2e037p-61;
    static constexpr double round_magic = 0x1.8p+52;
    static constexpr int sin_terms = 6, cos_terms = 7, atan_terms = 12;
    static constexpr double sin_coef[6] = {-0.166666666666666646235,     0.00833333333333094848555,
                                           -0.00019841269836758574323,   0.00000275573161025524401188,
                                           -2.50511318450036244168e-8,   1.59181292948666086668e-10};
    static constexpr double cos_coef[7] = {-0.499999999999999999803,    0.0416666666666666353886,
                                           -0.00138888888888807750621,  0.0000248015872936934577436,
                                           -2.75573155663418970009e-7,  2.08758867380470516783e-9,
                                           -1.1367998654022493617e-11};
};
constexpr double fast_atan_coef_float[6] = {0.999999999371228156, -0.333333068930485128, 0.199981830410832056,
                                            -0.142395326696489746, 0.105698288064144481,  -0.0602630522765845910};
constexpr double fast_atan_coef_double[12] = {
    0.999999999999999998737,  -0.333333333333331211634, 0.199999999999408914622,  -0.14285714279250244942,
    0.111111107449196582369,  -0.0909089680906402707612, 0.0769204533090222495211, -0.0666295181362919008814,
    0.0584687829733087252005, -0.0503510245660155184283, 0.037965257453865936236,  -0.0178053972054194452284};

// p = c[0] + c[1] t + ... + c[N - 1] t^(N - 1), the first levels of Estrin's scheme: the pairs q_i = c[2 i] + c[2 i + 1] t
// (independent), then Horner's rule in t^2 over the pairs; with 12 terms the pairs of pairs r_j = q_2j + t^2 q_2j+1,
// then Horner in t^4 over those. The dependency chain is 3 to 4 multiply-adds deep instead of Horner's N - 1 (12
// terms: 4 instead of 11), which the foot lock's frame waits on at its end (atan2) and its start (sin/cos). No higher
// power than t^2 (t^4 for 12 terms, double only) is formed: with t = z^2 or y^2, float z^8 would be subnormal below
// |z| = 1.7e-5 — a joint whose angle the IK barely changes — and x86 computes subnormal results in a slow microcode
// assist (measured: +18 ns a frame with a t^4 term in float atan2). The same expression tree for scalars and lane
// blocks (T: Scalar or a GNU vector of Scalar), so both give the same bits where the compiler contracts alike.
template <int N, class Scalar, class T>
EIGEN_ALWAYS_INLINE void poly_estrin(const T& t, const double* c, T& p) noexcept {
    static_assert(N >= 2 && N <= 12, "poly_estrin: 2 to 12 terms");
    const T t2 = t * t;
    if constexpr (N == 12) {
        const T q0 = Scalar(c[1]) * t + Scalar(c[0]), q1 = Scalar(c[3]) * t + Scalar(c[2]),
                q2 = Scalar(c[5]) * t + Scalar(c[4]), q3 = Scalar(c[7]) * t + Scalar(c[6]),
                q4 = Scalar(c[9]) * t + Scalar(c[8]), q5 = Scalar(c[11]) * t + Scalar(c[10]);
        const T t4 = t2 * t2;
        const T r0 = t2 * q1 + q0, r1 = t2 * q3 + q2, r2 = t2 * q5 + q4;
        p = t4 * (t4 * r2 + r1) + r0;
    } else {
        // The highest pair (or the last coefficient alone, N odd), then down to q_0.
        constexpr int top = (N - 1) / 2;
        T acc = (N % 2 == 1) ? (T{} + Scalar(c[N - 1])) : (Scalar(c[N - 1]) * t + Scalar(c[N - 2]));
        for (int i = top - 1; i >= 0; --i) acc = t2 * acc + (Scalar(c[2 * i + 1]) * t + Scalar(c[2 * i]));
        p = acc;
    }
}

// Lanes of one batch: the lane loops have this fixed trip count (buffers are padded to a multiple of it).
constexpr std::size_t trig_lanes = 8;
// |x| (radians) above which fast_sincos uses the C library.
constexpr double fast_trig_limit = 1000;

// Float: below this |y| (2^-20) sin y rounds to y and cos y to 1, and y^3 would be subnormal for |y| < 2^-42 (a
// knee channel of 1e-18 rad, say), which x86 computes in a slow microcode assist; fast_sincos then takes y^2 = 0
// (y * 0 keeps the sign of zero), with the same results. Double: not needed (|y| < 1e-103).
template <class Scalar>
constexpr Scalar fast_trig_tiny = Scalar(0x1p-20);

// v rounded to the nearest integer (ties to even) for |v| < 2^22 (float) / 2^51 (double).
template <class Scalar>
inline Scalar round_small(Scalar v) noexcept {
    constexpr Scalar m = fast_trig<Scalar>::round_magic;
    return (v + m) - m;
}

// Whether all trig_lanes values of a lane block are finite with |x| <= fast_trig_limit (fast_sincos' range).
template <class Scalar>
inline bool in_fast_trig_range(const Scalar* x) noexcept {
    bool out = false;
    for (std::size_t l = 0; l < trig_lanes; ++l) out |= !(std::abs(x[l]) <= Scalar(fast_trig_limit));
    return !out;
}

#if defined(__GNUC__) && !defined(LOCO_NO_LANE_VECTORS)
// GNU vector types (g++, clang): the portable loops' operations, element-wise IEEE arithmetic (bit-identical results
// unless the compiler contracts a multiply-add differently; tests/quality/test_foot_lock.cpp compares both). ?: on
// them is a blend (both sides are computed), which is what lets SSE2 and AVX2 targets run these loops as vector code:
// g++ will not if-convert the portable loops' selects there (their arithmetic could raise FP exceptions), only with
// AVX-512 masks. Values are only held in locals (never passed or returned by value: no ABI dependence, -Wpsabi).
// Define LOCO_NO_LANE_VECTORS to use the portable loops.
#define LOCO_LANE_VECTORS 1
// Blocks of the target's vector width (32 bytes with AVX: 8 float or 4 double lanes; else 16 bytes: SSE2, NEON; a
// block wider than the registers would be split element-wise by g++); a lane block of trig_lanes scalars is one or
// more of them.
#if defined(__AVX__)
constexpr std::size_t lane_bytes = 32;
#else
constexpr std::size_t lane_bytes = 16;
#endif
// Double with AVX-512: a row of trig_lanes doubles is one 64-byte register (half the instructions of two 32-byte
// blocks); float rows of 8 lanes are one 32-byte block already.
#if defined(__AVX512F__)
constexpr std::size_t lane_bytes_double = 64;
#else
constexpr std::size_t lane_bytes_double = lane_bytes;
#endif
template <class Scalar>
struct lane_block;
template <>
struct lane_block<float> {
    typedef float type __attribute__((vector_size(lane_bytes)));
    typedef std::int32_t bits __attribute__((vector_size(lane_bytes)));
    static constexpr std::size_t width = lane_bytes / sizeof(float);
};
template <>
struct lane_block<double> {
    typedef double type __attribute__((vector_size(lane_bytes_double)));
    typedef std::int64_t bits __attribute__((vector_size(lane_bytes_double)));
    static constexpr std::size_t width = lane_bytes_double / sizeof(double);
};
static_assert(trig_lanes % lane_block<double>::width == 0 && trig_lanes % lane_block<float>::width == 0,
              "a lane block is a whole number of vector blocks");
#if defined(__AVX512F__) && (defined(__clang__) || __GNUC__ >= 12)
// Float with AVX-512: two 8-lane float blocks side by side in one 64-byte register (wide_block), for the foot
// lock's sin/cos batch of three rows (rows 0 and 1 in one): the same lane-wise arithmetic in two thirds of the
// instructions (float lane blocks stay 8 lanes, the rows' width). (The Euler batch's rows 0 and 2 joined the same
// way made the frame slower: the shuffles sit on its last stage.)
#define LOCO_WIDE_FLOAT 1
typedef float wide_block __attribute__((vector_size(64)));
#endif
// Helpers take and give lane blocks by reference only (a vector passed or returned by value would depend on the
// target's ABI, -Wpsabi).
template <class V, class Scalar>
EIGEN_ALWAYS_INLINE void lane_load(V& v, const Scalar* p) noexcept {
    std::memcpy(&v, p, sizeof(V));
}
template <class V, class Scalar>
EIGEN_ALWAYS_INLINE void lane_store(Scalar* p, const V& v) noexcept {
    std::memcpy(p, &v, sizeof(V));
}
// The lane helpers below take any GNU vector V of Scalar (a lane block, or float's 16-lane wide_block).
// r = |v| by clearing the sign bits (as std::abs).
template <class Scalar, class V>
EIGEN_ALWAYS_INLINE void lane_abs(V& r, const V& v) noexcept {
    using B = decltype(V{} < V{});
    const V zero{};
    const B sign = (B)(-zero);  // -0: only the sign bits set
    r = (V)((B)v & ~sign);
}
// r = round_small(v) lane-wise.
template <class Scalar, class V>
EIGEN_ALWAYS_INLINE void lane_round_small(V& r, const V& v) noexcept {
    constexpr Scalar m = fast_trig<Scalar>::round_magic;
    r = (v + m) - m;
}

// Whether any lane of a mask (of a lane block, or a wide_block) is set.
template <class Scalar, class B>
EIGEN_ALWAYS_INLINE bool lane_any(const B& m) noexcept {
#if defined(__AVX__)
    if constexpr (sizeof(B) == 32) return _mm256_testz_si256((__m256i)m, (__m256i)m) == 0;
#endif
#if defined(__AVX512F__)
    if constexpr (sizeof(B) == 64) return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) != 0;
#endif
#if defined(__SSE4_1__)
    if constexpr (sizeof(B) == 16) return _mm_testz_si128((__m128i)m, (__m128i)m) == 0;
#endif
    std::uint64_t w[sizeof(B) / sizeof(std::uint64_t)];
    std::memcpy(w, &m, sizeof(B));
    std::uint64_t any = 0;
    for (const std::uint64_t u : w) any |= u;
    return any != 0;
}
// in_fast_trig_range on lane blocks: no lane with |x| > fast_trig_limit or NaN.
template <class Scalar>
EIGEN_ALWAYS_INLINE bool lane_in_fast_trig_range(const Scalar* x) noexcept {
    using V = typename lane_block<Scalar>::type;
    using B = typename lane_block<Scalar>::bits;
    B out{};
    for (std::size_t o = 0; o < trig_lanes; o += lane_block<Scalar>::width) {
        V v, a;
        lane_load(v, x + o);
        lane_abs<Scalar>(a, v);
        out |= ~(a <= Scalar(fast_trig_limit));
    }
    return !lane_any<Scalar>(out);
}

// The two legs side by side (the foot lock's paired path, foot_lock::run_legs): lane 0 the left leg, lane 1 the
// right one, in a 16-byte vector (float: lanes 2 and 3 repeat 0 and 1, so that every lane holds a leg's value).
template <class Scalar>
struct leg_pair;
template <>
struct leg_pair<float> {
    typedef float type __attribute__((vector_size(16)));
};
template <>
struct leg_pair<double> {
    typedef double type __attribute__((vector_size(16)));
};
template <class Scalar>
using pair_v = typename leg_pair<Scalar>::type;
template <class Scalar>
using pair_mask = decltype(pair_v<Scalar>{} < pair_v<Scalar>{});
// v = (p[0], p[1]) in lanes 0 and 1 (and repeated).
// One load: float, the 8 bytes of p[0], p[1] as one double broadcast to both halves (movddup); double, 16 bytes.
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_load(pair_v<Scalar>& v, const Scalar* p) noexcept {
    if constexpr (sizeof(Scalar) == sizeof(float)) {
        typedef double two_double __attribute__((vector_size(16)));
        double t;
        std::memcpy(&t, p, sizeof(double));
        const two_double b = {t, t};
        std::memcpy(&v, &b, sizeof(v));
    } else {
        std::memcpy(&v, p, sizeof(v));
    }
}
// v = (a, b), built in registers (two scalars just stored and read back as one vector would stall the load).
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_load(pair_v<Scalar>& v, Scalar a, Scalar b) noexcept {
    if constexpr (sizeof(Scalar) == sizeof(float))
        v = pair_v<Scalar>{a, b, a, b};
    else
        v = pair_v<Scalar>{a, b};
}
// x read with a load of its own: the compiler may not merge it with its neighbours into one wider load (which, over
// fields just written one by one, would wait for those stores to reach the cache instead of taking their values).
template <class T>
EIGEN_ALWAYS_INLINE T separate_load(const T& x) noexcept {
    return *static_cast<const volatile T*>(&x);
}
// v = (x, x).
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_splat(pair_v<Scalar>& v, Scalar x) noexcept {
    if constexpr (sizeof(Scalar) == sizeof(float))
        v = pair_v<Scalar>{x, x, x, x};
    else
        v = pair_v<Scalar>{x, x};
}
// v = the pair_width scalars at p (a table stored with its lanes already repeated).
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_load_full(pair_v<Scalar>& v, const Scalar* p) noexcept {
    std::memcpy(&v, p, sizeof(v));
}
// r = sqrt(v) lane-wise (correctly rounded, as std::sqrt).
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_sqrt(pair_v<Scalar>& r, const pair_v<Scalar>& v) noexcept {
#if defined(__SSE2__)
    if constexpr (sizeof(Scalar) == sizeof(float))
        r = (pair_v<Scalar>)_mm_sqrt_ps((__m128)v);
    else
        r = (pair_v<Scalar>)_mm_sqrt_pd((__m128d)v);
#else
    pair_load<Scalar>(r, std::sqrt(v[0]), std::sqrt(v[1]));
#endif
}
// Whether lane 0 or 1 of a mask is set (float: lanes 2 and 3, the repeats, are not looked at unless AllLanes: they
// then hold a second matrix's lanes, euler_args_packed).
template <class Scalar, bool AllLanes = false>
EIGEN_ALWAYS_INLINE bool pair_any(const pair_mask<Scalar>& m) noexcept {
#if defined(__SSE4_1__)
    if constexpr (sizeof(Scalar) == sizeof(float) && !AllLanes) {
        const __m128i low = _mm_set_epi32(0, 0, -1, -1);
        return _mm_testz_si128((__m128i)m, low) == 0;
    } else {
        return _mm_testz_si128((__m128i)m, (__m128i)m) == 0;
    }
#else
    if constexpr (AllLanes && sizeof(Scalar) == sizeof(float)) return (m[0] | m[1] | m[2] | m[3]) != 0;
    return (m[0] | m[1]) != 0;
#endif
}
#if defined(__AVX__) && (defined(__clang__) || __GNUC__ >= 12)
// One matrix column of both legs in one register, lanes (row 0 left, row 0 right, row 1 left, row 1 right, row 2
// left, row 2 right, -, -), for foot_lock::col_fk: float with AVX (32 bytes), double with AVX-512 (64 bytes).
#define LOCO_COL_FK 1
template <class Scalar>
struct col_block;
template <>
struct col_block<float> {
    typedef float type __attribute__((vector_size(32)));
    static constexpr bool available = true;
};
template <>
struct col_block<double> {
    typedef double type __attribute__((vector_size(64)));
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    static constexpr bool available = true;
#else
    static constexpr bool available = false;  // two registers (or no 128-bit broadcast): no gain over the pairs
#endif
};
// v = (p[0], p[1]) in every pair of lanes: a cosine or sine of both legs from the sin/cos batch, or an offset
// component of both legs from a pair_width table (whose first two lanes are left, right).
// One broadcast load (vbroadcastsd, vbroadcastf64x2: no shuffle).
template <class Scalar>
EIGEN_ALWAYS_INLINE void col_broadcast(typename col_block<Scalar>::type& v, const Scalar* p) noexcept {
    if constexpr (sizeof(Scalar) == sizeof(float)) {
        v = (typename col_block<Scalar>::type)_mm256_broadcast_sd(reinterpret_cast<const double*>(p));
    } else {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
        v = (typename col_block<Scalar>::type)_mm512_maskz_broadcast_f64x2(0xff, _mm_loadu_pd(reinterpret_cast<const double*>(p)));
#else
        v = typename col_block<Scalar>::type{} + p[0];  // not used (col_block<double>::available is false)
#endif
    }
}
#endif
#endif

// s[i] = sin x[i], c[i] = cos x[i]; n a multiple of trig_lanes. The portable lane loop has no control flow and no
// integer arithmetic (the quadrant comes from r = k - 4 round(k / 4) in {-2, ..., 2}, k mod 4 = r mod 4), so that
// compilers vectorise it without masked instructions (SSE2, AVX2 as well as AVX-512) at -O3; fast_sincos below is
// the same arithmetic on GNU vector types where the compiler has them (vector code at -O2 as well).
template <class Scalar>
void fast_sincos_portable(const Scalar* x, Scalar* s, Scalar* c, std::size_t n) noexcept {
    using F = fast_trig<Scalar>;
    constexpr Scalar two_over_pi = Scalar(0.636619772367581343075535053490057448);
    constexpr Scalar tiny_y = fast_trig_tiny<Scalar>;
    for (std::size_t b = 0; b < n; b += trig_lanes) {
        if (!in_fast_trig_range(x + b)) {  // huge or non-finite input in this block: the C library
            for (std::size_t l = 0; l < trig_lanes; ++l) {
                s[b + l] = std::sin(x[b + l]);
                c[b + l] = std::cos(x[b + l]);
            }
            continue;
        }
        for (std::size_t l = 0; l < trig_lanes; ++l) {
            const Scalar v = x[b + l];
            const Scalar k = round_small(v * two_over_pi);
            Scalar y = v - k * F::p1;
            y -= k * F::p2;
            y -= k * F::p3;
            const Scalar yc = sizeof(Scalar) == sizeof(float) && std::abs(y) < tiny_y ? y * Scalar(0) : y;
            const Scalar z = yc * yc;
            Scalar ps, pc;
            poly_estrin<F::sin_terms, Scalar>(z, F::sin_coef, ps);
            poly_estrin<F::cos_terms, Scalar>(z, F::cos_coef, pc);
            const Scalar sp = y + yc * z * ps;
            const Scalar cp = Scalar(1) + z * pc;
            const Scalar r = k - Scalar(4) * round_small(k * Scalar(0.25));  // quadrant k mod 4 as -2 .. 2
            const bool odd = std::abs(std::abs(r) - Scalar(1)) < Scalar(0.5);  // r = -1, 1: quadrants 1, 3 swap
            const Scalar ss = odd ? cp : sp;
            const Scalar cc = odd ? sp : cp;
            s[b + l] = ss * (std::abs(r - Scalar(0.5)) > Scalar(1) ? Scalar(-1) : Scalar(1));  // r = -2, -1, 2: q 2, 3
            c[b + l] = cc * (std::abs(r + Scalar(0.5)) > Scalar(1) ? Scalar(-1) : Scalar(1));  // r = -2, 1, 2: q 1, 2
        }
    }
}

#if defined(LOCO_LANE_VECTORS)
// fast_sincos_portable's arithmetic on one lane block v (in range: lane_in_fast_trig_range), or a wide_block.
template <class Scalar, class V>
EIGEN_ALWAYS_INLINE void lane_sincos(const V& v, V& so, V& co) noexcept {
    using F = fast_trig<Scalar>;
    constexpr Scalar two_over_pi = Scalar(0.636619772367581343075535053490057448);
    constexpr Scalar tiny_y = fast_trig_tiny<Scalar>;
    V k, k4;
    lane_round_small<Scalar>(k, v * two_over_pi);
    V y = v - k * F::p1;
    y -= k * F::p2;
    y -= k * F::p3;
    V yc = y;
    if constexpr (sizeof(Scalar) == sizeof(float)) {
        V ay;
        lane_abs<Scalar>(ay, y);
        yc = ay < tiny_y ? y * Scalar(0) : y;
    }
    const V z = yc * yc;
    V ps, pc;
    poly_estrin<F::sin_terms, Scalar>(z, F::sin_coef, ps);
    poly_estrin<F::cos_terms, Scalar>(z, F::cos_coef, pc);
    const V sp = y + yc * z * ps;
    const V cp = Scalar(1) + z * pc;
    lane_round_small<Scalar>(k4, k * Scalar(0.25));
    const V r = k - Scalar(4) * k4;
    V ar, odd_test, sin_test, cos_test;
    lane_abs<Scalar>(ar, r);
    lane_abs<Scalar>(odd_test, ar - Scalar(1));
    lane_abs<Scalar>(sin_test, r - Scalar(0.5));
    lane_abs<Scalar>(cos_test, r + Scalar(0.5));
    const auto odd = odd_test < Scalar(0.5);
    const V ss = odd ? cp : sp, cc = odd ? sp : cp;
    so = sin_test > Scalar(1) ? -ss : ss;
    co = cos_test > Scalar(1) ? -cc : cc;
}
#endif

// fast_sincos_portable's arithmetic on lane blocks (GNU vector types where available); the C library for a whole lane
// block of trig_lanes with a huge or non-finite input, as there.
template <class Scalar>
void fast_sincos(const Scalar* x, Scalar* s, Scalar* c, std::size_t n) noexcept {
#if defined(LOCO_LANE_VECTORS)
    using V = typename lane_block<Scalar>::type;
    for (std::size_t b = 0; b < n; b += trig_lanes) {
        if (!lane_in_fast_trig_range<Scalar>(x + b)) {  // the portable loop's C-library block
            fast_sincos_portable<Scalar>(x + b, s + b, c + b, trig_lanes);
            continue;
        }
        for (std::size_t o = 0; o < trig_lanes; o += lane_block<Scalar>::width) {
            V v, so, co;
            lane_load(v, x + b + o);
            lane_sincos<Scalar>(v, so, co);
            lane_store(s + b + o, so);
            lane_store(c + b + o, co);
        }
    }
#else
    fast_sincos_portable<Scalar>(x, s, c, n);
#endif
}

// Float: below this |z| (2^-20) atan z rounds to z (z^3 / 3 < 2^-41 z), and poly_estrin's t^2 = z^4 would be subnormal for
// |z| < 3.4e-10 (the argument of a joint the IK leaves as it is); fast_atan2 then takes t = z^2 = 0 (z * 0 keeps
// the sign of zero), with the same results. Double: not needed (z^8 subnormal only below |z| = 1e-38).
template <class Scalar>
constexpr Scalar atan_tiny = Scalar(0x1p-20);

// atan2's octant, folded into one multiply-add at the end: with a = atan z (z = mn/mx, or for mn/mx > tan(pi/8)
// z = (mn - mx)/(mn + mx), so that atan(mn/mx) = pi/4 + a), the principal value is base + s a: base in {0, pi/4,
// pi/2, 3pi/4, pi} (correctly rounded constants) from the octant's tests, s = -1 when an odd number of |y| > |x|,
// x < 0, y < 0 hold, and base negated for y < 0 — instead of four dependent corrections (+ pi/4, pi/2 - v, pi - v,
// -v) after the polynomial.
// tan(pi/8): atan2's reduction threshold.
template <class Scalar>
constexpr Scalar atan2_tan_pi_8 = Scalar(0.414213562373095048801688724209698079);

template <class Scalar>
struct atan2_octant {
    Scalar quarter_pi = Scalar(0.785398163397448309615660845819875721);
    Scalar three_quarter_pi = Scalar(2.35619449019234492884698253745962716);
};

// a[i] = atan2(y[i], x[i]) in [-pi, pi]; n a multiple of trig_lanes. atan2(0, 0) = 0. The portable lane loop: g++
// vectorises it only where it can mask the arithmetic of its selects (AVX-512); fast_atan2 below is the same
// arithmetic on GNU vector types where the compiler has them.
template <class Scalar>
void fast_atan2_portable(const Scalar* y, const Scalar* x, Scalar* a, std::size_t n) noexcept {
    using T = scalar_traits<Scalar>;
    constexpr int terms = fast_trig<Scalar>::atan_terms;
    constexpr const double* coef = terms == 6 ? fast_atan_coef_float : fast_atan_coef_double;
    constexpr Scalar tan_pi_8 = atan2_tan_pi_8<Scalar>;
    constexpr atan2_octant<Scalar> c{};
    for (std::size_t b = 0; b < n; b += trig_lanes)
        for (std::size_t l = 0; l < trig_lanes; ++l) {
            const Scalar yy = y[b + l], xx = x[b + l];
            const Scalar ax = std::abs(xx), ay = std::abs(yy);
            const Scalar mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
            // z = r or (r - 1)/(r + 1) with r = mn/mx.
            const bool big = mn > tan_pi_8 * mx;
            const Scalar z = mx > Scalar(0) ? (big ? (mn - mx) / (mn + mx) : mn / mx) : Scalar(0);
            const Scalar t = sizeof(Scalar) == sizeof(float) && std::abs(z) < atan_tiny<Scalar> ? z * Scalar(0) : z * z;
            Scalar p;
            poly_estrin<terms, Scalar>(t, coef, p);
            // atan z = z p; the octant as base + (+-1) atan z (atan2_octant).
            const bool y_major = ay > ax, x_neg = xx < Scalar(0), y_neg = yy < Scalar(0);
            const Scalar base = big ? (x_neg ? c.three_quarter_pi : c.quarter_pi)
                                    : (y_major ? T::half_pi : (x_neg ? T::pi : Scalar(0)));
            const Scalar zs = (y_major != x_neg) != y_neg ? -z : z;
            a[b + l] = (y_neg ? -base : base) + zs * p;
        }
}

#if defined(LOCO_LANE_VECTORS)
// p = P(z^2) with atan z = z p (fast_atan2_portable's polynomial; t = z 0 below atan_tiny in float), lane-wise:
// shared by lane_atan2 and lane_atan2_small, so that both give the same bits for the same z.
template <class Scalar, class V>
EIGEN_ALWAYS_INLINE void lane_atan_poly(const V& z, V& p) noexcept {
    constexpr int terms = fast_trig<Scalar>::atan_terms;
    constexpr const double* coef = terms == 6 ? fast_atan_coef_float : fast_atan_coef_double;
    V t = z * z;
    if constexpr (sizeof(Scalar) == sizeof(float)) {  // atan_tiny
        V az;
        lane_abs<Scalar>(az, z);
        t = az < atan_tiny<Scalar> ? z * Scalar(0) : t;
    }
    poly_estrin<terms, Scalar>(t, coef, p);
}
// fast_atan2_portable's arithmetic on one lane block (or a wide_block): v = atan2(yy, xx).
template <class Scalar, class V>
EIGEN_ALWAYS_INLINE void lane_atan2(const V& yy, const V& xx, V& v) noexcept {
    using T = scalar_traits<Scalar>;
    constexpr Scalar tan_pi_8 = atan2_tan_pi_8<Scalar>;
    constexpr atan2_octant<Scalar> c{};
    V ax, ay;
    lane_abs<Scalar>(ax, xx);
    lane_abs<Scalar>(ay, yy);
    const auto x_major = ax > ay;
    const V mx = x_major ? ax : ay, mn = x_major ? ay : ax;
    const auto big = mn > tan_pi_8 * mx;
    // No 0/0 computed: mx = 0 divides by 1. Float: both quotients, so that neither division waits for `big` (double:
    // one, its divisions are slow enough that a second one costs more than the wait).
    const auto positive = mx > Scalar(0);
    const V mxs = positive ? mx : V{} + Scalar(1);
    V z;
    if constexpr (sizeof(Scalar) == sizeof(float)) {
        const V zr = mn / mxs, zb = (mn - mx) / (mn + mxs);
        z = positive ? (big ? zb : zr) : V{};
    } else {
        const V num = big ? mn - mx : mn, den = big ? mn + mxs : mxs;
        z = positive ? num / den : V{};
    }
    V p;
    lane_atan_poly<Scalar>(z, p);
    const auto y_major = ay > ax, x_neg = xx < Scalar(0), y_neg = yy < Scalar(0);
    const V base = big ? (x_neg ? V{} + c.three_quarter_pi : V{} + c.quarter_pi)
                       : (y_major ? V{} + T::half_pi : (x_neg ? V{} + T::pi : V{}));
    const V zs = ((y_major ^ x_neg) ^ y_neg) ? -z : z;
    v = (y_neg ? -base : base) + zs * p;
}

// lane_atan2 where every lane has xx > 0 and |yy| <= tan(pi/8) xx (the octant around 0, no reduction: the foot
// lock's Euler deltas, which are small): z = yy / xx, the same polynomial, v = (-0 or +0) + z P with the zero's sign
// from yy < 0, as lane_atan2's base. The same bits as lane_atan2 there: its z is |yy| / xx with the sign applied
// after (exact), and its t = z^2 or (below atan_tiny) z 0, a zero either way.
template <class Scalar, class V>
EIGEN_ALWAYS_INLINE void lane_atan2_small(const V& yy, const V& xx, V& v) noexcept {
    const V z = yy / xx;
    V p;
    lane_atan_poly<Scalar>(z, p);
    const V zero{};
    v = (yy < Scalar(0) ? -zero : zero) + z * p;
}
#endif

// fast_atan2_portable's arithmetic, one lane block per step (GNU vector types where available).
template <class Scalar>
void fast_atan2(const Scalar* y, const Scalar* x, Scalar* a, std::size_t n) noexcept {
#if defined(LOCO_LANE_VECTORS)
    using V = typename lane_block<Scalar>::type;
    for (std::size_t b = 0; b < n; b += lane_block<Scalar>::width) {
        V yy, xx, v;
        lane_load(yy, y + b);
        lane_load(xx, x + b);
        lane_atan2<Scalar>(yy, xx, v);
        lane_store(a + b, v);
    }
#else
    fast_atan2_portable<Scalar>(y, x, a, n);
#endif
}

// Lanes of the Euler batch: joint lane l's slot q (0: first, 1: middle, 2: last angle of R = R_i(a) R_j(b) R_k(c))
// is at [q * trig_lanes + l]; a frame's six joints (two legs x hip, knee, ankle) fit one lane block.
constexpr std::size_t euler_slot = trig_lanes;

#if defined(LOCO_LANE_VECTORS)
// euler_nearest_batch's arithmetic on one lane block of its three slots (y, x, n, sn, cn, out: slot q = [q]).
template <class Scalar>
EIGEN_ALWAYS_INLINE void euler_nearest_block(const typename lane_block<Scalar>::type* y, const typename lane_block<Scalar>::type* x,
                                             const typename lane_block<Scalar>::type* n,
                                             const typename lane_block<Scalar>::type* sn,
                                             const typename lane_block<Scalar>::type* cn,
                                             typename lane_block<Scalar>::type* out) noexcept {
    using T = scalar_traits<Scalar>;
    using V = typename lane_block<Scalar>::type;
    constexpr Scalar inv_two_pi = Scalar(0.159154943091895335768883763372514362);
    V dq[3], ry[3], rx[3];
    using B = decltype(V{} < V{});
    B reduce{};  // a lane outside lane_atan2_small's cone
    for (std::size_t q = 0; q < 3; ++q) {
        ry[q] = y[q] * cn[q] - x[q] * sn[q];
        rx[q] = x[q] * cn[q] + y[q] * sn[q];
        V ay;
        lane_abs<Scalar>(ay, ry[q]);
        reduce |= ~(ay <= atan2_tan_pi_8<Scalar> * rx[q]) | ~(rx[q] > Scalar(0));
    }
    if (lane_any<Scalar>(reduce)) {
        for (std::size_t q = 0; q < 3; ++q) lane_atan2<Scalar>(ry[q], rx[q], dq[q]);
    } else {
        for (std::size_t q = 0; q < 3; ++q) lane_atan2_small<Scalar>(ry[q], rx[q], dq[q]);
    }
    const V &da = dq[0], &db = dq[1], &dc = dq[2];
    V abs_a, abs_b, abs_c;
    lane_abs<Scalar>(abs_a, da);
    lane_abs<Scalar>(abs_b, db);
    lane_abs<Scalar>(abs_c, dc);
    const V d0 = abs_a + abs_b + abs_c;
    const V aa = da > Scalar(0) ? da - T::pi : da + T::pi;
    const V ac = dc > Scalar(0) ? dc - T::pi : dc + T::pi;
    const V t = T::pi - Scalar(2) * n[1] - db;
    V turns;
    lane_round_small<Scalar>(turns, t * inv_two_pi);
    const V ab = t - T::two_pi * turns;
    lane_abs<Scalar>(abs_a, aa);
    lane_abs<Scalar>(abs_b, ab);
    lane_abs<Scalar>(abs_c, ac);
    const V d1 = abs_a + abs_b + abs_c;
    const auto alt = d1 < d0;
    out[0] = n[0] + (alt ? aa : da);
    out[1] = n[1] + (alt ? ab : db);
    out[2] = n[2] + (alt ? ac : dc);
}
#endif

// For each lane: (y_q, x_q) are the atan2 arguments of the principal solution (a, b, c) (|b| <= pi/2); n_q the
// animated angles, sn_q / cn_q their sines and cosines. Writes to out_q the solution nearest n: each angle on the
// 2 pi branch nearest n_q, the principal solution or the alternative (a + pi, pi - b, c + pi), whichever has the
// smaller sum of |out_q - n_q| (euler_nearest's rule). The angle relative to n_q comes straight from atan2 of the
// argument rotated by -n_q: delta = atan2(y cn - x sn, x cn + y sn) in [-pi, pi], out = n + delta, so no branch
// alignment is needed; the alternative's offsets are delta -+ pi for a and c and pi - 2 n_b - delta_b (wrapped)
// for b. y and x may be overwritten (the portable loop stores the rotated arguments there). Branch-free lane loops; 3 trig_lanes scalars each.
// Portable = true: the portable loops even where GNU vector types are available (the test compares both).
template <class Scalar, bool Portable = false>
void euler_nearest_batch(Scalar* y, Scalar* x, const Scalar* n, const Scalar* sn, const Scalar* cn, Scalar* out) noexcept {
    using T = scalar_traits<Scalar>;
    constexpr std::size_t L = euler_slot;
    Scalar dl[3 * L];
    constexpr Scalar inv_two_pi = Scalar(0.159154943091895335768883763372514362);
#if defined(LOCO_LANE_VECTORS)
    if (!Portable) {
        using V = typename lane_block<Scalar>::type;
        for (std::size_t o = 0; o < L; o += lane_block<Scalar>::width) {
            V yy[3], xx[3], nn[3], ss[3], cc[3], oo[3];
            for (std::size_t q = 0; q < 3; ++q) {
                lane_load(yy[q], y + q * L + o);
                lane_load(xx[q], x + q * L + o);
                lane_load(nn[q], n + q * L + o);
                lane_load(ss[q], sn + q * L + o);
                lane_load(cc[q], cn + q * L + o);
            }
            euler_nearest_block<Scalar>(yy, xx, nn, ss, cc, oo);
            for (std::size_t q = 0; q < 3; ++q) lane_store(out + q * L + o, oo[q]);
        }
        (void)dl;
        return;
    }
#endif
    for (std::size_t l = 0; l < 3 * L; ++l) {
        const Scalar yy = y[l], xx = x[l];
        y[l] = yy * cn[l] - xx * sn[l];
        x[l] = xx * cn[l] + yy * sn[l];
    }
    fast_atan2_portable<Scalar>(y, x, dl, 3 * L);
    for (std::size_t l = 0; l < L; ++l) {
        const Scalar da = dl[l], db = dl[L + l], dc = dl[2 * L + l];
        const Scalar d0 = std::abs(da) + std::abs(db) + std::abs(dc);
        const Scalar aa = da > Scalar(0) ? da - T::pi : da + T::pi;
        const Scalar ac = dc > Scalar(0) ? dc - T::pi : dc + T::pi;
        const Scalar t = T::pi - Scalar(2) * n[L + l] - db;
        const Scalar ab = t - T::two_pi * round_small(t * inv_two_pi);
        const Scalar d1 = std::abs(aa) + std::abs(ab) + std::abs(ac);
        const bool alt = d1 < d0;
        out[l] = n[l] + (alt ? aa : da);
        out[L + l] = n[L + l] + (alt ? ab : db);
        out[2 * L + l] = n[2 * L + l] + (alt ? ac : dc);
    }
}

// The atan2 arguments of the principal Euler angles of r = A^T B in the order R_I(a) R_J(b) R_K(c)
// (to_euler_ordered's formulas; the middle angle as atan2(sin b, cos b) with cos b = |row I without column K|;
// gimbal lock: everything in a), into lane l of the slots of euler_nearest_batch. The axes are known at compile
// time, so only the seven entries of r the formulas read are formed, in registers. order_code = 9 i + 3 j + k.
template <class Scalar, int I, int J, int K>
EIGEN_ALWAYS_INLINE void euler_args_fixed(const Scalar* A, const Scalar* B, Scalar* y, Scalar* x, std::size_t l) noexcept {
    using T = scalar_traits<Scalar>;
    constexpr Scalar sg = ((J - I + 3) % 3 == 1) ? Scalar(1) : Scalar(-1);  // R(I, K) = sg sin b
    constexpr std::size_t L8 = euler_slot;
    const auto r = [A, B](int i, int j) {
        return A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
    };
    const Scalar sb = sg * r(I, K), rii = r(I, I), rij = r(I, J);
    const bool regular = std::abs(sb) < Scalar(1) - Scalar(16) * T::epsilon();
    y[l] = regular ? -sg * r(J, K) : sg * r(K, J);
    x[l] = regular ? r(K, K) : r(J, J);
    y[L8 + l] = sb;
    x[L8 + l] = std::sqrt(rii * rii + rij * rij);
    y[2 * L8 + l] = regular ? -sg * rij : Scalar(0);
    x[2 * L8 + l] = regular ? rii : Scalar(1);
}
// f(I, J, K) with the axes of the Tait-Bryan order code 9 I + 3 J + K as std::integral_constant arguments (one
// switch; create() admits only these six codes, any other takes ZYX).
template <class F>
EIGEN_ALWAYS_INLINE void with_axis_order(int order_code, F&& f) noexcept {
    using std::integral_constant;
    switch (order_code) {
        case 5: f(integral_constant<int, 0>{}, integral_constant<int, 1>{}, integral_constant<int, 2>{}); break;
        case 7: f(integral_constant<int, 0>{}, integral_constant<int, 2>{}, integral_constant<int, 1>{}); break;
        case 11: f(integral_constant<int, 1>{}, integral_constant<int, 0>{}, integral_constant<int, 2>{}); break;
        case 15: f(integral_constant<int, 1>{}, integral_constant<int, 2>{}, integral_constant<int, 0>{}); break;
        case 19: f(integral_constant<int, 2>{}, integral_constant<int, 0>{}, integral_constant<int, 1>{}); break;
        default: f(integral_constant<int, 2>{}, integral_constant<int, 1>{}, integral_constant<int, 0>{}); break;
    }
}
template <class Scalar>
void euler_args(int order_code, const Eigen::Matrix<Scalar, 3, 3>& a, const Eigen::Matrix<Scalar, 3, 3>& b, Scalar* y,
                Scalar* x, std::size_t l) noexcept {
    const Scalar* A = a.data();
    const Scalar* B = b.data();
    with_axis_order(order_code, [&](auto i, auto j, auto k) {
        euler_args_fixed<Scalar, decltype(i)::value, decltype(j)::value, decltype(k)::value>(A, B, y, x, l);
    });
}
#if defined(LOCO_LANE_VECTORS)
// Entry (i, j) of A^T B (column i of A . column j of B; euler_args_fixed's r(i, j)) for both legs.
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_entry(pair_v<Scalar>& r, const pair_v<Scalar>* A, const pair_v<Scalar>* B, int i, int j) noexcept {
    r = A[3 * i] * B[3 * j] + A[3 * i + 1] * B[3 * j + 1] + A[3 * i + 2] * B[3 * j + 2];
}
// euler_args_fixed for both legs at once: A, B the two legs' matrices side by side (pair_v, column-major, 9 each);
// writes slot q's arguments into y[q], x[q] (lanes 0 left, 1 right). The same operations in the same order, lane-wise.
// AllLanes: the gimbal-lock test looks at every lane (float: four, for two joints side by side), else at a pair's.
template <class Scalar, int I, int J, int K, bool AllLanes = false>
EIGEN_ALWAYS_INLINE void euler_args_pair_fixed(const pair_v<Scalar>* A, const pair_v<Scalar>* B, pair_v<Scalar>* y,
                                               pair_v<Scalar>* x) noexcept {
    using T = scalar_traits<Scalar>;
    using V = pair_v<Scalar>;
    constexpr Scalar sg = ((J - I + 3) % 3 == 1) ? Scalar(1) : Scalar(-1);
    V rik, rii, rij, rjk, rkk;
    pair_entry<Scalar>(rik, A, B, I, K);
    pair_entry<Scalar>(rii, A, B, I, I);
    pair_entry<Scalar>(rij, A, B, I, J);
    pair_entry<Scalar>(rjk, A, B, J, K);
    pair_entry<Scalar>(rkk, A, B, K, K);
    const V sb = sg * rik;
    const V abs_sb = sb < Scalar(0) ? -sb : sb;
    const auto regular = abs_sb < Scalar(1) - Scalar(16) * T::epsilon();
    y[0] = -sg * rjk;
    x[0] = rkk;
    if (pair_any<Scalar, AllLanes>(~regular)) {  // gimbal lock in a lane (rare): the entries of its case
        V rkj, rjj;
        pair_entry<Scalar>(rkj, A, B, K, J);
        pair_entry<Scalar>(rjj, A, B, J, J);
        y[0] = regular ? y[0] : sg * rkj;
        x[0] = regular ? x[0] : rjj;
    }
    y[1] = sb;
    pair_sqrt<Scalar>(x[1], V(rii * rii + rij * rij));
    y[2] = regular ? -sg * rij : V{};
    x[2] = regular ? rii : V{} + Scalar(1);
}
template <class Scalar>
void euler_args_pair(int order_code, const pair_v<Scalar>* A, const pair_v<Scalar>* B, pair_v<Scalar>* y,
                     pair_v<Scalar>* x) noexcept {
    with_axis_order(order_code, [&](auto i, auto j, auto k) {
        euler_args_pair_fixed<Scalar, decltype(i)::value, decltype(j)::value, decltype(k)::value>(A, B, y, x);
    });
}
// The atan2 arguments of both legs' hip, knee and ankle: [joint][slot q].
template <class Scalar>
struct pair_euler_args {
    pair_v<Scalar> y[3][3], x[3][3];
    bool packed = false;  // euler_args_packed's layout (float)
};
// Float with the three joints' shared order (pair_solve): hip and knee side by side in one call, y[0] / x[0] holding
// hip (lanes 0, 1) and knee (lanes 2, 3) from X = [R0 | thigh], Y = [thigh | shin]; the ankle's in lanes 2, 3 of
// y[2] / x[2] from S = [* | shin] and R3; y[1] / x[1] unused.
template <class Scalar>
EIGEN_ALWAYS_INLINE void euler_args_packed(int order_code, const pair_v<Scalar>* X, const pair_v<Scalar>* Y, const pair_v<Scalar>* S,
                       const pair_v<Scalar>* R3, pair_euler_args<Scalar>& e) noexcept {
    with_axis_order(order_code, [&](auto i, auto j, auto k) {
        constexpr int I = decltype(i)::value, J = decltype(j)::value, K = decltype(k)::value;
        euler_args_pair_fixed<Scalar, I, J, K, true>(X, Y, e.y[0], e.x[0]);
        euler_args_pair_fixed<Scalar, I, J, K, true>(S, R3, e.y[2], e.x[2]);
    });
}
// euler_args_pair of hip (parent R0, thigh T), knee (T, shin S) and ankle (S, foot R3) when the three share one
// order.
template <class Scalar>
void euler_args_pair3(int order_code, const pair_v<Scalar>* R0, const pair_v<Scalar>* T, const pair_v<Scalar>* S,
                      const pair_v<Scalar>* R3, pair_euler_args<Scalar>& e) noexcept {
    with_axis_order(order_code, [&](auto i, auto j, auto k) {
        constexpr int I = decltype(i)::value, J = decltype(j)::value, K = decltype(k)::value;
        euler_args_pair_fixed<Scalar, I, J, K>(R0, T, e.y[0], e.x[0]);
        euler_args_pair_fixed<Scalar, I, J, K>(T, S, e.y[1], e.x[1]);
        euler_args_pair_fixed<Scalar, I, J, K>(S, R3, e.y[2], e.x[2]);
    });
}
#if defined(__clang__) || __GNUC__ >= 12
// pair_row for float in euler_args_packed's layout (the packed path exists only where __builtin_shufflevector
// does): hk = (hip L, hip R, knee L, knee R), the ankle in lanes 2, 3 of a.
template <class Scalar>
EIGEN_ALWAYS_INLINE void packed_row(const pair_v<Scalar>& hk, const pair_v<Scalar>& a,
                                    typename lane_block<Scalar>::type* row) noexcept {
    static_assert(sizeof(Scalar) == sizeof(float), "float only");
    if constexpr (sizeof(typename lane_block<Scalar>::type) == 32) {
        row[0] = __builtin_shufflevector(hk, a, 0, 1, 2, 3, 6, 7, 6, 7);
    } else {
        row[0] = hk;
        row[1] = __builtin_shufflevector(a, a, 2, 3, 2, 3);
    }
}
#endif
// The lane blocks of an Euler batch row from the pairs of hip (h), knee (k) and ankle (a): lanes (hip L, hip R,
// knee L, knee R, ankle L, ankle R, ankle L, ankle R) of euler_slot = 8 lanes (lanes 6, 7 repeat the ankle: computed
// and not used), built in registers.
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_row(const pair_v<Scalar>& h, const pair_v<Scalar>& k, const pair_v<Scalar>& a,
                                  typename lane_block<Scalar>::type* row) noexcept {
    using V = typename lane_block<Scalar>::type;
    static_assert(euler_slot == 8, "a row of four leg pairs");
#if !defined(__clang__) && __GNUC__ < 12  // no __builtin_shufflevector: lane by lane
    constexpr std::size_t W = lane_block<Scalar>::width;
    for (std::size_t b = 0; b < euler_slot / W; ++b)
        for (std::size_t l = 0; l < W; ++l) {
            const std::size_t j = b * W + l;
            row[b][l] = (j < 2 ? h : j < 4 ? k : a)[j & 1];
        }
#else
    if constexpr (sizeof(Scalar) == sizeof(float)) {
        const pair_v<Scalar> hk = __builtin_shufflevector(h, k, 0, 1, 4, 5);
        if constexpr (sizeof(V) == 32) {
            row[0] = __builtin_shufflevector(hk, a, 0, 1, 2, 3, 4, 5, 6, 7);
        } else {
            row[0] = hk;
            row[1] = a;
        }
    } else {
        if constexpr (sizeof(V) == 64) {
            typedef Scalar quad __attribute__((vector_size(32)));
            const quad hk = __builtin_shufflevector(h, k, 0, 1, 2, 3), aa = __builtin_shufflevector(a, a, 0, 1, 0, 1);
            row[0] = __builtin_shufflevector(hk, aa, 0, 1, 2, 3, 4, 5, 6, 7);
        } else if constexpr (sizeof(V) == 32) {
            row[0] = __builtin_shufflevector(h, k, 0, 1, 2, 3);
            row[1] = __builtin_shufflevector(a, a, 0, 1, 0, 1);
        } else {
            row[0] = h;
            row[1] = k;
            row[2] = a;
            row[3] = a;
        }
    }
#endif
}
#endif

#if defined(LOCO_LANE_VECTORS) && (defined(__clang__) || __GNUC__ >= 12)
// Leg SI's nine new angles (hip, knee, ankle x slots 0, 1, 2: lane 2 joint + SI of the rows o[q], one lane block of 8
// each) to its nine consecutive channels at c, in that order: two shuffles, an 8-lane store and one scalar.
template <class Scalar, int SI>
EIGEN_ALWAYS_INLINE void write_leg_row(const typename lane_block<Scalar>::type* o, Scalar* c) noexcept {
    using V = typename lane_block<Scalar>::type;
    static_assert(sizeof(V) / sizeof(Scalar) == 8 && euler_slot == 8, "one 8-lane block per row");
    const V t = __builtin_shufflevector(o[0], o[1], SI, 8 + SI, 2 + SI, 10 + SI, 4 + SI, 12 + SI, 0, 0);
    const V u = __builtin_shufflevector(t, o[2], 0, 1, 8 + SI, 2, 3, 10 + SI, 4, 5);
    lane_store(c, u);
    c[8] = o[2][4 + SI];
}
#endif

// Quaternion::toRotationMatrix's formulas, scalar and inlined (the unit quaternion q of the root).
template <class Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 3> quaternion_matrix(const Eigen::Quaternion<Scalar>& q) noexcept {
    const Scalar tx = Scalar(2) * q.x(), ty = Scalar(2) * q.y(), tz = Scalar(2) * q.z();
    const Scalar twx = tx * q.w(), twy = ty * q.w(), twz = tz * q.w();
    const Scalar txx = tx * q.x(), txy = ty * q.x(), txz = tz * q.x();
    const Scalar tyy = ty * q.y(), tyz = tz * q.y(), tzz = tz * q.z();
    Eigen::Matrix<Scalar, 3, 3> r;
    Scalar* m = r.data();  // column-major
    m[0] = Scalar(1) - (tyy + tzz);
    m[1] = txy + twz;
    m[2] = txz - twy;
    m[3] = txy - twz;
    m[4] = Scalar(1) - (txx + tzz);
    m[5] = tyz + twx;
    m[6] = txz + twy;
    m[7] = tyz - twx;
    m[8] = Scalar(1) - (txx + tyy);
    return r;
}

// 3x3 products on the column-major storage, always inlined (the per-frame path's few matrix products).
template <class Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 3> mul3(const Eigen::Matrix<Scalar, 3, 3>& a,
                                                     const Eigen::Matrix<Scalar, 3, 3>& b) noexcept {
    Eigen::Matrix<Scalar, 3, 3> r;
    const Scalar* A = a.data();
    const Scalar* B = b.data();
    Scalar* C = r.data();
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) C[i + 3 * j] = A[i] * B[3 * j] + A[i + 3] * B[3 * j + 1] + A[i + 6] * B[3 * j + 2];
    return r;
}
template <class Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 1> mv3(const Eigen::Matrix<Scalar, 3, 3>& a,
                                                    const Eigen::Matrix<Scalar, 3, 1>& v) noexcept {
    const Scalar* A = a.data();
    return Eigen::Matrix<Scalar, 3, 1>(A[0] * v.x() + A[3] * v.y() + A[6] * v.z(), A[1] * v.x() + A[4] * v.y() + A[7] * v.z(),
                                       A[2] * v.x() + A[5] * v.y() + A[8] * v.z());
}

// Minimal rotation taking the direction of u onto the direction of v, given nn = |u| |v| (Rodrigues, no
// trigonometry): R = c I + [w]x + w w^T / (1 + c), w = (u x v) / nn, c = u.v / nn; with e = u x v,
// w w^T / (1 + c) = e e^T / (nn (nn + u.v)), so the two divisions are independent. Opposite directions: the half turn
// about an axis perpendicular to u. nn = 0 (a zero vector) or not finite: identity.
// between_terms: c, k = 1 / (nn (nn + u.v)), e and w, from which between_matrix forms R and between_apply rotates a
// vector, R x = (c x + w x x) + k (e . x) e: only the last term waits for the division k, so a vector rotated this
// way is ready a matrix-vector product sooner than through R (the foot lock's IK: its second rotation's input and
// the new shin). half_turn: the opposite-directions case, whose R only rotation_between gives (the terms are then
// the identity's, as they are for nn = 0).
template <class Scalar>
struct between_terms {
    Scalar c = 1, k = 0;
    Scalar e[3] = {0, 0, 0}, w[3] = {0, 0, 0};
    bool half_turn = false;
};
template <class Scalar>
EIGEN_ALWAYS_INLINE between_terms<Scalar> rotation_between_terms(const Eigen::Matrix<Scalar, 3, 1>& u,
                                                                 const Eigen::Matrix<Scalar, 3, 1>& v, Scalar nn) noexcept {
    between_terms<Scalar> t;
    if (!(nn > Scalar(0)) || !std::isfinite(nn)) return t;
    const Scalar dot = u.x() * v.x() + u.y() * v.y() + u.z() * v.z();
    if (dot < (Scalar(-1) + scalar_traits<Scalar>::dummy_precision()) * nn) {
        t.half_turn = true;
        return t;
    }
    t.e[0] = u.y() * v.z() - u.z() * v.y();
    t.e[1] = u.z() * v.x() - u.x() * v.z();
    t.e[2] = u.x() * v.y() - u.y() * v.x();
    const Scalar inv = Scalar(1) / nn;
    t.k = Scalar(1) / (nn * nn + nn * dot);  // nn (nn + u.v), with nn^2 known before u.v
    t.c = dot * inv;
    for (int i = 0; i < 3; ++i) t.w[i] = t.e[i] * inv;
    return t;
}
template <class Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 3> between_matrix(const between_terms<Scalar>& t) noexcept {
    const Scalar c = t.c, k = t.k, ex = t.e[0], ey = t.e[1], ez = t.e[2], wx = t.w[0], wy = t.w[1], wz = t.w[2];
    Eigen::Matrix<Scalar, 3, 3> r;
    r << c + k * ex * ex, k * ex * ey - wz, k * ex * ez + wy,  //
        k * ey * ex + wz, c + k * ey * ey, k * ey * ez - wx,   //
        k * ez * ex - wy, k * ez * ey + wx, c + k * ez * ez;
    return r;
}
template <class Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 1> between_apply(const between_terms<Scalar>& t,
                                                              const Eigen::Matrix<Scalar, 3, 1>& x) noexcept {
    const Scalar kd = t.k * (t.e[0] * x.x() + t.e[1] * x.y() + t.e[2] * x.z());
    return Eigen::Matrix<Scalar, 3, 1>((t.c * x.x() + (t.w[1] * x.z() - t.w[2] * x.y())) + kd * t.e[0],
                                       (t.c * x.y() + (t.w[2] * x.x() - t.w[0] * x.z())) + kd * t.e[1],
                                       (t.c * x.z() + (t.w[0] * x.y() - t.w[1] * x.x())) + kd * t.e[2]);
}
// rotation_between's R from its terms t (of u, v): the half turn about an axis perpendicular to u, else
// between_matrix (the identity's terms give the identity exactly).
template <class Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 3> between_rotation(const Eigen::Matrix<Scalar, 3, 1>& u,
                                                                 const between_terms<Scalar>& t) noexcept {
    if (t.half_turn) {
        const Eigen::Matrix<Scalar, 3, 1> a = u.unitOrthogonal();
        return Scalar(2) * a * a.transpose() - Eigen::Matrix<Scalar, 3, 3>::Identity();
    }
    return between_matrix<Scalar>(t);
}
template <class Scalar>
EIGEN_ALWAYS_INLINE Eigen::Matrix<Scalar, 3, 3> rotation_between(const Eigen::Matrix<Scalar, 3, 1>& u,
                                                                 const Eigen::Matrix<Scalar, 3, 1>& v, Scalar nn) noexcept {
    return between_rotation<Scalar>(u, rotation_between_terms<Scalar>(u, v, nn));
}

// two_bone_ik (skeleton/kinematics.hpp) with the deltas as rotation matrices built without trigonometry and without
// quaternions, on the same placement (place_two_bone: the same knee and ankle, the same degenerate cases, identity
// deltas). The new bones keep the old lengths, so each rotation's |u| |v| is l^2, known before the IK starts.
template <class Scalar>
struct two_bone_rotations {
    Eigen::Matrix<Scalar, 3, 3> root_delta = Eigen::Matrix<Scalar, 3, 3>::Identity();  // about the hip
    Eigen::Matrix<Scalar, 3, 3> mid_delta = Eigen::Matrix<Scalar, 3, 3>::Identity();   // about the new knee
    between_terms<Scalar> mid;  // mid_delta's terms (the identity's when the placement is not valid)
    // mid_delta x, as the foot lock computes it (between_apply, or through the matrix for the half turn).
    Eigen::Matrix<Scalar, 3, 1> apply_mid(const Eigen::Matrix<Scalar, 3, 1>& x) const noexcept {
        return mid.half_turn ? mv3(mid_delta, x) : between_apply<Scalar>(mid, x);
    }
};
// Bone lengths of a two-bone chain (m) and their squares; constant for a leg without position channels.
template <class Scalar>
struct two_bone_lengths {
    Scalar l1 = 0, l2 = 0, l1s = 0, l2s = 0;
    static two_bone_lengths from_squares(Scalar l1s, Scalar l2s) noexcept {
        two_bone_lengths r;
        r.l1s = l1s;
        r.l2s = l2s;
        r.l1 = std::sqrt(l1s);
        r.l2 = std::sqrt(l2s);
        return r;
    }
};
// The chain a (root) -> b (mid) -> c (end) with bone lengths `len` (|b - a|, |c - b| up to round-off).
template <class Scalar>
EIGEN_ALWAYS_INLINE two_bone_rotations<Scalar> two_bone_ik_rotations(const Eigen::Matrix<Scalar, 3, 1>& a,
                                                                     const Eigen::Matrix<Scalar, 3, 1>& b,
                                                                     const Eigen::Matrix<Scalar, 3, 1>& c,
                                                                     const Eigen::Matrix<Scalar, 3, 1>& target,
                                                                     const Eigen::Matrix<Scalar, 3, 1>& pole,
                                                                     const two_bone_lengths<Scalar>& len) noexcept {
    two_bone_rotations<Scalar> res;
    const Eigen::Matrix<Scalar, 3, 1> u1 = b - a;
    const two_bone_placement<Scalar> p = place_two_bone<Scalar>(u1, target - a, pole, len.l1, len.l2);
    if (!p.valid) return res;
    const between_terms<Scalar> t1 = rotation_between_terms<Scalar>(u1, p.upper, len.l1s);
    res.root_delta = between_rotation<Scalar>(u1, t1);
    const Eigen::Matrix<Scalar, 3, 1> cb = c - b;
    const Eigen::Matrix<Scalar, 3, 1> v2 = t1.half_turn ? mv3(res.root_delta, cb) : between_apply<Scalar>(t1, cb);
    res.mid = rotation_between_terms<Scalar>(v2, p.lower, len.l2s);
    res.mid_delta = between_rotation<Scalar>(v2, res.mid);
    return res;
}
// The same with the bone lengths measured on the chain.
template <class Scalar>
two_bone_rotations<Scalar> two_bone_ik_rotations(const Eigen::Matrix<Scalar, 3, 1>& a, const Eigen::Matrix<Scalar, 3, 1>& b,
                                                 const Eigen::Matrix<Scalar, 3, 1>& c,
                                                 const Eigen::Matrix<Scalar, 3, 1>& target,
                                                 const Eigen::Matrix<Scalar, 3, 1>& pole) noexcept {
    return two_bone_ik_rotations<Scalar>(a, b, c, target, pole,
                                         two_bone_lengths<Scalar>::from_squares((b - a).squaredNorm(), (c - b).squaredNorm()));
}

// The foot lock's IK of one leg (foot_lock::run_legs): ankle target = animated ankle + (d_x, d_y, 0), pulled back
// within `reach` of the hip; the knee stays in the plane of its animated bend (the pole: the knee's offset from the
// hip-ankle line, with the foot's forward direction toe - ankle as a tie-breaker for a straight leg).
template <class Scalar>
EIGEN_ALWAYS_INLINE two_bone_rotations<Scalar> lock_leg_ik(const Eigen::Matrix<Scalar, 3, 1>& hip,
                                                           const Eigen::Matrix<Scalar, 3, 1>& knee,
                                                           const Eigen::Matrix<Scalar, 3, 1>& ankle,
                                                           const Eigen::Matrix<Scalar, 3, 1>& toe, const Scalar* d,
                                                           Scalar reach, const two_bone_lengths<Scalar>& len) noexcept {
    using vec3 = Eigen::Matrix<Scalar, 3, 1>;
    vec3 target(ankle.x() + d[0], ankle.y() + d[1], ankle.z());
    const vec3 ht = target - hip;
    const Scalar htn2 = dot3(ht, ht);
    if (htn2 > reach * reach) {
        const Scalar dist = std::sqrt(htn2);
        if (dist > reach && dist > Scalar(0)) target = hip + ht * (reach / dist);
    }
    const vec3 axis = ankle - hip;
    const Scalar an2 = dot3(axis, axis);
    vec3 pole = knee - hip;
    if (an2 > Scalar(0)) pole -= axis * (dot3(axis, pole) / an2);
    pole += Scalar(1e-3) * (toe - ankle);
    return two_bone_ik_rotations<Scalar>(hip, knee, ankle, target, pole, len);
}

#if defined(LOCO_LANE_VECTORS)
// 3-vector helpers on pairs (3 pair_v each): dot3 (kinematics.hpp), mv3 and mul3 lane-wise, in the same order.
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_dot(pair_v<Scalar>& r, const pair_v<Scalar>* a, const pair_v<Scalar>* b) noexcept {
    r = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_mv(const pair_v<Scalar>* A, const pair_v<Scalar>* v, pair_v<Scalar>* r) noexcept {
    r[0] = A[0] * v[0] + A[3] * v[1] + A[6] * v[2];
    r[1] = A[1] * v[0] + A[4] * v[1] + A[7] * v[2];
    r[2] = A[2] * v[0] + A[5] * v[1] + A[8] * v[2];
}
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_mul(const pair_v<Scalar>* A, const pair_v<Scalar>* B, pair_v<Scalar>* C) noexcept {
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) C[i + 3 * j] = A[i] * B[3 * j] + A[i + 3] * B[3 * j + 1] + A[i + 6] * B[3 * j + 2];
}
// rotation_between_terms(u, v, nn) lane-wise, inv = 1 / nn given (the same division, done once); bad: the lanes of
// its opposite-directions case, which this does not compute (nn > 0 and finite is the caller's precondition).
template <class Scalar>
struct pair_terms {
    pair_v<Scalar> c, k, e[3], w[3];
};
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_between_terms(const pair_v<Scalar>* u, const pair_v<Scalar>* v, const pair_v<Scalar>& nn,
                                            const pair_v<Scalar>& inv, pair_terms<Scalar>& t, pair_mask<Scalar>& bad) noexcept {
    using V = pair_v<Scalar>;
    V dot;
    pair_dot<Scalar>(dot, u, v);
    bad = dot < (Scalar(-1) + scalar_traits<Scalar>::dummy_precision()) * nn;
    t.e[0] = u[1] * v[2] - u[2] * v[1];
    t.e[1] = u[2] * v[0] - u[0] * v[2];
    t.e[2] = u[0] * v[1] - u[1] * v[0];
    t.k = Scalar(1) / (nn * nn + nn * dot);  // nn (nn + u.v), with nn^2 known before u.v
    t.c = dot * inv;
    for (std::size_t i = 0; i < 3; ++i) t.w[i] = t.e[i] * inv;
}
// between_matrix lane-wise (column-major into r).
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_between_matrix(const pair_terms<Scalar>& t, pair_v<Scalar>* r) noexcept {
    const pair_v<Scalar> &c = t.c, &k = t.k, &ex = t.e[0], &ey = t.e[1], &ez = t.e[2], &wx = t.w[0], &wy = t.w[1],
                         &wz = t.w[2];
    r[0] = c + k * ex * ex;
    r[1] = k * ey * ex + wz;
    r[2] = k * ez * ex - wy;
    r[3] = k * ex * ey - wz;
    r[4] = c + k * ey * ey;
    r[5] = k * ez * ey + wx;
    r[6] = k * ex * ez + wy;
    r[7] = k * ey * ez - wx;
    r[8] = c + k * ez * ez;
}
// between_apply lane-wise: o = R x.
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_between_apply(const pair_terms<Scalar>& t, const pair_v<Scalar>* x, pair_v<Scalar>* o) noexcept {
    pair_v<Scalar> ed;
    pair_dot<Scalar>(ed, t.e, x);
    const pair_v<Scalar> kd = t.k * ed;
    o[0] = (t.c * x[0] + (t.w[1] * x[2] - t.w[2] * x[1])) + kd * t.e[0];
    o[1] = (t.c * x[1] + (t.w[2] * x[0] - t.w[0] * x[2])) + kd * t.e[1];
    o[2] = (t.c * x[2] + (t.w[0] * x[1] - t.w[1] * x[0])) + kd * t.e[2];
}
// lock_leg_ik of two legs at once, lane-wise, the same operations in the same order (bit-identical results where
// the compiler contracts no multiply-add, e.g. without FMA): hip, knee, ankle, toe 3 pairs each; len = (l1, l2,
// l1^2, l2^2, |l1 - l2|, 1 / l1^2, 1 / l2^2) pairs, with l1, l2 above place_two_bone's tolerance and their squares finite (the caller's
// precondition). Writes the delta about the hip into D1 (column-major) and the terms of the delta about the new knee
// into T2 (two_bone_rotations::mid; between_apply rotates by it): the identity where the placement is not valid, as
// two_bone_ik_rotations. Sets `bad` in the lanes in which two_bone_ik_rotations would take one of its degenerate
// branches (no bend plane: the side from the upper bone or any perpendicular; opposite directions in
// rotation_between), which this does not compute: such a lane's D1 and T2 are not the per-leg result.
template <class Scalar>
EIGEN_ALWAYS_INLINE void lock_leg_ik_pair(pair_mask<Scalar>& bad, const pair_v<Scalar>* hip, const pair_v<Scalar>* knee,
                                          const pair_v<Scalar>* ank, const pair_v<Scalar>* toe, const pair_v<Scalar>& dx,
                                          const pair_v<Scalar>& dy, const pair_v<Scalar>& reach,
                                          const pair_v<Scalar> (&len)[7], pair_v<Scalar>* D1, pair_terms<Scalar>& T2) noexcept {
    using V = pair_v<Scalar>;
    using M = pair_mask<Scalar>;
    const V &l1 = len[0], &l2 = len[1], &l1s = len[2], &l2s = len[3], &dmin = len[4];
    // The target within reach, the pole.
    V tg[3] = {ank[0] + dx, ank[1] + dy, ank[2]};
    V ht[3];
    for (std::size_t i = 0; i < 3; ++i) ht[i] = tg[i] - hip[i];
    V htn2;
    pair_dot<Scalar>(htn2, ht, ht);
    const M over = htn2 > reach * reach;
    // place_two_bone's t = target - hip and d^2 = t.t: ht and htn2 unless the target was pulled back.
    V tt[3] = {ht[0], ht[1], ht[2]}, d2 = htn2;
    if (pair_any<Scalar>(over)) {  // rare: kept off the dependency chain of the usual frame
        V dist;
        pair_sqrt<Scalar>(dist, htn2);
        const M pull = over & (dist > reach) & (dist > Scalar(0));
        const V scale = reach / dist;
        for (std::size_t i = 0; i < 3; ++i) {
            tg[i] = pull ? hip[i] + ht[i] * scale : tg[i];
            tt[i] = tg[i] - hip[i];
        }
        pair_dot<Scalar>(d2, tt, tt);
    }
    V axis[3], pole[3];
    for (std::size_t i = 0; i < 3; ++i) {
        axis[i] = ank[i] - hip[i];
        pole[i] = knee[i] - hip[i];
    }
    V an2, ap;
    pair_dot<Scalar>(an2, axis, axis);
    pair_dot<Scalar>(ap, axis, pole);
    const V q = ap / an2;
    const M has_axis = an2 > Scalar(0);
    for (std::size_t i = 0; i < 3; ++i) {
        pole[i] = has_axis ? pole[i] - axis[i] * q : pole[i];
        pole[i] += Scalar(1e-3) * (toe[i] - ank[i]);
    }
    // two_bone_ik_rotations: place_two_bone, then the two deltas.
    V u1[3];
    for (std::size_t i = 0; i < 3; ++i) u1[i] = knee[i] - hip[i];
    const Scalar tiny = scalar_traits<Scalar>::length_tolerance();
    V dd;
    pair_sqrt<Scalar>(dd, d2);
    const M valid = (dd > tiny) & (dd <= std::numeric_limits<Scalar>::max());
    const V inv_d = Scalar(1) / dd;
    const V dmax = l1 + l2;
    const V dlo = dd < dmin ? dmin : dd;  // std::max(d, dmin)
    const V dc = dmax < dlo ? dmax : dlo;  // std::min(., dmax)
    V tp;
    pair_dot<Scalar>(tp, tt, pole);
    V side[3];
    for (std::size_t i = 0; i < 3; ++i) side[i] = pole[i] * d2 - tt[i] * tp;
    V sn2, pn2;
    pair_dot<Scalar>(sn2, side, side);
    pair_dot<Scalar>(pn2, pole, pole);
    const M side_ok = sn2 > tiny * tiny * (Scalar(1) + pn2) * d2 * d2;
    bad = valid & ~side_ok;
    V rs;
    pair_sqrt<Scalar>(rs, sn2);
    const V inv_sn = Scalar(1) / rs;
    const V D = dc * dc, ee = D + (l1 * l1 - l2 * l2);  // place_two_bone's D, e, g, 2 dc h
    const V g = Scalar(1) / (Scalar(2) * dc);
    const V hh = Scalar(4) * (l1 * l1) * D - ee * ee;
    V h2dc;
    pair_sqrt<Scalar>(h2dc, hh < Scalar(0) ? V{} : hh);
    const V xs = (ee * g) * inv_d, hs = h2dc * (g * inv_sn);
    V upper[3], lower[3];
    for (std::size_t i = 0; i < 3; ++i) {
        upper[i] = tt[i] * xs + side[i] * hs;
        lower[i] = tt[i] * (dc * inv_d) - upper[i];
    }
    V cb[3], v2[3];
    M bad_r;
    pair_terms<Scalar> T1;
    pair_between_terms<Scalar>(u1, upper, l1s, len[5], T1, bad_r);
    bad |= valid & bad_r;
    pair_between_matrix<Scalar>(T1, D1);
    for (std::size_t i = 0; i < 3; ++i) cb[i] = ank[i] - knee[i];
    pair_between_apply<Scalar>(T1, cb, v2);
    pair_between_terms<Scalar>(v2, lower, l2s, len[6], T2, bad_r);
    bad |= valid & bad_r;
    if (pair_any<Scalar>(~valid)) {  // rare: kept off the usual frame
        for (int e = 0; e < 9; ++e) {
            const V id = V{} + ((e % 4 == 0) ? Scalar(1) : Scalar(0));
            D1[e] = valid ? D1[e] : id;
        }
        T2.c = valid ? T2.c : V{} + Scalar(1);
        T2.k = valid ? T2.k : V{};
        for (std::size_t i = 0; i < 3; ++i) {
            T2.e[i] = valid ? T2.e[i] : V{};
            T2.w[i] = valid ? T2.w[i] : V{};
        }
    }
}
#endif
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
                                    const semantic_map* map = nullptr) {
        const skeleton& s = lib.skeleton().hierarchy;
        if (s.joint_count() == 0)
            return make_error(error_code::invalid_argument,
                              "foot lock: the library has no skeleton hierarchy (library_skeleton::hierarchy is empty)");
        if (!(options.contact_threshold > Scalar(0) && options.contact_threshold <= Scalar(1)) ||
            !(options.release_time >= Scalar(0)) || !(options.max_correction > Scalar(0)) ||
            !(options.max_reach > Scalar(0) && options.max_reach <= Scalar(1)) || !(options.support_hysteresis >= Scalar(0)) ||
            !(options.sole_depth >= Scalar(0) && options.sole_depth < Scalar(0.2)))
            return make_error(error_code::invalid_argument,
                              "foot lock: options out of range (contact_threshold in (0, 1], release_time >= 0, "
                              "max_correction > 0, max_reach in (0, 1], support_hysteresis >= 0, sole_depth in [0, 0.2))");
        const semantic_map m = map ? *map : auto_semantic_map(s);
        foot_lock fl;
        fl.m_lib = &lib;
        fl.m_options = options;
        fl.m_dofs = lib.dof_count();
        // The chains start at the library's motion root (the pelvis, whose world transform the step writes), not at
        // the file's root: joints above the pelvis (carriers) are not part of a leg.
        const int root = lib.data().root_joint;
        for (int side = 0; side < 2; ++side) {
            const semantic_role roles[4] = {
                side == 0 ? semantic_role::left_hip : semantic_role::right_hip,
                side == 0 ? semantic_role::left_knee : semantic_role::right_knee,
                side == 0 ? semantic_role::left_ankle : semantic_role::right_ankle,
                side == 0 ? semantic_role::left_toe : semantic_role::right_toe};
            int j4[4];
            for (int k = 0; k < 4; ++k) {
                if (!m.has(roles[k]))
                    return make_error(error_code::not_found, std::string("foot lock: no joint for the semantic role '") +
                                                                 to_string(roles[k]) + "'");
                j4[k] = m.joint(roles[k]);
            }
            for (int k = 1; k < 4; ++k)
                if (s.parent(j4[k]) != j4[k - 1])
                    return make_error(error_code::unsupported, "foot lock: '" + s.name(j4[k]) + "' is not a child of '" +
                                                                   s.name(j4[k - 1]) + "' (two-bone leg needed)");
            for (int k = 0; k < 3; ++k) {
                if (s.rotation_count(j4[k]) != 3)
                    return make_error(error_code::unsupported,
                                      "foot lock: joint '" + s.name(j4[k]) + "' needs three rotation channels");
                const int a0 = s.rotation_axis(j4[k], 0), a1 = s.rotation_axis(j4[k], 1), a2 = s.rotation_axis(j4[k], 2);
                if (a0 == a1 || a1 == a2 || a0 == a2)
                    return make_error(error_code::unsupported, "foot lock: joint '" + s.name(j4[k]) +
                                                                   "' needs three different rotation axes (Tait-Bryan order)");
            }
            // Path root -> ankle.
            int path[64];
            int n = 0;
            for (int j = j4[2]; j >= 0 && n < 64; j = s.parent(j)) {
                path[n++] = j;
                if (j == root) break;
            }
            if (n < 4)
                return make_error(error_code::unsupported,
                                  "foot lock: the hip '" + s.name(j4[0]) + "' needs a parent joint (the pelvis)");
            if (path[n - 1] != root)
                return make_error(error_code::unsupported, "foot lock: '" + s.name(j4[2]) + "' is not below the pelvis '" +
                                                               s.name(root) + "'");
            if (n > max_chain)
                return make_error(error_code::unsupported, "foot lock: the chain from the pelvis to '" + s.name(j4[2]) +
                                                               "' is longer than " + std::to_string(max_chain) + " joints");
            leg& L = fl.m_legs[static_cast<std::size_t>(side)];
            L.count = n;
            for (int k = 0; k < n; ++k) {
                const int j = path[n - 1 - k];
                chain_joint& c = L.joints[static_cast<std::size_t>(k)];
                c.offset = s.offset(j).template cast<Scalar>();
                for (int a = 0; a < 3; ++a) {
                    c.position_dof[a] = s.position_dof(j, a);
                    c.has_position = c.has_position || c.position_dof[a] >= 0;
                }
                c.rotations = s.rotation_count(j);
                for (int i = 0; i < c.rotations; ++i) {
                    c.axis[i] = s.rotation_axis(j, i);
                    c.dof[i] = s.rotation_dof(j, i);
                }
                if (c.rotations == 3) c.order_code = 9 * c.axis[0] + 3 * c.axis[1] + c.axis[2];
            }
            L.hip = n - 3;
            L.knee = n - 2;
            L.ankle = n - 1;
            const chain_joint& kj = L.joints[static_cast<std::size_t>(L.knee)];
            const chain_joint& aj = L.joints[static_cast<std::size_t>(L.ankle)];
            L.fixed_lengths = !kj.has_position && !aj.has_position;
            L.lengths = detail::two_bone_lengths<Scalar>::from_squares(kj.offset.squaredNorm(), aj.offset.squaredNorm());
            L.toe_offset = s.offset(j4[3]).template cast<Scalar>();
            for (int a = 0; a < 3; ++a) L.toe_position_dof[a] = s.position_dof(j4[3], a);
            L.heel_offset = heel_proxy_offset(s, j4[3], static_cast<double>(options.sole_depth)).template cast<Scalar>();
        }
        fl.assign_lanes();
        fl.m_paired = fl.pairable();
        {
            const leg& L = fl.m_legs[0];
            const int o = L.joints[static_cast<std::size_t>(L.hip)].order_code;
            fl.m_leg_order = L.joints[static_cast<std::size_t>(L.knee)].order_code == o &&
                                     L.joints[static_cast<std::size_t>(L.ankle)].order_code == o
                                 ? o
                                 : -1;
        }
        if (fl.m_paired)
            for (std::size_t si = 0; si < 2; ++si) {
                const leg& L = fl.m_legs[si];
                for (int k = 0; k < L.count; ++k)
                    for (int a = 0; a < 3; ++a)
                        for (std::size_t l = si; l < pair_width; l += 2)
                            fl.m_pair_offset[static_cast<std::size_t>(k)][a][l] = L.joints[static_cast<std::size_t>(k)].offset[a];
                for (int a = 0; a < 3; ++a) {
                    for (std::size_t l = si; l < pair_width; l += 2) {
                        fl.m_pair_toe[a][l] = L.toe_offset[a];
                        fl.m_pair_heel[a][l] = L.heel_offset[a];
                    }
                }
                for (std::size_t l = si; l < pair_width; l += 2) {
                    fl.m_pair_len[0][l] = L.lengths.l1;
                    fl.m_pair_len[1][l] = L.lengths.l2;
                    fl.m_pair_len[2][l] = L.lengths.l1s;
                    fl.m_pair_len[3][l] = L.lengths.l2s;
                    fl.m_pair_len[4][l] = std::abs(L.lengths.l1 - L.lengths.l2);
                    fl.m_pair_len[5][l] = Scalar(1) / L.lengths.l1s;  // rotation_between's 1 / nn, as it computes it
                    fl.m_pair_len[6][l] = Scalar(1) / L.lengths.l2s;
                }
            }
        std::size_t slots = 1;
        for (std::size_t i = 0; i < lib.sample_count(); ++i)
            for (const auto& foot : lib.sample(i).contacts) slots = std::max(slots, foot.size());
        fl.m_stance_slots = slots;
        fl.m_stance_rows = lib.sample_count();
        // At least one row (stance_lanes reads row 0 for a missing sample); unused slots stay empty ([2, 2)).
        constexpr std::size_t pw = pair_width;
        fl.m_stance_pairs.assign(std::max<std::size_t>(lib.sample_count(), 1) * 2 * pw * slots, Scalar(2));
        for (std::size_t i = 0; i < lib.sample_count(); ++i)
            for (std::size_t f = 0; f < 2; ++f)
                for (std::size_t k = 0; k < lib.sample(i).contacts[f].size(); ++k) {
                    const phase_interval<Scalar>& iv = lib.sample(i).contacts[f][k];
                    for (std::size_t l = f; l < pw; l += 2) {
                        fl.m_stance_pairs[(i * slots + k) * 2 * pw + l] = iv.start;
                        fl.m_stance_pairs[(i * slots + k) * 2 * pw + pw + l] = iv.end;
                    }
                }
        return fl;
    }

    const foot_lock_options<Scalar>& options() const noexcept { return m_options; }

    // World positions of hip, knee, ankle, toe joint and heel point (at the sole) of leg `side` (0 left, 1 right) for the pose
    // (`root`, `channels`). noexcept, no allocation.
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
        return apply_path(foot_lock_path::automatic, st, b, phase, dt, root, channels);
    }
    // apply() with its report written into `rep` (every field) instead of returned: for a caller that keeps the
    // report inside a larger struct, as controller::step does in step_report::foot_lock. (Assigning the returned
    // report there copied it with a 16-byte load over its byte-sized fields just written one by one, which cannot
    // take their values from the stores and waits for them to reach the cache: measured ~12 ns of a float step with
    // the lock, bench_foot_lock.)
    void apply(foot_lock_report<Scalar>& rep, foot_lock_state<Scalar>& st, const blend_weights<Scalar>& b, Scalar phase,
               Scalar dt, const root_transform<Scalar>& root, span<Scalar> channels) const noexcept {
        apply_path(rep, foot_lock_path::automatic, st, b, phase, dt, root, channels);
    }
    // apply() with the computation chosen (foot_lock_path): the reference and the fallback of the paired path, for
    // the tests and the benchmark. Same contract as apply(); foot_lock_path::automatic is apply().
    foot_lock_report<Scalar> apply_path(foot_lock_path path, foot_lock_state<Scalar>& st, const blend_weights<Scalar>& b,
                                        Scalar phase, Scalar dt, const root_transform<Scalar>& root,
                                        span<Scalar> channels) const noexcept {
        foot_lock_report<Scalar> rep;
        apply_path(rep, path, st, b, phase, dt, root, channels);
        return rep;
    }
    // apply_path() writing its report into `rep` (every field), as apply(rep, ...).
    void apply_path(foot_lock_report<Scalar>& rep, foot_lock_path path, foot_lock_state<Scalar>& st,
                    const blend_weights<Scalar>& b, Scalar phase, Scalar dt, const root_transform<Scalar>& root,
                    span<Scalar> channels) const noexcept {
        rep = foot_lock_report<Scalar>{};
        if (!m_lib || channels.size() < m_dofs || !std::isfinite(phase) || !std::isfinite(dt) || !root.position.allFinite())
            return;
        if (dt < Scalar(0)) dt = Scalar(0);
        if (path == foot_lock_path::per_leg)
            run_legs<foot_lock_path::per_leg>(st, b, phase, dt, root, channels.data(), rep);
        else if (path == foot_lock_path::paired_fallback)
            run_legs<foot_lock_path::paired_fallback>(st, b, phase, dt, root, channels.data(), rep);
        else
            run_legs<foot_lock_path::automatic>(st, b, phase, dt, root, channels.data(), rep);
        st.started = true;
        rep.applied = true;
    }
    // Whether both legs have the same chain structure, so that apply() may compute them side by side in the lanes
    // of a two-lane vector (with g++ and clang, unless LOCO_NO_LANE_VECTORS).
    bool paired() const noexcept { return m_paired; }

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
            if (f.mode == foot_lock_mode::locked && !stance) start_release(f, foot_lock_release::stance_end);
            if (f.mode == foot_lock_mode::releasing) advance_release(f, dt, f.applied);
            f.stance = stance;
        }
        st.started = true;
    }

private:
    struct chain_joint {
        vec3 offset = vec3::Zero();
        int position_dof[3] = {-1, -1, -1};
        int rotations = 0;
        int axis[3] = {0, 0, 0};
        int dof[3] = {-1, -1, -1};
        bool has_position = false;  // some position channel replaces a component of the offset
        int order_code = -1;        // 9 axis[0] + 3 axis[1] + axis[2] for three rotations, else -1
        // Where rotation channel i of this joint of leg si sits in run_legs' sin/cos batch: lane + lane_stride i + si
        // (create(): hip, knee, ankle and one joint above the hip in the rows of the Euler batch, others after them).
        std::size_t lane = 0, lane_stride = 0;
    };
    struct leg {
        std::array<chain_joint, max_chain> joints{};
        int count = 0;
        int hip = 0, knee = 0, ankle = 0;  // indices into joints
        vec3 toe_offset = vec3::Zero();
        int toe_position_dof[3] = {-1, -1, -1};
        vec3 heel_offset = vec3::Zero();
        bool fixed_lengths = true;                 // thigh and shin have no position channels: lengths below
        detail::two_bone_lengths<Scalar> lengths;  // |knee offset|, |ankle offset| (m)
    };

    // The condition for the paired path (m_paired).
    bool pairable() const noexcept {
#if defined(LOCO_LANE_VECTORS)
        const leg& a = m_legs[0];
        const leg& b = m_legs[1];
        if (a.count != b.count || !a.fixed_lengths || !b.fixed_lengths) return false;
        for (int k = 1; k < a.count; ++k) {
            const chain_joint& x = a.joints[static_cast<std::size_t>(k)];
            const chain_joint& y = b.joints[static_cast<std::size_t>(k)];
            if (x.has_position || y.has_position || x.rotations != y.rotations) return false;
            for (int i = 0; i < x.rotations; ++i)
                if (x.axis[i] != y.axis[i]) return false;
        }
        const Scalar tiny = scalar_traits<Scalar>::length_tolerance();
        for (const leg* L : {&a, &b}) {
            for (int i = 0; i < 3; ++i)
                if (L->toe_position_dof[i] >= 0) return false;
            if (!(L->lengths.l1 > tiny) || !(L->lengths.l2 > tiny) || !std::isfinite(L->lengths.l1s + L->lengths.l2s))
                return false;
        }
        return true;
#else
        return false;
#endif
    }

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
    leg_points points(const leg& L, const Scalar* ch, const mat3* R, const vec3* P) const noexcept {
        leg_points p;
        p.hip = P[L.hip];
        p.knee = P[L.knee];
        p.ankle = P[L.ankle];
        p.toe = P[L.ankle] + detail::mv3(R[L.ankle], toe_translation(L, ch));
        p.heel = P[L.ankle] + detail::mv3(R[L.ankle], L.heel_offset);
        return p;
    }

    // blended_stance() of both feet (the same sums in the same order) from the flat table, one pass over the blend.
#if defined(LOCO_LANE_VECTORS)
    // stance_both with lane vectors; Slots: m_stance_slots when known at compile time, 0 for any.
    template <std::size_t Slots>
    void stance_lanes(const blend_weights<Scalar>& b, Scalar phi, bool* stance) const noexcept {
        using V = detail::pair_v<Scalar>;
        using M = detail::pair_mask<Scalar>;
        const std::size_t n = m_stance_rows, slots = Slots ? Slots : m_stance_slots;
        V ph;
        detail::pair_splat<Scalar>(ph, phi);
        V sum{};
        for (std::size_t k = 0; k < 4; ++k) {
            const int sample = b.samples[k];
            const bool ok = (static_cast<int>(k) < b.count) & (static_cast<std::size_t>(sample) < n);  // sample >= 0 too
            V w;
            detail::pair_splat<Scalar>(w, ok ? b.weights[k] : Scalar(0));
            constexpr std::size_t pw = pair_width;
            const Scalar* iv = m_stance_pairs.data() + (ok ? static_cast<std::size_t>(sample) : 0) * 2 * pw * slots;
            M in{};
            for (std::size_t q = 0; q < slots; ++q) {
                V s, e;
                detail::pair_load_full<Scalar>(s, iv + 2 * pw * q);
                detail::pair_load_full<Scalar>(e, iv + 2 * pw * q + pw);
                const M ge = ph >= s, lt = ph < e, ordered = s <= e;  // phase_interval::contains, lane-wise
                in |= (ordered & ge & lt) | (~ordered & (ge | lt));
            }
            sum += in ? w : V{};
        }
        stance[0] = sum[0] >= m_options.contact_threshold;
        stance[1] = sum[1] >= m_options.contact_threshold;
    }
#endif
    // stance_now of both feet (the header comment's blended stance indicator; the same sums as blended_stance(), in
    // the same order). With lane vectors: both feet side by side (lane 0 left, 1 right), four samples always (a
    // missing or invalid one with weight 0, its row 0 read), no branch; a weight not counted adds +0, which leaves
    // every sum as the reference's (the sums start at +0).
    void stance_both(const blend_weights<Scalar>& b, Scalar phi, bool* stance) const noexcept {
#if defined(LOCO_LANE_VECTORS)
        if (m_stance_slots == 1)
            stance_lanes<1>(b, phi, stance);
        else
            stance_lanes<0>(b, phi, stance);
#else
        Scalar sum[2] = {0, 0};
        const std::size_t n = m_stance_rows;
        for (int i = 0; i < b.count && i < 4; ++i) {
            const auto k = static_cast<std::size_t>(i);
            const int sample = b.samples[k];
            if (sample < 0 || static_cast<std::size_t>(sample) >= n) continue;
            constexpr std::size_t pw = pair_width;
            const Scalar* iv = m_stance_pairs.data() + static_cast<std::size_t>(sample) * 2 * pw * m_stance_slots;
            for (std::size_t f = 0; f < 2; ++f) {
                bool in = false;
                for (std::size_t q = 0; q < m_stance_slots; ++q) {
                    phase_interval<Scalar> slot;
                    slot.start = iv[2 * pw * q + f];
                    slot.end = iv[2 * pw * q + pw + f];
                    in = in || slot.contains(phi);
                }
                if (in) sum[f] += b.weights[k];
            }
        }
        stance[0] = sum[0] >= m_options.contact_threshold;
        stance[1] = sum[1] >= m_options.contact_threshold;
#endif
    }

    void start_release(foot_lock_foot<Scalar>& f, foot_lock_release why) const noexcept {
        f.mode = foot_lock_mode::releasing;
        f.offset[0] = f.applied[0];
        f.offset[1] = f.applied[1];
        f.fade = Scalar(1);
        f.release_elapsed = Scalar(0);
        f.last_release = why;
        if (why != foot_lock_release::stance_end) f.blocked = true;
    }

    static constexpr std::size_t lanes_up(std::size_t n) noexcept {
        return (n + detail::trig_lanes - 1) / detail::trig_lanes * detail::trig_lanes;
    }
    // The sin/cos batch of run_legs, both legs' chain rotation channels: rows q = 0, 1, 2 of detail::euler_slot lanes,
    // in which joint slot k (0 hip, 1 knee, 2 ankle, 3 the first joint above the hip with rotation channels) of leg si
    // is lane 2 k + si, the Euler batch's own layout (so that its animated angles, sines and cosines are read in
    // place); further joints above the hip after the rows, three angles of both legs interleaved (6 lanes each).
    static constexpr std::size_t row_lanes = 3 * detail::euler_slot;
    static constexpr std::size_t max_lanes = lanes_up(row_lanes + 6 * (max_chain - 5));
    static_assert(detail::euler_slot >= 8, "four joint slots of two legs in a row of the Euler batch");
    // chain_joint::lane of every joint, m_main_dof, the pre-hip gather list and the batch size.
    void assign_lanes() noexcept {
        std::size_t lanes = row_lanes;
        m_extra_count = 0;
        for (std::size_t si = 0; si < 2; ++si) {
            leg& L = m_legs[si];
            std::size_t extra = 0;
            bool slot3 = false;
            for (int k = 1; k < L.count; ++k) {
                chain_joint& c = L.joints[static_cast<std::size_t>(k)];
                if (k >= L.hip) {
                    c.lane = 2 * static_cast<std::size_t>(k - L.hip);
                    c.lane_stride = detail::euler_slot;
                    for (std::size_t q = 0; q < 3; ++q)
                        m_main_dof[si][3 * static_cast<std::size_t>(k - L.hip) + q] = c.dof[q];
                    continue;
                }
                if (c.rotations == 0) continue;
                if (!slot3) {
                    c.lane = 6;
                    c.lane_stride = detail::euler_slot;
                    slot3 = true;
                } else {
                    c.lane = row_lanes + 6 * extra++;
                    c.lane_stride = 2;
                }
                for (int i = 0; i < c.rotations; ++i) {
                    m_extra_lane[m_extra_count] = c.lane + c.lane_stride * static_cast<std::size_t>(i) + si;
                    m_extra_dof[m_extra_count++] = c.dof[i];
                }
            }
            lanes = std::max(lanes, row_lanes + 6 * extra);
        }
        m_angle_lanes = lanes_up(lanes);
        m_leg_base[0] = m_leg_base[1] = -1;
        for (std::size_t si = 0; si < 2; ++si) {
            bool contiguous = m_main_dof[si][0] >= 0;
            for (std::size_t j = 1; j < 9; ++j) contiguous = contiguous && m_main_dof[si][j] == m_main_dof[si][0] + static_cast<int>(j);
            if (contiguous) m_leg_base[si] = m_main_dof[si][0];
        }
    }
    // R <- R R_axis(angle) from the angle's cosine and sine (post_rotate_axis of skeleton/kinematics.hpp), with the
    // two mixed columns known at compile time.
    // On a local copy m (column-major, 9 scalars) that the compiler keeps in registers.
    // T: Scalar, or detail::pair_v (both legs, the paired path).
    template <int Axis, class T>
    EIGEN_ALWAYS_INLINE static void post_rotate_fixed(T* m, const T& c, const T& s) noexcept {
        constexpr int i = (Axis + 1) % 3, k = (Axis + 2) % 3;
        for (int e = 0; e < 3; ++e) {
            const T a = m[3 * i + e], b = m[3 * k + e];
            m[3 * i + e] = c * a + s * b;
            m[3 * k + e] = c * b - s * a;
        }
    }
    template <int A, int B, int C, class T>
    EIGEN_ALWAYS_INLINE static void post_rotate3(T* m, const T* c, const T* s) noexcept {
        post_rotate_fixed<A>(m, c[0], s[0]);
        post_rotate_fixed<B>(m, c[1], s[1]);
        post_rotate_fixed<C>(m, c[2], s[2]);
    }
    // m <- m R_c: joint c's elementary rotations from their cosines co and sines si (one switch on the axis order).
    template <class T>
    EIGEN_ALWAYS_INLINE static void rotate_joint(const chain_joint& c, T* m, const T* co, const T* si) noexcept {
        switch (c.order_code) {
            case 5: post_rotate3<0, 1, 2>(m, co, si); break;
            case 7: post_rotate3<0, 2, 1>(m, co, si); break;
            case 11: post_rotate3<1, 0, 2>(m, co, si); break;
            case 15: post_rotate3<1, 2, 0>(m, co, si); break;
            case 19: post_rotate3<2, 0, 1>(m, co, si); break;
            case 21: post_rotate3<2, 1, 0>(m, co, si); break;
            default:
                for (int i = 0; i < c.rotations; ++i) {
                    if (c.axis[i] == 0)
                        post_rotate_fixed<0>(m, co[i], si[i]);
                    else if (c.axis[i] == 1)
                        post_rotate_fixed<1>(m, co[i], si[i]);
                    else
                        post_rotate_fixed<2>(m, co[i], si[i]);
                }
        }
    }
    // chain_fk of leg si from the cosines and sines of the sin/cos batch (cs, sn; chain_joint::lane): the world
    // rotation is carried in nine local scalars (registers) from joint to joint, each joint's three elementary
    // rotations applied with their axes known at compile time (one switch on the joint's axis order).
    void chain_fk_fast(const leg& L, std::size_t si, const mat3& r0, const vec3& p0, const Scalar* ch, const Scalar* cs,
                       const Scalar* sn, mat3* R, vec3* P) const noexcept {
        Scalar m[9];
        for (int e = 0; e < 9; ++e) m[e] = r0.data()[e];
        Scalar px = p0.x(), py = p0.y(), pz = p0.z();
        R[0] = r0;
        P[0] = p0;
        for (int k = 1; k < L.count; ++k) {
            const chain_joint& c = L.joints[static_cast<std::size_t>(k)];
            const vec3 t = c.has_position ? local_translation(c, ch) : c.offset;
            px += m[0] * t.x() + m[3] * t.y() + m[6] * t.z();
            py += m[1] * t.x() + m[4] * t.y() + m[7] * t.z();
            pz += m[2] * t.x() + m[5] * t.y() + m[8] * t.z();
            Scalar co[3] = {1, 1, 1}, sv[3] = {0, 0, 0};
            for (int i = 0; i < c.rotations; ++i) {
                const std::size_t at = c.lane + c.lane_stride * static_cast<std::size_t>(i) + si;
                co[i] = cs[at];
                sv[i] = sn[at];
            }
            rotate_joint(c, m, co, sv);
            for (int e = 0; e < 9; ++e) R[k].data()[e] = m[e];
            P[k] = vec3(px, py, pz);
        }
    }

    // The sin/cos batch when it is the rows alone (no joint above the hip with rotation channels): its lane blocks
    // built in registers from the channels (no scalar stores read back as vectors), the same arithmetic as
    // detail::fast_sincos. Returns false, having computed nothing that is used, where it does not apply (or with an
    // angle outside fast_sincos' range: the caller's batch then takes the C library for that block, as always).
    bool batch_in_registers(const Scalar* ch, Scalar* ang, Scalar* sn, Scalar* cs) const noexcept {
#if defined(LOCO_LANE_VECTORS)
        if (m_extra_count != 0) return false;
        using LV = typename detail::lane_block<Scalar>::type;
        using LB = typename detail::lane_block<Scalar>::bits;
        constexpr std::size_t W = detail::lane_block<Scalar>::width, L8 = detail::euler_slot;
        // (Scalar loads, lane inserts: the step has just written the channels with scalar stores, which a wider
        // load would wait for.)
        LV v[row_lanes / W];
        for (std::size_t o = 0; o < row_lanes; o += W) {
            LV x{};  // lanes 6 and 7 of a row: no joint (slot 3 is empty)
            for (std::size_t l = 0; l < W; ++l) {
                const std::size_t lane = o + l, j = lane % L8, q = lane / L8;
                if (j < 6) x[l] = ch[static_cast<std::size_t>(m_main_dof[j & 1][3 * (j >> 1) + q])];
            }
            v[o / W] = x;
        }
        LB out{};
        for (std::size_t o = 0; o < row_lanes; o += W) {
            LV a;
            detail::lane_abs<Scalar>(a, v[o / W]);
            out |= ~(a <= Scalar(detail::fast_trig_limit));
        }
        for (std::size_t o = 0; o < row_lanes; o += W) detail::lane_store(ang + o, v[o / W]);
        if (detail::lane_any<Scalar>(out)) return false;
#if defined(LOCO_WIDE_FLOAT)
        if constexpr (sizeof(Scalar) == sizeof(float) && W == 8 && row_lanes == 24) {  // rows 0, 1 in one wide_block
            const detail::wide_block w01 =
                __builtin_shufflevector(v[0], v[1], 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
            detail::wide_block s01, c01;
            detail::lane_sincos<Scalar>(w01, s01, c01);
            detail::lane_store(sn, s01);
            detail::lane_store(cs, c01);
            LV so, co;
            detail::lane_sincos<Scalar>(v[2], so, co);
            detail::lane_store(sn + 16, so);
            detail::lane_store(cs + 16, co);
            return true;
        }
#endif
        for (std::size_t o = 0; o < row_lanes; o += W) {
            LV so, co;
            detail::lane_sincos<Scalar>(v[o / W], so, co);
            detail::lane_store(sn + o, so);
            detail::lane_store(cs + o, co);
        }
        return true;
#else
        (void)ch, (void)ang, (void)sn, (void)cs;
        return false;
#endif
    }

    // Per-leg work of one frame.
    struct leg_frame {
        mat3 R[max_chain];
        vec3 P[max_chain];
        leg_points p;
        bool active = false;  // locked or releasing at the start of the frame, or about to lock
        bool solve = false;   // IK and channel write this frame
    };

    // Both legs of one frame: the stance bookkeeping of each leg; when a leg is (or becomes) locked or fading, one
    // sincos batch for both chains (the layout of row_lanes), chain forward kinematics, the lock state machine and the
    // IK, then one atan2 batch for both legs' Euler angles. Paired (m_paired: both legs have the same chain
    // structure): forward kinematics and IK run on both legs at once, one per lane of a two-lane vector (pair_fk,
    // pair_solve), also when only one of them is active (the other's lanes are computed and not used); the per-leg
    // path is the reference, and takes over for a frame in which a solving leg meets one of the IK's degenerate cases.
    template <foot_lock_path Path>
    void run_legs(foot_lock_state<Scalar>& st, const blend_weights<Scalar>& b,
                  Scalar phase, Scalar dt, const root_transform<Scalar>& root, Scalar* ch,
                  foot_lock_report<Scalar>& rep) const noexcept {
        leg_frame lf[2];
        bool any = false;
        bool stance_now[2];
        stance_both(b, phase, stance_now);
        for (std::size_t si = 0; si < 2; ++si) {
            foot_lock_foot<Scalar>& f = st.feet[si];
            const bool stance = stance_now[si];
            if (!st.started) f.stance = stance;  // first frame: a foot already in stance locks where it is
            if (!stance) f.blocked = false;
            rep.stance[si] = stance;
            if (f.mode == foot_lock_mode::free && (!stance || f.blocked)) {
                f.stance = stance;  // nothing to do (most of the swing): the animated leg stays as it is
                rep.mode[si] = f.mode;
                continue;
            }
            lf[si].active = true;
            any = true;
        }
        if (!any) return;
#if defined(LOCO_LANE_VECTORS)
        const bool paired = Path != foot_lock_path::per_leg && m_paired;
#else
        constexpr bool paired = false;
#endif
        constexpr std::size_t L8 = detail::euler_slot;

        // Sines and cosines of both chains' rotation channels (both legs, active or not), one batch.
        Scalar ang[max_lanes], sn[max_lanes], cs[max_lanes];
        if (!batch_in_registers(ch, ang, sn, cs)) sincos_batch(ch, ang, sn, cs);
        const mat3 root_rotation = detail::quaternion_matrix(root.rotation);

#if defined(LOCO_LANE_VECTORS)
        pair_frame pf;
        if (paired) {
            pair_fk(root_rotation, root.position, cs, sn, pf);
            for (std::size_t si = 0; si < 2; ++si) pair_points(pf, si, lf[si].p);
        }
#endif
        // The stages below run over both legs in turn (FK, then the lock state, then the IK, then the new local
        // rotations), so that the two legs' independent dependency chains overlap in the processor.
        if (!paired) fk_legs(lf, root_rotation, root.position, ch, cs, sn);
        detail::two_bone_lengths<Scalar> len[2];
        Scalar reach[2] = {0, 0}, d[2][2] = {{0, 0}, {0, 0}};
        bool any_solve = false;
        for (std::size_t si = 0; si < 2; ++si) {
            leg_frame& w = lf[si];
            if (!w.active) continue;
            const leg& L = m_legs[si];
            len[si] = L.fixed_lengths ? L.lengths
                                      : detail::two_bone_lengths<Scalar>::from_squares((w.p.knee - w.p.hip).squaredNorm(),
                                                                                      (w.p.ankle - w.p.knee).squaredNorm());
            reach[si] = m_options.max_reach * (len[si].l1 + len[si].l2);
            if (!update_state(st.feet[si], w.p, reach[si], dt, rep, si, d[si])) continue;
            w.solve = any_solve = true;
        }
        if (!any_solve) return;
        // New local rotations of hip, knee and ankle (A^T B each) -> the atan2 arguments of their Euler angles, one
        // joint lane each (detail::euler_nearest_batch: lane 2 joint + leg), with the animated angles (the first rows
        // of the sin/cos batch) as the branch reference; one batch for both legs.
        Scalar out[3 * L8];
        bool solved = false;
#if defined(LOCO_LANE_VECTORS)
        if (paired) {
            const bool solve[2] = {lf[0].solve, lf[1].solve};
            detail::pair_euler_args<Scalar> e;
            solved = Path != foot_lock_path::paired_fallback && pair_solve(pf, d, reach, solve, e);
            rep.paired = solved;
            if (solved) {
                // The Euler batch from the pairs in registers (its rows built by shuffles, not read back from
                // scalar stores), the animated angles from the sin/cos batch.
                using LV = typename detail::lane_block<Scalar>::type;
                constexpr std::size_t W = detail::lane_block<Scalar>::width, B = L8 / W;
                LV ry[3][B], rx[3][B];
                for (std::size_t q = 0; q < 3; ++q) {
#if defined(__clang__) || __GNUC__ >= 12
                    if constexpr (sizeof(Scalar) == sizeof(float)) {
                        if (e.packed) {
                            detail::packed_row<Scalar>(e.y[0][q], e.y[2][q], ry[q]);
                            detail::packed_row<Scalar>(e.x[0][q], e.x[2][q], rx[q]);
                            continue;
                        }
                    }
#endif
                    detail::pair_row<Scalar>(e.y[0][q], e.y[1][q], e.y[2][q], ry[q]);
                    detail::pair_row<Scalar>(e.x[0][q], e.x[1][q], e.x[2][q], rx[q]);
                }
                for (std::size_t o = 0; o < B; ++o) {
                    LV yy[3], xx[3], nn[3], ss[3], cc[3], oo[3];
                    for (std::size_t q = 0; q < 3; ++q) {
                        yy[q] = ry[q][o];
                        xx[q] = rx[q][o];
                        detail::lane_load(nn[q], ang + q * L8 + o * W);
                        detail::lane_load(ss[q], sn + q * L8 + o * W);
                        detail::lane_load(cc[q], cs + q * L8 + o * W);
                    }
                    detail::euler_nearest_block<Scalar>(yy, xx, nn, ss, cc, oo);
#if defined(__clang__) || __GNUC__ >= 12
                    if constexpr (B == 1) {
                        if (m_leg_base[0] >= 0 && m_leg_base[1] >= 0) {  // the new angles from registers (else through `out`)
                            if (lf[0].solve) detail::write_leg_row<Scalar, 0>(oo, ch + m_leg_base[0]);
                            if (lf[1].solve) detail::write_leg_row<Scalar, 1>(oo, ch + m_leg_base[1]);
                            return;
                        }
                    }
#endif
                    for (std::size_t q = 0; q < 3; ++q) detail::lane_store(out + q * L8 + o * W, oo[q]);
                }
            } else {
                for (std::size_t si = 0; si < 2; ++si)
                    if (lf[si].solve) unpair(pf, si, lf[si]);
            }
        }
#endif
        if (!solved) solve_legs(lf, d, reach, len, ang, sn, cs, out);
        for (std::size_t si = 0; si < 2; ++si) {
            if (!lf[si].solve) continue;
            for (std::size_t j = 0; j < 9; ++j) ch[static_cast<std::size_t>(m_main_dof[si][j])] = out[(j % 3) * L8 + 2 * (j / 3) + si];
        }
    }

    // run_legs' parts off the paired path's frame, out of line so that the frame's code stays compact (measured:
    // about 3 points of a step's cost with the lock, float, 8 alternating rounds): the sin/cos batch through memory
    // (joints above the hip with rotation channels, or an angle out of batch_in_registers' range), the per-leg
    // forward kinematics and the per-leg IK, Euler arguments and batch.
    EIGEN_DONT_INLINE void sincos_batch(const Scalar* ch, Scalar* ang, Scalar* sn, Scalar* cs) const noexcept {
        constexpr std::size_t L8 = detail::euler_slot;
        for (std::size_t i = 0; i < m_angle_lanes; ++i) ang[i] = Scalar(0);
        for (std::size_t si = 0; si < 2; ++si)
            for (std::size_t j = 0; j < 9; ++j)
                ang[(j % 3) * L8 + 2 * (j / 3) + si] = ch[static_cast<std::size_t>(m_main_dof[si][j])];
        for (std::size_t e = 0; e < m_extra_count; ++e) ang[m_extra_lane[e]] = ch[static_cast<std::size_t>(m_extra_dof[e])];
        detail::fast_sincos<Scalar>(ang, sn, cs, m_angle_lanes);
    }
    EIGEN_DONT_INLINE void fk_legs(leg_frame* lf, const mat3& r0, const vec3& p0, const Scalar* ch, const Scalar* cs,
                                   const Scalar* sn) const noexcept {
        for (std::size_t si = 0; si < 2; ++si) {
            leg_frame& w = lf[si];
            if (!w.active) continue;
            const leg& L = m_legs[si];
            chain_fk_fast(L, si, r0, p0, ch, cs, sn, w.R, w.P);
            w.p = points(L, ch, w.R, w.P);
        }
    }
    EIGEN_DONT_INLINE void solve_legs(const leg_frame* lf, const Scalar (&d)[2][2], const Scalar (&reach)[2],
                                      const detail::two_bone_lengths<Scalar> (&len)[2], const Scalar* ang,
                                      const Scalar* sn, const Scalar* cs, Scalar* out) const noexcept {
        constexpr std::size_t L8 = detail::euler_slot;
        Scalar ey[3 * L8], ex[3 * L8];
        for (std::size_t i = 0; i < 3 * L8; ++i) {
            ey[i] = Scalar(0);
            ex[i] = Scalar(1);
        }
        detail::two_bone_rotations<Scalar> iks[2];
        for (std::size_t si = 0; si < 2; ++si)
            if (lf[si].solve) {
                const leg_points& p = lf[si].p;
                iks[si] = detail::lock_leg_ik<Scalar>(p.hip, p.knee, p.ankle, p.toe, d[si], reach[si], len[si]);
            }
        for (std::size_t si = 0; si < 2; ++si)
            if (lf[si].solve) leg_euler_args(m_legs[si], lf[si].R, iks[si], si, ey, ex);
        detail::euler_nearest_batch<Scalar>(ey, ex, ang, sn, cs, out);
    }

    // The atan2 arguments of the new local rotations of hip, knee and ankle of leg si into lanes 2 k + si.
    static void leg_euler_args(const leg& L, const mat3* R, const detail::two_bone_rotations<Scalar>& ik, std::size_t si,
                               Scalar* ey, Scalar* ex) noexcept {
        const mat3 thigh = detail::mul3(ik.root_delta, R[L.hip]);
        const mat3 tk = detail::mul3(ik.root_delta, R[L.knee]);
        mat3 shin;
        for (int j = 0; j < 3; ++j) shin.col(j) = ik.apply_mid(vec3(tk.col(j)));
        const mat3* a3[3] = {&R[L.hip - 1], &thigh, &shin};
        const mat3* b3[3] = {&thigh, &shin, &R[L.ankle]};
        const int idx[3] = {L.hip, L.knee, L.ankle};
        for (std::size_t k = 0; k < 3; ++k)
            detail::euler_args<Scalar>(L.joints[static_cast<std::size_t>(idx[k])].order_code, *a3[k], *b3[k], ey, ex,
                                       2 * k + si);
    }

#if defined(LOCO_LANE_VECTORS)
    // ---- The paired path: both legs in the two lanes of detail::pair_v (lane 0 left, lane 1 right) ---------------
    // The same operations in the same order as the per-leg path (chain_fk_fast + points, detail::lock_leg_ik,
    // leg_euler_args), lane-wise: bit-identical results where the compiler contracts no multiply-add (tested).
    using pv = detail::pair_v<Scalar>;
    using pmask = detail::pair_mask<Scalar>;
    // What the IK and the new local rotations read: the world rotations of the hip's parent, hip, knee and ankle (q =
    // 0 to 3), the world positions of hip, knee, ankle, toe and heel point (j = 0 to 4), both legs, in the layout of
    // col_fk: column c of rotation q in R[q][c], lanes (row 0 left, row 0 right, row 1 left, row 1 right, row 2 left,
    // row 2 right, -, -), position j in P[j] likewise (x, y, z for the rows). rot() and pos() load one entry's pair.
    struct pair_frame {
        alignas(64) Scalar R[4][3][8];
        alignas(64) Scalar P[5][8];
        void rot(pv& v, int q, int e) const noexcept { detail::pair_load<Scalar>(v, &R[q][e / 3][2 * (e % 3)]); }
        void pos(pv& v, int j, int i) const noexcept { detail::pair_load<Scalar>(v, &P[j][2 * i]); }
        // Float: (rotation q0's entry e, rotation q1's entry e) in lanes (0, 1), (2, 3), two 8-byte loads.
        void rot_pair(pv& v, int q0, int q1, int e) const noexcept {
            static_assert(sizeof(Scalar) == sizeof(float), "float's four-lane pairs");
            std::memcpy(&v, &R[q0][e / 3][2 * (e % 3)], 2 * sizeof(Scalar));
            std::memcpy(reinterpret_cast<char*>(&v) + 2 * sizeof(Scalar), &R[q1][e / 3][2 * (e % 3)], 2 * sizeof(Scalar));
        }
        void set_rot(int q, const pv* m) noexcept {
            for (int e = 0; e < 9; ++e) std::memcpy(&R[q][e / 3][2 * (e % 3)], &m[e], 2 * sizeof(Scalar));
        }
        void set_pos(int j, const pv* p) noexcept {
            for (int i = 0; i < 3; ++i) std::memcpy(&P[j][2 * i], &p[i], 2 * sizeof(Scalar));
        }
    };
    // chain_fk_fast and points() of both legs (the same axis orders, offsets side by side: m_pair_offset): the joints
    // above the hip one by one, then hip, knee and ankle unrolled, their shared axis order (m_leg_order) a template
    // argument where they have one (no switch per joint).
    void pair_fk(const mat3& r0, const vec3& p0, const Scalar* cs, const Scalar* sn, pair_frame& w) const noexcept {
        if (m_leg_order < 0) {
            pair_fk_order<-1>(r0, p0, cs, sn, w);
            return;
        }
        detail::with_axis_order(m_leg_order, [&](auto i, auto j, auto k) {  // a Tait-Bryan code (create())
            pair_fk_order<9 * decltype(i)::value + 3 * decltype(j)::value + decltype(k)::value>(r0, p0, cs, sn, w);
        });
    }
    // Order: the order code of hip, knee and ankle, or -1 (each joint's own, rotate_joint).
    template <int Order>
    void pair_fk_order(const mat3& r0, const vec3& p0, const Scalar* cs, const Scalar* sn, pair_frame& w) const noexcept {
        const leg& L = m_legs[0];
#if defined(LOCO_COL_FK)
        if constexpr (Order >= 0 && detail::col_block<Scalar>::available) {
            if (L.hip == 1) {
                col_fk<Order>(r0, p0, cs, sn, w);
                return;
            }
        }
#endif
        pv m[9], p[3];
        for (int e = 0; e < 9; ++e) detail::pair_splat<Scalar>(m[e], r0.data()[e]);
        for (int i = 0; i < 3; ++i) detail::pair_splat<Scalar>(p[i], p0[i]);
        const auto H = static_cast<std::size_t>(L.hip);
        if (H > 1) pair_above_hip(cs, sn, m, p);
        w.set_rot(0, m);
        for (std::size_t j = 0; j < 3; ++j) {
            pair_joint<Order>(H + j, cs, sn, m, p);
            w.set_rot(static_cast<int>(j) + 1, m);
            w.set_pos(static_cast<int>(j), p);
        }
        pv t[3], o[3], q[3];
        for (std::size_t i = 0; i < 3; ++i) detail::pair_load_full<Scalar>(t[i], m_pair_toe[i]);
        detail::pair_mv<Scalar>(m, t, o);
        for (std::size_t i = 0; i < 3; ++i) q[i] = p[i] + o[i];
        w.set_pos(3, q);
        for (std::size_t i = 0; i < 3; ++i) detail::pair_load_full<Scalar>(t[i], m_pair_heel[i]);
        detail::pair_mv<Scalar>(m, t, o);
        for (std::size_t i = 0; i < 3; ++i) q[i] = p[i] + o[i];
        w.set_pos(4, q);
    }
#if defined(LOCO_COL_FK)
    // pair_fk_order for a chain whose hip is the root's child, both legs in the lanes of col_block vectors, one matrix
    // column (three rows of two legs) in each: an elementary rotation is two multiplies and two multiply-adds on
    // two columns instead of twelve on the six pairs it changes, the same lane-wise arithmetic (pair_joint,
    // post_rotate_fixed); the columns and positions stored as they are (pair_frame's layout).
    template <int Order>
    void col_fk(const mat3& r0, const vec3& p0, const Scalar* cs, const Scalar* sn, pair_frame& w) const noexcept {
        using C = typename detail::col_block<Scalar>::type;
        const std::size_t H = static_cast<std::size_t>(m_legs[0].hip);
        const Scalar* R = r0.data();
        C col[3], pos, t[3], co[3], si[3];
        for (int j = 0; j < 3; ++j)
            col[j] = C{R[3 * j], R[3 * j], R[3 * j + 1], R[3 * j + 1], R[3 * j + 2], R[3 * j + 2], 0, 0};
        pos = C{p0[0], p0[0], p0[1], p0[1], p0[2], p0[2], 0, 0};
        for (int j = 0; j < 3; ++j) detail::lane_store(w.R[0][j], col[j]);
        for (std::size_t j = 0; j < 3; ++j) {
            const chain_joint& c = m_legs[0].joints[H + j];
            for (std::size_t a = 0; a < 3; ++a) detail::col_broadcast<Scalar>(t[a], m_pair_offset[H + j][a]);
            pos += col[0] * t[0] + col[1] * t[1] + col[2] * t[2];
            for (std::size_t i = 0; i < 3; ++i) {
                detail::col_broadcast<Scalar>(co[i], cs + c.lane + c.lane_stride * i);
                detail::col_broadcast<Scalar>(si[i], sn + c.lane + c.lane_stride * i);
            }
            col_rotate<Order / 9>(col, co[0], si[0]);
            col_rotate<Order / 3 % 3>(col, co[1], si[1]);
            col_rotate<Order % 3>(col, co[2], si[2]);
            for (std::size_t q = 0; q < 3; ++q) detail::lane_store(w.R[j + 1][q], col[q]);
            detail::lane_store(w.P[j], pos);
        }
        for (std::size_t a = 0; a < 3; ++a) detail::col_broadcast<Scalar>(t[a], m_pair_toe[a]);
        detail::lane_store(w.P[3], C(pos + (col[0] * t[0] + col[1] * t[1] + col[2] * t[2])));
        for (std::size_t a = 0; a < 3; ++a) detail::col_broadcast<Scalar>(t[a], m_pair_heel[a]);
        detail::lane_store(w.P[4], C(pos + (col[0] * t[0] + col[1] * t[1] + col[2] * t[2])));
    }
    // post_rotate_fixed on columns: m <- m R_axis(angle), columns (Axis + 1) % 3 and (Axis + 2) % 3 mixed.
    template <int Axis, class C>
    EIGEN_ALWAYS_INLINE static void col_rotate(C* m, const C& c, const C& s) noexcept {
        constexpr int i = (Axis + 1) % 3, k = (Axis + 2) % 3;
        const C a = m[i], b = m[k];
        m[i] = c * a + s * b;
        m[k] = c * b - s * a;
    }
#endif
    // The joints between the root and the hip (not inlined: the usual chain has none).
    EIGEN_DONT_INLINE void pair_above_hip(const Scalar* cs, const Scalar* sn, pv* m, pv* p) const noexcept {
        const auto H = static_cast<std::size_t>(m_legs[0].hip);
        for (std::size_t k = 1; k < H; ++k) pair_joint<-1>(k, cs, sn, m, p);
    }
    // Chain joint k of both legs: p += m offset, m <- m R_k (Order: its order code, or -1: rotate_joint).
    template <int Order>
    EIGEN_ALWAYS_INLINE void pair_joint(std::size_t k, const Scalar* cs, const Scalar* sn, pv* m, pv* p) const noexcept {
        const chain_joint& c = m_legs[0].joints[k];
        pv t[3];
        for (std::size_t i = 0; i < 3; ++i) detail::pair_load_full<Scalar>(t[i], m_pair_offset[k][i]);
        p[0] += m[0] * t[0] + m[3] * t[1] + m[6] * t[2];
        p[1] += m[1] * t[0] + m[4] * t[1] + m[7] * t[2];
        p[2] += m[2] * t[0] + m[5] * t[1] + m[8] * t[2];
        if constexpr (Order >= 0) {
            pv co[3], si[3];
            for (std::size_t i = 0; i < 3; ++i) {
                detail::pair_load<Scalar>(co[i], cs + c.lane + c.lane_stride * i);
                detail::pair_load<Scalar>(si[i], sn + c.lane + c.lane_stride * i);
            }
            post_rotate3<Order / 9, Order / 3 % 3, Order % 3>(m, co, si);
        } else {
            pv co[3] = {pv{} + Scalar(1), pv{} + Scalar(1), pv{} + Scalar(1)}, si[3] = {pv{}, pv{}, pv{}};
            for (int i = 0; i < c.rotations; ++i) {
                detail::pair_load<Scalar>(co[i], cs + c.lane + c.lane_stride * static_cast<std::size_t>(i));
                detail::pair_load<Scalar>(si[i], sn + c.lane + c.lane_stride * static_cast<std::size_t>(i));
            }
            rotate_joint(c, m, co, si);
        }
    }
    static void pair_points(const pair_frame& w, std::size_t si, leg_points& p) noexcept {
        for (int i = 0; i < 3; ++i) {
            const std::size_t l = 2 * static_cast<std::size_t>(i) + si;
            p.hip[i] = w.P[0][l];
            p.knee[i] = w.P[1][l];
            p.ankle[i] = w.P[2][l];
            p.toe[i] = w.P[3][l];
            p.heel[i] = w.P[4][l];
        }
    }
    // Leg si of the pair as the per-leg path's frame (its fallback): the rotations leg_euler_args reads.
    void unpair(const pair_frame& w, std::size_t si, leg_frame& f) const noexcept {
        const int first = m_legs[0].hip - 1;
        for (std::size_t q = 0; q < 4; ++q)
            for (int e = 0; e < 9; ++e)
                f.R[static_cast<std::size_t>(first) + q].data()[e] = w.R[q][e / 3][2 * static_cast<std::size_t>(e % 3) + si];
    }
    // detail::lock_leg_ik and leg_euler_args of both legs (d: update_state's corrections, zero for a leg that does not
    // solve; its lanes are computed and not used).
    // Returns false, having written nothing that is used, when a solving leg meets a degenerate case of
    // place_two_bone (no bend plane) or rotation_between (opposite directions): the caller then takes the per-leg
    // path. (create() admitted the pair only with bone lengths above place_two_bone's tolerance.)
    EIGEN_ALWAYS_INLINE bool pair_solve(const pair_frame& w, const Scalar (&d)[2][2], const Scalar (&reach)[2],
                                        const bool (&solve)[2], detail::pair_euler_args<Scalar>& e) const noexcept {
        // (The rotations are loaded where they are used, not all at once: 36 pairs would not stay in registers.)
        pv hip[3], knee[3], ank[3], toe[3];
        for (int i = 0; i < 3; ++i) {
            w.pos(hip[i], 0, i);
            w.pos(knee[i], 1, i);
            w.pos(ank[i], 2, i);
            w.pos(toe[i], 3, i);
        }
        pv dx, dy, rch, lens[7];
        // Float: d with a load per entry. update_state has just written them one by one, and g++ read the four as one
        // 16-byte vector, which cannot take their values from the stores and waits for them to reach the cache (a
        // store-forwarding stall on the frame's dependency chain: foot_lock_only float 177 -> 169 ns). Double's pairs
        // are 16 bytes apart and were never merged: plain loads, as before.
        if constexpr (sizeof(Scalar) == sizeof(float)) {
            detail::pair_load<Scalar>(dx, detail::separate_load(d[0][0]), detail::separate_load(d[1][0]));
            detail::pair_load<Scalar>(dy, detail::separate_load(d[0][1]), detail::separate_load(d[1][1]));
        } else {
            detail::pair_load<Scalar>(dx, d[0][0], d[1][0]);
            detail::pair_load<Scalar>(dy, d[0][1], d[1][1]);
        }
        detail::pair_load<Scalar>(rch, reach[0], reach[1]);
        for (std::size_t i = 0; i < 7; ++i) detail::pair_load_full<Scalar>(lens[i], m_pair_len[i]);
        pmask live;
        for (std::size_t l = 0; l < sizeof(pv) / sizeof(Scalar); ++l) live[l] = solve[l & 1] ? -1 : 0;
        pv D1[9];
        detail::pair_terms<Scalar> T2;
        pmask bad;
        detail::lock_leg_ik_pair<Scalar>(bad, hip, knee, ank, toe, dx, dy, rch, lens, D1, T2);
        if (detail::pair_any<Scalar>(bad & live)) return false;
        // leg_euler_args.
#if defined(__clang__) || __GNUC__ >= 12
        if constexpr (sizeof(Scalar) == sizeof(float)) {
            if (m_leg_order >= 0) {
                // Float: the pair vectors' idle lanes 2, 3 carry a second matrix (the same lane-wise arithmetic):
                // C = D1 [R1 | R2] = [thigh | knee before the knee delta], S = T2 C = [* | shin], then hip and knee
                // in one euler_args call (euler_args_packed).
                pv B[9], C[9], S[9], X[9], Y[9], R3[9];
                for (int q = 0; q < 9; ++q) w.rot_pair(B[q], 1, 2, q);
                detail::pair_mul<Scalar>(D1, B, C);
                for (std::size_t j = 0; j < 3; ++j) detail::pair_between_apply<Scalar>(T2, C + 3 * j, S + 3 * j);
                for (int q = 0; q < 9; ++q) {
                    pv r0;
                    w.rot(r0, 0, q);
                    X[q] = __builtin_shufflevector(r0, C[q], 0, 1, 4, 5);
                    Y[q] = __builtin_shufflevector(C[q], S[q], 0, 1, 6, 7);
                    w.rot(R3[q], 3, q);
                }
                detail::euler_args_packed<Scalar>(m_leg_order, X, Y, S, R3, e);
                e.packed = true;
                return true;
            }
        }
#endif
        pair_euler(w, D1, T2, e);
        return true;
    }
    // pair_solve's new local rotations and Euler arguments, one joint per pair (double; float when hip, knee and
    // ankle have different axis orders), out of line: float's usual frame takes the packed path above.
    EIGEN_DONT_INLINE void pair_euler(const pair_frame& w, const pv* D1, const detail::pair_terms<Scalar>& T2,
                                      detail::pair_euler_args<Scalar>& e) const noexcept {
        const leg& L = m_legs[0];
        pv R[4][9];
        for (int q = 0; q < 4; ++q)
            for (int k = 0; k < 9; ++k) w.rot(R[q][k], q, k);
        const auto H = static_cast<std::size_t>(L.hip), K = static_cast<std::size_t>(L.knee),
                   A = static_cast<std::size_t>(L.ankle);
        pv thigh[9], shin[9], tk[9];
        detail::pair_mul<Scalar>(D1, R[1], thigh);
        detail::pair_mul<Scalar>(D1, R[2], tk);
        for (std::size_t j = 0; j < 3; ++j) detail::pair_between_apply<Scalar>(T2, tk + 3 * j, shin + 3 * j);
        if (m_leg_order >= 0) {  // one switch for the three joints
            detail::euler_args_pair3<Scalar>(m_leg_order, R[0], thigh, shin, R[3], e);
        } else {
            detail::euler_args_pair<Scalar>(L.joints[H].order_code, R[0], thigh, e.y[0], e.x[0]);
            detail::euler_args_pair<Scalar>(L.joints[K].order_code, thigh, shin, e.y[1], e.x[1]);
            detail::euler_args_pair<Scalar>(L.joints[A].order_code, shin, R[3], e.y[2], e.x[2]);
        }
    }
#endif

    // The lock state machine of one active foot (header comment: lock, release), from the animated leg's points.
    // Writes the horizontal correction to apply into d; returns false when the foot ends the frame free.
    EIGEN_ALWAYS_INLINE bool update_state(foot_lock_foot<Scalar>& f, const leg_points& p, Scalar reach, Scalar dt,
                      foot_lock_report<Scalar>& rep, std::size_t si, Scalar* d) const noexcept {
        const bool stance = rep.stance[si];
        const Scalar sole = m_options.sole_depth;
        if (f.mode == foot_lock_mode::locked && !stance) {
            start_release(f, foot_lock_release::stance_end);
            rep.released[si] = foot_lock_release::stance_end;
        }
        if (f.mode != foot_lock_mode::locked && stance && !f.blocked) {
            // Lock: the anchor is where the support point is now, with what is applied now (continuity).
            f.toe_support = p.toe.z() - sole < p.heel.z();
            const vec3& s = f.toe_support ? p.toe : p.heel;
            const Scalar cur[2] = {f.mode == foot_lock_mode::releasing ? f.offset[0] * f.fade : Scalar(0),
                                   f.mode == foot_lock_mode::releasing ? f.offset[1] * f.fade : Scalar(0)};
            f.anchor[0] = s.x() + cur[0];
            f.anchor[1] = s.y() + cur[1];
            f.anchor[2] = s.z();
            f.mode = foot_lock_mode::locked;
            f.fade = Scalar(1);
            f.last_release = foot_lock_release::none;
        }
        d[0] = d[1] = Scalar(0);
        if (f.mode == foot_lock_mode::locked) {
            // Support point: switch with hysteresis, re-anchoring so that the correction stays continuous.
            const Scalar h = m_options.support_hysteresis;
            const bool to_toe = !f.toe_support && p.toe.z() - sole < p.heel.z() - h;
            const bool to_heel = f.toe_support && p.heel.z() < p.toe.z() - sole - h;
            if (to_toe || to_heel) {
                const vec3& old_s = f.toe_support ? p.toe : p.heel;
                const Scalar ox = f.anchor[0] - old_s.x(), oy = f.anchor[1] - old_s.y();
                f.toe_support = to_toe;
                const vec3& ns = f.toe_support ? p.toe : p.heel;
                f.anchor[0] = ns.x() + ox;
                f.anchor[1] = ns.y() + oy;
                f.anchor[2] = ns.z();
            }
            const vec3& s = f.toe_support ? p.toe : p.heel;
            d[0] = f.anchor[0] - s.x();
            d[1] = f.anchor[1] - s.y();
            const vec3 target(p.ankle.x() + d[0], p.ankle.y() + d[1], p.ankle.z());
            const bool too_far = d[0] * d[0] + d[1] * d[1] > m_options.max_correction * m_options.max_correction;
            const bool out_of_reach = (target - p.hip).squaredNorm() > reach * reach;
            if (too_far || out_of_reach) {
                const foot_lock_release why = too_far ? foot_lock_release::max_correction : foot_lock_release::reach;
                start_release(f, why);
                rep.released[si] = why;
            }
        }
        if (f.mode == foot_lock_mode::releasing) advance_release(f, dt, d);
        f.applied[0] = d[0];
        f.applied[1] = d[1];
        f.stance = stance;
        rep.mode[si] = f.mode;
        rep.correction[si] = std::sqrt(d[0] * d[0] + d[1] * d[1]);
        return f.mode != foot_lock_mode::free;
    }

    // A release fades on by dt (smoothstep over options.release_time); d = the correction still applied. The foot
    // is free when the fade reaches 0.
    void advance_release(foot_lock_foot<Scalar>& f, Scalar dt, Scalar* d) const noexcept {
        f.release_elapsed += dt;
        f.fade = m_options.release_time > Scalar(0) ? Scalar(1) - detail::smoothstep01(f.release_elapsed / m_options.release_time)
                                                   : Scalar(0);
        d[0] = f.offset[0] * f.fade;
        d[1] = f.offset[1] * f.fade;
        if (!(f.fade > Scalar(0))) {
            f.mode = foot_lock_mode::free;
            f.fade = Scalar(0);
            d[0] = d[1] = Scalar(0);
        }
    }

    const motion_library<Scalar>* m_lib = nullptr;  // not owned; must outlive the foot lock
    // The sin/cos batch (assign_lanes): its size (a multiple of detail::trig_lanes, >= row_lanes), the DOFs of the
    // rotation channels of hip, knee and ankle of each leg ([si][3 joint + q], joint 0 hip, 1 knee, 2 ankle; also
    // where the new angles are written), and the channels of the joints above the hip (lane, DOF).
    std::size_t m_angle_lanes = row_lanes;
    int m_main_dof[2][9] = {};
    // m_main_dof[si][0] where leg si's nine channels are consecutive (m_main_dof[si][j] = base + j; the usual BVH
    // layout), else -1: the paired path then writes the new angles from registers (write_leg_row).
    int m_leg_base[2] = {-1, -1};
    std::size_t m_extra_count = 0;
    std::size_t m_extra_lane[2 * 3 * max_chain] = {};
    int m_extra_dof[2 * 3 * max_chain] = {};
    foot_lock_options<Scalar> m_options;
    std::size_t m_dofs = 0;
    std::array<leg, 2> m_legs{};
    // The library's stance intervals, flat (one contiguous block per sample, read by stance_both() every frame): per
    // sample and slot k (m_stance_slots per foot), pair_width starts (left, right repeated), then pair_width ends;
    // unused slots are empty ([2, 2) contains no phase).
    std::size_t m_stance_slots = 0;
    std::size_t m_stance_rows = 0;  // the library's sample count
    std::vector<Scalar> m_stance_pairs;
    // The paired path (run_legs): both legs with the same chain (joint count, rotation axes per joint, no position
    // channels in it or at the toe, bone lengths above place_two_bone's tolerance); their constants side by side,
    // [..][0] left, [..][1] right.
    bool m_paired = false;
    int m_leg_order = -1;    // the order code shared by hip, knee and ankle (the same on both legs when paired), else -1
    // (pair_width lanes each: left, right repeated, so that one 16-byte load gives detail::pair_v.)
    static constexpr std::size_t pair_width = 16 / sizeof(Scalar);
    Scalar m_pair_offset[max_chain][3][pair_width] = {};  // chain joint k's offset from its parent, per axis
    Scalar m_pair_toe[3][pair_width] = {}, m_pair_heel[3][pair_width] = {};
    // l1, l2, l1^2, l2^2, |l1 - l2| (two_bone_lengths, place_two_bone's dmin), 1 / l1^2, 1 / l2^2
    Scalar m_pair_len[7][pair_width] = {};
};

}  // namespace loco

#endif
