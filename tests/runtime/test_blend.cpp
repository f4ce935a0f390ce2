#include <loco/runtime/blend.hpp>

#include "runtime/analytic_library.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

// (The basis recurrence itself is checked against direct cos/sin in tests/signal/test_dft.cpp.)

TEST_CASE_TEMPLATE("blend: fused kernel equals the weighted sum of direct per-sample evaluations", Scalar, float, double) {
    for (int k : {0, 1, 4, 8, 16}) {
        loco_test::analytic_options opt;
        opt.joint_channels = 37;  // 43 channels: stride 48, not a multiple of the channel count
        opt.harmonics = k;
        opt.seed = loco_test::logged_seed(100 + static_cast<std::uint64_t>(k), "kernel");
        const auto lib = loco_test::analytic_library<Scalar>(opt);
        loco::splitmix64 rng(opt.seed);
        std::vector<Scalar> out(lib.stride());
        for (int trial = 0; trial < 40; ++trial) {
            loco::blend_weights<Scalar> b;
            b.count = 1 + static_cast<int>(rng.below(4));
            double sum = 0;
            std::array<double, 4> w{};
            for (int i = 0; i < b.count; ++i) {
                b.samples[static_cast<std::size_t>(i)] = static_cast<int>(rng.below(lib.sample_count()));
                w[static_cast<std::size_t>(i)] = rng.uniform(0.0, 1.0);
                sum += w[static_cast<std::size_t>(i)];
            }
            for (int i = 0; i < b.count; ++i) b.weights[static_cast<std::size_t>(i)] = static_cast<Scalar>(w[static_cast<std::size_t>(i)] / sum);
            const double phi = rng.uniform(0.0, 1.0);
            loco::evaluate_blend(lib, b, static_cast<Scalar>(phi), out.data());
            for (std::size_t j = 0; j < lib.channel_count(); ++j) {
                double ref = 0;
                for (int i = 0; i < b.count; ++i)
                    ref += static_cast<double>(b.weights[static_cast<std::size_t>(i)]) *
                           loco_test::direct_channel(lib, static_cast<std::size_t>(b.samples[static_cast<std::size_t>(i)]), j,
                                                     static_cast<double>(static_cast<Scalar>(phi)));
                REQUIRE(std::abs(static_cast<double>(out[j]) - ref) < (sizeof(Scalar) == 4 ? 2e-5 : 1e-13));
            }
            for (std::size_t j = lib.channel_count(); j < lib.stride(); ++j) REQUIRE(out[j] == Scalar(0));
            // T_d = sum w_i T_i.
            double td = 0;
            for (int i = 0; i < b.count; ++i)
                td += static_cast<double>(b.weights[static_cast<std::size_t>(i)]) *
                      static_cast<double>(lib.sample(static_cast<std::size_t>(b.samples[static_cast<std::size_t>(i)])).period);
            CHECK(std::abs(static_cast<double>(loco::blended_period(lib, b)) - td) < 1e-6);
        }
    }
}

TEST_CASE("blend: trends accumulate only on drifting channels") {
    loco_test::analytic_options opt;
    opt.joint_channels = 5;
    opt.harmonics = 2;
    opt.with_trend = true;
    const auto lib = loco_test::analytic_library<double>(opt);
    loco::blend_weights<double> b;
    b.count = 2;
    b.samples = {{1, 2, 0, 0}};
    b.weights = {{0.25, 0.75, 0, 0}};
    std::vector<double> acc(lib.stride(), 0.0);
    loco::accumulate_trend(lib, b, 0.5, acc.data());
    const double expect = 0.5 * (0.25 * lib.data().trends[1 * 11 + 6] + 0.75 * lib.data().trends[2 * 11 + 6]);
    CHECK(acc[6] == doctest::Approx(expect).epsilon(1e-14));
    for (std::size_t j = 0; j < acc.size(); ++j)
        if (j != 6) CHECK(acc[j] == 0.0);
}

TEST_CASE_TEMPLATE("blend: a partial evaluation gives the full evaluation's bits in the columns it returns", Scalar, float,
                   double) {
    // controller::advance evaluates the root residual alone (columns = 6); the crowd's level of detail relies on its
    // root being bit-identical to a full step's. Libraries narrower and wider than one group of the kernel's main loop.
    std::size_t checked = 0;
    for (std::size_t joints : {2u, 12u, 30u, 60u, 100u}) {
        loco_test::analytic_options opt;
        opt.joint_channels = joints;
        opt.harmonics = 8;
        opt.seed = loco_test::logged_seed(300 + joints, "partial blend");
        const auto lib = loco_test::analytic_library<Scalar>(opt);
        loco::splitmix64 rng(opt.seed);
        std::vector<Scalar> full(lib.stride()), part(lib.stride());
        for (int trial = 0; trial < 20; ++trial) {
            loco::blend_weights<Scalar> b;
            b.count = 4;
            for (std::size_t i = 0; i < 4; ++i) {
                b.samples[i] = static_cast<int>(rng.below(lib.sample_count()));
                b.weights[i] = static_cast<Scalar>(0.25);
            }
            const auto phi = static_cast<Scalar>(rng.uniform(0.0, 1.0));
            loco::evaluate_blend(lib, b, phi, full.data());
            for (std::size_t columns : {std::size_t(6), std::size_t(8), std::size_t(17), std::size_t(33), lib.stride() - 1}) {
                std::fill(part.begin(), part.end(), Scalar(-7));
                loco::evaluate_blend(lib, b, phi, part.data(), columns);
                const std::size_t n = std::min(columns, lib.stride());
                for (std::size_t j = 0; j < n; ++j) {
                    REQUIRE(part[j] == full[j]);
                    ++checked;
                }
            }
        }
    }
    MESSAGE(checked << " columns of partial evaluations equal to the full evaluation");
}
