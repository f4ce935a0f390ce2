// Forward kinematics of a loco::skeleton and analytic two-bone IK. Runtime functions: noexcept, no allocation,
// deterministic; all buffers are owned by the caller.
//
// forward_kinematics writes the world transform (loco world frame: z up, metres) of every joint. For joint j with
// parent p:  W_j = W_p * [R_j | t_j], where t_j = offset_j with any position channel replacing its component, and
// R_j = product of the rotation channels in file order (intrinsic; "Z Y X" gives Rz*Ry*Rx). A root's parent transform
// is [file_to_world | 0], so the file's axes are mapped to world axes at the root.
#ifndef LOCO_SKELETON_KINEMATICS_HPP
#define LOCO_SKELETON_KINEMATICS_HPP

#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace loco {

namespace detail {
// R <- R * R_axis(angle) (post-multiplication by an elementary rotation only mixes two columns).
template <class Scalar>
inline void post_rotate_axis(Eigen::Matrix<Scalar, 3, 3>& r, int axis, Scalar angle) noexcept {
    const Scalar c = std::cos(angle);
    const Scalar s = std::sin(angle);
    const int i = (axis + 1) % 3;  // x: columns (1, 2); y: (2, 0); z: (0, 1)
    const int k = (axis + 2) % 3;
    const Eigen::Matrix<Scalar, 3, 1> ci = r.col(i);
    const Eigen::Matrix<Scalar, 3, 1> ck = r.col(k);
    r.col(i) = c * ci + s * ck;
    r.col(k) = c * ck - s * ci;
}
}  // namespace detail

// The shortest-arc rotation taking the direction of u onto the direction of v (both non-zero; need not be unit).
// Same result as Eigen's Quaternion::FromTwoVectors away from the antiparallel case, without its SVD fallback
// (which costs every translation unit several seconds of template instantiation): for u, v antiparallel the axis is
// u.unitOrthogonal(), a half turn. noexcept, no allocation, deterministic; no trig.
template <class Scalar>
Eigen::Quaternion<Scalar> rotation_between(const Eigen::Matrix<Scalar, 3, 1>& u,
                                           const Eigen::Matrix<Scalar, 3, 1>& v) noexcept {
    const Eigen::Matrix<Scalar, 3, 1> a = u.normalized();
    const Eigen::Matrix<Scalar, 3, 1> b = v.normalized();
    const Scalar c = a.dot(b);
    if (c < Scalar(-1) + Eigen::NumTraits<Scalar>::dummy_precision()) {
        const Eigen::Matrix<Scalar, 3, 1> axis = a.unitOrthogonal();
        return Eigen::Quaternion<Scalar>(Scalar(0), axis.x(), axis.y(), axis.z());
    }
    // q = (cos(t/2), sin(t/2) n) with cos t = c and a x b = sin t n: w = sqrt((1 + c)/2), vec = (a x b) / (2 w).
    const Scalar s = std::sqrt((Scalar(1) + c) * Scalar(2));
    const Eigen::Matrix<Scalar, 3, 1> axis = a.cross(b) / s;
    // Unit analytically; normalised against the rounding of c near the antiparallel threshold.
    return Eigen::Quaternion<Scalar>(s * Scalar(0.5), axis.x(), axis.y(), axis.z()).normalized();
}

// Local rotation of joint j for the given DOFs (radians).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> joint_local_rotation(const skeleton& skel, int j, span<const Scalar> dofs) noexcept {
    Eigen::Matrix<Scalar, 3, 3> r = Eigen::Matrix<Scalar, 3, 3>::Identity();
    for (int i = 0; i < skel.rotation_count(j); ++i)
        detail::post_rotate_axis(r, skel.rotation_axis(j, i), dofs[static_cast<std::size_t>(skel.rotation_dof(j, i))]);
    return r;
}

// Local translation of joint j: its offset with position channels replacing their components (metres, file axes).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> joint_local_translation(const skeleton& skel, int j, span<const Scalar> dofs) noexcept {
    Eigen::Matrix<Scalar, 3, 1> t = skel.offset(j).template cast<Scalar>();
    for (int a = 0; a < 3; ++a) {
        const int d = skel.position_dof(j, a);
        if (d >= 0) t[a] = dofs[static_cast<std::size_t>(d)];
    }
    return t;
}

// World transform of every joint. dofs.size() must be skel.dof_count() and out.size() >= skel.joint_count();
// returns false (and writes nothing) otherwise.
template <class Scalar>
bool forward_kinematics(const skeleton& skel, span<const Scalar> dofs,
                        span<typename scalar_traits<Scalar>::isometry3> out) noexcept {
    using mat3 = Eigen::Matrix<Scalar, 3, 3>;
    using vec3 = Eigen::Matrix<Scalar, 3, 1>;
    const int n = skel.joint_count();
    if (dofs.size() != static_cast<std::size_t>(skel.dof_count()) || out.size() < static_cast<std::size_t>(n))
        return false;
    const mat3 root_r = skel.file_to_world().template cast<Scalar>();
    for (int j = 0; j < n; ++j) {
        const int p = skel.parent(j);
        mat3 r;
        vec3 t;
        const vec3 local_t = joint_local_translation(skel, j, dofs);
        if (p < 0) {
            r = root_r;
            t = root_r * local_t;
        } else {
            const auto& pw = out[static_cast<std::size_t>(p)];
            r = pw.linear();
            t = pw.translation() + r * local_t;
        }
        for (int i = 0; i < skel.rotation_count(j); ++i)
            detail::post_rotate_axis(r, skel.rotation_axis(j, i),
                                     dofs[static_cast<std::size_t>(skel.rotation_dof(j, i))]);
        auto& w = out[static_cast<std::size_t>(j)];
        w.linear() = r;
        w.translation() = t;
        w.makeAffine();
    }
    return true;
}

// World position of joint j's end site (or of the joint itself when it has none), from FK output.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> end_site_position(const skeleton& skel,
                                              span<const typename scalar_traits<Scalar>::isometry3> world,
                                              int j) noexcept {
    const auto& w = world[static_cast<std::size_t>(j)];
    if (!skel.has_end_site(j)) return w.translation();
    return w * skel.end_site(j).template cast<Scalar>();
}

// World position of every joint (FK output translations), into out (size >= joint_count).
template <class Scalar>
void joint_positions(span<const typename scalar_traits<Scalar>::isometry3> world,
                     span<Eigen::Matrix<Scalar, 3, 1>> out) noexcept {
    const std::size_t n = std::min(world.size(), out.size());
    for (std::size_t j = 0; j < n; ++j) out[j] = world[j].translation();
}

// ---------------------------------------------------------------------------------------------------------------
// Analytic two-bone IK (hip-knee-ankle). Given the current world positions of the chain a (hip), b (knee), c
// (ankle), a target for c and a pole direction (which way the knee should point, e.g. the character's forward),
// returns world-space rotation deltas: rotate the whole chain about a by `root_delta`, then the lower bone about the
// new knee position by `mid_delta`. Bone lengths are preserved. A reachable target (|target - a| within
// [|l1 - l2|, l1 + l2]) is reached exactly (to round-off); an unreachable one gives the nearest reachable point on the
// line from a to the target (chain fully stretched, or folded). The knee ends in the plane spanned by (target - a)
// and the pole direction, on the pole side. Degenerate input (zero-length bone, target at a, pole parallel to the
// chain) falls back to the current bend plane; `reached` is false when the target was not reached exactly.
// The geometry of a two-bone solve, shared by two_bone_ik (quaternion deltas) and the foot lock (runtime/foot_lock.hpp,
// matrix deltas): the new bone vectors for the chain with bone lengths l1 = |b - a|, l2 = |c - b| (m), given
// upper = b - a, to_target = target - a and the pole. The knee's distance along the target line comes from the law of
// cosines, x = (dc^2 + l1^2 - l2^2) / (2 dc) with dc the reach clamped to [|l1 - l2|, l1 + l2], its height
// h = sqrt(l1^2 - x^2) towards the pole side. Arranged for a short chain of dependent square roots and divisions:
// the pole side is taken as pole d^2 - t (t.pole), t = to_target (no normalised direction first). The new bones have
// the old lengths: |new upper|^2 = x^2 + h^2 = l1^2, |new lower|^2 = (dc - x)^2 + h^2 = l2^2.
namespace detail {
// a . b summed left to right, (a_x b_x + a_y b_y) + a_z b_z, on every target (Eigen's dot() and squaredNorm() of a
// 3-vector sum in an order that depends on its SIMD packet size), so that the lane-wise twin of the foot lock's
// IK (runtime/foot_lock.hpp) can repeat the arithmetic exactly.
template <class Scalar>
EIGEN_ALWAYS_INLINE Scalar dot3(const Eigen::Matrix<Scalar, 3, 1>& a, const Eigen::Matrix<Scalar, 3, 1>& b) noexcept {
    return a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}
}  // namespace detail

template <class Scalar>
struct two_bone_placement {
    Eigen::Matrix<Scalar, 3, 1> upper = Eigen::Matrix<Scalar, 3, 1>::Zero();  // new b - a
    Eigen::Matrix<Scalar, 3, 1> lower = Eigen::Matrix<Scalar, 3, 1>::Zero();  // new c - new b
    bool valid = false;    // false: degenerate input (zero-length bone, target at a, non-finite): leave the chain
    bool reached = false;  // |to_target| within [|l1 - l2|, l1 + l2]: the new c is on the target
};

template <class Scalar>
EIGEN_ALWAYS_INLINE two_bone_placement<Scalar> place_two_bone(const Eigen::Matrix<Scalar, 3, 1>& upper,
                                                              const Eigen::Matrix<Scalar, 3, 1>& to_target,
                                                              const Eigen::Matrix<Scalar, 3, 1>& pole, Scalar l1,
                                                              Scalar l2) noexcept {
    using vec3 = Eigen::Matrix<Scalar, 3, 1>;
    two_bone_placement<Scalar> res;
    const vec3& tt = to_target;
    const Scalar d2 = detail::dot3(tt, tt);
    const Scalar d = std::sqrt(d2);
    const Scalar tiny = scalar_traits<Scalar>::length_tolerance();
    if (!(l1 > tiny) || !(l2 > tiny) || !(d > tiny) || !std::isfinite(d)) return res;
    const Scalar inv_d = Scalar(1) / d;
    const Scalar dmax = l1 + l2, dmin = std::abs(l1 - l2);
    const Scalar dc = std::min(std::max(d, dmin), dmax);
    // Side = the pole perpendicular to the target direction, scaled by d^2; fall back to the current knee side,
    // then to any perpendicular.
    vec3 side = pole * d2 - tt * detail::dot3(tt, pole);
    Scalar sn2 = detail::dot3(side, side);
    if (!(sn2 > tiny * tiny * (Scalar(1) + detail::dot3(pole, pole)) * d2 * d2)) {
        side = upper * d2 - tt * detail::dot3(tt, upper);
        sn2 = detail::dot3(side, side);
        if (!(sn2 > tiny * tiny * d2 * d2)) {
            side = tt.unitOrthogonal();
            sn2 = Scalar(1);
        }
    }
    // The knee's distance x along the target direction and h off it (x^2 + h^2 = l1^2, (dc - x)^2 + h^2 = l2^2) in
    // terms of D = dc^2: 2 dc x = D + l1^2 - l2^2 = e and (2 dc h)^2 = 4 l1^2 D - e^2, so that the square root of h
    // does not wait for a division (x = e / (2 dc) first); g = 1 / (2 dc) scales both.
    const Scalar inv_sn = Scalar(1) / std::sqrt(sn2);
    const Scalar D = dc * dc, e = D + (l1 * l1 - l2 * l2);
    const Scalar g = Scalar(1) / (Scalar(2) * dc);
    const Scalar h2dc = std::sqrt(std::max(Scalar(4) * (l1 * l1) * D - e * e, Scalar(0)));
    res.upper = tt * ((e * g) * inv_d) + side * (h2dc * (g * inv_sn));
    res.lower = tt * (dc * inv_d) - res.upper;
    res.valid = true;
    res.reached = d >= dmin && d <= dmax;
    return res;
}

template <class Scalar>
struct two_bone_ik_result {
    Eigen::Quaternion<Scalar> root_delta = Eigen::Quaternion<Scalar>::Identity();  // applied about a
    Eigen::Quaternion<Scalar> mid_delta = Eigen::Quaternion<Scalar>::Identity();   // applied about the new b
    Eigen::Matrix<Scalar, 3, 1> mid = Eigen::Matrix<Scalar, 3, 1>::Zero();          // new knee position
    Eigen::Matrix<Scalar, 3, 1> end = Eigen::Matrix<Scalar, 3, 1>::Zero();          // new ankle position
    bool reached = false;
};

template <class Scalar>
two_bone_ik_result<Scalar> two_bone_ik(const Eigen::Matrix<Scalar, 3, 1>& a, const Eigen::Matrix<Scalar, 3, 1>& b,
                                       const Eigen::Matrix<Scalar, 3, 1>& c,
                                       const Eigen::Matrix<Scalar, 3, 1>& target,
                                       const Eigen::Matrix<Scalar, 3, 1>& pole) noexcept {
    two_bone_ik_result<Scalar> res;
    res.mid = b;
    res.end = c;
    const two_bone_placement<Scalar> p = place_two_bone<Scalar>(b - a, target - a, pole, (b - a).norm(), (c - b).norm());
    if (!p.valid) return res;
    res.root_delta = rotation_between<Scalar>(b - a, p.upper);
    // After root_delta, the lower bone points along root_delta * (c - b); rotate it onto the new lower bone.
    res.mid_delta = rotation_between<Scalar>(res.root_delta * (c - b), p.lower);
    res.mid = a + p.upper;
    res.end = res.mid + p.lower;
    res.reached = p.reached;
    return res;
}

}  // namespace loco

#endif
