// runtime/foot_lock.hpp on the per-frame path: foot_lock::apply() and a controller with options.foot_lock allocate
// nothing, checked with a counting global operator new (this file is its own executable).
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include "support/quality_fixture.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include "support/alloc_counter.hpp"  // counting global operator new (this file is its own executable)

namespace {

using loco_test::quality_fixture;

// 2000 float steps of a slowly varying walk with a gentle curve; `step(frame, v)` runs one frame and returns whether
// the left foot is locked. Checks that no frame allocates and that the lock was really exercised.
template <class Step>
void check_no_allocation(Step step) {
    const long before = loco_test::allocation_count();
    std::size_t locked = 0;
    for (int f = 0; f < 2000; ++f) locked += step(f, 0.8f + 0.5f * std::sin(0.003f * static_cast<float>(f))) ? 1 : 0;
    CHECK(loco_test::allocation_count() == before);
    CHECK(locked > 500);
}

TEST_CASE("foot lock: apply() allocates nothing") {
    quality_fixture<float> fx;
    loco::controller_context<float> ctx;
    REQUIRE(fx.ctrl->resize(ctx));
    loco::foot_lock_state<float> fls;
    std::vector<float> ch(fx.lib.dof_count(), 0.f);
    loco::root_transform<float> root;
    check_no_allocation([&](int, float v) {
        const auto rep = fx.ctrl->step(ctx, 1.f / 60, {{v, 0.2f, 0.f}}, loco::span<float>(ch), root);
        return fx.lock->apply(fls, rep.blend, rep.phase, 1.f / 60, root, loco::span<float>(ch)).mode[0] ==
               loco::foot_lock_mode::locked;
    });
}

TEST_CASE("foot lock: a controller with options.foot_lock steps without allocating") {
    quality_fixture<float> fx;
    loco::controller_options<float> co;
    co.foot_lock.enabled = true;
    auto on = loco::foot_locked_controller<float>::create(fx.lib, *fx.space, co);
    REQUIRE_MESSAGE(on.ok(), on.err().to_string());
    loco::controller_context<float> ctx;
    REQUIRE(on->resize(ctx));
    std::vector<float> ch(fx.lib.dof_count(), 0.f);
    loco::root_transform<float> root;
    check_no_allocation([&](int f, float v) {
        if (f == 1000) ctx.reset();
        return on->step(ctx, 1.f / 60, {{v, 0.2f, 0.f}}, loco::span<float>(ch), root).foot_lock.mode[0] ==
               loco::foot_lock_mode::locked;
    });
}

}  // namespace
