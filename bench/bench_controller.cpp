// One full controller step (filter, locate from the previous cell, weights, T_d and phase, fused Fourier blend,
// closed-form root, residual, channel scatter) for (DOFs, K) = (20, 8), (60, 8), (60, 16), (120, 8), float and
// double, with smoothly drifting input; plus the fused kernel alone. Items per second = steps per second.
#include <benchmark/benchmark.h>

#include <loco/runtime/blend.hpp>
#include <loco/runtime/controller.hpp>

#include "bench_runtime_library.hpp"

#include <vector>

namespace {

template <class Scalar>
void bm_step(benchmark::State& state) {
    const auto lib = loco_bench::random_library<Scalar>(static_cast<std::size_t>(state.range(0)), static_cast<int>(state.range(1)));
    const auto space = loco::control_space<Scalar>::build(lib).value();
    loco::controller<Scalar> ctrl(lib, space);
    loco::controller_context<Scalar> ctx;
    ctrl.resize(ctx);
    std::vector<Scalar> channels(lib.dof_count());
    loco::root_transform<Scalar> root;
    std::vector<std::array<Scalar, 3>> inputs(4096);
    for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i] = loco_bench::drifting_input<Scalar>(i);
    std::size_t i = 0;
    for (auto _ : state) {
        auto rep = ctrl.step(ctx, Scalar(1) / Scalar(60), inputs[i++ & 4095], loco::span<Scalar>(channels), root);
        benchmark::DoNotOptimize(rep);
        benchmark::DoNotOptimize(channels.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["madds"] = static_cast<double>(4 * lib.stride() * lib.rows());
}

template <class Scalar>
void bm_kernel(benchmark::State& state) {
    const auto lib = loco_bench::random_library<Scalar>(static_cast<std::size_t>(state.range(0)), static_cast<int>(state.range(1)));
    loco::blend_weights<Scalar> b;
    b.count = 4;
    b.samples = {{1, 5, 9, 13}};
    b.weights = {{Scalar(0.1), Scalar(0.2), Scalar(0.3), Scalar(0.4)}};
    std::vector<Scalar> out(lib.stride());
    Scalar phi = 0;
    for (auto _ : state) {
        phi += Scalar(0.0137);
        if (phi >= Scalar(1)) phi -= Scalar(1);
        loco::evaluate_blend(lib, b, phi, out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// controller::advance: the level-of-detail step (crowd::set_pose_interval) with the root residual alone.
template <class Scalar>
void bm_advance(benchmark::State& state) {
    const auto lib = loco_bench::random_library<Scalar>(static_cast<std::size_t>(state.range(0)), static_cast<int>(state.range(1)));
    const auto space = loco::control_space<Scalar>::build(lib).value();
    loco::controller<Scalar> ctrl(lib, space);
    loco::controller_context<Scalar> ctx;
    ctrl.resize(ctx);
    loco::root_transform<Scalar> root;
    std::vector<std::array<Scalar, 3>> inputs(4096);
    for (std::size_t i = 0; i < inputs.size(); ++i) inputs[i] = loco_bench::drifting_input<Scalar>(i);
    std::size_t i = 0;
    for (auto _ : state) {
        auto rep = ctrl.advance(ctx, Scalar(1) / Scalar(60), inputs[i++ & 4095], root);
        benchmark::DoNotOptimize(rep);
        benchmark::DoNotOptimize(root);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void sizes(benchmark::internal::Benchmark* b) {
    b->Args({20, 8})->Args({60, 8})->Args({60, 16})->Args({120, 8});
}

}  // namespace

BENCHMARK_TEMPLATE(bm_step, float)->Apply(sizes);
BENCHMARK_TEMPLATE(bm_step, double)->Apply(sizes);
BENCHMARK_TEMPLATE(bm_kernel, float)->Apply(sizes);
BENCHMARK_TEMPLATE(bm_kernel, double)->Apply(sizes);
BENCHMARK_TEMPLATE(bm_advance, float)->Apply(sizes);
BENCHMARK_TEMPLATE(bm_advance, double)->Apply(sizes);
