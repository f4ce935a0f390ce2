// Engine pose API: a step's output (the channel row and the pelvis root_transform, runtime/controller.hpp) as what
// engine code consumes: each joint's local transform (unit quaternion + translation) in the library's joint order and
// in glTF axes, a model-space matrix palette, and the root's displacement since the previous step in the walker's
// moving frame (for a character controller that moves a capsule).
//
//   loco::gltf_axes                 the one loco-world -> glTF axis mapping (io/gltf.hpp writes files with it)
//   loco::pose_output<Scalar>       immutable, built once from a library (offline: create() allocates); shared
//   loco::root_displacement<Scalar> forward, left, yaw between two ground poses
//
// Runtime members (local_transforms, model_palette, root_displacement_between) are noexcept, allocate nothing,
// are deterministic and write only the caller's output spans.
//
// AXES. glTF is right-handed, +Y up, metres, and an asset faces +Z. loco's world (DESIGN.md 3) is right-handed, z up,
// metres; a walker at heading theta = 0 faces +x with its left along +y. gltf_axes maps loco world to glTF by the
// proper rotation (det +1, a cyclic permutation of the axes, never a mirror)
//     (x, y, z)_loco -> (X, Y, Z)_glTF = (y, z, x):  +x forward -> +Z,  +y left -> +X,  +z up -> +Y,
// so a walker walks along glTF +Z with its left along +X, and a positive yaw (turning left, counter-clockwise seen
// from above) is a positive rotation about glTF +Y. BVH file axes reach glTF through the skeleton's file_to_world F:
// glTF = gltf_axes * F * file. With the default mapping of Y-up BVH files (skeleton.hpp: file +Z forward -> world +x,
// file +X left -> world +y, file +Y up -> world +z) gltf_axes * F is the identity: glTF axes ARE the file's axes.
//
// LOCAL TRANSFORMS. x_parent = rotation * x_joint + translation, metres, with the rotation a unit quaternion stored
// (x, y, z, w) as glTF does, w >= 0. A joint below the top of the hierarchy gets exactly its local transform from
// the channel row (skeleton/kinematics.hpp: translation = offset with position channels replacing components, file
// axes of the parent joint; rotation = product of its rotation channels in file order), so the values are those of a
// glTF node under its parent. The motion root is the pelvis (motion_library.hpp): its local transform comes from the
// step's root_transform (always written, whatever options.fill_root_channels), the carriers above it get their
// fixed rest values (carrier_values), every other joint comes from the row. A top joint (parent -1) carries the
// frame the pose is expressed in, chosen per call:
//   pose_space::world   the glTF scene: model space = gltf_axes * loco world. Model matrix of joint j =
//                       gltf_axes * W_j, W_j the loco forward kinematics of the row.
//   pose_space::ground  the walker's moving frame of eq. (2), G = [Rz(theta) | (x, y, 0)] (the controller context's
//                       ground pose) in glTF axes: the origin on the ground under the frame, +Z its forward, +X its
//                       left, +Y up. Model matrix of joint j = gltf_axes * G^-1 * W_j. Place it at the engine's own
//                       capsule: bone world = capsule * model matrix.
// MODEL PALETTE. model_palette composes the locals down the hierarchy (parents before children): M_j = M_parent *
// [R_j | t_j], as 4x4 (last row 0 0 0 1) or 3x4 (the top three rows) Eigen matrices, column-major by default;
// multiply by the inverse bind matrices for skinning.
// ROOT DISPLACEMENT. Between the ground pose before a step and after it: (forward, left) = Rz(theta_before)^T *
// (after - before) in metres and yaw = after.theta - before.theta wrapped to (-pi, pi], in the moving frame of the
// previous step (not a carrier joint, not the pelvis, which bobs and sways). Composed step after step it gives the
// ground pose: p += Rz(heading) (forward, left), heading += yaw.
#ifndef LOCO_RUNTIME_POSE_HPP
#define LOCO_RUNTIME_POSE_HPP

#include <loco/core/angle.hpp>
#include <loco/core/result.hpp>
#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace loco {

// loco world (z up) -> glTF (Y up): (x, y, z) -> (y, z, x), a proper rotation (see the header comment).
struct gltf_axes {
    template <class Scalar>
    static Eigen::Matrix<Scalar, 3, 3> matrix() noexcept {
        Eigen::Matrix<Scalar, 3, 3> m;
        m << Scalar(0), Scalar(1), Scalar(0),  //
            Scalar(0), Scalar(0), Scalar(1),   //
            Scalar(1), Scalar(0), Scalar(0);
        return m;
    }
    // The same rotation: -120 degrees about (1, 1, 1) / sqrt(3), (w, x, y, z) = (1/2, -1/2, -1/2, -1/2).
    template <class Scalar>
    static Eigen::Quaternion<Scalar> rotation() noexcept {
        return Eigen::Quaternion<Scalar>(Scalar(0.5), Scalar(-0.5), Scalar(-0.5), Scalar(-0.5));
    }
    // A loco world vector in glTF axes.
    template <class Scalar>
    static Eigen::Matrix<Scalar, 3, 1> from_world(const Eigen::Matrix<Scalar, 3, 1>& v) noexcept {
        return Eigen::Matrix<Scalar, 3, 1>(v.y(), v.z(), v.x());
    }
    // A glTF vector in loco world axes.
    template <class Scalar>
    static Eigen::Matrix<Scalar, 3, 1> to_world(const Eigen::Matrix<Scalar, 3, 1>& v) noexcept {
        return Eigen::Matrix<Scalar, 3, 1>(v.z(), v.x(), v.y());
    }
};

// Which frame the top joints' local transforms are given in (header comment).
enum class pose_space : std::uint8_t {
    world,   // glTF scene axes, origin at loco's world origin
    ground,  // the walker's moving frame (x, y, theta) in glTF axes: for an engine that places the body at its capsule
};

// One joint's local transform: x_parent = R(rotation) x_joint + translation. Plain data, as engines and glTF store it.
template <class Scalar>
struct local_transform {
    std::array<Scalar, 4> rotation{{0, 0, 0, 1}};  // unit quaternion (x, y, z, w), w >= 0
    std::array<Scalar, 3> translation{{0, 0, 0}};  // metres, in the parent's axes

    Eigen::Quaternion<Scalar> quaternion() const noexcept {
        return Eigen::Quaternion<Scalar>(rotation[3], rotation[0], rotation[1], rotation[2]);
    }
    Eigen::Matrix<Scalar, 3, 1> offset() const noexcept {
        return Eigen::Matrix<Scalar, 3, 1>(translation[0], translation[1], translation[2]);
    }
};

// The root's displacement over one step, in the moving frame of the previous step (header comment).
template <class Scalar>
struct root_displacement {
    Scalar forward = 0;  // metres along the previous heading
    Scalar left = 0;     // metres to the previous heading's left
    Scalar yaw = 0;      // radians, > 0 turned left, in (-pi, pi]

    // The same displacement in glTF model axes (+Z forward, +X left, +Y up): translation (left, 0, forward) and a
    // rotation by yaw about +Y. A capsule at position c with heading quaternion h moves to c + h * translation,
    // h * rotation.
    Eigen::Matrix<Scalar, 3, 1> gltf_translation() const noexcept {
        return Eigen::Matrix<Scalar, 3, 1>(left, Scalar(0), forward);
    }
    Eigen::Quaternion<Scalar> gltf_rotation() const noexcept {
        return Eigen::Quaternion<Scalar>(Eigen::AngleAxis<Scalar>(yaw, Eigen::Matrix<Scalar, 3, 1>::UnitY()));
    }
};

// Displacement from ground pose `before` to `after` (e.g. controller_context::ground() before and after a step).
template <class Scalar>
root_displacement<Scalar> root_displacement_between(const ground_pose<Scalar>& before,
                                                    const ground_pose<Scalar>& after) noexcept {
    const Scalar c = std::cos(before.theta), s = std::sin(before.theta);
    const Scalar dx = after.x - before.x, dy = after.y - before.y;
    root_displacement<Scalar> d;
    d.forward = c * dx + s * dy;
    d.left = -s * dx + c * dy;
    d.yaw = wrap_angle(after.theta - before.theta);
    return d;
}

template <class Scalar>
class pose_output {
public:
    using scalar = Scalar;
    using quat = typename scalar_traits<Scalar>::quat;
    using vec3 = typename scalar_traits<Scalar>::vec3;
    using mat3 = typename scalar_traits<Scalar>::mat3;
    using mat4 = Eigen::Matrix<Scalar, 4, 4>;
    using mat34 = Eigen::Matrix<Scalar, 3, 4>;

    pose_output() = default;

    // Offline (allocates). Keeps a reference: `lib` must outlive the pose_output. Fails when the library carries no
    // skeleton hierarchy, or when its carrier data disagree with the hierarchy (the carriers at carrier_values must
    // give the pelvis's parent transform carrier_rotation / carrier_position).
    static result<pose_output> create(const motion_library<Scalar>& lib) {
        auto bad = [](const std::string& m) { return make_error(error_code::invalid_argument, "pose_output: " + m); };
        const motion_library_data<Scalar>& d = lib.data();
        const skeleton& sk = d.skeleton.hierarchy;
        const int n = sk.joint_count();
        if (n == 0) return bad("the library carries no skeleton hierarchy (joint offsets and channels)");
        if (static_cast<std::size_t>(sk.dof_count()) != lib.dof_count())
            return bad("the hierarchy has " + std::to_string(sk.dof_count()) + " DOFs, the library " +
                       std::to_string(lib.dof_count()));
        if (d.root_joint < 0 || d.root_joint >= n) return bad("root joint " + std::to_string(d.root_joint) + " out of range");
        if (d.carrier_dofs.size() != d.carrier_values.size()) return bad("carrier_dofs and carrier_values differ in size");
        pose_output p;
        p.m_lib = &lib;
        p.m_pelvis = d.root_joint;
        p.m_kind.assign(static_cast<std::size_t>(n), joint_kind::channels);
        p.m_parent.resize(static_cast<std::size_t>(n));
        p.m_offset.resize(static_cast<std::size_t>(n));
        p.m_layout.resize(static_cast<std::size_t>(n));
        p.m_fixed.resize(static_cast<std::size_t>(n));
        // A rest row: carrier_values in the carriers' DOFs.
        std::vector<double> rest(static_cast<std::size_t>(sk.dof_count()), 0.0);
        for (std::size_t k = 0; k < d.carrier_dofs.size(); ++k) {
            const int dof = d.carrier_dofs[k];
            if (dof < 0 || dof >= sk.dof_count()) return bad("carrier DOF " + std::to_string(dof) + " out of range");
            rest[static_cast<std::size_t>(dof)] = static_cast<double>(d.carrier_values[k]);
        }
        for (int j = 0; j < n; ++j) {
            p.m_parent[static_cast<std::size_t>(j)] = sk.parent(j);
            p.m_offset[static_cast<std::size_t>(j)] = sk.offset(j).template cast<Scalar>();
            joint_layout& l = p.m_layout[static_cast<std::size_t>(j)];
            l.rotation_count = static_cast<std::size_t>(sk.rotation_count(j));
            for (int i = 0; i < sk.rotation_count(j); ++i) {
                l.rotation_axis[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(sk.rotation_axis(j, i));
                l.rotation_dof[static_cast<std::size_t>(i)] = sk.rotation_dof(j, i);
            }
            for (int a = 0; a < 3; ++a) l.position_dof[static_cast<std::size_t>(a)] = sk.position_dof(j, a);
        }
        p.m_kind[static_cast<std::size_t>(p.m_pelvis)] = joint_kind::pelvis;
        // The carriers (the pelvis's ancestors) and the product of their rest transforms, in file axes.
        Eigen::Matrix3d cr = Eigen::Matrix3d::Identity();
        Eigen::Vector3d cp = Eigen::Vector3d::Zero();
        for (int a = sk.parent(p.m_pelvis); a >= 0; a = sk.parent(a)) {
            p.m_kind[static_cast<std::size_t>(a)] = joint_kind::carrier;
            const Eigen::Matrix3d r = joint_local_rotation<double>(sk, a, span<const double>(rest));
            const Eigen::Vector3d t = joint_local_translation<double>(sk, a, span<const double>(rest));
            cp = r * cp + t;  // [r | t] * [cr | cp]: ancestors are met from the pelvis upwards
            cr = r * cr;
            local_transform<Scalar>& f = p.m_fixed[static_cast<std::size_t>(a)];
            const Eigen::Quaterniond q(r);
            set_rotation(f, q);
            for (int i = 0; i < 3; ++i) f.translation[static_cast<std::size_t>(i)] = static_cast<Scalar>(t[i]);
        }
        const Eigen::Quaterniond lib_cr =
            Eigen::Quaterniond(static_cast<double>(d.carrier_rotation[0]), static_cast<double>(d.carrier_rotation[1]),
                               static_cast<double>(d.carrier_rotation[2]), static_cast<double>(d.carrier_rotation[3]))
                .normalized();
        const Eigen::Vector3d lib_cp(static_cast<double>(d.carrier_position[0]), static_cast<double>(d.carrier_position[1]),
                                     static_cast<double>(d.carrier_position[2]));
        const double tol = std::is_same<Scalar, float>::value ? 1e-5 : 1e-9;
        if ((lib_cr.toRotationMatrix() - cr).cwiseAbs().maxCoeff() > tol || (lib_cp - cp).cwiseAbs().maxCoeff() > tol * 10)
            return bad("the carriers at carrier_values do not give the pelvis's parent transform carrier_rotation / "
                       "carrier_position");
        const quat f = quat(sk.file_to_world().template cast<Scalar>()).normalized();
        p.m_file_to_world = f;
        // Pelvis local = [Cr | Cp]^-1 [F | 0]^-1 W.
        const quat crq = lib_cr.template cast<Scalar>();
        p.m_pelvis_parent_inv = crq.conjugate() * f.conjugate();
        p.m_pelvis_parent_inv_position = crq.conjugate() * lib_cp.template cast<Scalar>();
        return p;
    }

    std::size_t joint_count() const noexcept { return m_parent.size(); }
    // Parent of each joint in the library's joint order (-1 for a top joint); parent(j) < j.
    span<const int> parents() const noexcept { return span<const int>(m_parent.data(), m_parent.size()); }
    // The motion root (the pelvis).
    int pelvis() const noexcept { return m_pelvis; }
    // True for the joints above the pelvis, whose local transforms are constant.
    bool is_carrier(int j) const noexcept { return m_kind[static_cast<std::size_t>(j)] == joint_kind::carrier; }
    const motion_library<Scalar>& library() const noexcept { return *m_lib; }

    // Local transforms of every joint (header comment) from a step's channel row (library.dof_count() scalars; the
    // pelvis's and carriers' DOFs are not read), the root_transform the step wrote and, for pose_space::ground, the
    // ground pose after the step (controller_context::ground()). out.size() >= joint_count(); returns false and
    // writes nothing when a span is too small.
    bool local_transforms(span<const Scalar> channels, const root_transform<Scalar>& root,
                          const ground_pose<Scalar>& ground, pose_space space,
                          span<local_transform<Scalar>> out) const noexcept {
        const std::size_t n = joint_count();
        if (n == 0 || out.size() < n || channels.size() < m_lib->dof_count()) return false;
        // The frame of the top joints: S = gltf_axes (world) or gltf_axes * G^-1 (ground), then F (file -> world).
        quat s_rot = gltf_axes::rotation<Scalar>();
        vec3 s_pos = vec3::Zero();
        if (space == pose_space::ground) {
            const quat g_inv(Eigen::AngleAxis<Scalar>(-ground.theta, vec3::UnitZ()));
            s_rot = s_rot * g_inv;
            s_pos = -(s_rot * vec3(ground.x, ground.y, Scalar(0)));
        }
        const quat top_rot = s_rot * m_file_to_world;
        for (std::size_t jj = 0; jj < n; ++jj) {
            quat q;
            vec3 t;
            switch (m_kind[jj]) {
                case joint_kind::carrier:
                    q = m_fixed[jj].quaternion();
                    t = m_fixed[jj].offset();
                    break;
                case joint_kind::pelvis:
                    q = m_pelvis_parent_inv * root.rotation;
                    t = m_pelvis_parent_inv * root.position - m_pelvis_parent_inv_position;
                    break;
                default:
                    const joint_layout& l = m_layout[jj];
                    q = quat::Identity();
                    for (std::size_t i = 0; i < l.rotation_count; ++i)
                        post_rotate(q, l.rotation_axis[i], channels[static_cast<std::size_t>(l.rotation_dof[i])]);
                    t = m_offset[jj];
                    for (int a = 0; a < 3; ++a) {
                        const int dof = l.position_dof[static_cast<std::size_t>(a)];
                        if (dof >= 0) t[a] = channels[static_cast<std::size_t>(dof)];
                    }
                    break;
            }
            if (m_parent[jj] < 0) {
                t = s_rot * (m_file_to_world * t) + s_pos;
                q = top_rot * q;
            }
            store(q, t, out[jj]);
        }
        return true;
    }

    // Model-space matrices from local transforms (local_transforms' output, joint_count() entries), parents first:
    // M_j = M_parent * [R_j | t_j]. out.size() >= joint_count(); returns false and writes nothing otherwise.
    bool model_palette(span<const local_transform<Scalar>> local, span<mat4> out) const noexcept {
        const std::size_t n = joint_count();
        if (n == 0 || local.size() < n || out.size() < n) return false;
        for (std::size_t j = 0; j < n; ++j) {
            mat4 m = mat4::Identity();
            m.template topLeftCorner<3, 3>() = local[j].quaternion().toRotationMatrix();
            m.template topRightCorner<3, 1>() = local[j].offset();
            const int p = m_parent[j];
            out[j] = p < 0 ? m : mat4(out[static_cast<std::size_t>(p)] * m);
        }
        return true;
    }
    // The same as 3x4 matrices [R | t] (the last row 0 0 0 1 left out).
    bool model_palette(span<const local_transform<Scalar>> local, span<mat34> out) const noexcept {
        const std::size_t n = joint_count();
        if (n == 0 || local.size() < n || out.size() < n) return false;
        for (std::size_t j = 0; j < n; ++j) {
            const mat3 r = local[j].quaternion().toRotationMatrix();
            const vec3 t = local[j].offset();
            const int p = m_parent[j];
            if (p < 0) {
                out[j].template leftCols<3>() = r;
                out[j].col(3) = t;
            } else {
                const mat34& pm = out[static_cast<std::size_t>(p)];
                const mat3 pr = pm.template leftCols<3>();
                out[j].template leftCols<3>() = pr * r;
                out[j].col(3) = pr * t + pm.col(3);
            }
        }
        return true;
    }

private:
    enum class joint_kind : std::uint8_t { channels, pelvis, carrier };

    // Channel layout of one joint, copied from the skeleton (rotation channels in file order).
    struct joint_layout {
        std::size_t rotation_count = 0;
        std::array<std::uint8_t, 3> rotation_axis{{0, 0, 0}};
        std::array<int, 3> rotation_dof{{-1, -1, -1}};
        std::array<int, 3> position_dof{{-1, -1, -1}};
    };

    // q <- q * (cos(angle/2), sin(angle/2) e_axis), the elementary rotation by `angle` radians about axis 0, 1 or 2:
    //   w' = w c - v_a s,  v_a' = v_a c + w s,  v_i' = v_i c + v_k s,  v_k' = v_k c - v_i s  (i, k the next axes).
    static void post_rotate(quat& q, std::uint8_t axis, Scalar angle) noexcept {
        const Scalar h = angle * Scalar(0.5);
        const Scalar c = std::cos(h), s = std::sin(h);
        const Eigen::Index a = axis, i = (a + 1) % 3, k = (a + 2) % 3;
        const Scalar w = q.w(), va = q.vec()[a], vi = q.vec()[i], vk = q.vec()[k];
        q.w() = w * c - va * s;
        q.vec()[a] = va * c + w * s;
        q.vec()[i] = vi * c + vk * s;
        q.vec()[k] = vk * c - vi * s;
    }
    // Normalised, sign chosen so that w >= 0, stored (x, y, z, w).
    static void store(const quat& q, const vec3& t, local_transform<Scalar>& out) noexcept {
        quat u = q.normalized();
        if (u.w() < Scalar(0)) u.coeffs() = -u.coeffs();
        out.rotation = {{u.x(), u.y(), u.z(), u.w()}};
        out.translation = {{t.x(), t.y(), t.z()}};
    }
    static void set_rotation(local_transform<Scalar>& f, const Eigen::Quaterniond& q) noexcept {
        const Eigen::Quaterniond u = q.w() < 0 ? Eigen::Quaterniond(-q.coeffs()) : q;
        f.rotation = {{static_cast<Scalar>(u.x()), static_cast<Scalar>(u.y()), static_cast<Scalar>(u.z()),
                       static_cast<Scalar>(u.w())}};
    }

    const motion_library<Scalar>* m_lib = nullptr;
    int m_pelvis = 0;
    std::vector<joint_kind> m_kind;
    std::vector<int> m_parent;
    std::vector<vec3> m_offset;                     // rest offsets, metres, file axes
    std::vector<joint_layout> m_layout;
    std::vector<local_transform<Scalar>> m_fixed;   // carriers: constant local transforms
    quat m_file_to_world = quat::Identity();
    // Inverse of the pelvis's parent world transform [F Cr | F Cp]: L = m_pelvis_parent_inv * W - position.
    quat m_pelvis_parent_inv = quat::Identity();
    vec3 m_pelvis_parent_inv_position = vec3::Zero();
};

}  // namespace loco

#endif
