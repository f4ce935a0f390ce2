// Zero allocation on the per-frame path: a counting global operator new and EIGEN_RUNTIME_NO_MALLOC (Eigen asserts on
// any heap use while malloc is disallowed) over 10 000 steps, for the dynamic and the fixed skeleton policies.
#define EIGEN_RUNTIME_NO_MALLOC
#include <loco/runtime/controller.hpp>

#include "runtime/controller_fixture.hpp"
#include "support/test_support.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "support/alloc_counter.hpp"  // counting global operator new (this file is its own executable)

template <class Fixture>
long steps_allocations(Fixture& w) {
    loco::splitmix64 rng(loco_test::logged_seed(51, "alloc"));
    using Scalar = typename std::decay_t<decltype(w.channels)>::value_type;
    std::array<Scalar, 3> in{{Scalar(1), Scalar(0), Scalar(0)}};
    const double nan = std::nan("");
    const long before = loco_test::allocation_count();
    Eigen::internal::set_is_malloc_allowed(false);
    for (int f = 0; f < 10000; ++f) {
        if (f % 50 == 0)  // jumps, out-of-hull inputs and non-finite inputs included
            in = {{static_cast<Scalar>(rng.uniform(0.0, 2.5)), static_cast<Scalar>(rng.uniform(-1.2, 1.2)),
                   static_cast<Scalar>(f % 1000 == 0 ? nan : rng.uniform(-0.4, 0.4))}};
        w.step(Scalar(1) / Scalar(60), in);
    }
    Eigen::internal::set_is_malloc_allowed(true);
    return loco_test::allocation_count() - before;
}

TEST_CASE("controller: 10 000 steps allocate nothing (counting operator new + EIGEN_RUNTIME_NO_MALLOC)") {
    loco_test::analytic_options o;
    o.joint_channels = 54;
    o.harmonics = 8;
    o.with_trend = true;
    {
        loco_test::walker_fixture<float> w(o);
        CHECK(steps_allocations(w) == 0);
    }
    {
        loco_test::walker_fixture<double> w(o);
        CHECK(steps_allocations(w) == 0);
    }
    {
        loco_test::walker_fixture<float, loco::fixed_skeleton<60>> w(o);
        CHECK(steps_allocations(w) == 0);
    }
    {  // Keytime registration: the blended warp and the registered trend advance allocate nothing either.
        loco_test::analytic_options ow = o;
        ow.with_warp = true;
        loco_test::walker_fixture<float> w(ow);
        REQUIRE(w.lib.registered());
        CHECK(steps_allocations(w) == 0);
    }
    // The counter works: an allocation is seen.
    const long before = loco_test::allocation_count();
    std::vector<int> probe(17, 3);
    CHECK(loco_test::allocation_count() == before + 1);
    CHECK(probe[16] == 3);
}
