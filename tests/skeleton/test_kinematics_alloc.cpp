// The runtime paths of this part allocate nothing: forward kinematics, end-site positions, two-bone IK and the
// Fourier evaluation (value, derivative, basis), checked with a counting global operator new.
#include <loco/core/rng.hpp>
#include <loco/signal/fourier_series.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>

#include <support/test_support.hpp>

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include "support/alloc_counter.hpp"  // counting global operator new (this file is its own executable)

TEST_CASE_TEMPLATE("FK, IK and Fourier evaluation allocate nothing", Scalar, float, double) {
    using iso = typename loco::scalar_traits<Scalar>::isometry3;
    using vec3 = Eigen::Matrix<Scalar, 3, 1>;
    loco::skeleton s;
    using c = loco::channel_type;
    REQUIRE(s.add_joint("Hips", -1, Eigen::Vector3d::Zero(),
                        {c::x_position, c::y_position, c::z_position, c::z_rotation, c::y_rotation, c::x_rotation})
                .ok());
    for (int j = 1; j < 31; ++j)
        REQUIRE(s.add_joint("j" + std::to_string(j), j - 1, Eigen::Vector3d(0, -0.1, 0.01),
                            {c::z_rotation, c::x_rotation, c::y_rotation})
                    .ok());
    s.set_end_site(30, Eigen::Vector3d(0, 0, 0.1));
    loco::splitmix64 rng(loco_test::logged_seed(11, "alloc"));
    std::vector<Scalar> dofs(static_cast<std::size_t>(s.dof_count()));
    std::vector<iso> world(static_cast<std::size_t>(s.joint_count()));
    loco::fourier_series<Scalar> fs(static_cast<std::size_t>(s.dof_count()), 8);
    for (auto& v : fs.coefficients()) v = static_cast<Scalar>(rng.uniform(-1.0, 1.0));
    std::vector<Scalar> out(static_cast<std::size_t>(s.dof_count())), basis(17);
    Scalar checksum = 0;

    const long before = loco_test::allocation_count();
    for (int f = 0; f < 1000; ++f) {
        const Scalar phase = static_cast<Scalar>(f) / Scalar(97);
        fs.evaluate(phase, loco::span<Scalar>(out));
        fs.evaluate_time_derivative(phase, Scalar(1.1), loco::span<Scalar>(dofs));
        loco::fourier_basis<Scalar>(phase, 8, loco::span<Scalar>(basis));
        for (std::size_t d = 0; d < dofs.size(); ++d) dofs[d] = out[d];
        const bool ok = loco::forward_kinematics<Scalar>(s, loco::span<const Scalar>(dofs), loco::span<iso>(world));
        CHECK(ok);
        const vec3 tip = loco::end_site_position<Scalar>(s, loco::span<const iso>(world), 30);
        const auto ik = loco::two_bone_ik<Scalar>(world[1].translation(), world[2].translation(),
                                                  world[3].translation(), tip, vec3(1, 0, 0));
        checksum += tip.x() + ik.end.x() + basis[3];
    }
    const long after = loco_test::allocation_count();
    CHECK(after == before);
    CHECK(std::isfinite(static_cast<double>(checksum)));
}
