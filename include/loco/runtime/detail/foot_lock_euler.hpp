// The foot lock's Euler angles on lane vectors (runtime/detail/foot_lock_fast.hpp): the atan2 arguments of the
// principal Tait-Bryan angles of a joint's new local rotation A^T B (euler_args, and for both legs at once
// euler_args_pair), and the angles on the solution and 2 pi branch nearest the animated ones (euler_nearest_batch:
// one polynomial atan2 per angle of its argument rotated by the animated angle; the middle angle as
// atan2(sin b, cos b), no asin). The reference is detail::euler_nearest (runtime/foot_lock.hpp).
#ifndef LOCO_RUNTIME_DETAIL_FOOT_LOCK_EULER_HPP
#define LOCO_RUNTIME_DETAIL_FOOT_LOCK_EULER_HPP

#include <loco/core/scalar_traits.hpp>
#include <loco/runtime/detail/lane_math.hpp>
#include <loco/runtime/detail/lane_vectors.hpp>

#if defined(LOCO_LANE_VECTORS)

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <type_traits>

namespace loco {
namespace detail {

// Lanes of the Euler batch: joint lane l's slot q (0: first, 1: middle, 2: last angle of R = R_i(a) R_j(b) R_k(c))
// is at [q * trig_lanes + l]; a frame's six joints (two legs x hip, knee, ankle) fit one lane block.
constexpr std::size_t euler_slot = trig_lanes;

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

// For each lane: (y_q, x_q) are the atan2 arguments of the principal solution (a, b, c) (|b| <= pi/2); n_q the
// animated angles, sn_q / cn_q their sines and cosines. Writes to out_q the solution nearest n: each angle on the
// 2 pi branch nearest n_q, the principal solution or the alternative (a + pi, pi - b, c + pi), whichever has the
// smaller sum of |out_q - n_q| (euler_nearest's rule). The angle relative to n_q comes straight from atan2 of the
// argument rotated by -n_q: delta = atan2(y cn - x sn, x cn + y sn) in [-pi, pi], out = n + delta, so no branch
// alignment is needed; the alternative's offsets are delta -+ pi for a and c and pi - 2 n_b - delta_b (wrapped)
// for b. Each argument is 3 euler_slot scalars (slot q at [q * euler_slot]).
template <class Scalar>
void euler_nearest_batch(const Scalar* y, const Scalar* x, const Scalar* n, const Scalar* sn, const Scalar* cn,
                         Scalar* out) noexcept {
    constexpr std::size_t L = euler_slot;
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

#if defined(__clang__) || __GNUC__ >= 12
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
}  // namespace detail
}  // namespace loco

#endif
#endif
