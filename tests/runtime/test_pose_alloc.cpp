// Zero allocation in the engine pose API (runtime/pose.hpp): a counting global operator new and
// EIGEN_RUNTIME_NO_MALLOC over 5 000 steps, each followed by the local transforms in both spaces, both palettes and
// the root displacement, in float and double.
#define EIGEN_RUNTIME_NO_MALLOC
#include <loco/runtime/controller.hpp>
#include <loco/runtime/pose.hpp>

#include "runtime/controller_fixture.hpp"
#include "support/test_support.hpp"

#include <vector>

#include "support/alloc_counter.hpp"  // counting global operator new (this file is its own executable)

namespace {

template <class Scalar>
long pose_api_allocations() {
    loco_test::analytic_options o;
    o.joint_channels = 54;
    loco_test::walker_fixture<Scalar> w(o);
    auto made = loco::pose_output<Scalar>::create(w.lib);
    REQUIRE_MESSAGE(made.ok(), made.err().to_string());
    const loco::pose_output<Scalar>& po = *made;
    const std::size_t n = po.joint_count();
    REQUIRE(n == 19);  // the 6-channel root and 18 joints of 3 rotations
    std::vector<loco::local_transform<Scalar>> local(n);
    std::vector<Eigen::Matrix<Scalar, 4, 4>> m4(n);
    std::vector<Eigen::Matrix<Scalar, 3, 4>> m34(n);
    Scalar forward = 0, checksum = 0;
    const long before = loco_test::allocation_count();
    Eigen::internal::set_is_malloc_allowed(false);
    for (int f = 0; f < 5000; ++f) {
        const std::array<Scalar, 3> in{{Scalar(1), Scalar(f % 600 < 300 ? 0.3 : -0.3), Scalar(0)}};
        const loco::ground_pose<Scalar> g0 = w.ctx.ground();
        w.step(Scalar(1) / Scalar(60), in);
        forward += loco::root_displacement_between(g0, w.ctx.ground()).forward;
        for (loco::pose_space s : {loco::pose_space::world, loco::pose_space::ground}) {
            const bool ok = po.local_transforms(loco::span<const Scalar>(w.channels), w.root, w.ctx.ground(), s,
                                                loco::span<loco::local_transform<Scalar>>(local)) &&
                            po.model_palette(loco::span<const loco::local_transform<Scalar>>(local),
                                             loco::span<Eigen::Matrix<Scalar, 4, 4>>(m4)) &&
                            po.model_palette(loco::span<const loco::local_transform<Scalar>>(local),
                                             loco::span<Eigen::Matrix<Scalar, 3, 4>>(m34));
            if (!ok) checksum += Scalar(1000);  // REQUIRE may allocate: counted after the loop
            checksum += m4[n - 1](0, 3) - m34[n - 1](0, 3);
        }
    }
    Eigen::internal::set_is_malloc_allowed(true);
    const long count = loco_test::allocation_count() - before;
    CHECK(std::abs(checksum) < Scalar(1e-3));  // every call succeeded and both palettes agree
    CHECK(forward > Scalar(50));               // 83 s at about 1 m/s: the walker moved
    return count;
}

}  // namespace

TEST_CASE("pose API: 5 000 steps of local transforms, palettes and displacements allocate nothing") {
    CHECK(pose_api_allocations<float>() == 0);
    CHECK(pose_api_allocations<double>() == 0);
    // The counter works: an allocation is seen.
    const long before = loco_test::allocation_count();
    std::vector<int> probe(17, 3);
    CHECK(loco_test::allocation_count() == before + 1);
    CHECK(probe[16] == 3);
}
