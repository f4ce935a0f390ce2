// Test helper: analytic motion libraries (random Fourier coefficients at random velocity points, fixed seed), so the
// runtime can be tested without the offline builder. Not a public header.
#ifndef LOCO_TESTS_RUNTIME_ANALYTIC_LIBRARY_HPP
#define LOCO_TESTS_RUNTIME_ANALYTIC_LIBRARY_HPP

#include <loco/core/rng.hpp>
#include <doctest/doctest.h>
#include <loco/runtime/motion_library.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace loco_test {

struct analytic_options {
    std::size_t joint_channels = 20;  // library columns after the 6 residual channels
    int harmonics = 8;
    std::uint64_t seed = 1;
    // Velocity points (v, omega, v_lateral); empty: a jittered 3 x 3 x 3 grid with v in [0.4, 1.6].
    std::vector<std::array<double, 3>> points;
    bool with_trend = false;  // give joint channel 0 a drift per cycle
    // Coefficients vary smoothly (linearly plus 5 % noise) with the velocity point, like a real library; otherwise
    // every sample has independent random coefficients.
    bool smooth = false;
    // Give every sample a time warp (motion_library.hpp): knots at time phases 0.4, 0.5, 0.9 each moved by up to
    // +-0.04, registered at 0.4, 0.5, 0.9 (drawn from their own generator: the rest of the data is unchanged).
    bool with_warp = false;
};

inline std::vector<std::array<double, 3>> default_points(loco::splitmix64& rng) {
    std::vector<std::array<double, 3>> p;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                p.push_back({0.4 + 0.6 * i + rng.uniform(-0.05, 0.05), -0.8 + 0.8 * j + rng.uniform(-0.05, 0.05),
                             -0.3 + 0.3 * k + rng.uniform(-0.03, 0.03)});
    return p;
}

template <class Scalar>
loco::motion_library_data<Scalar> analytic_library_data(const analytic_options& opt) {
    loco::splitmix64 rng(opt.seed);
    auto pts = opt.points.empty() ? default_points(rng) : opt.points;
    loco::motion_library_data<Scalar> d;
    const std::size_t c = loco::root_residual_channels + opt.joint_channels;
    {  // A real hierarchy: a 6-channel root, then a chain of joints with up to 3 rotation channels each.
        loco::skeleton sk;
        using ct = loco::channel_type;
        (void)sk.add_joint("root", -1, Eigen::Vector3d::Zero(),
                           {ct::x_position, ct::y_position, ct::z_position, ct::z_rotation, ct::x_rotation, ct::y_rotation});
        const ct rot[3] = {ct::z_rotation, ct::x_rotation, ct::y_rotation};
        for (std::size_t j = 0; j * 3 < opt.joint_channels; ++j) {
            std::vector<ct> ch;
            for (std::size_t k = 0; k < 3 && j * 3 + k < opt.joint_channels; ++k) ch.push_back(rot[k]);
            (void)sk.add_joint("j" + std::to_string(j), static_cast<int>(j), Eigen::Vector3d(0, 0.1, 0.02), ch);
        }
        sk.set_end_site(sk.joint_count() - 1, Eigen::Vector3d(0, 0.1, 0));
        d.skeleton = loco::library_skeleton::from(sk);
        const Eigen::Quaterniond f(sk.file_to_world());
        d.file_to_world = {{static_cast<Scalar>(f.w()), static_cast<Scalar>(f.x()), static_cast<Scalar>(f.y()), static_cast<Scalar>(f.z())}};
    }
    const char* names[6] = {"residual.forward", "residual.left", "residual.up", "residual.yaw", "residual.pitch", "residual.roll"};
    for (std::size_t j = 0; j < 6; ++j) d.channels.push_back({static_cast<loco::channel_kind>(j), -1, names[j]});
    for (std::size_t j = 0; j < opt.joint_channels; ++j)
        d.channels.push_back({loco::channel_kind::joint, static_cast<int>(6 + j), "joint" + std::to_string(j)});
    d.harmonics = opt.harmonics;
    const std::size_t rows = 2 * static_cast<std::size_t>(opt.harmonics) + 1;
    // Smooth mode: coefficient = base + grad . (v, omega, v_l) + noise.
    std::vector<std::array<double, 4>> lin(rows * c);
    for (auto& l : lin) l = {rng.uniform(-1.0, 1.0), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
    for (std::size_t i = 0; i < pts.size(); ++i) {
        loco::sample_info<Scalar> s;
        s.name = "analytic" + std::to_string(i);
        s.v = static_cast<Scalar>(pts[i][0]);
        s.omega = static_cast<Scalar>(pts[i][1]);
        s.v_lateral = static_cast<Scalar>(pts[i][2]);
        s.v_forward = static_cast<Scalar>(std::sqrt(std::max(pts[i][0] * pts[i][0] - pts[i][2] * pts[i][2], 0.0)));
        s.backward = false;
        s.period = static_cast<Scalar>(rng.uniform(0.9, 1.3));
        s.contacts[0].push_back({Scalar(0.4), Scalar(0.95)});
        s.contacts[1].push_back({Scalar(0.9), Scalar(0.45)});
        d.samples.push_back(s);
        for (std::size_t r = 0; r < rows; ++r) {
            const double k = static_cast<double>((r + 1) / 2);
            for (std::size_t j = 0; j < c; ++j) {
                double amp;
                if (j < 3) amp = 0.03;          // residual translation, metres
                else if (j < 6) amp = 0.05;     // residual angles, radians
                else amp = 0.5;
                double x = rng.uniform(-amp, amp) / (r == 0 ? 1.0 : k);
                if (opt.smooth) {
                    const auto& l = lin[r * c + j];
                    x = amp / (r == 0 ? 1.0 : k) *
                        (0.5 * l[0] + l[1] * pts[i][0] + l[2] * pts[i][1] + l[3] * pts[i][2] + 0.05 * rng.uniform(-1.0, 1.0));
                }
                if (j == 2 && r == 0) x = 0.9 + rng.uniform(-0.02, 0.02);  // pelvis height
                d.coefficients.push_back(static_cast<Scalar>(x));
            }
        }
        for (std::size_t j = 0; j < c; ++j)
            d.trends.push_back(static_cast<Scalar>(opt.with_trend && j == 6 ? rng.uniform(-1.0, 1.0) : 0.0));
    }
    if (opt.with_warp) {
        loco::splitmix64 wr(opt.seed + 1000);
        const double ref[3] = {0.4, 0.5, 0.9};
        for (auto& s : d.samples)
            for (double r : ref) s.warp.push_back({static_cast<Scalar>(r + wr.uniform(-0.04, 0.04)), static_cast<Scalar>(r)});
    }
    return d;
}

template <class Scalar>
loco::motion_library<Scalar> analytic_library(const analytic_options& opt = {}) {
    auto r = loco::motion_library<Scalar>::create(analytic_library_data<Scalar>(opt));
    REQUIRE_MESSAGE(r.ok(), r.err().to_string());
    return std::move(r).value();
}

// Direct evaluation of one channel of one sample at phase phi with std::cos/std::sin per harmonic (the reference).
template <class Scalar>
double direct_channel(const loco::motion_library<Scalar>& lib, std::size_t sample, std::size_t channel, double phi) {
    const auto& d = lib.data();
    const std::size_t c = lib.channel_count(), rows = lib.rows();
    const Scalar* co = d.coefficients.data() + sample * rows * c;
    double m = static_cast<double>(co[channel]);
    for (int k = 1; k <= d.harmonics; ++k) {
        const double a = 2.0 * 3.14159265358979323846 * k * phi;
        m += static_cast<double>(co[static_cast<std::size_t>(2 * k - 1) * c + channel]) * std::cos(a) +
             static_cast<double>(co[static_cast<std::size_t>(2 * k) * c + channel]) * std::sin(a);
    }
    return m;
}

}  // namespace loco_test

#endif
