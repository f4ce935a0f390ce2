// Forward kinematics against hand-built chains for every rotation order (products of elementary rotation matrices
// written out independently), and the two-bone IK against reachable/unreachable targets.
#include <loco/core/rng.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <support/test_support.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace {

// Elementary rotations written out by hand (right-handed, active).
Eigen::Matrix3d rot(int axis, double a) {
    const double c = std::cos(a), s = std::sin(a);
    Eigen::Matrix3d m;
    if (axis == 0)
        m << 1, 0, 0, 0, c, -s, 0, s, c;
    else if (axis == 1)
        m << c, 0, s, 0, 1, 0, -s, 0, c;
    else
        m << c, -s, 0, s, c, 0, 0, 0, 1;
    return m;
}

loco::channel_type rot_channel(int axis) { return static_cast<loco::channel_type>(3 + axis); }

}  // namespace

TEST_CASE_TEMPLATE("FK matches hand-computed chains for all six rotation orders", Scalar, float, double) {
    loco::splitmix64 rng(loco_test::logged_seed(0xf00du, "fk"));
    const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    const double tol = std::is_same<Scalar, float>::value ? 2e-5 : 1e-12;
    for (const auto& o : orders) {
        loco::skeleton s;
        const Eigen::Vector3d off1(0.1, 0.4, -0.2), off2(0.0, -0.3, 0.05), tip(0.02, 0.0, 0.1);
        REQUIRE(s.add_joint("root", -1, Eigen::Vector3d(0.5, 0.5, 0.5),
                            {loco::channel_type::x_position, loco::channel_type::y_position,
                             loco::channel_type::z_position, rot_channel(o[0]), rot_channel(o[1]), rot_channel(o[2])})
                    .ok());
        REQUIRE(s.add_joint("a", 0, off1, {rot_channel(o[0]), rot_channel(o[1]), rot_channel(o[2])}).ok());
        REQUIRE(s.add_joint("b", 1, off2, {rot_channel(o[0]), rot_channel(o[1]), rot_channel(o[2])}).ok());
        s.set_end_site(2, tip);
        REQUIRE(s.dof_count() == 12);
        for (int trial = 0; trial < 20; ++trial) {
            std::vector<double> d(12);
            for (auto& v : d) v = rng.uniform(-3.0, 3.0);
            std::vector<Scalar> ds(d.begin(), d.end());
            // Hand computation (double): root translation replaced by the position channels.
            const Eigen::Matrix3d f = s.file_to_world();
            auto local = [&](int j) {
                const int b0 = j == 0 ? 3 : 6 + 3 * (j - 1);
                return Eigen::Matrix3d(rot(o[0], d[static_cast<std::size_t>(b0)]) *
                                       rot(o[1], d[static_cast<std::size_t>(b0 + 1)]) *
                                       rot(o[2], d[static_cast<std::size_t>(b0 + 2)]));
            };
            const Eigen::Vector3d t0 = f * Eigen::Vector3d(d[0], d[1], d[2]);
            const Eigen::Matrix3d r0 = f * local(0);
            const Eigen::Vector3d t1 = t0 + r0 * off1;
            const Eigen::Matrix3d r1 = r0 * local(1);
            const Eigen::Vector3d t2 = t1 + r1 * off2;
            const Eigen::Matrix3d r2 = r1 * local(2);
            const Eigen::Vector3d te = t2 + r2 * tip;

            std::vector<typename loco::scalar_traits<Scalar>::isometry3> w(3);
            REQUIRE(loco::forward_kinematics<Scalar>(s, loco::span<const Scalar>(ds),
                                                     loco::span<typename loco::scalar_traits<Scalar>::isometry3>(w)));
            CHECK((w[0].translation().template cast<double>() - t0).norm() < tol);
            CHECK((w[1].translation().template cast<double>() - t1).norm() < tol);
            CHECK((w[2].translation().template cast<double>() - t2).norm() < tol);
            CHECK((w[2].linear().template cast<double>() - r2).norm() < tol);
            const auto e = loco::end_site_position<Scalar>(
                s, loco::span<const typename loco::scalar_traits<Scalar>::isometry3>(w), 2);
            CHECK((e.template cast<double>() - te).norm() < tol);
        }
    }
}

TEST_CASE("FK: default file_to_world is the proper rotation (x,y,z)_file -> (z,x,y)_world") {
    loco::skeleton s;
    const Eigen::Matrix3d f = s.file_to_world();
    CHECK(f.determinant() == doctest::Approx(1.0));
    CHECK((f * Eigen::Vector3d(0, 0, 1) - Eigen::Vector3d(1, 0, 0)).norm() == 0);  // forward -> +x
    CHECK((f * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(0, 1, 0)).norm() == 0);  // left -> +y
    CHECK((f * Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d(0, 0, 1)).norm() == 0);  // up -> +z
}

TEST_CASE("FK: size mismatches are refused, skeleton errors reported") {
    loco::skeleton s;
    REQUIRE(s.add_joint("r", -1, Eigen::Vector3d::Zero(), {loco::channel_type::x_rotation}).ok());
    CHECK_FALSE(s.add_joint("r", 0, Eigen::Vector3d::Zero(), {}).ok());     // duplicate name
    CHECK_FALSE(s.add_joint("q", 5, Eigen::Vector3d::Zero(), {}).ok());     // bad parent
    CHECK_FALSE(s.add_joint("p", 0, Eigen::Vector3d::Zero(),
                            {loco::channel_type::x_rotation, loco::channel_type::x_rotation})
                    .ok());  // channel twice
    std::vector<double> d(2);
    std::vector<Eigen::Isometry3d> w(1);
    CHECK_FALSE(loco::forward_kinematics<double>(s, loco::span<const double>(d), loco::span<Eigen::Isometry3d>(w)));
    d.resize(1);
    CHECK(loco::forward_kinematics<double>(s, loco::span<const double>(d), loco::span<Eigen::Isometry3d>(w)));
    std::vector<Eigen::Isometry3d> none;
    CHECK_FALSE(loco::forward_kinematics<double>(s, loco::span<const double>(d), loco::span<Eigen::Isometry3d>(none)));
}

TEST_CASE_TEMPLATE("rotation_between: the shortest arc, against Rodrigues' formula; antiparallel gives a half turn",
                   Scalar, float, double) {
    loco::splitmix64 rng(loco_test::logged_seed(0x5eed0a7cu, "rotation_between"));
    const double tol = std::is_same<Scalar, float>::value ? 2e-6 : 1e-13;
    auto rv = [&]() {
        return Eigen::Vector3d(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
    };
    // Nearer than this to antiparallel, float's rounding of u.v (and Eigen's own threshold) make the arc arbitrary.
    const double near = std::is_same<Scalar, float>::value ? 3e-2 : 1e-3;
    for (int trial = 0; trial < 1000; ++trial) {
        Eigen::Vector3d u = rv(), v = rv();
        if (trial % 10 == 0) v = -u + near * rv();  // near-antiparallel
        if (trial % 10 == 1) v = 3.0 * u + 1e-4 * rv();  // near-parallel
        if (u.norm() < 1e-3 || v.norm() < 1e-3) continue;
        const auto q = loco::rotation_between<Scalar>(u.cast<Scalar>(), v.cast<Scalar>());
        CHECK(std::abs(static_cast<double>(q.norm()) - 1.0) < tol);
        // Reference in double: axis n = u x v / |u x v|, angle atan2(|u x v|, u.v), Rodrigues' rotation matrix.
        const Eigen::Vector3d a = u.normalized(), b = v.normalized();
        const Eigen::Vector3d cr = a.cross(b);
        // Within the documented antiparallel threshold the half-turn fallback applies (checked below).
        if (1.0 + a.dot(b) < 10.0 * static_cast<double>(Eigen::NumTraits<Scalar>::dummy_precision())) continue;
        const double angle = std::atan2(cr.norm(), a.dot(b));
        Eigen::Matrix3d ref = Eigen::Matrix3d::Identity();
        if (cr.norm() > 1e-12) {
            const Eigen::Vector3d n = cr.normalized();
            Eigen::Matrix3d k;
            k << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
            ref += std::sin(angle) * k + (1 - std::cos(angle)) * k * k;
        }
        const Eigen::Matrix3d got = q.toRotationMatrix().template cast<double>();
        const double scale = std::is_same<Scalar, float>::value ? 1.0 : 1.0 / std::max(cr.norm(), 1e-3);
        CHECK((got - ref).cwiseAbs().maxCoeff() < tol * 50 * scale);
        CHECK(((got * a) - b).norm() < tol * 50 * scale);
    }
    // Exactly antiparallel: a half turn about an axis perpendicular to u.
    for (const Eigen::Vector3d& u : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, -2), Eigen::Vector3d(1, 2, 3)}) {
        const auto q = loco::rotation_between<Scalar>(u.cast<Scalar>(), (-u).cast<Scalar>());
        const Eigen::Vector3d axis = q.vec().template cast<double>();
        CHECK(std::abs(static_cast<double>(q.w())) < tol);
        CHECK(std::abs(axis.norm() - 1.0) < tol * 10);
        CHECK(std::abs(axis.dot(u.normalized())) < tol * 10);
        CHECK(((q.toRotationMatrix().template cast<double>() * u) + u).norm() < tol * 50 * u.norm());
    }
}

TEST_CASE_TEMPLATE("two-bone IK: exact for reachable targets, nearest point otherwise", Scalar, float, double) {
    using vec3 = Eigen::Matrix<Scalar, 3, 1>;
    loco::splitmix64 rng(loco_test::logged_seed(0x1c0ffeeu, "ik"));
    const double tol = std::is_same<Scalar, float>::value ? 5e-5 : 1e-11;
    int reachable = 0, unreachable = 0;
    for (int trial = 0; trial < 500; ++trial) {
        auto rv = [&](double lo, double hi) {
            return vec3(static_cast<Scalar>(rng.uniform(lo, hi)), static_cast<Scalar>(rng.uniform(lo, hi)),
                        static_cast<Scalar>(rng.uniform(lo, hi)));
        };
        const vec3 a = rv(-1, 1);
        const vec3 b = a + rv(-0.5, 0.5);
        const vec3 c = b + rv(-0.5, 0.5);
        const vec3 target = a + rv(-1.2, 1.2);
        const vec3 pole = rv(-1, 1);
        const auto res = loco::two_bone_ik<Scalar>(a, b, c, target, pole);
        const double l1 = static_cast<double>((b - a).norm()), l2 = static_cast<double>((c - b).norm());
        const double d = static_cast<double>((target - a).norm());
        // Bone lengths kept.
        CHECK(std::abs(static_cast<double>((res.mid - a).norm()) - l1) < tol);
        CHECK(std::abs(static_cast<double>((res.end - res.mid).norm()) - l2) < tol);
        // The deltas reproduce the returned positions.
        const vec3 mid_by_delta = a + res.root_delta * (b - a);
        const vec3 end_by_delta = mid_by_delta + res.mid_delta * (res.root_delta * (c - b));
        CHECK(static_cast<double>((mid_by_delta - res.mid).norm()) < tol * 10);
        CHECK(static_cast<double>((end_by_delta - res.end).norm()) < tol * 10);
        if (d >= std::abs(l1 - l2) && d <= l1 + l2) {
            ++reachable;
            CHECK(res.reached);
            CHECK(static_cast<double>((res.end - target).norm()) < tol * 10);
            // Knee on the pole side of the target line (when the pole is not along it).
            const vec3 dir = (target - a).normalized();
            const vec3 side = pole - dir * dir.dot(pole);
            if (side.norm() > Scalar(0.1) && d < 0.98 * (l1 + l2))
                CHECK(static_cast<double>((res.mid - a).dot(side)) > 0);
        } else {
            ++unreachable;
            CHECK_FALSE(res.reached);
            // Nearest reachable point: on the ray from a to the target at the clamped distance.
            const double want = d > l1 + l2 ? l1 + l2 : std::abs(l1 - l2);
            const vec3 expect = a + (target - a).normalized() * static_cast<Scalar>(want);
            CHECK(static_cast<double>((res.end - expect).norm()) < tol * 10);
        }
    }
    CHECK(reachable > 50);
    CHECK(unreachable > 50);
}
