// Test helper for the library_io tests: a small deterministic library (fixed seed) in float or double.
#ifndef LOCO_TESTS_IO_LIBRARY_IO_FIXTURE_HPP
#define LOCO_TESTS_IO_LIBRARY_IO_FIXTURE_HPP

#include <loco/core/rng.hpp>
#include <loco/runtime/motion_library.hpp>

#include <cmath>
#include <cstdint>
#include <string>

namespace loco_test {

template <class Scalar>
loco::motion_library<Scalar> tiny_library(std::uint64_t seed = 5, int harmonics = 3, std::size_t samples = 4,
                                           bool with_hierarchy = true) {
    loco::splitmix64 rng(seed);
    loco::motion_library_data<Scalar> d;
    d.description = "tiny \"test\" library\nwith a newline";
    if (with_hierarchy) {
        using ct = loco::channel_type;
        loco::skeleton h;
        static_cast<void>(h.add_joint("Hips", -1, Eigen::Vector3d(0, 0, 0),
                                      {ct::x_position, ct::y_position, ct::z_position, ct::z_rotation, ct::y_rotation, ct::x_rotation}));
        static_cast<void>(h.add_joint("LeftUpLeg", 0, Eigen::Vector3d(0.09, -0.05, 0.001), {ct::z_rotation, ct::y_rotation, ct::x_rotation}));
        static_cast<void>(h.add_joint("RightUpLeg", 0, Eigen::Vector3d(-0.09, -0.05, 0.1 / 3), {ct::z_rotation, ct::y_rotation, ct::x_rotation}));
        h.set_end_site(2, Eigen::Vector3d(0, -0.4, 1e-17));
        h.set_unit_scale(0.01);
        d.skeleton = loco::library_skeleton::from(h);
    } else {
        d.skeleton.joint_names = {"Hips", "LeftUpLeg", "RightUpLeg"};
        d.skeleton.parents = {-1, 0, 0};
        d.skeleton.dof_count = 12;  // root 6 + 3 + 3
    }
    d.root_rotation_order = "ZYX";
    d.file_to_world = {{Scalar(0.5), Scalar(0.5), Scalar(0.5), Scalar(0.5)}};
    const char* names[6] = {"residual.forward", "residual.left", "residual.up", "residual.yaw", "residual.pitch", "residual.roll"};
    for (std::size_t j = 0; j < 6; ++j) d.channels.push_back({static_cast<loco::channel_kind>(j), -1, names[j]});
    for (int j = 0; j < 6; ++j) d.channels.push_back({loco::channel_kind::joint, 6 + j, "joint" + std::to_string(j)});
    d.harmonics = harmonics;
    const std::size_t rows = 2 * static_cast<std::size_t>(harmonics) + 1;
    for (std::size_t i = 0; i < samples; ++i) {
        loco::sample_info<Scalar> s;
        s.name = "sample" + std::to_string(i);
        s.v = static_cast<Scalar>(rng.uniform(0.0, 1.5));
        s.omega = static_cast<Scalar>(rng.uniform(-1.0, 1.0));
        s.v_lateral = static_cast<Scalar>(rng.uniform(-0.4, 0.4));
        s.v_forward = static_cast<Scalar>(i == 1 ? -0.7 : 0.9);
        s.backward = i == 1;
        s.period = static_cast<Scalar>(rng.uniform(0.9, 1.3));
        s.contacts[0].push_back({Scalar(0.4), Scalar(0.95)});
        s.contacts[1].push_back({Scalar(0.9), Scalar(0.45)});
        if (i == 2) s.contacts[1].push_back({Scalar(0.5), Scalar(0.6)});
        if (i == 1) s.warp = {{Scalar(0.3), Scalar(0.4)}, {Scalar(0.55), Scalar(0.5)}, {Scalar(0.85), Scalar(0.9)}};
        d.samples.push_back(s);
        for (std::size_t r = 0; r < rows; ++r)
            for (std::size_t j = 0; j < d.channels.size(); ++j) d.coefficients.push_back(static_cast<Scalar>(rng.uniform(-1.0, 1.0)));
        for (std::size_t j = 0; j < d.channels.size(); ++j) d.trends.push_back(static_cast<Scalar>(j == 9 ? rng.uniform(-3.0, 3.0) : 0.0));
    }
    auto lib = loco::motion_library<Scalar>::create(std::move(d));
    return std::move(lib).value();
}

}  // namespace loco_test

#endif
