#include <loco/offline/synthetic_library.hpp>
#include <loco/planning/feasibility.hpp>
#include <loco/planning/path.hpp>

#include "runtime/controller_fixture.hpp"
#include "support/test_support.hpp"

#include <cmath>

namespace {

namespace lpf = loco::planning;

// Brute-force interval of the line {speed axis = s, axis `free` varies, the other = 0} inside the hull: the control
// space's own point location (status inside), on a grid of `n` steps over [-lim, lim]. Returns the grid step.
double scan_interval(const loco::control_space<double>& cs, double s, std::size_t free, double lim, int n, lpf::interval& out) {
    const double step = 2 * lim / n;
    out = {};
    int hint = -1;
    for (int i = -n / 2; i <= n / 2; ++i) {
        const double x = step * i;  // exactly 0 at i = 0
        std::array<double, 3> p{{s, 0, 0}};
        p[free] = x;
        const auto q = cs.query(p, hint);
        hint = q.cell;
        if (q.status == loco::locate_status::inside) out.add(x);
    }
    return step;
}

// A walker that turns (omega -omega_max, 0, omega_max rad/s at 0.6, 1.0 and 1.4 m/s) and never steps sideways: a
// 2-D hull; 3 joint channels, 1 harmonic.
loco_test::analytic_options turning_walker(double omega_max) {
    loco_test::analytic_options o;
    o.joint_channels = 3;
    o.harmonics = 1;
    for (double v : {0.6, 1.0, 1.4})
        for (double om : {-omega_max, 0.0, omega_max}) o.points.push_back({v, om, 0.0});
    return o;
}

// The slice's intervals against the scan, at many speeds across (and beyond) the hull's speed range.
void check_against_scan(const loco::control_space<double>& cs, const char* what) {
    const lpf::hull_edges h(cs);
    const lpf::feasibility_table table(cs, 48);
    const lpf::interval range = h.speed_range();
    REQUIRE(!range.empty());
    int compared = 0;
    for (int k = -2; k <= 42; ++k) {
        const double s = range.lo + (range.hi - range.lo) * (k + 0.37) / 40.0;  // off the sample speeds
        const lpf::hull_slice_result sl = h.slice(s);
        for (std::size_t axis : {std::size_t(1), std::size_t(2)}) {
            lpf::interval scan;
            const double step = scan_interval(cs, s, axis, 3.0, 3000, scan);
            const lpf::interval exact = axis == 1 ? sl.turn : sl.lateral;
            CAPTURE(what);
            CAPTURE(s);
            CAPTURE(axis);
            CHECK(scan.empty() == exact.empty());
            if (scan.empty() || exact.empty()) continue;
            ++compared;
            CHECK(std::abs(scan.lo - exact.lo) <= step + 1e-9);
            CHECK(std::abs(scan.hi - exact.hi) <= step + 1e-9);
            // The table interpolates between exact slices: inside the true interval (conservative).
            const lpf::interval tab = axis == 1 ? table.turn(s) : table.lateral(s);
            if (!tab.empty()) {
                CHECK(tab.lo >= exact.lo - 1e-9);
                CHECK(tab.hi <= exact.hi + 1e-9);
            }
        }
        // The extents bound both lines.
        if (!sl.turn.empty()) CHECK(sl.omega_extent.lo <= sl.turn.lo + 1e-12);
        if (!sl.lateral.empty()) CHECK(sl.lateral_extent.hi >= sl.lateral.hi - 1e-12);
    }
    MESSAGE(what << ": " << compared << " intervals compared with the scan, " << h.edge_count() << " hull edges");
    CHECK(compared > 40);
    // Exact at the table's speeds.
    for (std::size_t i = 0; i < table.size(); i += 7) {
        const auto sl = h.slice(table.speed_at(i));
        const auto t = table.turn(table.speed_at(i));
        if (sl.turn.empty()) continue;
        CHECK(t.lo == doctest::Approx(sl.turn.lo).epsilon(1e-9));
        CHECK(t.hi == doctest::Approx(sl.turn.hi).epsilon(1e-9));
    }
}

}  // namespace

TEST_CASE("feasibility: the turn and lateral intervals of the hull match a brute-force scan (3-D, random points)") {
    loco_test::analytic_options o;
    o.joint_channels = 3;
    o.harmonics = 1;
    loco::splitmix64 rng(loco_test::logged_seed(2113, "feasibility points"));
    for (int i = 0; i < 40; ++i)
        o.points.push_back({rng.uniform(0.2, 1.6), rng.uniform(-1.2, 1.0), rng.uniform(-0.5, 0.6)});
    loco_test::walker_fixture<double> w(o);
    REQUIRE(w.space->dimension() == 3);
    check_against_scan(*w.space, "random 3-D");
}

TEST_CASE("feasibility: a library without lateral samples (2-D hull) has a lateral interval of one point") {
    loco_test::analytic_options o;
    o.joint_channels = 3;
    o.harmonics = 1;
    loco::splitmix64 rng(loco_test::logged_seed(2114, "feasibility 2-D points"));
    for (int i = 0; i < 20; ++i) o.points.push_back({rng.uniform(0.7, 1.7), rng.uniform(-0.8, 0.8), 0.0});
    loco_test::walker_fixture<double> w(o);
    REQUIRE(w.space->dimension() == 2);
    check_against_scan(*w.space, "random 2-D");
    const lpf::feasibility_table t(*w.space);
    const double mid = 0.5 * (t.speed_range().lo + t.speed_range().hi);
    CHECK(t.lateral(mid).width() == doctest::Approx(0.0));
    CHECK(t.turn(mid).width() > 0.1);
    CHECK(t.turn(0.5).empty());  // below the slowest sample
}

TEST_CASE("feasibility: the synthetic library's slices match the scan; speed_for_curvature is the largest feasible speed") {
    auto lib = loco::offline::build_synthetic_library<double>();
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    auto cs = loco::control_space<double>::build(lib.value());
    REQUIRE(cs.ok());
    check_against_scan(cs.value(), "synthetic");
    const lpf::feasibility_table t(cs.value());
    for (double kappa : {-3.0, -1.2, 0.8, 2.5}) {
        const double v = t.speed_for_curvature(kappa, 1.4, 0.1);
        CAPTURE(kappa);
        REQUIRE(v > 0);
        const lpf::interval w = t.turn(v);
        CHECK(kappa * v >= 0.9 * w.lo - 1e-9);
        CHECK(kappa * v <= 0.9 * w.hi + 1e-9);
        if (v < 1.4 - 1e-6) {
            const lpf::interval w2 = t.turn(v + 1e-3);
            CHECK(!(kappa * (v + 1e-3) >= 0.9 * w2.lo && kappa * (v + 1e-3) <= 0.9 * w2.hi));
        }
    }
    // The tightest right turn: its curvature is feasible at its speed, and no table speed does better.
    const auto best = t.max_curvature(-1, 2.0, 0.0);
    REQUIRE(best.second > 0);
    for (std::size_t i = 0; i < t.size(); ++i) {
        const double s = t.speed_at(i);
        if (s > 1e-6 && !t.turn(s).empty()) CHECK(-t.turn(s).lo / s <= best.first + 1e-12);
    }
}

TEST_CASE("feasible_segments: detours end where the lateral move ends; widened arcs keep the corner") {
    const double pi = 3.14159265358979323846;
    // A library that turns (|omega| <= 0.6) but has no lateral samples.
    loco_test::walker_fixture<double> w(turning_walker(0.6));
    const lpf::feasibility_table t(*w.space);
    auto end_of = [](const std::vector<lpf::segment>& s) {
        auto c = lpf::segments_to_commands(s);
        REQUIRE(c.ok());
        return lpf::reference_trajectory(c.value(), {0, 0, 0}, 0.002).pose.back();
    };
    {
        const std::vector<lpf::segment> in{lpf::segment::straight(1.0, 1.2), lpf::segment::diagonal(2.0, 0.9, 1.1),
                                           lpf::segment::straight(6.0, 1.2)};
        lpf::feasible_path_report rep;
        const auto out = lpf::feasible_segments(in, t, {}, &rep);
        REQUIRE(rep.changes.size() == 1);
        MESSAGE(rep.changes[0]);
        for (const auto& s : out) CHECK(s.kind != lpf::segment_kind::diagonal);
        const auto a = end_of(in), b = end_of(out);
        CHECK(b.x == doctest::Approx(a.x).epsilon(1e-6));
        CHECK(b.y == doctest::Approx(a.y).epsilon(1e-6));
        CHECK(b.theta == doctest::Approx(a.theta).epsilon(1e-9));
        // Every arc of the detour is feasible with the margin.
        for (const auto& s : out)
            if (s.kind == lpf::segment_kind::arc) {
                const double om = s.speed / s.radius;
                CHECK(om <= 0.85 * t.turn(s.speed).hi + 1e-9);
            }
    }
    {
        // A right turn of radius 1 m at 0.9 m/s needs omega = -0.9: the library makes -0.6 at best, so it is widened.
        const std::vector<lpf::segment> in{lpf::segment::straight(5.4, 1.1), lpf::segment::arc(1.0, -pi / 2, 0.9),
                                           lpf::segment::stop(3.0), lpf::segment::straight(5.0, 1.1)};
        lpf::feasible_path_report rep;
        const auto out = lpf::feasible_segments(in, t, {}, &rep);
        REQUIRE(rep.changes.size() == 1);
        MESSAGE(rep.changes[0]);
        REQUIRE(out.size() == 4);
        CHECK(out[1].radius > 1.0);
        CHECK(out[1].speed / out[1].radius <= 0.85 * -t.turn(out[1].speed).lo + 1e-9);
        const auto a = end_of(in), b = end_of(out);
        CHECK(b.x == doctest::Approx(a.x).epsilon(1e-6));
        CHECK(b.y == doctest::Approx(a.y).epsilon(1e-6));
        // The corner (entry line x = 0 meets exit line y = 6.4) is where it was: the arc is tangent to both lines.
        CHECK(out[0].distance + out[1].radius == doctest::Approx(6.4));
    }
    {
        // A turn the library makes slower: radius 2.5 m at 1.4 m/s (omega 0.56 > 0.85 x the bound there).
        const std::vector<lpf::segment> in{lpf::segment::arc(2.5, pi / 2, 1.4)};
        const auto out = lpf::feasible_segments(in, t);
        REQUIRE(out.size() == 1);
        CHECK(out[0].radius == 2.5);
        CHECK(out[0].speed < 1.4);
        CHECK(out[0].speed / 2.5 <= 0.85 * t.turn(out[0].speed).hi + 1e-9);
    }
}

TEST_CASE("path_follower with feasibility: a walker that cannot step sideways reaches a lateral offset by turning") {
    // Turns up to 0.8 rad/s at 0.6 to 1.4 m/s, no lateral samples (a 2-D hull).
    loco_test::walker_fixture<double> w(turning_walker(0.8));
    const lpf::feasibility_table t(*w.space);
    auto c = lpf::segments_to_commands({lpf::segment::straight(12.0, 1.0)});
    REQUIRE(c.ok());
    const auto ref = lpf::reference_trajectory(c.value(), {0, 0, 0});
    for (bool aware : {false, true}) {
        lpf::follower_options fo;
        if (aware) fo.feasibility = &t;
        lpf::path_follower f(ref, &c.value(), fo);
        loco::ground_pose<double> g{0, -0.5, 0};  // 0.5 m right of the path
        double offset_after_6s = 0, worst_turn = 0;
        for (int i = 0; i < 60 * 10; ++i) {
            const lpf::command k = f.command_for(g, 1.0 / 60);
            // The walker makes what the hull makes: no lateral speed.
            g = loco::integrate_ground(g, lpf::forward_speed(k), k.omega, 0.0, 1.0 / 60);
            worst_turn = std::max(worst_turn, std::abs(k.omega));
            if (i == 60 * 6) offset_after_6s = std::abs(g.y);
        }
        MESSAGE(std::string(aware ? "with" : "without") << " feasibility: offset after 6 s " << offset_after_6s << " m, largest |omega| " << worst_turn);
        if (aware) {
            CHECK(offset_after_6s < 0.05);
            CHECK(worst_turn <= 0.9 * 0.8 + 0.6 + 1e-9);
        } else {
            CHECK(offset_after_6s > 0.4);  // the lateral correction alone never gets there
        }
    }
}

TEST_CASE("path_follower with feasibility: a stop in a library that cannot stand walks on straight at a feasible speed") {
    // Slowest samples (0.6 m/s) only turn left; straight walking from 0.8 m/s up. A 0 command would be clamped onto a
    // left turn.
    loco_test::analytic_options o;
    o.joint_channels = 3;
    o.harmonics = 1;
    o.points = {{0.6, 0.4, 0.0}, {0.6, 0.8, 0.0}, {1.0, -0.6, 0.0}, {1.0, 0.6, 0.0}, {1.4, -0.6, 0.0}, {1.4, 0.6, 0.0}};
    loco_test::walker_fixture<double> w(o);
    const lpf::feasibility_table t(*w.space);
    auto c = lpf::segments_to_commands({lpf::segment::stop(5.0)});
    REQUIRE(c.ok());
    const auto ref = lpf::reference_trajectory(c.value(), {0, 0, 0});
    lpf::follower_options fo;
    fo.feasibility = &t;
    lpf::path_follower f(ref, &c.value(), fo);
    const lpf::command k = f.command_for({0, 0, 0}, 1.0 / 60);
    MESSAGE("stop -> v " << k.v << " omega " << k.omega);
    CHECK(k.v >= t.speed_range().lo);
    CHECK(k.omega == 0.0);
    CHECK(t.turn(k.v).shrunk(fo.feasibility_margin).contains(0.0));
    // Any slower table speed cannot walk straight.
    for (std::size_t i = 0; i < t.size(); ++i)
        if (t.speed_at(i) < k.v - 1e-12) CHECK(!t.turn(t.speed_at(i)).shrunk(fo.feasibility_margin).contains(0.0));
}
