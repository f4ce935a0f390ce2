// Planning time of goal-directed locomotion (planning/goal.hpp): one full plan_goal call (validation, initial
// guess(es), AL-SQP solve to the default tolerances) for typical goals, at 40, 60 and 100 collocation nodes.
// Target (issue 8): under 20 ms on one core at 60 nodes. Counters: iterations = SQP iterations per plan,
// items_per_second = plans per second.
#include <loco/planning/goal.hpp>

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

namespace lp = loco::planning;

struct goal_case {
    const char* name;
    double x, y, theta;
};

// 0: side step, 1: far goal on the line of sight, 2: diagonal near goal with a turn, 3: goal behind, facing back
const goal_case k_cases[] = {
    {"side_0.6m", 0.0, 0.6, 0.0},
    {"far_6m_3m", 6.0, 3.0, 0.4636476090008061},
    {"diag_1.5m_turn", 1.5, -0.5, 0.3},
    {"behind_2m_turn_around", -2.0, 0.0, 3.14159},
};

void bm_plan_goal(benchmark::State& state) {
    const goal_case& c = k_cases[state.range(0)];
    lp::goal_plan_options o;
    o.nodes = static_cast<int>(state.range(1));
    const loco::ground_pose<double> from{0, 0, 0}, to{c.x, c.y, c.theta};
    double iterations = 0;
    long plans = 0;
    for (auto _ : state) {
        auto r = lp::plan_goal(from, to, o);
        if (!r) {
            state.SkipWithError(r.err().message.c_str());
            break;
        }
        iterations += r->report.iterations;
        ++plans;
        benchmark::DoNotOptimize(r->duration);
    }
    state.SetLabel(c.name);
    state.SetItemsProcessed(plans);
    if (plans > 0) state.counters["sqp_iterations"] = iterations / static_cast<double>(plans);
}

}  // namespace

BENCHMARK(bm_plan_goal)
    ->ArgsProduct({{0, 1, 2, 3}, {60}})
    ->Args({1, 40})
    ->Args({1, 100})
    ->Unit(benchmark::kMillisecond);
