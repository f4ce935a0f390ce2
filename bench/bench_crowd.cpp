// Crowd throughput: N agents sharing one library stepped by loco::crowd, drifting inputs, on 1 or 2 threads (the
// agents split by crowd::partition, one part per thread of the crowd example's std::thread pool, one fork-join per
// frame). Items per second = agent-steps per second of wall time (UseRealTime); the CPU time is that of the whole
// process (MeasureProcessCPUTime: every thread), so CPU time / agents is the cost of an agent-step per busy core.
// Arguments: agents, DOFs, K, pose interval (1 = every agent's full pose every step; 4 = joint channels every 4th
// step per agent, root every step), threads; the speed-up on 2 threads is the items/s of
// bm_crowd/agents:10000/dofs:60/k:8/interval:1/threads:2 over those of .../threads:1.
#include <benchmark/benchmark.h>

#include <loco/runtime/crowd.hpp>

#include "../examples/crowd/frame_pool.hpp"
#include "bench_runtime_library.hpp"

#include <vector>

namespace {

void bm_crowd(benchmark::State& state) {
    const auto agents = static_cast<std::size_t>(state.range(0));
    const auto lib = loco_bench::random_library<float>(static_cast<std::size_t>(state.range(1)), static_cast<int>(state.range(2)));
    const auto space = loco::control_space<float>::build(lib).value();
    loco::controller<float> ctrl(lib, space);
    loco::crowd<float> crowd(ctrl);
    crowd.resize(agents);
    crowd.set_pose_interval(static_cast<unsigned>(state.range(3)));
    loco_example::frame_pool pool(static_cast<std::size_t>(state.range(4)));
    std::vector<std::array<float, 3>> in(agents);
    std::size_t step = 0;
    for (auto _ : state) {
        state.PauseTiming();
        for (std::size_t i = 0; i < agents; ++i) in[i] = loco_bench::drifting_input<float>(step, i);
        ++step;
        state.ResumeTiming();
        pool.run([&](std::size_t part, std::size_t parts) {
            crowd.step(crowd.partition(part, parts), 1.0f / 60.0f, loco::span<const std::array<float, 3>>(in));
        });
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(agents));
    state.counters["threads"] = static_cast<double>(state.range(4));
}

}  // namespace

BENCHMARK(bm_crowd)
    ->ArgNames({"agents", "dofs", "k", "interval", "threads"})
    ->Args({10000, 20, 8, 1, 1})->Args({10000, 20, 8, 1, 2})
    ->Args({10000, 60, 8, 1, 1})->Args({10000, 60, 8, 1, 2})
    ->Args({10000, 20, 8, 4, 1})->Args({10000, 60, 8, 4, 1})
    ->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMillisecond);
