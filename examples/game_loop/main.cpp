// A character in a game loop, driven by loco through the engine pose API (runtime/pose.hpp):
//  - a fixed-timestep simulation (60 Hz) under render frames of uneven length, as engines run physics;
//  - a joystick-like input (left stick: walk and strafe, right stick: turn) mapped to (v_forward, omega, v_lateral);
//  - the engine's capsule moved by the root displacement of each step (forward, left, yaw in the walker's moving
//    frame), then stopped by a wall, as a character controller would;
//  - the body placed at the capsule: the local transforms in pose_space::ground, written into an engine-like bone
//    array (float quaternion + translation per bone), and the model palette times the capsule for world positions;
//    the engine's own float pass over its bone array is checked against loco's palette.
// Exits with 1 unless the capsule followed the walker's ground frame until the wall, the wall was reached, every
// rotation was a unit quaternion and the engine's bones agree with the palette within 0.1 mm.
// The engine's axes are glTF's (+Y up, the character facing +Z in model space, metres): those of the pose API.
#include <loco/core/angle.hpp>
#include <loco/io/library_io.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>
#include <loco/runtime/pose.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

// What an engine keeps per bone (its own layout; loco fills it).
struct engine_bone {
    float rotation[4];     // x, y, z, w
    float translation[3];  // metres, in the parent bone's axes
    int parent;            // -1 for a bone under the character's origin
};

// The engine's character controller: a capsule on the floor (y = 0) with a heading about +Y.
struct capsule {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // engine world, metres
    double yaw = 0;                                      // radians about +Y; 0 faces +Z
    Eigen::Quaterniond rotation() const { return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY())); }
};

// The engine's own model-space pass over its bone array (float, parents first), as its renderer would run it.
void engine_model_space(const std::vector<engine_bone>& bones, std::vector<Eigen::Affine3f>& model) {
    for (std::size_t b = 0; b < bones.size(); ++b) {
        const engine_bone& e = bones[b];
        Eigen::Affine3f local = Eigen::Translation3f(e.translation[0], e.translation[1], e.translation[2]) *
                                Eigen::Quaternionf(e.rotation[3], e.rotation[0], e.rotation[1], e.rotation[2]);
        model[b] = e.parent < 0 ? local : model[static_cast<std::size_t>(e.parent)] * local;
    }
}

struct gamepad {
    double left_x = 0, left_y = 0, right_x = 0;  // [-1, 1]; +x right, +y forward
};

// A scripted player: walk ahead, curve left, strafe right into the wall, turn on the spot right.
gamepad read_gamepad(double t) {
    gamepad g;
    if (t < 3) g.left_y = 1.0;
    else if (t < 6) g.left_y = 0.8, g.right_x = -0.6;
    else if (t < 9) g.left_y = 0.5, g.left_x = 0.8;
    else g.left_y = 0.3, g.right_x = 0.8;
    return g;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) return std::fprintf(stderr, "usage: loco_game_loop LIBRARY (e.g. from 'loco build --synthetic -o lib.loco')\n"), 2;
    // Loading: offline, may allocate.
    auto lib = loco::load_library<double>(argv[1]);
    if (!lib) return std::fprintf(stderr, "%s\n", lib.err().to_string().c_str()), 2;
    loco::control_space_options<double> so;
    so.parametrization = loco::control_parametrization::signed_forward;
    auto space = loco::control_space<double>::build(*lib, so);
    if (!space) return std::fprintf(stderr, "%s\n", space.err().to_string().c_str()), 1;
    loco::controller_options<double> co;
    co.foot_lock.enabled = true;
    auto made = loco::foot_locked_controller<double>::create(*lib, *space, co);
    if (!made) return std::fprintf(stderr, "%s\n", made.err().to_string().c_str()), 1;
    const loco::foot_locked_controller<double>& walker = *made;
    auto pose_api = loco::pose_output<double>::create(*lib);  // fails for a library without a skeleton hierarchy
    if (!pose_api) return std::fprintf(stderr, "%s\n", pose_api.err().to_string().c_str()), 1;
    const loco::pose_output<double>& pose = *pose_api;

    loco::controller_context<double> agent;
    walker.resize(agent);
    const std::size_t bones = pose.joint_count();
    std::vector<double> channels(lib->dof_count());
    std::vector<loco::local_transform<double>> local(bones);
    std::vector<Eigen::Matrix<double, 3, 4>> palette(bones);
    std::vector<engine_bone> skeleton(bones);  // the engine's bone array
    std::vector<Eigen::Affine3f> engine_model(bones);
    for (std::size_t b = 0; b < bones; ++b) skeleton[b].parent = pose.parents()[b];
    loco::root_transform<double> root;
    walker.step(agent, 0.0, {{0.0, 0.0, 0.0}}, loco::span<double>(channels), root);  // spawn: a pose before the first tick

    // Scene: a wall at engine x = 2.5 m (the capsule's radius kept off it).
    const double wall_x = 2.5, radius = 0.3;
    capsule cap;
    double blocked_time = 0, lowest_foot = 1e9, free_drift = 0, bone_error = 0;
    const double tick = 1.0 / 60;  // simulation step
    double accumulator = 0, sim_time = 0, next_report = 0;
    int ticks = 0;
    bool ok = true;
    // Render frames of uneven length (8 to 25 ms, and a 120 ms hitch now and then) for 12 s.
    for (int frame = 0; sim_time < 12.0 - 1e-9; ++frame) {
        const double frame_time = (frame % 97 == 50) ? 0.120 : 0.008 + 0.017 * ((frame * 37) % 11) / 10.0;
        accumulator += std::min(frame_time, 0.25);  // never more than 15 ticks after a hitch
        while (accumulator >= tick && sim_time < 12.0 - 1e-9) {
            accumulator -= tick;
            const gamepad pad = read_gamepad(sim_time);
            const std::array<double, 3> input{{1.4 * pad.left_y, -1.0 * pad.right_x, -0.5 * pad.left_x}};  // v_f, omega, v_l
            const loco::ground_pose<double> before = agent.ground();
            walker.step(agent, tick, input, loco::span<double>(channels), root);  // noexcept, no allocation
            // Character controller: move by the root displacement, in the capsule's own heading, then collide.
            const loco::root_displacement<double> d = loco::root_displacement_between(before, agent.ground());
            cap.position += cap.rotation() * d.gltf_translation();
            cap.yaw += d.yaw;
            if (blocked_time == 0) {  // free so far: the capsule is the walker's ground frame in engine axes
                const loco::ground_pose<double>& g = agent.ground();
                const Eigen::Vector3d expect = loco::gltf_axes::from_world<double>(Eigen::Vector3d(g.x, g.y, 0));
                free_drift = std::max({free_drift, (cap.position - expect).norm(),
                                       std::abs(loco::wrap_angle(cap.yaw - g.theta))});
            }
            if (cap.position.x() > wall_x - radius) {
                cap.position.x() = wall_x - radius;
                blocked_time += tick;
            }
            sim_time += tick;
            ++ticks;
        }
        // Animation update for this render frame: the pose relative to the moving frame, placed at the capsule.
        pose.local_transforms(loco::span<const double>(channels), root, agent.ground(), loco::pose_space::ground,
                              loco::span<loco::local_transform<double>>(local));
        for (std::size_t b = 0; b < bones; ++b) {
            for (int i = 0; i < 4; ++i) skeleton[b].rotation[i] = static_cast<float>(local[b].rotation[static_cast<std::size_t>(i)]);
            for (int i = 0; i < 3; ++i)
                skeleton[b].translation[i] = static_cast<float>(local[b].translation[static_cast<std::size_t>(i)]);
            const double n2 = local[b].quaternion().squaredNorm();
            ok = ok && std::isfinite(n2) && std::abs(n2 - 1) < 1e-9;
        }
        pose.model_palette(loco::span<const loco::local_transform<double>>(local),
                           loco::span<Eigen::Matrix<double, 3, 4>>(palette));
        // The engine's float pass over its bones agrees with loco's palette (the bone array is complete).
        engine_model_space(skeleton, engine_model);
        for (std::size_t b = 0; b < bones; ++b)
            bone_error = std::max(bone_error, (engine_model[b].translation().cast<double>() - palette[b].col(3)).norm());
        // Bone world positions in the engine = capsule * model palette.
        const Eigen::Isometry3d at_capsule = Eigen::Translation3d(cap.position) * cap.rotation();
        for (std::size_t b = 0; b < bones; ++b)
            if (lib->skeleton().joint_names[b].find("Foot") != std::string::npos)
                lowest_foot = std::min(lowest_foot, (at_capsule * Eigen::Vector3d(palette[b].col(3))).y());
        if (sim_time + 1e-9 >= next_report) {
            const Eigen::Vector3d pelvis = at_capsule * Eigen::Vector3d(palette[static_cast<std::size_t>(pose.pelvis())].col(3));
            std::printf("t=%5.2f s  capsule (%6.3f, %5.3f, %6.3f) yaw %6.1f deg  pelvis height %.3f m  blocked %.2f s  ticks %d\n",
                        sim_time, cap.position.x(), cap.position.y(), cap.position.z(), cap.yaw * 180 / 3.14159265358979,
                        pelvis.y(), blocked_time, ticks);
            next_report += 2.0;
        }
    }
    // Until the wall, the capsule followed the walker's own ground frame: the displacements compose to it.
    std::printf("%d bones, lowest foot joint %.3f m above the floor, engine bones vs palette %.1e m, capsule off the "
                "ground frame before the wall %.1e m, %s\n", static_cast<int>(bones), lowest_foot, bone_error, free_drift,
                ok ? "all rotations unit quaternions" : "NOT ALL ROTATIONS UNIT QUATERNIONS");
    return ok && blocked_time > 0 && free_drift < 1e-9 && bone_error < 1e-4 ? 0 : 1;
}
