// Test helpers for the quality measures: a small library built from synthetic-walker clips (offline/synthetic_walker.hpp
// + offline/library_builder.hpp) with its control space, a controller and the foot lock; and motions with known
// failures, generated in code from the synthetic walker (never from the shared clips): a stance foot that drags, a
// tilted body, a foot that never lifts, a pop, a tilted floor.
#ifndef LOCO_TESTS_QUALITY_FIXTURE_HPP
#define LOCO_TESTS_QUALITY_FIXTURE_HPP

#include <loco/offline/library_builder.hpp>
#include "support/library_builder_instances.hpp"
#include <loco/offline/synthetic_walker.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include <doctest/doctest.h>

#include <loco/offline/quality_measures.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/kinematics.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace loco_test {

// Straight walks, curves both ways, side steps both ways: a 3-D control space with an inside.
inline std::vector<loco::offline::synthetic_spec> quality_clip_set() {
    using loco::offline::walker_command;
    return {{"straight_0.6", walker_command{0.6, 0, 0}},      {"straight_1.0", walker_command{1.0, 0, 0}},
            {"straight_1.4", walker_command{1.4, 0, 0}},      {"curve_left_0.8", walker_command{0.8, 0.4, 0}},
            {"curve_left_1.4", walker_command{1.4, 0.7, 0}},  {"curve_right_0.8", walker_command{0.8, -0.4, 0}},
            {"curve_right_1.4", walker_command{1.4, -0.7, 0}}, {"side_left_0.3", walker_command{0, 0, 0.3}},
            {"side_right_0.3", walker_command{0, 0, -0.3}},    {"diag_left_1.0", walker_command{0.9, 0, 0.42}},
            {"diag_right_1.0", walker_command{0.9, 0, -0.42}}};
}

template <class Scalar>
loco::motion_library<Scalar> quality_library() {
    std::vector<loco::offline::synthetic_clip> clips;
    for (const auto& s : quality_clip_set()) {
        auto c = loco::offline::synthesize_walk(s.command, s.name);
        REQUIRE_MESSAGE(c.ok(), c.err().to_string());
        clips.push_back(std::move(*c));
    }
    std::vector<loco::offline::builder_clip> in;
    for (const auto& c : clips) {
        loco::offline::builder_clip b;
        b.name = c.name;
        b.clip = &c.clip;
        in.push_back(b);
    }
    auto lib = loco::offline::build_library<Scalar>(in);
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    return std::move(lib).value();
}

template <class Scalar>
struct quality_fixture {
    loco::motion_library<Scalar> lib;
    std::unique_ptr<loco::control_space<Scalar>> space;
    std::unique_ptr<loco::foot_locked_controller<Scalar>> ctrl;  // the lock as co says (off by default)
    std::unique_ptr<loco::foot_lock<Scalar>> lock;

    explicit quality_fixture(const loco::controller_options<Scalar>& co = {}, const loco::foot_lock_options<Scalar>& fo = {})
        : lib(quality_library<Scalar>()) {
        auto s = loco::control_space<Scalar>::build(lib);
        REQUIRE_MESSAGE(s.ok(), s.err().to_string());
        space = std::make_unique<loco::control_space<Scalar>>(std::move(s).value());
        ctrl = std::make_unique<loco::foot_locked_controller<Scalar>>(lib, *space, co);
        auto f = loco::foot_lock<Scalar>::create(lib, fo);
        REQUIRE_MESSAGE(f.ok(), f.err().to_string());
        lock = std::make_unique<loco::foot_lock<Scalar>>(std::move(f).value());
    }
};

// ------------------------------------------------------------------------------------------------ known failures

// The synthetic walker at a constant command, `cycles` cycles at `fps`.
inline loco::motion_clip walker_motion(const loco::offline::walker_command& cmd = {1.0, 0, 0}, double cycles = 8,
                                       double fps = 60) {
    loco::offline::walker_options o;
    o.cycles = cycles;
    o.fps = fps;
    auto c = loco::offline::synthesize_walk(cmd, "walker", o);
    REQUIRE_MESSAGE(c.ok(), c.err().to_string());
    return std::move(c->clip);
}

// Sets joint j's rotation channels of frame f to the rotation r (its local rotation, in its channel order).
inline void set_local_rotation(loco::motion_clip& m, int j, std::size_t f, const Eigen::Matrix3d& r) {
    const loco::skeleton& s = m.skeleton;
    REQUIRE(s.rotation_count(j) == 3);
    const std::string order = s.rotation_order(j);
    const auto e = loco::to_euler_ordered<double>(order.c_str(), r);
    for (int i = 0; i < 3; ++i) m.frame(f)[static_cast<std::size_t>(s.rotation_dof(j, i))] = e[static_cast<std::size_t>(i)];
}

// The stance foot drags: the whole body moves by an extra `speed` m/s along world +x (file axes mapped back), so
// each planted toe slides at that speed while its height, and everything else, is unchanged.
inline loco::motion_clip dragging_walk(double speed = 0.3) {
    loco::motion_clip m = walker_motion();
    const loco::skeleton& s = m.skeleton;
    const Eigen::Vector3d file_dir = s.file_to_world().transpose() * Eigen::Vector3d::UnitX();
    for (std::size_t f = 0; f < m.frame_count(); ++f)
        for (int a = 0; a < 3; ++a) {
            const int d = s.position_dof(0, a);
            REQUIRE(d >= 0);
            m.frame(f)[static_cast<std::size_t>(d)] += speed * m.frame_time * static_cast<double>(f) * file_dir[a];
        }
    return m;
}

// Mean angle (degrees) between mid-hip -> mid-shoulder and the vertical.
inline double mean_tilt_deg(const loco::motion_clip& m) {
    auto t = loco::offline::quality_tracks(m);
    REQUIRE(t.ok());
    double sum = 0;
    for (std::size_t k = 0; k < t->frames(); ++k) {
        const Eigen::Vector3d up = 0.5 * (t->shoulder[0][k] + t->shoulder[1][k] - t->hip[0][k] - t->hip[1][k]);
        sum += std::atan2(std::hypot(up.x(), up.y()), up.z());
    }
    return sum / static_cast<double>(t->frames()) * 180 / 3.14159265358979323846;
}

// The upper body pitched forward at the first spine joint so that mid-hip -> mid-shoulder leans `degrees` from the
// vertical on average (the pitch is found by bisection; the legs and feet walk as before).
inline loco::motion_clip tilted_walk(double degrees = 35) {
    const loco::motion_clip plain = walker_motion();
    const int spine = plain.skeleton.find_joint("Spine");
    REQUIRE(spine >= 0);
    auto pitched = [&](double a) {
        loco::motion_clip m = plain;
        std::vector<Eigen::Isometry3d> world(static_cast<std::size_t>(m.skeleton.joint_count()));
        for (std::size_t f = 0; f < m.frame_count(); ++f) {
            loco::forward_kinematics<double>(m.skeleton, plain.frame(f), loco::span<Eigen::Isometry3d>(world));
            const Eigen::Matrix3d parent = world[static_cast<std::size_t>(m.skeleton.parent(spine))].linear();
            // World pitch about the walker's right-to-left axis (world +y), expressed in the parent's frame.
            const Eigen::Vector3d axis = parent.transpose() * Eigen::Vector3d::UnitY();
            const Eigen::Matrix3d local = loco::joint_local_rotation<double>(m.skeleton, spine, plain.frame(f));
            set_local_rotation(m, spine, f, Eigen::AngleAxisd(a, axis).toRotationMatrix() * local);
        }
        return m;
    };
    double lo = 0, hi = 1.2;
    for (int i = 0; i < 30; ++i) {
        const double mid = 0.5 * (lo + hi);
        (mean_tilt_deg(pitched(mid)) < degrees ? lo : hi) = mid;
    }
    return pitched(0.5 * (lo + hi));
}

// The right foot never lifts: the right leg's local rotations are frozen at a mid-stance frame, so the foot stays
// low under the pelvis and is carried along with the body.
inline loco::motion_clip stuck_foot_walk() {
    loco::motion_clip m = walker_motion();
    const loco::skeleton& s = m.skeleton;
    // Mid-stance of the right foot: phase 0.2 of a cycle (right stance runs from 0.9 to 0.5 of the next cycle).
    auto clip = loco::offline::synthesize_walk({1.0, 0, 0}, "walker", {});
    REQUIRE(clip.ok());
    const double t_mid = clip->left_toe_offs.empty() ? 0.3 : clip->left_toe_offs.front() + 0.2 * clip->period;
    const auto ref = static_cast<std::size_t>(std::floor(t_mid / m.frame_time + 0.5));
    REQUIRE(ref < m.frame_count());
    for (const char* name : {"RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"}) {
        const int j = s.find_joint(name);
        REQUIRE(j >= 0);
        for (std::size_t f = 0; f < m.frame_count(); ++f)
            for (int i = 0; i < s.rotation_count(j); ++i) {
                const auto d = static_cast<std::size_t>(s.rotation_dof(j, i));
                m.frame(f)[d] = m.frame(ref)[d];
            }
    }
    return m;
}

// One frame where the left elbow jumps by `degrees` and comes back on the next frame.
inline loco::motion_clip popping_walk(std::size_t frame, double degrees = 40) {
    loco::motion_clip m = walker_motion();
    const int j = m.skeleton.find_joint("LeftForeArm");
    REQUIRE(j >= 0);
    REQUIRE(frame < m.frame_count());
    const Eigen::Matrix3d local = loco::joint_local_rotation<double>(m.skeleton, j, m.frame(frame));
    set_local_rotation(m, j, frame, Eigen::AngleAxisd(degrees * 3.14159265358979323846 / 180, Eigen::Vector3d::UnitX()).toRotationMatrix() * local);
    return m;
}

// The whole motion on a floor tilted by `degrees` about world +y (the ground rises along the walk): the root's
// position and rotation turned by the same world rotation.
inline loco::motion_clip walk_on_tilted_floor(double degrees = 1) {
    loco::motion_clip m = walker_motion();
    const loco::skeleton& s = m.skeleton;
    const Eigen::Matrix3d F = s.file_to_world();
    const Eigen::Matrix3d W = Eigen::AngleAxisd(-degrees * 3.14159265358979323846 / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d Wf = F.transpose() * W * F;  // the same rotation in file axes
    for (std::size_t f = 0; f < m.frame_count(); ++f) {
        Eigen::Vector3d p;
        for (int a = 0; a < 3; ++a) p[a] = m.frame(f)[static_cast<std::size_t>(s.position_dof(0, a))];
        p = Wf * p;
        for (int a = 0; a < 3; ++a) m.frame(f)[static_cast<std::size_t>(s.position_dof(0, a))] = p[a];
        set_local_rotation(m, 0, f, Wf * loco::joint_local_rotation<double>(s, 0, m.frame(f)));
    }
    return m;
}

}  // namespace loco_test

#endif
