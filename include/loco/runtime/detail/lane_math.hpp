// Batched polynomial sin, cos and atan2 of the foot lock's fast path (runtime/detail/foot_lock_fast.hpp), on lane
// vectors (detail/lane_vectors.hpp). Branch-free, deterministic (IEEE arithmetic in round-to-nearest mode), no
// table, no allocation. tests/runtime/test_foot_lock.cpp checks them against the C library.
//   sin, cos: x = k pi/2 + y, k = round(2x/pi), y = x - k p1 - k p2 - k p3 (Cody-Waite: p1 + p2 + p3 = pi/2 and p1,
//             p2 carry 12 (float) / 30 (double) mantissa bits, so k p1 and k p2 are exact for |x| <= fast_trig_limit),
//             |y| <= pi/4; with t = y^2, sin y = y + y t S(t) and cos y = 1 + t C(t), S and C the Chebyshev fits
//             (mpmath.chebyfit) of (sin(sqrt t)/sqrt t - 1)/t and (cos(sqrt t) - 1)/t on t in [0, (pi/4)^2] with 3 and 4
//             (float; fit errors 2.0e-8, 3.1e-10, i.e. < 1.3e-8 resp. 2e-10 of the result) or 6 and 7 (double; 2.0e-17,
//             2.0e-19: < 1.3e-17 resp. 1.3e-19) coefficients; the quadrant k mod 4 swaps and negates them.
//             |x| > fast_trig_limit or non-finite: std::sin/std::cos for the whole lane block.
//   atan2:    r = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; for r > tan(pi/8), atan r = pi/4 + atan((r - 1)/(r + 1)),
//             so that the argument z has |z| <= tan(pi/8); atan z = z P(z^2), P the Chebyshev fit (mpmath.chebyfit)
//             of atan(sqrt t)/sqrt t on t in [0, tan^2(pi/8)] with 6 (float; fit error 6.2e-10) or 12 (double;
//             1.3e-18) coefficients; then the octant (pi/2 - a when |y| > |x|, pi - a when x < 0, -a when y < 0) as
//             one multiply-add, base +- z P (atan2_octant).
// The polynomials are evaluated with poly_estrin.
#ifndef LOCO_RUNTIME_DETAIL_LANE_MATH_HPP
#define LOCO_RUNTIME_DETAIL_LANE_MATH_HPP

#include <loco/core/scalar_traits.hpp>
#include <loco/runtime/detail/lane_vectors.hpp>

#if defined(LOCO_LANE_VECTORS)

#include <cmath>
#include <cstddef>

namespace loco {
namespace detail {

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
// then Horner in t^4 over those: a dependency chain of 3 to 4 multiply-adds instead of Horner's N - 1. No higher
// power than t^2 (t^4 for 12 terms, double only) is formed: with t = z^2 or y^2, float z^8 would be subnormal below
// |z| = 1.7e-5, which x86 computes in a slow microcode assist. T: Scalar or a lane vector of Scalar.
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
static_assert(trig_lanes % lane_block<double>::width == 0 && trig_lanes % lane_block<float>::width == 0,
              "a lane block is a whole number of vector blocks");

// r = v rounded to the nearest integer (ties to even) lane-wise, for |v| < 2^22 (float) / 2^51 (double).
template <class Scalar, class V>
EIGEN_ALWAYS_INLINE void lane_round_small(V& r, const V& v) noexcept {
    constexpr Scalar m = fast_trig<Scalar>::round_magic;
    r = (v + m) - m;
}
// Whether all trig_lanes values at x are finite with |x| <= fast_trig_limit (lane_sincos' range).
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

// sin and cos of one lane block v (in range: lane_in_fast_trig_range), or of a wide_block. The quadrant comes from
// r = k - 4 round(k / 4) in {-2, ..., 2} (k mod 4 = r mod 4): no integer arithmetic.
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

// s[i] = sin x[i], c[i] = cos x[i]; n a multiple of trig_lanes. A lane block with a huge or non-finite input takes
// the C library.
template <class Scalar>
void fast_sincos(const Scalar* x, Scalar* s, Scalar* c, std::size_t n) noexcept {
    using V = typename lane_block<Scalar>::type;
    for (std::size_t b = 0; b < n; b += trig_lanes) {
        if (!lane_in_fast_trig_range<Scalar>(x + b)) {
            for (std::size_t l = 0; l < trig_lanes; ++l) {
                s[b + l] = std::sin(x[b + l]);
                c[b + l] = std::cos(x[b + l]);
            }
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

// p = P(z^2) with atan z = z p (t = z 0 below atan_tiny in float), lane-wise:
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
// v = atan2(yy, xx) in [-pi, pi] on one lane block (or a wide_block); atan2(0, 0) = 0.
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

// a[i] = atan2(y[i], x[i]); n a multiple of trig_lanes.
template <class Scalar>
void fast_atan2(const Scalar* y, const Scalar* x, Scalar* a, std::size_t n) noexcept {
    using V = typename lane_block<Scalar>::type;
    for (std::size_t b = 0; b < n; b += lane_block<Scalar>::width) {
        V yy, xx, v;
        lane_load(yy, y + b);
        lane_load(xx, x + b);
        lane_atan2<Scalar>(yy, xx, v);
        lane_store(a + b, v);
    }
}

}  // namespace detail
}  // namespace loco

#endif
#endif
