// The engine pose API (runtime/pose.hpp) against loco's forward kinematics of the channel row, in float and double:
// every joint's model matrix (both palettes, both spaces) equals gltf_axes * W_j (or gltf_axes * G^-1 * W_j), every
// local transform below the top equals W_parent^-1 W_j, the pelvis and carrier DOFs of the row are never read, and
// the root displacements composed over a walk give the ground pose. On the synthetic walker, on the same walker with
// carrier joints and a pelvis rest roll (write_in_convention), and on the three skeletons of the shared BVH clips
// when the mocap folder is present.
#include <loco/io/bvh.hpp>
#include <loco/offline/library_builder.hpp>
#include <loco/offline/synthetic_walker.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/pose.hpp>
#include <loco/skeleton/kinematics.hpp>

#include "support/clip_library.hpp"
#include "support/test_support.hpp"

#if __has_include(<loco/io/gltf.hpp>)
#include <loco/io/gltf.hpp>
#define LOCO_TEST_POSE_HAS_GLTF 1
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

namespace poff = loco::offline;

template <class Scalar>
loco::motion_library<Scalar> pose_build_library(const std::vector<loco::motion_clip>& clips) {
    poff::builder_options bo;
    bo.all_cycles = true;
    return loco_test::library_of<Scalar>(clips, bo);
}

// Straight, a left curve, a diagonal: a small library that spans the three input axes.
std::vector<loco::motion_clip> pose_synthetic_clips(const poff::skeleton_convention* conv) {
    const poff::walker_command cmds[] = {{1.0, 0, 0}, {0.9, 0.45, 0}, {0.8, 0, 0.25}, {0.9, -0.45, 0}};
    std::vector<loco::motion_clip> out;
    for (const auto& c : cmds) {
        auto s = poff::synthesize_walk(c, "pose");
        REQUIRE(s.ok());
        if (conv) {
            auto r = poff::write_in_convention(s->clip, *conv);
            REQUIRE_MESSAGE(r.ok(), r.err().to_string());
            out.push_back(std::move(*r));
        } else {
            out.push_back(std::move(s->clip));
        }
    }
    return out;
}

template <class Scalar>
double pose_max_abs(const Eigen::Matrix<Scalar, 3, 3>& a, const Eigen::Matrix<double, 3, 3>& b) {
    return (a.template cast<double>() - b).cwiseAbs().maxCoeff();
}

struct pose_errors {
    double palette = 0;       // largest model-matrix difference from gltf_axes * FK (rotation entries and metres)
    double local = 0;         // largest local-transform difference from W_parent^-1 W_j (joints below the top)
    double unit = 0;          // largest | |q| - 1 |
    double ground_pos = 0;    // composed displacements vs the ground pose, metres
    double ground_yaw = 0;    // summed yaw vs the ground heading (modulo 2 pi), radians
    double turned = 0;        // |summed yaw|, radians
    double travelled = 0;     // metres the ground frame moved
    bool negative_w = false;  // a stored quaternion with w < 0
    std::size_t joints = 0;
};

// Walks `seconds` at 60 Hz under a script of (t, v, omega, v_lateral) and compares every frame with FK of the row.
template <class Scalar>
pose_errors pose_compare(const loco::motion_library<Scalar>& lib, double seconds) {
    const loco::control_space<Scalar> cs = loco_test::space_of(lib);
    loco::controller<Scalar> ctrl(lib, cs);  // fill_root_channels off: the API must not need the pelvis's DOFs
    loco::controller_context<Scalar> ctx;
    REQUIRE(ctrl.resize(ctx));
    auto made = loco::pose_output<Scalar>::create(lib);
    REQUIRE_MESSAGE(made.ok(), made.err().to_string());
    const loco::pose_output<Scalar>& po = *made;
    const loco::skeleton& sk = lib.skeleton().hierarchy;
    const std::size_t n = po.joint_count();
    REQUIRE(n == static_cast<std::size_t>(sk.joint_count()));

    const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
    std::vector<Scalar> row(lib.dof_count(), nan), fk_row(lib.dof_count());
    std::vector<Eigen::Transform<Scalar, 3, Eigen::Isometry>> world(n);
    std::vector<loco::local_transform<Scalar>> local_w(n), local_g(n);
    std::vector<Eigen::Matrix<Scalar, 4, 4>> pal_w(n);
    std::vector<Eigen::Matrix<Scalar, 3, 4>> pal_g(n);
    const Eigen::Matrix3d A = loco::gltf_axes::matrix<double>();
    const std::vector<std::array<double, 4>> script{{0, 1.0, 0, 0}, {2, 0.9, 0.35, 0}, {4, 0.8, 0, 0.2}, {6, 1.0, -0.4, 0}};

    pose_errors e;
    e.joints = n;
    const Scalar dt = Scalar(1) / Scalar(60);
    const loco::ground_pose<Scalar> start = ctx.ground();
    double cx = static_cast<double>(start.x), cy = static_cast<double>(start.y), ch = static_cast<double>(start.theta);
    const std::size_t frames = static_cast<std::size_t>(std::lround(seconds * 60));
    for (std::size_t f = 0; f < frames; ++f) {
        const double t = static_cast<double>(f) / 60;
        std::array<Scalar, 3> in{};
        for (const auto& s : script)
            if (t >= s[0]) in = {{Scalar(s[1]), Scalar(s[2]), Scalar(s[3])}};
        const loco::ground_pose<Scalar> before = ctx.ground();
        loco::root_transform<Scalar> root;
        ctrl.step(ctx, dt, in, loco::span<Scalar>(row), root);
        const loco::ground_pose<Scalar> after = ctx.ground();

        // Displacement composed as an engine's capsule would (in double, to see the API's own error).
        const loco::root_displacement<Scalar> d = loco::root_displacement_between(before, after);
        cx += std::cos(ch) * static_cast<double>(d.forward) - std::sin(ch) * static_cast<double>(d.left);
        cy += std::sin(ch) * static_cast<double>(d.forward) + std::cos(ch) * static_cast<double>(d.left);
        ch += static_cast<double>(d.yaw);
        e.ground_pos = std::max(e.ground_pos, std::hypot(cx - static_cast<double>(after.x), cy - static_cast<double>(after.y)));
        e.ground_yaw = std::max(e.ground_yaw, std::abs(loco::wrap_angle(ch - static_cast<double>(after.theta))));

        REQUIRE(po.local_transforms(loco::span<const Scalar>(row), root, after, loco::pose_space::world,
                                    loco::span<loco::local_transform<Scalar>>(local_w)));
        REQUIRE(po.local_transforms(loco::span<const Scalar>(row), root, after, loco::pose_space::ground,
                                    loco::span<loco::local_transform<Scalar>>(local_g)));
        REQUIRE(po.model_palette(loco::span<const loco::local_transform<Scalar>>(local_w),
                                 loco::span<Eigen::Matrix<Scalar, 4, 4>>(pal_w)));
        REQUIRE(po.model_palette(loco::span<const loco::local_transform<Scalar>>(local_g),
                                 loco::span<Eigen::Matrix<Scalar, 3, 4>>(pal_g)));

        // The reference: the row completed by the controller's own write_root_channels, then FK.
        fk_row = row;
        ctrl.write_root_channels(root, loco::span<Scalar>(fk_row));
        REQUIRE(loco::forward_kinematics<Scalar>(sk, loco::span<const Scalar>(fk_row),
                                                 loco::span<Eigen::Transform<Scalar, 3, Eigen::Isometry>>(world)));
        const Eigen::Matrix3d ginv = Eigen::AngleAxisd(-static_cast<double>(after.theta), Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::Vector3d gpos(static_cast<double>(after.x), static_cast<double>(after.y), 0);
        for (std::size_t j = 0; j < n; ++j) {
            const Eigen::Matrix3d wr = world[j].linear().template cast<double>();
            const Eigen::Vector3d wt = world[j].translation().template cast<double>();
            // World space: 4x4, last row 0 0 0 1.
            const auto& mw = pal_w[j];
            e.palette = std::max(e.palette, pose_max_abs<Scalar>(mw.template topLeftCorner<3, 3>(), A * wr));
            e.palette = std::max(e.palette, (mw.template topRightCorner<3, 1>().template cast<double>() - A * wt).cwiseAbs().maxCoeff());
            e.palette = std::max(e.palette, (mw.row(3).template cast<double>() - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff());
            // Ground space: 3x4.
            const auto& mg = pal_g[j];
            e.palette = std::max(e.palette, pose_max_abs<Scalar>(mg.template leftCols<3>(), A * ginv * wr));
            e.palette = std::max(e.palette, (mg.col(3).template cast<double>() - A * ginv * (wt - gpos)).cwiseAbs().maxCoeff());
            for (const auto* l : {&local_w[j], &local_g[j]}) {
                const double norm = std::sqrt(static_cast<double>(l->rotation[0] * l->rotation[0] + l->rotation[1] * l->rotation[1] +
                                                                  l->rotation[2] * l->rotation[2] + l->rotation[3] * l->rotation[3]));
                e.unit = std::max(e.unit, std::abs(norm - 1));
                e.negative_w = e.negative_w || l->rotation[3] < Scalar(0);
            }
            const int p = po.parents()[j];
            if (p >= 0) {  // below the top the local transform is the row's, whatever the space
                const auto rel = world[static_cast<std::size_t>(p)].inverse() * world[j];
                const Eigen::Matrix3d lr = rel.linear().template cast<double>();
                const Eigen::Vector3d lt = rel.translation().template cast<double>();
                for (const auto* l : {&local_w[j], &local_g[j]}) {
                    e.local = std::max(e.local, pose_max_abs<Scalar>(l->quaternion().toRotationMatrix(), lr));
                    e.local = std::max(e.local, (l->offset().template cast<double>() - lt).cwiseAbs().maxCoeff());
                }
                CHECK(local_w[j].rotation == local_g[j].rotation);
            }
        }
    }
    const loco::ground_pose<Scalar> end = ctx.ground();
    e.turned = std::abs(ch - static_cast<double>(start.theta));
    e.travelled = std::hypot(static_cast<double>(end.x - start.x), static_cast<double>(end.y - start.y));
    return e;
}

template <class Scalar>
void pose_check(const loco::motion_library<Scalar>& lib, const char* what, double seconds = 8) {
    const pose_errors e = pose_compare(lib, seconds);
    // float: the model matrices carry world positions a few metres from the origin through a chain of ~20 joints.
    const double tol = std::is_same<Scalar, float>::value ? 2e-5 : 1e-12;
    MESSAGE(std::string(what) << " (" << std::string(std::is_same<Scalar, float>::value ? "float" : "double") << ", " << e.joints
                 << " joints, " << seconds << " s): palette vs FK " << e.palette << ", local vs FK " << e.local
                 << ", |q| - 1 " << e.unit << ", composed displacement vs ground " << e.ground_pos << " m / "
                 << e.ground_yaw << " rad over " << e.travelled << " m, " << e.turned << " rad");
    CHECK(e.travelled > 1);  // the walk went somewhere: the displacement check is not trivially met
    CHECK(e.palette < tol);
    CHECK(e.local < tol);
    CHECK(e.unit < (std::is_same<Scalar, float>::value ? 1e-6 : 1e-14));
    CHECK(!e.negative_w);
    CHECK(e.ground_pos < (std::is_same<Scalar, float>::value ? 1e-4 : 1e-10));
    CHECK(e.ground_yaw < (std::is_same<Scalar, float>::value ? 1e-5 : 1e-12));
}

}  // namespace

TEST_CASE("gltf_axes: a proper rotation taking forward to +Z, left to +X, up to +Y; Y-up BVH axes are glTF's") {
    const Eigen::Matrix3d a = loco::gltf_axes::matrix<double>();
    CHECK((a * a.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-15);
    CHECK(a.determinant() == doctest::Approx(1.0));
    CHECK((a * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm() == 0);
    CHECK((a * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitX()).norm() == 0);
    CHECK((a * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm() == 0);
    CHECK((loco::gltf_axes::rotation<double>().toRotationMatrix() - a).norm() < 1e-15);
    const Eigen::Vector3d v(0.3, -1.2, 2.5);
    CHECK((loco::gltf_axes::from_world<double>(v) - a * v).norm() == 0);
    CHECK((loco::gltf_axes::to_world<double>(a * v) - v).norm() == 0);
    // A left turn (about loco +z) is a positive rotation about glTF +Y.
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    CHECK((a * turn * a.transpose() - Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix()).norm() < 1e-15);
#ifdef LOCO_TEST_POSE_HAS_GLTF
    // The glTF writer uses the same axes.
    CHECK((loco::gltf_from_world() - a).norm() == 0);
#endif
    // The default mapping of Y-up BVH files composed with it is the identity.
    CHECK((a * poff::synthetic_skeleton().file_to_world() - Eigen::Matrix3d::Identity()).norm() < 1e-15);
}

TEST_CASE("root_displacement_between: forward, left and yaw in the previous moving frame") {
    const loco::ground_pose<double> a{1.0, 2.0, 1.5707963267948966};  // facing world +y
    const loco::ground_pose<double> b{0.9, 2.5, 3.0};
    const auto d = loco::root_displacement_between(a, b);
    CHECK(d.forward == doctest::Approx(0.5));  // +y is forward
    CHECK(d.left == doctest::Approx(0.1));     // -x is left
    CHECK(d.yaw == doctest::Approx(3.0 - 1.5707963267948966));
    // Across the +-pi cut the yaw is the short way.
    const auto w = loco::root_displacement_between(loco::ground_pose<double>{0, 0, 3.1}, loco::ground_pose<double>{0, 0, -3.1});
    CHECK(w.yaw == doctest::Approx(2 * 3.14159265358979323846 - 6.2));
    CHECK((d.gltf_translation() - Eigen::Vector3d(0.1, 0, 0.5)).norm() < 1e-15);
    CHECK((d.gltf_rotation() * Eigen::Vector3d::UnitZ() -
           loco::gltf_axes::from_world<double>(Eigen::Vector3d(std::cos(d.yaw), std::sin(d.yaw), 0)))
              .norm() < 1e-15);
}

TEST_CASE("pose_output: refuses a library without a skeleton hierarchy, and carriers that disagree with it") {
    auto clips = pose_synthetic_clips(nullptr);
    clips.resize(1);
    auto lib = pose_build_library<double>(clips);
    REQUIRE(loco::pose_output<double>::create(lib).ok());
    auto data = lib.data();
    data.skeleton.hierarchy = loco::skeleton();
    auto bare = loco::motion_library<double>::create(data);
    REQUIRE(bare.ok());
    auto r = loco::pose_output<double>::create(*bare);
    REQUIRE(!r.ok());
    CHECK(r.err().to_string().find("no skeleton hierarchy") != std::string::npos);
    auto moved = lib.data();
    moved.carrier_position = {{0.0, 0.5, 0.0}};
    auto ml = loco::motion_library<double>::create(moved);
    REQUIRE(ml.ok());
    auto r2 = loco::pose_output<double>::create(*ml);
    REQUIRE(!r2.ok());
    CHECK(r2.err().to_string().find("carrier") != std::string::npos);
    // Output spans too small: false, nothing written.
    auto po = loco::pose_output<double>::create(lib);
    std::vector<double> row(lib.dof_count(), 0.0);
    std::vector<loco::local_transform<double>> out(po->joint_count() - 1);
    out[0].translation = {{7, 7, 7}};
    CHECK(!po->local_transforms(loco::span<const double>(row), {}, {}, loco::pose_space::world,
                                loco::span<loco::local_transform<double>>(out)));
    CHECK(out[0].translation[0] == 7);
}

TEST_CASE("pose API vs forward kinematics: the synthetic walker, float and double") {
    const auto clips = pose_synthetic_clips(nullptr);
    pose_check(pose_build_library<double>(clips), "synthetic walker");
    pose_check(pose_build_library<float>(clips), "synthetic walker");
}

TEST_CASE("pose API vs forward kinematics: carrier joints above the pelvis and a pelvis rest roll") {
    using kind = poff::skeleton_convention::carrier_kind;
    {
        poff::skeleton_convention c;  // engine-like: a root bone on the ground under the pelvis, a rest roll
        c.carrier = kind::ground;
        c.pelvis_rest_roll = 0.4;
        const auto clips = pose_synthetic_clips(&c);
        const auto lib = pose_build_library<double>(clips);
        REQUIRE(lib.data().root_joint == 1);
        auto po = loco::pose_output<double>::create(lib);
        REQUIRE(po.ok());
        CHECK(po->is_carrier(0));
        CHECK(!po->is_carrier(1));
        pose_check(lib, "ground carrier + rest roll 0.4 rad");
        pose_check(pose_build_library<float>(clips), "ground carrier + rest roll 0.4 rad");
    }
    {
        poff::skeleton_convention c;  // Bandai-like: a zero carrier, rest roll 90 deg, position channels everywhere
        c.carrier = kind::identity;
        c.pelvis_rest_roll = poff::k_pi / 2;
        c.position_channels_everywhere = true;
        const auto clips = pose_synthetic_clips(&c);
        pose_check(pose_build_library<double>(clips), "identity carrier + rest roll 90 deg + positions everywhere");
        pose_check(pose_build_library<float>(clips), "identity carrier + rest roll 90 deg + positions everywhere");
    }
    {
        poff::skeleton_convention c;  // a carrier at a constant transform that is not its rest pose, Z-up file axes
        c.carrier = kind::constant;
        c.z_up = true;
        c.rotation_order = "XYZ";
        const auto clips = pose_synthetic_clips(&c);
        pose_check(pose_build_library<double>(clips), "constant carrier, Z-up file");
    }
}

TEST_CASE("pose API vs forward kinematics: the shared BVH skeletons (CMU cgspeed, CMU-16, Bandai)") {
    LOCO_REQUIRE_MOCAP(root);
    struct set {
        const char* folder;
        int joints;
        const char* name;
    };
    const set sets[] = {{"cmu_cgspeed", 31, "CMU cgspeed"}, {"cmu16_retarget30", 19, "CMU-16"}, {"bandai", 22, "Bandai"}};
    for (const auto& s : sets) {
        const auto files = loco_test::bvh_files(root + "/" + s.folder);
        if (files.empty()) {
            MESSAGE("SKIPPED: no clips in " << root << "/" << s.folder);
            continue;
        }
        std::vector<loco::motion_clip> clips;
        for (std::size_t i = 0; i < files.size() && clips.size() < 2; ++i) {
            loco::bvh_read_options ro;
            ro.leading_tpose = loco::bvh_tpose::detect;
            auto c = loco::read_bvh_file(files[i], ro);
            REQUIRE_MESSAGE(c.ok(), c.err().to_string());
            clips.push_back(std::move(*c));
        }
        CHECK(clips[0].skeleton.joint_count() == s.joints);
        pose_check(pose_build_library<double>(clips), s.name, 5);
        pose_check(pose_build_library<float>(clips), s.name, 5);
    }
}
