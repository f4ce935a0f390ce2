// The foot lock's two-bone IK without trigonometry (runtime/detail/foot_lock_fast.hpp): skeleton/kinematics.hpp's
// two_bone_ik on the same placement (place_two_bone), its deltas as rotation matrices from two vectors (Rodrigues),
// for one leg (lock_leg_ik) and for both legs side by side in the lanes of detail::pair_v (lock_leg_ik_pair, the
// same operations in the same order).
#ifndef LOCO_RUNTIME_DETAIL_FOOT_LOCK_IK_HPP
#define LOCO_RUNTIME_DETAIL_FOOT_LOCK_IK_HPP

#include <loco/core/scalar_traits.hpp>
#include <loco/runtime/detail/lane_vectors.hpp>
#include <loco/skeleton/kinematics.hpp>

namespace loco {
namespace detail {
// The least forward component of the foot lock's IK pole along the foot (toe - ankle), as a fraction of the foot's
// length: the reference (foot_lock.hpp) and lock_leg_ik add what is missing along the foot.
template <class Scalar>
constexpr Scalar knee_forward() noexcept {
    return Scalar(0.1);
}
// The least sum of the weights on a blend's stepping samples (loco::steady_sample: not a standing sample) for the
// foot lock to follow their contact phases (loco::gait_stance); below it the blend stands (both feet in stance).
template <class Scalar>
constexpr Scalar gait_weight_min = Scalar(0.05);
// One joint of a foot lock leg chain (root -> ankle), as foot_lock::create finds it: the reference path's (foot_lock.hpp)
// and, with its lane layout added, the fast path's (foot_lock_fast.hpp).
template <class Scalar>
struct foot_chain_joint {
    typename scalar_traits<Scalar>::vec3 offset = scalar_traits<Scalar>::vec3::Zero();  // from the parent, m
    int position_dof[3] = {-1, -1, -1};
    int rotations = 0;
    int axis[3] = {0, 0, 0};
    int dof[3] = {-1, -1, -1};
    bool has_position = false;  // some position channel replaces a component of the offset
    int order_code = -1;        // 9 axis[0] + 3 axis[1] + axis[2] for three rotations, else -1
};
}  // namespace detail
}  // namespace loco

#if defined(LOCO_LANE_VECTORS)

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <limits>

namespace loco {
namespace detail {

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

// The foot lock's IK of one leg: ankle target = animated ankle + (d_x, d_y, d_z), pulled back
// within `reach` of the hip; the knee stays in the plane of its animated bend (the pole: the knee's offset from the
// hip-ankle line, with the foot's forward direction toe - ankle as a tie-breaker for a straight leg).
template <class Scalar>
EIGEN_ALWAYS_INLINE two_bone_rotations<Scalar> lock_leg_ik(const Eigen::Matrix<Scalar, 3, 1>& hip,
                                                           const Eigen::Matrix<Scalar, 3, 1>& knee,
                                                           const Eigen::Matrix<Scalar, 3, 1>& ankle,
                                                           const Eigen::Matrix<Scalar, 3, 1>& toe, const Scalar* d,
                                                           Scalar reach, const two_bone_lengths<Scalar>& len) noexcept {
    using vec3 = Eigen::Matrix<Scalar, 3, 1>;
    vec3 target(ankle.x() + d[0], ankle.y() + d[1], ankle.z() + d[2]);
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
    // A knee (nearly) straight or bent backwards in the animation would set the bend plane by a few millimetres and
    // let it flip between frames: the pole is given at least knee_forward |f| along the foot's direction f.
    const vec3 f = toe - ankle;
    const Scalar fk = dot3(pole, f), ff = dot3(f, f);
    if (fk < knee_forward<Scalar>() * ff) pole += f * ((knee_forward<Scalar>() * ff - fk) / ff);
    return two_bone_ik_rotations<Scalar>(hip, knee, ankle, target, pole, len);
}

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
                                          const pair_v<Scalar>& dy, const pair_v<Scalar>& dz, const pair_v<Scalar>& reach,
                                          const pair_v<Scalar> (&len)[7], pair_v<Scalar>* D1, pair_terms<Scalar>& T2) noexcept {
    using V = pair_v<Scalar>;
    using M = pair_mask<Scalar>;
    const V &l1 = len[0], &l2 = len[1], &l1s = len[2], &l2s = len[3], &dmin = len[4];
    // The target within reach, the pole.
    V tg[3] = {ank[0] + dx, ank[1] + dy, ank[2] + dz};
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
    {
        // The pole's least forward component along the foot (lock_leg_ik).
        V fv[3];
        for (std::size_t i = 0; i < 3; ++i) fv[i] = toe[i] - ank[i];
        V fk, ff;
        pair_dot<Scalar>(fk, pole, fv);
        pair_dot<Scalar>(ff, fv, fv);
        const V want = knee_forward<Scalar>() * ff;
        const M low = fk < want;
        if (pair_any<Scalar>(low)) {
            const V add = (want - fk) / ff;
            for (std::size_t i = 0; i < 3; ++i) pole[i] = low ? pole[i] + fv[i] * add : pole[i];
        }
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
}  // namespace detail
}  // namespace loco

#endif
#endif
