// Foot lock cost: one controller step with controller_options::foot_lock off vs on, on the synthetic library
// (68 samples, 66 DOFs, K = 8), with an input drifting smoothly inside the hull; float and double.
// Read items_per_second as steps per second (ns per step = 1e9 / items_per_second). The target: the lock
// adds at most 50 % to a step.
#include <loco/offline/synthetic_library.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

namespace {

template <class Scalar>
struct setup {
    loco::motion_library<Scalar> lib;
    std::unique_ptr<loco::control_space<Scalar>> space;
    std::unique_ptr<loco::foot_locked_controller<Scalar>> ctrl;         // foot lock off
    std::unique_ptr<loco::foot_locked_controller<Scalar>> ctrl_locked;  // controller_options::foot_lock on
    std::unique_ptr<loco::foot_lock<Scalar>> lock;

    setup() {
        auto l = loco::offline::build_synthetic_library<Scalar>();
        if (!l) fail(l.err().to_string());
        lib = std::move(l).value();
        auto s = loco::control_space<Scalar>::build(lib);
        if (!s) fail(s.err().to_string());
        space = std::make_unique<loco::control_space<Scalar>>(std::move(s).value());
        ctrl = std::make_unique<loco::foot_locked_controller<Scalar>>(lib, *space);
        loco::controller_options<Scalar> co;
        co.foot_lock.enabled = true;
        auto c = loco::foot_locked_controller<Scalar>::create(lib, *space, co);
        if (!c) fail(c.err().to_string());
        ctrl_locked = std::make_unique<loco::foot_locked_controller<Scalar>>(std::move(c).value());
        auto f = loco::foot_lock<Scalar>::create(lib);
        if (!f) fail(f.err().to_string());
        lock = std::make_unique<loco::foot_lock<Scalar>>(std::move(f).value());
    }
    static void fail(const std::string& m) {
        std::fprintf(stderr, "bench_foot_lock: %s\n", m.c_str());
        std::exit(1);
    }
    static const setup& get() {
        static const setup s;
        return s;
    }
};

// Smooth drift through straight walks, curves and side steps (inside the synthetic library's hull).
template <class Scalar>
std::array<Scalar, 3> drift(std::size_t i) {
    const double t = static_cast<double>(i) / 60;
    return {{static_cast<Scalar>(0.9 + 0.4 * std::sin(0.31 * t)), static_cast<Scalar>(0.35 * std::sin(0.17 * t)),
             static_cast<Scalar>(0.12 * std::sin(0.23 * t))}};
}
// The step benchmarks read their inputs from this table (4096 frames, 68 s, then from the start again), as
// bench_controller does: drift() itself (three sines in double) costs ~28 ns, which would otherwise be counted as
// part of every step and lower the lock's share of it.
template <class Scalar>
const std::vector<std::array<Scalar, 3>>& drift_table() {
    static const std::vector<std::array<Scalar, 3>> t = [] {
        std::vector<std::array<Scalar, 3>> v(4096);
        for (std::size_t i = 0; i < v.size(); ++i) v[i] = drift<Scalar>(i);
        return v;
    }();
    return t;
}

template <class Scalar, bool Lock>
void bm_step(benchmark::State& state) {
    const auto& s = setup<Scalar>::get();
    const loco::foot_locked_controller<Scalar>& ctrl = Lock ? *s.ctrl_locked : *s.ctrl;
    loco::controller_context<Scalar> ctx;
    if (!ctrl.resize(ctx)) setup<Scalar>::fail("resize");
    std::vector<Scalar> ch(s.lib.dof_count(), Scalar(0));
    loco::root_transform<Scalar> root;
    const Scalar dt = Scalar(1) / Scalar(60);
    const auto& inputs = drift_table<Scalar>();
    std::size_t i = 0;
    std::size_t locked = 0;
    for (auto _ : state) {
        const auto rep = ctrl.step(ctx, dt, inputs[i++ & 4095], loco::span<Scalar>(ch), root);
        locked += rep.foot_lock.mode[0] == loco::foot_lock_mode::locked ? 1 : 0;
        benchmark::DoNotOptimize(ch.data());
        benchmark::DoNotOptimize(root);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    if (Lock) state.counters["left_locked_fraction"] = static_cast<double>(locked) / static_cast<double>(i ? i : 1);
}

// A lock-off step followed by the foot lock run by hand on a chosen path (detail::foot_lock_access; with Path automatic
// the integration that foot_lock.hpp's header describes, the same work as step/*/with_foot_lock).
template <class Scalar, loco::detail::foot_lock_path Path>
void bm_step_by_hand(benchmark::State& state) {
    const auto& s = setup<Scalar>::get();
    loco::controller_context<Scalar> ctx;
    if (!s.ctrl->resize(ctx)) setup<Scalar>::fail("resize");
    std::vector<Scalar> ch(s.lib.dof_count(), Scalar(0));
    loco::root_transform<Scalar> root;
    loco::foot_lock_state<Scalar> fls;
    const Scalar dt = Scalar(1) / Scalar(60);
    const auto& inputs = drift_table<Scalar>();
    std::size_t i = 0;
    for (auto _ : state) {
        const auto rep = s.ctrl->step(ctx, dt, inputs[i++ & 4095], loco::span<Scalar>(ch), root);
        const auto lr = loco::detail::foot_lock_access::apply_path<Path>(*s.lock, fls, rep.blend, rep.phase, dt, root, loco::span<Scalar>(ch));
        benchmark::DoNotOptimize(lr);
        benchmark::DoNotOptimize(ch.data());
        benchmark::DoNotOptimize(root);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// The foot lock alone: apply() on a recorded sequence of 600 controller frames (blend, phase, root, pose), the pose
// row restored before each call (a 66-scalar copy, included in the figure). Path: automatic is apply() (both legs
// side by side where both are active), per_leg the fast path one leg after the other.
template <class Scalar, loco::detail::foot_lock_path Path>
void bm_apply_only(benchmark::State& state) {
    const auto& s = setup<Scalar>::get();
    loco::controller_context<Scalar> ctx;
    if (!s.ctrl->resize(ctx)) setup<Scalar>::fail("resize");
    const std::size_t frames = 600, dofs = s.lib.dof_count();
    std::vector<Scalar> rows(frames * dofs, Scalar(0));
    std::vector<loco::blend_weights<Scalar>> blends(frames);
    std::vector<Scalar> phases(frames);
    std::vector<loco::root_transform<Scalar>> roots(frames);
    const Scalar dt = Scalar(1) / Scalar(60);
    for (std::size_t f = 0; f < frames; ++f) {
        const auto rep = s.ctrl->step(ctx, dt, drift<Scalar>(f), loco::span<Scalar>(rows.data() + f * dofs, dofs), roots[f]);
        blends[f] = rep.blend;
        phases[f] = rep.phase;
    }
    loco::foot_lock_state<Scalar> fls;
    std::vector<Scalar> ch(dofs);
    std::size_t f = 0, active = 0;
    for (auto _ : state) {
        std::copy(rows.begin() + static_cast<std::ptrdiff_t>(f * dofs), rows.begin() + static_cast<std::ptrdiff_t>((f + 1) * dofs), ch.begin());
        const auto lr = loco::detail::foot_lock_access::apply_path<Path>(*s.lock, fls, blends[f], phases[f], dt, roots[f], loco::span<Scalar>(ch));
        active += (lr.mode[0] != loco::foot_lock_mode::free ? 1 : 0) + (lr.mode[1] != loco::foot_lock_mode::free ? 1 : 0);
        benchmark::DoNotOptimize(ch.data());
        benchmark::ClobberMemory();
        if (++f == frames) {
            f = 0;
            fls.reset();
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.counters["active_legs_per_step"] =
        static_cast<double>(active) / static_cast<double>(state.iterations() ? state.iterations() : 1);
}

}  // namespace

BENCHMARK_TEMPLATE(bm_step, float, false)->Name("step/float/plain");
BENCHMARK_TEMPLATE(bm_step, float, true)->Name("step/float/with_foot_lock");
BENCHMARK_TEMPLATE(bm_step, double, false)->Name("step/double/plain");
BENCHMARK_TEMPLATE(bm_step, double, true)->Name("step/double/with_foot_lock");
BENCHMARK_TEMPLATE(bm_step_by_hand, float, loco::detail::foot_lock_path::automatic)->Name("step/float/lock_by_hand");
BENCHMARK_TEMPLATE(bm_step_by_hand, float, loco::detail::foot_lock_path::per_leg)->Name("step/float/lock_by_hand/per_leg");
BENCHMARK_TEMPLATE(bm_step_by_hand, double, loco::detail::foot_lock_path::automatic)->Name("step/double/lock_by_hand");
BENCHMARK_TEMPLATE(bm_step_by_hand, double, loco::detail::foot_lock_path::per_leg)->Name("step/double/lock_by_hand/per_leg");
BENCHMARK_TEMPLATE(bm_apply_only, float, loco::detail::foot_lock_path::automatic)->Name("foot_lock_only/float");
BENCHMARK_TEMPLATE(bm_apply_only, double, loco::detail::foot_lock_path::automatic)->Name("foot_lock_only/double");
BENCHMARK_TEMPLATE(bm_apply_only, float, loco::detail::foot_lock_path::per_leg)->Name("foot_lock_only/float/per_leg");
BENCHMARK_TEMPLATE(bm_apply_only, double, loco::detail::foot_lock_path::per_leg)->Name("foot_lock_only/double/per_leg");
