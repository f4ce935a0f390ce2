#include <loco/runtime/crowd.hpp>

#include "runtime/controller_fixture.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

// The crowd object is read for every agent by every part: it fills whole cache lines of its own, so that a crowd on
// the stack of a thread that steps a part shares no line with that thread's locals (crowd.hpp "Layout").
static_assert(alignof(loco::crowd<float>) >= 64 && sizeof(loco::crowd<float>) % 64 == 0, "crowd: whole cache lines");
static_assert(alignof(loco::crowd<double>) >= 64 && sizeof(loco::crowd<double>) % 64 == 0, "crowd: whole cache lines");

TEST_CASE("crowd: agents equal individual controllers; split ranges on two threads give the same bits") {
    loco_test::analytic_options o;
    o.joint_channels = 20;
    o.harmonics = 8;
    o.seed = loco_test::logged_seed(71, "crowd");
    loco_test::walker_fixture<float> w(o);
    const std::size_t n = 64;
    loco::crowd<float> one(*w.ctrl), two(*w.ctrl);
    REQUIRE(one.resize(n));
    REQUIRE(two.resize(n));
    std::vector<loco::controller_context<float>> solo(n);
    for (auto& c : solo) REQUIRE(w.ctrl->resize(c));
    std::vector<std::array<float, 3>> in(n);
    std::vector<float> row(w.lib.dof_count());
    loco::root_transform<float> root;
    for (int f = 0; f < 200; ++f) {
        for (std::size_t i = 0; i < n; ++i)
            in[i] = {{0.6f + 0.01f * static_cast<float>(i), 0.5f * std::sin(0.01f * static_cast<float>(f + static_cast<int>(i))), 0.1f}};
        one.step(1.0f / 60, loco::span<const std::array<float, 3>>(in));
        std::thread t1([&] { two.step(0, n / 2, 1.0f / 60, loco::span<const std::array<float, 3>>(in)); });
        std::thread t2([&] { two.step(n / 2, n, 1.0f / 60, loco::span<const std::array<float, 3>>(in)); });
        t1.join();
        t2.join();
        for (std::size_t i = 0; i < n; i += 9) {
            w.ctrl->step(solo[i], 1.0f / 60, in[i], loco::span<float>(row), root);
            REQUIRE(std::memcmp(row.data(), one.pose(i).data(), row.size() * sizeof(float)) == 0);
            REQUIRE(root.position == one.root(i).position);
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        REQUIRE(std::memcmp(one.pose(i).data(), two.pose(i).data(), one.dof_count() * sizeof(float)) == 0);
        REQUIRE(one.root(i).position == two.root(i).position);
    }
}

TEST_CASE("crowd: pose_interval skips joint channels but keeps the root exact") {
    loco_test::analytic_options o;
    o.joint_channels = 12;
    o.harmonics = 4;
    loco_test::walker_fixture<double> w(o);
    loco::crowd<double> full(*w.ctrl), lod(*w.ctrl);
    REQUIRE(full.resize(10));
    REQUIRE(lod.resize(10));
    lod.set_pose_interval(4);
    std::vector<std::array<double, 3>> in(10, {{1.0, 0.3, 0.05}});
    for (int f = 0; f < 100; ++f) {
        full.step(1.0 / 60, loco::span<const std::array<double, 3>>(in));
        lod.step(1.0 / 60, loco::span<const std::array<double, 3>>(in));
        for (std::size_t i = 0; i < 10; ++i) {
            REQUIRE(full.root(i).position == lod.root(i).position);
            REQUIRE(full.context(i).phase() == lod.context(i).phase());
        }
    }
    // Fixed policy crowd.
    loco::controller<double, loco::fixed_skeleton<18>> fc(w.lib, *w.space);
    loco::crowd<double, loco::fixed_skeleton<18>> fixed(fc);
    REQUIRE(fixed.resize(10));
    fixed.step(1.0 / 60, loco::span<const std::array<double, 3>>(in));
    full.step(1.0 / 60, loco::span<const std::array<double, 3>>(in));
    (void)fixed.pose(3);
}

namespace {

// Bit-for-bit comparison of two crowds' observable state: pose rows, roots, status, phase and cell of every agent.
bool crowd_bits_equal(const loco::crowd<float>& a, const loco::crowd<float>& b) {
    if (a.size() != b.size() || a.dof_count() != b.dof_count()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::memcmp(a.pose(i).data(), b.pose(i).data(), a.dof_count() * sizeof(float)) != 0) return false;
        if (std::memcmp(a.root(i).position.data(), b.root(i).position.data(), 3 * sizeof(float)) != 0) return false;
        if (std::memcmp(a.root(i).rotation.coeffs().data(), b.root(i).rotation.coeffs().data(), 4 * sizeof(float)) != 0)
            return false;
        if (a.status(i) != b.status(i) || a.context(i).cell() != b.context(i).cell()) return false;
        const float pa = a.context(i).phase(), pb = b.context(i).phase();
        if (std::memcmp(&pa, &pb, sizeof(float)) != 0) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("crowd: partition covers the agents once, in balanced granules, whatever the part count") {
    for (std::size_t n : {0u, 1u, 15u, 16u, 17u, 100u, 101u, 10000u}) {
        for (std::size_t parts : {1u, 2u, 3u, 7u, 64u}) {
            std::size_t next = 0, smallest = n, largest = 0;
            for (std::size_t p = 0; p < parts; ++p) {
                const loco::agent_range r = loco::partition(n, p, parts);
                REQUIRE(r.first == next);  // contiguous, in order, no gap, no overlap
                REQUIRE(r.last >= r.first);
                REQUIRE((r.first % 16 == 0 || r.first == n));
                next = r.last;
                smallest = std::min(smallest, r.size());
                largest = std::max(largest, r.size());
            }
            REQUIRE(next == n);
            REQUIRE(largest - smallest <= 16);
            REQUIRE(loco::partition(n, parts, parts).size() == 0);  // parts beyond the last are empty
        }
    }
    REQUIRE(loco::partition(40, 0, 0).last == 40);  // 0 parts = 1 part
}

TEST_CASE("crowd: poses, roots and phases are bit for bit the same on 1, 2 and 3 threads") {
    loco_test::analytic_options o;
    o.joint_channels = 24;
    o.harmonics = 8;
    o.seed = loco_test::logged_seed(72, "crowd threads");
    loco_test::walker_fixture<float> w(o);
    const std::size_t n = 101;  // not a multiple of the 16-agent granule: the last part is short
    for (unsigned interval : {1u, 3u}) {
        CAPTURE(interval);
        std::vector<loco::crowd<float>> crowds(3, loco::crowd<float>(*w.ctrl));
        for (auto& c : crowds) {
            REQUIRE(c.resize(n));
            c.set_pose_interval(interval);
        }
        std::vector<std::array<float, 3>> in(n);
        for (int f = 0; f < 150; ++f) {
            for (std::size_t i = 0; i < n; ++i) {
                const float a = 0.37f * static_cast<float>(i), t = static_cast<float>(f) / 60.0f;
                // sweeps across and out of the hull (clamped agents included)
                in[i] = {{0.9f + 0.8f * std::sin(0.9f * t + a), 0.7f * std::sin(0.5f * t + 2 * a), 0.3f * std::sin(1.1f * t + a)}};
            }
            const loco::span<const std::array<float, 3>> inputs(in);
            for (std::size_t k = 0; k < 3; ++k) {
                loco::crowd<float>& c = crowds[k];
                const std::size_t threads = k + 1;
                std::vector<std::thread> pool;
                // parts started in reverse order: the result may not depend on the order either
                for (std::size_t p = threads; p-- > 1;)
                    pool.emplace_back([&c, p, threads, inputs] { c.step(c.partition(p, threads), 1.0f / 60, inputs); });
                c.step(c.partition(0, threads), 1.0f / 60, inputs);
                for (auto& t : pool) t.join();
            }
        }
        REQUIRE(crowd_bits_equal(crowds[0], crowds[1]));
        REQUIRE(crowd_bits_equal(crowds[0], crowds[2]));
        // the agents did different things (the comparison is not between idle crowds)
        std::size_t clamped = 0;
        for (std::size_t i = 0; i < n; ++i) clamped += crowds[0].status(i) == loco::locate_status::clamped;
        REQUIRE(crowds[0].root(0).position != crowds[0].root(1).position);
        MESSAGE("crowd threads: " << clamped << " of " << n << " agents clamped in the last frame");
    }
}
